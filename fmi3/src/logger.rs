//! The logger of an FMI 3.0 instance: messages go to the importer's
//! `fmi3LogMessageCallback` (no callback: nothing is logged).

use fmu_core::logger::{Environment, Logger, Sink};

use crate::types::*;

fn sink(callback: LogMessage, environment: fmi3InstanceEnvironment) -> Sink {
    let env = Environment(environment);
    Box::new(move |status, _name, category, message| {
        let env = env;
        // SAFETY: the callback is the importer's; the strings are
        // NUL-terminated and outlive the call.
        unsafe { callback(env.0, status.code(), category.as_ptr(), message.as_ptr()) }
    })
}

/// The logger of an instance named `name` (or why the name is unusable).
#[allow(non_snake_case)]
pub fn logger(
    name: &Result<&str, String>,
    environment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    loggingOn: bool,
) -> Logger {
    let sink = logMessage.map(|cb| sink(cb, environment));
    Logger::with_sink(sink, name.as_deref().unwrap_or("?"), loggingOn)
}
