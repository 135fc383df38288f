//! One row of a model's variable table: everything the model description,
//! the run-time checks and the C header know about a variable. A model
//! declares its rows once, with `variables!`, which also makes the
//! value-reference constants.

use std::borrow::Cow;

use crate::number::Num;

/// A name, description or unit: a literal, or text made from name lists (families).
pub type Text = Cow<'static, str>;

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
        unit: Option<Text>,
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
    pub name: Text,
    pub value_reference: u32,
    pub description: Text,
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
    /// The family this variable is an element of, if any: in FMI 3.0 one
    /// array variable, in FMI 2.0 one scalar per element.
    pub array: Option<ArrayOf>,
}

/// A family of variables as an FMI 3.0 array variable: its name and
/// description, its dimensions (row-major) and this element's place in it.
/// The array's value reference is its first element's, and its elements
/// lie at consecutive value references.
#[derive(Clone, Debug, PartialEq)]
pub struct ArrayOf {
    pub name: Text,
    pub description: Text,
    pub dims: Vec<usize>,
    pub index: usize,
}

impl Variable {
    /// A row not yet placed: `variables!` gives it its name and value reference.
    fn unplaced(
        causality: Causality,
        variability: Variability,
        kind: Kind,
        start: Option<f64>,
        description: Text,
    ) -> Self {
        Variable {
            name: Cow::Borrowed(""),
            value_reference: u32::MAX,
            description,
            causality,
            variability,
            kind,
            start,
            min: None,
            max: None,
            feedthrough: &[],
            array: None,
        }
    }

    fn real(
        causality: Causality,
        variability: Variability,
        start: Option<f64>,
        unit: impl Into<Text>,
        description: impl Into<Text>,
    ) -> Self {
        let unit = unit.into();
        let kind = Kind::Real {
            unit: (unit != "1" && !unit.is_empty()).then_some(unit),
            display_unit: None,
        };
        Self::unplaced(causality, variability, kind, start, description.into())
    }

    /// This row under `name` at value reference `vr` (what `variables!` does).
    pub fn at(mut self, vr: u32, name: impl Into<Text>) -> Self {
        self.value_reference = vr;
        self.name = name.into();
        self
    }

    /// A continuous Real input with its start value.
    pub fn input(start: f64, unit: impl Into<Text>, d: impl Into<Text>) -> Self {
        Self::real(
            Causality::Input,
            Variability::Continuous,
            Some(start),
            unit,
            d,
        )
    }

    /// A continuous Real output (initial = calculated, no start value).
    pub fn output(unit: impl Into<Text>, d: impl Into<Text>) -> Self {
        Self::real(Causality::Output, Variability::Continuous, None, unit, d)
    }

    /// A fixed Real parameter; `.tunable()` makes it changeable during a run.
    pub fn parameter(start: f64, unit: impl Into<Text>, d: impl Into<Text>) -> Self {
        Self::real(
            Causality::Parameter,
            Variability::Fixed,
            Some(start),
            unit,
            d,
        )
    }

    /// A fixed enumeration parameter whose start is item number `start` (1-based).
    pub fn enumeration(
        type_name: &'static str,
        items: &'static [(&'static str, &'static str)],
        start: usize,
        description: impl Into<Text>,
    ) -> Self {
        let kind = Kind::Enumeration { type_name, items };
        let v = Self::unplaced(
            Causality::Parameter,
            Variability::Fixed,
            kind,
            Some(start as f64),
            description.into(),
        );
        v.range(1.0, items.len() as f64)
    }

    /// The Integer alias of the enumeration parameter `of` with these
    /// items, for importers that ignore Enumeration variables (libcosim): 0
    /// = as `of` says, otherwise the item's value, which wins.
    pub fn enumeration_alias(of: &str, items: &[(&str, &str)]) -> Self {
        let list: Vec<String> = (items.iter().enumerate())
            .map(|(i, (name, _))| format!("{} {name}", i + 1))
            .collect();
        let d = format!(
            "{of} as a number, for importers that ignore Enumeration variables (libcosim): \
             0 = as {of} says, {}",
            list.join(", ")
        );
        Self::integer(Causality::Parameter, Some(0), d).range(0.0, items.len() as f64)
    }

    /// A Boolean variable of the given causality (parameters are fixed,
    /// inputs and outputs discrete).
    pub fn boolean(causality: Causality, start: Option<bool>, d: impl Into<Text>) -> Self {
        Self::discrete(Kind::Boolean, causality, start.map(|b| b as u8 as f64), d)
    }

    /// An Integer variable (parameters fixed, others discrete).
    pub fn integer(causality: Causality, start: Option<i32>, d: impl Into<Text>) -> Self {
        Self::discrete(Kind::Integer, causality, start.map(f64::from), d)
    }

