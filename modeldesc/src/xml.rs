//! `modelDescription.xml` (FMI 2.0 schema `fmiModelDescription`), written
//! with serde + quick-xml. The structs below mirror the schema's elements
//! in its order; absent options write no attribute at all.

use serde::Serialize;

use crate::description::ModelDescription;
use crate::envelope::{Envelope, Identity, Parts};
use crate::variable::{Causality, DependencyKind, Initial, Kind, Variability, Variable};

/// An xs:double that reads back bit-exact: Rust's shortest round-trip form,
/// plain for magnitudes in [1e-3, 1e7), with exponent otherwise; INF, -INF
/// and NaN as xs:double spells them.
pub fn xs_double(x: f64) -> String {
    if x.is_nan() {
        return "NaN".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "INF".into() } else { "-INF".into() };
    }
    if x == 0.0 || (1e-3..1e7).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

pub(crate) fn opt_double(x: Option<f64>) -> Option<String> {
    x.map(xs_double)
}

pub(crate) fn boolean(b: bool) -> &'static str {
    if b { "true" } else { "false" }
}

#[derive(Serialize)]
struct CoSimulation<'a> {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'a str,
    #[serde(rename = "@needsExecutionTool")]
    needs_execution_tool: &'static str,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    variable_step: &'static str,
    #[serde(rename = "@canInterpolateInputs")]
    interpolate_inputs: &'static str,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    max_output_derivative_order: u32,
    #[serde(rename = "@canRunAsynchronuously")]
    asynchronous: &'static str,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    once_per_process: &'static str,
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    no_memory_management: &'static str,
    #[serde(rename = "@canGetAndSetFMUstate")]
    get_set_state: &'static str,
    #[serde(rename = "@canSerializeFMUstate")]
    serialize_state: &'static str,
    #[serde(rename = "@providesDirectionalDerivative")]
    directional_derivative: &'static str,
}

#[derive(Serialize)]
pub(crate) struct UnitDefinitions {
    #[serde(rename = "Unit")]
    units: Vec<UnitXml>,
}

impl UnitDefinitions {
    pub(crate) fn is_empty(&self) -> bool {
        self.units.is_empty()
    }
}

#[derive(Serialize)]
pub(crate) struct UnitXml {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "BaseUnit")]
    base: BaseUnitXml,
    #[serde(rename = "DisplayUnit")]
    display: Vec<DisplayUnitXml>,
}

fn skip_zero(x: &i32) -> bool {
    *x == 0
}

#[derive(Serialize)]
pub(crate) struct BaseUnitXml {
    #[serde(rename = "@kg", skip_serializing_if = "skip_zero")]
    kg: i32,
    #[serde(rename = "@m", skip_serializing_if = "skip_zero")]
    m: i32,
    #[serde(rename = "@s", skip_serializing_if = "skip_zero")]
    s: i32,
    #[serde(rename = "@rad", skip_serializing_if = "skip_zero")]
    rad: i32,
}

#[derive(Serialize)]
pub(crate) struct DisplayUnitXml {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@factor")]
    factor: String,
}

#[derive(Serialize)]
struct TypeDefinitions {
    #[serde(rename = "SimpleType")]
    types: Vec<SimpleType>,
}

impl TypeDefinitions {
    fn is_empty(&self) -> bool {
        self.types.is_empty()
    }
}

#[derive(Serialize)]
struct SimpleType {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "Enumeration")]
    enumeration: EnumerationType,
}

#[derive(Serialize)]
struct EnumerationType {
    #[serde(rename = "Item")]
    items: Vec<Item>,
}

#[derive(Serialize)]
pub(crate) struct Item {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@value")]
    value: usize,
    #[serde(rename = "@description")]
    description: &'static str,
}

#[derive(Serialize)]
pub(crate) struct LogCategories<'a> {
    #[serde(rename = "Category")]
    categories: Vec<Category<'a>>,
}

