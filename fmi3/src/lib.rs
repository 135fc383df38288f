//! The FMI 3.0 co-simulation C ABI for every model of the project: the 75
//! `fmi3*` functions (`ffi` those offered, `refused` the others, which
//! `ffi` re-exports) and the FMI 3.0 state table (`state_machine`), over the same `fmu_core::Model` and instance core as
//! the `fmi2` crate; the C types (`types`), the logger callback (`logger`),
//! and a safe face of the functions for tests (`harness`). A model library
//! links it, beside `fmi2`, through `fmu_core::export_model!`, and so
//! exports both APIs from one binary.

mod access;
#[macro_use]
mod call;
pub mod ffi;
pub mod harness;
mod logger;
mod refused;
pub mod state_machine;
pub mod types;

#[cfg(test)]
mod tests;
