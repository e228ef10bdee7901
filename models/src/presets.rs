//! Parameter presets: TOML files under `models/presets/`, compiled into the crate so
//! that the FMU and the testbed carry them.
//!
//! Every physical value in a preset is a [`Quantity`]: the number, the unit it is
//! written in, and where it comes from (a thesis section, or `calibrated to <figure or
//! number>`). Converting to SI checks the unit against the dimension the model expects,
//! so `r0 = { value = 6.35, unit = "mm", source = "..." }` works and
//! `r0 = { value = 6.35, unit = "bar", ... }` is an error naming `r0`.

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::error::{ModelError, Result};
use crate::units;

/// A value with its unit and provenance, as written in a preset file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Quantity {
    /// The number, in `unit`.
    pub value: f64,
    /// Unit the number is written in (see [`units::to_si`] for the known ones).
    pub unit: String,
    /// Where the value comes from.
    pub source: String,
}

impl Quantity {
    /// The value in SI, checking that `unit` measures the dimension of `si_unit`.
    /// `name` is the entry's name, used in errors together with `preset`.
    pub fn si(&self, preset: &str, name: &str, si_unit: &str) -> Result<f64> {
        let v =
            units::to_si(self.value, &self.unit, si_unit).ok_or_else(|| ModelError::Preset {
                preset: preset.to_string(),
                message: format!(
                    "`{name}` has unit `{}`, which is not a unit of `{si_unit}`",
                    self.unit
                ),
            })?;
        if !v.is_finite() {
            return Err(ModelError::Preset {
                preset: preset.to_string(),
                message: format!("`{name}` is not finite ({})", self.value),
            });
        }
        Ok(v)
    }
}

/// Names and texts of the presets compiled into the crate.
pub const PRESETS: &[(&str, &str)] = &[
    ("arm_rig", include_str!("../presets/arm_rig.toml")),
    (
        "controller_gains",
        include_str!("../presets/controller_gains.toml"),
    ),
    (
        "hardware_gains",
        include_str!("../presets/hardware_gains.toml"),
    ),
    ("latex", include_str!("../presets/latex.toml")),
    ("viton", include_str!("../presets/viton.toml")),
    ("ldpe", include_str!("../presets/ldpe.toml")),
    (
        "silicone_bundle_force",
        include_str!("../presets/silicone_bundle_force.toml"),
    ),
    (
        "silicone_bundle",
        include_str!("../presets/silicone_bundle.toml"),
    ),
];

/// Text of the compiled-in preset `name` (file stem), if it exists.
pub fn preset_text(name: &str) -> Option<&'static str> {
    PRESETS.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// Names of all compiled-in presets.
pub fn preset_names() -> Vec<&'static str> {
    PRESETS.iter().map(|(n, _)| *n).collect()
}

/// Parses preset text into `T`; `preset` names the source in errors (TOML errors carry
/// the line and column).
pub fn parse<T: DeserializeOwned>(preset: &str, text: &str) -> Result<T> {
    toml::from_str(text).map_err(|e| ModelError::Preset {
        preset: preset.to_string(),
        message: e.to_string(),
    })
}

/// Parses the compiled-in preset `name` into `T`.
pub fn load<T: DeserializeOwned>(name: &str) -> Result<T> {
    let text = preset_text(name).ok_or_else(|| ModelError::Preset {
        preset: name.to_string(),
        message: format!("no such preset; known: {}", preset_names().join(", ")),
    })?;
    parse(name, text)
}

/// [`load`] parsed once per process: the first successful parse is kept in `cell` and
/// cloned out on later calls (compiled-in presets never change), so callers on a hot path
/// (an FMU re-deriving its controller while stepping) do not re-parse TOML.
pub fn load_cached<T: DeserializeOwned + Clone + Send + Sync>(
    cell: &'static std::sync::OnceLock<T>,
    name: &str,
) -> Result<T> {
    if let Some(v) = cell.get() {
        return Ok(v.clone());
    }
    let v = load(name)?;
    Ok(cell.get_or_init(|| v).clone())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn load_cached_parses_once_and_returns_what_load_returns() {
        static CELL: std::sync::OnceLock<toml::Value> = std::sync::OnceLock::new();
        let first: toml::Value = load_cached(&CELL, "arm_rig").unwrap();
        assert_eq!(first, load::<toml::Value>("arm_rig").unwrap());
        assert!(CELL.get().is_some());
        assert_eq!(load_cached(&CELL, "arm_rig").unwrap(), first);
        static BAD: std::sync::OnceLock<toml::Value> = std::sync::OnceLock::new();
        assert!(load_cached(&BAD, "no_such_preset").is_err() && BAD.get().is_none());
    }

    #[derive(Deserialize)]
    struct Probe {
        r0: Quantity,
    }

    #[test]
    fn units_are_checked_and_converted() {
        let p: Probe = parse(
            "probe",
            "r0 = { value = 6.35, unit = \"mm\", source = \"sec 1.5.1\" }",
        )
        .unwrap();
        assert!((p.r0.si("probe", "r0", "m").unwrap() - 6.35e-3).abs() < 1e-15);
        let e = p.r0.si("probe", "r0", "Pa").unwrap_err().to_string();
        assert!(e.contains("r0") && e.contains("probe"), "{e}");
        let e = parse::<Probe>("probe", "r0 = 3").err().unwrap().to_string();
        assert!(e.contains("line 1"), "{e}");
        assert!(load::<Probe>("nope").is_err());
    }
}
