//! The physics of the flexible hydraulic crane written once, for every model
//! crate that needs it: the physical parameters (docs/model.md §2), the chamber
//! capacitances (6), the linear state space of report §2.2, eqs. (12)–(21),
//! its exact zero-order-hold discretization, the pressure scale (MPa) the
//! matrices are computed in, and the variable-table rows of the parameters.
//!
//! Pure physics: no FFI and no `fmi2` (a model crate defines the link-time
//! hook of `fmi2::export_model!`, so one model crate cannot link another;
//! both link this one). Each model crate places the parameters in its own
//! variable table, at its own value references.

mod physical;
mod scale;
mod state_space;
mod variables;
mod zoh;

pub use physical::{Physical, PhysicalVrs};
pub use scale::Mpa;
pub use state_space::StateSpace;
pub use variables::{Parameter, parameter};
pub use zoh::Zoh;
