//! Typed errors for invalid parameters, inputs and failed identifications.
//!
//! Every error names the parameter (or input) it is about, so that the FMU and the
//! testbed can pass the message on unchanged.

use thiserror::Error;

/// Result alias used throughout the crate.
pub type Result<T, E = ModelError> = std::result::Result<T, E>;

/// What went wrong in a model, with the name of the offending value.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModelError {
    /// A value is NaN or infinite.
    #[error("`{name}` must be finite, got {value}")]
    NotFinite {
        /// Name of the parameter or input, e.g. `geometry.alpha0` or `fiber[3].chord`.
        name: String,
        /// The offending value.
        value: f64,
    },
    /// A finite value lies outside the range the model is valid for.
    #[error("`{name}` = {value} is out of range: {reason}")]
    OutOfRange {
        /// Name of the parameter or input.
        name: String,
        /// The offending value (SI units).
        value: f64,
        /// The range or rule it breaks, e.g. `must lie in (0, 54.7 deg)`.
        reason: String,
    },
    /// A slice of per-fiber or per-unit values has the wrong length.
    #[error("`{name}`: expected {expected} values, got {got}")]
    WrongLength {
        /// Name of the input.
        name: String,
        /// Expected number of values.
        expected: usize,
        /// Number of values supplied.
        got: usize,
    },
    /// A preset file could not be read or holds an invalid entry.
    #[error("preset `{preset}`: {message}")]
    Preset {
        /// Preset name (file stem under `models/presets/`).
        preset: String,
        /// What is wrong, naming the entry.
        message: String,
    },
    /// A least-squares identification did not produce a usable estimate.
    #[error("identification of `{name}` failed: {reason}")]
    Identification {
        /// Parameter being identified.
        name: String,
        /// Why it failed.
        reason: String,
    },
    /// A saved state (e.g. a deserialized FMU state) is not one the model can produce.
    #[error("state `{name}`: {reason}")]
    InvalidState {
        /// Which part of the state, e.g. `bundle.units`.
        name: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A numerical solver did not converge.
    #[error("{solver} did not converge: {reason}")]
    Convergence {
        /// Which solver.
        solver: String,
        /// Details (iterations, residual).
        reason: String,
    },
}

/// An [`ModelError::InvalidState`] unless `ok`: the state part `name` breaks `reason`.
pub fn state_check(ok: bool, name: &str, reason: impl FnOnce() -> String) -> Result<()> {
    if ok {
        Ok(())
    } else {
        Err(ModelError::InvalidState {
            name: name.to_string(),
            reason: reason(),
        })
    }
}

/// Checks that `value` is finite; returns it unchanged.
pub fn finite(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ModelError::NotFinite {
            name: name.to_string(),
            value,
        })
    }
}

/// Checks that `value` is finite and strictly positive.
pub fn positive(name: &str, value: f64) -> Result<f64> {
    finite(name, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(out_of_range(name, value, "must be > 0"))
    }
}

/// Checks that `value` is finite and not negative.
pub fn non_negative(name: &str, value: f64) -> Result<f64> {
    finite(name, value)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(out_of_range(name, value, "must be >= 0"))
    }
}

/// Checks that `value` is finite and lies in the open interval `(lo, hi)`.
pub fn in_open_range(name: &str, value: f64, lo: f64, hi: f64, reason: &str) -> Result<f64> {
    finite(name, value)?;
    if value > lo && value < hi {
        Ok(value)
    } else {
        Err(out_of_range(name, value, reason))
    }
}

/// Checks that `value` is finite and lies in the closed interval `[lo, hi]`.
pub fn in_closed_range(name: &str, value: f64, lo: f64, hi: f64, reason: &str) -> Result<f64> {
    finite(name, value)?;
    if (lo..=hi).contains(&value) {
        Ok(value)
    } else {
        Err(out_of_range(name, value, reason))
    }
}

/// Checks that a slice has the expected length and only finite entries.
///
/// Inlined (every step checks its inputs with it); the error is built out of line.
#[inline]
pub fn finite_slice(name: &str, values: &[f64], expected: usize) -> Result<()> {
    if values.len() == expected && values.iter().all(|v| v.is_finite()) {
        return Ok(());
    }
    finite_slice_error(name, values, expected)
}

/// The error of [`finite_slice`]: the wrong length, or the first entry that is not finite.
#[cold]
#[inline(never)]
fn finite_slice_error(name: &str, values: &[f64], expected: usize) -> Result<()> {
    if values.len() != expected {
        return Err(ModelError::WrongLength {
            name: name.to_string(),
            expected,
            got: values.len(),
        });
    }
    for (i, &v) in values.iter().enumerate() {
        if !v.is_finite() {
            return Err(ModelError::NotFinite {
                name: format!("{name}[{i}]"),
                value: v,
            });
        }
    }
    Ok(())
}

/// Builds an [`ModelError::OutOfRange`].
pub fn out_of_range(name: &str, value: f64, reason: &str) -> ModelError {
    ModelError::OutOfRange {
        name: name.to_string(),
        value,
        reason: reason.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_name_the_value() {
        let e = positive("geometry.r0", -1.0).unwrap_err();
        assert!(e.to_string().contains("geometry.r0"), "{e}");
        let e = finite("supply.pressure", f64::NAN).unwrap_err();
        assert!(e.to_string().contains("supply.pressure"), "{e}");
        let e = finite_slice("chord", &[0.1, f64::INFINITY], 2).unwrap_err();
        assert!(e.to_string().contains("chord[1]"), "{e}");
        let e = finite_slice("chord", &[0.1], 2).unwrap_err();
        assert!(matches!(
            e,
            ModelError::WrongLength {
                expected: 2,
                got: 1,
                ..
            }
        ));
    }
}
