//! `arm.*`: the rig's arm and load (preset `arm_rig`, Eq 3.2): the bundle archive's
//! built-in arm, and the same rows of the arm archive (`MuscleArm`), which holds this
//! group too ([`HasArm`]).

use hydromuscle_models::error::Result;
use hydromuscle_models::physics::arm::ArmParams;
use serde::{Deserialize, Serialize};

use crate::bundle::params::FmuParams;
use crate::variables::{Field, Variable, param};

/// The arm and its load (SI).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Arm {
    /// Load mass, kg.
    pub load_mass: f64,
    /// Load distance from the joint, m.
    pub load_distance: f64,
    /// Lever arm `R`, m.
    pub lever_arm: f64,
    /// Full-length angle `theta_0` (also the lower stop), rad.
    pub theta0: f64,
    /// Mass of the arm itself (load excluded), kg: its weight is part of what the
    /// bundle lifts (sec 2.6.2).
    pub arm_mass: f64,
    /// Distance of the arm's centre of mass from the joint along the arm, m.
    pub arm_com_distance: f64,
    /// Arm inertia, kg m^2.
    pub arm_inertia: f64,
    /// Initial arm angle, rad.
    pub initial_angle: f64,
}

impl Default for Arm {
    /// The rig with 4.54 kg.
    fn default() -> Self {
        let a = ArmParams::rig(4.54).expect("compiled-in arm preset is valid (tested)");
        Self {
            load_mass: a.load_mass,
            load_distance: a.load_distance,
            lever_arm: a.lever_arm,
            theta0: a.theta0,
            arm_mass: a.arm_mass,
            arm_com_distance: a.arm_com_distance,
            arm_inertia: a.arm_inertia,
            initial_angle: a.initial_angle,
        }
    }
}

impl Arm {
    /// The models' arm: the rig preset for this load with these values, the lower stop
    /// at `theta_0`; errors name the parameter.
    pub fn build(&self) -> Result<ArmParams> {
        let mut a = ArmParams::rig(self.load_mass)?;
        a.load_distance = self.load_distance;
        a.lever_arm = self.lever_arm;
        a.theta0 = self.theta0;
        a.arm_mass = self.arm_mass;
        a.arm_com_distance = self.arm_com_distance;
        a.arm_inertia = self.arm_inertia;
        a.initial_angle = self.initial_angle;
        a.lower_stop = self.theta0;
        Ok(a)
    }
}

/// A model's parameters that hold the arm group.
pub trait HasArm: 'static {
    /// The arm group.
    fn arm(&self) -> &Arm;
    /// The arm group, to write.
    fn arm_mut(&mut self) -> &mut Arm;
}

impl HasArm for FmuParams {
    fn arm(&self) -> &Arm {
        &self.arm
    }
    fn arm_mut(&mut self) -> &mut Arm {
        &mut self.arm
    }
}

macro_rules! arm_real {
    ($f:ident) => {
        Field::Real(|p: &P| p.arm().$f, |p: &mut P, x| p.arm_mut().$f = x)
    };
}

/// The rows of `arm.*`, reaching the group in any parameters `P` that hold it.
pub fn rows<P: HasArm>() -> Vec<Variable<Field<P>>> {
    vec![
        param("arm.load_mass", arm_real!(load_mass)).shared()
            .fixed()
            .unit("kg")
            .range(0.0, 100.0)
            .models("arm.load_mass")
            .description("Load mass on the arm (sec 2.6: 0..9.07 kg, chapter 3: 4.54 kg)"),
        param("arm.load_distance", arm_real!(load_distance))
            .fixed()
            .unit("m")
            .min(0.0)
            .max(2.0)
            .models("arm.load_distance")
            .description("Distance of the load from the elbow (derived: 0.46 m)"),
        param("arm.lever_arm", arm_real!(lever_arm)).shared()
            .fixed()
            .unit("m")
            .min(1e-4)
            .max(0.5)
            .models("arm.lever_arm")
            .description("Tendon lever arm R of Eq 3.2 (derived: 35.6 mm)"),
        param("arm.theta0", arm_real!(theta0)).shared()
            .fixed()
            .unit("rad")
            .range(-1.57, 0.52)
            .models("arm.theta0")
            .models("arm.lower_stop")
            .description("Arm angle at which the muscles are at full length, the arm's lower stop (Eq 3.2; derived: -40 deg); below the upper stop at 30 deg"),
        param("arm.arm_mass", arm_real!(arm_mass))
            .fixed()
            .unit("kg")
            .range(0.0, 100.0)
            .models("arm.arm_mass")
            .description("Mass of the arm itself, load excluded (its weight is part of what the bundle lifts, sec 2.6.2; fitted moment m_a g l_a, preset arm_rig)"),
        param("arm.arm_com_distance", arm_real!(arm_com_distance))
            .fixed()
            .unit("m")
            .range(0.0, 2.0)
            .models("arm.arm_com_distance")
            .description("Distance of the arm's centre of mass from the elbow along the arm, on the load's side (estimated from the rig, preset arm_rig); at most the arm's 2 m reach; a centre of mass behind the elbow (a counterweighted arm) is outside this model: the bundle lifts the arm's weight"),
        param("arm.arm_inertia", arm_real!(arm_inertia))
            .fixed()
            .unit("kg.m2")
            .min(1e-6)
            .max(100.0)
            .models("arm.arm_inertia")
            .description("Inertia of the arm itself about the elbow (the load's m L^2 is added)"),
        param("arm.initial_angle", arm_real!(initial_angle)).shared()
            .fixed()
            .unit("rad")
            .range(-1.67, 0.62)
            .models("arm.initial_angle")
            .models("reference.from")
            .description("Initial arm angle (default: at rest on the lower stop); within 0.1 rad of the stops arm.theta0 and 30 deg"),
    ]
}
