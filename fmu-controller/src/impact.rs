//! Impact detection, report §7, with two criteria and the rule "either":
//!
//! 1. the report's: aL high-pass filtered (first order, corner 60 rad/s)
//!    beyond a threshold — a hard, sudden contact;
//! 2. the contact-force estimate below beyond a floor that is derived from
//!    the sensor noise, and beyond what any load the crane carries could
//!    explain, so it sees soft contacts (soil, timber) as well and raises no
//!    alarm on a load it was not told of (docs/model.md §9).
//!
//! A detection is latched until `impact_reset`; the controller's stop
//! action is the hold (`hold`).
//!
//! Contact force: the sum of (1) and (2) is
//! M1 ẍP + M2 ẍL = A1 p1 − A2 p2 − Bp ẋP − (f_static − f_contact), so
//! f_total = A1 pLe − Bp ẋP − M1 ẍP − M2 ẍL is the force the load puts on
//! the cylinder, and the contact force is its drop from the static value
//! before the contact: f̂_c = f_static − f_total. The derivatives of xP come
//! from a state-variable filter (the report's §4.5 building block), and pLe
//! and aL pass the same filter, so the combination is consistent. M2 is the
//! load estimate (`load`), learnt from the same signals in free motion.

use crate::load::{LoadEstimate, LoadSettings};
use crate::state_variable_filter::StateVariableFilter;
use crane_model::Physical;
use fmu_core::{StateReader, StateWriter};

/// Standard deviations of the noise on a Gaussian statistic that the force
/// criterion's floor lies above: P(N(0,1) > 6) = 1e-9 per sample, and the
/// filtered statistic has ~2e4 independent values in 10 minutes at
/// w_force = 150 rad/s (two-sided: 4e-5 false alarms per 10 minutes).
pub const NOISE_SIGMAS: f64 = 6.0;

/// Default of `impact_force_threshold` (N), the floor of the force criterion
/// without noise: 1 % of the default static load, for the forces (1)+(2)
/// leave out on a real crane (seal friction, hoses, valve flow forces); on
/// the simulated plant (1)+(2) is exact and the estimate stays below 1 N.
pub const DEFAULT_FORCE_FLOOR: f64 = 500.0;

/// The relative uncertainty of the cylinder's own terms M1 ap and Bp vp:
/// piston mass and friction from the cylinder's data, to ±20 %.
pub const PISTON_UNCERTAINTY: f64 = 0.2;

/// Defaults of the sensor noise the floor is derived from (standard
/// deviations per communication point): xp 0.1 mm, pLe 0.05 MPa, aL 0.05 m/s².
pub const DEFAULT_SIGMA: [f64; 3] = [1e-4, 5e4, 0.05];

/// The force criterion is armed this long (s) after the start: the filters start at the first sample, noise and all, and the
/// plain mean f_static must forget that (to ~4 % at w_force = 150 rad/s).
pub const ARM_TIME: f64 = 0.5;

/// Filter time constants (1/w_force) before the static mean starts to learn.
pub const SETTLE: f64 = 5.0;

/// Default of `impact_threshold` (m/s²): the demo scenarios (steps of
/// 0.2 m, adaptive and LQG, linear and nonlinear plant) peak at 0.78 m/s²
/// in normal operation, 1.13 m/s² with M2 50 % lighter; 2.0 leaves a
/// margin of 2.5 (1.8). Sensor noise of 0.05 m/s² passes the high-pass
/// almost whole: 6σ = 0.3 m/s².
pub const DEFAULT_THRESHOLD: f64 = 2.0;

/// The force filters' names in the FMU state.
const FILTERS: [&str; 4] = ["xp", "pLe", "aL", "abs_aL"];

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpactSettings {
    pub enabled: bool,
    /// High-pass corner on aL (rad/s).
    pub w_hp: f64,
    /// Detection threshold on |high-passed aL| (m/s²).
    pub threshold: f64,
    /// Low-pass corner of the force estimate (rad/s).
    pub w_force: f64,
    /// Corner of the slow low-pass that tracks the static force (rad/s).
    pub w_static: f64,
    /// Floor of the force criterion without noise (N); 0 = criterion off.
    pub force_threshold: f64,
    /// The load: its prior and the range of loads the crane carries.
    pub load: LoadSettings,
    /// Sensor noise (standard deviations) on xp (m), pLe (Pa), aL (m/s²).
    pub sigma: [f64; 3],
}

