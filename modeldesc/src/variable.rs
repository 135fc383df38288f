//! One row of a model's variable table: everything the model description,
//! the run-time checks and the C header know about a variable.

use crate::number::Num;

/// FMI 2.0 causality (§2.2.7 of the standard).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
}

/// FMI 2.0 variability.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// FMI 2.0 `initial` attribute.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

/// How an output depends on an input it feeds through from (FMI 2.0
/// `dependenciesKind`, §2.2.8).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DependencyKind {
    /// Any dependence.
    Dependent,
    /// Linear with a constant coefficient.
    Constant,
    /// Linear with a coefficient that depends on fixed parameters only.
    Fixed,
    /// Linear with a coefficient that depends on tunable parameters too.
    Tunable,
    /// Linear with a coefficient that changes only at events.
    Discrete,
}

/// A bound of a variable's admissible range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bound {
    pub value: f64,
    /// `false` for a strict bound (`> 0`): the XML can only say `min="0"`,
    /// the run-time check refuses 0 itself.
    pub inclusive: bool,
}

/// The type of a variable with its type-specific attributes.
#[derive(Clone, Debug, PartialEq)]
pub enum Kind {
    Real {
        unit: Option<&'static str>,
        display_unit: Option<&'static str>,
    },
    Integer,
    Boolean,
    /// An enumeration; `items` are (name, description), values 1, 2, …
    Enumeration {
        type_name: &'static str,
        items: &'static [(&'static str, &'static str)],
    },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    pub name: &'static str,
    pub value_reference: u32,
    pub description: &'static str,
    pub causality: Causality,
    pub variability: Variability,
    pub kind: Kind,
    /// Start value (Booleans: 0/1, enumerations and integers: the integer).
    pub start: Option<f64>,
    pub min: Option<Bound>,
    pub max: Option<Bound>,
    /// Outputs: the inputs whose current value the output depends on
    /// directly, without a step (direct feedthrough), by name. Empty: the
    /// output depends on no input until the next step.
    pub feedthrough: &'static [(&'static str, DependencyKind)],
}

