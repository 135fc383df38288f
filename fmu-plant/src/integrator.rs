//! Dormand–Prince 5(4) with FSAL and PI step-size control (Hairer, Nørsett,
//! Wanner, *Solving ODEs I*, §II.4–II.5): the error-controlled integrator of
//! the nonlinear plant. `step` integrates an autonomous system over one
//! communication interval and ends exactly at its end; the step-size guess is
//! kept between calls. No allocation per step.

use modeldesc::Num;

/// An autonomous ODE ẋ = f(x) with N states (inputs are held in `self`).
pub trait System<const N: usize> {
    /// Write f(x) into `dx`.
    fn rhs(&self, x: &[f64; N], dx: &mut [f64; N]);
}

/// Why an interval could not be integrated.
#[derive(Clone, Debug, PartialEq)]
pub enum IntegrationError {
    /// The step size fell below what the time resolution allows.
    StepTooSmall { t: f64, h: f64 },
    /// More than `max_steps` steps in one interval.
    TooManySteps { t: f64, steps: usize },
    /// The right-hand side gave a non-finite value even for tiny steps.
    NotFinite { t: f64 },
}

impl std::fmt::Display for IntegrationError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            IntegrationError::StepTooSmall { t, h } => write!(
                f,
                "the integrator cannot meet the tolerance at t = {}: step size {h:e} s too small",
                Num(*t)
            ),
            IntegrationError::TooManySteps { t, steps } => write!(
                f,
                "the integrator needed more than {steps} steps in one communication interval (t = {})",
                Num(*t)
            ),
            IntegrationError::NotFinite { t } => {
                write!(f, "the plant state became non-finite at t = {}", Num(*t))
            }
        }
    }
}

// Dormand–Prince 5(4) coefficients (Butcher tableau, Hairer I Table 5.2;
// the nodes c are not needed for an autonomous system).
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// Error coefficients: 5th-order weights minus the embedded 4th-order ones.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

// PI controller (Hairer I, (4.13) with α = 0.7/5, β = 0.4/5) and safety limits.
const ALPHA: f64 = 0.7 / 5.0;
const BETA: f64 = 0.4 / 5.0;
const SAFETY: f64 = 0.9;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 5.0;

/// Dormand–Prince 5(4) for N states.
#[derive(Clone, Debug)]
pub struct DormandPrince<const N: usize> {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance per state.
    pub atol: [f64; N],
    /// Largest number of steps in one call of `step`.
    pub max_steps: usize,
    /// Step size to try next (0: choose one).
    pub h_next: f64,
    /// The error norm of the last accepted step (for the PI controller).
    err_old: f64,
    /// Accepted steps of the last call of `step`.
    pub accepted: usize,
    /// Rejected steps of the last call of `step`.
    pub rejected: usize,
}

impl<const N: usize> DormandPrince<N> {
    pub fn new(rtol: f64, atol: [f64; N]) -> Self {
        DormandPrince {
            rtol,
            atol,
            max_steps: 100_000,
            h_next: 0.0,
            err_old: 1e-4,
            accepted: 0,
            rejected: 0,
        }
    }

    /// The controller memory (step-size guess, last error) for FMU state.
    pub fn memory(&self) -> [f64; 2] {
        [self.h_next, self.err_old]
    }

    /// A restored memory at time `t` as `step` leaves it: the step-size
    /// guess 0 (none yet) or above the smallest step `step` takes at t
    /// (16 ε |t|), the last error in [1e-4, 1] (accepted steps only).
    pub fn check_memory(m: [f64; 2], t: f64) -> Result<(), String> {
        let [h, err] = m;
        let smallest = 16.0 * f64::EPSILON * t.abs();
        if !(h == 0.0 || h > smallest) {
            return Err(format!(
                "next step {h:e} s must be 0 (none yet) or above the smallest step at t = {}, {smallest:e} s",
                Num(t)
            ));
        }
        if !(1e-4..=1.0).contains(&err) {
            return Err(format!("last error {err:e} must be in [1e-4, 1]"));
        }
        Ok(())
    }

    pub fn set_memory(&mut self, m: [f64; 2]) {
        self.h_next = m[0];
        self.err_old = m[1];
    }