/// What set the latch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cause {
    None = 0,
    /// The high-passed aL (criterion 1).
    Acceleration = 1,
    /// The contact-force estimate (criterion 2).
    Force = 2,
}

impl ImpactSettings {
    /// The noise gains Σ g_k² of the force filter's outputs (y, y', y'') for
    /// white noise of unit variance per sample: the discrete filter's
    /// impulse response, squared and summed.
    pub fn noise_gains(&self, h: f64) -> [f64; 3] {
        let mut f = StateVariableFilter::<3>::new(0.0, self.w_force, h);
        f.update(0.0);
        let mut g = [0.0; 3];
        let n = ((60.0 / (self.w_force * h)).ceil() as usize).clamp(100, 1_000_000);
        for k in 0..n {
            let z = f.update(if k == 0 { 1.0 } else { 0.0 });
            for i in 0..3 {
                g[i] += z[i] * z[i];
            }
        }
        g
    }

    /// The noise on the force statistic f̂_c(M) at a load M (see
    /// `ImpactDetector::step`): pressure noise through A1, aL noise through
    /// M, xp noise through (1 − 0.2) Bp and (1 − 0.2) M1 after one and two
    /// derivatives (0.2 of them the piston's uncertainty takes back).
    pub fn noise(&self, p: &Physical, h: f64) -> Noise {
        let g = self.noise_gains(h);
        let r = 1.0 - PISTON_UNCERTAINTY;
        let [sx, sp, sa] = self.sigma;
        Noise {
            fixed: (p.a1 * sp).powi(2) * g[0]
                + (r * sx).powi(2) * (p.bp * p.bp * g[1] + p.m1 * p.m1 * g[2]),
            per_mass: sa * sa * g[0],
        }
    }

    /// The variance (N²) of the load fit's residual noise per independent
    /// sample: pressure and aL noise (the filtered noise has the variance
    /// σ² g0 and is correlated over ~1/g0 samples, so as independent
    /// samples it counts σ² each), and the forces (1)+(2) leave out (the
    /// floor without noise) as one more such term.
    pub fn load_noise(&self, p: &Physical, m2: f64) -> f64 {
        let [_, sp, sa] = self.sigma;
        (p.a1 * sp).powi(2) + (m2 * sa).powi(2) + self.force_threshold.powi(2)
    }

    /// The detectability floor F_min (N) with the load estimate `load`: a
    /// contact force the criterion sees even at the contact's onset. Then
    /// all of the load's deceleration is the contact's, aL = f_c/M2, which
    /// a load lighter by f_c/aL would explain too: f̂_c(M) = f_c M/M2. The
    /// criterion needs f̂_c(M) above the floor at M for every load M the
    /// crane carries; floor(M)/M is largest at M2_min, so
    /// F_min = floor(M2_min) M2/M2_min, with M2 at the estimate's upper bound.
    pub fn detectable_force(&self, noise: &Noise, load: &LoadEstimate) -> f64 {
        noise.floor(self, self.load.min) * load.upper(&self.load) / self.load.min
    }
}

/// The variance of the force statistic's noise at a load M (N²):
/// `fixed` + M² `per_mass`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Noise {
    pub fixed: f64,
    pub per_mass: f64,
}

