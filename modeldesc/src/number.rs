//! Numbers in messages: compact whatever their size.

use std::fmt;

/// `x` as a message shows it: Rust's shortest round-trip form, plain for
/// magnitudes in [1e-4, 1e9) and 0, with exponent beyond (`1e308`, not 309
/// digits; `5e-324`, not 324 zeros). `format!("{}", Num(x))`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if !x.is_finite() || x == 0.0 || (1e-4..1e9).contains(&x.abs()) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Num;

    #[test]
    fn huge_and_tiny_numbers_are_short_and_exact() {
        for (x, text) in [
            (1e308, "1e308"),
            (-1e308, "-1e308"),
            (5e-324, "5e-324"),
            (f64::MAX, "1.7976931348623157e308"),
            (0.0, "0"),
            (0.02, "0.02"),
            (6e4, "60000"),
            (1.2272e-2, "0.012272"),
            (2e-11, "2e-11"),
            (1e15, "1e15"),
            (f64::NAN, "NaN"),
            (f64::INFINITY, "inf"),
        ] {
            assert_eq!(Num(x).to_string(), text);
        }
        for x in [1e308, 5e-324, 1.0 / 3.0, 123456789.5, -2.5e-7] {
            assert_eq!(Num(x).to_string().parse::<f64>().unwrap(), x);
        }
    }
}
