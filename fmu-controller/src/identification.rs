//! The two identifiers of the report §4.6, run in parallel on the same
//! limited command u:
//!
//! - u → xP with (23)/(93): ẋP,f = Kx u_f (low cutoff: the model holds at
//!   low frequency only). θ = Kx.
//! - u → pLe with (24)/(94): p̈_f = −a1 ṗ_f − a2 p_f + b1 u̇_f + b2 u_f,
//!   a1 = 2ζ0ω0, a2 = ω0², b1 = ω0² Kp1, b2 = ω0² Kp2.
//!
//! Scaling: u is the normalized valve command (|u| ≤ 1) and the pressure is
//! taken in MPa, so x_min (report: 0.03) is a small command amplitude and
//! the command regressors dominate trace P, as the report describes (§4.6).
//! The position stays in metres. Estimates leave this module in SI units.
//!
//! Two corrections make the closed-loop estimates match the plant:
//!
//! - The valve. (24) is the low-frequency model of the spool position
//!   xV → pLe; the valve (10) (ωv = 100 rad/s, ζv = 0.7) adds ~17° of lag at
//!   ω0 ≈ 20 rad/s, which a second-order fit absorbs into a biased ω0, ζ0 —
//!   the more, the more the closed loop reshapes the command's spectrum
//!   around ω0 (pressure feedback). With `wv_id > 0` the pressure identifier
//!   sees a model of the known valve (data sheet) driven by the command as the plant
//!   receives it: stepped at every communication step with exact zero-order
//!   hold and one step of computation delay (the controller's output is
//!   applied one step after it is computed), sampled at T. Sampling the
//!   spool model instead of the raw command also removes the error of
//!   reading a 1 ms staircase with jumps (reference steps) as samples at T.
//! - Frequency warping. The state-variable filters are discretized by the
//!   trapezoidal rule, so their derivative states are related by the
//!   bilinear operator s_w = (2/T)(z − 1)/(z + 1): the regression identifies
//!   H(s_w) ≈ G(jω) with s_w = j (2/T) tan(ωT/2), a resonance that appears
//!   at (2/T) tan(ω0 T/2) (+1.4 % at 20 rad/s, +4.4 % at 35 rad/s with
//!   T = 0.02 s). The poles of the fit are mapped back with the exact
//!   s = (2/T) atanh(s_w T/2) (z = e^{sT}).
//!
//! Two estimators of the pressure identifier's θ (the Enumeration
//! `identification`):
//!
//! - `report`: the report's RLS (83)–(90). Measurement noise on pLe is in
//!   the regressors −ṗ_f, −p_f as well as in p̈_f, so least squares is
//!   biased toward lower stiffness and damping (ω0 −9 … −23 % at a
//!   0.05 MPa pressure sensor, docs/findings.md).
//! - `iv` (default): recursive instrumental variables on the same
//!   state-variable filters, with the same forgetting (85), dead zone (86)
//!   and Γmax (89). The instruments are the regressors of an auxiliary
//!   model driven by the command alone, ζ = (−x̂'_f, −x̂_f, u̇_f, u_f) with
//!   x̂_f'' = −a1 x̂'_f − a2 x̂_f + b1 u̇_f + b2 u_f: the noise-free part of
//!   φ, correlated with it but not with the sensor noise. The auxiliary
//!   model's parameters are the report's RLS estimate, run beside the IV
//!   on the same regressors — the least-squares first stage of the IV4
//!   procedure (T. Söderström, P. Stoica, *Instrumental Variable Methods
//!   for System Identification*, Springer 1983) and of SRIVC. An auxiliary
//!   model fed back from the IV estimate itself was tried: started at the
//!   default ω0 = 20 rad/s on a plant at 29 rad/s, its lightly damped
//!   resonance sat on the wrong side of the plant's, the instruments were
//!   out of phase with the regressors and the estimate diverged (Kp1_hat
//!   −180 %); biased but never diverging, the least-squares model keeps
//!   the instruments in phase, and the noise bias it has only costs the
//!   IV some efficiency, not consistency. This is the IV–state-variable-filter method of Young (1970,
//!   1981) — the basis of the SRIVC/RIVC estimators, here with the report's
//!   fixed filters instead of the iteratively adapted prefilter 1/Â —
//!   in its recursive, symmetric-gain form: P. C. Young, *Recursive
//!   Estimation and Time-Series Analysis*, 2nd ed., Springer 2011; H.
//!   Garnier, L. Wang (eds.), *Identification of Continuous-time Models from
//!   Sampled Data*, Springer 2008, ch. 4 (Young) and ch. 5 (Garnier et al.).
//!   The auxiliary model is integrated by the trapezoidal rule like the
//!   filters, so its states obey the same bilinear relations and the
//!   instruments fit the warped θ exactly. The IV's prediction error is
//!   Huber-limited outside the transients of reference moves (`ErrorScale`),
//!   against unmeasured forces on the load. The position identifier's only
//!   regressor is the command itself, which is its own instrument: it is
//!   the same in both.
//!
//! Two choices of data, `iv` only (docs/model.md §4.4): the pressure
//! identifier samples the mean of the readings over T (`sample_mean`, the
//! anti-aliasing prefilter on its input and pLe alike), and both
//! identifiers learn on while the command is limited
//! (`Identification::learns_while_limited`): then the loop is open, and
//! after a load change that is when the plant rings at its new resonance.

