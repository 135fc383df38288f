//! White sensor noise from a small seeded generator: xoshiro256** (Blackman
//! and Vigna) seeded through splitmix64, normal deviates by Box–Muller.
//! Reproducible for a seed, plain state for the FMU state.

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
    pub fn to_f64s(&self) -> [f64; 6] {
        [
            f64::from_bits(self.s[0]),
            f64::from_bits(self.s[1]),
            f64::from_bits(self.s[2]),
            f64::from_bits(self.s[3]),
            if self.spare.is_some() { 1.0 } else { 0.0 },
            self.spare.unwrap_or(0.0),
        ]
    }

    pub fn from_f64s(v: &[f64]) -> Option<Self> {
        if v.len() != 6 {
            return None;
        }
        let s = [
            v[0].to_bits(),
            v[1].to_bits(),
            v[2].to_bits(),
            v[3].to_bits(),
        ];
        if s == [0; 4] {
            return None; // xoshiro's one forbidden state
        }
        let spare = match v[4] {
            0.0 => None,
            1.0 => Some(v[5]),
            _ => return None,
        };
        Some(Noise { s, spare })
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
        let mut b = Noise::from_f64s(&a.to_f64s()).unwrap();
        for _ in 0..5 {
            assert_eq!(a.normal().to_bits(), b.normal().to_bits());
        }
    }
}
