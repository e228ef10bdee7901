//! The elbow as the rig models it ([`ElbowJoint`]): a revolute joint of rapier's
//! reduced-coordinate multibody (the default: the fixed frame as root, the arm its one
//! degree of freedom) or an impulse revolute joint between the fixed frame and the arm as
//! a free rigid body (the multibody's mass matrix, forward kinematics and
//! acceleration updates are ~6 k of rapier's ~37 k instructions per step for this
//! one-DOF arm; the impulse joint solves five locked axes instead).
//!
//! The impulse elbow (with the analytic yoke, which leaves the arm the only dynamic body)
//! keeps the same URDF joint (frames, axis, limits: the multibody link's `GenericJoint` is
//! moved over as it is) and maps what the multibody did per degree of freedom:
//!
//! - theta is the angle of the arm's joint frame about the joint's x axis in the frame's
//!   (rapier's `RevoluteJoint::angle`), its rate the arm's angular velocity along that
//!   axis;
//! - dry friction (N m) is the joint's velocity motor towards zero rate with that force
//!   limit (a constraint row with the same bounds as the multibody's `frictionloss`);
//!   the arm clamp replaces it while it holds;
//! - viscous damping d (N m s/rad) is the explicit torque -d thetadot (the multibody's is
//!   implicit, d dt added to its mass matrix: 0.0026 N m s/rad against the arm's ~1 kg m^2
//!   changes the step by 1e-6 relative).
//!
//! Measured (`tests/pendulum.rs`, `fmu_end_to_end`): rapier's step 40.8 k ->
//! 33.9 k instructions, the rig's whole step 44.6 k -> 39.2 k; in free motion it follows
//! the multibody elbow within 6e-6 rad over 0.5 s (pivot 1.5e-7 m), and the FMU lift
//! follows the FMU's built-in arm at 0.137 deg RMS as the multibody's does. It is not the
//! default because it does not keep two things the multibody keeps: an arm held by its
//! exact holding tension creeps (1.8e-2 deg in 5 s at 2 solver iterations, 3.6e-3 deg
//! with 4 internal PGS iterations, 8.9 deg without the stabilisation pass; the multibody
//! 1e-7 deg: the maximal-coordinate joint's position correction turns the arm about its
//! free axis), and in the FMU lift its stop gives by more than 1e-3 rad, which the
//! multibody's reduced-coordinate limit does not.

use super::bodies::{Rig, d3};
use super::elbow_model::{ElbowJoint, FRICTION_MOTOR_DAMPING, ImpulseElbow};
use crate::error::{Result, TestbedError};
use rapier3d::prelude::*;

impl Rig {
    /// How this rig models the elbow.
    pub fn elbow_joint(&self) -> ElbowJoint {
        if self.impulse_elbow.is_some() {
            ElbowJoint::Impulse
        } else {
            ElbowJoint::Multibody
        }
    }

    /// Moves the elbow from the multibody to an impulse joint (module docs).
    pub(super) fn make_elbow_impulse(&mut self) -> Result<()> {
        if self.analytic.is_none() {
            // measured: with the loop-closing yoke joint on the free arm the FMU lift
            // leaves the built-in arm by 24 deg RMS (fmu_end_to_end)
            return Err(TestbedError::invalid(
                "elbow",
                "impulse",
                "the impulse elbow needs the analytic yoke (`yoke = \"analytic\"`)",
            ));
        }
        let (theta, rate) = (self.arm_angle(), self.arm_rate());
        let data = {
            let (mb, link) = self
                .world
                .multibody_joints
                .get(self.elbow)
                .expect("rig joint handle is valid");
            mb.link(link).expect("rig link exists").joint.data
        };
        let (frame, arm) = (self.bodies.frame, self.bodies.arm);
        self.world.multibody_joints.remove(self.elbow, false);
        let mut data = data;
        let friction = self.elbow_dynamics.friction;
        set_friction_motor(&mut data, friction);
        let handle = self.world.impulse_joints.insert(frame, arm, data, true);
        self.impulse_elbow = Some(ImpulseElbow {
            handle,
            frame1: data.local_frame1,
            frame2: data.local_frame2,
            friction,
        });
        let check = self.arm_angle();
        if (check - theta).abs() > 1e-5 {
            return Err(TestbedError::invalid(
                "elbow",
                "impulse",
                format!("the joint frames give {check} rad where the multibody had {theta}"),
            ));
        }
        self.place_arm(theta, rate);
        Ok(())
    }

