//! The logger of an FMI 2.0 instance: messages go to the variadic
//! `fmi2CallbackLogger` with `"%s"`, so a `%` in a message is harmless.

use fmu_core::logger::{Environment, Logger, Sink};

use crate::types::{fmi2CallbackLogger, fmi2ComponentEnvironment};

fn sink(callback: fmi2CallbackLogger, environment: fmi2ComponentEnvironment) -> Sink {
    let env = Environment(environment);
    Box::new(move |status, name, category, message| {
        let env = env;
        // SAFETY: the callback is the importer's fmi2CallbackLogger; every
        // string is NUL-terminated and outlives the call; "%s" consumes
        // exactly the one vararg passed.
        unsafe {
            callback(
                env.0,
                name.as_ptr(),
                status.code(),
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            )
        }
    })
}

/// A logger of an FMI 2.0 instance (no callback: nothing is logged).
pub fn logger(
    callback: Option<fmi2CallbackLogger>,
    environment: fmi2ComponentEnvironment,
    instance_name: &str,
    logging_on: bool,
) -> Logger {
    let sink = callback.map(|cb| sink(cb, environment));
    Logger::with_sink(sink, instance_name, logging_on)
}
