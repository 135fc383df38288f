//! The PID-type controller with pressure feedback of the report §3.2,
//! eqs. (50)–(70): u = F1 (xr − F2 xP − F3 pLe), the integrator in F1 so
//! that the command limit and the anti-windup are handled in one place
//! (the dead-band compensation is the actuator's).
//!
//! Discretization at the communication step h: F2 and F3 by the
//! trapezoidal rule (bilinear), the integrator of F1 by forward Euler;
//! coefficients are recomputed every step from the current gains (cheap),
//! the filter states are kept, so gain changes do not jolt the command.

use fmu_core::{StateReader, StateWriter};

use crate::actuator::Command;
use crate::control_model::ControlModel;
use crate::law::{ControlLaw, Inputs};

/// Which measurement the damping feedback F3 uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Feedback {
    /// Effective load pressure pLe (report §3.2).
    Pressure,
    /// Load acceleration aL, the alternative "with comparable effect".
    Acceleration,
}

/// The design parameters of §3.2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Design {
    /// ωa: the closed position loop's natural frequency (rad/s).
    pub wa: f64,
    /// ζa: its damping; sets the overshoot alone (58).
    pub za: f64,
    /// ζ0e: the damping the feedback F3 gives the resonance (67)(68).
    pub z0e: f64,
    /// r: F3's band-pass corners ω31 = ω0/r and ω32 = ω0 r (r > 1).
    pub spread: f64,
    pub feedback: Feedback,
}

/// Gains and corner frequencies computed from a model and the design.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains {
    /// K1 = ωa/Kx (62)(63), per metre.
    pub k1: f64,
    /// K3 (69): m/Pa for pressure feedback, s² for acceleration feedback.
    pub k3: f64,
    pub wa: f64,
    /// ωI = ωa/(2ζa) (61).
    pub wi: f64,
    /// ω0 of the model, centre of F3.
    pub w0: f64,
    pub spread: f64,
}

impl Gains {
    /// (63): K1 = ωa/Kx. (69): K3 = 2(ζ0e − ζ0)/(ω0 K1 Kp1); with
    /// acceleration feedback Kp1 is replaced by Ka of (25), which at low
    /// frequency equals Kx (AL = s² XL ≈ s Kx U). ζ0 is clamped to [0, ζ0e].
    /// `None` unless Kx, ω0 and the gain of the fed-back signal are > 0.
    pub fn new(m: &ControlModel, d: &Design) -> Option<Gains> {
        let gain = match d.feedback {
            Feedback::Pressure => m.kp1,
            Feedback::Acceleration => m.kx,
        };
        if !(m.kx > 0.0 && m.w0 > 0.0 && gain > 0.0) {
            return None;
        }
        let k1 = d.wa / m.kx;
        let z0 = m.z0.clamp(0.0, d.z0e);
        Some(Gains {
            k1,
            k3: 2.0 * (d.z0e - z0) / (m.w0 * k1 * gain),
            wa: d.wa,
            wi: d.wa / (2.0 * d.za),
            w0: m.w0,
            spread: d.spread,
        })
    }
}

/// The states of F1 (integrator), F2 and F3.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PidType {
    /// The integral part of F1, in command units: I' = K1 ωa w.
    pub integral: f64,
    /// F2's low-pass state 1/(s/ωa + 1) xP and its last input.
    f2_state: f64,
    f2_in: f64,
    /// F3's band-pass state (q, q') and its last input.
    f3_state: [f64; 2],
    f3_in: f64,
    started: bool,
    /// The last value of xr − F2 xP − F3 y3.
    pub error: f64,
}

