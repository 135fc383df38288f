//! What the ABI crates call on an instance, whatever its model: the
//! object-safe `Component`, and the outcome of a call.

use crate::logger::Logger;
use crate::state::State;
use crate::status::Status;
use crate::values::ScalarType;

/// A call that did not succeed: its status and what to log.
#[derive(Debug)]
pub struct Failure {
    pub status: Status,
    pub message: String,
}

impl Failure {
    /// A refused call: bad argument or value. Nothing changed.
    pub fn usage(message: impl Into<String>) -> Self {
        Failure {
            status: Status::Error,
            message: message.into(),
        }
    }
}

pub type CallResult = Result<Status, Failure>;

/// The object-safe face of an instance that the C boundary calls.
pub trait Component: Send {
    fn state(&self) -> State;
    fn logger(&self) -> &Logger;
    /// After a panic: the instance can only be freed.
    fn set_fatal(&mut self);
    fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> CallResult;
    fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> CallResult;
    fn enter_initialization_mode(&mut self) -> CallResult;
    fn exit_initialization_mode(&mut self) -> CallResult;
    fn terminate(&mut self) -> CallResult;
    fn reset(&mut self) -> CallResult;
    /// Read `vrs` of type `ty`, handing each value to `sink(i, value)`.
    fn get(&mut self, ty: ScalarType, vrs: &[u32], sink: &mut dyn FnMut(usize, f64)) -> CallResult;
    /// Set `vrs` of type `ty` to `source(i)`; all are checked before any is stored.
    fn set(&mut self, ty: ScalarType, vrs: &[u32], source: &dyn Fn(usize) -> f64) -> CallResult;
    fn do_step(&mut self, t: f64, h: f64) -> CallResult;
    /// The time of the last successful step (fmi2LastSuccessfulTime).
    fn time(&self) -> f64;
    /// How many values the variables `vrs` hold together through `ty` (FMI
    /// 3.0's `nValues`); an unknown value reference counts one (get and set
    /// refuse it).
    fn value_count(&self, ty: ScalarType, vrs: &[u32]) -> usize;
    /// The FMU state as sealed bytes.
    fn save_state(&mut self) -> Result<Vec<u8>, Failure>;
    /// Restore from sealed bytes; on any problem nothing changes.
    fn restore_state(&mut self, bytes: &[u8]) -> CallResult;
    /// Check sealed bytes (integrity, format, GUID, the values as a restore
    /// checks them) without applying them.
    fn check_state(&self, bytes: &[u8]) -> CallResult;
}
