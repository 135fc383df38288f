//! `modelDescription.xml` of FMI 3.0 (schema `fmiModelDescription`,
//! fmiVersion 3.0) from the same typed description as the FMI 2.0 one:
//! `<Float64>`, `<Int32>`, `<Boolean>`, `<Enumeration>` variables,
//! `<EnumerationType>` definitions, an independent variable `time`, and
//! ModelStructure by value reference. Units, log categories and the
//! default experiment are written as for FMI 2.0.

use serde::Serialize;

use crate::description::ModelDescription;
use crate::envelope::{Envelope, Identity, Parts};
use crate::variable::{Kind, Variable};
use crate::xml::{
    Head, Item, boolean, dependency_lists, document, enumeration_types, opt_double,
    unit_definitions,
};

/// The value reference of the independent variable `time`, which FMI 3.0
/// requires and FMI 2.0 does not; no variable of the table may use it.
pub const TIME_VALUE_REFERENCE: u32 = 999_999;

#[derive(Serialize)]
struct CoSimulation<'a> {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'a str,
    #[serde(rename = "@needsExecutionTool")]
    needs_execution_tool: &'static str,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    once_per_process: &'static str,
    #[serde(rename = "@canGetAndSetFMUState")]
    get_set_state: &'static str,
    #[serde(rename = "@canSerializeFMUState")]
    serialize_state: &'static str,
    #[serde(rename = "@providesDirectionalDerivatives")]
    directional_derivatives: &'static str,
    #[serde(rename = "@providesAdjointDerivatives")]
    adjoint_derivatives: &'static str,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    variable_step: &'static str,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    max_output_derivative_order: u32,
    #[serde(rename = "@providesIntermediateUpdate")]
    intermediate_update: &'static str,
    #[serde(rename = "@mightReturnEarlyFromDoStep")]
    early_return: &'static str,
    #[serde(rename = "@hasEventMode")]
    event_mode: &'static str,
}

#[derive(Serialize)]
struct TypeDefinitions {
    #[serde(rename = "EnumerationType")]
    types: Vec<EnumerationType>,
}

impl TypeDefinitions {
    fn is_empty(&self) -> bool {
        self.types.is_empty()
    }
}

#[derive(Serialize)]
struct EnumerationType {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "Item")]
    items: Vec<Item>,
}

#[derive(Serialize)]
struct ModelVariables {
    #[serde(rename = "$value")]
    variables: Vec<VariableXml>,
}

/// One variable element; the element name is its type.
#[derive(Serialize)]
enum VariableXml {
    Float64(Attributes),
    Int32(Attributes),
    Boolean(Attributes),
    Enumeration(Attributes),
}

#[derive(Serialize)]
struct Attributes {
    #[serde(flatten)]
    head: Head,
    #[serde(rename = "@declaredType", skip_serializing_if = "Option::is_none")]
    declared_type: Option<&'static str>,
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    unit: Option<String>,
    #[serde(rename = "@displayUnit", skip_serializing_if = "Option::is_none")]
    display_unit: Option<&'static str>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<String>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<String>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<String>,
    #[serde(rename = "Dimension", skip_serializing_if = "Vec::is_empty")]
    dimensions: Vec<Dimension>,
}

#[derive(Serialize)]
struct Dimension {
    #[serde(rename = "@start")]
    start: usize,
}

#[derive(Serialize)]
struct ModelStructure {
    #[serde(rename = "Output")]
    outputs: Vec<Unknown>,
    #[serde(rename = "InitialUnknown")]
    initial_unknowns: Vec<Unknown>,
}

#[derive(Serialize)]
struct Unknown {
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@dependencies", skip_serializing_if = "Option::is_none")]
    dependencies: Option<String>,
    #[serde(rename = "@dependenciesKind", skip_serializing_if = "Option::is_none")]
    dependencies_kind: Option<String>,
}

fn variable(v: &Variable) -> VariableXml {
    let int = |x: f64| format!("{}", x as i64);
    let mut a = Attributes {
        head: Head::of(v),
        declared_type: None,
        unit: None,
        display_unit: None,
        min: None,
        max: None,
        start: None,
        dimensions: Vec::new(),
    };
    match &v.kind {
        Kind::Real { unit, display_unit } => {
            a.unit = unit.as_deref().map(str::to_string);
            a.display_unit = *display_unit;
            a.start = opt_double(v.start);
            a.min = opt_double(v.min.map(|b| b.value));
            a.max = opt_double(v.max.map(|b| b.value));
            VariableXml::Float64(a)
        }
        Kind::Integer | Kind::Enumeration { .. } => {
            a.start = v.start.map(int);
            a.min = v.min.map(|b| int(b.value));
            a.max = v.max.map(|b| int(b.value));
            match v.kind {
                Kind::Enumeration { type_name, .. } => {
                    a.declared_type = Some(type_name);
                    VariableXml::Enumeration(a)
                }
                _ => VariableXml::Int32(a),
            }
        }
        Kind::Boolean => {
            a.start = v.start.map(|s| boolean(s != 0.0).to_string());
            VariableXml::Boolean(a)
        }
    }
}