impl PidType {
    /// Advances F2 and F3 to the new samples (xP, y3 = pLe or aL) over h
    /// and returns w = xr − F2 xP − F3 y3. The first call starts at rest.
    pub fn filter(&mut self, g: &Gains, xr: f64, xp: f64, y3: f64, h: f64) -> f64 {
        if !self.started {
            self.started = true;
            self.f2_state = xp;
            self.f2_in = xp;
            self.f3_state = [y3, 0.0];
            self.f3_in = y3;
        } else {
            // F2 = (s/ωI + 1)/(s/ωa + 1) = L + (ωa/ωI)(1 − L), L = 1/(s/ωa + 1) (64).
            let c = h * g.wa / 2.0;
            self.f2_state = ((1.0 - c) * self.f2_state + c * (self.f2_in + xp)) / (1.0 + c);
            self.f2_in = xp;
            // F3 = K3 a s/(s²/ω0² + a s + 1), a = 1/ω31 + 1/ω32 (65): q'' + aω0² q' + ω0² q = ω0² v.
            let (w31, w32) = (g.w0 / g.spread, g.w0 * g.spread);
            let a = 1.0 / w31 + 1.0 / w32;
            let w2 = g.w0 * g.w0;
            let (k, d) = (w2, a * w2);
            // Trapezoid: (I − hA/2) z⁺ = (I + hA/2) z + h B/2 (v + v⁺), A = [[0,1],[−k,−d]].
            let hh = h / 2.0;
            let [q, dq] = self.f3_state;
            let r0 = q + hh * dq;
            let r1 = dq + hh * (-k * q - d * dq) + hh * w2 * (self.f3_in + y3);
            // Solve [[1, −hh], [hh k, 1 + hh d]] z⁺ = r.
            let det = 1.0 + hh * d + hh * hh * k;
            let dq1 = (r1 - hh * k * r0) / det;
            self.f3_state = [r0 + hh * dq1, dq1];
            self.f3_in = y3;
        }
        let f2 = self.f2_state + (g.wa / g.wi) * (self.f2_in - self.f2_state);
        let a = g.spread / g.w0 + 1.0 / (g.w0 * g.spread);
        let f3 = g.k3 * a * self.f3_state[1];
        self.error = xr - f2 - f3;
        self.error
    }

    /// F1 = K1 (ωa/s + 1) (62) on w, limited to |u| ≤ u_max. Anti-windup:
    /// the integral stops while the limit is active in the direction w
    /// pushes, and is itself held within ±u_max.
    pub fn command(&mut self, g: &Gains, u_max: f64, h: f64) -> Command {
        let w = self.error;
        let unlimited = g.k1 * w + self.integral;
        let pushes_out = (unlimited > u_max && w > 0.0) || (unlimited < -u_max && w < 0.0);
        if !pushes_out {
            self.integral = (self.integral + h * g.k1 * g.wa * w).clamp(-u_max, u_max);
        }
        Command::limit(unlimited, u_max)
    }

    /// Bumpless transfer: sets the integral so that F1 continues from the
    /// command `u_prev` of the controller that was active.
    pub fn take_over(&mut self, g: &Gains, u_prev: f64, u_max: f64) {
        self.integral = (u_prev - g.k1 * self.error).clamp(-u_max, u_max);
    }

    /// The dynamic state (FMU state).
    pub fn save(&self, w: &mut StateWriter) {
        w.real("integral", self.integral);
        w.reals("F2", &[self.f2_state, self.f2_in]);
        w.reals("F3", &[self.f3_state[0], self.f3_state[1], self.f3_in]);
        w.flag("started", self.started);
        w.real("error", self.error);
    }

    pub fn load(&mut self, r: &mut StateReader) -> Result<(), String> {
        self.integral = r.real("integral")?;
        // `command` keeps it within ±u_max, and u_max <= 1.
        if self.integral.abs() > 1.0 {
            return Err(format!(
                "FMU state section pid_type.integral: {} is beyond |u_max| <= 1",
                self.integral
            ));
        }
        [self.f2_state, self.f2_in] = r.reals("F2")?;
        let [a, b, f3_in] = r.reals("F3")?;
        (self.f3_state, self.f3_in) = ([a, b], f3_in);
        self.started = r.flag("started")?;
        self.error = r.real("error")?;
        Ok(())
    }
}

/// The PID type as a control law: the filters with the gains of the
/// current model (identified or given).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PidTypeLaw {
    pub filters: PidType,
    /// The last valid gains.
    pub gains: Gains,
    pub design: Design,
    pub u_max: f64,
}

impl PidTypeLaw {
    pub fn new(gains: Gains, design: Design, u_max: f64) -> Self {
        PidTypeLaw {
            filters: PidType::default(),
            gains,
            design,
            u_max,
        }
    }

    /// The gains (63)(69) of the model `m`; the last valid ones are kept
    /// when `m` gives none.
    /// Restored gains: those of the model `m`, as `update_gains` leaves
    /// them (when `m` gives none, those of an earlier model stand).
    pub fn check_gains(&self, m: &ControlModel) -> Result<(), String> {
        match Gains::new(m, &self.design) {
            Some(g) if g != self.gains => Err(format!(
                "FMU state section gains: {:?} are not the gains of the model, {g:?}",
                self.gains
            )),
            _ => Ok(()),
        }
    }

