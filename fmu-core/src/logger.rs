//! Logging through the importer's callback, for both FMI versions: which
//! messages go out (debug logging, categories) is decided here; how one
//! reaches the importer is a `Sink`, made by each ABI crate from its
//! version's callback. Categories follow the model description's
//! `LogCategories`.

use std::ffi::{CStr, CString, c_void};

use crate::status::Status;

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

/// Hands one message to the importer: (status, instance name, category, text).
pub type Sink = Box<dyn Fn(Status, &CStr, &CStr, &CStr) + Send>;

/// The importer's environment pointer, only ever handed back to its own
/// callback; instances are used by one thread at a time (FMI 2.0 §2.1.5,
/// FMI 3.0 §2.2.1), so it may move with the instance.
#[derive(Clone, Copy)]
pub struct Environment(pub *mut c_void);

// SAFETY: see the type's documentation.
unsafe impl Send for Environment {}

pub struct Logger {
    sink: Option<Sink>,
    instance_name: CString,
    logging_on: bool,
    /// One flag per entry of `LOG_CATEGORIES`.
    enabled: [bool; LOG_CATEGORIES.len()],
}

fn c_text(s: &str) -> CString {
    CString::new(s.replace('\0', "\u{FFFD}")).expect("NUL bytes were replaced")
}

impl Logger {
    /// A logger that hands its messages to `sink`.
    pub fn with_sink(sink: Option<Sink>, instance_name: &str, logging_on: bool) -> Self {
        Logger {
            sink,
            instance_name: c_text(instance_name),
            logging_on,
            enabled: [true; LOG_CATEGORIES.len()],
        }
    }

    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("?")
    }

    /// SetDebugLogging: with no categories, all of them; an unknown
    /// category is refused and nothing changes.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        let mut enabled = [categories.is_empty(); LOG_CATEGORIES.len()];
        for c in categories {
            let i = (LOG_CATEGORIES.iter().position(|(name, _)| name == c)).ok_or_else(|| {
                format!("unknown log category {}; known are {:?}", echo(c), names())
            })?;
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
        self.sink.is_some()
            && (status >= Status::Warning
                || (self.logging_on && (enabled(category) || enabled("logAll"))))
    }

    pub fn log(&self, status: Status, message: &str) {
        let Some(sink) = &self.sink else {
            return;
        };
        if !self.wants(status) {
            return;
        }
        let category = c_text(status.category());
        sink(status, &self.instance_name, &category, &c_text(message));
    }
}

/// The most characters of a caller's text (an instantiation token, a
/// category, a name found in an FMU state) a log message repeats.
pub const ECHO_LENGTH: usize = 80;

/// `text` as a message repeats it: quoted, control characters escaped
/// (`\n`, `\u{1b}`), cut after `ECHO_LENGTH` characters with the length
/// of the whole, so a message stays one short line whatever it quotes.
pub fn echo(text: &str) -> String {
    let mut out = String::from("\"");
    for c in text.chars().take(ECHO_LENGTH) {
        match c {
            '"' | '\\' => out.extend(['\\', c]),
            c if c.is_control() => out.extend(c.escape_default()),
            c => out.push(c),
        }
    }
    out.push('"');
    let n = text.chars().count();
    if n > ECHO_LENGTH {
        out.push_str(&format!("... ({n} characters)"));
    }
    out
}

fn names() -> Vec<&'static str> {
    LOG_CATEGORIES.iter().map(|(n, _)| *n).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn echo_escapes_control_characters_and_caps_the_length() {
        assert_eq!(echo("a\nb\u{1b}[0m\"\\"), r#""a\nb\u{1b}[0m\"\\""#);
        let long = "x".repeat(1_000_000);
        let e = echo(&long);
        assert_eq!(
            e,
            format!("\"{}\"... (1000000 characters)", "x".repeat(ECHO_LENGTH))
        );
        assert!(!echo("\r\t\0").chars().any(char::is_control));
    }
}
