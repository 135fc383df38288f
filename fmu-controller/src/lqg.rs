//! LQG control with integral action, report §3.1, eqs. (28)–(47), for the
//! linear crane model of §2.2 built from the plant's parameters (the
//! controller has them as its own parameters, same names).
//!
//! Design (in scaled units: lengths in cm, pressures in MPa, forces in kN —
//! in SI the model spans ~20 decades and no Riccati solver copes):
//! - extended model (28)–(33): Ā = [[A, 0], [−C1, 0]], B̄ = [B; 0], x9 = ∫(xr − xP);
//! - LQ gain L̄ = Q2⁻¹ B̄ᵀ S, S from (37), weights Q1 (9×9 diagonal), Q2;
//! - Kalman gain from (39)(40). The integrator x9 is the controller's own
//!   state, known exactly: it is not observable from y (C̄ has a zero
//!   column) and carries no noise (R1₉₉ = 0), so (40) on the 9-state model
//!   has no stabilizing solution (its (9,9) block reduces to a scalar
//!   condition on P's last column that generally fails). The Kalman filter is
//!   therefore designed on the plant's 8 states (optionally plus the
//!   disturbance force f of §6.2 as a constant state), and the integrator
//!   row of K̄ is (−1, 0, 0): ẋ9 = xr − C1 x̂ − (y1 − C1 x̂) = xr − y1, the
//!   integral of the measured error (zero steady-state error in xP however
//!   the model is off). K̄ = [K; (−1, 0, 0)].
//!
//! Implementation (Fig. 7's structure): the integrator is the one state
//! that integrates the error; the observer runs on the input actually
//! applied, so only the integrator can wind up, and it is held while the
//! limit is active in the direction the error pushes (conditional
//! integration) — the integrator "handles saturation".
//!
//! "Applied" is the valve opening: the limited command after the
//! dead-band compensation, less the dead band u_db (`actuator::effective_opening`),
//! which is what the linear model's xV stands for. Fed the limited command
//! itself, the observer sees a command inside the dead band move the spool
//! and the piston while the real piston stands still; its correction then
//! settles to an x̂ that follows the command, and −L̄x̂ cancels most of
//! what the integrator adds, so the command crawls through the dead band
//! (on the nonlinear plant with u_db = 0.05, ~0.0006/s at 0.05 mm error)
//! and overshoots: a limit cycle of ±0.05…0.25 mm. With the opening the
//! observer is consistent at rest and the integrator acts at its design
//! rate: the error settles one-sided to ~1e-8 m within 10 s.
//!
//! Discretization: the observer (38) with u, xr and y held over the
//! communication step h is exact: exp([[F, G], [0, 0]] h) with
//! F = A − K C, G = [B, K] (scaled; nalgebra's exp loses ~6 digits in SI).
//! The step at t uses y(t) and the command applied over [t, t + h] (the
//! one output at t), so x̂ is predicted to t + h, where the new command
//! (34) u = −L̄ X̂ + l0 xr becomes the output — this compensates the
//! controller's one-step delay.

use crane_model::{Mpa, Physical, StateSpace, Zoh};
use nalgebra::{DMatrix, DVector, Dyn};

use crate::care::{CareError, solve_care};

mod controller;
pub use controller::{Lqg, LqgLaw};

/// The design units: lengths in cm, pressures in MPa, forces in kN
/// (design value = scale · SI value). In SI the model spans ~20 decades;
/// the report's example weights (48)(49) are read in these units (in
/// metres the same numbers give a 0.4 rad/s position loop and leave the
/// resonance at ζ = 0.07; the report's Appendix B with its units is not in
/// our copy).
pub const LENGTH_SCALE: f64 = 100.0;
pub const FORCE_SCALE: f64 = 1e-3;

