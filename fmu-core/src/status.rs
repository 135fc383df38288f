//! The status a function returns, as both FMI versions number it
//! (`fmi2Status`, `fmi3Status`: OK, Warning, Discard, Error, Fatal).

use std::ffi::c_int;

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

impl Status {
    /// The C enum's value, passed as an int.
    pub fn code(self) -> c_int {
        self as c_int
    }

    /// The log category a message of this status goes to.
    pub fn category(self) -> &'static str {
        match self {
            Status::Ok => "logAll",
            Status::Warning => "logStatusWarning",
            Status::Discard => "logStatusDiscard",
            Status::Error => "logStatusError",
            Status::Fatal => "logStatusFatal",
        }
    }
}
