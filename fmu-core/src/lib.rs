//! The FMI instance core that the `fmi2` and `fmi3` ABI crates share, for
//! every model of the project; it never knows what a crane is. A model
//! crate implements [`Model`] and names itself with [`export_model!`],
//! which exports both APIs from its library.
//!
//! The modules, each using only those above it:
//! `status`, `state` (instance states, the `Rule` a state table answers),
//! `logger`, `snapshot` (FMU-state bytes), `values` (variable table, value
//! types, who may set what), `model`, `component` (what an ABI crate calls),
//! `instance` (the FMI semantics over a `Model`), `export` (the model
//! hook), `registry`, `pointers`, `fmu_state`, `boundary` (the call
//! wrapper of every FMI function).

pub mod boundary;
pub mod component;
pub mod export;
pub mod fmu_state;
pub mod instance;
#[doc(hidden)]
pub mod lag;
pub mod logger;
pub mod model;
pub mod pointers;
mod registry;
pub mod snapshot;
pub mod state;
pub mod status;
pub mod values;

pub use component::{CallResult, Component, Failure};
pub use export::ModelType;
pub use instance::Instance;
pub use logger::{LOG_CATEGORIES, Logger};
pub use model::{Experiment, Model, StepFailure};
pub use snapshot::{StateReader, StateWriter};
pub use status::Status;
pub use values::Values;

#[cfg(test)]
mod tests;
