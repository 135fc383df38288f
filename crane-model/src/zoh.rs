//! The exact zero-order-hold discretization of ẋ = A x + B u with u held
//! over a step h: exp([[A, B], [0, 0]] h) = [[Φ, Γ], [0, I]], so that
//! x[k+1] = Φ x[k] + Γ u[k]. Exact for any step, even with stiff modes.
//!
//! The exponential is computed on the scaled matrix S M S⁻¹, S = diag(scale)
//! (design value = scale · SI value): nalgebra's Padé approximation loses
//! about six digits when the entries span ~1e-2…1e10 (pressures in Pa);
//! scaled, it is exact to ~1e-12.

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, DimMin, OMatrix, OVector};

/// [[A, B], [0, 0]] and its exponential for the last step, recomputed when
/// h changes by more than rounding (1e-9 h: the step t_{n+1} − t_n an
/// importer computes jitters in the last digits). The matrices are fixed:
/// new matrices are a new `Zoh`.
#[derive(Clone, Debug, PartialEq)]
pub struct Zoh<D: Dim>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D>,
{
    ab: OMatrix<f64, D, D>,
    /// 1/scale of each row (states, then inputs).
    inv_scale: OVector<f64, D>,
    cached: Option<(f64, OMatrix<f64, D, D>)>,
}

impl<D> Zoh<D>
where
    D: DimMin<D, Output = D>,
    DefaultAllocator: Allocator<D, D> + Allocator<D>,
{
    /// `ab` = [[A, B], [0, 0]] (square: states then inputs), in the units
    /// the exponential is exact in.
    pub fn new(ab: OMatrix<f64, D, D>) -> Self {
        let inv_scale = OVector::from_element_generic(ab.shape_generic().0, nalgebra::U1, 1.0);
        Zoh {
            ab,
            inv_scale,
            cached: None,
        }
    }

    /// `ab` in SI units, the exponential taken in the units
    /// scale(i) · SI of row i (states, then inputs).
    pub fn scaled(ab: OMatrix<f64, D, D>, scale: impl Fn(usize) -> f64) -> Self {
        let mut z = Zoh::new(ab);
        for (i, s) in z.inv_scale.iter_mut().enumerate() {
            *s = 1.0 / scale(i);
        }
        z
    }

    /// exp([[A, B], [0, 0]] h) = [[Φ, Γ], [0, I]] for the step h.
    pub fn at(&mut self, h: f64) -> &OMatrix<f64, D, D> {
        if self
            .cached
            .as_ref()
            .is_none_or(|(h0, _)| (h0 - h).abs() > 1e-9 * h)
        {
            self.cached = Some((h, self.exponential(h)));
        }
        &self.cached.as_ref().expect("just computed").1
    }

    /// The exponential for h, not cached.
    pub fn exponential(&self, h: f64) -> OMatrix<f64, D, D> {
        let s = &self.inv_scale;
        let scaled = self.ab.map_with_location(|i, j, v| v * h * s[j] / s[i]);
        let e = scaled.exp();
        e.map_with_location(|i, j, v| v * s[i] / s[j])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, Matrix3};

    /// ẍ = −x (A = [[0, 1], [−1, 0]]) driven by u on ẋ: Φ is a rotation,
    /// Γ = (1 − cos h, sin h).
    #[test]
    fn oscillator_is_exact() {
        #[rustfmt::skip]
        let ab = Matrix3::new(
            0.0, 1.0, 0.0,
            -1.0, 0.0, 1.0,
            0.0, 0.0, 0.0,
        );
        let mut z = Zoh::new(ab);
        let h = 0.3_f64;
        let e = *z.at(h);
        let want = Matrix3::new(
            h.cos(),
            h.sin(),
            1.0 - h.cos(),
            -h.sin(),
            h.cos(),
            h.sin(),
            0.0,
            0.0,
            1.0,
        );
        assert!((e - want).norm() < 1e-14, "{e}");
    }

    /// Scaling changes the rounding, not the result; the cache follows h.
    #[test]
    fn scaled_equals_unscaled_and_cache_follows_h() {
        let ab = DMatrix::from_row_slice(3, 3, &[-1.0, 1e6, 0.0, -1e-6, -2.0, 1.0, 0.0, 0.0, 0.0]);
        let plain = Zoh::new(ab.clone()).exponential(0.1);
        let mut scaled = Zoh::scaled(ab, |i| if i == 0 { 1e-6 } else { 1.0 });
        assert!((scaled.at(0.1) - &plain).norm() < 1e-12 * plain.norm());
        let e2 = scaled.at(0.2).clone();
        assert!((&e2 - scaled.exponential(0.2)).norm() == 0.0);
        assert!((&e2 - &plain).norm() > 1e-3);
    }
}
