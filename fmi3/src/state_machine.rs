//! The co-simulation state machine of FMI 3.0 (§4.2, with
//! `hasEventMode=false`, no clocks, no structural parameters, no
//! intermediate update) as one mask of allowed states per function, over the
//! instance states of `fmu_core::state`, shared with FMI 2.0: Step Mode is `StepComplete`, Step
//! Discarded is `StepFailed`, and `Error` is where an instance is after an
//! fmi3Error (only get, FMU state, reset and free work there).

use fmu_core::state::{DONE as STEP, ERR, FAIL as DISC, INIT, INST, Rule, TERM};

const ANY: u8 = INST | INIT | STEP | DISC | TERM | ERR;

/// A function (or group of functions alike in their states) of the API.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    /// fmi3GetFloat64, fmi3GetInt32, ... (every type, Clock included).
    Get,
    /// fmi3SetFloat64, fmi3SetInt32, ... (every type, Clock included).
    Set,
    /// fmi3Get/Set/FreeFMUState, fmi3SerializedFMUStateSize, fmi3(De)SerializeFMUState.
    FmuState,
    /// fmi3GetDirectionalDerivative, fmi3GetAdjointDerivative.
    Derivatives,
    GetOutputDerivatives,
    DoStep,
    EnterConfigurationMode,
    /// Only in Configuration Mode, which this FMU never enters.
    ExitConfigurationMode,
    /// Only with hasEventMode=true.
    EnterEventMode,
    /// Only from Event Mode (eventModeUsed=true).
    EnterStepMode,
    /// fmi3GetNumberOfVariableDependencies, fmi3GetVariableDependencies.
    Dependencies,
    /// The clock interval and shift functions.
    Clocks,
    /// Model Exchange and Scheduled Execution functions: refused in every state with a reason.
    OtherInterface,
}

impl Call {
    pub const ALL: [Call; 18] = [
        Call::SetDebugLogging,
        Call::EnterInitializationMode,
        Call::ExitInitializationMode,
        Call::Terminate,
        Call::Reset,
        Call::Get,
        Call::Set,
        Call::FmuState,
        Call::Derivatives,
        Call::GetOutputDerivatives,
        Call::DoStep,
        Call::EnterConfigurationMode,
        Call::ExitConfigurationMode,
        Call::EnterEventMode,
        Call::EnterStepMode,
        Call::Dependencies,
        Call::Clocks,
        Call::OtherInterface,
    ];
}

impl Rule for Call {
    /// The mask of states this call is allowed in.
    fn allowed(self) -> u8 {
        match self {
            Call::SetDebugLogging | Call::Reset | Call::FmuState => ANY,
            Call::Dependencies | Call::Clocks | Call::OtherInterface => ANY,
            Call::EnterInitializationMode => INST,
            Call::ExitInitializationMode => INIT,
            Call::Terminate => STEP | DISC,
            Call::Get | Call::Derivatives => INIT | STEP | DISC | TERM | ERR,
            Call::Set => INST | INIT | STEP,
            Call::GetOutputDerivatives => STEP | DISC | TERM | ERR,
            Call::DoStep => STEP,
            Call::EnterConfigurationMode => INST | STEP,
            Call::ExitConfigurationMode | Call::EnterEventMode | Call::EnterStepMode => 0,
        }
    }
}
