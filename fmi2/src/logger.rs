//! Logging through the importer's callback. Messages go as `"%s"` plus the
//! text, so a `%` in a message is harmless; categories follow the
//! model description's `LogCategories`.

use std::ffi::CString;

use crate::types::{Status, fmi2CallbackLogger, fmi2ComponentEnvironment};

/// The categories every FMU of this project declares, with their meaning.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logStatusWarning",
        "Warnings: the call succeeded with a remark",
    ),
    ("logStatusDiscard", "Discarded steps"),
    (
        "logStatusError",
        "Errors: bad arguments, illegal call sequence, refused values",
    ),
    (
        "logStatusFatal",
        "Fatal errors: the instance cannot continue",
    ),
    (
        "logAll",
        "Everything, including each call and informational messages",
    ),
];

pub struct Logger {
    callback: Option<fmi2CallbackLogger>,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
    logging_on: bool,
    /// One flag per entry of `LOG_CATEGORIES`.
    enabled: [bool; LOG_CATEGORIES.len()],
}

// The environment pointer is the importer's and only handed back to its own
// callback; instances are used by one thread at a time (FMI 2.0 §2.1.5).
unsafe impl Send for Logger {}

fn c_text(s: &str) -> CString {
    CString::new(s.replace('\0', "\u{FFFD}")).expect("NUL bytes were replaced")
}

impl Logger {
    pub fn new(
        callback: Option<fmi2CallbackLogger>,
        environment: fmi2ComponentEnvironment,
        instance_name: &str,
        logging_on: bool,
    ) -> Self {
        Logger {
            callback,
            environment,
            instance_name: c_text(instance_name),
            logging_on,
            enabled: [true; LOG_CATEGORIES.len()],
        }
    }

    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("?")
    }

    /// `fmi2SetDebugLogging`: with no categories, all of them; an unknown
    /// category is refused and nothing changes.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        let mut enabled = [categories.is_empty(); LOG_CATEGORIES.len()];
        for c in categories {
            let i = (LOG_CATEGORIES.iter().position(|(name, _)| name == c))
                .ok_or_else(|| format!("unknown log category \"{c}\"; known are {:?}", names()))?;
            enabled[i] = true;
        }
        self.logging_on = on;
        self.enabled = enabled;
        Ok(())
    }

    /// Whether a message of this status would reach the callback.
    pub fn wants(&self, status: Status) -> bool {
        let category = status.category();
        let enabled = |name: &str| {
            (LOG_CATEGORIES.iter().zip(self.enabled)).any(|((n, _), on)| *n == name && on)
        };
        // Problems are always reported; the rest only when debug logging asks for it.
        self.callback.is_some()
            && (status >= Status::Warning
                || (self.logging_on && (enabled(category) || enabled("logAll"))))
    }

    pub fn log(&self, status: Status, message: &str) {
        let Some(callback) = self.callback else {
            return;
        };
        if !self.wants(status) {
            return;
        }
        let category = c_text(status.category());
        let message = c_text(message);
        // SAFETY: the callback is the importer's fmi2CallbackLogger; every
        // string is NUL-terminated and outlives the call; "%s" consumes exactly
        // the one vararg passed.
        unsafe {
            callback(
                self.environment,
                self.instance_name.as_ptr(),
                status.code(),
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            )
        }
    }
}

fn names() -> Vec<&'static str> {
    LOG_CATEGORIES.iter().map(|(n, _)| *n).collect()
}
