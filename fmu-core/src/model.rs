//! What a model crate implements: its description and its physics, free of FFI.

use modeldesc::ModelDescription;

use crate::snapshot::{StateReader, StateWriter};
use crate::values::Values;

/// Settings of `fmi2SetupExperiment` a model may use.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Experiment {
    /// The relative tolerance, when the importer defined one.
    pub tolerance: Option<f64>,
    pub start_time: f64,
}

/// Why a step did not succeed.
#[derive(Clone, Debug, PartialEq)]
pub enum StepFailure {
    /// The step could not be done as asked (e.g. tolerance not met); the
    /// importer may retry with a smaller step from a saved state.
    Discard(String),
    /// The model cannot continue.
    Error(String),
}

/// A co-simulation model. The framework owns the variable values (`Values`,
/// by value reference, already checked against the table's ranges) and
/// calls the model at the points of the FMI state machine.
pub trait Model: Sized + Send + 'static {
    /// The model description (variables, units, default experiment, documentation).
    fn description() -> ModelDescription;

    /// Check the parameters together and build the model in its initial
    /// state (at `fmi2ExitInitializationMode`; also to read outputs in
    /// initialization mode). The error names the parameter and its range.
    fn new(values: &Values, experiment: &Experiment) -> Result<Self, String>;

    /// A tunable parameter changed between steps; keep the dynamic state.
    /// On error the framework restores the old value and retunes again.
    fn retune(&mut self, values: &Values) -> Result<(), String>;

    /// Advance from `t` to `t + h` with the inputs held in `values`.
    fn do_step(&mut self, values: &Values, t: f64, h: f64) -> Result<(), StepFailure>;

    /// Write the outputs for the current state and inputs into `values`.
    fn outputs(&mut self, values: &mut Values);

    /// Write the dynamic state (what `new` does not rebuild from `values`).
    fn save(&self, w: &mut StateWriter);

    /// Read back what `save` wrote, into a model freshly built by `new`.
    /// Each part checks what it reads as setting it would: a state no
    /// sequence of calls can reach is refused, naming the section.
    fn load(&mut self, r: &mut StateReader) -> Result<(), String>;

    /// After `load`: whether the state fits the instance's time `time` (a
    /// sampled model's counters); the error names the section.
    fn check_restored(&self, time: f64) -> Result<(), String> {
        let _ = time;
        Ok(())
    }
}