    pub fn update_gains(&mut self, m: &ControlModel) {
        if let Some(g) = Gains::new(m, &self.design) {
            self.gains = g;
        }
    }
}

impl ControlLaw for PidTypeLaw {
    /// F2 and F3 run whenever the PID type may take over, so a switch
    /// finds them settled.
    fn track(&mut self, x: &Inputs, h: f64) {
        let y3 = match self.design.feedback {
            Feedback::Pressure => x.ple,
            Feedback::Acceleration => x.al,
        };
        self.filters.filter(&self.gains, x.xr, x.xp, y3, h);
    }

    fn step(&mut self, _x: &Inputs, h: f64) -> Command {
        self.filters.command(&self.gains, self.u_max, h)
    }

    /// F1's integral continues the previous law's limited command.
    fn take_over(&mut self, _x: &Inputs, previous: &Command) {
        self.filters
            .take_over(&self.gains, previous.limited, self.u_max);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MODEL: ControlModel = ControlModel::NOMINAL;

    fn design() -> Design {
        Design {
            wa: 4.0,
            za: 0.8,
            z0e: 1.0,
            spread: 2.0,
            feedback: Feedback::Pressure,
        }
    }

    #[test]
    fn gains_follow_63_and_69() {
        let g = Gains::new(&MODEL, &design()).unwrap();
        assert!((g.k1 - 4.0 / 0.1556).abs() < 1e-12);
        let k3 = 2.0 * (1.0 - 0.069) / (20.55 * g.k1 * 7.7e5);
        assert!((g.k3 - k3).abs() < 1e-12 * k3);
        assert!((g.wi - 2.5).abs() < 1e-12);
        let mut bad = MODEL;
        bad.kx = 0.0;
        assert!(Gains::new(&bad, &design()).is_none());
    }

    /// F3 has gain K3 and zero phase at ω0: a sine at ω0 passes with gain K3.
    #[test]
    fn f3_is_k3_at_the_resonance() {
        let g = Gains::new(&MODEL, &design()).unwrap();
        let mut c = PidType::default();
        let h = 1e-4;
        let mut err: f64 = 0.0;
        for k in 0..200_000 {
            let t = k as f64 * h;
            let v = (MODEL.w0 * t).sin();
            let w = c.filter(&g, 0.0, 0.0, v, h);
            if t > 15.0 {
                err = err.max((-w - g.k3 * v).abs() / g.k3);
            }
        }
        assert!(err < 1e-3, "{err}");
    }

    /// The position loop with the integrator plant Kx/s is (58):
    /// (s/ωa + 1)/(s²/ωa² + 2ζa s/ωa + 1); with ζa = 1 this is 1/(s/ωa + 1).
    #[test]
    fn position_loop_on_integrator_is_58() {
        let d = Design {
            za: 1.0,
            ..design()
        };
        let mut m = MODEL;
        m.kp1 = 1e30; // no pressure feedback effect
        let g = Gains::new(&m, &d).unwrap();
        let mut c = PidType::default();
        let h = 1e-4;
        let mut xp = 0.0;
        let mut err: f64 = 0.0;
        for k in 0..50_000 {
            let t = k as f64 * h;
            c.filter(&g, 0.01, xp, 0.0, h);
            let u = c.command(&g, 1e9, h).limited;
            xp += h * m.kx * u;
            let exact = 0.01 * (1.0 - (-d.wa * (t + h)).exp());
            err = err.max((xp - exact).abs());
        }
        assert!(err < 1e-5, "{err}");
    }

    #[test]
    fn anti_windup_holds_integral_while_limited() {
        let g = Gains::new(&MODEL, &design()).unwrap();
        let mut c = PidType::default();
        c.filter(&g, 0.0, 0.0, 0.0, 1e-3);
        for _ in 0..1000 {
            c.filter(&g, 0.5, 0.0, 0.0, 1e-3);
            let u = c.command(&g, 0.8, 1e-3);
            assert!(u.is_limited && u.limited == 0.8);
        }
        assert_eq!(c.integral, 0.0);
    }

    #[test]
    fn take_over_is_bumpless() {
        let g = Gains::new(&MODEL, &design()).unwrap();
        let mut c = PidType::default();
        c.filter(&g, 0.051, 0.05, 0.0, 1e-3);
        c.take_over(&g, 0.3, 0.9);
        let u = c.command(&g, 0.9, 1e-3);
        assert!((u.limited - 0.3).abs() < 1e-12);
    }
}
