//! The identification's clock (§4): a sample every T from the experiment's
//! start. A step takes every sample due up to its middle, at most the
//! samples of the longest step it accepts plus one at each end, whatever
//! a restored state says: the work of a step is bounded.

use fmu_core::{StateReader, StateWriter};
use modeldesc::Num;

/// The most identification samples one communication step may take.
pub const MAX_SAMPLES_PER_STEP: usize = 1000;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sampler {
    /// The sampling interval T (s).
    pub interval: f64,
    /// The experiment's start time (s), that of the first sample.
    pub start_time: f64,
    /// Samples taken so far.
    pub samples: u64,
}

impl Sampler {
    pub fn new(interval: f64, start_time: f64) -> Self {
        Sampler {
            interval,
            start_time,
            samples: 0,
        }
    }

    /// A step of h takes every sample due in it: refused beyond the longest
    /// step the bound allows.
    pub fn check_step(&self, h: f64) -> Result<(), String> {
        let longest = MAX_SAMPLES_PER_STEP as f64 * self.interval;
        if h > longest {
            return Err(format!(
                "communicationStepSize = {} s is longer than the controller samples in one step \
                 ({MAX_SAMPLES_PER_STEP} identification samples of T = {} s, i.e. {} s); \
                 the controller is meant for steps up to about T",
                Num(h),
                Num(self.interval),
                Num(longest)
            ));
        }
        Ok(())
    }

    /// Whether the next sample is due in the step from t (up to its middle).
    pub fn due(&self, t: f64, h: f64) -> bool {
        self.start_time + self.samples as f64 * self.interval <= t + 0.5 * h
    }

    /// The most samples one step takes.
    pub fn per_step(&self) -> usize {
        MAX_SAMPLES_PER_STEP + 2
    }

    pub fn save(&self, w: &mut StateWriter) {
        w.real("start_time", self.start_time);
        w.count("samples", self.samples);
    }

    /// Restores `save`'s sections into a sampler of the same experiment.
    pub fn load(&mut self, r: &mut StateReader) -> Result<(), String> {
        let start_time = r.real("start_time")?;
        if start_time != self.start_time {
            return Err(format!(
                "FMU state section identification.start_time: {} is not the experiment's start \
                 time {}",
                Num(start_time),
                Num(self.start_time)
            ));
        }
        self.samples = r.count("samples")?;
        Ok(())
    }

    /// The next sample, start_time + samples T, is due within T after the
    /// time and at most half the longest step before it (a step takes
    /// every sample up to its middle), so the next step's catch-up is
    /// bounded.
    pub fn check_restored(&self, time: f64) -> Result<(), String> {
        let t = self.interval;
        let next = self.start_time + self.samples as f64 * t;
        let earliest = time - (MAX_SAMPLES_PER_STEP as f64 / 2.0 + 1.0) * t;
        let latest = time + 2.0 * t;
        if self.samples > 1 << 53 || !(earliest..=latest).contains(&next) {
            return Err(format!(
                "FMU state section identification.samples: {} samples of T = {} s from {} s put \
                 the next one at {} s, not within [{}, {}] s around the time {} s",
                self.samples,
                Num(t),
                Num(self.start_time),
                Num(next),
                Num(earliest),
                Num(latest),
                Num(time)
            ));
        }
        Ok(())
    }
}
