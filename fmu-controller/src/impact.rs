//! Impact detection, report §7: an impact shows up as
//! high-frequency content in the load acceleration. aL is high-pass
//! filtered (first order, corner 60 rad/s); when its magnitude exceeds a
//! threshold an impact is detected, latched until `impact_reset`, and the
//! controller closes the valve (u = 0). Optionally the contact-force
//! estimate below is a second criterion: it sees contacts too gentle for
//! the acceleration (a soft obstacle), given the plant's parameters.
//!
//! Contact force: the sum of (1) and (2) is
//! M1 ẍP + M2 ẍL = A1 p1 − A2 p2 − Bp ẋP − (f_static − f_contact), so
//! f_total = A1 pLe − Bp ẋP − M1 ẍP − M2 ẍL is the force the load puts on
//! the cylinder, and the contact force is its drop from the static value
//! before the contact: f̂_c = f_static − f_total. The derivatives of xP come
//! from a state-variable filter (the report's §4.5 building block), and pLe
//! and aL pass the same filter, so the combination is consistent.

use crate::state_variable_filter::StateVariableFilter;
use crane_model::Physical;

/// Default of `impact_threshold` (m/s²): the demo scenarios (steps of
/// 0.2 m, adaptive and LQG, linear and nonlinear plant) peak at 0.78 m/s²
/// in normal operation; 2.0 leaves a margin of 2.5.
pub const DEFAULT_THRESHOLD: f64 = 2.0;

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
    /// Threshold on the contact-force estimate (N); 0 = criterion off.
    pub force_threshold: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct ImpactDetector {
    hp_out: f64,
    hp_in: f64,
    /// Filters for the force estimate, built at the first step (they need h).
    filters: Option<(f64, [StateVariableFilter<3>; 3])>,
    /// The latch: true from detection until reset.
    pub impact: bool,
    /// The force the load puts on the cylinder, filtered (N).
    pub f_total: f64,
    /// Its slow mean before the contact (N), frozen while latched.
    pub f_static: f64,
    started: bool,
}

impl Default for ImpactDetector {
    fn default() -> Self {
        ImpactDetector {
            hp_out: 0.0,
            hp_in: 0.0,
            filters: None,
            impact: false,
            f_total: 0.0,
            f_static: 0.0,
            started: false,
        }
    }
}

impl ImpactDetector {
    /// The high-passed load acceleration of the last step (m/s²).
    pub fn al_high_pass(&self) -> f64 {
        self.hp_out
    }

    /// Contact force estimate (N): the drop of f_total from its static value.
    pub fn contact_force(&self) -> f64 {
        self.f_static - self.f_total
    }

    /// One step with the samples at t. `reset` clears the latch (and keeps
    /// the detection disarmed while it is true). Returns the latch.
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
                let mut f = [mk(), mk(), mk()];
                // Start at the current samples (no transient).
                f[0].update(xp);
                f[1].update(ple);
                f[2].update(al);
                self.filters = Some((h, f));
            }
            Some(true) => {
                let (_, old) = self.filters.as_ref().expect("checked");
                let mut f = [mk(), mk(), mk()];
                for (n, o) in f.iter_mut().zip(old) {
                    n.load(&o.save()).expect("same filter order");
                }
                self.filters = Some((h, f));
            }
            Some(false) => {}
        }
        let (_, [fx, fp, fa]) = self.filters.as_mut().expect("just built");
        let x = *fx.update(xp);
        let pl = fp.update(ple)[0];
        let a = fa.update(al)[0];
        self.f_total = p.a1 * pl - p.bp * x[1] - p.m1 * x[2] - p.m2 * a;
        if !self.started {
            self.f_static = self.f_total;
            self.started = true;
        }
        if reset {
            self.impact = false;
        } else if s.enabled
            && (self.hp_out.abs() > s.threshold
                || (s.force_threshold > 0.0 && self.contact_force() > s.force_threshold))
        {
            self.impact = true;
        }
        if !self.impact {
            self.f_static += (1.0 - (-s.w_static * h).exp()) * (self.f_total - self.f_static);
        }
        self.impact
    }

    pub fn save(&self) -> Vec<f64> {
        let mut v = vec![
            self.hp_out,
            self.hp_in,
            self.impact as u8 as f64,
            self.f_total,
            self.f_static,
            self.started as u8 as f64,
        ];
        match &self.filters {
            Some((h, f)) => {
                v.push(*h);
                for fi in f {
                    v.extend(fi.save());
                }
            }
            None => v.push(0.0),
        }
        v
    }

    pub fn load(&mut self, s: &ImpactSettings, v: &[f64]) -> Result<(), String> {
        let bad = || "impact detector state has the wrong length".to_string();
        if v.len() < 7 {
            return Err(bad());
        }
        self.hp_out = v[0];
        self.hp_in = v[1];
        self.impact = v[2] != 0.0;
        self.f_total = v[3];
        self.f_static = v[4];
        self.started = v[5] != 0.0;
        let h = v[6];
        if h == 0.0 {
            if v.len() != 7 {
                return Err(bad());
            }
            self.filters = None;
            return Ok(());
        }
        if v.len() != 7 + 3 * 6 || h.is_nan() || h <= 0.0 {
            return Err(bad());
        }
        let mk = || StateVariableFilter::<3>::new(0.0, s.w_force, h);
        let mut f = [mk(), mk(), mk()];
        for (i, fi) in f.iter_mut().enumerate() {
            fi.load(&v[7 + 6 * i..13 + 6 * i])?;
        }
        self.filters = Some((h, f));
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
        }
    }

    #[test]
    fn a_slow_acceleration_passes_a_jump_is_detected_and_latched() {
        let s = settings();
        let mut d = ImpactDetector::default();
        let h = 1e-3;
        for k in 0..2000 {
            let al = 0.5 * (k as f64 * h).sin();
            assert!(!d.step(&s, &DEFAULT, 0.4, 5e6, al, false, h));
        }
        // A 5 m/s² jump: the high-pass passes it at once.
        assert!(d.step(&s, &DEFAULT, 0.4, 5e6, 5.0, false, h));
        for _ in 0..100 {
            assert!(d.step(&s, &DEFAULT, 0.4, 5e6, 0.0, false, h));
        }
        assert!(!d.step(&s, &DEFAULT, 0.4, 5e6, 0.0, true, h));
    }

    #[test]
    fn static_force_step_is_the_contact_force() {
        let s = settings();
        let mut d = ImpactDetector::default();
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
            let mut d = ImpactDetector::default();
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
    fn save_load_round_trip() {
        let s = settings();
        let mut d = ImpactDetector::default();
        for k in 0..10 {
            d.step(&s, &DEFAULT, 0.4 + k as f64 * 1e-3, 5e6, 0.1, false, 1e-3);
        }
        let mut e = ImpactDetector::default();
        e.load(&s, &d.save()).unwrap();
        assert_eq!(d, e);
    }
}