impl Noise {
    /// The floor of the force criterion at the load M (N): the absolute
    /// floor plus NOISE_SIGMAS standard deviations of the noise.
    pub fn floor(&self, s: &ImpactSettings, m: f64) -> f64 {
        s.force_threshold + NOISE_SIGMAS * (self.fixed + m * m * self.per_mass).sqrt()
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct ImpactDetector {
    hp_out: f64,
    hp_in: f64,
    /// Filters for the force estimate, built at the first step (they need h).
    /// On xp, pLe, aL, and on |aL| filtered (for a load that changes).
    filters: Option<(f64, [StateVariableFilter<3>; 4])>,
    /// The latch: true from detection until reset.
    pub impact: bool,
    /// What set it.
    pub cause: Cause,
    /// The force the load puts on the cylinder, filtered (N).
    pub f_total: f64,
    /// Its slow mean before the contact (N), frozen while latched.
    pub f_static: f64,
    /// The weight (in samples) that mean has gathered so far: it is the
    /// weighted mean until the exponential tracker's memory 1/w_static is
    /// reached; samples count less the less the model is to be trusted.
    weight: f64,
    /// Samples since the start (the filters settle before the mean learns).
    samples: f64,
    /// The bound on the piston's terms' error in f_total:
    /// 0.2 (M1 |ap| + Bp |vp|), from the filtered signals (N).
    pub piston: f64,
    /// The bound on f_total's error: the piston's, and the load's for any
    /// load in [M2_min, M2_max] (N).
    pub uncertain: f64,
    /// The same bound tracked as f_static is: the share of the model's
    /// error that the static tracker may have taken up (N).
    pub uncertain_static: f64,
    /// The noise on the force statistic for this step size, see `ImpactSettings`.
    pub noise: Noise,
    /// The threshold on |f̂_c| of the last step (N).
    threshold: f64,
    /// The load estimate M̂2 (learnt while no impact is latched).
    pub load: LoadEstimate,
    started: bool,
}

impl ImpactDetector {
    pub fn new(s: &ImpactSettings) -> Self {
        ImpactDetector {
            hp_out: 0.0,
            hp_in: 0.0,
            filters: None,
            impact: false,
            cause: Cause::None,
            f_total: 0.0,
            f_static: 0.0,
            weight: 0.0,
            samples: 0.0,
            piston: 0.0,
            uncertain: 0.0,
            uncertain_static: 0.0,
            noise: Noise::default(),
            threshold: 0.0,
            load: LoadEstimate::new(&s.load),
            started: false,
        }
    }

    /// The high-passed load acceleration of the last step (m/s²).
    pub fn al_high_pass(&self) -> f64 {
        self.hp_out
    }

    /// Contact force estimate (N): the drop of f_total from its static value.
    pub fn contact_force(&self) -> f64 {
        self.f_static - self.f_total
    }

    /// The force threshold of the last step (N): the smallest |f̂_c| that
    /// no load within [M2_min, M2_max] explains, on the side of f̂_c's sign
    /// (see `step`). The criterion is |f̂_c| above it.
    pub fn force_threshold(&self) -> f64 {
        self.threshold
    }

    /// The load-range test of `step` on one sample's own cylinder force
    /// y_now and aL (no filter delay, one sample's noise), for the report's
    /// criterion: whether no load in [M2_min, M2_max] explains them.
    fn no_load_explains(&self, s: &ImpactSettings, p: &Physical, y_now: f64, al: f64) -> bool {
        let f_now = self.f_static - y_now;
        let beyond = |side: f64| {
            [s.load.min, s.load.max].iter().all(|&m| {
                let noise = (p.a1 * s.sigma[1]).hypot(m * s.sigma[2]);
                side * (f_now + m * al)
                    > s.force_threshold + NOISE_SIGMAS * noise + self.piston + self.uncertain_static
            })
        };
        beyond(1.0) || beyond(-1.0)
    }

    /// The detectability floor F_min (N) with the present load estimate.
    pub fn detectable_force(&self, s: &ImpactSettings) -> f64 {
        s.detectable_force(&self.noise, &self.load)
    }

    /// One step with the samples at t. `reset` clears the latch and re-arms
    /// the detection from the present force (while it is true the
    /// detection stays disarmed). Returns the latch.
    #[allow(clippy::too_many_arguments)]
    pub fn step(
        &mut self,
        s: &ImpactSettings,
        p: &Physical,
        xp: f64,
        ple: f64,
        al: f64,
        reset: bool,
        h: f64,
    ) -> bool {
        // First-order high-pass s/(s + ω), bilinear.
        let wh = s.w_hp * h;
        if !self.started {
            self.hp_in = al;
            self.hp_out = 0.0;
        } else {
            self.hp_out =
                (2.0 - wh) / (2.0 + wh) * self.hp_out + 2.0 / (2.0 + wh) * (al - self.hp_in);
            self.hp_in = al;
        }
        // Force estimate from (1) + (2), all signals through the same low-pass.
        // Built at the first step; rebuilt (state kept) only if h changes by
        // more than rounding (an importer's step may jitter in the last bits).
        let changed = self.filters.as_ref().map(|f| (f.0 - h).abs() > 1e-9 * h);
        let mk = || StateVariableFilter::<3>::new(0.0, s.w_force, h);
        match changed {
            None => {
                let mut f = [mk(), mk(), mk(), mk()];
                // Start at the current samples (no transient).
                f[0].update(xp);
                f[1].update(ple);
                f[2].update(al);
                f[3].update(0.0);
                self.filters = Some((h, f));
                self.noise = s.noise(p, h);
            }
            Some(true) => {
                let (_, old) = self.filters.as_ref().expect("checked");
                let mut f = [mk(), mk(), mk(), mk()];
                for (n, o) in f.iter_mut().zip(old) {
                    n.continue_from(o);
                }
                self.filters = Some((h, f));
                self.noise = s.noise(p, h);
            }
            Some(false) => {}
        }
        let (_, [fx, fp, fa, f_abs]) = self.filters.as_mut().expect("just built");
        let x = *fx.update(xp);
        let pl = fp.update(ple)[0];
        let a = fa.update(al)[0];
        let a_abs = f_abs.update(a.abs())[0];
        // y: the spring's force on the piston from (1); f_total with M̂2.
        let y = p.a1 * pl - p.bp * x[1] - p.m1 * x[2];
        let m2 = self.load.m2;
        self.f_total = y - m2 * a;
        self.piston = PISTON_UNCERTAINTY * (p.m1 * x[2].abs() + p.bp * x[1].abs());
        // f̂_c(M) = f̂_c(M̂2) + (M − M̂2) aL over the loads M the crane carries:
        // what the band adds on each side.
        let (d_min, d_max) = ((s.load.min - m2) * a, (s.load.max - m2) * a);
        self.uncertain = self.piston + d_min.abs().max(d_max.abs());
        // The criterion: f̂_c(M) beyond the floor at M, on one side, for every
        // M in the range. f̂_c(M) is linear in M and the floor convex, so the
        // range's ends decide; the threshold on f̂_c(M̂2) is the larger one.
        let side = if self.contact_force() >= 0.0 {
            1.0
        } else {
            -1.0
        };
        // A load that changed within the filter's memory: the filtered
        // M2(t) aL(t) lies within c aL_f ± r filter(|aL|), c and r the range's
        // centre and half-width, where a constant load gives c aL_f ± r |aL_f|;
        // the difference widens the band (|aL_f| filtered again stands for
        // filter(|aL|)).
        let history = 0.5 * (s.load.max - s.load.min) * (a_abs - a.abs()).max(0.0);
        let shrink = self.piston + self.uncertain_static + history;
        let ends = [(s.load.min, d_min), (s.load.max, d_max)];
        self.threshold = ends
            .iter()
            .map(|&(m, d)| self.noise.floor(s, m) + shrink - side * d)
            .fold(0.0, f64::max);
        if !self.started {
            self.f_static = self.f_total;
            self.started = true;
        }
        if reset {
            self.impact = false;
            self.cause = Cause::None;
            self.f_static = self.f_total;
        } else if s.enabled && !self.impact {
            // The force criterion: |f̂_c| beyond what any load in
            // [M2_min, M2_max] and 0.2 of the piston's terms could explain,
            // by more than the floor. This is the smallest |f̂_c| over all of
            // them (f̂_c is linear in M2, M1, Bp).
            // Armed once the mean f_static has forgotten the filters' start
            // at a (noisy) first sample.
            let force = s.force_threshold > 0.0
                && self.samples * h >= ARM_TIME
                && self.contact_force().abs() > self.force_threshold();
            // The report's criterion, for a jump of aL that no load in the
            // range explains in the sample itself: a load picked or dropped,
            // and its ring, keep (2) with the new load, a contact does not
            // (docs/model.md §9).
            let jump = self.hp_out.abs() > s.threshold && {
                let y_now = p.a1 * ple - p.bp * x[1] - p.m1 * x[2];
                self.no_load_explains(s, p, y_now, al)
            };
            if jump {
                self.impact = true;
                self.cause = Cause::Acceleration;
            } else if force {
                self.impact = true;
                self.cause = Cause::Force;
            }
            if self.impact {
                // The contact's onset is not the load's.
                self.load.discard_pending();
            }
        }
        self.samples += 1.0;
        // The filters start at the first sample, noise and all: the mean
        // learns once they have settled (5 time constants).
        let settled = self.samples * h * s.w_force >= SETTLE;
        if !self.impact && settled {
            // The load fit (2).
            let (r, sigma_a) = (s.load_noise(p, m2), self.noise.per_mass.sqrt());
            self.load.update(&s.load, y, a, r, sigma_a, s.w_static, h);
            // The mean of f_total, learning from the crane at rest and in
            // steady motion, and (almost) not while the model's error bound
            // is beyond the floor: weight g = 1/(1 + (bound/floor)²). A
            // weighted mean while younger than the tracker's memory
            // 1/w_static, then exponential.
            let q = self.uncertain / self.noise.floor(s, m2).max(1e-9);
            let g = 1.0 / (1.0 + q * q);
            let memory = 1.0 / (1.0 - (-s.w_static * h).exp());
            let gain = g / (self.weight + g).min(memory);
            self.f_static += gain * (self.f_total - self.f_static);
            self.uncertain_static += gain * (self.uncertain - self.uncertain_static);
            self.weight += g;
        } else if !settled {
            self.f_static = self.f_total;
            self.uncertain_static = self.uncertain;
        }
        self.impact
    }

    /// The dynamic state (FMU state).
    pub fn save(&self, w: &mut StateWriter) {
        w.reals("high_pass", &[self.hp_in, self.hp_out]);
        w.flag("impact", self.impact);
        w.count("cause", self.cause as u64);
        w.reals("force", &[self.f_total, self.f_static]);
        w.reals(
            "uncertain",
            &[self.piston, self.uncertain, self.uncertain_static],
        );
        w.reals("static_weight", &[self.weight, self.samples]);
        w.reals(
            "noise",
            &[self.noise.fixed, self.noise.per_mass, self.threshold],
        );
        w.part("load", |w| self.load.save(w));
        w.flag("started", self.started);
        if let Some((h, f)) = &self.filters {
            w.part("force_filters", |w| {
                w.real("h", *h);
                for (name, fi) in FILTERS.iter().zip(f) {
                    w.part(name, |w| fi.save(w));
                }
            });
        }
    }

    /// Restores `save`'s sections; `s` builds the force filters.
    pub fn load(&mut self, s: &ImpactSettings, r: &mut StateReader) -> Result<(), String> {
        [self.hp_in, self.hp_out] = r.reals("high_pass")?;
        self.impact = r.flag("impact")?;
        self.cause = match r.count("cause")? {
            0 => Cause::None,
            1 => Cause::Acceleration,
            2 => Cause::Force,
            c => {
                return Err(format!(
                    "FMU state section impact.cause: {c} is no cause (0, 1, 2)"
                ));
            }
        };
        [self.f_total, self.f_static] = r.reals("force")?;
        [self.piston, self.uncertain, self.uncertain_static] = r.reals("uncertain")?;
        if self.piston < 0.0 || self.uncertain < 0.0 || self.uncertain_static < 0.0 {
            return Err("FMU state section impact.uncertain: the bounds must be >= 0".to_string());
        }
        [self.weight, self.samples] = r.reals("static_weight")?;
        let [fixed, per_mass, threshold] = r.reals("noise")?;
        if fixed < 0.0 || per_mass < 0.0 || threshold < 0.0 {
            return Err(format!(
                "FMU state section impact.noise: ({fixed}, {per_mass}, {threshold}) must be >= 0"
            ));
        }
        self.noise = Noise { fixed, per_mass };
        self.threshold = threshold;
        r.part("load", |r| self.load.load(&s.load, r))?;
        self.started = r.flag("started")?;
        self.filters = if r.has_more() {
            Some(r.part("force_filters", |r| {
                let h = r.real("h")?;
                if h <= 0.0 {
                    return Err(format!(
                        "FMU state section impact.force_filters.h: {h} must be > 0"
                    ));
                }
                let mk = || StateVariableFilter::<3>::new(0.0, s.w_force, h);
                let mut f = [mk(), mk(), mk(), mk()];
                for (name, fi) in FILTERS.iter().zip(&mut f) {
                    r.part(name, |r| fi.load(r))?;
                }
                Ok((h, f))
            })?)
        } else {
            None
        };
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DEFAULT: Physical = Physical::DEFAULT;

    fn settings() -> ImpactSettings {
        ImpactSettings {
            enabled: true,
            w_hp: 60.0,
            threshold: 1.0,
            w_force: 20.0,
            w_static: 0.5,
            force_threshold: 0.0,
            load: LoadSettings {
                prior: DEFAULT.m2,
                prior_std: crate::load::DEFAULT_PRIOR_STD,
                min: crate::load::DEFAULT_MIN,
                max: crate::load::DEFAULT_MAX,
                memory: crate::load::DEFAULT_MEMORY,
            },
            sigma: [0.0; 3],
        }
    }

    /// The load moves slowly (the cylinder's force carries its inertia);
    /// then its acceleration jumps by 5 m/s² with no change in that force,
    /// as a contact makes it: the high-pass passes the jump, no load in the
    /// range explains it, and the latch holds until the reset.
    #[test]
    fn a_slow_acceleration_passes_a_jump_is_detected_and_latched() {
        let s = ImpactSettings {
            w_force: 150.0,
            ..settings()
        };
        let mut d = ImpactDetector::new(&s);
        let h = 1e-3;
        let ple = |a: f64| 5e6 + (DEFAULT.m2 + DEFAULT.m1) * a / DEFAULT.a1;
        // At rest for a second (the static force is learnt), then moving.
        let al = |k: usize| 0.5 * (k.saturating_sub(1000) as f64 * h).sin();
        for k in 0..3000 {
            assert!(!d.step(&s, &DEFAULT, 0.4, ple(al(k)), al(k), false, h));
        }
        let before = ple(al(3000));
        // While the load accelerates at a0 = 0.45 m/s², a lighter load would
        // explain the jump until its filtered part exceeds
        // a0 (M2 - M2_min)/M2_min = 0.9 m/s²: about 10 ms at w_force.
        let detected = (0..20).position(|_| d.step(&s, &DEFAULT, 0.4, before, 5.0, false, h));
        assert!(
            detected.is_some() && d.cause == Cause::Acceleration,
            "{detected:?}"
        );
        for _ in 0..100 {
            assert!(d.step(&s, &DEFAULT, 0.4, before, 0.0, false, h));
        }
        assert!(!d.step(&s, &DEFAULT, 0.4, before, 0.0, true, h));
    }

    /// The same jump of aL where the cylinder's force follows it as a load
    /// within the range would make it (a load dropped): no impact.
    #[test]
    fn a_jump_that_a_load_explains_is_no_impact() {
        let s = ImpactSettings {
            w_force: 150.0,
            ..settings()
        };
        let mut d = ImpactDetector::new(&s);
        let h = 1e-3;
        let ple = |m: f64, a: f64| 5e6 + (m + DEFAULT.m1) * a / DEFAULT.a1;
        for k in 0..2000 {
            let al = 0.5 * (k as f64 * h).sin();
            assert!(!d.step(&s, &DEFAULT, 0.4, ple(DEFAULT.m2, al), al, false, h));
        }
        // The load drops to a third: the same cylinder force accelerates it 3 times as much.
        let f = ple(DEFAULT.m2, 0.5 * (2000.0 * h).sin());
        let a = (f - 5e6) * DEFAULT.a1 / (DEFAULT.m2 / 3.0 + DEFAULT.m1);
        for _ in 0..200 {
            assert!(!d.step(&s, &DEFAULT, 0.4, f, a, false, h));
        }
    }

    #[test]
    fn static_force_step_is_the_contact_force() {
        let s = settings();
        let mut d = ImpactDetector::new(&s);
        let h = 1e-3;
        let p0 = 4e6;
        for _ in 0..5000 {
            d.step(&s, &DEFAULT, 0.4, p0, 0.0, false, h);
        }
        assert!(d.contact_force().abs() < 1e-6);
        // The contact takes 2e4 N of the load: pLe drops by 2e4/A1.
        d.impact = true;
        let dp = 2e4 / DEFAULT.a1;
        for _ in 0..2000 {
            d.step(&s, &DEFAULT, 0.4, p0 - dp, 0.0, false, h);
        }
        assert!(
            (d.contact_force() - 2e4).abs() < 1.0,
            "{}",
            d.contact_force()
        );
    }

    #[test]
    fn force_criterion_sees_a_slow_contact_the_acceleration_does_not() {
        let h = 1e-3;
        let p0 = 4e6;
        // The load settles onto a soft obstacle: the contact takes up to
        // 2e4 N over 0.2 s (pLe falls by that over A1), aL stays small.
        let run = |s: &ImpactSettings| {
            let mut d = ImpactDetector::new(s);
            for _ in 0..5000 {
                d.step(s, &DEFAULT, 0.4, p0, 0.0, false, h);
            }
            (0..400).any(|k| {
                let fc = 2e4 * (k as f64 / 200.0).min(1.0);
                d.step(s, &DEFAULT, 0.4, p0 - fc / DEFAULT.a1, 0.0, false, h)
            })
        };
        let s = settings();
        assert!(!run(&s));
        assert!(run(&ImpactSettings {
            force_threshold: 5e3,
            ..s
        }));
    }

    #[test]
    fn noise_gain_is_the_filters_equivalent_bandwidth() {
        // (s/ω + 1)^-3 passes white noise of unit variance per sample with
        // the variance h ω ∫ dx/(1 + x²)³ / π = 3 h ω / 16 (ω h ≪ 1).
        let s = ImpactSettings {
            w_force: 150.0,
            ..settings()
        };
        let g = s.noise_gains(1e-3);
        let expect = 3.0 * 1e-3 * 150.0 / 16.0;
        assert!((g[0] / expect - 1.0).abs() < 0.03, "{g:?} {expect}");
    }

    /// The plant's load is 2.5 times the controller's prior: during moves
    /// the cylinder force carries 2.5 M2 aL. No contact is seen, the load is
    /// learnt, and then, at rest, a contact of 3 kN is detected.
    fn moves_then_contact(factor: f64) -> (ImpactDetector, bool) {
        let s = ImpactSettings {
            force_threshold: 500.0,
            w_force: 150.0,
            ..settings()
        };
        let (h, p0) = (1e-3, 4e6);
        let mut d = ImpactDetector::new(&s);
        let mut x = 0.4;
        let mut v = 0.0;
        for k in 0..8000 {
            let t = k as f64 * h;
            let a = if (1.0..1.5).contains(&t) || (4.0..4.5).contains(&t) {
                0.3
            } else if (2.0..2.5).contains(&t) || (5.0..5.5).contains(&t) {
                -0.3
            } else {
                0.0
            };
            v += a * h;
            x += v * h;
            let ple = p0 + (factor * DEFAULT.m2 * a + DEFAULT.m1 * a + DEFAULT.bp * v) / DEFAULT.a1;
            assert!(!d.step(&s, &DEFAULT, x, ple, a, false, h), "t = {t}");
        }
        let mut found = false;
        for _ in 0..100 {
            found |= d.step(&s, &DEFAULT, x, p0 - 3e3 / DEFAULT.a1, 0.0, false, h);
        }
        let detected = found && d.cause == Cause::Force;
        (d, detected)
    }

    #[test]
    fn an_unannounced_load_is_learnt_and_is_no_contact_a_force_is() {
        for factor in [0.5, 1.0, 2.5] {
            let (d, found) = moves_then_contact(factor);
            assert!(found, "{factor}");
            let m2 = factor * DEFAULT.m2;
            assert!(
                (d.load.m2 / m2 - 1.0).abs() < 1e-3,
                "{factor}: {} against {m2}",
                d.load.m2
            );
        }
    }

    #[test]
    fn save_load_round_trip() {
        let s = settings();
        let mut d = ImpactDetector::new(&s);
        for k in 0..10 {
            d.step(&s, &DEFAULT, 0.4 + k as f64 * 1e-3, 5e6, 0.1, false, 1e-3);
        }
        let mut e = ImpactDetector::new(&s);
        let bytes = fmu_core::snapshot::to_bytes(|w| d.save(w));
        fmu_core::snapshot::from_bytes(&bytes, |r| e.load(&s, r)).unwrap();
        assert_eq!(d, e);
    }
}
