//! The continuous algebraic Riccati equation
//!
//! ```text
//! 0 = Aᵀ X + X A + Q − X B R⁻¹ Bᵀ X
//! ```
//!
//! of the LQ design (37) and, for (Aᵀ, Cᵀ, R1, R2), of the Kalman design
//! (40). nalgebra has no solver; this one is the matrix-sign iteration on
//! the Hamiltonian H = [[A, −G], [−Q, −Aᵀ]], G = B R⁻¹ Bᵀ, with
//! determinant scaling, followed by Newton (Kleinman) refinement steps on
//! the Lyapunov equation of the closed loop, so the result is accurate to
//! rounding. The caller scales the model (pressures in MPa, `crane_model::Mpa`):
//! in SI units the crane's model spans ~20 decades and no solver copes.

use nalgebra::{DMatrix, SVD};

/// Why no stabilizing solution was found.
#[derive(Clone, Debug, PartialEq)]
pub enum CareError {
    Dimensions(String),
    /// R is not symmetric positive definite.
    R,
    /// The sign iteration met a singular matrix or did not converge: H has
    /// eigenvalues on (or very near) the imaginary axis, i.e. the system is
    /// not stabilizable or not detectable.
    NoStabilizingSolution(String),
    /// The solution's relative residual is above the tolerance.
    Residual(f64),
}

impl std::fmt::Display for CareError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CareError::Dimensions(s) => write!(f, "Riccati equation: {s}"),
            CareError::R => write!(f, "Riccati equation: R must be symmetric positive definite"),
            CareError::NoStabilizingSolution(s) => write!(
                f,
                "Riccati equation has no stabilizing solution ({s}): the system is not \
                 stabilizable/detectable with these weights"
            ),
            CareError::Residual(r) => {
                write!(f, "Riccati equation: relative residual {r:e} too large")
            }
        }
    }
}

/// The solution with figures of its quality.
#[derive(Clone, Debug)]
pub struct CareSolution {
    /// The stabilizing, symmetric positive semidefinite solution X.
    pub x: DMatrix<f64>,
    /// ‖AᵀX + XA + Q − XGX‖_F / (‖Q‖_F + 2‖A‖_F‖X‖_F + ‖G‖_F‖X‖²_F).
    pub relative_residual: f64,
    pub sign_iterations: usize,
    pub newton_steps: usize,
}

/// The residual AᵀX + XA + Q − XGX.
pub fn residual(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    x: &DMatrix<f64>,
) -> DMatrix<f64> {
    a.transpose() * x + x * a + q - x * g * x
}

fn relative_residual(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    x: &DMatrix<f64>,
) -> f64 {
    let xn = x.norm();
    let scale = q.norm() + 2.0 * a.norm() * xn + g.norm() * xn * xn;
    residual(a, g, q, x).norm() / scale.max(f64::MIN_POSITIVE)
}

/// Solves Fᵀ D + D F = −E for D (Kronecker form; n ≤ ~12 here).
fn lyapunov(f: &DMatrix<f64>, e: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let n = f.nrows();
    let i = DMatrix::<f64>::identity(n, n);
    let ft = f.transpose();
    // vec(Fᵀ D) = (I ⊗ Fᵀ) vec D, vec(D F) = (Fᵀ ⊗ I) vec D (column-major vec).
    let m = i.kronecker(&ft) + ft.kronecker(&i);
    let rhs = DMatrix::from_column_slice(n * n, 1, (-e).as_slice());
    let d = m.lu().solve(&rhs)?;
    let d = DMatrix::from_column_slice(n, n, d.as_slice());
    Some((&d + d.transpose()) * 0.5)
}

/// ln |det Z| and Z⁻¹ from one LU factorization.
fn inverse_and_log_det(z: &DMatrix<f64>) -> Option<(DMatrix<f64>, f64)> {
    let lu = z.clone().lu();
    let u = lu.u();
    let mut log_det = 0.0;
    for k in 0..u.nrows() {
        let d = u[(k, k)].abs();
        if d == 0.0 || !d.is_finite() {
            return None;
        }
        log_det += d.ln();
    }
    Some((lu.try_inverse()?, log_det))
}

