//! Errors of the renderer: every failure names what went wrong and, where a system
//! package is missing, which Debian package provides it.

use thiserror::Error;

/// Everything that can go wrong while rendering or encoding.
#[derive(Debug, Error)]
pub enum RenderError {
    /// No graphics adapter was found on the backends that were tried.
    #[error(
        "no graphics adapter found on backends [{backends}]: install Mesa's software renderers \
         (Debian: `apt-get install -y libegl1 libegl-mesa0 libgl1-mesa-dri` for GL on llvmpipe, \
         or `apt-get install -y mesa-vulkan-drivers libvulkan1` for Vulkan on lavapipe), \
         or unset/fix WGPU_BACKEND (now {env})"
    )]
    NoAdapter {
        /// The backends that were enumerated.
        backends: String,
        /// The value of `WGPU_BACKEND`, or `unset`.
        env: String,
    },
    /// The adapter refused to create a device.
    #[error("adapter {adapter} refused a device: {source}")]
    Device {
        /// Adapter name and backend.
        adapter: String,
        /// The wgpu error.
        #[source]
        source: wgpu::RequestDeviceError,
    },
    /// A GPU operation (buffer mapping, polling) failed.
    #[error("GPU operation failed: {0}")]
    Gpu(String),
    /// A parameter of the scene, camera or output is out of range.
    #[error("invalid {parameter}: {reason}")]
    InvalidParameter {
        /// The parameter's name, e.g. `fibers[2].radii`.
        parameter: String,
        /// What is wrong with it.
        reason: String,
    },
    /// File output failed.
    #[error("I/O error on {path}: {source}")]
    Io {
        /// The file concerned.
        path: String,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// PNG encoding failed.
    #[error("PNG encoding of {path} failed: {source}")]
    Png {
        /// The file concerned.
        path: String,
        /// The encoder's error.
        #[source]
        source: png::EncodingError,
    },
    /// The H.264 encoder failed.
    #[error("H.264 encoder: {0}")]
    Encoder(#[from] openh264::Error),
    /// The MP4 muxer failed.
    #[error("MP4 muxer: {0}")]
    Muxer(#[from] muxide::api::MuxerError),
    /// The encoder thread ended before the video was finished.
    #[error("video encoder thread stopped: {0}")]
    EncoderThread(String),
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, RenderError>;

/// Error for a parameter that is out of range.
pub(crate) fn invalid(parameter: impl Into<String>, reason: impl Into<String>) -> RenderError {
    RenderError::InvalidParameter {
        parameter: parameter.into(),
        reason: reason.into(),
    }
}

/// Checks that a value is finite.
pub(crate) fn finite(parameter: &str, value: f32) -> Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(invalid(parameter, format!("must be finite, got {value}")))
    }
}

/// Checks that a value is finite and strictly positive.
pub(crate) fn positive(parameter: &str, value: f32) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(invalid(
            parameter,
            format!("must be finite and > 0, got {value}"),
        ))
    }
}
