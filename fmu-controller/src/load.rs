//! The load estimate: the lumped load M2, learnt on line from the load's
//! force balance (2) in free motion, with its uncertainty (docs/model.md §9).
//!
//! Equation (1) gives the spring's force on the piston from what is
//! measured, y = A1 pLe − Bp ẋP − M1 ẍP, and (2) with the static load and
//! no contact says y = M2 ẍL + F, F the static force. (M2, F) is fitted by
//! a Kalman filter on the regression y = (aL, 1)·(M2, F): the operator's M2
//! is its prior, with the standard deviation `M2_prior_std` times M2; F
//! starts at the first sample. The filter forgets with the memory
//! `M2_memory` while the load accelerates (and only then: at rest M2 is not
//! seen, so it is not forgotten either), so a load picked or dropped is
//! learnt anew within that much motion; at rest only F is fitted, with the
//! memory of the static-force tracker.
//!
//! The fit learns from samples DELAY old, and the samples not yet learnt
//! from are dropped when an impact latches: a contact's onset, which looks
//! like the load getting lighter until the detection sees it, never
//! reaches the estimate (detection takes at most 30 ms after the force
//! passes F_min; the delay is longer).

use fmu_core::{StateReader, StateWriter};
use modeldesc::Num;

/// Default of `M2_min` (kg): the lightest load the crane carries.
pub const DEFAULT_MIN: f64 = 2e4;
/// Default of `M2_max` (kg): the heaviest load the crane carries.
pub const DEFAULT_MAX: f64 = 2.4e5;
/// Default of `M2_prior_std`: the operator's M2 is known to ±50 %.
pub const DEFAULT_PRIOR_STD: f64 = 0.5;
/// Default of `M2_memory` (s of accelerating motion).
pub const DEFAULT_MEMORY: f64 = 0.5;
/// A sample teaches the estimate when |aL| (filtered) exceeds this many
/// standard deviations of its noise: below, it is noise, which would bias
/// the fit towards 0 (errors in the regressor).
pub const EXCITATION_SIGMAS: f64 = 3.0;
/// The estimate's confidence bounds, in standard deviations.
pub const CONFIDENCE_SIGMAS: f64 = 3.0;
/// The ceilings of a restored sample and static force: forces (N) and
/// accelerations (m/s²) no crane reaches.
pub const MAX_FORCE: f64 = 1e12;
pub const MAX_ACCELERATION: f64 = 1e6;
/// How old a sample is when the fit learns from it (s).
pub const DELAY: f64 = 0.05;
/// The most samples the delay holds (DELAY at steps down to 0.1 ms).
pub const PENDING: usize = 512;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoadSettings {
    /// The operator's M2 (kg): the prior.
    pub prior: f64,
    /// The prior's relative standard deviation.
    pub prior_std: f64,
    /// The range of loads the crane carries (kg).
    pub min: f64,
    pub max: f64,
    /// The estimate's memory (s of accelerating motion).
    pub memory: f64,
}

impl LoadSettings {
    /// The prior's variance (kg²).
    fn prior_variance(&self) -> f64 {
        (self.prior_std * self.prior).powi(2)
    }