#[derive(Serialize)]
pub(crate) struct Category<'a> {
    #[serde(rename = "@name")]
    name: &'a str,
    #[serde(rename = "@description")]
    description: &'a str,
}

#[derive(Serialize)]
pub(crate) struct DefaultExperiment {
    #[serde(rename = "@startTime")]
    start_time: String,
    #[serde(rename = "@stopTime")]
    stop_time: String,
    #[serde(rename = "@tolerance")]
    tolerance: String,
    #[serde(rename = "@stepSize")]
    step_size: String,
}

#[derive(Serialize)]
struct ModelVariables {
    #[serde(rename = "ScalarVariable")]
    variables: Vec<ScalarVariable>,
}

/// The attributes every variable opens with, in both versions.
#[derive(Serialize)]
pub(crate) struct Head {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    #[serde(rename = "@description", skip_serializing_if = "String::is_empty")]
    pub description: String,
    #[serde(rename = "@causality")]
    pub causality: &'static str,
    #[serde(rename = "@variability")]
    pub variability: &'static str,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    pub initial: Option<&'static str>,
}

impl Head {
    pub(crate) fn of(v: &Variable) -> Self {
        Head {
            name: v.name.to_string(),
            value_reference: v.value_reference,
            description: v.description.to_string(),
            causality: causality(v.causality),
            variability: variability(v.variability),
            initial: initial_attribute(v),
        }
    }
}

#[derive(Serialize)]
struct ScalarVariable {
    #[serde(flatten)]
    head: Head,
    #[serde(rename = "Real", skip_serializing_if = "Option::is_none")]
    real: Option<RealXml>,
    #[serde(rename = "Integer", skip_serializing_if = "Option::is_none")]
    integer: Option<TypedXml>,
    #[serde(rename = "Boolean", skip_serializing_if = "Option::is_none")]
    boolean: Option<TypedXml>,
    #[serde(rename = "Enumeration", skip_serializing_if = "Option::is_none")]
    enumeration: Option<TypedXml>,
}

#[derive(Serialize)]
struct RealXml {
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    unit: Option<String>,
    #[serde(rename = "@displayUnit", skip_serializing_if = "Option::is_none")]
    display_unit: Option<&'static str>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<String>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<String>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<String>,
}

/// Integer, Boolean and Enumeration: start (and declaredType, min, max).
#[derive(Serialize)]
struct TypedXml {
    #[serde(rename = "@declaredType", skip_serializing_if = "Option::is_none")]
    declared_type: Option<&'static str>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<String>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<String>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<String>,
}

#[derive(Serialize)]
struct ModelStructure {
    #[serde(rename = "Outputs", skip_serializing_if = "Unknowns::is_empty")]
    outputs: Unknowns,
    #[serde(rename = "InitialUnknowns", skip_serializing_if = "Unknowns::is_empty")]
    initial_unknowns: Unknowns,
}

#[derive(Serialize)]
struct Unknowns {
    #[serde(rename = "Unknown")]
    unknowns: Vec<Unknown>,
}

impl Unknowns {
    fn is_empty(&self) -> bool {
        self.unknowns.is_empty()
    }
    /// Unknowns without `dependencies`: each depends on every known.
    fn of(indices: Vec<usize>) -> Self {
        Unknowns {
            unknowns: (indices.into_iter())
                .map(|index| Unknown {
                    index,
                    dependencies: None,
                    dependencies_kind: None,
                })
                .collect(),
        }
    }

    /// The outputs with their exact `dependencies` on the inputs (an empty
    /// list: no direct feedthrough).
    fn outputs(md: &ModelDescription) -> Self {
        let unknowns = (md.outputs().into_iter())
            .map(|index| {
                let (dependencies, dependencies_kind) = dependency_lists(md, index, |i| i);
                Unknown {
                    index,
                    dependencies: Some(dependencies),
                    dependencies_kind,
                }
            })
            .collect();
        Unknowns { unknowns }
    }
}

