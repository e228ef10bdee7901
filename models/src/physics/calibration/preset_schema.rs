//! The TOML layout of a muscle preset (`models/presets/<name>.toml`) and its conversion
//! to the SI model types [`MuscleGeometry`] and [`MuscleForceModel`].
//!
//! Every number is a [`Quantity`] (value, unit, source), so each constant says where it
//! comes from: a thesis section, or "calibrated to" a thesis number. A pressure trend
//! (Fig 1.13) is a [`TrendPreset`]: a kind, its coefficients in one unit, and a
//! reference pressure.

use serde::{Deserialize, Serialize};

use crate::error::{ModelError, Result};
use crate::physics::force::{
    ForceCorrection, ForceLaw, MuscleForceModel, PressureTrend, StrainCorrection,
};
use crate::physics::geometry::MuscleGeometry;
use crate::presets::{self, Quantity};
use crate::units;

/// Initial geometry of one fiber as written in a preset.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GeometryPreset {
    /// Initial radius `r0`.
    pub r0: Quantity,
    /// Initial (active) length `l0`.
    pub l0: Quantity,
    /// (Effective) initial braid angle `alpha0`.
    pub alpha0: Quantity,
}

/// A trend of a measured quantity versus gauge pressure (Fig 1.13), as written in a
/// preset. `coefficients` are in `unit` (e.g. `N` for a blocked-force trend, `1` for a
/// free-strain trend):
/// - `constant`: `[c]`;
/// - `polynomial`: `[c0, c1, ...]`, value `sum c_k (P/p_ref)^k`;
/// - `logarithmic`: `[c0, c1]`, value `c0 + c1 ln(P/p_ref)`;
/// - `exponential`: `[c0, c1]`, value `c0 + c1 exp(-P/p_ref)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrendPreset {
    /// `constant`, `polynomial`, `logarithmic` or `exponential`.
    pub kind: String,
    /// Coefficients in `unit`, lowest order first.
    pub coefficients: Vec<f64>,
    /// Unit of the trend's value (and so of every coefficient).
    pub unit: String,
    /// Reference pressure of the trend.
    pub p_ref: Quantity,
    /// Where the trend comes from.
    pub source: String,
}

/// `kappa_F` as written in a preset.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum KappaFPreset {
    /// `kappa_F = 1`.
    None,
    /// Constant `kappa_F` (Eq 2.14).
    Constant {
        /// The force constant (unit `1`).
        kappa_f: Quantity,
    },
    /// Ratio of a blocked-force trend to the ideal blocked force (Eq 1.18).
    BlockedForceTrend {
        /// `F_meas,max(P)` (unit of force).
        trend: TrendPreset,
    },
}

/// `kappa_eps` as written in a preset.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum KappaEpsPreset {
    /// `kappa_eps = 1`.
    None,
    /// Constant `kappa` (Eq 1.15).
    Constant {
        /// The strain constant (unit `1`).
        kappa: Quantity,
    },
    /// `1 + a e^(-b P)` (Eq 2.14).
    Exponential {
        /// `a_kappa_eps` (unit `1`).
        a: Quantity,
        /// `b_kappa_eps` (unit `1/Pa` or `1/bar`).
        b: Quantity,
    },
    /// Ratio of the ideal maximum strain to a free-strain trend (Eq 1.19).
    FreeStrainTrend {
        /// `eps_meas,max(P)` (unit `1`).
        trend: TrendPreset,
    },
}

/// One branch (contraction or extension) as written in a preset.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LawPreset {
    /// `kappa_F`.
    pub kappa_f: KappaFPreset,
    /// `kappa_eps`.
    pub kappa_eps: KappaEpsPreset,
}

/// A complete muscle preset: geometry, slack volume and both force branches.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MusclePreset {
    /// Short name (file stem).
    pub name: String,
    /// What muscle this is, in a sentence.
    pub description: String,
    /// Initial geometry.
    pub geometry: GeometryPreset,
    /// Slack (swelling) volume `V_P` delivered while the muscle is pressurised at full
    /// length (Eq 1.12).
    pub slack_volume: Quantity,
    /// Pressure scale over which the slack is taken out at full length (A -> B of the
    /// quasi-static cycle); absent: all at once (no energy).
    #[serde(default)]
    pub swelling_pressure: Option<Quantity>,
    /// Contraction (lower) branch.
    pub contraction: LawPreset,
    /// Extension (upper) branch.
    pub extension: LawPreset,
}