    /// The impulse elbow's joint frame in the world (on the fixed frame body).
    fn elbow_world_frame(&self, e: &ImpulseElbow) -> Pose {
        *self.world.bodies[self.bodies.frame].position() * e.frame1
    }

    /// theta (rad) and its rate (rad/s) of the impulse elbow, if the rig has one.
    pub(super) fn impulse_elbow_state(&self) -> Option<(f64, f64)> {
        let e = self.impulse_elbow?;
        let j1 = self.elbow_world_frame(&e);
        let arm = &self.world.bodies[self.bodies.arm];
        let j2 = arm.position().rotation * e.frame2.rotation;
        let rel = j1.rotation.inverse() * j2;
        let s = 2.0 * (rel.x as f64).clamp(-1.0, 1.0).asin();
        let theta = if j1.rotation.dot(j2) < 0.0 { -s } else { s };
        let axis = d3(j1.rotation * Vector::X);
        let w = d3(arm.angvel()) - d3(self.world.bodies[self.bodies.frame].angvel());
        Some((theta, w.dot(axis)))
    }

    /// Puts the impulse elbow's arm at `theta` rad turning at `rate` rad/s (no-op for the
    /// multibody elbow).
    pub(super) fn place_arm(&mut self, theta: f64, rate: f64) {
        let Some(e) = self.impulse_elbow else { return };
        let j1 = self.elbow_world_frame(&e);
        let turn = Pose::from_parts(
            Vector::ZERO,
            Rotation::from_axis_angle(Vector::X, theta as Real),
        );
        let pose = j1 * turn * e.frame2.inverse();
        let axis = j1.rotation * Vector::X;
        let arm = &mut self.world.bodies[self.bodies.arm];
        arm.set_position(pose, false);
        let w = axis * rate as Real;
        let com = arm.center_of_mass();
        arm.set_angvel(w, false);
        arm.set_linvel(w.cross(com - j1.translation), false);
    }

    /// Sets the impulse elbow's dry friction to `friction` N m (unless the clamp holds the
    /// motor), and returns its viscous torque for `damping` N m s/rad at `rate`.
    pub(super) fn impulse_elbow_dynamics(&mut self, damping: f64, friction: f64, rate: f64) -> f64 {
        let Some(e) = self.impulse_elbow.as_mut() else {
            return 0.0;
        };
        if self.clamp.is_none() && friction != e.friction {
            e.friction = friction;
            if let Some(j) = self.world.impulse_joints.get_mut(e.handle, false) {
                set_friction_motor(&mut j.data, friction);
            }
        }
        -damping * rate
    }

    /// The impulse elbow's joint data, to set the clamp on (`None` for the multibody
    /// elbow).
    pub(super) fn impulse_elbow_joint(&mut self) -> Option<&mut GenericJoint> {
        let e = self.impulse_elbow?;
        self.world
            .impulse_joints
            .get_mut(e.handle, false)
            .map(|j| &mut j.data)
    }

    /// After the clamp lets go: the impulse elbow's motor is its friction again.
    pub(super) fn release_impulse_clamp(&mut self) {
        if let Some(e) = self.impulse_elbow
            && let Some(j) = self.world.impulse_joints.get_mut(e.handle, false)
        {
            set_friction_motor(&mut j.data, e.friction);
        }
    }
}

/// The joint's angular motor as dry friction: velocity target 0, force limit `friction`.
fn set_friction_motor(data: &mut GenericJoint, friction: f64) {
    data.set_motor_model(JointAxis::AngX, MotorModel::ForceBased)
        .set_motor(JointAxis::AngX, 0.0, 0.0, 0.0, FRICTION_MOTOR_DAMPING)
        .set_motor_max_force(JointAxis::AngX, friction as Real);
}
