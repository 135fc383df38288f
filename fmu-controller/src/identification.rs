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

use nalgebra::SVector;

use crane_model::Mpa;

use crate::control_model::ControlModel;
use crate::rls::{Rls, RlsSettings};
use crate::state_variable_filter::StateVariableFilter;
use crate::valve_model::ValveModel;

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
            model: initial,
            valve: None,
            overlap: 0.0,
            large: f64::INFINITY,
            hold: 0.0,
            hold_left: 0.0,
        }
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

    /// One identification sample at interval T: the limited command `u`,
    /// the measurements `xp` (m) and `ple` (Pa). `frozen` sets a_t = 0 in
    /// both identifiers (the filters keep running). With a valve model its
    /// spool position replaces `u` in the pressure identifier.
    pub fn update(&mut self, u: f64, xp: f64, ple: f64, frozen: bool) {
        let frozen = frozen || self.hold_left > 0.0;
        let uv = self.valve.as_ref().map_or(u, |v| v.opening(self.overlap));
        // (23) is a model below ~3 rad/s: without a dead band the position
        // identifier takes the command itself (the valve model's spool puts
        // Kx_hat 5.2 % high at M2 = 3e4 on the linear plant). With one
        // (u_db > 0) it takes the valve model's opening beyond the overlap,
        // what moves the piston (the demo's final Kx_hat: +0.8 %, not +3.4 %;
        // the static opening of the command without the spool's lag gives
        // +3.3 % and -6.5 % in the nonlinear identification test).
        let ux_in = if self.overlap > 0.0 { uv } else { u };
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
        self.pressure.update(&phi, p[2], frozen);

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

    pub fn save(&self) -> Vec<f64> {
        let mut s = Vec::new();
        for f in [
            self.u_x.save(),
            self.xp.save(),
            self.u_p.save(),
            self.ple.save(),
        ] {
            s.extend(f);
        }
        s.extend(self.position.theta.iter());
        s.extend(self.position.p.iter());
        s.extend([
            self.position.forgetting_factor,
            self.position.dead_zone_factor,
        ]);
        s.extend(self.pressure.theta.iter());
        s.extend(self.pressure.p.iter());
        s.extend([
            self.pressure.forgetting_factor,
            self.pressure.dead_zone_factor,
        ]);
        let m = self.model;
        s.extend([m.kx, m.w0, m.z0, m.kp1, m.kp2]);
        s.extend(self.valve.as_ref().map_or([0.0; 3], ValveModel::save));
        s.extend([self.overlap, self.hold_left]);
        s
    }

    pub fn load(&mut self, s: &[f64]) -> Result<(), String> {
        if s.len() != Self::SAVED_LEN {
            return Err(format!(
                "identification state has {} numbers, expected {}",
                s.len(),
                Self::SAVED_LEN
            ));
        }
        let mut at = 0;
        let mut take = |n: usize| {
            at += n;
            &s[at - n..at]
        };
        self.u_x.load(take(5))?;
        self.xp.load(take(5))?;
        self.u_p.load(take(6))?;
        self.ple.load(take(6))?;
        self.position.theta.copy_from_slice(take(1));
        self.position.p.copy_from_slice(take(1));
        let f = take(2);
        (
            self.position.forgetting_factor,
            self.position.dead_zone_factor,
        ) = (f[0], f[1]);
        self.pressure.theta.copy_from_slice(take(4));
        self.pressure.p.copy_from_slice(take(16));
        let f = take(2);
        (
            self.pressure.forgetting_factor,
            self.pressure.dead_zone_factor,
        ) = (f[0], f[1]);
        let m = take(5);
        self.model = ControlModel {
            kx: m[0],
            w0: m[1],
            z0: m[2],
            kp1: m[3],
            kp2: m[4],
        };
        let v = take(3);
        if let Some(valve) = &mut self.valve {
            valve.load(v);
        }
        let h = take(2);
        (self.overlap, self.hold_left) = (h[0], h[1]);
        Ok(())
    }

    const SAVED_LEN: usize = 5 + 5 + 6 + 6 + 1 + 1 + 2 + 4 + 16 + 2 + 5 + 3 + 2;
}

#[cfg(test)]
mod tests {
    use super::*;

    const NOMINAL: ControlModel = ControlModel::NOMINAL;

    /// Exact simulation of the low-frequency models (23)(24) by small-step
    /// trapezoidal integration, sampled at T; the identifiers recover them.
    #[test]
    fn identifies_the_low_frequency_models() {
        let settings = RlsSettings::REPORT;
        let corners = FilterCorners::REPORT;
        let start = ControlModel {
            kx: 0.1,
            w0: 12.0,
            z0: 0.3,
            kp1: 3e5,
            kp2: 0.0,
        };
        let mut id = Identification::new(settings, corners, start);
        let m = NOMINAL;
        let (mut xp, mut p, mut dp) = (0.4, 0.0, 0.0);
        let dt = 1e-4;
        let mut g = crate::rls::tests::Seeded::new(11);
        let mut u = 0.0;
        let mut ud = 0.0;
        for k in 0..(40.0 / dt) as usize {
            if k % 2000 == 0 {
                u = 0.3 * g.next();
            }
            // u smoothed by a 50 rad/s first-order lag, so u̇ exists.
            let du = 50.0 * (u - ud);
            ud += dt * du;
            if k % 200 == 0 {
                id.update(ud, xp, p, false);
            }
            // (24): p'' = −2ζω p' − ω² p + ω² (Kp1 u' + Kp2 u)
            let ddp =
                -2.0 * m.z0 * m.w0 * dp - m.w0 * m.w0 * p + m.w0 * m.w0 * (m.kp1 * du + m.kp2 * ud);
            dp += dt * ddp;
            p += dt * dp;
            xp += dt * m.kx * ud;
        }
        let e = id.model;
        assert!((e.kx / m.kx - 1.0).abs() < 0.02, "{e:?}");
        assert!((e.w0 / m.w0 - 1.0).abs() < 0.02, "{e:?}");
        assert!((e.kp1 / m.kp1 - 1.0).abs() < 0.05, "{e:?}");
    }
}
