//! LQG control with integral action, report §3.1 (MODEL.md §2.1, eqs.
//! (28)–(47)), for the linear crane model of §2.2 built from the plant's
//! parameters (the controller has them as its own parameters, same names).
//!
//! Design (in scaled units: pressures in MPa, forces in MN — in SI the
//! model spans ~20 decades and no Riccati solver copes):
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

use crate::actuator::{Command, effective_opening};
use crate::care::{CareError, solve_care};
use crate::law::{ControlLaw, Inputs};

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
        r1_f: 1e-2,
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

/// The LQG controller's dynamic state.
#[derive(Clone, Debug, PartialEq)]
pub struct Lqg {
    /// Observer state x̂, scaled units (8 or 9 entries).
    pub x_hat: DVector<f64>,
    /// The integrator x9 = ∫(xr − xP) dt (28), design units (cm·s).
    pub integral: f64,
    /// The operating point's load pressure pLe0 (Pa), the first sample:
    /// the linear model (12)–(21) works in deviations from the point about
    /// which it is linearized. For the nonlinear plant (absolute pressures)
    /// that is its rest under the static load F0: pLe0 = F0/A1, reached
    /// with the valve closed — its leakage Kc acts on the pressures'
    /// deviations from there, not on the absolute pressures (fed to (12)
    /// as they are, a pressure that the model would let leak away at
    /// xV = 0 biases f̂). For the linear plant pLe0 = 0.
    pub ple0: f64,
    started: bool,
    /// Work buffers (no allocation per step).
    next: DVector<f64>,
    inputs: DVector<f64>,
}

impl Lqg {
    pub fn new(n_observer: usize) -> Self {
        Lqg {
            x_hat: DVector::zeros(n_observer),
            integral: 0.0,
            ple0: 0.0,
            started: false,
            next: DVector::zeros(n_observer),
            inputs: DVector::zeros(4),
        }
    }

    /// f̂ (N) of the §6.2 observer, the total static force on the load:
    /// the operating point's A1 pLe0 plus the observer's deviation state;
    /// A1 pLe0 without the disturbance state.
    pub fn force(&self, p: &Physical) -> f64 {
        let deviation = if self.x_hat.len() > 8 {
            self.x_hat[8] / FORCE_SCALE
        } else {
            0.0
        };
        p.a1 * self.ple0 + deviation
    }

    /// Starts the observer at rest at the operating point given by the
    /// measurements: pLe0 = pLe (the spring carries the load force A1 pLe0,
    /// deflected by A1 pLe0/K, which the deviation model does not see: its
    /// xL is xP at rest) and all deviations zero.
    fn start(&mut self, xp: f64, ple: f64) {
        self.x_hat.fill(0.0);
        self.ple0 = ple;
        self.x_hat[0] = xp * LENGTH_SCALE;
        self.x_hat[2] = xp * LENGTH_SCALE;
        self.started = true;
    }

    /// The observer (38) from t to t + h with the valve opening `u_applied`
    /// (`actuator::effective_opening`) applied over the step and the
    /// measurements y = (xP, pLe, aL) at t. Returns what the deformation
    /// compensation adds to the reference, Δx̂ = f̂/K (115)–(118) from x̂ at
    /// t (0 without the disturbance state).
    pub fn observe(
        &mut self,
        d: &mut Design,
        p: &Physical,
        y: [f64; 3],
        u_applied: f64,
        h: f64,
    ) -> f64 {
        if !self.started {
            self.start(y[0], y[1]);
        }
        // Δx̂ = f̂/K added to the reference (115)–(118), f̂ the total force.
        let deformation = if d.structure.disturbance {
            self.force(p) * d.compliance
        } else {
            0.0
        };
        let n = self.x_hat.len();
        let e = d.zoh.at(h);
        let (phi, gamma) = (e.view((0, 0), (n, n)), e.view((0, n), (n, 4)));
        self.inputs[0] = u_applied;
        for (j, yj) in y.iter().enumerate() {
            self.inputs[j + 1] = yj * Design::output_scale(j);
        }
        self.inputs[2] -= Mpa::from_pa(self.ple0);
        self.next.gemv(1.0, &phi, &self.x_hat, 0.0);
        self.next.gemv(1.0, &gamma, &self.inputs, 1.0);
        std::mem::swap(&mut self.x_hat, &mut self.next);
        deformation
    }

    /// After `observe`: the integrator (28) over h with anti-windup, then
    /// the command (34) for t + h, limited to ±u_max; `xr` the reference,
    /// `deformation` what `observe` returned, `xp` the measured xP at t.
    pub fn command(
        &mut self,
        d: &Design,
        xr: f64,
        deformation: f64,
        xp: f64,
        u_max: f64,
        h: f64,
    ) -> Command {
        let xr_eff = (xr + deformation) * LENGTH_SCALE;
        let l = &d.l_scaled;
        let feedback = |x_hat: &DVector<f64>, integral: f64| {
            let mut s = 0.0;
            for i in 0..8 {
                s += l[i] * x_hat[i];
            }
            -s - l[8] * integral + d.l0 * xr_eff
        };
        // ẋ9 = xr − y1 (the integrator row of K̄), exact for held inputs.
        let candidate = self.integral + h * (xr_eff - xp * LENGTH_SCALE);
        let unlimited = feedback(&self.x_hat, candidate);
        let pushes_out = (unlimited > u_max && candidate * -l[8] > self.integral * -l[8])
            || (unlimited < -u_max && candidate * -l[8] < self.integral * -l[8]);
        if !pushes_out {
            self.integral = candidate;
        }
        Command::limit(feedback(&self.x_hat, self.integral), u_max)
    }