/// (12)–(21) of `crane_model::StateSpace` in the design units (lengths in
/// cm, pressures in MPa, f in kN): A (8×8), B (8), Bf (8), C (3×8), Df (3);
/// y = (xP, pLe, aL). The scaling is the similarity T A T⁻¹ with
/// T = diag(state_scale).
#[allow(clippy::type_complexity)]
pub fn scaled_state_space(
    p: &Physical,
) -> (
    DMatrix<f64>,
    DVector<f64>,
    DVector<f64>,
    DMatrix<f64>,
    DVector<f64>,
) {
    let ss = StateSpace::new(p);
    let t = Design::state_scale;
    let ty = Design::output_scale;
    let a = DMatrix::from_fn(8, 8, |i, j| ss.a[(i, j)] * t(i) / t(j));
    let c = DMatrix::from_fn(3, 8, |i, j| ss.c[(i, j)] * ty(i) / t(j));
    let bu = DVector::from_fn(8, |i, _| ss.b[(i, 0)]); // (14), xV unscaled
    let bf = DVector::from_fn(8, |i, _| ss.b[(i, 1)] * t(i) / FORCE_SCALE); // (15)
    let df = DVector::from_fn(3, |j, _| ss.df[j] * ty(j) / FORCE_SCALE); // (21)
    (a, bu, bf, c, df)
}

/// Design weights of (35) and noise intensities of (39)(40), diagonal,
/// in the design units (cm, MPa, kN; see `LENGTH_SCALE`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Weights {
    /// Q1 on X = (xP, vP, xL, vL, p1, p2, xV, vV, x9) (35).
    pub q1: [f64; 9],
    pub q2: f64,
    /// R1 on the plant's 8 states (the integrator has none, see above).
    pub r1: [f64; 8],
    /// R2 on (xP, pLe, aL).
    pub r2: [f64; 3],
    /// R1 of the disturbance state f (§6.2), kN²/s.
    pub r1_f: f64,
}

impl Weights {
    /// The report's example (48)(49).
    pub const REPORT: Weights = Weights {
        q1: [0.0, 0.0, 0.4, 0.04, 0.0, 0.0, 0.0, 0.0, 1.0],
        q2: 1.0,
        r1: [0.01, 0.0, 0.01, 1.0, 0.0, 0.0, 0.0, 0.0],
        r2: [1e-4, 10.0, 1.0],
        // §6.2 has no value: the FMU's default, a slow disturbance.
        r1_f: 1e2,
    };
}

/// Which measurements and which observer model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Structure {
    /// Feed back aL besides xP and pLe.
    pub use_al: bool,
    /// Observer with the disturbance force f as a constant state (§6.2).
    pub disturbance: bool,
}

/// The LQG design: gains in scaled and SI units, and the discretization
/// cache of the observer.
#[derive(Clone, Debug)]
pub struct Design {
    pub structure: Structure,
    /// S of (37), scaled units, 9×9.
    pub s: DMatrix<f64>,
    /// P of (40) for the observer's model (8 or 9 states), scaled units.
    pub p: DMatrix<f64>,
    /// L̄ (36) on the scaled X (9).
    pub l_scaled: DVector<f64>,
    /// Observer gain K (39) on the scaled states and measurements (n_o × 3;
    /// zero column for an unused measurement).
    pub k_scaled: DMatrix<f64>,
    /// l0 of (34): L̄₁ + L̄₃, so that the integrator is empty at rest without load.
    pub l0: f64,
    /// Observer model (scaled): A_o, B_o (u), C_o (3 × n_o).
    a_o: DMatrix<f64>,
    b_o: DVector<f64>,
    c_o: DMatrix<f64>,
    /// 1/K: deformation per force (m/N), for Δx̂ = f̂/K (§6.2).
    pub compliance: f64,
    /// The observer (38) as ẋ = F x + G (u, y), F = A − K C, G = [B, K],
    /// discretized for the step h: x⁺ = Φ x + Γ (u, y).
    zoh: Zoh<Dyn>,
}

/// Number of observer states.
impl Design {
    pub fn n_observer(&self) -> usize {
        self.a_o.nrows()
    }