use nalgebra::SVector;

use crane_model::Mpa;
use fmu_core::{StateReader, StateWriter};

use crate::control_model::ControlModel;
use crate::rls::{Rls, RlsSettings};
use crate::sample_mean::SampleMean;
use crate::sampler::Sampler;
use crate::state_variable_filter::StateVariableFilter;
use crate::valve_model::ValveModel;

/// The estimator of the pressure identifier (Enumeration `identification`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// The report's RLS (83)–(90).
    Report = 1,
    /// Recursive instrumental variables with an auxiliary model (module notes).
    Iv = 2,
}

/// The auxiliary model of the IV estimator: x̂'' = −a1 x̂' − a2 x̂ + w,
/// w = b1 u̇_f + b2 u_f, driven by the filtered command, trapezoidal rule
/// at the sampling interval T (the filters' rule), at the θ it is given
/// (the least-squares estimate).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct AuxiliaryModel {
    /// (x̂_f, x̂'_f).
    pub x: [f64; 2],
    /// The input w of the last sample.
    w: f64,
}

impl AuxiliaryModel {
    /// One sample at interval `t` with θ = (a1, a2, b1, b2) and the command's
    /// filter states (u_f, u̇_f). θ without a stable pair (a1, a2 ≤ 0) holds
    /// the model's state: the instruments stay bounded.
    pub fn update(&mut self, theta: &SVector<f64, 4>, u: f64, du: f64, t: f64) {
        let (a1, a2, b1, b2) = (theta[0], theta[1], theta[2], theta[3]);
        let w = b1 * du + b2 * u;
        if a1 > 0.0 && a2 > 0.0 {
            // (I − F T/2) x⁺ = (I + F T/2) x + T/2 g (w + w⁺), F = [[0, 1], [−a2, −a1]].
            let h = 0.5 * t;
            let [x, v] = self.x;
            let r0 = x + h * v;
            let r1 = v + h * (-a2 * x - a1 * v) + h * (self.w + w);
            let det = 1.0 + h * a1 + h * h * a2;
            self.x = [
                ((1.0 + h * a1) * r0 + h * r1) / det,
                (r1 - h * a2 * r0) / det,
            ];
        }
        self.w = w;
    }

    fn save(&self, w: &mut StateWriter) {
        w.reals("x", &self.x);
        w.real("w", self.w);
    }

    fn load(&mut self, r: &mut StateReader) -> Result<(), String> {
        (self.x, self.w) = (r.reals("x")?, r.real("w")?);
        Ok(())
    }
}

/// How a state writes "no reference seen yet": beyond any reference xr
/// (whose range is ±1e3 m).
const NO_REFERENCE: f64 = f64::MAX;

