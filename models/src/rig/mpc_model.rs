//! The MPC's model of the rig ([`rig_mpc_model`]), built from what the controller
//! knows: the datasheet valve, the fiber geometry and force law, the rig's lever, and a
//! load *estimate* ([`MpcKnowledge`]): `load_factor` scales the load mass it assumes
//! (1.1: a 10 % error), and the arm's own weight (the preset's `m_a g l_a`) is known to
//! it or not (0 N m). The bundle FMU's MPC (`controller.mode` 4) and the MPC studies
//! build their controller on it; the plant stays the full [`crate::system::System`].

use serde::{Deserialize, Serialize};

use crate::control::mpc::model::MpcModel;
use crate::error::{self, Result};
use crate::physics::arm::ArmParams;
use crate::physics::bundle::BundleParams;

/// What the MPC's model knows of the load and the arm beyond the datasheets.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MpcKnowledge {
    /// The controller's load estimate over the true load mass (1: exact; 1.1: a 10 %
    /// overestimate).
    pub load_factor: f64,
    /// Whether the model knows the arm's own unbalanced moment `m_a g l_a` (the arm
    /// preset's, from a drawing); without it the model takes 0 N m and the
    /// disturbance estimate has to absorb it.
    pub arm_weight_known: bool,
}

impl Default for MpcKnowledge {
    /// The perfect estimate: the true load, the arm's weight known.
    fn default() -> Self {
        Self {
            load_factor: 1.0,
            arm_weight_known: true,
        }
    }
}

impl MpcKnowledge {
    /// The true load times `load_factor`, the arm's weight known.
    pub fn with_load_factor(load_factor: f64) -> Self {
        Self {
            load_factor,
            ..Self::default()
        }
    }

    /// The same, with the arm's weight unknown to the model.
    pub fn arm_weight_unknown(self) -> Self {
        Self {
            arm_weight_known: false,
            ..self
        }
    }
}

/// The MPC's model of the rig: every value from the bundle's and arm's parameters
/// (what a datasheet and a drawing give), the load mass times `knows.load_factor` (the
/// controller's estimate), the arm's own moment `m_a g l_a` where `knows` says so.
pub fn rig_mpc_model(
    bundle: &BundleParams,
    arm: &ArmParams,
    knows: &MpcKnowledge,
) -> Result<MpcModel> {
    let load_factor = knows.load_factor;
    error::positive("mpc.load_factor", load_factor)?;
    let m = MpcModel {
        geometry: bundle.geometry,
        force: bundle.force.clone(),
        rate_scale: bundle.fiber.rate_scale,
        units: bundle.units,
        fibers_per_unit: bundle.fibers_per_unit,
        flow_coefficient: bundle.valve.cv,
        valve_time_constant: bundle.valve.time_constant(),
        lever_arm: arm.lever_arm,
        theta0: arm.theta0,
        load_mass: arm.load_mass * load_factor,
        load_distance: arm.load_distance,
        inertia: arm.arm_inertia + arm.load_mass * load_factor * arm.load_distance.powi(2),
        arm_weight_torque: if knows.arm_weight_known {
            arm.arm_moment()
        } else {
            0.0
        },
        gravity: arm.gravity,
    };
    m.validate()?;
    Ok(m)
}
