//! The `fmiModelDescription` element both FMI versions write: its
//! attributes and the order of its children; each version supplies its own
//! identity attribute and the children whose content differs.

use serde::Serialize;

use crate::description::ModelDescription;
use crate::xml::{
    DefaultExperiment, LogCategories, UnitDefinitions, default_experiment, log_categories,
};

/// How the version names the model's identity (FMI 2.0 `guid`, FMI 3.0
/// `instantiationToken`), and whether it counts event indicators (FMI 2.0
/// only).
pub(crate) enum Identity<'a> {
    Guid(&'a str),
    Token(&'a str),
}

#[derive(Serialize)]
#[serde(rename = "fmiModelDescription")]
pub(crate) struct Envelope<'a, C, T, V, S> {
    #[serde(rename = "@fmiVersion")]
    fmi_version: &'static str,
    #[serde(rename = "@modelName")]
    model_name: &'a str,
    #[serde(rename = "@guid", skip_serializing_if = "Option::is_none")]
    guid: Option<&'a str>,
    #[serde(
        rename = "@instantiationToken",
        skip_serializing_if = "Option::is_none"
    )]
    instantiation_token: Option<&'a str>,
    #[serde(rename = "@description")]
    description: &'a str,
    #[serde(rename = "@version")]
    version: &'a str,
    #[serde(rename = "@generationTool")]
    generation_tool: &'static str,
    #[serde(rename = "@variableNamingConvention")]
    naming: &'static str,
    #[serde(
        rename = "@numberOfEventIndicators",
        skip_serializing_if = "Option::is_none"
    )]
    event_indicators: Option<u32>,
    #[serde(rename = "CoSimulation")]
    co_simulation: C,
    #[serde(
        rename = "UnitDefinitions",
        skip_serializing_if = "UnitDefinitions::is_empty"
    )]
    unit_definitions: UnitDefinitions,
    /// `None` when there are none.
    #[serde(rename = "TypeDefinitions", skip_serializing_if = "Option::is_none")]
    type_definitions: Option<T>,
    #[serde(rename = "LogCategories")]
    log_categories: LogCategories<'a>,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: DefaultExperiment,
    #[serde(rename = "ModelVariables")]
    model_variables: V,
    #[serde(rename = "ModelStructure")]
    model_structure: S,
}

/// The children whose content a version decides.
pub(crate) struct Parts<C, T, V, S> {
    pub co_simulation: C,
    pub unit_definitions: UnitDefinitions,
    pub type_definitions: Option<T>,
    pub model_variables: V,
    pub model_structure: S,
}

impl<'a, C, T, V, S> Envelope<'a, C, T, V, S> {
    pub(crate) fn new(
        fmi_version: &'static str,
        md: &'a ModelDescription,
        identity: Identity<'a>,
        parts: Parts<C, T, V, S>,
    ) -> Self {
        let (guid, instantiation_token, event_indicators) = match identity {
            Identity::Guid(g) => (Some(g), None, Some(0)),
            Identity::Token(t) => (None, Some(t), None),
        };
        Envelope {
            fmi_version,
            model_name: md.model_identifier,
            guid,
            instantiation_token,
            description: md.description,
            version: md.version,
            generation_tool: concat!("crane-fmu ", env!("CARGO_PKG_VERSION")),
            naming: "flat",
            event_indicators,
            co_simulation: parts.co_simulation,
            unit_definitions: parts.unit_definitions,
            type_definitions: parts.type_definitions,
            log_categories: log_categories(md),
            default_experiment: default_experiment(md),
            model_variables: parts.model_variables,
            model_structure: parts.model_structure,
        }
    }
}
