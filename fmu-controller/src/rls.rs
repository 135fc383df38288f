//! Recursive least squares with the adjustable forgetting factor of the
//! report (§4.1–4.4, eqs. (76)–(90)); fixed size, no allocation per step.

use fmu_core::{StateReader, StateWriter};
use nalgebra::{SMatrix, SVector};

/// The RLS manager's two settings (report Fig. 13): the shortest
/// identification time constant τid0 and a small signal amplitude x_min.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RlsSettings {
    /// Identification sampling interval T (s).
    pub sampling_interval: f64,
    /// Lower limit τid0 of the identification time constant (s).
    pub tau_id0: f64,
    /// Typical small signal amplitude x_min, the same for every regressor.
    pub x_min: f64,
}

impl RlsSettings {
    /// The report's real-crane settings (§4.6): T = 0.02 s, τid0 = 1 s,
    /// x_min = 0.03 (the FMU's defaults).
    pub const REPORT: RlsSettings = RlsSettings {
        sampling_interval: 0.02,
        tau_id0: 1.0,
        x_min: 0.03,
    };

    /// λ0 = 1 − T/τid0 (90).
    pub fn lambda0(&self) -> f64 {
        1.0 - self.sampling_interval / self.tau_id0
    }

    /// Γmax = (1 − λ0) Σ_i 1/x²_min,i over `n` regressors (89).
    pub fn gamma_max(&self, n: usize) -> f64 {
        (1.0 - self.lambda0()) * n as f64 / (self.x_min * self.x_min)
    }
}

/// The largest |θ_i| a restored estimator may hold: a stated ceiling, far
/// beyond every model within the parameters' ranges (the pressure model's
/// a2 = ω0² is at most 1e8 for ω0 <= 1e4 rad/s).
pub const THETA_MAX: f64 = 1e12;

/// RLS with adjustable forgetting factor λ_t (85) and dead-zone factor a_t (86).
#[derive(Clone, Debug, PartialEq)]
pub struct Rls<const N: usize> {
    pub theta: SVector<f64, N>,
    pub p: SMatrix<f64, N, N>,
    lambda0: f64,
    gamma_max: f64,
    /// The forgetting factor of the last update (85).
    pub forgetting_factor: f64,
    /// The dead-zone factor of the last update (86), 0 when frozen.
    pub dead_zone_factor: f64,
}

impl<const N: usize> Rls<N> {
    /// Starts at `theta0` with P diagonal of trace Γmax (report §4.4).
    /// `settings` must give 0 < T < τid0 and x_min > 0 (checked by the caller).
    pub fn new(settings: &RlsSettings, theta0: SVector<f64, N>) -> Self {
        let gamma_max = settings.gamma_max(N);
        Rls {
            theta: theta0,
            p: SMatrix::identity() * (gamma_max / N as f64),
            lambda0: settings.lambda0(),
            gamma_max,
            forgetting_factor: 1.0,
            dead_zone_factor: 0.0,
        }
    }

    pub fn lambda0(&self) -> f64 {
        self.lambda0
    }

    pub fn gamma_max(&self) -> f64 {
        self.gamma_max
    }

    /// The dynamic state (FMU state): θ, P, λ_t, a_t.
    pub fn save(&self, w: &mut StateWriter) {
        w.reals("theta", self.theta.as_slice());
        w.reals("P", self.p.as_slice());
        w.real("lambda", self.forgetting_factor);
        w.real("a", self.dead_zone_factor);
    }

    /// Restores `save`'s sections: P with a positive diagonal, λ in
    /// (0, 1], a in [0, 1].
    pub fn load(&mut self, r: &mut StateReader) -> Result<(), String> {
        let theta = r.reals_any("theta")?;
        let p = r.reals_any("P")?;
        let (lambda, a) = (r.real("lambda")?, r.real("a")?);
        if theta.len() != N || p.len() != N * N {
            return Err(format!(
                "FMU state: an estimator of {N} parameters holds {} and {} numbers",
                theta.len(),
                p.len()
            ));
        }
        let p = SMatrix::<f64, N, N>::from_column_slice(&p);
        self.check_covariance(&p)?;
        if let Some(x) = theta.iter().find(|x| x.abs() > THETA_MAX) {
            return Err(format!(
                "the estimator's theta holds {x}, beyond the stated |theta| <= {THETA_MAX}"
            ));
        }
        if !(lambda > 0.0 && lambda <= 1.0 && (0.0..=1.0).contains(&a)) {
            return Err(format!(
                "FMU state: an estimator's lambda = {lambda} (must be in (0, 1]) or a = {a} \
                 (must be in [0, 1]) is out of range"
            ));
        }
        self.theta.copy_from_slice(&theta);
        self.p = p;
        (self.forgetting_factor, self.dead_zone_factor) = (lambda, a);
        Ok(())
    }