    fn discrete(
        kind: Kind,
        causality: Causality,
        start: Option<f64>,
        description: impl Into<Text>,
    ) -> Self {
        let variability = match causality {
            Causality::Parameter => Variability::Fixed,
            _ => Variability::Discrete,
        };
        Self::unplaced(causality, variability, kind, start, description.into())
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
        // The declared type: fmi2Integer and fmi3Int32 are 32 bits.
        if matches!(self.kind, Kind::Integer | Kind::Enumeration { .. })
            && !(f64::from(i32::MIN)..=f64::from(i32::MAX)).contains(&value)
        {
            return Err(format!(
                "{} = {x} is beyond the 32-bit integers of its type",
                self.name
            ));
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

    pub fn unit(&self) -> Option<&str> {
        match &self.kind {
            Kind::Real { unit, .. } => unit.as_deref(),
            _ => None,
        }
    }
}

/// What one line of `variables!` declares: one variable, or a family of
/// them at consecutive value references (an FMI 3.0 array).
pub enum Rows {
    One(Variable),
    /// Named `<family>_<label>`, each element's `name` holding its label.
    Family {
        description: Text,
        dims: Vec<usize>,
        elements: Vec<Variable>,
    },
}

impl From<Variable> for Rows {
    fn from(v: Variable) -> Self {
        Rows::One(v)
    }
}

impl Rows {
    /// A family of one variable per label, e.g. a gain per state: `row`
    /// makes the element of label number `i`.
    pub fn family(
        description: impl Into<Text>,
        labels: &[&str],
        row: impl Fn(usize) -> Variable,
    ) -> Rows {
        Rows::Family {
            description: description.into(),
            dims: vec![labels.len()],
            elements: (labels.iter().enumerate())
                .map(|(i, l)| row(i).at(u32::MAX, l.to_string()))
                .collect(),
        }
    }

    /// A family over two name lists, row-major: element (i, j) is labelled
    /// `<rows[i]>_<cols[j]>`, e.g. a gain matrix.
    pub fn matrix(
        description: impl Into<Text>,
        rows: &[&str],
        cols: &[&str],
        cell: impl Fn(usize, usize) -> Variable,
    ) -> Rows {
        let mut elements = Vec::with_capacity(rows.len() * cols.len());
        for (i, r) in rows.iter().enumerate() {
            for (j, c) in cols.iter().enumerate() {
                elements.push(cell(i, j).at(u32::MAX, format!("{r}_{c}")));
            }
        }
        Rows::Family {
            description: description.into(),
            dims: vec![rows.len(), cols.len()],
            elements,
        }
    }

    /// The rows under `name` from value reference `first` on.
    pub fn place(self, first: u32, name: &'static str) -> Vec<Variable> {
        match self {
            Rows::One(v) => vec![v.at(first, name)],
            Rows::Family {
                description,
                dims,
                elements,
            } => (elements.into_iter().zip(first..).enumerate())
                .map(|(index, (v, vr))| {
                    let label = v.name.clone();
                    let mut v = v.at(vr, format!("{name}_{label}"));
                    v.array = Some(ArrayOf {
                        name: name.into(),
                        description: description.clone(),
                        dims: dims.clone(),
                        index,
                    });
                    v
                })
                .collect(),
        }
    }
}

/// A model's variable table, one line per variable or family:
///
/// ```text
/// modeldesc::variables! {
///     u = 0 => V::input(0.0, "1", "Valve command").range(-10.0, 10.0);
///     xp = 10 => V::output("m", "Piston position (16)").display("mm");
///     Lbar = 390 => Rows::family("LQG gain L (36)", &STATES, |i| V::output(...));
/// }
/// ```
///
/// makes `pub mod vr` with `pub const u: u32 = 0;` … (a family's constant is
/// its first value reference) and `pub fn variables() -> Vec<Variable>`, the
/// rows in the order written. The C header and the model description are
/// made from the rows.
#[macro_export]
macro_rules! variables {
    ($($name:ident = $vr:literal => $row:expr;)*) => {
        /// Value references, one constant per variable (a family's is that of
        /// its first element), named as the variable is.
        #[allow(non_upper_case_globals)]
        pub mod vr {
            $(pub const $name: u32 = $vr;)*
        }

        /// The variable table, in the order of the declarations.
        pub fn variables() -> ::std::vec::Vec<$crate::Variable> {
            let mut rows = ::std::vec::Vec::new();
            $(rows.extend($crate::Rows::from($row).place($vr, stringify!($name)));)*
            rows
        }
    };
}
