//! `plant.*`: what moves the bundle's fibers: the built-in reduced arm (Eq 3.2) or an
//! external plant, whose angle, and optionally each fiber's chord, are inputs.

use hydromuscle_models::system::PlantMode;
use serde::{Deserialize, Serialize};

use crate::bundle::params::Access;
use crate::variables::{Variable, param};

/// The plant.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plant {
    /// Plant mode (0 external, 1 built-in arm).
    pub mode: i32,
    /// Whether chords come from the inputs (external plant).
    pub external_chords: bool,
}

impl Default for Plant {
    /// The built-in arm.
    fn default() -> Self {
        Self {
            mode: 1,
            external_chords: false,
        }
    }
}

impl Plant {
    /// The models' plant mode.
    pub fn mode(&self) -> PlantMode {
        if self.mode == 0 {
            PlantMode::External
        } else {
            PlantMode::BuiltInArm
        }
    }

    /// Whether the fibers' chords are inputs (an external plant with external chords)
    /// rather than derived from the arm angle.
    pub fn chords_are_inputs(&self) -> bool {
        self.external_chords && self.mode == 0
    }
}

/// The row of `plant.mode` (before the arm's in the table).
pub fn mode_row() -> Variable<Access> {
    param("plant.mode", int!(plant.mode))
        .fixed()
        .integer()
        .range(0.0, 1.0)
        .description(
            "0 external plant (angle and chords are inputs), 1 built-in reduced 1-DOF arm (Eq 3.2)",
        )
}

/// The row of `plant.external_chords` (after `recruitment.external_level` in the table).
pub fn external_chords_row() -> Variable<Access> {
    param("plant.external_chords", flag!(plant.external_chords))
        .fixed()
        .boolean()
        .description("External plant: take each fiber's chord and chord rate from the inputs (3D plant); false: derive them from the angle by Eq 3.2")
}
