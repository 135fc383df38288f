//! What an FMU says about itself: the typed FMI 2.0 model description
//! (variables, units, capabilities, model structure), its XML, its GUID and
//! the `.fmu` packager. Knows nothing of cranes or of the C ABI.

pub mod description;
mod envelope;
pub mod guid;
pub mod html;
pub mod number;
pub mod package;
pub mod units;
pub mod variable;
pub mod xml;
pub mod xml3;

pub use description::{DefaultExperiment, ModelDescription};
pub use number::Num;
pub use variable::{
    Bound, Causality, DependencyKind, Initial, Kind, Rows, Text, Variability, Variable,
};
