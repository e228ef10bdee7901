//! The rig's motion: its two free coordinates (elbow angle theta, carriage q) and their
//! rates, the yoke and pivot residuals, setting a state or a recorded pose, the arm clamp,
//! the physics step and the energies.

use super::bodies::{Rig, d3};
use crate::error::{Result, TestbedError, finite};
use rapier3d::prelude::*;

impl Rig {
    fn dof(&self, handle: MultibodyJointHandle) -> (usize, usize) {
        let (mb, link) = self
            .world
            .multibody_joints
            .get(handle)
            .expect("rig joint handle is valid");
        (link, mb.link(link).expect("rig link exists").assembly_id())
    }

    fn coordinate(&self, handle: MultibodyJointHandle, axis: usize) -> f64 {
        let (mb, link) = self
            .world
            .multibody_joints
            .get(handle)
            .expect("rig joint handle is valid");
        mb.link(link).expect("rig link exists").joint.coords()[axis] as f64
    }

    fn rate(&self, handle: MultibodyJointHandle) -> f64 {
        let (mb, link) = self
            .world
            .multibody_joints
            .get(handle)
            .expect("rig joint handle is valid");
        mb.joint_velocity(mb.link(link).expect("rig link exists"))[0] as f64
    }

    /// Elbow angle theta, rad (0 = horizontal, positive lifts).
    pub fn arm_angle(&self) -> f64 {
        if let Some((theta, _)) = self.impulse_elbow_state() {
            return theta;
        }
        self.coordinate(self.elbow, 3)
    }

    /// Elbow rate, rad/s.
    pub fn arm_rate(&self) -> f64 {
        if let Some((_, rate)) = self.impulse_elbow_state() {
            return rate;
        }
        self.rate(self.elbow)
    }

    /// Carriage coordinate q (lower cap height above its height with the arm horizontal), m.
    pub fn carriage_position(&self) -> f64 {
        if let Some((q, _)) = self.analytic_carriage() {
            return q;
        }
        self.coordinate(self.carriage, 0)
    }

    /// Carriage rate, m/s.
    pub fn carriage_rate(&self) -> f64 {
        if let Some((_, v)) = self.analytic_carriage() {
            return v;
        }
        self.rate(self.carriage)
    }

    /// Residual of the yoke loop closure q - R sin theta, m.
    pub fn yoke_error(&self) -> f64 {
        self.carriage_position() - self.sidecar.arm.lever_arm * self.arm_angle().sin()
    }

    /// Distance of the arm's elbow axis point from the frame's elbow anchor (the world
    /// origin), m: how well the pivot holds.
    pub fn pivot_error(&self) -> f64 {
        let arm = self.world.bodies[self.bodies.arm].position().translation;
        let frame = self.world.bodies[self.bodies.frame].position().translation;
        d3(arm - frame).length()
    }

    /// Puts the arm at `theta` rad moving at `rate` rad/s, the carriage at R sin theta
    /// (the yoke closed), and clears the other velocities.
    pub fn set_arm_state(&mut self, theta: f64, rate: f64) -> Result<()> {
        self.set_coordinates(theta, rate, None, 1e-9)
    }

    /// The arm at `theta` moving at `rate`, the carriage at `carriage` (default
    /// R sin theta) moving with the yoke; `theta` may pass the elbow limits by `tolerance`
    /// rad.
    fn set_coordinates(
        &mut self,
        theta: f64,
        rate: f64,
        carriage: Option<f64>,
        tolerance: f64,
    ) -> Result<()> {
        finite("theta", theta)?;
        finite("rate", rate)?;
        let d = self.elbow_dynamics;
        if theta < d.lower - tolerance || theta > d.upper + tolerance {
            return Err(TestbedError::invalid(
                "theta",
                theta,
                format!(
                    "must lie within the elbow limits [{}, {}] rad",
                    d.lower, d.upper
                ),
            ));
        }
        let r = self.sidecar.arm.lever_arm;
        let q = carriage.unwrap_or(r * theta.sin());
        // the impulse elbow's arm is a free body (placed below), the multibody's a DOF
        let impulse = self.impulse_elbow.is_some();
        let elbow_dof = (!impulse).then(|| self.dof(self.elbow).1);
        // the analytic carriage is no degree of freedom: placed below
        let carriage_dof = self.analytic.is_none().then(|| self.dof(self.carriage).1);
        let d_theta = theta - self.arm_angle();
        let d_q = q - self.carriage_position();
        // the multibody holding the elbow or the carriage (both, unless one left it)
        let handle = if impulse { self.carriage } else { self.elbow };
        if elbow_dof.is_some() || carriage_dof.is_some() {
            let (mb, _) = self
                .world
                .multibody_joints
                .get_mut(handle)
                .expect("rig joint handle is valid");
            let mut disp = vec![0.0; mb.ndofs()];
            if let Some(dof) = elbow_dof {
                disp[dof] = d_theta as Real;
            }
            if let Some(dof) = carriage_dof {
                disp[dof] = d_q as Real;
            }
            mb.apply_displacements(&disp);
            {
                let mut v = mb.generalized_velocity_mut();
                v.fill(0.0);
                if let Some(dof) = elbow_dof {
                    v[dof] = rate as Real;
                }
                if let Some(dof) = carriage_dof {
                    v[dof] = (r * theta.cos() * rate) as Real;
                }
            }
            mb.forward_kinematics(&self.world.bodies, false);
            mb.update_rigid_bodies(&mut self.world.bodies, false);
        }
        self.place_arm(theta, rate);
        self.place_carriage(q, r * theta.cos() * rate);
        self.reset_analytic_rate(rate);
        self.sync_colliders();
        Ok(())
    }

