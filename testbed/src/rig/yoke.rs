//! The Scotch yoke as the rig models it ([`YokeModel`]): analytically (the default), the
//! carriage a fixed body the rig places at q = R sin theta from the elbow after each step
//! (rapier neither integrates nor solves for it), or as a loop-closing
//! joint of the multibody.
//!
//! The analytic yoke is the same rigid-body model with one degree of freedom fewer. The
//! yoke holds q = R sin theta, so dq/dtheta = R cos theta and the carriage's generalized
//! force, inertia, damping and friction map onto the elbow (Lagrange with the constraint
//! eliminated, the reduced arm of `reduced_arm.rs`):
//!
//! - force: the carriage's fibers and weight along the guide, F_q, give the elbow
//!   R cos theta F_q, N m;
//! - inertia: the carriage adds m_c R^2 cos^2 theta, kg m^2, and the velocity term
//!   m_c R^2 sin theta cos theta thetadot^2, N m. The inertia enters as the torque
//!   -m_c R^2 cos^2 theta thetaddot with the elbow acceleration of the previous step
//!   (explicit): m_c R^2 is 5e-4 kg m^2 against the arm's 1 kg m^2 at the thesis's load,
//!   far inside the ratio 1 that would make it unstable;
//! - damping d_c (N s/m) and dry friction f_c (N) of the carriage become the elbow's
//!   d_c R^2 cos^2 theta (N m s/rad) and f_c R |cos theta| (N m), added to its own per
//!   step;
//! - the carriage stops [q_lo, q_hi] become elbow stops asin(q / R), intersected with the
//!   elbow's own.
//!
//! The guide direction, the carriage's pose at q = 0 and the elbow axis are read from the
//! jointed rig before the carriage leaves the multibody, so both models share one URDF.

use super::bodies::{Rig, d3};
use super::yoke_model::{AnalyticYoke, YokeModel};
use crate::error::{Result, TestbedError};
use rapier3d::glamx::DVec3;
use rapier3d::prelude::*;

impl Rig {
    /// How this rig closes the yoke.
    pub fn yoke_model(&self) -> YokeModel {
        if self.analytic.is_some() {
            YokeModel::Analytic
        } else {
            YokeModel::Joint
        }
    }

    /// Turns the jointed rig into the analytic-yoke rig (module docs).
    pub(super) fn make_yoke_analytic(&mut self) -> Result<()> {
        let r = self.sidecar.arm.lever_arm;
        let e = self.elbow_dynamics;
        let dth = 0.01;
        let th0 = 0f64.clamp(e.lower, e.upper - dth);
        let body = {
            let (mb, link) = self
                .world
                .multibody_joints
                .get(self.carriage)
                .expect("rig joint handle is valid");
            mb.link(link).expect("rig link exists").rigid_body_handle()
        };
        let arm = self.bodies.arm;
        self.set_arm_state(th0, 0.0)?;
        let (a0, c0) = (
            *self.world.bodies[arm].position(),
            *self.world.bodies[body].position(),
        );
        self.set_arm_state(th0 + dth, 0.0)?;
        let (a1, c1) = (
            *self.world.bodies[arm].position(),
            *self.world.bodies[body].position(),
        );
        let turn = (a1.rotation * a0.rotation.inverse()).to_scaled_axis();
        let shift = c1.translation - c0.translation;
        if turn.length() <= 0.0 || shift.length() <= 0.0 {
            return Err(TestbedError::invalid(
                "yoke",
                "analytic",
                "the elbow or the carriage does not move with theta",
            ));
        }
        let guide = shift / shift.length();
        let elbow_axis = turn / turn.length();
        let mut pose0 = c0;
        pose0.translation -= guide * (r * th0.sin()) as Real;
        let b = &self.world.bodies[body];
        let (mass, local_com) = (b.mass() as f64, b.mass_properties().local_mprops.local_com);

        // the carriage leaves the multibody, the loop closure goes
        self.world.multibody_joints.remove(self.carriage, false);
        self.world.impulse_joints.remove(self.yoke, false);
        // a fixed body placed by the rig after each step: rapier neither integrates it nor
        // solves for it (its rate is the yoke's, kept in `AnalyticYoke`)
        self.world.bodies[body].set_body_type(RigidBodyType::Fixed, false);

        // the carriage stops as elbow stops
        let c = self.carriage_dynamics;
        let stop = |q: f64| (q / r).clamp(-1.0, 1.0).asin();
        let (lo, hi) = (e.lower.max(stop(c.lower)), e.upper.min(stop(c.upper)));
        let (mb, link) = self
            .world
            .multibody_joints
            .get_mut(self.elbow)
            .expect("rig joint handle is valid");
        mb.link_mut(link)
            .expect("rig link exists")
            .joint
            .data
            .set_limits(JointAxis::AngX, [lo as Real, hi as Real]);
        self.analytic = Some(AnalyticYoke {
            body,
            pose0,
            guide,
            elbow_axis,
            mass,
            local_com,
            elbow: (e.damping, e.friction),
            carriage: (c.damping, c.friction),
            rate: 0.0,
            accel: 0.0,
            torque: 0.0,
            fiber_force: Vector::ZERO,
            q: 0.0,
            q_rate: 0.0,
            velocity: Vector::ZERO,
        });
        Ok(())
    }

