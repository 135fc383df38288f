//! The co-simulation state machine of FMI 2.0 (§4.2.4) over the instance
//! states of `fmu_core::state`, as one mask of allowed states per
//! function, in the manner of the Reference FMUs.

use fmu_core::state::{DONE, ERR, FAIL, INIT, INST, Rule, TERM};

/// A function of the API, with the states it may be called in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    Get,
    Set,
    FmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
}

impl Rule for Call {
    /// The mask of states this call is allowed in.
    fn allowed(self) -> u8 {
        match self {
            Call::SetDebugLogging | Call::Reset | Call::FmuState => {
                INST | INIT | DONE | FAIL | TERM | ERR
            }
            Call::SetupExperiment | Call::EnterInitializationMode => INST,
            Call::ExitInitializationMode => INIT,
            Call::Terminate => DONE | FAIL,
            Call::Get | Call::GetDirectionalDerivative => INIT | DONE | FAIL | TERM | ERR,
            Call::Set | Call::SetRealInputDerivatives => INST | INIT | DONE,
            Call::GetRealOutputDerivatives => DONE | FAIL | TERM | ERR,
            Call::DoStep => DONE,
            // Only while an asynchronous step is in progress, which never happens here.
            Call::CancelStep => 0,
            Call::GetStatus => DONE | FAIL | TERM,
        }
    }
}