    pub fn new(p: &Physical, w: &Weights, structure: Structure) -> Result<Design, CareError> {
        let (a, bu, bf, c, df) = scaled_state_space(p);
        // (30)–(33): Ā = [[A, 0], [−C1, 0]], B̄ = [B; 0].
        let mut ab = DMatrix::zeros(9, 9);
        ab.view_mut((0, 0), (8, 8)).copy_from(&a);
        ab[(8, 0)] = -1.0;
        let mut bb = DMatrix::zeros(9, 1);
        bb[(7, 0)] = bu[7];
        let q1 = DMatrix::from_diagonal(&DVector::from_column_slice(&w.q1));
        let q2 = DMatrix::from_element(1, 1, w.q2);
        let s = solve_care(&ab, &bb, &q1, &q2)?.x;
        // (36): L̄ = Q2⁻¹ B̄ᵀ S.
        let l_scaled = (bb.transpose() * &s / w.q2)
            .transpose()
            .column(0)
            .into_owned();

        // Observer model: the plant (8 states), optionally with ḟ = 0 (§6.2).
        let n_o = if structure.disturbance { 9 } else { 8 };
        let mut a_o = DMatrix::zeros(n_o, n_o);
        a_o.view_mut((0, 0), (8, 8)).copy_from(&a);
        let mut c_o = DMatrix::zeros(3, n_o);
        c_o.view_mut((0, 0), (3, 8)).copy_from(&c);
        if structure.disturbance {
            a_o.view_mut((0, 8), (8, 1)).copy_from(&bf);
            c_o.view_mut((0, 8), (3, 1)).copy_from(&df);
        }
        let mut b_o = DVector::zeros(n_o);
        b_o[7] = bu[7];
        let used: Vec<usize> = if structure.use_al {
            vec![0, 1, 2]
        } else {
            vec![0, 1]
        };
        let cu = DMatrix::from_fn(used.len(), n_o, |i, j| c_o[(used[i], j)]);
        let r2 = DMatrix::from_diagonal(&DVector::from_iterator(
            used.len(),
            used.iter().map(|&i| w.r2[i]),
        ));
        let mut r1d = w.r1.to_vec();
        if structure.disturbance {
            r1d.push(w.r1_f);
        }
        let r1 = DMatrix::from_diagonal(&DVector::from_vec(r1d));
        // (40) is the dual of (37): (Aᵀ, Cᵀ, R1, R2).
        let pm = solve_care(&a_o.transpose(), &cu.transpose(), &r1, &r2)?.x;
        // (39): K = P Cᵀ R2⁻¹.
        let r2_inv = DMatrix::from_diagonal(&r2.diagonal().map(|v| 1.0 / v));
        let ku = &pm * cu.transpose() * r2_inv;
        let mut k_scaled = DMatrix::zeros(n_o, 3);
        for (col, &i) in used.iter().enumerate() {
            k_scaled.set_column(i, &ku.column(col));
        }
        let l0 = l_scaled[0] + l_scaled[2];
        let mut fg = DMatrix::zeros(n_o + 4, n_o + 4);
        fg.view_mut((0, 0), (n_o, n_o))
            .copy_from(&(&a_o - &k_scaled * &c_o));
        fg.view_mut((0, n_o), (n_o, 1)).copy_from(&b_o);
        fg.view_mut((0, n_o + 1), (n_o, 3)).copy_from(&k_scaled);
        Ok(Design {
            structure,
            s,
            p: pm,
            l_scaled,
            k_scaled,
            l0,
            a_o,
            b_o,
            c_o,
            compliance: 1.0 / p.k,
            zoh: Zoh::new(fg),
        })
    }

    /// Scale of the plant state i (0..8) and of the disturbance state f
    /// (i = 8 in the observer): design value = scale · SI value.
    pub fn state_scale(i: usize) -> f64 {
        match i {
            0..=3 => LENGTH_SCALE,
            4 | 5 => Mpa::PER_PA,
            8 => FORCE_SCALE,
            _ => 1.0,
        }
    }

    /// Scale of the integrator x9 = ∫(xr − xP) dt (cm·s).
    pub const INTEGRAL_SCALE: f64 = LENGTH_SCALE;

    /// Measurement scale of y_j = (xP, pLe, aL).
    pub fn output_scale(j: usize) -> f64 {
        if j == 1 { Mpa::PER_PA } else { LENGTH_SCALE }
    }

    /// L̄ (36) in SI units: u = −Σ L̄_i X_i + l0 xr with X in SI (p in Pa, x9 in m·s).
    pub fn l_si(&self) -> [f64; 9] {
        std::array::from_fn(|i| {
            self.l_scaled[i]
                * if i == 8 {
                    Self::INTEGRAL_SCALE
                } else {
                    Self::state_scale(i)
                }
        })
    }

    /// l0 of (34) in SI units (per metre).
    pub fn l0_si(&self) -> f64 {
        self.l0 * LENGTH_SCALE
    }

