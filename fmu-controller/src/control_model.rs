//! The low-frequency model of the crane the PID type is designed on and
//! the identifiers estimate, (23)(24): u → xP = Kx/s and
//! u → pLe = (Kp1 s + Kp2)/(s²/ω0² + 2ζ0 s/ω0 + 1), SI units; and its
//! mapping to the pressure identifier's θ (94), pressure in MPa, with the
//! frequency warping of the trapezoidal filters (see `identification`).

use crane_model::Mpa;
use nalgebra::{Complex, SVector};

/// The low-frequency model of the crane (23)(24), SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlModel {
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

impl ControlModel {
    /// The default parameters' model (resonance 20.55 rad/s, damping 0.069), for tests.
    #[cfg(test)]
    pub const NOMINAL: ControlModel = ControlModel {
        kx: 0.1556,
        w0: 20.55,
        z0: 0.069,
        kp1: 7.7e5,
        kp2: 7.0e4,
    };

    /// θ of the pressure identifier (MPa): (a1, a2, b1, b2), for the
    /// filters discretized at interval `t` (0: continuous, no warping).
    pub fn pressure_theta(&self, t: f64) -> SVector<f64, 4> {
        let a2 = self.w0 * self.w0;
        // The resonance pair as the bilinear-domain regression sees it.
        let (a1w, a2w) = map_poles(2.0 * self.z0 * self.w0, a2, |s| {
            if t > 0.0 {
                (s * (t / 2.0)).tanh() * (2.0 / t)
            } else {
                s
            }
        })
        .unwrap_or((2.0 * self.z0 * self.w0, a2));
        SVector::<f64, 4>::new(
            a1w,
            a2w,
            Mpa::from_pa(a2w * self.kp1),
            Mpa::from_pa(a2w * self.kp2),
        )
    }

    /// The inverse mapping; `None` unless a2 > 0 (no resonance otherwise)
    /// and the unwarped poles are finite.
    pub fn from_pressure_theta(kx: f64, th: &SVector<f64, 4>, t: f64) -> Option<ControlModel> {
        let (a1, a2, b1, b2) = (th[0], th[1], th[2], th[3]);
        if a2.is_nan() || a2 <= 0.0 {
            return None;
        }
        let (a1c, a2c) = if t > 0.0 {
            map_poles(a1, a2, |s| (s * (t / 2.0)).atanh() * (2.0 / t))?
        } else {
            (a1, a2)
        };
        if a2c.is_nan() || a2c <= 0.0 {
            return None;
        }
        let w0 = a2c.sqrt();
        Some(ControlModel {
            kx,
            w0,
            z0: a1c / (2.0 * w0),
            // b1/a2, b2/a2 are the model's low-frequency gains, which the
            // warping leaves unchanged (s_w → s as ωT → 0).
            kp1: Mpa::to_pa(b1 / a2),
            kp2: Mpa::to_pa(b2 / a2),
        })
    }
}

/// The roots of s² + a1 s + a2 mapped one by one by `f`, as the
/// coefficients (a1, a2) of the polynomial with the mapped roots; `None`
/// if a mapped root is not finite.
fn map_poles(a1: f64, a2: f64, f: impl Fn(Complex<f64>) -> Complex<f64>) -> Option<(f64, f64)> {
    let d = Complex::new(a1 * a1 - 4.0 * a2, 0.0).sqrt();
    let r1 = f((-d - a1) * 0.5);
    let r2 = f((d - a1) * 0.5);
    let (sum, prod) = (r1 + r2, r1 * r2);
    if !(sum.re.is_finite() && prod.re.is_finite()) {
        return None;
    }
    Some((-sum.re, prod.re))
}

#[cfg(test)]
mod tests {
    use super::*;

    const NOMINAL: ControlModel = ControlModel::NOMINAL;

    #[test]
    fn parameter_mapping_round_trips() {
        for t in [0.0, 0.02] {
            let th = NOMINAL.pressure_theta(t);
            let m = ControlModel::from_pressure_theta(NOMINAL.kx, &th, t).unwrap();
            for (a, b) in [
                (m.w0, NOMINAL.w0),
                (m.z0, NOMINAL.z0),
                (m.kp1, NOMINAL.kp1),
                (m.kp2, NOMINAL.kp2),
            ] {
                assert!((a - b).abs() <= 1e-12 * b.abs(), "T = {t}: {a} vs {b}");
            }
            assert!(ControlModel::from_pressure_theta(1.0, &SVector::zeros(), t).is_none());
        }
        // The warped resonance sits at (2/T) tan(ω0 T/2) (to first order in ζ0).
        let th = NOMINAL.pressure_theta(0.02);
        let w_warped = 2.0 / 0.02 * (NOMINAL.w0 * 0.01).tan();
        assert!(
            (th[1].sqrt() / w_warped - 1.0).abs() < 1e-3,
            "{}",
            th[1].sqrt()
        );
    }
}
