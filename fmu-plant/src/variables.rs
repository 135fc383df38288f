//! The variable table of CranePlant: the one place each variable is
//! described. The XML, the run-time checks and the header derive from it.

use modeldesc::{Variable as V, vr};

use crate::vr;

pub fn variables() -> Vec<V> {
    vec![
        V::input(
            vr!(u),
            0.0,
            "1",
            "Valve command, normalized; |u| <= 1 is the valve's range",
        ),
        V::input(
            vr!(f),
            0.0,
            "N",
            "External force on the load; positive pushes the load toward -x (2)",
        ),
        V::output(vr!(xp), "m", "Piston position xP, measurement y1 (16)").display("mm"),
        V::output(
            vr!(pLe),
            "Pa",
            "Effective load pressure p1 - (A2/A1) p2, measurement y2 (17)",
        )
        .display("MPa"),
        V::output(vr!(aL), "m/s2", "Load acceleration, measurement y3 (18)"),
        V::output(vr!(xL), "m", "Load position xL, referred to the cylinder").display("mm"),
        V::output(vr!(vp), "m/s", "Piston velocity"),
        V::output(vr!(vL), "m/s", "Load velocity"),
        V::output(
            vr!(p1),
            "Pa",
            "Chamber 1 pressure (linear model: deviation from the operating point)",
        )
        .display("MPa"),
        V::output(
            vr!(p2),
            "Pa",
            "Chamber 2 pressure (linear model: deviation from the operating point)",
        )
        .display("MPa"),
        V::output(vr!(xv), "1", "Valve spool position, normalized"),
        V::parameter(
            vr!(A1),
            1.2272e-2,
            "m2",
            "Piston area, chamber 1 (bore 125 mm)",
        )
        .positive(),
        V::parameter(
            vr!(A2),
            8.4234e-3,
            "m2",
            "Annulus area, chamber 2 (rod 70 mm)",
        )
        .positive(),
        V::parameter(vr!(l), 0.80, "m", "Chamber length, also the stroke (6)").positive(),
        V::parameter(vr!(beta), 1.0e9, "Pa", "Bulk modulus of the oil (6)")
            .positive()
            .display("MPa"),
        V::parameter(vr!(M1), 100.0, "kg", "Piston mass: piston, rod and oil (1)").positive(),
        V::parameter(
            vr!(M2),
            6.0e4,
            "kg",
            "Load mass referred to the cylinder (2); tunable for load changes",
        )
        .positive()
        .tunable(),
        V::parameter(
            vr!(K),
            5.0e7,
            "N/m",
            "Structural stiffness referred to the cylinder (1)(2)",
        )
        .positive(),
        V::parameter(vr!(B), 1.0e5, "N.s/m", "Structural damping (1)(2)").non_negative(),
        V::parameter(vr!(Bp), 5.0e3, "N.s/m", "Piston friction (1)").non_negative(),
        V::parameter(
            vr!(Kq),
            1.667e-3,
            "m3/s",
            "Valve flow gain per unit u (8)(9)",
        )
        .positive()
        .display("l/min"),
        V::parameter(
            vr!(Kc),
            2.0e-11,
            "m3/(s.Pa)",
            "Valve flow-pressure coefficient (8)(9)",
        )
        .non_negative(),
        V::parameter(vr!(wv), 100.0, "rad/s", "Valve bandwidth (10)").positive(),
        V::parameter(vr!(zv), 0.7, "1", "Valve damping (10)").positive(),
        V::parameter(vr!(xp0), 0.4, "m", "Initial piston position, 0 <= xp0 <= l")
            .non_negative()
            .display("mm"),
    ]
}
