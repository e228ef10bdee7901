//! The two ways the rig closes the Scotch yoke ([`YokeModel`]) and the state the analytic
//! one keeps ([`AnalyticYoke`]); the mapping itself is `yoke.rs`.

use crate::error::{Result, TestbedError};
use rapier3d::prelude::*;
use serde::{Deserialize, Serialize};
use std::str::FromStr;

/// How the rig closes the Scotch yoke (arm pin in the carriage's slot); `joint` or
/// `analytic` in a scenario's `[rig] yoke` and on the bench's `--yoke`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum YokeModel {
    /// The carriage is a prismatic degree of freedom of the multibody and the yoke a
    /// one-axis impulse joint closing the loop.
    Joint,
    /// The carriage is a body the rig places at q = R sin theta; its forces, inertia, damping,
    /// friction and stops are mapped to the elbow (module docs). The default.
    #[default]
    Analytic,
}

impl FromStr for YokeModel {
    type Err = TestbedError;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "joint" => Ok(Self::Joint),
            "analytic" => Ok(Self::Analytic),
            _ => Err(TestbedError::invalid(
                "yoke",
                s,
                "must be `joint` or `analytic`",
            )),
        }
    }
}

impl std::fmt::Display for YokeModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Joint => "joint",
            Self::Analytic => "analytic",
        })
    }
}

/// The analytic yoke's state: the carriage body, its guide and its mass.
#[derive(Clone, Copy, Debug)]
pub(super) struct AnalyticYoke {
    /// The carriage's body (carrying the lower cap and the tendon).
    pub(super) body: RigidBodyHandle,
    /// The carriage body's world pose at q = 0.
    pub(super) pose0: Pose,
    /// Unit guide direction (increasing q), world.
    pub(super) guide: Vector,
    /// Unit elbow axis (increasing theta), world.
    pub(super) elbow_axis: Vector,
    /// Carriage mass (with the folded lower cap and tendon), kg.
    pub(super) mass: f64,
    /// Carriage centre of mass in its body frame, m.
    pub(super) local_com: Vector,
    /// The elbow's own damping (N m s/rad) and friction (N m).
    pub(super) elbow: (f64, f64),
    /// The carriage's damping (N s/m) and friction (N).
    pub(super) carriage: (f64, f64),
    /// Elbow rate before the last step, rad/s, and the acceleration it gave, rad/s^2.
    pub(super) rate: f64,
    pub(super) accel: f64,
    /// Torque applied to the arm for the step in progress, N m.
    pub(super) torque: f64,
    /// The fibers' force on the carriage since the last `Rig::reset_forces`, N (rapier
    /// keeps no user forces on the fixed body that carries it).
    pub(super) fiber_force: Vector,
    /// The carriage's coordinate q (m, from its body's pose) and rate (m/s): rapier keeps
    /// no velocity on the fixed body that carries it.
    pub(super) q: f64,
    pub(super) q_rate: f64,
    /// The carriage's velocity, m/s (world, along the guide).
    pub(super) velocity: Vector,
}
