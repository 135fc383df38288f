//! The units of the variables, as FMI `UnitDefinitions`: a unit's name is
//! an expression of SI symbols (`m3/(s.Pa)`, `Pa/(m/s2)`), from which its
//! exponents of the base units follow, and some units have display units a
//! person reads.

/// Exponents of kg, m, s, rad (the SI base units this project needs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct BaseUnit {
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub rad: i32,
}

impl BaseUnit {
    fn times(self, o: BaseUnit, sign: i32) -> BaseUnit {
        BaseUnit {
            kg: self.kg + sign * o.kg,
            m: self.m + sign * o.m,
            s: self.s + sign * o.s,
            rad: self.rad + sign * o.rad,
        }
    }

    fn pow(self, n: i32) -> BaseUnit {
        BaseUnit {
            kg: self.kg * n,
            m: self.m * n,
            s: self.s * n,
            rad: self.rad * n,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DisplayUnit {
    pub name: &'static str,
    /// value_in_display_unit = factor * value_in_unit
    pub factor: f64,
}

/// A unit a variable names: its name, base-unit exponents and display units.
#[derive(Clone, Debug, PartialEq)]
pub struct Unit {
    pub name: String,
    pub base: BaseUnit,
    pub display: &'static [DisplayUnit],
}

const fn b(kg: i32, m: i32, s: i32, rad: i32) -> BaseUnit {
    BaseUnit { kg, m, s, rad }
}

/// The symbols a unit expression is made of.
const SYMBOLS: &[(&str, BaseUnit)] = &[
    ("kg", b(1, 0, 0, 0)),
    ("m", b(0, 1, 0, 0)),
    ("s", b(0, 0, 1, 0)),
    ("rad", b(0, 0, 0, 1)),
    ("N", b(1, 1, -2, 0)),
    ("Pa", b(1, -1, -2, 0)),
];

const fn d(name: &'static str, factor: f64) -> DisplayUnit {
    DisplayUnit { name, factor }
}

/// The display units of the units that have some.
const DISPLAY: &[(&str, &[DisplayUnit])] = &[
    ("m", &[d("mm", 1e3)]),
    ("m/s", &[d("mm/s", 1e3)]),
    ("m2", &[d("cm2", 1e4)]),
    ("m3", &[d("l", 1e3)]),
    ("m3/s", &[d("l/min", 6e4)]),
    ("Pa", &[d("MPa", 1e-6), d("bar", 1e-5)]),
    ("Pa.s", &[d("MPa.s", 1e-6)]),
    ("N", &[d("kN", 1e-3)]),
];

/// The definition of the unit `name`, or why it is not a unit expression.
/// Grammar: factors joined by `.` (times) and `/` (divided by, to the
/// left), a factor a symbol, `1` or a parenthesized expression, each with
/// an optional integer exponent (`s2`, `m-1`).
pub fn unit(name: &str) -> Result<Unit, String> {
    let mut p = Parser {
        s: name.as_bytes(),
        i: 0,
    };
    let base = p.expression()?;
    if p.i != p.s.len() {
        return Err(format!("unit {name}: unexpected {:?}", &name[p.i..]));
    }
    let display = DISPLAY
        .iter()
        .find(|(n, _)| *n == name)
        .map_or(&[][..], |(_, d)| d);
    Ok(Unit {
        name: name.to_string(),
        base,
        display,
    })
}

/// `a` per `b` as a unit expression: `per("m/s", "Pa")` is `(m/s)/Pa`,
/// `per("1", "m")` is `1/m`, `per("1", "1/s")` is `s`, `per("m", "m")` is `1`.
pub fn per(a: &str, b: &str) -> String {
    let group = |u: &str, ops: &[char]| {
        if u.contains(ops) {
            format!("({u})")
        } else {
            u.to_string()
        }
    };
    match (a, b) {
        _ if a == b => "1".into(),
        (_, "1") => a.into(),
        ("1", _) if b.starts_with("1/") => {
            b[2..].trim_start_matches('(').trim_end_matches(')').into()
        }
        _ => format!("{}/{}", group(a, &['/']), group(b, &['/', '.'])),
    }
}

struct Parser<'a> {
    s: &'a [u8],
    i: usize,
}

impl Parser<'_> {
    fn expression(&mut self) -> Result<BaseUnit, String> {
        let mut acc = self.factor()?;
        while let Some(&op @ (b'.' | b'/')) = self.s.get(self.i) {
            self.i += 1;
            let f = self.factor()?;
            acc = acc.times(f, if op == b'.' { 1 } else { -1 });
        }
        Ok(acc)
    }

    fn factor(&mut self) -> Result<BaseUnit, String> {
        let base = match self.s.get(self.i) {
            Some(b'(') => {
                self.i += 1;
                let e = self.expression()?;
                if self.s.get(self.i) != Some(&b')') {
                    return Err("unit: missing )".into());
                }
                self.i += 1;
                e
            }
            Some(b'1') => {
                self.i += 1;
                return Ok(BaseUnit::default());
            }
            _ => {
                let start = self.i;
                while self.s.get(self.i).is_some_and(u8::is_ascii_alphabetic) {
                    self.i += 1;
                }
                let sym = std::str::from_utf8(&self.s[start..self.i]).unwrap_or("");
                SYMBOLS
                    .iter()
                    .find(|(n, _)| *n == sym)
                    .map(|(_, b)| *b)
                    .ok_or_else(|| format!("unit: unknown symbol {sym:?}"))?
            }
        };
        let start = self.i;
        if self.s.get(self.i) == Some(&b'-') {
            self.i += 1;
        }
        while self.s.get(self.i).is_some_and(u8::is_ascii_digit) {
            self.i += 1;
        }
        let exponent = std::str::from_utf8(&self.s[start..self.i]).unwrap_or("");
        Ok(match exponent {
            "" => base,
            e => base.pow(e.parse().map_err(|_| format!("unit: bad exponent {e}"))?),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn expressions_give_their_base_units() {
        for (name, want) in [
            ("m3/(s.Pa)", b(-1, 4, 1, 0)),
            ("N.s/m", b(1, 0, -1, 0)),
            ("rad/s", b(0, 0, -1, 1)),
            ("1/(m.s)", b(0, -1, -1, 0)),
            ("Pa/(m/s2)", b(1, -2, 0, 0)),
            ("(m/s)/Pa", b(-1, 2, 1, 0)),
            ("m/s/Pa", b(-1, 2, 1, 0)),
            ("s-2", b(0, 0, -2, 0)),
            ("kg", b(1, 0, 0, 0)),
        ] {
            assert_eq!(unit(name).unwrap().base, want, "{name}");
        }
        for bad in ["", "m/", "(m", "ft", "m)", "m^2"] {
            assert!(unit(bad).is_err(), "{bad} accepted");
        }
    }

    #[test]
    fn per_divides_and_parses_back() {
        for (a, b_, want) in [
            ("m", "m", "1"),
            ("m/s", "1", "m/s"),
            ("1", "m/s", "1/(m/s)"),
            ("m/s", "Pa", "(m/s)/Pa"),
            ("Pa", "m/s2", "Pa/(m/s2)"),
            ("1", "m.s", "1/(m.s)"),
            ("1", "1/s", "s"),
            ("1", "1/(m.s)", "m.s"),
        ] {
            assert_eq!(per(a, b_), want);
            let (ua, ub) = (unit(a).unwrap().base, unit(b_).unwrap().base);
            assert_eq!(unit(want).unwrap().base, ua.times(ub, -1));
        }
    }
}