fn preset_error(preset: &str, message: String) -> ModelError {
    ModelError::Preset {
        preset: preset.to_string(),
        message,
    }
}

impl TrendPreset {
    /// The trend in SI (`si_unit` is the SI unit of the trend's value: `N` or `1`).
    pub fn to_trend(&self, preset: &str, name: &str, si_unit: &str) -> Result<PressureTrend> {
        let factor = units::to_si(1.0, &self.unit, si_unit).ok_or_else(|| {
            preset_error(
                preset,
                format!(
                    "`{name}` has unit `{}`, which is not a unit of `{si_unit}`",
                    self.unit
                ),
            )
        })?;
        let p_ref = self.p_ref.si(preset, &format!("{name}.p_ref"), "Pa")?;
        if p_ref <= 0.0 {
            return Err(preset_error(preset, format!("`{name}.p_ref` must be > 0")));
        }
        if let Some(i) = self.coefficients.iter().position(|c| !c.is_finite()) {
            return Err(preset_error(
                preset,
                format!("`{name}.coefficients[{i}]` is not finite"),
            ));
        }
        let c: Vec<f64> = self.coefficients.iter().map(|c| c * factor).collect();
        let need = |n: usize| -> Result<()> {
            if c.len() == n {
                Ok(())
            } else {
                Err(preset_error(
                    preset,
                    format!(
                        "`{name}` of kind `{}` needs {n} coefficients, got {}",
                        self.kind,
                        c.len()
                    ),
                ))
            }
        };
        match self.kind.as_str() {
            "constant" => {
                need(1)?;
                Ok(PressureTrend::Constant { c: c[0] })
            }
            "polynomial" => {
                if c.is_empty() {
                    return Err(preset_error(
                        preset,
                        format!("`{name}`: a polynomial needs at least one coefficient"),
                    ));
                }
                Ok(PressureTrend::Polynomial { c, p_ref })
            }
            "logarithmic" => {
                need(2)?;
                Ok(PressureTrend::Logarithmic {
                    c0: c[0],
                    c1: c[1],
                    p_ref,
                })
            }
            "exponential" => {
                need(2)?;
                Ok(PressureTrend::Exponential {
                    c0: c[0],
                    c1: c[1],
                    p_ref,
                })
            }
            other => Err(preset_error(
                preset,
                format!(
                    "`{name}.kind` = `{other}`; expected constant, polynomial, logarithmic or exponential"
                ),
            )),
        }
    }
}

impl LawPreset {
    /// The branch's force law in SI; `name` prefixes entry names in errors.
    pub fn to_law(&self, preset: &str, name: &str) -> Result<ForceLaw> {
        let kappa_f = match &self.kappa_f {
            KappaFPreset::None => ForceCorrection::None,
            KappaFPreset::Constant { kappa_f } => {
                let k = kappa_f.si(preset, &format!("{name}.kappa_f.kappa_f"), "1")?;
                if k <= 0.0 {
                    return Err(preset_error(
                        preset,
                        format!("`{name}.kappa_f.kappa_f` must be > 0"),
                    ));
                }
                ForceCorrection::Constant { kappa_f: k }
            }
            KappaFPreset::BlockedForceTrend { trend } => ForceCorrection::BlockedForceTrend {
                blocked_force: trend.to_trend(preset, &format!("{name}.kappa_f.trend"), "N")?,
            },
        };
        let kappa_eps = match &self.kappa_eps {
            KappaEpsPreset::None => StrainCorrection::None,
            KappaEpsPreset::Constant { kappa } => StrainCorrection::Constant {
                kappa: kappa.si(preset, &format!("{name}.kappa_eps.kappa"), "1")?,
            },
            KappaEpsPreset::Exponential { a, b } => StrainCorrection::Exponential {
                a: a.si(preset, &format!("{name}.kappa_eps.a"), "1")?,
                b: b.si(preset, &format!("{name}.kappa_eps.b"), "1/Pa")?,
            },
            KappaEpsPreset::FreeStrainTrend { trend } => StrainCorrection::FreeStrainTrend {
                free_strain: trend.to_trend(preset, &format!("{name}.kappa_eps.trend"), "1")?,
            },
        };
        Ok(ForceLaw { kappa_f, kappa_eps })
    }
}