fn time() -> VariableXml {
    VariableXml::Float64(Attributes {
        head: Head {
            name: "time".into(),
            value_reference: TIME_VALUE_REFERENCE,
            description: "Simulation time".into(),
            causality: "independent",
            variability: "continuous",
            initial: None,
        },
        declared_type: None,
        unit: Some("s".into()),
        display_unit: None,
        min: None,
        max: None,
        start: None,
        dimensions: Vec::new(),
    })
}

/// The FMI 3.0 variables of `md`: each scalar, and each family once, at
/// its first element, as an array.
fn fmi3_variables(md: &ModelDescription) -> impl Iterator<Item = (usize, &Variable)> {
    (md.variables.iter().enumerate()).filter(|(_, v)| v.array.as_ref().is_none_or(|a| a.index == 0))
}

/// The array variable of the family whose first element is `first`, with
/// its elements `all` (consecutive in the table): a unit, display unit or
/// bound only if every element has the same; the start values as a list.
fn array(first: &Variable, all: &[Variable]) -> VariableXml {
    let a = first.array.as_ref().expect("an array's first element");
    let elements = &all[..a.dims.iter().product::<usize>()];
    let common = |f: &dyn Fn(&Variable) -> Option<String>| {
        let x = f(&elements[0]);
        elements.iter().all(|e| f(e) == x).then_some(x).flatten()
    };
    let VariableXml::Float64(mut x) = variable(first) else {
        unreachable!("families are Real (checked by the description's problems)")
    };
    x.head.name = a.name.to_string();
    x.head.description = a.description.to_string();
    x.unit = common(&|e| e.unit().map(str::to_string));
    x.display_unit = common(&|e| match &e.kind {
        Kind::Real { display_unit, .. } => display_unit.map(str::to_string),
        _ => None,
    })
    .and(x.display_unit);
    x.min = common(&|e| opt_double(e.min.map(|b| b.value)));
    x.max = common(&|e| opt_double(e.max.map(|b| b.value)));
    x.start = (elements.iter())
        .map(|e| opt_double(e.start))
        .collect::<Option<Vec<_>>>()
        .map(|s| s.join(" "));
    x.dimensions = a.dims.iter().map(|&start| Dimension { start }).collect();
    VariableXml::Float64(x)
}

fn type_definitions(md: &ModelDescription) -> TypeDefinitions {
    let types = (enumeration_types(md).into_iter())
        .map(|(name, items)| EnumerationType { name, items })
        .collect();
    TypeDefinitions { types }
}

/// The outputs with their exact dependencies on the inputs (by value
/// reference; an empty list: no direct feedthrough), and the initial
/// unknowns, which depend on every known (no `dependencies`).
fn model_structure(md: &ModelDescription) -> ModelStructure {
    let vr = |index: usize| md.variables[index - 1].value_reference;
    let fmi3 = |index: &usize| {
        md.variables[index - 1]
            .array
            .as_ref()
            .is_none_or(|a| a.index == 0)
    };
    let outputs = (md.outputs().into_iter())
        .filter(fmi3)
        .map(|index| {
            let (dependencies, dependencies_kind) = dependency_lists(md, index, vr);
            Unknown {
                value_reference: vr(index),
                dependencies: Some(dependencies),
                dependencies_kind,
            }
        })
        .collect();
    let initial_unknowns = (md.initial_unknowns().into_iter())
        .filter(fmi3)
        .map(|index| Unknown {
            value_reference: vr(index),
            dependencies: None,
            dependencies_kind: None,
        })
        .collect();
    ModelStructure {
        outputs,
        initial_unknowns,
    }
}

/// Serialize `md` as FMI 3.0 with the instantiation token `token`.
pub fn to_xml3(md: &ModelDescription, token: &str) -> String {
    let mut variables = vec![time()];
    variables.extend(fmi3_variables(md).map(|(i, v)| match v.array {
        Some(_) => array(v, &md.variables[i..]),
        None => variable(v),
    }));
    let parts = Parts {
        co_simulation: CoSimulation {
            model_identifier: md.model_identifier,
            needs_execution_tool: "false",
            once_per_process: "false",
            get_set_state: "true",
            serialize_state: "true",
            directional_derivatives: "false",
            adjoint_derivatives: "false",
            variable_step: "true",
            max_output_derivative_order: 0,
            intermediate_update: "false",
            early_return: "false",
            event_mode: "false",
        },
        unit_definitions: unit_definitions(md, &["s"]), // the unit of `time`
        type_definitions: Some(type_definitions(md)).filter(|t| !t.is_empty()),
        model_variables: ModelVariables { variables },
        model_structure: model_structure(md),
    };
    let root = Envelope::new("3.0", md, Identity::Token(token), parts);
    document(&root)
}
