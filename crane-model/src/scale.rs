//! Pressures in MPa: the crane's matrices and regressions span ~20 decades
//! with pressures in Pa, which the matrix exponential, the Riccati solver
//! and the RLS do not survive; in MPa they stay within a few.

/// The pressure scale: value in MPa = `Mpa::PER_PA` · value in Pa.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Mpa;

impl Mpa {
    /// MPa per Pa.
    pub const PER_PA: f64 = 1e-6;

    /// A pressure (or a gain per pressure unit in the numerator) in MPa.
    pub fn from_pa(pa: f64) -> f64 {
        pa * Self::PER_PA
    }

    /// Back to Pa.
    pub fn to_pa(mpa: f64) -> f64 {
        mpa / Self::PER_PA
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips() {
        assert_eq!(Mpa::from_pa(25e6), 25.0);
        assert_eq!(Mpa::to_pa(Mpa::from_pa(7.7e5)), 7.7e5);
        // The reciprocal the state scaling divides by is exact.
        assert_eq!(1.0 / Mpa::PER_PA, 1e6);
    }
}
