//! The two ways the rig models the elbow ([`ElbowJoint`]) and the state the impulse one
//! keeps ([`ImpulseElbow`]); the joint itself is `elbow.rs`.

use crate::error::{Result, TestbedError};
use rapier3d::prelude::*;
use serde::{Deserialize, Serialize};
use std::str::FromStr;

/// How the rig models the elbow; `multibody` or `impulse` in a scenario's `[rig] elbow`
/// and on the bench's `--elbow`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ElbowJoint {
    /// A revolute joint of the rig's multibody (reduced coordinates). The default.
    #[default]
    Multibody,
    /// An impulse revolute joint between the fixed frame and the free arm (module docs);
    /// needs the analytic yoke.
    Impulse,
}

impl FromStr for ElbowJoint {
    type Err = TestbedError;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "multibody" => Ok(Self::Multibody),
            "impulse" => Ok(Self::Impulse),
            _ => Err(TestbedError::invalid(
                "elbow",
                s,
                "must be `multibody` or `impulse`",
            )),
        }
    }
}

impl std::fmt::Display for ElbowJoint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Multibody => "multibody",
            Self::Impulse => "impulse",
        })
    }
}

/// Stiffness of the friction motor's velocity target (N m s/rad): far above what the
/// force limit lets through, so the motor is a rigid velocity constraint within its bounds.
pub(super) const FRICTION_MOTOR_DAMPING: Real = 1e9;

/// The impulse elbow's state.
#[derive(Clone, Copy, Debug)]
pub(super) struct ImpulseElbow {
    /// The joint.
    pub(super) handle: ImpulseJointHandle,
    /// The joint frame in the frame body and in the arm body.
    pub(super) frame1: Pose,
    pub(super) frame2: Pose,
    /// Dry friction the motor holds now, N m.
    pub(super) friction: f64,
}