    /// Checks the settings together; the message names the parameter.
    pub fn check(&self) -> Result<(), String> {
        if self.min >= self.max {
            return Err(format!(
                "M2_min = {} kg is out of range: must be < M2_max = {} kg",
                Num(self.min),
                Num(self.max)
            ));
        }
        if !(self.min..=self.max).contains(&self.prior) {
            return Err(format!(
                "M2 = {} kg is out of range: the prior load must lie within [M2_min, M2_max] = [{}, {}] kg",
                Num(self.prior),
                Num(self.min),
                Num(self.max)
            ));
        }
        Ok(())
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoadEstimate {
    /// The estimate M̂2 (kg).
    pub m2: f64,
    /// The static force F̂ (N).
    pub f: f64,
    /// The covariance of (M̂2, F̂): [P_MM, P_MF, P_FF] (kg², kg N, N²).
    pub p: [f64; 3],
    /// Whether F̂ has its first sample.
    started: bool,
    /// The samples (y, aL) not yet learnt from, oldest first from `head`.
    pending: [(f64, f64); PENDING],
    head: usize,
    len: usize,
}

impl LoadEstimate {
    /// The prior: the operator's M2 and its variance.
    pub fn new(s: &LoadSettings) -> Self {
        LoadEstimate {
            m2: s.prior,
            f: 0.0,
            p: [s.prior_variance(), 0.0, 0.0],
            started: false,
            pending: [(0.0, 0.0); PENDING],
            head: 0,
            len: 0,
        }
    }

    /// Drops the samples not yet learnt from (an impact latched).
    pub fn discard_pending(&mut self) {
        self.len = 0;
    }

    /// Queues the sample (y, aL) taken now with the step h; returns the one
    /// DELAY old, to learn from, once the queue holds that much.
    fn delayed(&mut self, sample: (f64, f64), h: f64) -> Option<(f64, f64)> {
        let steps = ((DELAY / h).round() as usize).clamp(1, PENDING - 1);
        let tail = (self.head + self.len) % PENDING;
        self.pending[tail] = sample;
        self.len += 1;
        let mut out = None;
        while self.len > steps {
            out = Some(self.pending[self.head]);
            self.head = (self.head + 1) % PENDING;
            self.len -= 1;
        }
        out
    }

    /// The standard deviation of M̂2 (kg).
    pub fn std(&self) -> f64 {
        self.p[0].sqrt()
    }

    /// The upper confidence bound, within the range (kg).
    pub fn upper(&self, s: &LoadSettings) -> f64 {
        (self.m2 + CONFIDENCE_SIGMAS * self.std()).min(s.max)
    }

    /// One sample of y (N) against the filtered aL (m/s²), with the variance
    /// r (N²) of y's noise per independent sample; sigma_a is the standard
    /// deviation of the filtered aL's noise, h the step (s), w_static the
    /// static-force tracker's corner (rad/s).
    #[allow(clippy::too_many_arguments)]
    pub fn update(
        &mut self,
        s: &LoadSettings,
        y: f64,
        a: f64,
        r: f64,
        sigma_a: f64,
        w_static: f64,
        h: f64,
    ) {
        if !(y.is_finite() && a.is_finite()) {
            return;
        }
        let Some((y, a)) = self.delayed((y, a), h) else {
            return;
        };
        let excited = a.abs() > EXCITATION_SIGMAS * sigma_a;
        if !self.started {
            // F̂ from the first sample, as uncertain as M2's prior makes it.
            let a = if excited { a } else { 0.0 };
            self.f = y - self.m2 * a;
            self.p = [self.p[0], -a * self.p[0], r + a * a * self.p[0]];
            self.started = true;
            return;
        }
        let [pmm, pmf, pff] = self.p;
        // Forgetting: in both parameters while the load accelerates
        // (λ = 1 − h/memory), bounded so M̂2 never knows less than the prior;
        // at rest only in F (λ_F = exp(−w_static h)), and aL counts as 0
        // (its noise would bias M̂2 towards 0: errors in the regressor).
        let (p, phi_a) = if excited {
            let lambda = 1.0 - (h / s.memory).min(0.5);
            let scale = (1.0 / lambda)
                .min(s.prior_variance() / pmm.max(1e-300))
                .max(1.0);
            ([pmm * scale, pmf * scale, pff * scale], a)
        } else {
            let lambda_f = (-w_static * h).exp();
            ([pmm, pmf, pff / lambda_f], 0.0)
        };
        // The update with φ = (aL, 1).
        let pphi = [p[0] * phi_a + p[1], p[1] * phi_a + p[2]];
        let sv = r.max(1e-12) + phi_a * pphi[0] + pphi[1];
        let gain = [pphi[0] / sv, pphi[1] / sv];
        let innovation = y - self.m2 * phi_a - self.f;
        self.m2 = (self.m2 + gain[0] * innovation).clamp(s.min, s.max);
        self.f += gain[1] * innovation;
        self.p = [
            p[0] - gain[0] * pphi[0],
            p[1] - gain[0] * pphi[1],
            p[2] - gain[1] * pphi[1],
        ];
    }

    pub fn save(&self, w: &mut StateWriter) {
        w.reals("load", &[self.m2, self.f]);
        w.reals("covariance", &self.p);
        w.flag("started", self.started);
        let queued: Vec<f64> = (0..self.len)
            .flat_map(|i| {
                let (y, a) = self.pending[(self.head + i) % PENDING];
                [y, a]
            })
            .collect();
        w.reals("pending", &queued);
    }

    /// Restores `save`'s sections: an estimate within the range, a finite
    /// F̂, a covariance that is positive definite with P_MM within the prior's.
    pub fn load(&mut self, s: &LoadSettings, r: &mut StateReader) -> Result<(), String> {
        let [m2, f] = r.reals("load")?;
        let p: [f64; 3] = r.reals("covariance")?;
        let started = r.flag("started")?;
        let queued = r.reals_any("pending")?;
        if queued.len() % 2 != 0 || queued.len() / 2 >= PENDING {
            return Err(format!(
                "FMU state section load.pending: {} numbers, not pairs of (y, aL) below {PENDING}",
                queued.len()
            ));
        }
        if let Some(pair) = queued
            .chunks(2)
            .find(|p| p[0].abs() > MAX_FORCE || p[1].abs() > MAX_ACCELERATION)
        {
            return Err(format!(
                "FMU state section load.pending: sample ({} N, {} m/s2) beyond {} N or {} m/s2",
                Num(pair[0]),
                Num(pair[1]),
                Num(MAX_FORCE),
                Num(MAX_ACCELERATION)
            ));
        }
        if !(s.min..=s.max).contains(&m2) || !f.is_finite() || f.abs() > MAX_FORCE {
            return Err(format!(
                "FMU state section load: M2 estimate {} kg outside [M2_min, M2_max] = [{}, {}] kg, \
                 or static force {} N not finite within {} N",
                Num(m2),
                Num(s.min),
                Num(s.max),
                Num(f),
                Num(MAX_FORCE)
            ));
        }
        let [pmm, pmf, pff] = p;
        // Before the first sample F̂ has no variance yet (nor a covariance with M̂2).
        let definite = if started {
            pff > 0.0 && pff < 1e30 && pmm * pff - pmf * pmf > 0.0
        } else {
            pff == 0.0 && pmf == 0.0
        };
        if !(pmm > 0.0 && pmm <= s.prior_variance() * (1.0 + 1e-12) && definite) {
            return Err(format!(
                "FMU state section load.covariance: {p:?} is not positive definite with P_MM \
                 within (0, the prior's {}]",
                Num(s.prior_variance())
            ));
        }
        *self = LoadEstimate {
            m2,
            f,
            p,
            started,
            pending: [(0.0, 0.0); PENDING],
            head: 0,
            len: queued.len() / 2,
        };
        for (i, pair) in queued.chunks(2).enumerate() {
            self.pending[i] = (pair[0], pair[1]);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const S: LoadSettings = LoadSettings {
        prior: 6e4,
        prior_std: DEFAULT_PRIOR_STD,
        min: DEFAULT_MIN,
        max: DEFAULT_MAX,
        memory: DEFAULT_MEMORY,
    };

    /// A move excites the fit: a true 1.5e5 kg against the prior 6e4, with
    /// noise of 3 kN on z, is learnt within its confidence bounds.
    #[test]
    fn learns_a_heavier_load_from_one_move_within_its_bounds() {
        let mut e = LoadEstimate::new(&S);
        let (h, r) = (1e-3, 3e3f64.powi(2));
        // A deterministic, zero-mean noise sequence of standard deviation ~3 kN.
        let mut x = 12345u64;
        let mut noise = || {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((x >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 3e3 * 12f64.sqrt()
        };
        for k in 0..1000 {
            let a = 0.5 * (k as f64 * h * 6.0).sin();
            e.update(&S, 5e4 + 1.5e5 * a + noise(), a, r, 0.01, 0.5, h);
        }
        let err = e.m2 - 1.5e5;
        assert!(
            err.abs() < CONFIDENCE_SIGMAS * e.std(),
            "{} ± {}",
            e.m2,
            e.std()
        );
        assert!(e.std() < 0.02 * 1.5e5, "{}", e.std());
    }

    /// Noise on aL alone (no motion) teaches nothing.
    #[test]
    fn no_excitation_no_change() {
        let mut e = LoadEstimate::new(&S);
        for k in 0..1000 {
            let a = 0.02 * if k % 2 == 0 { 1.0 } else { -1.0 };
            e.update(&S, 5e4, a, 1e6, 0.01, 0.5, 1e-3);
        }
        assert_eq!(e.m2, S.prior);
        assert_eq!(e.p[0], LoadEstimate::new(&S).p[0]);
        assert!((e.f - 5e4).abs() < 1e-6, "{}", e.f);
    }

    #[test]
    fn a_load_change_is_learnt_within_a_few_memories_of_motion() {
        let mut e = LoadEstimate::new(&S);
        let h = 1e-3;
        let run = |m: f64, e: &mut LoadEstimate| {
            for k in 0..3000 {
                let a = 0.3 * (k as f64 * h * 5.0).sin();
                e.update(&S, 5e4 + m * a, a, 1e6, 0.01, 0.5, h);
            }
        };
        // After 3 s of motion, 6 memories, the old load weighs e^-6 = 0.25 %
        // of the new data: 0.25 % of the 1.2e5 kg change is 1 % of 3e4 kg.
        run(1.5e5, &mut e);
        assert!((e.m2 / 1.5e5 - 1.0).abs() < 0.02, "{}", e.m2);
        run(3e4, &mut e);
        assert!((e.m2 / 3e4 - 1.0).abs() < 0.02, "{}", e.m2);
    }

    #[test]
    fn settings_and_state_are_checked() {
        assert!(
            LoadSettings { prior: 1e4, ..S }
                .check()
                .unwrap_err()
                .contains("M2 = ")
        );
        assert!(
            LoadSettings { min: 3e5, ..S }
                .check()
                .unwrap_err()
                .contains("M2_min")
        );
        let mut e = LoadEstimate::new(&S);
        let bad = fmu_core::snapshot::to_bytes(|w| {
            w.reals("load", &[1e300, 1.0]);
            w.reals("covariance", &[1.0, 0.0, 1.0]);
            w.flag("started", true);
            w.reals("pending", &[]);
        });
        let err = fmu_core::snapshot::from_bytes(&bad, |r| e.load(&S, r)).unwrap_err();
        assert!(err.contains("load"), "{err}");
        let good = fmu_core::snapshot::to_bytes(|w| LoadEstimate::new(&S).save(w));
        fmu_core::snapshot::from_bytes(&good, |r| e.load(&S, r)).unwrap();
    }
}