    /// Integrate ẋ = f(x) from `t` over `span` > 0, ending exactly at
    /// `t + span`. On error `x` is left at the last accepted point.
    pub fn step<S: System<N>>(
        &mut self,
        sys: &S,
        x: &mut [f64; N],
        t: f64,
        span: f64,
    ) -> Result<(), IntegrationError> {
        self.accepted = 0;
        self.rejected = 0;
        let t_end = t + span;
        let mut t = t;
        let mut k = [[0.0; N]; 7];
        let mut y = [0.0; N];
        let mut y_new = [0.0; N];
        sys.rhs(x, &mut k[0]);
        if !k[0].iter().all(|v| v.is_finite()) {
            return Err(IntegrationError::NotFinite { t });
        }
        let mut h = if self.h_next > 0.0 {
            self.h_next
        } else {
            span.min(1e-4)
        };
        let mut last_rejected = false;
        loop {
            let remaining = t_end - t;
            // The end is reached when what remains is below the time resolution.
            if remaining <= 4.0 * f64::EPSILON * t_end.abs().max(span) {
                return Ok(());
            }
            if self.accepted + self.rejected >= self.max_steps {
                return Err(IntegrationError::TooManySteps {
                    t,
                    steps: self.max_steps,
                });
            }
            // Stretch a step that would leave a sliver of less than 1 % of h.
            let last = h >= remaining * 0.99;
            let hs = if last { remaining } else { h };
            if hs <= 16.0 * f64::EPSILON * t.abs().max(span) {
                return Err(IntegrationError::StepTooSmall { t, h: hs });
            }
            // Stages 2..7.
            for i in 0..N {
                y[i] = x[i] + hs * A21 * k[0][i];
            }
            sys.rhs(&y, &mut k[1]);
            for i in 0..N {
                y[i] = x[i] + hs * (A31 * k[0][i] + A32 * k[1][i]);
            }
            sys.rhs(&y, &mut k[2]);
            for i in 0..N {
                y[i] = x[i] + hs * (A41 * k[0][i] + A42 * k[1][i] + A43 * k[2][i]);
            }
            sys.rhs(&y, &mut k[3]);
            for i in 0..N {
                y[i] = x[i] + hs * (A51 * k[0][i] + A52 * k[1][i] + A53 * k[2][i] + A54 * k[3][i]);
            }
            sys.rhs(&y, &mut k[4]);
            for i in 0..N {
                y[i] = x[i]
                    + hs * (A61 * k[0][i]
                        + A62 * k[1][i]
                        + A63 * k[2][i]
                        + A64 * k[3][i]
                        + A65 * k[4][i]);
            }
            sys.rhs(&y, &mut k[5]);
            for i in 0..N {
                y_new[i] = x[i]
                    + hs * (A71 * k[0][i]
                        + A73 * k[2][i]
                        + A74 * k[3][i]
                        + A75 * k[4][i]
                        + A76 * k[5][i]);
            }
            sys.rhs(&y_new, &mut k[6]);
            // Error norm: RMS of the embedded error over atol + rtol |x|.
            let mut sum = 0.0;
            for i in 0..N {
                let e = hs
                    * (E1 * k[0][i]
                        + E3 * k[2][i]
                        + E4 * k[3][i]
                        + E5 * k[4][i]
                        + E6 * k[5][i]
                        + E7 * k[6][i]);
                let sc = self.atol[i] + self.rtol * x[i].abs().max(y_new[i].abs());
                sum += (e / sc) * (e / sc);
            }
            let err = (sum / N as f64).sqrt();
            if err.is_finite() && err <= 1.0 {
                // Accept; the PI controller proposes the next step.
                let mut fac = SAFETY * err.max(1e-10).powf(-ALPHA) * self.err_old.powf(BETA);
                fac = fac.clamp(FAC_MIN, FAC_MAX);
                if last_rejected {
                    fac = fac.min(1.0);
                }
                self.err_old = err.max(1e-4);
                let h_prop = hs * fac;
                *x = y_new;
                k[0] = k[6]; // FSAL
                self.accepted += 1;
                last_rejected = false;
                if last {
                    // Keep the proposal unless the step was cut to reach the end.
                    self.h_next = if hs < h { h.max(h_prop) } else { h_prop };
                    return Ok(());
                }
                t += hs;
                h = h_prop;
            } else {
                self.rejected += 1;
                last_rejected = true;
                h = if err.is_finite() {
                    hs * (SAFETY * err.powf(-1.0 / 5.0)).max(FAC_MIN)
                } else {
                    hs * 0.1
                };
                if !err.is_finite() && hs <= 1e-12 * span {
                    return Err(IntegrationError::NotFinite { t });
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A damped oscillator ẍ + 2ζω ẋ + ω² x = 0 with known solution.
    struct Oscillator {
        w: f64,
        z: f64,
    }

    impl System<2> for Oscillator {
        fn rhs(&self, x: &[f64; 2], dx: &mut [f64; 2]) {
            dx[0] = x[1];
            dx[1] = -self.w * self.w * x[0] - 2.0 * self.z * self.w * x[1];
        }
    }

    fn exact(o: &Oscillator, t: f64) -> f64 {
        // x(0) = 1, ẋ(0) = 0.
        let wd = o.w * (1.0 - o.z * o.z).sqrt();
        let s = o.z * o.w;
        (-s * t).exp() * ((wd * t).cos() + s / wd * (wd * t).sin())
    }

    #[test]
    fn oscillator_meets_tolerance_and_ends_on_time() {
        let o = Oscillator { w: 20.0, z: 0.05 };
        for rtol in [1e-6, 1e-9] {
            let mut dp = DormandPrince::new(rtol, [rtol; 2]);
            let mut x = [1.0, 0.0];
            let mut t = 0.0;
            let mut worst: f64 = 0.0;
            for _ in 0..2000 {
                dp.step(&o, &mut x, t, 1e-3).unwrap();
                t += 1e-3;
                worst = worst.max((x[0] - exact(&o, t)).abs());
            }
            assert!(worst < 200.0 * rtol, "rtol {rtol}: error {worst}");
            assert!(worst > 0.0);
        }
    }

    #[test]
    fn one_long_interval_equals_many_short_ones_within_tolerance() {
        let o = Oscillator { w: 5.0, z: 0.2 };
        let mut dp = DormandPrince::new(1e-10, [1e-10; 2]);
        let mut a = [1.0, 0.0];
        dp.step(&o, &mut a, 0.0, 1.0).unwrap();
        assert!(dp.accepted > 10);
        let mut b = [1.0, 0.0];
        for i in 0..1000 {
            dp.step(&o, &mut b, i as f64 * 1e-3, 1e-3).unwrap();
        }
        assert!((a[0] - exact(&o, 1.0)).abs() < 1e-8);
        assert!((a[0] - b[0]).abs() < 1e-8, "{a:?} {b:?}");
    }

    #[test]
    fn fifth_order_convergence_with_fixed_steps() {
        // Error of one step ~ h^6: halving h shrinks it about 64 times.
        let o = Oscillator { w: 1.0, z: 0.0 };
        let one = |h: f64| {
            let mut dp = DormandPrince::new(1.0, [1.0; 2]); // accept any step
            dp.h_next = h;
            let mut x = [1.0, 0.0];
            dp.step(&o, &mut x, 0.0, h).unwrap();
            (x[0] - h.cos()).abs()
        };
        let ratio = one(0.2) / one(0.1);
        assert!((40.0..100.0).contains(&ratio), "{ratio}");
    }

    struct Blowup;
    impl System<1> for Blowup {
        fn rhs(&self, x: &[f64; 1], dx: &mut [f64; 1]) {
            dx[0] = x[0] * x[0];
        }
    }

    #[test]
    fn finite_time_blowup_is_an_error_not_nan() {
        // ẋ = x², x(0) = 1 blows up at t = 1.
        let mut dp = DormandPrince::new(1e-6, [1e-6]);
        let mut x = [1.0];
        let r = dp.step(&Blowup, &mut x, 0.0, 2.0);
        assert!(r.is_err(), "{r:?}");
        assert!(x[0].is_finite());
    }
}