    /// A restored P as `update_iv` leaves it: symmetric (exactly, it is
    /// symmetrized), positive definite within rounding (P + 1e-9 Γmax I
    /// has a Cholesky factor: eigenvalues > -1e-9 Γmax; a positive diagonal) and trace P <= Γmax (89) within
    /// rounding (1e-12 relative).
    fn check_covariance(&self, p: &SMatrix<f64, N, N>) -> Result<(), String> {
        let why = if p != &p.transpose() {
            "is not symmetric"
        } else if (0..N).any(|i| p[(i, i)] <= 0.0) {
            "has a diagonal element <= 0"
        } else if p.trace() > self.gamma_max * (1.0 + 1e-12) {
            "has a trace beyond Gamma_max (89)"
        } else if (p + SMatrix::identity() * (1e-9 * self.gamma_max))
            .cholesky()
            .is_none()
        {
            "is not positive definite"
        } else {
            return Ok(());
        };
        Err(format!(
            "the estimator's covariance P {why} (trace {}, Gamma_max {})",
            p.trace(),
            self.gamma_max
        ))
    }

    /// Γ_t = trace P_t.
    pub fn trace(&self) -> f64 {
        self.p.trace()
    }

    /// The identification bandwidth (1 − λ_t)/T, the inverse of the time
    /// constant τ ≈ T/(1 − λ) of the parameter adaptation (80).
    pub fn bandwidth(&self, sampling_interval: f64) -> f64 {
        (1.0 - self.forgetting_factor) / sampling_interval
    }

    /// One update with regressor φ_t and output y_t; `frozen` forces a_t = 0
    /// (end strokes, a limited command, an external request). Returns the
    /// prediction error ε_t = y_t − φ_tᵀ θ_{t−1}. This is the report's RLS:
    /// [`Rls::update_iv`] with the regressor as its own instrument.
    pub fn update(&mut self, phi: &SVector<f64, N>, y: f64, frozen: bool) -> f64 {
        self.update_iv(phi, phi, y, frozen)
    }

