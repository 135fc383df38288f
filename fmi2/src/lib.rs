//! The FMI 2.0 co-simulation C ABI, written once for every model of the
//! project, and the version-independent instance core that the FMI 3.0
//! functions of the `fmi3` crate use too. A model crate implements
//! [`Model`] and names itself with [`export_model!`]; this crate supplies
//! the 34 `fmi2*` functions and their state machine (`ffi`,
//! `state_machine`) over the shared core: values and range checks
//! (`values`), stepping rules and FMU state (`instance`, `snapshot`),
//! logging (`logger`), the live-handle registry and the NULL/panic boundary
//! (`boundary`). It never knows what a crane is.

pub mod boundary;
#[doc(hidden)]
pub mod counting;
pub mod ffi;
#[doc(hidden)]
pub mod forge;
pub mod harness;
pub mod header;
pub mod instance;
#[doc(hidden)]
pub mod lag;
pub mod logger;
pub mod model;
pub mod package;
pub mod snapshot;
pub mod state_machine;
pub mod types;
pub mod values;

pub use instance::{Component, Instance};
pub use logger::{LOG_CATEGORIES, Logger};
pub use model::{Experiment, Model, StepFailure};
pub use snapshot::{StateReader, StateWriter};
pub use values::Values;

/// How the FMI functions reach the one model of a shared library.
pub struct ModelType {
    pub instantiate: fn(Logger) -> Box<dyn Component>,
}

impl ModelType {
    pub const fn of<M: Model>() -> Self {
        ModelType {
            instantiate: Instance::<M>::boxed,
        }
    }
}

unsafe extern "Rust" {
    /// Defined once per library by [`export_model!`] in the model crate.
    safe fn crane_fmi2_model_type() -> &'static ModelType;
}

/// The model of this library (for the FMI 2.0 and FMI 3.0 functions).
#[doc(hidden)]
pub fn export_hook() -> &'static ModelType {
    crane_fmi2_model_type()
}

/// Make `$model` the model behind this library's `fmi2*` functions.
/// Use once, in the model crate's `lib.rs`.
#[macro_export]
macro_rules! export_model {
    ($model:ty) => {
        #[doc(hidden)]
        #[unsafe(no_mangle)]
        pub fn crane_fmi2_model_type() -> &'static $crate::ModelType {
            static MODEL_TYPE: $crate::ModelType = $crate::ModelType::of::<$model>();
            &MODEL_TYPE
        }
    };
}

#[cfg(test)]
mod tests;
