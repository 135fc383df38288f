//! The variable-table rows of the 13 physical parameters, for any model
//! that has them as its own parameters: each model's table places them
//! (`A1 = 50 => parameter(Parameter::A1);`), this says what they are.

use modeldesc::Variable as V;

use crate::Physical;

/// One of the physical parameters of docs/model.md §2.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Parameter {
    A1,
    A2,
    L,
    Beta,
    M1,
    M2,
    K,
    B,
    Bp,
    Kq,
    Kc,
    Wv,
    Zv,
}

impl Parameter {
    /// Every parameter, in the order of `Physical`'s fields.
    pub const ALL: [Parameter; 13] = [
        Parameter::A1,
        Parameter::A2,
        Parameter::L,
        Parameter::Beta,
        Parameter::M1,
        Parameter::M2,
        Parameter::K,
        Parameter::B,
        Parameter::Bp,
        Parameter::Kq,
        Parameter::Kc,
        Parameter::Wv,
        Parameter::Zv,
    ];
}

/// The row of `p`, starting at `Physical::DEFAULT`. Ranges: what any
/// hydraulic cylinder could have.
pub fn parameter(p: Parameter) -> V {
    let d = Physical::DEFAULT;
    match p {
        // areas: bore 3.6 mm .. 1.1 m
        Parameter::A1 => {
            V::parameter(d.a1, "m2", "Piston area, chamber 1 (bore 125 mm)").range(1e-5, 1.0)
        }
        Parameter::A2 => {
            V::parameter(d.a2, "m2", "Annulus area, chamber 2 (rod 70 mm)").range(1e-5, 1.0)
        }
        // strokes: 1 cm .. 20 m
        Parameter::L => {
            V::parameter(d.l, "m", "Chamber length, also the stroke (6)").range(1e-2, 20.0)
        }
        // bulk modulus: aerated oil 10 MPa .. 10 GPa
        Parameter::Beta => V::parameter(d.beta, "Pa", "Bulk modulus of the oil (6)")
            .range(1e7, 1e10)
            .display("MPa"),
        // masses: 1 kg .. 10 000 t
        Parameter::M1 => {
            V::parameter(d.m1, "kg", "Piston mass: piston, rod and oil (1)").range(1.0, 1e7)
        }
        Parameter::M2 => {
            V::parameter(d.m2, "kg", "Load mass referred to the cylinder (2)").range(1.0, 1e7)
        }
        // stiffness: a soft spring .. a steel column
        Parameter::K => V::parameter(
            d.k,
            "N/m",
            "Structural stiffness referred to the cylinder (1)(2)",
        )
        .range(1e2, 1e12),
        Parameter::B => V::parameter(d.b, "N.s/m", "Structural damping (1)(2)").range(0.0, 1e10),
        Parameter::Bp => V::parameter(d.bp, "N.s/m", "Piston friction (1)").range(0.0, 1e10),
        // flows: 6 ml/min .. 60 000 l/min
        Parameter::Kq => V::parameter(d.kq, "m3/s", "Valve flow gain per unit u (8)(9)")
            .range(1e-7, 1.0)
            .display("l/min"),
        // leakage: at most 1 l/s per kPa
        Parameter::Kc => V::parameter(d.kc, "m3/(s.Pa)", "Valve flow-pressure coefficient (8)(9)")
            .range(0.0, 1e-6),
        // valve bandwidth 0.16 Hz .. 1.6 kHz, damping 0.01 .. 10
        Parameter::Wv => V::parameter(d.wv, "rad/s", "Valve bandwidth (10)").range(1.0, 1e4),
        Parameter::Zv => V::parameter(d.zv, "1", "Valve damping (10)").range(1e-2, 10.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::PhysicalVrs;

    #[test]
    fn rows_start_at_the_defaults_in_the_order_of_the_struct() {
        let rows: Vec<V> = (Parameter::ALL.iter().zip(50..))
            .map(|(&p, vr)| parameter(p).at(vr, format!("{p:?}")))
            .collect();
        let start = |vr: u32| {
            rows.iter()
                .find(|v| v.value_reference == vr)
                .unwrap()
                .start
                .unwrap()
        };
        let vrs = PhysicalVrs::consecutive(50);
        assert_eq!(Physical::from_values(start, &vrs), Physical::DEFAULT);
        for v in &rows {
            assert_eq!(v.check(v.start.unwrap()), Ok(()), "{}", v.name);
        }
    }
}
