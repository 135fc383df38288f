//! The LQG controller of §3.1 at run time: the observer (38), the
//! integrator x9 (28) and the law (34), for a `Design`.
//!
//! Implementation (Fig. 7's structure): the integrator is the one state
//! that integrates the error; the observer runs on the input actually
//! applied, so only the integrator can wind up, and it is held while the
//! limit is active in the direction the error pushes (conditional
//! integration) — the integrator "handles saturation".
//!
//! "Applied" is the valve opening: the limited command after the
//! dead-band compensation, less the dead band u_db
//! (`actuator::effective_opening`), which is what the linear model's xV
//! stands for. Fed the limited command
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

use crane_model::{Mpa, Physical};
use fmu_core::{StateReader, StateWriter};
use nalgebra::DVector;

use super::{Design, FORCE_SCALE, LENGTH_SCALE};
use crate::actuator::{Command, effective_opening};
use crate::law::{ControlLaw, Inputs};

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
        let e = d.observer_discretization(h);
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
        let state = self.state_feedback(d);
        let feedback = |integral: f64| -state - l[8] * integral + d.l0 * xr_eff;
        // ẋ9 = xr − y1 (the integrator row of K̄), exact for held inputs.
        let candidate = self.integral + h * (xr_eff - xp * LENGTH_SCALE);
        let unlimited = feedback(candidate);
        let pushes_out = (unlimited > u_max && candidate * -l[8] > self.integral * -l[8])
            || (unlimited < -u_max && candidate * -l[8] < self.integral * -l[8]);
        if !pushes_out {
            self.integral = candidate;
        }
        Command::limit(feedback(self.integral), u_max)
    }

    /// Bumpless transfer: the integrator is set so that (34) continues
    /// from the command `u_prev` of the controller that was active.
    pub fn take_over(&mut self, d: &Design, xr: f64, u_prev: f64) {
        let l = &d.l_scaled;
        if l[8] == 0.0 || !self.started {
            return;
        }
        let s = self.state_feedback(d);
        self.integral = (-s + d.l0 * xr * LENGTH_SCALE - u_prev) / l[8];
    }

    /// Σ L̄_i x̂_i over the plant's 8 states (34), design units.
    fn state_feedback(&self, d: &Design) -> f64 {
        let mut s = 0.0;
        for i in 0..8 {
            s += d.l_scaled[i] * self.x_hat[i];
        }
        s
    }

    /// The dynamic state (FMU state).
    pub fn save(&self, w: &mut StateWriter) {
        w.reals("x_hat", self.x_hat.as_slice());
        w.real("integral", self.integral);
        w.real("pLe0", self.ple0);
        w.flag("started", self.started);
    }

    pub fn load(&mut self, r: &mut StateReader) -> Result<(), String> {
        let x_hat = r.reals_any("x_hat")?;
        if x_hat.len() != self.x_hat.len() {
            return Err(format!(
                "FMU state section lqg.x_hat: {} numbers where the observer has {}",
                x_hat.len(),
                self.x_hat.len()
            ));
        }
        if let Some(x) = x_hat.iter().find(|x| x.abs() > X_HAT_MAX) {
            return Err(format!(
                "x_hat holds {x}, beyond the stated |x_hat| <= {X_HAT_MAX} (design units)"
            ));
        }
        self.x_hat.copy_from_slice(&x_hat);
        self.integral = r.real("integral")?;
        self.ple0 = r.real("pLe0")?;
        self.started = r.flag("started")?;
        Ok(())
    }
}

/// The largest |x̂_i| a restored observer may hold, in design units (m,
/// m/s, MPa): a stated ceiling a million times beyond any crane's.
pub const X_HAT_MAX: f64 = 1e6;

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
    /// Discretized for the default step at once (at ExitInitializationMode),
    /// so a master stepping by it allocates nothing in its steps; another
    /// step size is discretized (and allocates) at its first step.
    pub fn new(mut design: Design, plant: Physical, u_max: f64, u_db: f64) -> Self {
        design.observer_discretization(crate::DEFAULT_STEP_SIZE);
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
mod tests {
    use super::*;
    use crate::lqg::Structure;
    use crate::lqg::scaled_state_space;
    use crate::lqg::tests::{DEFAULT, design, plant_zoh};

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
        let saved = |l: &Lqg| fmu_core::snapshot::to_bytes(|w| l.save(w));
        fmu_core::snapshot::from_bytes(&saved(&a), |r| b.load(r)).unwrap();
        assert_eq!(saved(&a), saved(&b));
    }
}
