//! The linear 8-state model of report §2.2, eqs. (12)–(21), SI units.

use nalgebra::{SMatrix, SVector};

use crate::Physical;

/// ẋ = A x + B u + Bf f,  y = C x + Df f  (12)(19).
/// State x = (xP, ẋP, xL, ẋL, p1, p2, xV, ẋV).
#[derive(Clone, Debug, PartialEq)]
pub struct StateSpace {
    pub a: SMatrix<f64, 8, 8>,
    /// Input matrix of u (14) and of f (15), side by side.
    pub b: SMatrix<f64, 8, 2>,
    pub c: SMatrix<f64, 3, 8>,
    pub df: SVector<f64, 3>,
}

impl StateSpace {
    pub fn new(p: &Physical) -> Self {
        let (c1, c2) = p.capacitances();
        let (m1, m2, k, b) = (p.m1, p.m2, p.k, p.b);
        #[rustfmt::skip]
        let a = SMatrix::<f64, 8, 8>::from_row_slice(&[
            0.0,     1.0,            0.0,     0.0,     0.0,         0.0,         0.0,             0.0,
            -k / m1, -(b + p.bp) / m1, k / m1, b / m1, p.a1 / m1,   -p.a2 / m1,  0.0,             0.0,
            0.0,     0.0,            0.0,     1.0,     0.0,         0.0,         0.0,             0.0,
            k / m2,  b / m2,         -k / m2, -b / m2, 0.0,         0.0,         0.0,             0.0,
            0.0,     -p.a1 / c1,     0.0,     0.0,     -p.kc / c1,  0.0,         p.kq / c1,       0.0,
            0.0,     p.a2 / c2,      0.0,     0.0,     0.0,         -p.kc / c2,  -p.kq / c2,      0.0,
            0.0,     0.0,            0.0,     0.0,     0.0,         0.0,         0.0,             1.0,
            0.0,     0.0,            0.0,     0.0,     0.0,         0.0,         -p.wv * p.wv,    -2.0 * p.zv * p.wv,
        ]);
        let mut bm = SMatrix::<f64, 8, 2>::zeros();
        bm[(7, 0)] = p.wv * p.wv; // (14)
        bm[(3, 1)] = -1.0 / m2; // (15)
        #[rustfmt::skip]
        let c = SMatrix::<f64, 3, 8>::from_row_slice(&[
            1.0,    0.0,    0.0,     0.0,     0.0, 0.0,           0.0, 0.0, // (16)
            0.0,    0.0,    0.0,     0.0,     1.0, -p.a2 / p.a1,  0.0, 0.0, // (17)
            k / m2, b / m2, -k / m2, -b / m2, 0.0, 0.0,           0.0, 0.0, // (18)
        ]);
        StateSpace {
            a,
            b: bm,
            c,
            df: SVector::<f64, 3>::new(0.0, 0.0, -1.0 / m2),
        } // (21)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigenvalues_match_model_md() {
        // docs/model.md §2.2: ω0 ≈ 20.55 rad/s, ζ0 ≈ 0.069, a real pole at −5.18.
        let ss = StateSpace::new(&Physical::DEFAULT);
        let ev = ss.a.complex_eigenvalues();
        let has = |w: f64, z: f64| {
            ev.iter().any(|e| {
                (e.norm() - w).abs() < 0.01 * w
                    && (-e.re / e.norm() - z).abs() < 0.005
                    && e.im > 0.0
            })
        };
        assert!(has(20.55, 0.069), "{ev}");
        assert!(has(100.0, 0.7), "{ev}");
        assert!(
            ev.iter()
                .any(|e| (e.re + 5.18).abs() < 0.01 && e.im.abs() < 1e-9),
            "{ev}"
        );
    }
}
