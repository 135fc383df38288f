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

use nalgebra::SVector;

use crate::rls::{Rls, RlsSettings};
use crate::state_variable_filter::StateVariableFilter;

/// Pressure scale of the pressure identifier: MPa.
pub const PRESSURE_SCALE: f64 = 1e-6;

/// The low-frequency model of the crane (23)(24), SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CraneModel {
    /// Velocity gain Kx (m/s per unit u).
    pub kx: f64,
    /// Resonance frequency ω0 (rad/s).
    pub w0: f64,
    /// Resonance damping ζ0.
    pub z0: f64,
    /// Pressure gain Kp1 (Pa·s per unit u).
    pub kp1: f64,
    /// Pressure gain Kp2 (Pa per unit u).
    pub kp2: f64,
}

impl CraneModel {
    /// θ of the pressure identifier (MPa): (a1, a2, b1, b2).
    pub fn pressure_theta(&self) -> SVector<f64, 4> {
        let a2 = self.w0 * self.w0;
        SVector::<f64, 4>::new(
            2.0 * self.z0 * self.w0,
            a2,
            a2 * self.kp1 * PRESSURE_SCALE,
            a2 * self.kp2 * PRESSURE_SCALE,
        )
    }

    /// The inverse mapping; `None` unless a2 > 0 (no resonance otherwise).
    pub fn from_pressure_theta(kx: f64, th: &SVector<f64, 4>) -> Option<CraneModel> {
        let (a1, a2, b1, b2) = (th[0], th[1], th[2], th[3]);
        if a2.is_nan() || a2 <= 0.0 {
            return None;
        }
        let w0 = a2.sqrt();
        Some(CraneModel {
            kx,
            w0,
            z0: a1 / (2.0 * w0),
            kp1: b1 / a2 / PRESSURE_SCALE,
            kp2: b2 / a2 / PRESSURE_SCALE,
        })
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
    pub model: CraneModel,
}

impl Identification {
    pub fn new(settings: RlsSettings, corners: FilterCorners, initial: CraneModel) -> Self {
        let t = settings.sampling_interval;
        Identification {
            settings,
            u_x: StateVariableFilter::new(corners.w_hx, corners.w_lx, t),
            xp: StateVariableFilter::new(corners.w_hx, corners.w_lx, t),
            position: Rls::new(&settings, SVector::<f64, 1>::new(initial.kx)),
            u_p: StateVariableFilter::new(corners.w_hp, corners.w_lp, t),
            ple: StateVariableFilter::new(corners.w_hp, corners.w_lp, t),
            pressure: Rls::new(&settings, initial.pressure_theta()),
            model: initial,
        }
    }

    /// One identification sample at interval T: the limited command `u`,
    /// the measurements `xp` (m) and `ple` (Pa). `frozen` sets a_t = 0 in
    /// both identifiers (the filters keep running).
    pub fn update(&mut self, u: f64, xp: f64, ple: f64, frozen: bool) {
        let ux = *self.u_x.update(u);
        let x = *self.xp.update(xp);
        // (23): ẋP,f = Kx u_f.
        self.position
            .update(&SVector::<f64, 1>::new(ux[0]), x[1], frozen);

        let up = *self.u_p.update(u);
        let p = *self.ple.update(ple * PRESSURE_SCALE);
        // (24): p̈_f = −a1 ṗ_f − a2 p_f + b1 u̇_f + b2 u_f.
        let phi = SVector::<f64, 4>::new(-p[1], -p[0], up[1], up[0]);
        self.pressure.update(&phi, p[2], frozen);

        let kx = self.position.theta[0];
        if let Some(m) = CraneModel::from_pressure_theta(kx, &self.pressure.theta) {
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
        self.model = CraneModel {
            kx: m[0],
            w0: m[1],
            z0: m[2],
            kp1: m[3],
            kp2: m[4],
        };
        Ok(())
    }

    const SAVED_LEN: usize = 5 + 5 + 6 + 6 + 1 + 1 + 2 + 4 + 16 + 2 + 5;
}

#[cfg(test)]
mod tests {
    use super::*;

    const NOMINAL: CraneModel = CraneModel {
        kx: 0.1556,
        w0: 20.55,
        z0: 0.069,
        kp1: 7.7e5,
        kp2: 7.0e4,
    };

    #[test]
    fn parameter_mapping_round_trips() {
        let th = NOMINAL.pressure_theta();
        let m = CraneModel::from_pressure_theta(NOMINAL.kx, &th).unwrap();
        for (a, b) in [
            (m.w0, NOMINAL.w0),
            (m.z0, NOMINAL.z0),
            (m.kp1, NOMINAL.kp1),
            (m.kp2, NOMINAL.kp2),
        ] {
            assert!((a - b).abs() <= 1e-12 * b.abs());
        }
        assert!(CraneModel::from_pressure_theta(1.0, &SVector::zeros()).is_none());
    }

    /// Exact simulation of the low-frequency models (23)(24) by small-step
    /// trapezoidal integration, sampled at T; the identifiers recover them.
    #[test]
    fn identifies_the_low_frequency_models() {
        let settings = RlsSettings {
            sampling_interval: 0.02,
            tau_id0: 1.0,
            x_min: 0.03,
        };
        let corners = FilterCorners {
            w_hp: 3.0,
            w_lp: 20.0,
            w_hx: 3.0,
            w_lx: 3.0,
        };
        let start = CraneModel {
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
