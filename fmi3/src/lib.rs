//! The FMI 3.0 co-simulation C ABI for every model of the project, beside
//! the FMI 2.0 one of the `fmi2` crate and over the same [`fmi2::Model`]
//! and instance core (values, range checks, stepping rules, FMU state,
//! logging, live-handle registry): only the function names, signatures and
//! the FMI 3.0 state table are here. A model library that links this crate
//! (`use fmi3 as _;` beside `fmi2::export_model!`) exports both APIs from
//! one binary, which goes into the FMI 2.0 and the FMI 3.0 FMU alike.

pub mod ffi;
#[doc(hidden)]
pub mod fuzz;
pub mod harness;
pub mod state_machine;
pub mod types;

#[cfg(test)]
mod tests;
