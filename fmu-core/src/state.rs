//! The states of an instance, shared by both FMI versions (FMI 3.0 calls
//! `StepComplete` Step Mode and `StepFailed` Step Discarded), their mask
//! bits, and what a version's state table answers: whether a call is
//! allowed in a state. The tables themselves are the ABI crates'.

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

/// A version's state table: the mask of states each call is allowed in.
pub trait Rule: Copy {
    fn allowed(self) -> u8;

    fn allowed_in(self, state: State) -> bool {
        self.allowed() & state as u8 != 0
    }
}
