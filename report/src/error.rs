//! Errors of the report generator: each names the file, run or option at fault.

use std::path::PathBuf;

/// Result alias of the report.
pub type Result<T> = std::result::Result<T, ReportError>;

/// What went wrong while generating the report.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The models crate rejected an input.
    #[error("model: {0}")]
    Model(#[from] hydromuscle_models::ModelError),
    /// A testbed run or a run folder failed.
    #[error("testbed: {0}")]
    Testbed(#[from] hydromuscle_testbed::TestbedError),
    /// An option or a run result is out of its domain.
    #[error("invalid {name} = {value}: {reason}")]
    Invalid {
        /// The option or quantity.
        name: String,
        /// Its value, printed.
        value: String,
        /// Why it is rejected.
        reason: String,
    },
}

impl ReportError {
    /// An [`ReportError::Invalid`] for `name`.
    pub fn invalid(
        name: impl Into<String>,
        value: impl std::fmt::Display,
        reason: impl Into<String>,
    ) -> Self {
        Self::Invalid {
            name: name.into(),
            value: value.to_string(),
            reason: reason.into(),
        }
    }
}
