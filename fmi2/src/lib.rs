//! The FMI 2.0 co-simulation C ABI for every model of the project: the 34
//! `fmi2*` functions (`ffi`) and their state table (`state_machine`), over
//! the instance core of `fmu-core`; the C types (`types`), the logger
//! callback (`logger`), and a safe face of the functions for tests
//! (`harness`). A model library links it through `fmu_core::export_model!`.

pub mod ffi;
pub mod harness;
mod logger;
pub mod state_machine;
pub mod types;

#[cfg(test)]
mod tests;