/// A muscle preset converted to SI model types.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CalibratedMuscle {
    /// Preset name.
    pub name: String,
    /// Initial geometry (validated).
    pub geometry: MuscleGeometry,
    /// Slack volume `V_P`, m^3 (Eq 1.12).
    pub slack_volume: f64,
    /// Pressure scale `p_sw` of the slack swelling, Pa (0: taken out at once).
    pub swelling_pressure: f64,
    /// Contraction and extension branches.
    pub force: MuscleForceModel,
}

impl MusclePreset {
    /// Converts to SI, checking units and the geometry's invariants.
    pub fn to_muscle(&self) -> Result<CalibratedMuscle> {
        let p = self.name.as_str();
        let g = &self.geometry;
        let geometry = MuscleGeometry {
            r0: g.r0.si(p, "geometry.r0", "m")?,
            l0: g.l0.si(p, "geometry.l0", "m")?,
            alpha0: g.alpha0.si(p, "geometry.alpha0", "rad")?,
        };
        geometry
            .validate()
            .map_err(|e| preset_error(p, e.to_string()))?;
        let slack_volume = self.slack_volume.si(p, "slack_volume", "m3")?;
        if slack_volume < 0.0 {
            return Err(preset_error(p, "`slack_volume` must be >= 0".to_string()));
        }
        let swelling_pressure = match &self.swelling_pressure {
            Some(q) => q.si(p, "swelling_pressure", "Pa")?,
            None => 0.0,
        };
        if swelling_pressure < 0.0 {
            return Err(preset_error(
                p,
                "`swelling_pressure` must be >= 0".to_string(),
            ));
        }
        Ok(CalibratedMuscle {
            name: self.name.clone(),
            geometry,
            slack_volume,
            swelling_pressure,
            force: MuscleForceModel {
                contraction: self.contraction.to_law(p, "contraction")?,
                extension: self.extension.to_law(p, "extension")?,
            },
        })
    }
}

/// Loads the compiled-in muscle preset `name` and converts it to SI.
pub fn load_muscle(name: &str) -> Result<CalibratedMuscle> {
    let preset: MusclePreset = presets::load(name)?;
    if preset.name != name {
        return Err(preset_error(
            name,
            format!("`name` = `{}` differs from the file stem", preset.name),
        ));
    }
    preset.to_muscle()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text() -> String {
        crate::presets::preset_text("silicone_bundle_force")
            .unwrap()
            .to_string()
    }

    #[test]
    fn wrong_unit_names_the_entry() {
        let t = text().replacen(
            "value = 29.7, unit = \"deg\"",
            "value = 29.7, unit = \"bar\"",
            1,
        );
        let p: MusclePreset = presets::parse("probe", &t).unwrap();
        let e = p.to_muscle().unwrap_err().to_string();
        assert!(e.contains("geometry.alpha0"), "{e}");
        let t = text().replacen("unit = \"1/bar\"", "unit = \"N\"", 1);
        let p: MusclePreset = presets::parse("probe", &t).unwrap();
        let e = p.to_muscle().unwrap_err().to_string();
        assert!(e.contains("contraction.kappa_eps.b"), "{e}");
    }

    #[test]
    fn invalid_geometry_and_trend_are_errors() {
        let t = text().replacen("value = 29.7", "value = 60.0", 1);
        let p: MusclePreset = presets::parse("probe", &t).unwrap();
        assert!(p.to_muscle().unwrap_err().to_string().contains("alpha0"));
        let tr = TrendPreset {
            kind: "logarithmic".into(),
            coefficients: vec![0.1],
            unit: "1".into(),
            p_ref: Quantity {
                value: 1.0,
                unit: "bar".into(),
                source: String::new(),
            },
            source: String::new(),
        };
        let e = tr.to_trend("probe", "t", "1").unwrap_err().to_string();
        assert!(e.contains("needs 2 coefficients"), "{e}");
        let tr = TrendPreset {
            kind: "spline".into(),
            ..tr
        };
        assert!(tr.to_trend("probe", "t", "1").is_err());
    }
}
