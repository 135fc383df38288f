//! The SI units the crane models use, as FMI 2.0 `UnitDefinitions`:
//! exponents of the SI base units and the display units a person reads.

/// Exponents of kg, m, s, rad (the SI base units this project needs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct BaseUnit {
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub rad: i32,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DisplayUnit {
    pub name: &'static str,
    /// value_in_display_unit = factor * value_in_unit
    pub factor: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Unit {
    pub name: &'static str,
    pub base: BaseUnit,
    pub display: &'static [DisplayUnit],
}

const fn b(kg: i32, m: i32, s: i32, rad: i32) -> BaseUnit {
    BaseUnit { kg, m, s, rad }
}

const MM: &[DisplayUnit] = &[DisplayUnit {
    name: "mm",
    factor: 1e3,
}];
const MPA: &[DisplayUnit] = &[
    DisplayUnit {
        name: "MPa",
        factor: 1e-6,
    },
    DisplayUnit {
        name: "bar",
        factor: 1e-5,
    },
];
const LPM: &[DisplayUnit] = &[DisplayUnit {
    name: "l/min",
    factor: 6e4,
}];

/// Every unit a variable may name.
pub const UNITS: &[Unit] = &[
    Unit {
        name: "m",
        base: b(0, 1, 0, 0),
        display: MM,
    },
    Unit {
        name: "m/s",
        base: b(0, 1, -1, 0),
        display: &[DisplayUnit {
            name: "mm/s",
            factor: 1e3,
        }],
    },
    Unit {
        name: "m/s2",
        base: b(0, 1, -2, 0),
        display: &[],
    },
    Unit {
        name: "m2",
        base: b(0, 2, 0, 0),
        display: &[DisplayUnit {
            name: "cm2",
            factor: 1e4,
        }],
    },
    Unit {
        name: "m3",
        base: b(0, 3, 0, 0),
        display: &[DisplayUnit {
            name: "l",
            factor: 1e3,
        }],
    },
    Unit {
        name: "m3/s",
        base: b(0, 3, -1, 0),
        display: LPM,
    },
    Unit {
        name: "m3/(s.Pa)",
        base: b(-1, 4, 1, 0),
        display: &[],
    },
    Unit {
        name: "Pa",
        base: b(1, -1, -2, 0),
        display: MPA,
    },
    Unit {
        name: "N",
        base: b(1, 1, -2, 0),
        display: &[DisplayUnit {
            name: "kN",
            factor: 1e-3,
        }],
    },
    Unit {
        name: "N/m",
        base: b(1, 0, -2, 0),
        display: &[],
    },
    Unit {
        name: "N.s/m",
        base: b(1, 0, -1, 0),
        display: &[],
    },
    Unit {
        name: "kg",
        base: b(1, 0, 0, 0),
        display: &[],
    },
    Unit {
        name: "s",
        base: b(0, 0, 1, 0),
        display: &[],
    },
    Unit {
        name: "rad/s",
        base: b(0, 0, -1, 1),
        display: &[],
    },
    Unit {
        name: "1/s",
        base: b(0, 0, -1, 0),
        display: &[],
    },
    // Controller gains and identified model parameters (CraneController).
    Unit {
        name: "Pa.s",
        base: b(1, -1, -1, 0),
        display: &[DisplayUnit {
            name: "MPa.s",
            factor: 1e-6,
        }],
    },
    Unit {
        name: "1/m",
        base: b(0, -1, 0, 0),
        display: &[],
    },
    Unit {
        name: "m/Pa",
        base: b(-1, 2, 2, 0),
        display: &[],
    },
    Unit {
        name: "s2",
        base: b(0, 0, 2, 0),
        display: &[],
    },
    Unit {
        name: "Pa/m",
        base: b(1, -2, -2, 0),
        display: &[],
    },
];

/// The definition of a unit by name.
pub fn unit(name: &str) -> Option<&'static Unit> {
    UNITS.iter().find(|u| u.name == name)
}
