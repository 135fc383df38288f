//! How the FMI functions of a library reach its one model: a Rust-ABI hook
//! that the model crate defines with [`export_model!`](crate::export_model).

use std::sync::OnceLock;

use modeldesc::ModelDescription;

use crate::component::Component;
use crate::instance::Instance;
use crate::logger::Logger;
use crate::model::Model;

/// The factory of the library's model.
pub struct ModelType {
    pub instantiate: fn(Logger) -> Box<dyn Component>,
    description: fn() -> ModelDescription,
    /// The hash the GUID writes, made at the first instantiation: a number,
    /// so a static that holds nothing to free when the library is unloaded.
    hash: OnceLock<u128>,
}

impl ModelType {
    pub const fn of<M: Model>() -> Self {
        ModelType {
            instantiate: Instance::<M>::boxed,
            description: M::description,
            hash: OnceLock::new(),
        }
    }

    /// The model's GUID (FMI 3.0: instantiation token).
    pub fn guid(&self) -> String {
        let hash = self
            .hash
            .get_or_init(|| (self.description)().content_hash());
        modeldesc::guid::from_hash(*hash)
    }
}

unsafe extern "Rust" {
    /// Defined once per library by `export_model!` in the model crate.
    safe fn crane_fmu_model_type() -> &'static ModelType;
}

/// The model of this library, for the FMI 2.0 and FMI 3.0 functions.
/// Inline, so only a library that links an ABI crate refers to the hook: a
/// model crate built without `export_model!` (embedded in another FMU)
/// links without it.
#[inline]
pub fn model_type() -> &'static ModelType {
    crane_fmu_model_type()
}

/// Make `$model` the model behind this library's FMI 2.0 and FMI 3.0
/// functions. Use once, in the model crate's `lib.rs`; the crate depends on
/// `fmi2` and `fmi3`, whose `extern "C"` items this links into the library.
#[macro_export]
macro_rules! export_model {
    ($model:ty) => {
        $crate::model_hook!($model);
        use ::fmi2 as _;
        use ::fmi3 as _;
    };
}

/// The hook alone, for a test binary of one ABI crate.
#[doc(hidden)]
#[macro_export]
macro_rules! model_hook {
    ($model:ty) => {
        #[doc(hidden)]
        #[unsafe(no_mangle)]
        pub fn crane_fmu_model_type() -> &'static $crate::ModelType {
            static MODEL_TYPE: $crate::ModelType = $crate::ModelType::of::<$model>();
            &MODEL_TYPE
        }
    };
}
