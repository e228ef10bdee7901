//! How to build the rig: step, gravity, load, initial pose, joint damping and friction
//! overrides, solver iterations, contacts, the yoke and elbow models.

use super::elbow_model::ElbowJoint;
use super::yoke_model::YokeModel;
use crate::error::{Result, TestbedError, finite, non_negative, positive};

/// How to build the rig.
#[derive(Clone, Debug, PartialEq)]
pub struct RigOptions {
    /// Physics step, s (default 1 ms, the thesis's controller rate).
    pub dt: f64,
    /// Gravitational acceleration, m/s^2, pointing along -z.
    pub gravity: f64,
    /// Load on the arm at L, kg (default: the URDF's 4.54 kg).
    pub load_mass: Option<f64>,
    /// Initial elbow angle, rad (default: the sidecar's `initial_angle_deg`).
    pub initial_angle: Option<f64>,
    /// Replaces the elbow's URDF damping and friction (e.g. zero for energy checks).
    pub elbow_damping_friction: Option<(f64, f64)>,
    /// Replaces the carriage's URDF damping and friction.
    pub carriage_damping_friction: Option<(f64, f64)>,
    /// Solver iterations per step: rapier's substeps, each integrating dt / n (default 2,
    /// rapier's own is 4). The substeps are most of the step's cost; the angle error
    /// against the analytic pendulum is first order in dt / n (tests/pendulum.rs: 3.2e-4
    /// rad at 2, 1.6e-4 at 4 over 0.6 s of a falling arm), and a single one lets the
    /// elbow stop give past its limit by more than 1e-3 rad.
    pub solver_iterations: usize,
    /// Keep the rig's colliders in the contact pipeline (default false: they are geometry
    /// only, [`Rig::geometry`](super::Rig::geometry), and leave the rapier world). Kept,
    /// they are in [`RIG_COLLISION_GROUPS`](super::RIG_COLLISION_GROUPS): they touch what
    /// a user adds to the world, never each other.
    pub collide: bool,
    /// How the Scotch yoke is closed (default [`YokeModel::default`], the analytic yoke;
    /// `rig/yoke.rs`).
    pub yoke: YokeModel,
    /// How the elbow is modelled (default [`ElbowJoint::default`], a multibody joint;
    /// `rig/elbow.rs`).
    pub elbow: ElbowJoint,
}

impl Default for RigOptions {
    fn default() -> Self {
        Self {
            dt: 1e-3,
            gravity: 9.81,
            load_mass: None,
            initial_angle: None,
            elbow_damping_friction: None,
            carriage_damping_friction: None,
            solver_iterations: 2,
            collide: false,
            yoke: YokeModel::default(),
            elbow: ElbowJoint::default(),
        }
    }
}

impl RigOptions {
    /// Options without any joint damping or friction (for energy and pendulum checks).
    pub fn frictionless() -> Self {
        Self {
            elbow_damping_friction: Some((0.0, 0.0)),
            carriage_damping_friction: Some((0.0, 0.0)),
            ..Self::default()
        }
    }

    pub(super) fn validate(&self) -> Result<()> {
        if !(self.dt.is_finite() && self.dt >= 1e-5 && self.dt <= 0.01) {
            return Err(TestbedError::invalid(
                "dt",
                self.dt,
                "must lie in [1e-5, 0.01] s",
            ));
        }
        positive("gravity", self.gravity)?;
        if let Some(m) = self.load_mass {
            non_negative("load_mass", m)?;
        }
        if let Some(a) = self.initial_angle {
            finite("initial_angle", a)?;
        }
        for (name, v) in [
            ("elbow", self.elbow_damping_friction),
            ("carriage", self.carriage_damping_friction),
        ] {
            if let Some((d, f)) = v {
                non_negative(&format!("{name} damping"), d)?;
                non_negative(&format!("{name} friction"), f)?;
            }
        }
        if self.solver_iterations == 0 {
            return Err(TestbedError::invalid(
                "solver_iterations",
                0,
                "must be >= 1",
            ));
        }
        Ok(())
    }
}
