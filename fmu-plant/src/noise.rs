//! The sensors' white noise (docs/model.md §3.5), one model for both
//! variants: a sensor does not know which model is behind it.
//! `SensorNoise` adds σ_i n_i to the measurements (xp, pLe, aL), one
//! standard normal deviate n_i per output and communication point, drawn
//! from a small seeded generator: xoshiro256** (Blackman and Vigna) seeded
//! through splitmix64, normal deviates by Box–Muller. Reproducible for a
//! seed, plain state for the FMU state; off (no draws at all) while every
//! σ is 0.

use fmu_core::{StateReader, StateWriter, Values};

use crate::vr;

/// The noise parameters `sigma_xp`, `sigma_pLe`, `sigma_aL` and `seed`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NoiseParameters {
    /// Standard deviations on (xp, pLe, aL) (m, Pa, m/s²).
    pub sigma: [f64; 3],
    pub seed: i32,
}

impl NoiseParameters {
    pub fn from_values(v: &Values) -> Self {
        NoiseParameters {
            sigma: [
                v.real(vr::sigma_xp),
                v.real(vr::sigma_pLe),
                v.real(vr::sigma_aL),
            ],
            seed: v.integer(vr::seed),
        }
    }
}

/// The noise of the three sensors: σ, the generator and the deviates of
/// the current communication point.
#[derive(Clone, Debug, PartialEq)]
pub struct SensorNoise {
    sigma: [f64; 3],
    pub noise: Noise,
    /// The standard normal deviates of the current communication point.
    pub sample: [f64; 3],
}

impl SensorNoise {
    /// Started from `seed`, with the deviates of the first communication point drawn.
    pub fn new(p: &NoiseParameters) -> Self {
        let mut n = SensorNoise {
            sigma: p.sigma,
            noise: Noise::new(p.seed),
            sample: [0.0; 3],
        };
        n.draw();
        n
    }

    /// New σ (tunable retune), same sequence.
    pub fn retune(&mut self, p: &NoiseParameters) {
        self.sigma = p.sigma;
    }

    /// The deviates of the next communication point (none while every σ is 0).
    pub fn draw(&mut self) {
        if self.sigma.iter().any(|&s| s > 0.0) {
            for z in &mut self.sample {
                *z = self.noise.normal();
            }
        }
    }

    /// The measurements with the noise of this communication point.
    pub fn apply(&self, y: [f64; 3]) -> [f64; 3] {
        std::array::from_fn(|i| y[i] + self.sigma[i] * self.sample[i])
    }

    /// Number of plain numbers of `save`.
    /// The FMU state: the deviates of this communication point and the generator.
    pub fn save(&self, w: &mut StateWriter) {
        w.reals("sample", &self.sample);
        w.part("generator", |w| self.noise.save(w));
    }

    pub fn load(&mut self, r: &mut StateReader) -> Result<(), String> {
        let sample = r.reals("sample")?;
        check_deviates("noise.sample", &sample)?;
        self.noise = r.part("generator", Noise::load)?;
        self.sample = sample;
        Ok(())
    }
}

/// The largest |deviate| `Noise::normal` gives: Box–Muller's radius
/// √(−2 ln u) at the smallest uniform u = 2^-53, √(106 ln 2) = 8.5717.
pub const MAX_DEVIATE: f64 = 8.572;

/// Refuses a restored deviate beyond what the generator gives.
fn check_deviates(section: &str, z: &[f64]) -> Result<(), String> {
    match z.iter().find(|z| z.abs() > MAX_DEVIATE) {
        Some(z) => Err(format!(
            "FMU state section {section}: deviate {z} is beyond the generator's {MAX_DEVIATE}"
        )),
        None => Ok(()),
    }
}

/// A seeded source of standard normal deviates.
#[derive(Clone, Debug, PartialEq)]
pub struct Noise {
    s: [u64; 4],
    /// The second deviate of the last Box–Muller pair, if unused.
    spare: Option<f64>,
}

fn splitmix64(x: &mut u64) -> u64 {
    *x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *x;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl Noise {
    pub fn new(seed: i32) -> Self {
        let mut x = seed as i64 as u64;
        let s = [
            splitmix64(&mut x),
            splitmix64(&mut x),
            splitmix64(&mut x),
            splitmix64(&mut x),
        ];
        Noise { s, spare: None }
    }

    /// xoshiro256**.
    fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform in (0, 1]: never 0, so the logarithm below is finite.
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 1.0) * (1.0 / (1u64 << 53) as f64)
    }

    /// A standard normal deviate (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let r = (-2.0 * self.uniform().ln()).sqrt();
        let phi = std::f64::consts::TAU * self.uniform();
        self.spare = Some(r * phi.sin());
        r * phi.cos()
    }

    /// The generator state as plain numbers (bit patterns), for FMU state.
    pub fn save(&self, w: &mut StateWriter) {
        w.words("xoshiro", &self.s);
        w.flag("has_spare", self.spare.is_some());
        w.real("spare", self.spare.unwrap_or(0.0));
    }

    pub fn load(r: &mut StateReader) -> Result<Self, String> {
        let s = r.words("xoshiro")?;
        if s == [0; 4] {
            return Err(
                "FMU state section generator.xoshiro: 0, the generator's one forbidden state"
                    .into(),
            );
        }
        let has_spare = r.flag("has_spare")?;
        let spare = r.real("spare")?;
        check_deviates("generator.spare", &[spare])?;
        Ok(Noise {
            s,
            spare: has_spare.then_some(spare),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_sequence_other_seed_other_sequence() {
        let a: Vec<f64> = (0..10)
            .scan(Noise::new(7), |n, _| Some(n.normal()))
            .collect();
        let b: Vec<f64> = (0..10)
            .scan(Noise::new(7), |n, _| Some(n.normal()))
            .collect();
        let c: Vec<f64> = (0..10)
            .scan(Noise::new(8), |n, _| Some(n.normal()))
            .collect();
        assert_eq!(a, b);
        assert_ne!(a, c);
    }

    #[test]
    fn deviates_are_standard_normal() {
        let mut n = Noise::new(1);
        let xs: Vec<f64> = (0..200_000).map(|_| n.normal()).collect();
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / xs.len() as f64;
        assert!(mean.abs() < 0.01, "{mean}");
        assert!((var.sqrt() - 1.0).abs() < 0.01, "{var}");
    }

    #[test]
    fn state_round_trip_continues_the_sequence() {
        let mut a = Noise::new(3);
        a.normal();
        let mut w = StateWriter::default();
        a.save(&mut w);
        let bytes = w.into_bytes();
        let mut b = Noise::load(&mut StateReader::new(&bytes)).unwrap();
        for _ in 0..5 {
            assert_eq!(a.normal().to_bits(), b.normal().to_bits());
        }
    }
}
