//! The variable-table rows of the 13 physical parameters, for any model
//! that has them as its own parameters.

use modeldesc::Variable as V;

use crate::{Physical, PhysicalVrs};

/// Whether the load mass M2 may change after initialization.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LoadMass {
    /// Tunable, for load changes (the plant retunes its model).
    Tunable,
    /// Fixed like the other parameters (a design made at initialization).
    Fixed,
}

/// The rows of A1 … zv (docs/model.md §2) at the value references `vrs`,
/// starting at `Physical::DEFAULT`.
pub fn parameter_variables(vrs: &PhysicalVrs, m2: LoadMass) -> Vec<V> {
    let d = Physical::DEFAULT;
    let load_mass = V::parameter(
        (vrs.m2, "M2"),
        d.m2,
        "kg",
        match m2 {
            LoadMass::Tunable => "Load mass referred to the cylinder (2); tunable for load changes",
            LoadMass::Fixed => "Load mass referred to the cylinder (2)",
        },
    )
    .range(1.0, 1e7); // masses: 1 kg .. 10 000 t
    vec![
        V::parameter(
            (vrs.a1, "A1"),
            d.a1,
            "m2",
            "Piston area, chamber 1 (bore 125 mm)",
        )
        .range(1e-5, 1.0), // areas: bore 3.6 mm .. 1.1 m
        V::parameter(
            (vrs.a2, "A2"),
            d.a2,
            "m2",
            "Annulus area, chamber 2 (rod 70 mm)",
        )
        .range(1e-5, 1.0),
        V::parameter(
            (vrs.l, "l"),
            d.l,
            "m",
            "Chamber length, also the stroke (6)",
        )
        .range(1e-2, 20.0), // strokes: 1 cm .. 20 m
        V::parameter(
            (vrs.beta, "beta"),
            d.beta,
            "Pa",
            "Bulk modulus of the oil (6)",
        )
        .range(1e7, 1e10) // bulk modulus: aerated oil 10 MPa .. 10 GPa
        .display("MPa"),
        V::parameter(
            (vrs.m1, "M1"),
            d.m1,
            "kg",
            "Piston mass: piston, rod and oil (1)",
        )
        .range(1.0, 1e7),
        match m2 {
            LoadMass::Tunable => load_mass.tunable(),
            LoadMass::Fixed => load_mass,
        },
        V::parameter(
            (vrs.k, "K"),
            d.k,
            "N/m",
            "Structural stiffness referred to the cylinder (1)(2)",
        )
        .range(1e2, 1e12), // stiffness: a soft spring .. a steel column
        V::parameter((vrs.b, "B"), d.b, "N.s/m", "Structural damping (1)(2)").range(0.0, 1e10),
        V::parameter((vrs.bp, "Bp"), d.bp, "N.s/m", "Piston friction (1)").range(0.0, 1e10),
        V::parameter(
            (vrs.kq, "Kq"),
            d.kq,
            "m3/s",
            "Valve flow gain per unit u (8)(9)",
        )
        .range(1e-7, 1.0) // flows: 6 ml/min .. 60 000 l/min
        .display("l/min"),
        V::parameter(
            (vrs.kc, "Kc"),
            d.kc,
            "m3/(s.Pa)",
            "Valve flow-pressure coefficient (8)(9)",
        )
        .range(0.0, 1e-6), // leakage: at most 1 l/s per kPa
        // valve bandwidth 0.16 Hz .. 1.6 kHz, damping 0.01 .. 10
        V::parameter((vrs.wv, "wv"), d.wv, "rad/s", "Valve bandwidth (10)").range(1.0, 1e4),
        V::parameter((vrs.zv, "zv"), d.zv, "1", "Valve damping (10)").range(1e-2, 10.0),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_follow_the_struct() {
        let vrs = PhysicalVrs::consecutive(50);
        let rows = parameter_variables(&vrs, LoadMass::Tunable);
        let names: Vec<_> = rows.iter().map(|v| v.name).collect();
        assert_eq!(
            names,
            [
                "A1", "A2", "l", "beta", "M1", "M2", "K", "B", "Bp", "Kq", "Kc", "wv", "zv"
            ]
        );
        let start = |vr: u32| {
            rows.iter()
                .find(|v| v.value_reference == vr)
                .unwrap()
                .start
                .unwrap()
        };
        assert_eq!(Physical::from_values(start, &vrs), Physical::DEFAULT);
    }
}
