//! The states of an instance (shared by both FMI versions: FMI 3.0 calls
//! `StepComplete` Step Mode and `StepFailed` Step Discarded) and the
//! co-simulation state machine of FMI 2.0 (§4.2.4), as one mask of allowed
//! states per function, in the manner of the Reference FMUs.

/// The states an instance can be in. (Asynchronous stepping is not offered,
/// so `stepInProgress` and `stepCanceled` never occur.)
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum State {
    Instantiated = 1,
    InitializationMode = 2,
    StepComplete = 4,
    StepFailed = 8,
    Terminated = 16,
    Error = 32,
    Fatal = 64,
}

impl State {
    /// Every state, Fatal last.
    pub const ALL: [State; 7] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepFailed,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];

    pub fn from_code(code: u8) -> Option<State> {
        State::ALL.into_iter().find(|s| *s as u8 == code)
    }
}

// The states as mask bits, for the state tables of both versions.
pub const INST: u8 = State::Instantiated as u8;
pub const INIT: u8 = State::InitializationMode as u8;
pub const DONE: u8 = State::StepComplete as u8;
pub const FAIL: u8 = State::StepFailed as u8;
pub const TERM: u8 = State::Terminated as u8;
pub const ERR: u8 = State::Error as u8;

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

impl Call {
    /// The mask of states this call is allowed in.
    pub fn allowed(self) -> u8 {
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

    pub fn allowed_in(self, state: State) -> bool {
        self.allowed() & state as u8 != 0
    }
}

impl crate::boundary::Rule for Call {
    fn allowed_in(self, state: State) -> bool {
        Call::allowed_in(self, state)
    }
}
