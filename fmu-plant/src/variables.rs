//! The variable table of CranePlant: the one place each variable is
//! described. The XML, the run-time checks and the header derive from it.

use crane_model::{LoadMass, parameter_variables};
use modeldesc::{Causality, DependencyKind, Variable as V, vr};

use crate::parameters::PHYSICAL_VRS;
use crate::vr;

pub fn variables() -> Vec<V> {
    let mut v = vec![
        V::input(
            vr!(u),
            0.0,
            "1",
            "Valve command, normalized; |u| <= 1 is the valve's range",
        )
        .range(-10.0, 10.0), // the linear model is linear beyond |u| = 1; ten times the range
        V::input(
            vr!(f),
            0.0,
            "N",
            "External force on the load; positive pushes the load toward -x (2)",
        )
        .range(-1e10, 1e10), // forces: up to the weight of 1e6 t
        V::output(vr!(xp), "m", "Piston position xP, measurement y1 (16)").display("mm"),
        V::output(
            vr!(pLe),
            "Pa",
            "Effective load pressure p1 - (A2/A1) p2, measurement y2 (17)",
        )
        .display("MPa"),
        V::output(vr!(aL), "m/s2", "Load acceleration, measurement y3 (18)")
            // aL = (... - f)/M2 (2)(18): f feeds through, times -1/M2 (tunable).
            .feeds_through(&[("f", DependencyKind::Tunable)]),
        V::output(vr!(xL), "m", "Load position xL, referred to the cylinder").display("mm"),
        V::output(vr!(vp), "m/s", "Piston velocity"),
        V::output(vr!(vL), "m/s", "Load velocity"),
        V::output(
            vr!(p1),
            "Pa",
            "Chamber 1 pressure (linear model: deviation from the operating point; nonlinear: absolute)",
        )
        .display("MPa"),
        V::output(
            vr!(p2),
            "Pa",
            "Chamber 2 pressure (linear model: deviation from the operating point; nonlinear: absolute)",
        )
        .display("MPa"),
        V::output(
            vr!(xv),
            "1",
            "Valve spool position, normalized (nonlinear: saturated, |xv| <= 1)",
        ),
        V::output(
            vr!(f_contact),
            "N",
            "Nonlinear: contact force of the obstacle on the load (>= 0; 0 in the linear model)",
        )
        .display("kN"),
        V::output(
            vr!(f_stop),
            "N",
            "Nonlinear: end-stop force on the piston, +x positive (0 in the linear model)",
        )
        .display("kN"),
        V::integer(
            vr!(n_steps),
            Causality::Output,
            None,
            "Nonlinear: accepted integrator steps in the last doStep (0 in the linear model)",
        ),
    ];
    v.extend(parameter_variables(&PHYSICAL_VRS, LoadMass::Tunable));
    v.extend([
        V::parameter(vr!(xp0), 0.4, "m", "Initial piston position, 0 <= xp0 <= l")
            .range(0.0, 20.0) // the longest stroke l
            .display("mm"),
        V::enumeration(
            vr!(model),
            "CranePlant.Variant",
            &[
                ("linear", "Linear 8-state model of report 2.2, exact ZOH (12)-(21)"),
                (
                    "nonlinear",
                    "Nonlinear plant: orifice valve (7), dead band, end stops, obstacle; docs/model.md 3",
                ),
            ],
            1,
            "Which plant: linear (deviation pressures) or nonlinear (absolute pressures)",
        ),
        V::parameter(vr!(ps), 25e6, "Pa", "Nonlinear: supply pressure, absolute")
            .range(1e5, 1e9) // pressures: 1 bar .. 10 000 bar
            .display("MPa"),
        V::parameter(vr!(pt), 0.0, "Pa", "Nonlinear: tank pressure, absolute; pt < ps")
            .range(0.0, 1e9)
            .display("MPa"),
        V::parameter(
            vr!(V01),
            1e-4,
            "m3",
            "Nonlinear: dead volume of chamber 1, V1 = V01 + A1 xP",
        )
        .range(1e-9, 10.0) // volumes: 1 mm3 .. 10 m3
        .display("l"),
        V::parameter(
            vr!(V02),
            1e-4,
            "m3",
            "Nonlinear: dead volume of chamber 2, V2 = V02 + A2 (l - xP)",
        )
        .range(1e-9, 10.0)
        .display("l"),
        V::parameter(
            vr!(F0),
            48107.5,
            "N",
            "Nonlinear: static load on the load mass (gravity of boom and load), toward -x; \
             default (A1 - A2)(ps + pt)/2, the valve's leakage equilibrium",
        )
        .range(-1e10, 1e10)
        .display("kN"),
        V::parameter(
            vr!(overlap),
            0.05,
            "1",
            "Nonlinear: spool overlap (dead band), fraction of the spool's range",
        )
        .range(0.0, 0.9),
        V::parameter(
            vr!(dp_reg),
            1e5,
            "Pa",
            "Nonlinear: regularization pressure of the orifice law (7) near dp = 0",
        )
        .range(1.0, 1e8)
        .display("MPa"),
        V::parameter(
            vr!(p_cav),
            1e5,
            "Pa",
            "Nonlinear: cavitation; below this absolute pressure the oil's effective bulk \
             modulus falls smoothly toward 0 (air and vapour come out of solution), so a \
             chamber drawn empty stays near 0 instead of going negative",
        )
        .range(1.0, 1e8)
        .display("MPa"),
        V::parameter(
            vr!(q_pump),
            2.0e-3,
            "m3/s",
            "Nonlinear: largest pump flow; supply flow demanded beyond it is not delivered",
        )
        .range(1e-7, 10.0) // flows: 6 ml/min .. 600 000 l/min
        .display("l/min"),
        // contact stiffness 1 N/m .. 1e16 N/m (beyond steel on steel), damping up to 1e12 N.s/m
        V::parameter(vr!(k_stop), 1e9, "N/m", "Nonlinear: end-stop stiffness at xP = 0 and xP = l")
            .range(1.0, 1e16),
        V::parameter(vr!(d_stop), 1e6, "N.s/m", "Nonlinear: end-stop damping").range(0.0, 1e12),
        V::boolean(
            vr!(obstacle),
            Causality::Parameter,
            Some(false),
            "Nonlinear: an obstacle under the load at xL = x_obstacle",
        ),
        V::parameter(
            vr!(x_obstacle),
            0.3,
            "m",
            "Nonlinear: load position xL below which the obstacle is in contact",
        )
        .range(-20.0, 20.0) // within a stroke of the cylinder
        .display("mm"),
        V::parameter(
            vr!(k_obstacle),
            4.81075e6,
            "N/m",
            "Nonlinear: obstacle stiffness; default F0/1 cm (the default load deforms it 1 cm)",
        )
        .range(1.0, 1e16),
        V::parameter(vr!(d_obstacle), 3.2e5, "N.s/m", "Nonlinear: obstacle damping")
            .range(0.0, 1e12),
        V::boolean(
            vr!(load_holding),
            Causality::Parameter,
            Some(false),
            "Nonlinear: load-holding valves, a pilot-operated check valve between each service \
             port and its chamber: flow into a chamber passes, flow out only as far as the spool's \
             opening toward that chamber's drain pilots it open, so a closed valve's leakage \
             cannot let the load creep (off: the plant linearizes to the linear model)",
        ),
        V::parameter(
            vr!(pilot_opening),
            0.01,
            "1",
            "Nonlinear: spool opening beyond the overlap at which the pilot has fully opened a \
             load-holding check valve (pilot ratio expressed as opening); partly open below it, \
             3 s^2 - 2 s^3 of s = opening / pilot_opening",
        )
        .range(1e-6, 0.5),
        V::parameter(
            vr!(sigma_xp),
            0.0,
            "m",
            "Standard deviation of white noise on xp, per communication point, both variants (0: none)",
        )
        .range(0.0, 1.0) // noise: up to a stroke, the supply pressure, 1000 g
        .display("mm"),
        V::parameter(
            vr!(sigma_pLe),
            0.0,
            "Pa",
            "Standard deviation of white noise on pLe, per communication point, both variants (0: none)",
        )
        .range(0.0, 1e9)
        .display("MPa"),
        V::parameter(
            vr!(sigma_aL),
            0.0,
            "m/s2",
            "Standard deviation of white noise on aL, per communication point, both variants (0: none)",
        )
        .range(0.0, 1e4),
        V::integer(
            vr!(seed),
            Causality::Parameter,
            Some(1),
            "Seed of the sensor noise (both variants); the same seed gives the same sequence, fmi2Reset restarts it",
        ),
        V::integer(
            vr!(model_code),
            Causality::Parameter,
            Some(0),
            "The variant as a number, for importers that ignore Enumeration variables \
             (libcosim): 0 = as model says, 1 = linear, 2 = nonlinear",
        )
        .range(0.0, 2.0),
    ]);
    v
}