/// A running scale of the prediction error and Huber's limit on it
/// (`Method::Iv`): errors beyond `HUBER_C` times the scale enter the update
/// at that size, except within `OPEN_AFTER_REFERENCE` of a move of the
/// reference (commanded excitation, whose transient errors are legitimate
/// however large). An unmeasured force on the load (a pulse, a contact)
/// rings pLe with nothing in u to explain it. Measured, 50 kN for 50 ms at
/// 45 s on the linear plant (M2 = 6e4, noise-free, tests/test_closed_loop.py):
/// without the limit the IV ends at ω0_hat 35 rad/s, ζ0_hat 0.40, Kp1_hat
/// −53 %, and the adaptive loop damps the resonance less than P control
/// does; with it, at 10.4 rad/s, ζ0_hat 0.16, Kp1_hat +30 % (the report's
/// RLS: 8.9 rad/s, 0.13), and the loop damps it 5 times faster than P
/// control. A limit that is always on (no opening at reference moves) kept
/// ω0_hat at 20.1 there, but noise-free it also held back the reference
/// steps' transients (Kp1_hat −28 % at M2 = 1.2e5). The report's RLS beside
/// the IV (the auxiliary model) is left as the report has it. The
/// robustified criterion: L. Ljung, T. Söderström, *Theory and Practice of
/// Recursive Identification*, MIT Press 1983 (ρ(ε) of P. J. Huber, *Robust
/// Statistics*, Wiley 1981).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ErrorScale {
    /// The running mean square of the limited error (0: not started).
    pub s2: f64,
}

/// Huber's limit, in running RMS of the prediction error.
const HUBER_C: f64 = 3.0;
/// Time constant (s) of the running scale: long against the 50 ms of a
/// force pulse, short against the 10 s between reference steps.
const HUBER_TAU: f64 = 0.5;
/// How long after the reference moved the IV's errors pass unlimited (s):
/// the transient of a reference step (settling ~2 s) is commanded
/// excitation, however large its errors are against the quiet scale.
const OPEN_AFTER_REFERENCE: f64 = 3.0;

impl ErrorScale {
    /// The error as it enters the update; the scale follows the limited
    /// error with the weight `rate` per sample. `open`: the error passes
    /// unlimited (the reference moved: a commanded, known excitation).
    pub fn limit(&mut self, eps: f64, rate: f64, open: bool) -> f64 {
        if self.s2 <= 0.0 {
            self.s2 = eps * eps;
            return eps;
        }
        let c = HUBER_C * self.s2.sqrt();
        let e = if open { eps } else { eps.clamp(-c, c) };
        self.s2 += rate * (e * e - self.s2);
        e
    }
}

/// Filter corners of the two identifiers (rad/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilterCorners {
    pub w_hp: f64,
    pub w_lp: f64,
    pub w_hx: f64,
    pub w_lx: f64,
}

impl FilterCorners {
    /// The report's real-crane corners (§4.6): pressure identifier ωhp = 3,
    /// ωlp = 20; position identifier ωhx = ωlx = 3 rad/s (the FMU's defaults).
    pub const REPORT: FilterCorners = FilterCorners {
        w_hp: 3.0,
        w_lp: 20.0,
        w_hx: 3.0,
        w_lx: 3.0,
    };
}

/// The two RLS identifiers with their state-variable filters.
#[derive(Clone, Debug, PartialEq)]
pub struct Identification {
    pub settings: RlsSettings,
    /// Position identifier: filters of order n + 1 = 2 on u and xP.
    u_x: StateVariableFilter<2>,
    xp: StateVariableFilter<2>,
    pub position: Rls<1>,
    /// Pressure identifier: filters of order n + 1 = 3 on u and pLe.
    u_p: StateVariableFilter<3>,
    ple: StateVariableFilter<3>,
    pub pressure: Rls<4>,
    /// The pressure identifier's estimator and the IV's auxiliary model.
    pub method: Method,
    auxiliary: AuxiliaryModel,
    /// The report's RLS beside the IV (`Method::Iv`): the auxiliary model's parameters.
    pub least_squares: Rls<4>,
    /// The scale of the IV's prediction error.
    scale: ErrorScale,
    /// The reference of the last step and the time since it last moved (s).
    last_reference: f64,
    since_reference: f64,
    /// The last estimate with a2 > 0 (what the control law uses).
    pub model: ControlModel,
    /// The valve model whose spool position the pressure identifier sees
    /// (None: it sees the command).
    valve: Option<ValveModel>,
    /// The valve's overlap the valve model removes (the dead-band
    /// compensation's u_db, set with every step).
    overlap: f64,
    /// Freeze while |u| > `large` and for `hold` s after (see `advance_valve`).
    large: f64,
    hold: f64,
    /// Time left of the current hold (s).
    pub hold_left: f64,
    /// `Method::Iv`: the mean over T of the pressure identifier's readings
    /// (its input, pLe), what it samples.
    readings: SampleMean<2>,
    /// When the samples are due.
    pub sampler: Sampler,
}

