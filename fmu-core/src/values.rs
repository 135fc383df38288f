//! The values of one instance's variables, indexed by value reference, and
//! the rules of who may set what when (FMI 2.0 §3.2.3, §4.2.4).

use modeldesc::{Causality, Kind, ModelDescription, Variability, Variable};

use crate::state::State;

/// The variable table with a value-reference index, shared by the
/// instance's checks.
pub struct Table {
    pub variables: Vec<Variable>,
    /// Position in `variables` of each value reference.
    index: Vec<Option<usize>>,
    /// (value reference, name) of the Real outputs.
    pub outputs: Vec<(u32, modeldesc::Text)>,
}

impl Table {
    pub fn new(md: &ModelDescription) -> Self {
        let n = md
            .variables
            .iter()
            .map(|v| v.value_reference as usize + 1)
            .max()
            .unwrap_or(0);
        let mut index = vec![None; n];
        for (i, v) in md.variables.iter().enumerate() {
            index[v.value_reference as usize] = Some(i);
        }
        let outputs = (md.variables.iter())
            .filter(|v| v.causality == Causality::Output && matches!(v.kind, Kind::Real { .. }))
            .map(|v| (v.value_reference, v.name.clone()))
            .collect();
        Table {
            variables: md.variables.clone(),
            index,
            outputs,
        }
    }

    pub fn get(&self, vr: u32) -> Option<&Variable> {
        let i = (*self.index.get(vr as usize)?)?;
        Some(&self.variables[i])
    }

    /// How many values the variable `vr` holds through `ty` (what an FMI
    /// 3.0 get or set counts in `nValues`): an array's elements, else 1.
    pub fn size(&self, ty: ScalarType, vr: u32) -> usize {
        self.elements(ty, vr).map_or(1, |r| r.count())
    }

    /// The value references a get or set of `vr` through `ty` covers: in
    /// FMI 3.0 a family is one array variable, named by its first
    /// element's value reference, covering all its elements; its other
    /// elements are no FMI 3.0 variables. In FMI 2.0 every element is a
    /// scalar of its own.
    pub fn elements(
        &self,
        ty: ScalarType,
        vr: u32,
    ) -> Result<std::ops::RangeInclusive<u32>, String> {
        let fmi3 = matches!(
            ty,
            ScalarType::Float64 | ScalarType::Int32 | ScalarType::Int64
        );
        match self.get(vr).and_then(|v| v.array.as_ref()) {
            Some(a) if fmi3 && a.index == 0 => {
                Ok(vr..=vr + a.dims.iter().product::<usize>() as u32 - 1)
            }
            Some(a) if fmi3 => Err(format!(
                "value reference {vr} is element {} of the array {} (value reference {}), \
                 which FMI 3.0 reads and writes whole",
                a.index,
                a.name,
                vr - a.index as u32
            )),
            _ => Ok(vr..=vr),
        }
    }

    /// `vrs` with each FMI 3.0 array replaced by its elements' value
    /// references, without allocating (a master's cycle must not).
    pub fn flatten<'a>(
        &'a self,
        ty: ScalarType,
        vrs: &'a [u32],
    ) -> Result<impl Iterator<Item = u32> + Clone + 'a, String> {
        for &vr in vrs {
            self.elements(ty, vr)?;
        }
        Ok((vrs.iter()).flat_map(move |&vr| self.elements(ty, vr).unwrap_or(vr..=vr)))
    }

    /// The start values, indexed by value reference (outputs start at 0).
    pub fn start_values(&self) -> Values {
        let mut data = vec![0.0; self.index.len()];
        for v in &self.variables {
            data[v.value_reference as usize] = v.start.unwrap_or(0.0);
        }
        Values { data }
    }
}

/// The outputs of `md` that `write` leaves unwritten in `values` (each is
/// preset to NaN first): a model's `outputs` must write all of them.
pub fn unwritten_outputs(
    md: &ModelDescription,
    values: &mut Values,
    write: impl FnOnce(&mut Values),
) -> Vec<String> {
    let outputs: Vec<&Variable> = md.outputs().iter().map(|&i| &md.variables[i - 1]).collect();
    for v in &outputs {
        values.set(v.value_reference, f64::NAN);
    }
    write(values);
    (outputs.iter())
        .filter(|v| values.real(v.value_reference).is_nan())
        .map(|v| v.name.to_string())
        .collect()
}

