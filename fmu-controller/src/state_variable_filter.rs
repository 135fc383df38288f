//! The identification prefilter of the report §4.5: a first-order
//! high-pass at ωhp followed by a low-pass (s/ωlp + 1)^M of order M = n + 1
//! in state-space form — the highest derivative is computed and the others
//! are integrated with the trapezoidal rule (bilinear transform). The states
//! are the filtered signal and its first M − 1 derivatives, so the
//! regression works on the continuous-time model (91).

use fmu_core::{StateReader, StateWriter};
use nalgebra::{SMatrix, SVector};

#[derive(Clone, Debug, PartialEq)]
pub struct StateVariableFilter<const M: usize> {
    /// Trapezoidal discretization of the low-pass: z⁺ = ad z + bd (v + v⁺).
    ad: SMatrix<f64, M, M>,
    bd: SVector<f64, M>,
    /// High-pass coefficients: (2 + ωT) y_k = (2 − ωT) y_{k−1} + 2 (v_k − v_{k−1}).
    hp_pole: f64,
    hp_gain: f64,
    /// The filtered signal and its derivatives y_f, y_f', …, y_f^(M−1).
    pub z: SVector<f64, M>,
    hp_in: f64,
    hp_out: f64,
    started: bool,
    /// The largest |z_k| any input within ±SIGNAL_MAX gives (`reach`).
    reach: SVector<f64, M>,
}

/// The largest |input| of any of the controller's filters: the load
/// acceleration's range, 1e8 m/s² (commands are within ±1, positions ±1e3
/// m, pressures ±1e4 MPa).
pub const SIGNAL_MAX: f64 = 1e8;

/// The largest |z_k| of the filter (s/ω + 1)^−M after a high-pass, for
/// inputs within ±SIGNAL_MAX: the high-pass at most doubles a signal; the
/// k-th derivative of the low-pass's impulse response (an Erlang density,
/// whose derivative is ω times a difference of two) has an L1 norm of at
/// most (2ω)^k; the trapezoidal rule's pole p = (1 − ωT/2)/(1 + ωT/2)
/// rings when p < 0, by at most ((1 + |p|)/(1 − |p|))^M; and twice that.
fn reach<const M: usize>(w_lp: f64, t: f64) -> SVector<f64, M> {
    let p = (1.0 - w_lp * t / 2.0) / (1.0 + w_lp * t / 2.0);
    let ringing = match p < 0.0 {
        true => ((1.0 - p) / (1.0 + p)).powi(M as i32),
        false => 1.0,
    };
    SVector::from_fn(|k, _| 4.0 * SIGNAL_MAX * (2.0 * w_lp).powi(k as i32) * ringing)
}

fn binomial(n: usize, k: usize) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

impl<const M: usize> StateVariableFilter<M> {
    /// `w_hp = 0` leaves out the high-pass. Requires T > 0, w_lp > 0.
    pub fn new(w_hp: f64, w_lp: f64, t: f64) -> Self {
        // Companion form of (s/ω + 1)^M: y^(M) = ω^M v − Σ_k C(M,k) ω^(M−k) y^(k).
        let mut a = SMatrix::<f64, M, M>::zeros();
        for k in 0..M - 1 {
            a[(k, k + 1)] = 1.0;
        }
        for k in 0..M {
            a[(M - 1, k)] = -binomial(M, k) * w_lp.powi((M - k) as i32);
        }
        let mut b = SVector::<f64, M>::zeros();
        b[M - 1] = w_lp.powi(M as i32);
        let i = SMatrix::<f64, M, M>::identity();
        // Fixed-size matrices: no allocation (the impact detector builds
        // its filter at its first step).
        let inv = (i - a * (t / 2.0))
            .try_inverse()
            .expect("I − T A/2 is invertible for a stable filter");
        let ad = inv * (i + a * (t / 2.0));
        let bd = inv * b * (t / 2.0);
        StateVariableFilter {
            ad,
            bd,
            hp_pole: (2.0 - w_hp * t) / (2.0 + w_hp * t),
            hp_gain: if w_hp > 0.0 {
                2.0 / (2.0 + w_hp * t)
            } else {
                1.0
            },
            z: SVector::zeros(),
            hp_in: 0.0,
            hp_out: 0.0,
            started: false,
            reach: reach(w_lp, t),
        }
    }