#[derive(Serialize)]
struct Unknown {
    #[serde(rename = "@index")]
    index: usize,
    #[serde(rename = "@dependencies", skip_serializing_if = "Option::is_none")]
    dependencies: Option<String>,
    #[serde(rename = "@dependenciesKind", skip_serializing_if = "Option::is_none")]
    dependencies_kind: Option<String>,
}

/// The `dependencies` of the output at 1-based `index`, each known named by
/// `name(index)` (an index in FMI 2.0, a value reference in FMI 3.0), and
/// its `dependenciesKind` where there are any.
pub(crate) fn dependency_lists<T: std::fmt::Display>(
    md: &ModelDescription,
    index: usize,
    name: impl Fn(usize) -> T,
) -> (String, Option<String>) {
    let deps = md.dependencies(&md.variables[index - 1]);
    let join = |f: &dyn Fn(&(usize, DependencyKind)) -> String| {
        deps.iter().map(f).collect::<Vec<_>>().join(" ")
    };
    let names = join(&|(i, _)| name(*i).to_string());
    let kinds = (!deps.is_empty()).then(|| join(&|(_, k)| dependency_kind(*k).to_string()));
    (names, kinds)
}

fn dependency_kind(k: DependencyKind) -> &'static str {
    match k {
        DependencyKind::Dependent => "dependent",
        DependencyKind::Constant => "constant",
        DependencyKind::Fixed => "fixed",
        DependencyKind::Tunable => "tunable",
        DependencyKind::Discrete => "discrete",
    }
}

pub(crate) fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
    }
}

pub(crate) fn variability(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

/// `initial`, written only where the standard allows a choice (both versions).
pub(crate) fn initial_attribute(v: &Variable) -> Option<&'static str> {
    match (v.causality, v.initial()) {
        (Causality::Output | Causality::Local, Initial::Exact) => Some("exact"),
        (Causality::CalculatedParameter, Initial::Approx) => Some("approx"),
        _ => None,
    }
}

fn scalar_variable(v: &Variable) -> ScalarVariable {
    let int = |x: f64| format!("{}", x as i64);
    let typed = |declared_type| TypedXml {
        declared_type,
        start: v.start.map(int),
        min: v.min.map(|b| int(b.value)),
        max: v.max.map(|b| int(b.value)),
    };
    let mut sv = ScalarVariable {
        head: Head::of(v),
        real: None,
        integer: None,
        boolean: None,
        enumeration: None,
    };
    match &v.kind {
        Kind::Real { unit, display_unit } => {
            sv.real = Some(RealXml {
                unit: unit.as_deref().map(str::to_string),
                display_unit: *display_unit,
                start: opt_double(v.start),
                min: opt_double(v.min.map(|b| b.value)),
                max: opt_double(v.max.map(|b| b.value)),
            })
        }
        Kind::Integer => sv.integer = Some(typed(None)),
        Kind::Enumeration { type_name, .. } => sv.enumeration = Some(typed(Some(type_name))),
        Kind::Boolean => {
            sv.boolean = Some(TypedXml {
                declared_type: None,
                start: v.start.map(|s| boolean(s != 0.0).to_string()),
                min: None,
                max: None,
            })
        }
    }
    sv
}