/// The type of a get/set function (FMI 2.0: Real, Integer, Boolean,
/// String; FMI 3.0: Float64, Int32, Int64, Boolean, String and the types no
/// variable of this project has).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ScalarType {
    Real,
    /// FMI 2.0 Integer: Integer and Enumeration variables.
    Integer,
    Boolean,
    String,
    /// FMI 3.0 Float64: Real variables and the independent variable `time`.
    Float64,
    /// FMI 3.0 Int32: Integer variables.
    Int32,
    /// FMI 3.0 Int64: Enumeration variables (FMI 3.0 §2.4.7.6).
    Int64,
    /// An FMI 3.0 type that no variable has (Float32, Int8, ..., Binary, Clock).
    Other(&'static str),
}

impl ScalarType {
    /// Whether a variable of `kind` is read and written through this type's functions.
    pub fn matches(self, kind: &Kind) -> bool {
        matches!(
            (self, kind),
            (ScalarType::Real | ScalarType::Float64, Kind::Real { .. })
                | (
                    ScalarType::Integer,
                    Kind::Integer | Kind::Enumeration { .. }
                )
                | (ScalarType::Int32, Kind::Integer)
                | (ScalarType::Int64, Kind::Enumeration { .. })
                | (ScalarType::Boolean, Kind::Boolean)
        )
    }

    /// The name the API gives the type.
    pub fn name(self) -> &'static str {
        match self {
            ScalarType::Real => "Real",
            ScalarType::Integer => "Integer",
            ScalarType::Boolean => "Boolean",
            ScalarType::String => "String",
            ScalarType::Float64 => "Float64",
            ScalarType::Int32 => "Int32",
            ScalarType::Int64 => "Int64",
            ScalarType::Other(name) => name,
        }
    }
}

/// What a set does to a variable besides storing it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Effect {
    /// An input, or a parameter before initialization ends.
    Store,
    /// A tunable parameter changed during the run: the model must retune.
    Retune,
}

/// Whether `v` may be set in `state` (FMI 2.0 §4.2.4, "fmi2SetXXX").
pub fn settable(v: &Variable, state: State) -> Result<Effect, String> {
    let what = match (v.causality, v.variability) {
        (Causality::Input, _) => return Ok(Effect::Store),
        (Causality::Parameter, Variability::Tunable) if state == State::StepComplete => {
            return Ok(Effect::Retune);
        }
        (Causality::Parameter, _)
            if matches!(state, State::Instantiated | State::InitializationMode) =>
        {
            return Ok(Effect::Store);
        }
        (Causality::Parameter, _) => {
            "a fixed parameter can only be set before ExitInitializationMode"
        }
        (Causality::Output, _) => "it is an output",
        (Causality::CalculatedParameter, _) => "it is a calculated parameter",
        (Causality::Local, _) => "it is a local variable",
    };
    Err(format!(
        "{} (value reference {}) cannot be set: {what}",
        v.name, v.value_reference
    ))
}

/// The instance's values, one f64 per value reference (integers, booleans
/// and enumerations are stored exactly as f64).
#[derive(Clone, Debug, PartialEq)]
pub struct Values {
    data: Vec<f64>,
}

impl Values {
    /// A Real by value reference.
    pub fn real(&self, vr: u32) -> f64 {
        self.data[vr as usize]
    }

    pub fn integer(&self, vr: u32) -> i32 {
        self.data[vr as usize] as i32
    }

    /// An enumeration that also has an Integer alias (`<name>_code`, 0 =
    /// "as the enumeration says") for importers that ignore Enumeration
    /// variables, such as libcosim: a non-zero alias wins.
    pub fn enumeration(&self, vr: u32, alias: u32) -> i32 {
        match self.integer(alias) {
            0 => self.integer(vr),
            code => code,
        }
    }

    pub fn boolean(&self, vr: u32) -> bool {
        self.data[vr as usize] != 0.0
    }

    pub fn set(&mut self, vr: u32, value: f64) {
        self.data[vr as usize] = value;
    }

    pub fn as_slice(&self) -> &[f64] {
        &self.data
    }

    /// The same table's values from a saved slice; `None` if the length differs.
    pub fn from_slice(&self, data: &[f64]) -> Option<Values> {
        (data.len() == self.data.len()).then(|| Values {
            data: data.to_vec(),
        })
    }
}
