//! The arm's parameters ([`ArmFmuParams`], SI) and the models' `ArmParams` built from
//! them.

use hydromuscle_models::error::Result;
use hydromuscle_models::physics::arm::ArmParams;
use hydromuscle_models::physics::bundle::BundleParams;
use serde::{Deserialize, Serialize};

/// The arm's parameters (SI); the defaults are the rig (preset `arm_rig`, 4.54 kg) and
/// the silicone bundle's fiber length and count.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArmFmuParams {
    /// Load mass, kg.
    pub load_mass: f64,
    /// Load distance from the joint, m.
    pub load_distance: f64,
    /// Lever arm `R`, m.
    pub lever_arm: f64,
    /// Full-length angle `theta_0` (also the lower stop), rad.
    pub theta0: f64,
    /// Arm inertia, kg m^2.
    pub arm_inertia: f64,
    /// Mass of the arm itself (load excluded), kg: its weight is part of what the
    /// bundle lifts (sec 2.6.2).
    pub arm_mass: f64,
    /// Distance of the arm's centre of mass from the elbow along the arm, m.
    pub arm_com_distance: f64,
    /// Initial arm angle, rad.
    pub initial_angle: f64,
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
            load_mass: a.load_mass,
            load_distance: a.load_distance,
            lever_arm: a.lever_arm,
            theta0: a.theta0,
            arm_inertia: a.arm_inertia,
            arm_mass: a.arm_mass,
            arm_com_distance: a.arm_com_distance,
            initial_angle: a.initial_angle,
            viscous_damping: a.viscous_damping,
            coulomb_friction: a.coulomb_friction,
            upper_stop: a.upper_stop,
            l0: b.geometry.l0,
            fibers: (b.units * b.fibers_per_unit) as i32,
            per_fiber: false,
        }
    }
}

impl ArmFmuParams {
    /// The models' arm: the rig preset with these values (the lower stop at
    /// `theta_0`, as in the bundle archive's built-in arm); errors name the parameter.
    pub fn arm_params(&self) -> Result<ArmParams> {
        let mut a = ArmParams::rig(self.load_mass)?;
        a.load_distance = self.load_distance;
        a.lever_arm = self.lever_arm;
        a.theta0 = self.theta0;
        a.arm_inertia = self.arm_inertia;
        a.arm_mass = self.arm_mass;
        a.arm_com_distance = self.arm_com_distance;
        a.initial_angle = self.initial_angle;
        a.lower_stop = self.theta0;
        a.viscous_damping = self.viscous_damping;
        a.coulomb_friction = self.coulomb_friction;
        a.upper_stop = self.upper_stop;
        a.validate()?;
        Ok(a)
    }
}