/// Each enumeration type the variables use, once, with its items (values 1, 2, ...).
pub(crate) fn enumeration_types(md: &ModelDescription) -> Vec<(&'static str, Vec<Item>)> {
    let mut types: Vec<(&'static str, Vec<Item>)> = Vec::new();
    for v in &md.variables {
        if let Kind::Enumeration { type_name, items } = v.kind
            && !types.iter().any(|t| t.0 == type_name)
        {
            let items = (items.iter().enumerate())
                .map(|(i, &(name, description))| Item {
                    name,
                    value: i + 1,
                    description,
                })
                .collect();
            types.push((type_name, items));
        }
    }
    types
}

fn type_definitions(md: &ModelDescription) -> TypeDefinitions {
    let types = (enumeration_types(md).into_iter())
        .map(|(name, items)| SimpleType {
            name,
            enumeration: EnumerationType { items },
        })
        .collect();
    TypeDefinitions { types }
}

/// Serialize `md` with the given GUID (empty for the hash input).
pub fn to_xml(md: &ModelDescription, guid: &str) -> String {
    let parts = Parts {
        co_simulation: CoSimulation {
            model_identifier: md.model_identifier,
            needs_execution_tool: "false",
            variable_step: "true",
            interpolate_inputs: "false",
            max_output_derivative_order: 0,
            asynchronous: "false",
            once_per_process: "false",
            no_memory_management: "true",
            get_set_state: "true",
            serialize_state: "true",
            directional_derivative: "false",
        },
        unit_definitions: unit_definitions(md, &[]),
        type_definitions: Some(type_definitions(md)).filter(|t| !t.is_empty()),
        model_variables: ModelVariables {
            variables: md.variables.iter().map(scalar_variable).collect(),
        },
        model_structure: ModelStructure {
            outputs: Unknowns::outputs(md),
            initial_unknowns: Unknowns::of(md.initial_unknowns()),
        },
    };
    let root = Envelope::new("2.0", md, Identity::Guid(guid), parts);
    document(&root)
}

/// The units the variables name and the `extra` ones, with their display
/// units (both versions).
pub(crate) fn unit_definitions(md: &ModelDescription, extra: &[&str]) -> UnitDefinitions {
    let mut named = md.units();
    for e in extra {
        if !named.iter().any(|u| u.name == *e) {
            named.push(crate::units::unit(e).expect("a unit expression"));
        }
    }
    let units = (named.into_iter())
        .map(|u| UnitXml {
            name: u.name,
            base: BaseUnitXml {
                kg: u.base.kg,
                m: u.base.m,
                s: u.base.s,
                rad: u.base.rad,
            },
            display: (u.display.iter())
                .map(|d| DisplayUnitXml {
                    name: d.name,
                    factor: xs_double(d.factor),
                })
                .collect(),
        })
        .collect();
    UnitDefinitions { units }
}

pub(crate) fn log_categories(md: &ModelDescription) -> LogCategories<'_> {
    LogCategories {
        categories: (md.log_categories.iter())
            .map(|&(name, description)| Category { name, description })
            .collect(),
    }
}

pub(crate) fn default_experiment(md: &ModelDescription) -> DefaultExperiment {
    let e = &md.default_experiment;
    DefaultExperiment {
        start_time: xs_double(e.start_time),
        stop_time: xs_double(e.stop_time),
        tolerance: xs_double(e.tolerance),
        step_size: xs_double(e.step_size),
    }
}

/// The XML document of a serializable root element, indented.
pub(crate) fn document(root: &impl Serialize) -> String {
    let mut body = String::new();
    let mut ser = quick_xml::se::Serializer::new(&mut body);
    ser.indent(' ', 2);
    root.serialize(ser)
        .expect("the model description is always serializable");
    format!("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{body}\n")
}

#[cfg(test)]
mod tests {
    use super::xs_double;

    #[test]
    fn doubles_read_back_bit_exact() {
        for x in [
            1.2272e-2,
            8.4234e-3,
            6.0e4,
            2.0e-11,
            1.0e9,
            0.1,
            1.0 / 3.0,
            -0.0,
            5e-324,
            f64::MAX,
        ] {
            let s = xs_double(x);
            assert_eq!(
                s.parse::<f64>().unwrap().to_bits(),
                x.to_bits(),
                "{x} -> {s}"
            );
        }
        assert_eq!(xs_double(2.0e-11), "2e-11");
        assert_eq!(xs_double(60000.0), "60000");
        assert_eq!(xs_double(f64::INFINITY), "INF");
        assert_eq!(xs_double(f64::NEG_INFINITY), "-INF");
        assert_eq!(xs_double(f64::NAN), "NaN");
    }
}