    /// One update of recursive instrumental variables with instrument ζ_t
    /// (ζ = φ: the report's RLS (83)–(86)). The prediction error is the
    /// regression's, ε_t = y_t − φ_tᵀ θ_{t−1}; gain and P are those of (83)(84)
    /// with ζ_t in place of φ_t — the symmetric-gain form of the recursive IV
    /// estimator (Young, *Recursive Estimation and Time-Series Analysis*, 2nd
    /// ed., Springer 2011, §6 and §8, after Young 1970/1976), whose
    /// stationary point is the IV solution E[ζ_t (y_t − φ_tᵀ θ)] = 0: consistent
    /// when ζ_t is correlated with φ_t but not with the noise in y_t and φ_t.
    /// P stays symmetric and positive definite, so the adjustable forgetting
    /// (85), the dead zone (86) and the bound trace P ≤ Γmax (89) apply as
    /// they are.
    pub fn update_iv(
        &mut self,
        phi: &SVector<f64, N>,
        zeta: &SVector<f64, N>,
        y: f64,
        frozen: bool,
    ) -> f64 {
        let gamma = self.trace();
        let ratio = (gamma / self.gamma_max).clamp(0.0, 1.0);
        // (85): drives trace P toward Γmax; λ_t in [λ0, 1].
        let lambda = 1.0 - (1.0 - self.lambda0) * (1.0 - ratio);
        // (86): a_t = 1 − λ0 Γ_t/Γmax, never zero unless frozen from outside.
        let a = if frozen {
            0.0
        } else {
            1.0 - self.lambda0 * ratio
        };
        let eps = y - phi.dot(&self.theta);
        let p_zeta = self.p * zeta;
        let denom = lambda + zeta.dot(&p_zeta);
        if !(denom.is_finite() && eps.is_finite()) {
            // A regressor or instrument beyond the representable range (an
            // instrument model driven unstable) carries nothing to learn.
            self.dead_zone_factor = 0.0;
            return eps;
        }
        // (84): P_t = (P − a Pζζᵀ P/(λ + ζᵀPζ))/λ.
        let mut p = (self.p - p_zeta * p_zeta.transpose() * (a / denom)) / lambda;
        p = (p + p.transpose()) * 0.5;
        // In exact arithmetic trace P_t ≤ Γmax whenever trace P_{t−1} ≤ Γmax;
        // guard against rounding.
        let tr = p.trace();
        if tr > self.gamma_max {
            p *= self.gamma_max / tr;
        }
        self.p = p;
        // (83) with the gain K_t = P_{t−1} ζ_t/(λ_t + ζ_tᵀ P_{t−1} ζ_t), which is
        // P_t ζ_t exactly when a_t = 1. Taken literally with the P_t of (84),
        // (83) overshoots for a_t < 1 and φᵀPφ ≫ λ (P_t φ ≈ (1 − a) Pφ/λ is not
        // shrunk), and the estimates diverge; with K_t the prediction error
        // shrinks by the factor 1 − a_t φᵀPφ/(λ + φᵀPφ) ∈ (0, 1] (for ζ = φ).
        if a > 0.0 {
            self.theta += p_zeta * (a * eps / denom);
        }
        self.forgetting_factor = lambda;
        self.dead_zone_factor = a;
        eps
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A small seeded generator (xorshift64*), uniform in [-1, 1).
    pub struct Seeded(u64);

    impl Seeded {
        pub fn new(seed: u64) -> Self {
            Seeded(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
        }
        pub fn next(&mut self) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            let r = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
            (r >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        }
    }

    fn settings() -> RlsSettings {
        RlsSettings {
            sampling_interval: 0.02,
            tau_id0: 1.0,
            x_min: 0.03,
        }
    }

    /// An instrument beyond the representable range (ζᵀPζ = ∞) updates
    /// nothing: θ and P stay, the dead-zone factor reads 0.
    #[test]
    fn an_infinite_instrument_is_not_learnt_from() {
        let mut r = Rls::<2>::new(&settings(), SVector::zeros());
        let (theta, p) = (r.theta, r.p);
        let phi = SVector::<f64, 2>::new(0.1, 0.2);
        let zeta = SVector::<f64, 2>::new(1e200, -1e200);
        let eps = r.update_iv(&phi, &zeta, 1.0, false);
        assert_eq!(eps, 1.0);
        assert_eq!((r.theta, r.p, r.dead_zone_factor), (theta, p, 0.0));
    }

    #[test]
    fn lambda0_and_gamma_max_follow_89_90() {
        let s = settings();
        assert!((s.lambda0() - 0.98).abs() < 1e-15);
        assert!((s.gamma_max(4) - 0.02 * 4.0 / 0.0009).abs() < 1e-9);
        let r = Rls::<4>::new(&s, SVector::zeros());
        assert!((r.trace() - r.gamma_max()).abs() < 1e-9);
    }

    #[test]
    fn converges_to_true_parameters_with_excitation() {
        let theta = SVector::<f64, 3>::new(1.5, -0.7, 0.2);
        let mut r = Rls::<3>::new(&settings(), SVector::zeros());
        let mut g = Seeded::new(7);
        for _ in 0..2000 {
            let phi = SVector::<f64, 3>::new(g.next(), g.next(), g.next());
            r.update(&phi, phi.dot(&theta), false);
        }
        assert!((r.theta - theta).norm() < 1e-6, "{}", r.theta);
    }

    /// Randomized runs: trace P ≤ Γmax at every step and λ in [λ0, 1],
    /// whatever the signal level (including bursts, silence and freezes).
    #[test]
    fn trace_bounded_and_lambda_in_range_on_random_runs() {
        for seed in 1..40u64 {
            let mut g = Seeded::new(seed);
            let mut r = Rls::<4>::new(&settings(), SVector::zeros());
            let theta = SVector::<f64, 4>::new(g.next(), g.next(), g.next(), g.next()) * 100.0;
            for k in 0..3000 {
                let level = [0.0, 1e-3, 0.03, 1.0, 50.0][(k / 300 + seed as usize) % 5];
                let phi = SVector::<f64, 4>::from_fn(|_, _| g.next() * level);
                let y = phi.dot(&theta) + 1e-3 * g.next();
                r.update(&phi, y, g.next() > 0.8);
                assert!(
                    r.trace() <= r.gamma_max() * (1.0 + 1e-12),
                    "seed {seed} step {k}"
                );
                let l = r.forgetting_factor;
                assert!((r.lambda0()..=1.0).contains(&l), "λ = {l}");
                assert!(r.p.symmetric_eigenvalues().min() > -1e-9 * r.gamma_max());
            }
        }
    }

    #[test]
    fn no_excitation_no_drift_and_p_bounded() {
        let mut g = Seeded::new(3);
        let theta = SVector::<f64, 2>::new(2.0, 5.0);
        let mut r = Rls::<2>::new(&settings(), SVector::zeros());
        for _ in 0..1000 {
            let phi = SVector::<f64, 2>::new(g.next(), g.next());
            r.update(&phi, phi.dot(&theta), false);
        }
        let before = r.theta;
        // 30 s at T = 0.02 with a regressor at the noise floor.
        for _ in 0..1500 {
            let phi = SVector::<f64, 2>::new(g.next(), g.next()) * 1e-6;
            r.update(&phi, phi.dot(&theta) + 1e-6 * g.next(), false);
            assert!(r.trace() <= r.gamma_max() * (1.0 + 1e-12));
        }
        for i in 0..2 {
            assert!(((r.theta[i] - before[i]) / before[i]).abs() < 0.01);
        }
        assert!((r.trace() - r.gamma_max()).abs() < 1e-3 * r.gamma_max());
    }

    #[test]
    fn frozen_keeps_theta() {
        let mut r = Rls::<2>::new(&settings(), SVector::<f64, 2>::new(1.0, 2.0));
        r.update(&SVector::<f64, 2>::new(1.0, 1.0), 10.0, true);
        assert_eq!(r.theta, SVector::<f64, 2>::new(1.0, 2.0));
        assert_eq!(r.dead_zone_factor, 0.0);
    }
}