    /// Filters one sample; the first sample starts the filter at rest
    /// (a constant offset such as the piston's start position or a static
    /// load pressure gives no transient).
    pub fn update(&mut self, v: f64) -> &SVector<f64, M> {
        if !self.started {
            self.started = true;
            self.hp_in = v;
            self.hp_out = 0.0;
            if self.hp_gain == 1.0 {
                self.hp_out = v;
                self.z[0] = v;
            }
            return &self.z;
        }
        let hp = if self.hp_gain == 1.0 {
            v
        } else {
            self.hp_pole * self.hp_out + self.hp_gain * (v - self.hp_in)
        };
        self.z = self.ad * self.z + self.bd * (self.hp_out + hp);
        self.hp_in = v;
        self.hp_out = hp;
        &self.z
    }

    /// Takes over the state of `other` (a filter of other coefficients).
    pub fn continue_from(&mut self, other: &Self) {
        self.z = other.z;
        (self.hp_in, self.hp_out) = (other.hp_in, other.hp_out);
        self.started = other.started;
    }

    /// The dynamic state (FMU state).
    pub fn save(&self, w: &mut StateWriter) {
        w.reals("z", self.z.as_slice());
        w.reals("high_pass", &[self.hp_in, self.hp_out]);
        w.flag("started", self.started);
    }

    pub fn load(&mut self, r: &mut StateReader) -> Result<(), String> {
        let z: [f64; M] = r.reals("z")?;
        if let Some(k) = (0..M).find(|&k| z[k].abs() > self.reach[k]) {
            return Err(format!(
                "z[{k}] = {} is beyond what inputs within ±{SIGNAL_MAX} give, {}",
                z[k], self.reach[k]
            ));
        }
        let [hp_in, hp_out] = r.reals("high_pass")?;
        if hp_in.abs() > SIGNAL_MAX || hp_out.abs() > 2.0 * SIGNAL_MAX {
            return Err(format!(
                "high_pass ({hp_in}, {hp_out}) is beyond inputs within ±{SIGNAL_MAX}"
            ));
        }
        self.started = r.flag("started")?;
        self.z.copy_from_slice(&z);
        (self.hp_in, self.hp_out) = (hp_in, hp_out);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Step response of 1/(s/ω + 1)^3 without high-pass against the analytic
    /// y = 1 − e^{−ωt}(1 + ωt + (ωt)²/2), and its derivative.
    #[test]
    fn low_pass_step_response_is_analytic() {
        let (w, t) = (20.0, 1e-3);
        let mut f = StateVariableFilter::<3>::new(0.0, w, t);
        f.update(0.0);
        let mut worst: f64 = 0.0;
        for k in 1..=1000 {
            let z = *f.update(1.0);
            let x = w * (k as f64 * t - t / 2.0); // the step enters half a sample late (trapezoid)
            let y = 1.0 - (-x).exp() * (1.0 + x + x * x / 2.0);
            let dy = w * (-x).exp() * x * x / 2.0;
            worst = worst.max((z[0] - y).abs()).max((z[1] - dy).abs() / w);
        }
        assert!(worst < 2e-3, "{worst}");
    }

    /// The high-pass + low-pass pair on a sine: amplitude and phase of
    /// s/(s+ωhp) · 1/(s/ωlp+1)^2 at the sine's frequency.
    #[test]
    fn band_pass_sine_response_is_analytic() {
        let (whp, wlp, t, w) = (3.0, 20.0, 1e-3, 7.0);
        let mut f = StateVariableFilter::<2>::new(whp, wlp, t);
        let g = {
            let s = nalgebra::Complex::new(0.0, w);
            s / (s + whp) / ((s / wlp + 1.0) * (s / wlp + 1.0))
        };
        let mut err: f64 = 0.0;
        for k in 0..20000 {
            let tk = k as f64 * t;
            let z = *f.update((w * tk).sin());
            if tk > 10.0 {
                let y = g.norm() * (w * tk + g.arg()).sin();
                let dy = g.norm() * w * (w * tk + g.arg()).cos();
                err = err.max((z[0] - y).abs()).max((z[1] - dy).abs() / w);
            }
        }
        assert!(err < 2e-3, "{err}");
    }

    #[test]
    fn constant_offset_gives_no_transient() {
        let mut f = StateVariableFilter::<3>::new(3.0, 20.0, 0.02);
        for _ in 0..100 {
            assert_eq!(f.update(0.4).norm(), 0.0);
        }
    }
}
