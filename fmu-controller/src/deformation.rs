//! Deformation compensation, report §6, eqs. (95)–(118): the arm deflects by
//! Δx = xP − xL (95) under a static load; in steady state K Δx = f (96) =
//! A1 pLe (97), so Δx̂ = A1 pLe/K (98). K is not known: identify
//!
//! ```text
//! G_xp(s) = PLe(s)/XP(s) = (Ka s² + Kb s)/(s²/ωmt² + 2ζmt s/ωmt + 1)   (109)
//! ```
//!
//! with Ka = M2/A1, K = ωmt² (M1 + M2) (110)(111) and Kpx = K/A1 ≈ Ka ωmt²
//! (114), so Δx̂ = pLe/Kpx; low-pass it (≈ 3 rad/s, an order of magnitude
//! below the resonance) and add it to the piston reference so the load
//! tip lands where xr asks.
//!
//! The identifier reuses the report's building blocks (§4.5): the same
//! state-variable filters on xP and pLe (order 3: the filtered signal and
//! two derivatives) and the RLS with adjustable forgetting factor. Times
//! the denominator, (109) is the continuous-time regression
//!
//! ```text
//! p̈_f = −a1 ṗ_f − a2 p_f + b0 ẍ_f + b1 ẋ_f,
//! a1 = 2ζmt ωmt, a2 = ωmt², b0 = Ka ωmt² = Kpx, b1 = Kb ωmt²,
//! ```
//!
//! so Kpx (114) is b0 itself. Pressure in MPa, as in the other identifiers.
//!
//! The §6.2 state-space form (the disturbance force as an observer state)
//! lives in `lqg.rs`.

use fmu_core::{StateReader, StateWriter};
use nalgebra::SVector;

use crate::rls::{Rls, RlsSettings};
use crate::state_variable_filter::StateVariableFilter;
use crane_model::{Mpa, Physical};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeformationSettings {
    /// Add Δx̂ to the piston reference.
    pub enabled: bool,
    /// Corner of the low-pass on Δx̂ (rad/s).
    pub w_lp: f64,
    /// High-pass and low-pass corners of the G_xp identifier's filters (rad/s).
    pub w_hd: f64,
    pub w_ld: f64,
}

/// The G_xp identifier (109) and the filtered deformation estimate (98).
#[derive(Clone, Debug, PartialEq)]
pub struct Deformation {
    xp: StateVariableFilter<3>,
    ple: StateVariableFilter<3>,
    pub rls: Rls<4>,
    /// Kpx (114) in Pa/m, the last positive estimate.
    pub kpx: f64,
    /// Δx̂ low-pass filtered (m).
    pub filtered: f64,
    started: bool,
}

impl Deformation {
    /// θ0 from the given plant parameters: ωmt² = K/(M1 + M2) (111),
    /// 2ζmt ωmt = B/M2, Kpx = K/A1 (114), Kb ≈ Bp/A1.
    pub fn new(s: &DeformationSettings, rls: &RlsSettings, p: &Physical) -> Self {
        let t = rls.sampling_interval;
        let w2 = p.k / (p.m1 + p.m2);
        let kpx = p.k / p.a1;
        let theta0 = SVector::<f64, 4>::new(
            p.b / p.m2,
            w2,
            Mpa::from_pa(kpx),
            Mpa::from_pa(w2 * p.bp / p.a1),
        );
        Deformation {
            xp: StateVariableFilter::new(s.w_hd, s.w_ld, t),
            ple: StateVariableFilter::new(s.w_hd, s.w_ld, t),
            rls: Rls::new(rls, theta0),
            kpx,
            filtered: 0.0,
            started: false,
        }
    }

    /// One identification sample (interval T) of xP (m) and pLe (Pa).
    pub fn identify(&mut self, xp: f64, ple: f64, frozen: bool) {
        let x = *self.xp.update(xp);
        let p = *self.ple.update(Mpa::from_pa(ple));
        // p̈_f = −a1 ṗ_f − a2 p_f + b0 ẍ_f + b1 ẋ_f  ((109) times its denominator).
        let phi = SVector::<f64, 4>::new(-p[1], -p[0], x[2], x[1]);
        self.rls.update(&phi, p[2], frozen);
        let b0 = Mpa::to_pa(self.rls.theta[2]);
        if b0.is_finite() && b0 > 0.0 {
            self.kpx = b0; // (114)
        }
    }

    /// Δx̂ = pLe/Kpx (98)(114), low-passed at `w_lp` over the step h
    /// (exact for the held input). Returns the filtered estimate.
    pub fn estimate(&mut self, ple: f64, w_lp: f64, h: f64) -> f64 {
        let raw = ple / self.kpx;
        if !self.started {
            self.started = true;
            self.filtered = raw;
        } else {
            self.filtered += (1.0 - (-w_lp * h).exp()) * (raw - self.filtered);
        }
        self.filtered
    }

    /// The dynamic state (FMU state).
    pub fn save(&self, w: &mut StateWriter) {
        w.part("xp", |w| self.xp.save(w));
        w.part("pLe", |w| self.ple.save(w));
        w.part("G_xp", |w| self.rls.save(w));
        w.real("Kpx", self.kpx);
        w.real("filtered", self.filtered);
        w.flag("started", self.started);
    }

    pub fn load(&mut self, r: &mut StateReader) -> Result<(), String> {
        r.part("xp", |r| self.xp.load(r))?;
        r.part("pLe", |r| self.ple.load(r))?;
        r.part("G_xp", |r| self.rls.load(r))?;
        self.kpx = r.real("Kpx")?;
        self.filtered = r.real("filtered")?;
        self.started = r.flag("started")?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DEFAULT: Physical = Physical::DEFAULT;

    /// On the linear model (simulated with its own state space), the
    /// identifier converges to Kpx = K/A1 within 10 %: (109) is the M1 ≪ M2,
    /// B s ≪ K approximation of the exact ratio
    /// [M1 s² + Bp s + (B s + K) M2 s²/(M2 s² + B s + K)]/A1, and the fit
    /// over the filters' band lands ≈ 7 % above K/A1.
    #[test]
    fn identifies_kpx_on_the_linear_model() {
        let p = DEFAULT;
        let s = DeformationSettings {
            enabled: true,
            w_lp: 3.0,
            w_hd: 3.0,
            w_ld: 20.0,
        };
        let rls = RlsSettings::REPORT;
        // Start far off: Kpx and ω twice the truth.
        let mut wrong = p;
        wrong.k *= 2.0;
        let mut d = Deformation::new(&s, &rls, &wrong);
        let (a, bu, _, c, _) = crate::lqg::scaled_state_space(&p);
        let (ad, bd) = crate::lqg::tests::plant_zoh(&a, &bu, 1e-3);
        let mut x = nalgebra::DVector::zeros(8);
        let mut g = crate::care::tests::Lcg::new(3);
        let mut u = 0.0;
        for k in 0..60_000 {
            if k % 100 == 0 {
                u = 0.3 * g.next();
            }
            x = &ad * &x + &bd * u;
            if k % 20 == 0 {
                let y = &c * &x;
                d.identify(y[0] / 100.0, Mpa::to_pa(y[1]), false);
            }
        }
        let kpx = p.k / p.a1;
        assert!((d.kpx - kpx).abs() < 0.1 * kpx, "{} vs {kpx}", d.kpx);
    }
}