    /// Bumpless transfer: the integrator is set so that (34) continues
    /// from the command `u_prev` of the controller that was active.
    pub fn take_over(&mut self, d: &Design, xr: f64, u_prev: f64) {
        let l = &d.l_scaled;
        if l[8] == 0.0 || !self.started {
            return;
        }
        let mut s = 0.0;
        for i in 0..8 {
            s += l[i] * self.x_hat[i];
        }
        self.integral = (-s + d.l0 * xr * LENGTH_SCALE - u_prev) / l[8];
    }

    pub fn save(&self) -> Vec<f64> {
        let mut v = self.x_hat.as_slice().to_vec();
        v.push(self.integral);
        v.push(self.ple0);
        v.push(self.started as u8 as f64);
        v
    }

    pub fn load(&mut self, s: &[f64]) -> Result<(), String> {
        let n = self.x_hat.len();
        if s.len() != n + 3 {
            return Err("LQG state has the wrong length".into());
        }
        self.x_hat.copy_from_slice(&s[..n]);
        self.integral = s[n];
        self.ple0 = s[n + 1];
        self.started = s[n + 2] != 0.0;
        Ok(())
    }
}

/// LQG as a control law (Fig. 7): the design, the state, and what the
/// step needs besides the inputs.
#[derive(Clone, Debug)]
pub struct LqgLaw {
    pub design: Design,
    pub state: Lqg,
    plant: Physical,
    pub u_max: f64,
    /// The dead band of the valve (the compensation's u_db).
    pub u_db: f64,
    /// Δx̂ = f̂/K of the last step (§6.2), m.
    pub deformation: f64,
}

impl LqgLaw {
    pub fn new(design: Design, plant: Physical, u_max: f64, u_db: f64) -> Self {
        let state = Lqg::new(design.n_observer());
        LqgLaw {
            design,
            state,
            plant,
            u_max,
            u_db,
            deformation: 0.0,
        }
    }

    /// f̂ (N) of the §6.2 observer (see `Lqg::force`).
    pub fn force(&self) -> f64 {
        self.state.force(&self.plant)
    }
}

impl ControlLaw for LqgLaw {
    /// The observer runs every step, also while an impact holds the valve
    /// closed (the integrator is held then: `step` does not run).
    fn track(&mut self, x: &Inputs, h: f64) {
        let opening = effective_opening(x.applied, self.u_db);
        let y = [x.xp, x.ple, x.al];
        self.deformation = self
            .state
            .observe(&mut self.design, &self.plant, y, opening, h);
    }

    fn step(&mut self, x: &Inputs, h: f64) -> Command {
        self.state
            .command(&self.design, x.xr, self.deformation, x.xp, self.u_max, h)
    }

    fn take_over(&mut self, x: &Inputs, previous: &Command) {
        self.state.take_over(&self.design, x.xr, previous.limited);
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

    fn design(structure: Structure) -> Design {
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

    /// The closed loop of the design and the linear model in continuous
    /// time (the observer exact): a unit step settles with zero error.
    #[test]
    fn step_has_zero_steady_state_error_on_the_model() {
        let mut d = design(Structure {
            use_al: false,
            disturbance: false,
        });
        let (a, bu, _, c, _) = scaled_state_space(&DEFAULT);
        let h = 1e-3;
        let (ad, bd) = plant_zoh(&a, &bu, h);
        let mut x = DVector::zeros(8);
        x[0] = 40.0;
        x[2] = 40.0;
        let mut ctrl = Lqg::new(8);
        let mut u = 0.0;
        for _ in 0..20_000 {
            let yv = &c * &x;
            let y = [
                yv[0] / LENGTH_SCALE,
                Mpa::to_pa(yv[1]),
                yv[2] / LENGTH_SCALE,
            ];
            let dx = ctrl.observe(&mut d, &DEFAULT, y, u, h);
            let cmd = ctrl.command(&d, 0.45, dx, y[0], 10.0, h);
            x = &ad * &x + &bd * u;
            u = cmd.limited;
        }
        assert!((x[0] - 45.0).abs() < 1e-6, "{}", x[0]);
        assert!((x[2] - 45.0).abs() < 1e-6, "{}", x[2]);
    }

    #[test]
    fn save_load_round_trip() {
        let mut d = design(Structure {
            use_al: true,
            disturbance: true,
        });
        let mut a = Lqg::new(9);
        for k in 0..10 {
            let dx = a.observe(&mut d, &DEFAULT, [0.4, 1e6 + k as f64, 0.1], 0.1, 1e-3);
            a.command(&d, 0.5, dx, 0.4, 0.9, 1e-3);
        }
        let mut b = Lqg::new(9);
        b.load(&a.save()).unwrap();
        assert_eq!(a.save(), b.save());
    }
}