impl Identification {
    pub fn new(settings: RlsSettings, corners: FilterCorners, initial: ControlModel) -> Self {
        let t = settings.sampling_interval;
        Identification {
            settings,
            u_x: StateVariableFilter::new(corners.w_hx, corners.w_lx, t),
            xp: StateVariableFilter::new(corners.w_hx, corners.w_lx, t),
            position: Rls::new(&settings, SVector::<f64, 1>::new(initial.kx)),
            u_p: StateVariableFilter::new(corners.w_hp, corners.w_lp, t),
            ple: StateVariableFilter::new(corners.w_hp, corners.w_lp, t),
            pressure: Rls::new(&settings, initial.pressure_theta(t)),
            method: Method::Iv,
            auxiliary: AuxiliaryModel::default(),
            least_squares: Rls::new(&settings, initial.pressure_theta(t)),
            scale: ErrorScale::default(),
            last_reference: f64::NAN,
            since_reference: 0.0,
            model: initial,
            valve: None,
            overlap: 0.0,
            large: f64::INFINITY,
            hold: 0.0,
            hold_left: 0.0,
            readings: SampleMean::default(),
            sampler: Sampler::new(t, 0.0),
        }
    }

    /// The first sample at `t0`, the experiment's start.
    pub fn starting_at(mut self, t0: f64) -> Self {
        self.sampler = Sampler::new(self.settings.sampling_interval, t0);
        self
    }

    /// The pressure identifier's estimator (see the module notes).
    pub fn with_method(mut self, method: Method) -> Self {
        self.method = method;
        self
    }

    /// Whether the identifiers learn while the command is limited: `iv`
    /// does, the report's RLS freezes (§4.5). The identifiers see the limited
    /// command, what the valve receives, so a limit the plant's valve follows
    /// leaves the data consistent with (23)(24); and while it is limited the
    /// command does not depend on the measurements: the loop is open, the
    /// instruments from the command are uncorrelated with the sensor noise,
    /// and these are the most informative samples of a step (the transient
    /// after a load change rings at the new resonance while the controller
    /// tuned for the old one holds the limit). Closed-loop data through a
    /// nonlinear (here: saturating) regulator are informative where linear
    /// feedback's may not be: L. Ljung, *System Identification: Theory for
    /// the User*, 2nd ed., Prentice Hall 1999, §13.4. A plant whose valve
    /// does not follow a large command (the nonlinear plant's pump and
    /// orifices) is frozen by `with_large_command_freeze` instead.
    pub fn learns_while_limited(&self) -> bool {
        self.method == Method::Iv
    }

    /// Identify through a model of the valve (see the module notes).
    pub fn with_valve(mut self, valve: Option<ValveModel>) -> Self {
        self.valve = valve;
        self
    }

    /// Freeze the identification while the limited command is larger than
    /// `large` in magnitude and for `hold` seconds after. With the valve far
    /// open the nonlinear plant in motion is another linear system than at
    /// rest (the orifice law at the pressure drop of the flow: measured ζ
    /// 0.14–0.22 and ω0 19.8–21.3 rad/s along the report's 0.2 m steps
    /// against 0.069 and 20.98 at rest); the hold lets the filters forget
    /// that segment (the high-pass at ωhp = 3 rad/s: ~1 s) before the
    /// identifiers learn again.
    pub fn with_large_command_freeze(mut self, large: f64, hold: f64) -> Self {
        self.large = if large > 0.0 { large } else { f64::INFINITY };
        self.hold = hold.max(0.0);
        self
    }

    /// Once per communication step h, the position reference: while it
    /// moved less than `OPEN_AFTER_REFERENCE` ago, the IV's errors pass
    /// unlimited (`ErrorScale`).
    pub fn note_reference(&mut self, xr: f64, h: f64) {
        if xr != self.last_reference {
            self.since_reference = 0.0;
        } else {
            self.since_reference += h;
        }
        self.last_reference = xr;
    }

    /// Once per communication step h, after the command of the step is
    /// known: `u` the limited command (what the control law asked for),
    /// `applied` the command the plant receives (dead-band compensated),
    /// `overlap` the dead band the compensation assumes (u_db). The valve
    /// model is driven by `applied` and its opening without the overlap is
    /// the identifiers' input; for u_db = 0 that is the spool position.
    pub fn advance_valve(&mut self, u: f64, applied: f64, overlap: f64, h: f64) {
        self.overlap = overlap;
        if let Some(v) = &mut self.valve {
            v.advance(applied, h);
        }
        if u.abs() > self.large {
            self.hold_left = self.hold;
        } else {
            self.hold_left = (self.hold_left - h).max(0.0);
        }
    }

