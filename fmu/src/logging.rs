//! Logging through the importer's callback: the log categories (listed in
//! modelDescription.xml), which of them are on, and the last error for diagnostics.

use std::ffi::CString;

use crate::types::*;

/// The log category names.
pub const LOG_CATEGORIES: [&str; 4] = [
    "logStatusError",
    "logStatusWarning",
    "logEvents",
    "logVerbose",
];

/// The log categories with their descriptions (listed in modelDescription.xml);
/// `model_events` says what a model's own events are (`FmuModel::EVENTS`).
pub fn log_categories(model_events: &str) -> [(&'static str, String); 4] {
    [
        (
            LOG_CATEGORIES[0],
            "Errors: rejected calls and values, contained internal errors (always logged)"
                .to_string(),
        ),
        (
            LOG_CATEGORIES[1],
            "Warnings: results of a call that are not current, e.g. outputs read before the parameters are consistent (always logged)".to_string(),
        ),
        (
            LOG_CATEGORIES[2],
            format!("Events: {model_events}, initialisation, termination (on with loggingOn)"),
        ),
        (
            LOG_CATEGORIES[3],
            "Every API call (off unless enabled with SetDebugLogging)".to_string(),
        ),
    ]
}

/// Where log messages go.
#[derive(Clone, Copy)]
pub enum Logger {
    /// No callback.
    None,
    /// FMI 2 logger and its environment pointer.
    Fmi2(fmi2CallbackLogger, fmi2ComponentEnvironment),
    /// FMI 3 logger and its environment pointer.
    Fmi3(fmi3LogMessageCallback, fmi3InstanceEnvironment),
}

/// One instance's log: the importer's callback, the instance name it is called with,
/// the categories switched on, and the last error.
pub struct Log {
    name_c: CString,
    logger: Logger,
    events: bool,
    verbose: bool,
    last_error: String,
}

impl Log {
    /// A log for instance `name`; `logging_on` switches `logEvents` on (errors are always
    /// logged, `logVerbose` only after `SetDebugLogging`).
    pub fn new(name: &str, logger: Logger, logging_on: bool) -> Self {
        Self {
            name_c: CString::new(name.replace('\0', "")).unwrap_or_default(),
            logger,
            events: logging_on,
            verbose: false,
            last_error: String::new(),
        }
    }

    /// Whether `logVerbose` is on (callers skip formatting verbose messages otherwise).
    pub fn verbose(&self) -> bool {
        self.verbose
    }

    /// The last message logged with status Error or worse.
    pub fn last_error(&self) -> &str {
        &self.last_error
    }

    /// Sends a message to the importer's logger if its category is enabled. Errors are
    /// always sent (and remembered as the last error).
    pub fn write(&mut self, status: Status, category: &str, message: &str) {
        let enabled = match category {
            "logStatusError" | "logStatusWarning" => true,
            "logEvents" => self.events,
            _ => self.verbose,
        };
        if status >= Status::Error {
            self.last_error = message.to_string();
        }
        if !enabled {
            return;
        }
        let msg = CString::new(message.replace('\0', " ")).unwrap_or_default();
        let cat = CString::new(category).unwrap_or_default();
        match self.logger {
            Logger::None => {}
            Logger::Fmi2(Some(cb), env) => unsafe {
                let fmt = c"%s";
                cb(
                    env,
                    self.name_c.as_ptr(),
                    status as u32,
                    cat.as_ptr(),
                    fmt.as_ptr(),
                    msg.as_ptr(),
                );
            },
            Logger::Fmi3(Some(cb), env) => unsafe {
                cb(env, status as u32, cat.as_ptr(), msg.as_ptr());
            },
            _ => {}
        }
    }

    /// `SetDebugLogging`: `categories` empty means all categories; an unknown category
    /// is an error naming it and the known ones.
    pub fn set_categories(&mut self, on: bool, categories: &[String]) -> Result<(), String> {
        if categories.is_empty() {
            self.events = on;
            self.verbose = on;
            return Ok(());
        }
        for c in categories {
            match c.as_str() {
                "logEvents" => self.events = on,
                "logVerbose" => self.verbose = on,
                "logStatusError" | "logStatusWarning" => {}
                other => {
                    return Err(format!(
                        "unknown log category `{other}` (known: {})",
                        LOG_CATEGORIES.join(", ")
                    ));
                }
            }
        }
        Ok(())
    }
}
