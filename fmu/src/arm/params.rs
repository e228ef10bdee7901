//! The arm's parameters ([`ArmFmuParams`], SI): the bundle archive's arm group
//! (`arm.*`, [`crate::bundle::params::arm`]) and what only the arm archive has (friction,
//! the upper stop, the fibers whose chords it outputs), and the models' `ArmParams`
//! built from them.

use hydromuscle_models::error::Result;
use hydromuscle_models::physics::arm::ArmParams;
use hydromuscle_models::physics::bundle::BundleParams;
use serde::{Deserialize, Serialize};

use crate::bundle::params::arm::{Arm, HasArm};

/// The arm's parameters (SI); the defaults are the rig (preset `arm_rig`, 4.54 kg) and
/// the silicone bundle's fiber length and count.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArmFmuParams {
    /// The arm and its load, as the bundle archive's built-in arm has them.
    pub arm: Arm,
    /// Viscous joint damping, N m s/rad.
    pub viscous_damping: f64,
    /// Coulomb joint friction, N m.
    pub coulomb_friction: f64,
    /// Upper stop, rad.
    pub upper_stop: f64,
    /// Full fiber length `l0`, m.
    pub l0: f64,
    /// Fibers whose chords are output.
    pub fibers: i32,
    /// The arm is pulled by the sum of the per-fiber tensions.
    pub per_fiber: bool,
}

impl Default for ArmFmuParams {
    fn default() -> Self {
        let a = ArmParams::rig(4.54).expect("compiled-in arm preset is valid (tested)");
        let b = BundleParams::silicone_bundle();
        Self {
            arm: Arm::default(),
            viscous_damping: a.viscous_damping,
            coulomb_friction: a.coulomb_friction,
            upper_stop: a.upper_stop,
            l0: b.geometry.l0,
            fibers: (b.units * b.fibers_per_unit) as i32,
            per_fiber: false,
        }
    }
}

impl HasArm for ArmFmuParams {
    fn arm(&self) -> &Arm {
        &self.arm
    }
    fn arm_mut(&mut self) -> &mut Arm {
        &mut self.arm
    }
}

impl ArmFmuParams {
    /// The models' arm: the bundle archive's built-in arm (the rig preset with these
    /// values, the lower stop at `theta_0`) with this friction and upper stop, validated;
    /// errors name the parameter.
    pub fn arm_params(&self) -> Result<ArmParams> {
        let mut a = self.arm.build()?;
        a.viscous_damping = self.viscous_damping;
        a.coulomb_friction = self.coulomb_friction;
        a.upper_stop = self.upper_stop;
        a.validate()?;
        Ok(a)
    }
}
