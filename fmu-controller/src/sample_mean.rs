//! The mean of a signal's samples over one identification interval T: the
//! anti-aliasing prefilter in front of the identifiers' sampler (`iv`).
//!
//! The controller reads its sensors every communication step h (1 ms) and
//! the identifiers sample every T (20 ms). Taking one reading per T keeps
//! the white sensor noise of that reading whole and folds all of its band
//! into the identifiers' 0–25 Hz; the mean of the T/h readings since the
//! last sample has 1/√(T/h) of its standard deviation (1/4.5 at 1 ms and
//! 20 ms). The mean is a moving average over T, a linear filter: applied
//! to the command and to the measurements alike it is a common prefilter
//! and leaves the relation the identifiers fit unchanged, as the
//! state-variable filters do (report §4.5); the identifiers then see the
//! mean signals (P. C. Young, *Recursive Estimation and Time-Series
//! Analysis*, 2nd ed., Springer 2011, and H. Garnier, L. Wang (eds.),
//! *Identification of Continuous-time Models from Sampled Data*, Springer
//! 2008, ch. 1 and 5: prefiltering before sampling, the continuous-time
//! model of filtered signals).

use fmu_core::{StateReader, StateWriter};

/// Sums of N signals since the last `take`, and their number.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampleMean<const N: usize> {
    sum: [f64; N],
    count: f64,
}

impl<const N: usize> Default for SampleMean<N> {
    fn default() -> Self {
        SampleMean {
            sum: [0.0; N],
            count: 0.0,
        }
    }
}

impl<const N: usize> SampleMean<N> {
    /// One reading of the N signals.
    pub fn add(&mut self, v: [f64; N]) {
        for (s, x) in self.sum.iter_mut().zip(v) {
            *s += x;
        }
        self.count += 1.0;
    }

    /// The mean of the readings since the last take, or `now` if there were
    /// none (several samples due in one communication step); starts anew.
    pub fn take(&mut self, now: [f64; N]) -> [f64; N] {
        if self.count == 0.0 {
            return now;
        }
        let mean = self.sum.map(|s| s / self.count);
        *self = Self::default();
        mean
    }

    /// The dynamic state (FMU state): the sums and their count.
    pub fn save(&self, w: &mut StateWriter) {
        w.reals("sum", &self.sum);
        w.real("count", self.count);
    }

    pub fn load(&mut self, r: &mut StateReader) -> Result<(), String> {
        let sum = r.reals("sum")?;
        let count = r.real("count")?;
        if count < 0.0 || count.fract() != 0.0 {
            return Err(format!(
                "FMU state section readings.count: {count} is no count"
            ));
        }
        (self.sum, self.count) = (sum, count);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_of_the_readings_since_the_last_take_else_the_present_value() {
        let mut m = SampleMean::<2>::default();
        for k in 0..4 {
            m.add([k as f64, 10.0]);
        }
        assert_eq!(m.take([99.0, 99.0]), [1.5, 10.0]);
        assert_eq!(m.take([7.0, 8.0]), [7.0, 8.0]);
        m.add([2.0, 4.0]);
        let mut n = SampleMean::<2>::default();
        let bytes = fmu_core::snapshot::to_bytes(|w| m.save(w));
        fmu_core::snapshot::from_bytes(&bytes, |r| n.load(r)).unwrap();
        assert_eq!(n, m);
    }

    /// White noise of unit variance: the mean of 20 readings has variance 1/20.
    #[test]
    fn the_mean_of_20_readings_of_white_noise_has_a_twentieth_of_its_variance() {
        let mut g = crate::rls::tests::Seeded::new(9);
        let mut m = SampleMean::<1>::default();
        let n = 20_000;
        let mut s2 = 0.0;
        for _ in 0..n {
            for _ in 0..20 {
                // Uniform in [-1, 1) has variance 1/3.
                m.add([3f64.sqrt() * g.next()]);
            }
            s2 += m.take([0.0])[0].powi(2);
        }
        // The variance estimate of n samples has a relative standard deviation √(2/n) = 1 %.
        assert!(
            (s2 / n as f64 * 20.0 - 1.0).abs() < 0.05,
            "{}",
            s2 / n as f64 * 20.0
        );
    }
}
