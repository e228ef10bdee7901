//! Errors of the testbed: every variant names the file, link, joint or parameter at fault.

use std::path::PathBuf;

/// Result alias of the testbed.
pub type Result<T> = std::result::Result<T, TestbedError>;

/// What went wrong while loading or running the rig.
#[derive(Debug, thiserror::Error)]
pub enum TestbedError {
    /// A file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A file or folder could not be written (created, renamed, removed).
    #[error("cannot write {path}: {source}")]
    Write {
        /// The file or folder.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A run folder is in use by another run, or cannot be claimed or put in place.
    #[error("run folder {path}: {message}")]
    RunFolder {
        /// The run folder.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A run folder's `timeseries.csv` is missing a column or malformed (the message
    /// carries the line).
    #[error("time series {path}: {message}")]
    TimeSeries {
        /// The CSV file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The URDF file does not parse or lacks what the rig needs.
    #[error("URDF {path}: {message}")]
    Urdf {
        /// The URDF file (or `<string>`).
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The muscle sidecar file does not parse (the message carries the line and column).
    #[error("muscle sidecar {path}: {message}")]
    Sidecar {
        /// The sidecar file (or `<string>`).
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A scenario file does not parse or holds a bad value (the message carries the line
    /// and column of a syntax error).
    #[error("scenario {path}: {message}")]
    Scenario {
        /// The scenario file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A value of a scenario file is wrong where the file was parsed fine (an FMU
    /// variable the archive lacks, an archive that is not there): the message ends with
    /// the line and a caret under the key.
    #[error("scenario {path}:{line}: {message}")]
    ScenarioAt {
        /// The scenario file.
        path: PathBuf,
        /// The 1-based line of the key at fault.
        line: usize,
        /// What is wrong, then the line with a caret.
        message: String,
    },
    /// A file a key names is not where the search rule looks
    /// ([`crate::scenario::paths`]).
    #[error("{key} = \"{}\": {message}", path.display())]
    NotFound {
        /// The key that names the file (e.g. `driver.archive`).
        key: String,
        /// The path as written.
        path: PathBuf,
        /// The search rule, every path tried and how to make the file.
        message: String,
    },
    /// An FMU start value names a variable the archive does not have.
    #[error("FMU {}: no variable `{name}`{}", archive.display(), crate::suggest::did_you_mean(close))]
    UnknownVariable {
        /// The archive.
        archive: PathBuf,
        /// The name as given.
        name: String,
        /// The archive's closest variable names.
        close: Vec<String>,
    },
    /// A parameter or input value is out of its domain.
    #[error("invalid {name} = {value}: {reason}")]
    Invalid {
        /// The parameter.
        name: String,
        /// Its value, printed.
        value: String,
        /// The domain it violates.
        reason: String,
    },
    /// An FMU archive is unsafe, incomplete or lacks a binary for this platform.
    #[error("FMU {path}: {message}")]
    Fmu {
        /// The archive (or the folder it was unpacked into).
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A plot could not be drawn or written.
    #[error("plot {path}: {message}")]
    Plot {
        /// The PNG file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// A run folder's frame log (`frames.csv`) is missing or malformed.
    #[error("frame log {path}{}: {message}", line.map(|l| format!(" line {l}")).unwrap_or_default())]
    Recording {
        /// The frame log (or the run folder that lacks it).
        path: PathBuf,
        /// The 1-based line at fault, if one.
        line: Option<usize>,
        /// What is wrong.
        message: String,
    },
    /// The Rerun recording writer (`recording/`, on the project's `.venv`) failed or is
    /// missing.
    #[error("Rerun recording: {0}")]
    Rerun(String),
    /// A muscle driver failed (an FMU error, a driver that saw bad input).
    #[error("muscle driver: {0}")]
    Driver(String),
    /// Rendering or video encoding failed (no adapter: the message names the packages).
    #[error("render: {0}")]
    Render(#[from] hydromuscle_render::RenderError),
}

impl TestbedError {
    /// A closure making a [`TestbedError::Write`] for `path` from an I/O error.
    pub fn write(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> Self + '_ {
        move |source| Self::Write {
            path: path.to_path_buf(),
            source,
        }
    }

    /// An [`TestbedError::Invalid`] for `name`.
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

/// `value` if finite, else an error naming `name`.
pub fn finite(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(TestbedError::invalid(name, value, "must be finite"))
    }
}

/// `value` if finite and > 0, else an error naming `name`.
pub fn positive(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(TestbedError::invalid(name, value, "must be finite and > 0"))
    }
}

/// `value` if finite and >= 0, else an error naming `name`.
pub fn non_negative(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(TestbedError::invalid(
            name,
            value,
            "must be finite and >= 0",
        ))
    }
}
