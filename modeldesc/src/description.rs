//! The typed model description: what an FMU says about itself.

use crate::variable::{Causality, DependencyKind, Initial, Kind, Variable};
use crate::{guid, units, xml};

#[derive(Clone, Debug, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub tolerance: f64,
    pub step_size: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct ModelDescription {
    /// Model name and model identifier (the binary's file name), e.g. `CranePlant`.
    pub model_identifier: &'static str,
    pub description: &'static str,
    pub version: &'static str,
    pub variables: Vec<Variable>,
    /// (name, description) of each log category.
    pub log_categories: &'static [(&'static str, &'static str)],
    pub default_experiment: DefaultExperiment,
    /// HTML fragment for `documentation/index.html`: what the model is and
    /// the equations it implements. The variable table is added from `variables`.
    pub documentation: &'static str,
}

impl ModelDescription {
    /// The variable with this value reference.
    pub fn variable(&self, value_reference: u32) -> Option<&Variable> {
        self.variables
            .iter()
            .find(|v| v.value_reference == value_reference)
    }

    /// The variable with this name.
    pub fn by_name(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// 1-based indices of the outputs (ModelStructure/Outputs).
    pub fn outputs(&self) -> Vec<usize> {
        self.indices(|v| v.causality == Causality::Output)
    }

    /// 1-based indices of the initial unknowns of a co-simulation FMU:
    /// outputs with initial approx/calculated and calculated parameters
    /// (FMI 2.0 §2.2.8; no states or derivatives in co-simulation).
    pub fn initial_unknowns(&self) -> Vec<usize> {
        self.indices(|v| match v.causality {
            Causality::Output => v.initial() != Initial::Exact,
            Causality::CalculatedParameter => true,
            _ => false,
        })
    }

    /// 1-based indices of the inputs `v` feeds through from, with their kinds
    /// (ModelStructure/Outputs `dependencies`, `dependenciesKind`).
    pub fn dependencies(&self, v: &Variable) -> Vec<(usize, DependencyKind)> {
        let mut deps: Vec<_> = (v.feedthrough.iter())
            .filter_map(|&(input, kind)| {
                let i = self.variables.iter().position(|w| w.name == input)?;
                Some((i + 1, kind))
            })
            .collect();
        deps.sort_by_key(|&(i, _)| i);
        deps
    }

    fn indices(&self, keep: impl Fn(&Variable) -> bool) -> Vec<usize> {
        (self.variables.iter().enumerate())
            .filter(|(_, v)| keep(v))
            .map(|(i, _)| i + 1)
            .collect()
    }

    /// The units the variables name, in the order of their first use
    /// (names that are no unit expression are left out: see `problems`).
    pub fn units(&self) -> Vec<units::Unit> {
        let mut out: Vec<units::Unit> = Vec::new();
        for u in self.variables.iter().filter_map(Variable::unit) {
            if !out.iter().any(|d| d.name == u)
                && let Ok(def) = units::unit(u)
            {
                out.push(def);
            }
        }
        out
    }

    /// Problems that would make the description invalid; empty when it is sound.
    pub fn problems(&self) -> Vec<String> {
        let mut out = Vec::new();
        for (i, v) in self.variables.iter().enumerate() {
            if v.name == "time" || v.value_reference == crate::xml3::TIME_VALUE_REFERENCE {
                out.push(format!(
                    "{}: the name time and value reference {} belong to FMI 3.0's independent variable",
                    v.name,
                    crate::xml3::TIME_VALUE_REFERENCE
                ));
            }
            for w in &self.variables[..i] {
                if w.name == v.name {
                    out.push(format!("duplicate variable name {}", v.name));
                }
                if w.value_reference == v.value_reference {
                    out.push(format!(
                        "{} and {} share value reference {}",
                        w.name, v.name, v.value_reference
                    ));
                }
            }
            if v.name.is_empty() || v.value_reference == u32::MAX {
                out.push(format!(
                    "a variable without name or value reference: {:?}",
                    v.description
                ));
            }
            if let Kind::Real { unit, display_unit } = &v.kind {
                match unit.as_deref().map(|u| (u, units::unit(u))) {
                    Some((_, Err(e))) => out.push(format!("{}: {e}", v.name)),
                    Some((_, Ok(def))) => {
                        if let Some(d) =
                            display_unit.filter(|d| !def.display.iter().any(|x| x.name == *d))
                        {
                            out.push(format!(
                                "{}: display unit {d} is not defined for {}",
                                v.name, def.name
                            ));
                        }
                    }
                    None if display_unit.is_some() => {
                        out.push(format!("{}: display unit without unit", v.name))
                    }
                    None => {}
                }
            }
            let needs_start = matches!(v.causality, Causality::Parameter | Causality::Input);
            if needs_start != v.start.is_some() && v.causality != Causality::Local {
                out.push(format!(
                    "{}: start value must be given exactly for parameters and inputs",
                    v.name
                ));
            }
            if let Some(s) = v.start
                && let Err(e) = v.check(s)
            {
                out.push(format!("start value: {e}"));
            }
            if !v.feedthrough.is_empty() && v.causality != Causality::Output {
                out.push(format!(
                    "{}: only an output can feed through from inputs",
                    v.name
                ));
            }
            for &(input, _) in v.feedthrough {
                if !self
                    .by_name(input)
                    .is_some_and(|i| i.causality == Causality::Input)
                {
                    out.push(format!(
                        "{}: feeds through from {input}, which is no input",
                        v.name
                    ));
                }
            }
        }
        out
    }

    /// The GUID: a hash of the description's content (the XML without the GUID).
    pub fn guid(&self) -> String {
        guid::from_hash(self.content_hash())
    }

    /// The hash the GUID writes.
    pub fn content_hash(&self) -> u128 {
        guid::fnv1a_128(xml::to_xml(self, "").as_bytes())
    }

    /// `modelDescription.xml` with the GUID filled in.
    pub fn to_xml(&self) -> String {
        xml::to_xml(self, &self.guid())
    }

    /// The FMI 3.0 `modelDescription.xml`; its instantiation token is the
    /// GUID of the FMI 2.0 one, the hash of the same content.
    pub fn to_xml3(&self) -> String {
        crate::xml3::to_xml3(self, &self.guid())
    }
}
