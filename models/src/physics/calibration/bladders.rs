//! The three chapter 1 bladders (sec 1.4-1.5): latex (baseline), Viton and LDPE,
//! presets `latex`, `viton`, `ldpe`.
//!
//! Each is the modified virtual-work model (Eq 1.17-1.19) on the volumetrically
//! determined geometry (`r0` = 6.35 mm, `alpha0` = 28.7 deg), with a free-strain trend
//! (logarithmic) and a blocked-force trend (polynomial) per Fig 1.13, a slack volume
//! `V_P` (Eq 1.12) and an extension branch for hysteresis (sec 1.5.2). The constants are
//! fitted so that the thesis's numbers hold; each preset's `source` strings say which.

use serde::{Deserialize, Serialize};

use crate::error::Result;

use super::preset_schema::{CalibratedMuscle, load_muscle};

/// A chapter 1 bladder material.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Bladder {
    /// Natural latex rubber, Shore 35A: the traditional McKibben baseline.
    Latex,
    /// Viton fluoroelastomer, Shore 60A, hydraulic-oil compatible.
    Viton,
    /// Inelastic low-density polyethylene bag, hydraulic-oil compatible.
    Ldpe,
}

impl Bladder {
    /// All three, in the thesis's order of discussion.
    pub const ALL: [Bladder; 3] = [Bladder::Latex, Bladder::Viton, Bladder::Ldpe];

    /// Preset name (file stem).
    pub fn preset_name(self) -> &'static str {
        match self {
            Bladder::Latex => "latex",
            Bladder::Viton => "viton",
            Bladder::Ldpe => "ldpe",
        }
    }

    /// Display name.
    pub fn label(self) -> &'static str {
        match self {
            Bladder::Latex => "latex",
            Bladder::Viton => "Viton",
            Bladder::Ldpe => "LDPE",
        }
    }

    /// The calibrated muscle of this bladder.
    pub fn muscle(self) -> Result<CalibratedMuscle> {
        load_muscle(self.preset_name())
    }
}