/// The stabilizing solution of 0 = AᵀX + XA + Q − X B R⁻¹ Bᵀ X.
pub fn solve_care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<CareSolution, CareError> {
    let n = a.nrows();
    if a.ncols() != n
        || b.nrows() != n
        || q.shape() != (n, n)
        || r.shape() != (b.ncols(), b.ncols())
    {
        return Err(CareError::Dimensions(format!(
            "A {:?}, B {:?}, Q {:?}, R {:?} do not fit",
            a.shape(),
            b.shape(),
            q.shape(),
            r.shape()
        )));
    }
    let r_inv = r.clone().cholesky().ok_or(CareError::R)?.inverse();
    let g = b * r_inv * b.transpose();
    let g = (&g + g.transpose()) * 0.5;
    let q = (q + q.transpose()) * 0.5;

    // H = [[A, −G], [−Q, −Aᵀ]].
    let mut z = DMatrix::<f64>::zeros(2 * n, 2 * n);
    z.view_mut((0, 0), (n, n)).copy_from(a);
    z.view_mut((0, n), (n, n)).copy_from(&(-&g));
    z.view_mut((n, 0), (n, n)).copy_from(&(-&q));
    z.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));

    // Sign iteration Z ← (c Z + Z⁻¹/c)/2, c = |det Z|^(−1/2n) while far
    // from convergence (determinant scaling), unscaled near it (quadratic).
    let mut iterations = 0;
    let mut scaled = true;
    loop {
        iterations += 1;
        if iterations > 100 {
            return Err(CareError::NoStabilizingSolution(
                "sign iteration did not converge".into(),
            ));
        }
        let (zi, log_det) = inverse_and_log_det(&z).ok_or_else(|| {
            CareError::NoStabilizingSolution("singular matrix in the sign iteration".into())
        })?;
        let c = if scaled {
            (-log_det / (2 * n) as f64).exp()
        } else {
            1.0
        };
        let next = (&z * c + zi / c) * 0.5;
        let change = (&next - &z).norm() / next.norm();
        z = next;
        if !change.is_finite() {
            return Err(CareError::NoStabilizingSolution(
                "sign iteration diverged".into(),
            ));
        }
        if change < 1e-2 {
            scaled = false;
        }
        if change < 1e-13 {
            break;
        }
    }

    // (W + I) [I; X] = 0: [W12; W22 + I] X = −[W11 + I; W21].
    let i = DMatrix::<f64>::identity(n, n);
    let mut lhs = DMatrix::<f64>::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n))
        .copy_from(&z.view((0, n), (n, n)));
    lhs.view_mut((n, 0), (n, n))
        .copy_from(&(z.view((n, n), (n, n)) + &i));
    let mut rhs = DMatrix::<f64>::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n))
        .copy_from(&(-(z.view((0, 0), (n, n)) + &i)));
    rhs.view_mut((n, 0), (n, n))
        .copy_from(&(-z.view((n, 0), (n, n))));
    let x = SVD::new(lhs, true, true)
        .solve(&rhs, 1e-14)
        .map_err(|e| CareError::NoStabilizingSolution(e.into()))?;
    let mut x = (&x + x.transpose()) * 0.5;

    // Newton refinement: (A − GX)ᵀ D + D (A − GX) = −res(X), X ← X + D.
    let mut rel = relative_residual(a, &g, &q, &x);
    let mut newton_steps = 0;
    while newton_steps < 4 && rel > 1e-15 {
        let f = a - &g * &x;
        let Some(d) = lyapunov(&f, &residual(a, &g, &q, &x)) else {
            break;
        };
        let candidate = &x + d;
        let rel_c = relative_residual(a, &g, &q, &candidate);
        if rel_c.is_nan() || rel_c >= rel {
            break;
        }
        x = candidate;
        rel = rel_c;
        newton_steps += 1;
    }
    if rel.is_nan() || rel >= 1e-10 {
        return Err(CareError::Residual(rel));
    }
    let closed = a - &g * &x;
    let unstable = closed
        .complex_eigenvalues()
        .iter()
        .map(|e| e.re)
        .fold(f64::NEG_INFINITY, f64::max);
    if unstable.is_nan() || unstable >= 0.0 {
        return Err(CareError::NoStabilizingSolution(format!(
            "closed loop has an eigenvalue with real part {unstable:e}"
        )));
    }
    Ok(CareSolution {
        x,
        relative_residual: rel,
        sign_iterations: iterations,
        newton_steps,
    })
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A reproducible generator (no crate dependency): uniform in [−1, 1).
    pub struct Lcg(u64);
    impl Lcg {
        pub fn new(seed: u64) -> Self {
            Lcg(seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407))
        }
        pub fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        }
        pub fn matrix(&mut self, r: usize, c: usize) -> DMatrix<f64> {
            DMatrix::from_fn(r, c, |_, _| self.next())
        }
    }

    #[test]
    fn scalar_case_is_analytic() {
        // 2aX + q − X² b²/r = 0 → X = r (a + sqrt(a² + b² q/r))/b².
        for (a, b, q, r) in [
            (1.0, 2.0, 3.0, 0.5),
            (-2.0, 0.3, 1.0, 4.0),
            (0.0, 1.0, 1.0, 1.0),
        ] {
            let s = solve_care(
                &DMatrix::from_element(1, 1, a),
                &DMatrix::from_element(1, 1, b),
                &DMatrix::from_element(1, 1, q),
                &DMatrix::from_element(1, 1, r),
            )
            .unwrap();
            let exact = r * (a + (a * a + b * b * q / r).sqrt()) / (b * b);
            assert!(
                (s.x[(0, 0)] - exact).abs() < 1e-13 * exact,
                "{} vs {exact}",
                s.x
            );
        }
    }

    #[test]
    fn double_integrator_is_analytic() {
        // A = [[0, 1], [0, 0]], B = [0; 1], Q = I, R = 1: X = [[√3, 1], [1, √3]].
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let s = solve_care(&a, &b, &DMatrix::identity(2, 2), &DMatrix::identity(1, 1)).unwrap();
        let r3 = 3f64.sqrt();
        let exact = DMatrix::from_row_slice(2, 2, &[r3, 1.0, 1.0, r3]);
        assert!((&s.x - exact).norm() < 1e-13, "{}", s.x);
    }

    #[test]
    fn random_systems_residual_symmetry_and_stability() {
        let mut g = Lcg::new(7);
        for case in 0..60 {
            let n = 2 + case % 9;
            let m = 1 + case % 3;
            let a = g.matrix(n, n) * 2.0;
            let b = g.matrix(n, m);
            let cq = g.matrix(n, n);
            let q = cq.transpose() * cq;
            let cr = g.matrix(m, m);
            let r = cr.transpose() * cr + DMatrix::identity(m, m) * 0.1;
            let s = solve_care(&a, &b, &q, &r).unwrap_or_else(|e| panic!("case {case}: {e}"));
            assert!(
                s.relative_residual < 1e-13,
                "case {case}: {}",
                s.relative_residual
            );
            assert!((&s.x - s.x.transpose()).norm() <= 1e-14 * s.x.norm());
            let gm = &b * r.clone().try_inverse().unwrap() * b.transpose();
            let closed = &a - gm * &s.x;
            assert!(closed.complex_eigenvalues().iter().all(|e| e.re < 0.0));
            // X is positive semidefinite.
            assert!(
                s.x.symmetric_eigenvalues()
                    .iter()
                    .all(|&e| e > -1e-10 * s.x.norm())
            );
        }
    }

    #[test]
    fn uncontrollable_unstable_mode_is_refused() {
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        assert!(solve_care(&a, &b, &DMatrix::identity(2, 2), &DMatrix::identity(1, 1)).is_err());
    }
}