    /// The identifiers' inputs and measurements at one reading: the
    /// position identifier's input, the pressure identifier's input, xP, pLe.
    fn readings_of(&self, u: f64, xp: f64, ple: f64) -> [f64; 4] {
        let uv = self.valve.as_ref().map_or(u, |v| v.opening(self.overlap));
        // (23) is a model below ~3 rad/s: without a dead band the position
        // identifier takes the command itself (the valve model's spool puts
        // Kx_hat 5.2 % high at M2 = 3e4 on the linear plant). With one
        // (u_db > 0) it takes the valve model's opening beyond the overlap,
        // what moves the piston (the demo's final Kx_hat: +0.8 %, not +3.4 %;
        // the static opening of the command without the spool's lag gives
        // +3.3 % and -6.5 % in the nonlinear identification test).
        let ux_in = if self.overlap > 0.0 { uv } else { u };
        [ux_in, uv, xp, ple]
    }

    /// Once per communication step, before the samples due in it: the
    /// limited command `u` and the measurements. With `Method::Iv` the
    /// pressure identifier samples the mean of its readings since its last
    /// sample (`sample_mean`); the report's RLS the readings of the
    /// sample's step. The position identifier takes the sample's readings in
    /// both: its regressor is the noise-free command, the sensor noise is in
    /// its output alone, where least squares averages it out, and the mean
    /// would put Kx_hat 1.2 % further from the plant (P control at M2 =
    /// 1.2e5, docs/findings.md).
    pub fn read(&mut self, u: f64, xp: f64, ple: f64) {
        if self.method == Method::Iv {
            let [_, uv, _, ple] = self.readings_of(u, xp, ple);
            self.readings.add([uv, ple]);
        }
    }

    /// One identification sample at interval T: the limited command `u`,
    /// the measurements `xp` (m) and `ple` (Pa). `frozen` sets a_t = 0 in
    /// both identifiers (the filters keep running). With a valve model its
    /// spool position replaces `u` in the pressure identifier.
    pub fn update(&mut self, u: f64, xp: f64, ple: f64, frozen: bool) {
        let frozen = frozen || self.hold_left > 0.0;
        let [ux_in, uv, xp, ple] = self.readings_of(u, xp, ple);
        let [uv, ple] = if self.method == Method::Iv {
            self.readings.take([uv, ple])
        } else {
            [uv, ple]
        };
        let ux = *self.u_x.update(ux_in);
        let x = *self.xp.update(xp);
        // (23): ẋP,f = Kx u_f.
        self.position
            .update(&SVector::<f64, 1>::new(ux[0]), x[1], frozen);

        let up = *self.u_p.update(uv);
        let p = *self.ple.update(Mpa::from_pa(ple));
        // (24): p̈_f = −a1 ṗ_f − a2 p_f + b1 u̇_f + b2 u_f.
        let phi = SVector::<f64, 4>::new(-p[1], -p[0], up[1], up[0]);
        let before = self.pressure.theta;
        match self.method {
            Method::Report => {
                self.pressure.update(&phi, p[2], frozen);
            }
            Method::Iv => {
                let t = self.settings.sampling_interval;
                self.auxiliary
                    .update(&self.least_squares.theta, up[0], up[1], t);
                self.least_squares.update(&phi, p[2], frozen);
                let [x, dx] = self.auxiliary.x;
                let zeta = SVector::<f64, 4>::new(-dx, -x, up[1], up[0]);
                // The IV's prediction error enters limited (`ErrorScale`).
                let fit = phi.dot(&self.pressure.theta);
                let rate = if frozen { 0.0 } else { t / HUBER_TAU };
                let open = self.since_reference < OPEN_AFTER_REFERENCE;
                let y = fit + self.scale.limit(p[2] - fit, rate, open);
                self.pressure.update_iv(&phi, &zeta, y, frozen);
                // An IV estimate that is no crane — no stable resonance pair,
                // or Kp1 ≤ 0, which gives no gains (69) — restarts from the
                // least-squares one: instruments out of phase with the
                // regressors (an auxiliary model still far from the plant)
                // can carry the IV away, and the model it left would never
                // be updated again (`from_pressure_theta` needs a2 > 0).
                let th = &self.pressure.theta;
                if !(th[0] > 0.0 && th[1] > 0.0 && th[2] > 0.0) {
                    self.pressure.theta = self.least_squares.theta;
                }
            }
        }

        let kx = self.position.theta[0];
        let t = self.settings.sampling_interval;
        // An unchanged θ (frozen) keeps the model bit for bit (the warping
        // round trip is exact only to rounding).
        if self.pressure.theta == before {
            self.model.kx = kx;
        } else if let Some(m) = ControlModel::from_pressure_theta(kx, &self.pressure.theta, t) {
            self.model = m;
        } else {
            self.model.kx = kx;
        }
    }