    /// K̄ (39) in SI units, rows (xP, vP, xL, vL, p1, p2, xV, vV, x9),
    /// columns (xP, pLe, aL): dX̂/dt = … + K̄ (y − C̄ X̂). Row 9 is (−1, 0, 0).
    pub fn kbar_si(&self) -> [[f64; 3]; 9] {
        let mut k = [[0.0; 3]; 9];
        for (i, row) in k.iter_mut().enumerate().take(8) {
            for (j, v) in row.iter_mut().enumerate() {
                *v = self.k_scaled[(i, j)] * Self::output_scale(j) / Self::state_scale(i);
            }
        }
        k[8][0] = -1.0;
        k
    }

    /// The Kalman gain row of the disturbance state f (§6.2), SI (N per
    /// unit of xP, pLe, aL); zeros without it.
    pub fn kbar_f_si(&self) -> [f64; 3] {
        if self.n_observer() < 9 {
            return [0.0; 3];
        }
        std::array::from_fn(|j| self.k_scaled[(8, j)] * Self::output_scale(j) / FORCE_SCALE)
    }

    /// exp([[F, G], [0, 0]] h) of the observer for the step h (cached):
    /// [[Φ, Γ], [0, I]], x⁺ = Φ x + Γ (u, y).
    fn observer_discretization(&mut self, h: f64) -> &DMatrix<f64> {
        self.zoh.at(h)
    }

    /// The closed-loop matrices of (41) in scaled units, the observer on
    /// the plant's 8 states with the integrator: (Ā − B̄L̄, Ā − K̄C̄).
    pub fn closed_loop_matrices(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = 9;
        let mut ab = DMatrix::zeros(n, n);
        ab.view_mut((0, 0), (8, 8))
            .copy_from(&self.a_o.view((0, 0), (8, 8)));
        ab[(8, 0)] = -1.0;
        let mut bb = DMatrix::zeros(n, 1);
        bb[(7, 0)] = self.b_o[7];
        let lq = &ab - &bb * self.l_scaled.transpose();
        let mut kc = DMatrix::zeros(n, n);
        let kcp = self.k_scaled.view((0, 0), (8, 3)) * self.c_o.view((0, 0), (3, 8));
        kc.view_mut((0, 0), (8, 8)).copy_from(&kcp);
        kc[(8, 0)] = -1.0;
        (lq, ab - kc)
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    pub const DEFAULT: Physical = Physical::DEFAULT;

    /// The scaled plant (12)–(21) discretized for h: (Ad, Bd).
    pub fn plant_zoh(a: &DMatrix<f64>, bu: &DVector<f64>, h: f64) -> (DMatrix<f64>, DMatrix<f64>) {
        let mut ab = DMatrix::zeros(9, 9);
        ab.view_mut((0, 0), (8, 8)).copy_from(a);
        ab.view_mut((0, 8), (8, 1)).copy_from(bu);
        let e = Zoh::new(ab).exponential(h);
        (
            e.view((0, 0), (8, 8)).into_owned(),
            e.view((0, 8), (8, 1)).into_owned(),
        )
    }

    pub fn design(structure: Structure) -> Design {
        Design::new(&DEFAULT, &Weights::REPORT, structure).unwrap()
    }

    #[test]
    fn report_example_is_stable_and_riccati_holds() {
        for disturbance in [false, true] {
            for use_al in [false, true] {
                let d = design(Structure {
                    use_al,
                    disturbance,
                });
                let (lq, ob) = d.closed_loop_matrices();
                let max_re = |m: &DMatrix<f64>| {
                    m.complex_eigenvalues()
                        .iter()
                        .map(|e| e.re)
                        .fold(f64::NEG_INFINITY, f64::max)
                };
                assert!(max_re(&lq) < 0.0);
                // The integrator's observer eigenvalue is 0 (x9 is exact);
                // all others stable.
                let ev = ob.complex_eigenvalues();
                assert_eq!(ev.iter().filter(|e| e.norm() < 1e-9).count(), 1, "{ev}");
                assert!(ev.iter().all(|e| e.norm() < 1e-9 || e.re < 0.0));
                assert!((&d.s - d.s.transpose()).norm() <= 1e-12 * d.s.norm());
                assert!((&d.p - d.p.transpose()).norm() <= 1e-12 * d.p.norm());
            }
        }
    }
}