impl Variable {
    fn real(
        (value_reference, name): (u32, &'static str),
        causality: Causality,
        variability: Variability,
        start: Option<f64>,
        unit: &'static str,
        description: &'static str,
    ) -> Self {
        Variable {
            name,
            value_reference,
            description,
            causality,
            variability,
            kind: Kind::Real {
                unit: (unit != "1" && !unit.is_empty()).then_some(unit),
                display_unit: None,
            },
            start,
            min: None,
            max: None,
            feedthrough: &[],
        }
    }

    /// A continuous Real input with its start value.
    pub fn input(vr: (u32, &'static str), start: f64, unit: &'static str, d: &'static str) -> Self {
        Self::real(
            vr,
            Causality::Input,
            Variability::Continuous,
            Some(start),
            unit,
            d,
        )
    }

    /// A continuous Real output (initial = calculated, no start value).
    pub fn output(vr: (u32, &'static str), unit: &'static str, d: &'static str) -> Self {
        Self::real(
            vr,
            Causality::Output,
            Variability::Continuous,
            None,
            unit,
            d,
        )
    }

    /// A fixed Real parameter; `.tunable()` makes it changeable during a run.
    pub fn parameter(
        vr: (u32, &'static str),
        start: f64,
        unit: &'static str,
        d: &'static str,
    ) -> Self {
        Self::real(
            vr,
            Causality::Parameter,
            Variability::Fixed,
            Some(start),
            unit,
            d,
        )
    }

    /// A fixed enumeration parameter whose start is item number `start` (1-based).
    pub fn enumeration(
        (value_reference, name): (u32, &'static str),
        type_name: &'static str,
        items: &'static [(&'static str, &'static str)],
        start: usize,
        description: &'static str,
    ) -> Self {
        Variable {
            name,
            value_reference,
            description,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            kind: Kind::Enumeration { type_name, items },
            start: Some(start as f64),
            min: Some(Bound {
                value: 1.0,
                inclusive: true,
            }),
            max: Some(Bound {
                value: items.len() as f64,
                inclusive: true,
            }),
            feedthrough: &[],
        }
    }

    /// A Boolean variable of the given causality (parameters are fixed,
    /// inputs and outputs discrete).
    pub fn boolean(
        vr: (u32, &'static str),
        causality: Causality,
        start: Option<bool>,
        description: &'static str,
    ) -> Self {
        Self::discrete(
            vr,
            Kind::Boolean,
            causality,
            start.map(|b| b as u8 as f64),
            description,
        )
    }

    /// An Integer variable (parameters fixed, others discrete).
    pub fn integer(
        vr: (u32, &'static str),
        causality: Causality,
        start: Option<i32>,
        description: &'static str,
    ) -> Self {
        Self::discrete(
            vr,
            Kind::Integer,
            causality,
            start.map(f64::from),
            description,
        )
    }

    fn discrete(
        (value_reference, name): (u32, &'static str),
        kind: Kind,
        causality: Causality,
        start: Option<f64>,
        description: &'static str,
    ) -> Self {
        let variability = match causality {
            Causality::Parameter => Variability::Fixed,
            _ => Variability::Discrete,
        };
        Variable {
            name,
            value_reference,
            description,
            causality,
            variability,
            kind,
            start,
            min: None,
            max: None,
            feedthrough: &[],
        }
    }

    /// An output that depends directly on these inputs (see `feedthrough`).
    pub fn feeds_through(mut self, inputs: &'static [(&'static str, DependencyKind)]) -> Self {
        self.feedthrough = inputs;
        self
    }

    pub fn tunable(mut self) -> Self {
        self.variability = Variability::Tunable;
        self
    }

    /// Unit shown to a person instead of the SI unit (must be defined in `units`).
    pub fn display(mut self, display: &'static str) -> Self {
        if let Kind::Real { display_unit, .. } = &mut self.kind {
            *display_unit = Some(display);
        }
        self
    }

    /// Admissible values are `> 0`.
    pub fn positive(self) -> Self {
        self.min_bound(0.0, false)
    }

    /// Admissible values are `>= 0`.
    pub fn non_negative(self) -> Self {
        self.min_bound(0.0, true)
    }

    /// Admissible values are `min <= v <= max`.
    pub fn range(self, min: f64, max: f64) -> Self {
        let mut v = self.min_bound(min, true);
        v.max = Some(Bound {
            value: max,
            inclusive: true,
        });
        v
    }

    /// Admissible values are also `<= value`.
    pub fn max_bound(mut self, value: f64) -> Self {
        self.max = Some(Bound {
            value,
            inclusive: true,
        });
        self
    }

    pub fn min_bound(mut self, value: f64, inclusive: bool) -> Self {
        self.min = Some(Bound { value, inclusive });
        self
    }

    /// `initial` as the standard derives it from causality and variability
    /// (FMI 2.0 Table "Combinations of variability/causality").
    pub fn initial(&self) -> Initial {
        match self.causality {
            Causality::Parameter | Causality::Input => Initial::Exact,
            Causality::CalculatedParameter | Causality::Output | Causality::Local => {
                if self.start.is_some() {
                    Initial::Exact
                } else {
                    Initial::Calculated
                }
            }
        }
    }

    /// Why `value` is not admissible for this variable, if it is not.
    pub fn check(&self, value: f64) -> Result<(), String> {
        let x = Num(value);
        if !value.is_finite() {
            return Err(format!("{} = {x} is not a finite number", self.name));
        }
        let below = self
            .min
            .is_some_and(|b| value < b.value || (!b.inclusive && value == b.value));
        let above = self
            .max
            .is_some_and(|b| value > b.value || (!b.inclusive && value == b.value));
        if below || above {
            return Err(format!(
                "{} = {x} is out of range: {}",
                self.name,
                self.range_text()
            ));
        }
        if matches!(self.kind, Kind::Integer | Kind::Enumeration { .. }) && value.fract() != 0.0 {
            return Err(format!("{} = {x} is not an integer", self.name));
        }
        if self.kind == Kind::Boolean && value != 0.0 && value != 1.0 {
            return Err(format!("{} = {x} is not a Boolean (0 or 1)", self.name));
        }
        Ok(())
    }

    /// The admissible range in words, e.g. "must be > 0" or "must be in [1, 2]".
    pub fn range_text(&self) -> String {
        match (self.min, self.max) {
            (Some(lo), Some(hi)) => format!(
                "must be in {}{}, {}{}",
                if lo.inclusive { "[" } else { "(" },
                Num(lo.value),
                Num(hi.value),
                if hi.inclusive { "]" } else { ")" }
            ),
            (Some(lo), None) => format!(
                "must be {} {}",
                if lo.inclusive { ">=" } else { ">" },
                Num(lo.value)
            ),
            (None, Some(hi)) => format!(
                "must be {} {}",
                if hi.inclusive { "<=" } else { "<" },
                Num(hi.value)
            ),
            (None, None) => "any finite number".to_string(),
        }
    }

    pub fn unit(&self) -> Option<&'static str> {
        match self.kind {
            Kind::Real { unit, .. } => unit,
            _ => None,
        }
    }
}

/// `vr!(name)` is `(vr::name, "name")`: the value-reference constant and the
/// variable's name written once (the constant is what the C header shows).
#[macro_export]
macro_rules! vr {
    ($name:ident) => {
        (vr::$name, stringify!($name))
    };
}