    /// Puts the rig in the pose of elbow angle `theta` (rad) and carriage coordinate
    /// `carriage` (m, as [`Rig::carriage_position`] reports it), at rest: the pose a run
    /// recorded, for rendering it afterwards. Every body follows from these two
    /// coordinates of the URDF tree (the other joints are fixed).
    pub fn set_pose(&mut self, theta: f64, carriage: f64) -> Result<()> {
        finite("carriage", carriage)?;
        let c = self.carriage_dynamics;
        // the yoke may stretch the guide a little past its limits in a hard stop
        let slack = 0.01 * (c.upper - c.lower).abs().max(1e-3);
        if carriage < c.lower - slack || carriage > c.upper + slack {
            return Err(TestbedError::invalid(
                "carriage",
                carriage,
                format!(
                    "must lie within the carriage limits [{}, {}] m",
                    c.lower, c.upper
                ),
            ));
        }
        // a hard stop is a stiff constraint, not a wall: a recorded angle may sit a little
        // past the elbow limit (a fraction of a degree)
        self.set_coordinates(theta, 0.0, Some(carriage), 1f64.to_radians())
    }

    /// Moves every attached collider to its body's pose (rapier does it only while stepping),
    /// so that geometry queries see a pose set by [`Rig::set_arm_state`].
    fn sync_colliders(&mut self) {
        let bodies = &self.world.bodies;
        for (_, c) in self.world.colliders.iter_mut() {
            if let (Some(parent), Some(rel)) = (c.parent(), c.position_wrt_parent().copied()) {
                let pose = *bodies[parent].position() * rel;
                c.set_position(pose);
            }
        }
    }

    /// Clamps the arm at `target` rad with a stiff position motor whose torque is limited to
    /// the elbow's URDF effort (`None` releases it). Scenarios use it to hold the initial
    /// pose while pressures build.
    pub fn clamp_arm(&mut self, target: Option<f64>) -> Result<()> {
        let effort = self.elbow_dynamics.effort as Real;
        if let Some(t) = target {
            finite("clamp target", t)?;
        }
        let impulse = self.impulse_elbow.is_some();
        let joint = match self.impulse_elbow_joint() {
            Some(j) => j,
            None => {
                let (mb, link) = self
                    .world
                    .multibody_joints
                    .get_mut(self.elbow)
                    .expect("rig joint handle is valid");
                &mut mb.link_mut(link).expect("rig link exists").joint.data
            }
        };
        match target {
            Some(t) => {
                // stiff enough to hold the effort within 0.5 deg, critically damped on the arm
                let k = effort / 0.5f32.to_radians();
                joint
                    .set_motor_model(JointAxis::AngX, MotorModel::ForceBased)
                    .set_motor_position(JointAxis::AngX, t as Real, k, 0.05 * k)
                    .set_motor_max_force(JointAxis::AngX, effort);
            }
            None => {
                joint
                    .set_motor_position(JointAxis::AngX, 0.0, 0.0, 0.0)
                    .set_motor_max_force(JointAxis::AngX, 0.0);
            }
        }
        self.clamp = target;
        if impulse && target.is_none() {
            self.release_impulse_clamp();
        }
        Ok(())
    }

    /// Advances the world by one step.
    pub fn step(&mut self) {
        self.analytic_before_step();
        self.world.step();
        self.analytic_after_step();
    }

    /// Kinetic energy of every body, J.
    pub fn kinetic_energy(&self) -> f64 {
        self.world
            .bodies
            .iter()
            .filter(|(_, b)| b.is_dynamic())
            .map(|(_, b)| b.kinetic_energy() as f64)
            .sum::<f64>()
            + self.analytic_carriage_energy().0
    }

    /// Gravitational potential energy of every dynamic body (zero at z = 0), J.
    pub fn potential_energy(&self) -> f64 {
        let g = self.gravity();
        self.world
            .bodies
            .iter()
            .filter(|(_, b)| b.is_dynamic())
            .map(|(_, b)| b.mass() as f64 * g * b.center_of_mass().z as f64)
            .sum::<f64>()
            + self.analytic_carriage_energy().1
    }
}