    /// The dynamic state (FMU state), a section per part.
    pub fn save(&self, w: &mut StateWriter) {
        w.part("u_x", |w| self.u_x.save(w));
        w.part("xp", |w| self.xp.save(w));
        w.part("u_p", |w| self.u_p.save(w));
        w.part("pLe", |w| self.ple.save(w));
        w.part("position", |w| self.position.save(w));
        w.part("pressure", |w| self.pressure.save(w));
        let m = self.model;
        w.reals("model", &[m.kx, m.w0, m.z0, m.kp1, m.kp2]);
        if let Some(v) = &self.valve {
            w.part("valve", |w| v.save(w));
        }
        w.real("overlap", self.overlap);
        w.real("hold_left", self.hold_left);
        w.part("auxiliary", |w| self.auxiliary.save(w));
        w.part("least_squares", |w| self.least_squares.save(w));
        w.real("error_scale", self.scale.s2);
        // No reference seen yet (NaN) is written as NO_REFERENCE: a state
        // holds finite numbers only.
        let last = match self.last_reference.is_nan() {
            true => NO_REFERENCE,
            false => self.last_reference,
        };
        w.reals("reference", &[last, self.since_reference]);
        w.part("readings", |w| self.readings.save(w));
        self.sampler.save(w);
    }