    /// Places the analytic carriage at `q` m moving at `rate` m/s.
    pub(super) fn place_carriage(&mut self, q: f64, rate: f64) {
        if let Some(y) = self.analytic.as_mut() {
            let mut pose = y.pose0;
            pose.translation += y.guide * q as Real;
            self.world.bodies[y.body].set_position(pose, false);
            // q and its rate as rapier's single precision holds a body's pose and velocity
            y.velocity = y.guide * rate as Real;
            y.q = d3(pose.translation - y.pose0.translation).dot(d3(y.guide));
            y.q_rate = d3(y.velocity).dot(d3(y.guide));
        }
    }

    /// The analytic carriage's coordinate q (m, as its body's pose holds it) and rate
    /// (m/s).
    pub(super) fn analytic_carriage(&self) -> Option<(f64, f64)> {
        let y = self.analytic?;
        Some((y.q, y.q_rate))
    }

    /// The analytic carriage's velocity, m/s (world; it translates along the guide).
    pub(super) fn analytic_carriage_velocity(&self) -> Option<DVec3> {
        let y = self.analytic?;
        Some(d3(y.velocity))
    }

    /// Resets the elbow rate the analytic yoke's inertia term differentiates (a new state).
    pub(super) fn reset_analytic_rate(&mut self, rate: f64) {
        if let Some(y) = self.analytic.as_mut() {
            y.rate = rate;
            y.accel = 0.0;
        }
    }

    /// The analytic carriage's kinetic and potential energy, J (zero for the jointed rig,
    /// whose carriage is a dynamic body).
    pub(super) fn analytic_carriage_energy(&self) -> (f64, f64) {
        let (Some(y), Some((_, v))) = (self.analytic, self.analytic_carriage()) else {
            return (0.0, 0.0);
        };
        let com = self.world.bodies[y.body]
            .position()
            .transform_point(y.local_com);
        (0.5 * y.mass * v * v, y.mass * self.gravity() * com.z as f64)
    }

    /// Before a step: the carriage's force, inertia, damping and friction on the elbow.
    pub(super) fn analytic_before_step(&mut self) {
        let Some(mut y) = self.analytic else { return };
        let (theta, rate) = (self.arm_angle(), self.arm_rate());
        let r = self.sidecar.arm.lever_arm;
        let (s, c) = theta.sin_cos();
        let weight = d3(self.world.gravity) * y.mass;
        let f_q = (d3(y.fiber_force) + weight).dot(d3(y.guide));
        let mr2 = y.mass * r * r;
        y.torque = r * c * f_q + mr2 * s * c * rate * rate - mr2 * c * c * y.accel;
        y.rate = rate;
        let damping = y.elbow.0 + y.carriage.0 * r * r * c * c;
        let friction = y.elbow.1 + y.carriage.1 * r * c.abs();
        if self.impulse_elbow.is_some() {
            y.torque += self.impulse_elbow_dynamics(damping, friction, rate);
            self.world.bodies[self.bodies.arm].add_torque(y.elbow_axis * y.torque as Real, false);
            self.analytic = Some(y);
            return;
        }
        self.world.bodies[self.bodies.arm].add_torque(y.elbow_axis * y.torque as Real, false);
        let (mb, link) = self
            .world
            .multibody_joints
            .get_mut(self.elbow)
            .expect("rig joint handle is valid");
        let dof = mb.link(link).expect("rig link exists").assembly_id();
        mb.damping_mut()[dof] = damping as Real;
        mb.frictions_mut()[dof] = friction as Real;
        self.analytic = Some(y);
    }

    /// After a step: the torque comes off the arm, the carriage follows the elbow.
    pub(super) fn analytic_after_step(&mut self) {
        let Some(mut y) = self.analytic else { return };
        self.world.bodies[self.bodies.arm].add_torque(-y.elbow_axis * y.torque as Real, false);
        let (theta, rate) = (self.arm_angle(), self.arm_rate());
        y.accel = (rate - y.rate) / self.dt;
        y.torque = 0.0;
        self.analytic = Some(y);
        let r = self.sidecar.arm.lever_arm;
        self.place_carriage(r * theta.sin(), r * theta.cos() * rate);
    }
}
