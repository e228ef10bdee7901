//! Force constants of one silicone-bladder fiber of the chapter 2 bundle (Eq 2.13-2.14),
//! preset `silicone_bundle_force`.
//!
//! The thesis gives the effective initial braid angle (29.7 deg, sec 3.4.1) but no numeric
//! `kappa_F`, `a_kappa_eps`, `b_kappa_eps`; the preset's constants are chosen so that the
//! arm rig's statics reproduce Table 2.2 and sec 2.6.1 (which recruitment level holds
//! which load at which angle below the 90 % upshift threshold). The header of
//! `models/presets/silicone_bundle_force.toml` lists the resulting forces.

use crate::error::Result;
use crate::physics::force::MuscleForceModel;
use crate::physics::geometry::MuscleGeometry;

use super::preset_schema::{CalibratedMuscle, load_muscle};

/// Preset name of the bundle fiber.
pub const SILICONE_BUNDLE_FORCE: &str = "silicone_bundle_force";

/// The bundle fiber's preset in SI, with its (zero) slack volume.
pub fn silicone_bundle_muscle() -> Result<CalibratedMuscle> {
    load_muscle(SILICONE_BUNDLE_FORCE)
}

/// Geometry (`r0` = 6.35 mm, `l0` = 17.78 cm, effective `alpha0` = 29.7 deg) and force
/// model (contraction and extension branches, each Eq 2.13 with constant `kappa_F` and
/// `kappa_eps = 1 + a e^(-b P)`) of one fiber of the silicone bundle.
pub fn silicone_bundle_force() -> Result<(MuscleGeometry, MuscleForceModel)> {
    let m = silicone_bundle_muscle()?;
    Ok((m.geometry, m.force))
}