    /// Restores `save`'s sections into identification built from the same
    /// parameters; the model's w0 must be > 0 (an estimate with a2 > 0).
    pub fn load(&mut self, r: &mut StateReader) -> Result<(), String> {
        r.part("u_x", |r| self.u_x.load(r))?;
        r.part("xp", |r| self.xp.load(r))?;
        r.part("u_p", |r| self.u_p.load(r))?;
        r.part("pLe", |r| self.ple.load(r))?;
        r.part("position", |r| self.position.load(r))?;
        r.part("pressure", |r| self.pressure.load(r))?;
        let [kx, w0, z0, kp1, kp2] = r.reals("model")?;
        if w0 <= 0.0 {
            return Err(format!(
                "FMU state section identification.model: w0 = {w0} must be > 0"
            ));
        }
        self.model = ControlModel {
            kx,
            w0,
            z0,
            kp1,
            kp2,
        };
        if let Some(valve) = &mut self.valve {
            r.part("valve", |r| valve.load(r))?;
        }
        self.overlap = r.real("overlap")?;
        self.hold_left = r.real("hold_left")?;
        if !(0.0..=self.hold).contains(&self.hold_left) {
            return Err(format!(
                "hold_left = {} s is not within the hold [0, {}] s",
                self.hold_left, self.hold
            ));
        }
        r.part("auxiliary", |r| self.auxiliary.load(r))?;
        r.part("least_squares", |r| self.least_squares.load(r))?;
        self.scale.s2 = r.real("error_scale")?;
        let [last, since] = r.reals("reference")?;
        if since < 0.0 {
            return Err(format!("reference: {since} s since its last move is < 0"));
        }
        self.last_reference = if last == NO_REFERENCE { f64::NAN } else { last };
        self.since_reference = since;
        r.part("readings", |r| self.readings.load(r))?;
        self.sampler.load(r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const NOMINAL: ControlModel = ControlModel::NOMINAL;

    /// Exact simulation of the low-frequency models (23)(24) by small-step
    /// trapezoidal integration, sampled at T, with white noise of standard
    /// deviation `sigma` (Pa) on each pressure sample; the model the
    /// identification ends with.
    fn identify_simulated(
        method: Method,
        amplitude: f64,
        sigma: f64,
        seconds: f64,
    ) -> ControlModel {
        let settings = RlsSettings::REPORT;
        let corners = FilterCorners::REPORT;
        let start = ControlModel {
            kx: 0.1,
            w0: 12.0,
            z0: 0.3,
            kp1: 3e5,
            kp2: 0.0,
        };
        let mut id = Identification::new(settings, corners, start).with_method(method);
        let m = NOMINAL;
        let (mut xp, mut p, mut dp) = (0.4, 0.0, 0.0);
        let dt = 1e-4;
        let mut g = crate::rls::tests::Seeded::new(11);
        let mut n = crate::rls::tests::Seeded::new(5);
        let mut u = 0.0;
        let mut ud = 0.0;
        for k in 0..(seconds / dt) as usize {
            if k % 2000 == 0 {
                u = amplitude * g.next();
            }
            // u smoothed by a 50 rad/s first-order lag, so u̇ exists.
            let du = 50.0 * (u - ud);
            ud += dt * du;
            if k % 200 == 0 {
                // Uniform in [-1, 1) has variance 1/3.
                let v = sigma * 3f64.sqrt() * n.next();
                id.update(ud, xp, p + v, false);
            }
            // (24): p'' = −2ζω p' − ω² p + ω² (Kp1 u' + Kp2 u)
            let ddp =
                -2.0 * m.z0 * m.w0 * dp - m.w0 * m.w0 * p + m.w0 * m.w0 * (m.kp1 * du + m.kp2 * ud);
            dp += dt * ddp;
            p += dt * dp;
            xp += dt * m.kx * ud;
        }
        id.model
    }

    #[test]
    fn identifies_the_low_frequency_models() {
        let m = NOMINAL;
        for method in [Method::Report, Method::Iv] {
            let e = identify_simulated(method, 0.3, 0.0, 40.0);
            assert!((e.kx / m.kx - 1.0).abs() < 0.02, "{method:?} {e:?}");
            assert!((e.w0 / m.w0 - 1.0).abs() < 0.02, "{method:?} {e:?}");
            assert!((e.kp1 / m.kp1 - 1.0).abs() < 0.05, "{method:?} {e:?}");
        }
    }

    /// White noise on the pressure samples, 0.6 MPa against commands of
    /// ±0.05 (a signal-to-noise ratio where least squares is ~6 % low; the
    /// closed loop's with a 0.05 MPa sensor is similar, docs/findings.md):
    /// least squares is biased toward a lower resonance, the instrumental
    /// variables are not (noise-free both end at 20.59 rad/s).
    #[test]
    fn iv_is_unbiased_under_pressure_noise_where_least_squares_is_not() {
        let m = NOMINAL;
        // Averaged over the last 20 s, so the comparison is of the bias,
        // not of the estimates' variance.
        let mean = |method| {
            let n = 8;
            (0..n)
                .map(|k| identify_simulated(method, 0.05, 6e5, 40.0 + 2.5 * k as f64).w0)
                .sum::<f64>()
                / n as f64
        };
        let (ls, iv) = (mean(Method::Report), mean(Method::Iv));
        assert!(ls / m.w0 - 1.0 < -0.04, "least squares: w0 {ls}");
        assert!((iv / m.w0 - 1.0).abs() < 0.02, "iv: w0 {iv}");
    }

    /// Huber's limit: an error far beyond the running RMS enters at
    /// HUBER_C times it, unless the reference just moved; the scale follows.
    #[test]
    fn error_scale_limits_outliers_except_after_reference_moves() {
        let mut e = ErrorScale::default();
        assert_eq!(e.limit(1.0, 0.04, false), 1.0); // the first error starts the scale
        for _ in 0..200 {
            e.limit(1.0, 0.04, false);
        }
        assert_eq!(e.limit(100.0, 0.04, false), HUBER_C);
        assert_eq!(e.limit(-100.0, 0.0, false), -e.s2.sqrt() * HUBER_C);
        assert_eq!(e.limit(100.0, 0.04, true), 100.0);
        // The reference's clock: open for OPEN_AFTER_REFERENCE after a move.
        let mut id = Identification::new(RlsSettings::REPORT, FilterCorners::REPORT, NOMINAL);
        id.note_reference(0.4, 1e-3);
        for _ in 0..((OPEN_AFTER_REFERENCE + 0.1) / 1e-3) as usize {
            id.note_reference(0.4, 1e-3);
        }
        assert!(id.since_reference > OPEN_AFTER_REFERENCE);
        id.note_reference(0.5, 1e-3);
        assert_eq!(id.since_reference, 0.0);
    }
}
