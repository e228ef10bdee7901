//! The rig reduced to one degree of freedom (the elbow angle theta), from the rig's own
//! mass properties: the analytic reference the rapier rig is checked against, and what the
//! FMU's built-in 1-DOF plant (Eq 3.2) is compared with.
//!
//! Bodies fixed to the arm (arm, load, counterweight) have inertia J_a about the elbow and
//! mass M_a at (x_a, z_a) in the arm frame; the carriage (lower cap + tendon, mass m_c)
//! moves with q = R sin theta (Scotch yoke). With a bundle tension F pulling the lower cap
//! straight up and viscous elbow damping c:
//!
//!   T = 1/2 J(theta) thetadot^2,   J(theta) = J_a + m_c R^2 cos^2 theta,
//!   V = g (M_a (x_a sin theta + z_a cos theta) + m_c R sin theta),
//!   J thetaddot + 1/2 J'(theta) thetadot^2 = F R cos theta - dV/dtheta - c thetadot.

use crate::rig::Rig;
use rapier3d::glamx::{DMat3, DVec3};

/// Reduced 1-DOF model of the rig.
#[derive(Clone, Debug, PartialEq)]
pub struct ReducedArm {
    /// Inertia of the arm-fixed bodies about the elbow axis J_a, kg m^2.
    pub arm_inertia: f64,
    /// Mass of the arm-fixed bodies M_a, kg.
    pub arm_mass: f64,
    /// Their centre of mass along the arm x_a, m.
    pub arm_com_x: f64,
    /// Their centre of mass across the arm z_a, m.
    pub arm_com_z: f64,
    /// Carriage mass m_c (lower cap + tendon), kg.
    pub carriage_mass: f64,
    /// Lever arm R, m.
    pub lever_arm: f64,
    /// Gravity, m/s^2.
    pub gravity: f64,
    /// Viscous elbow damping, N m s/rad.
    pub damping: f64,
}

fn d3(v: rapier3d::math::Vector) -> DVec3 {
    DVec3::new(v.x as f64, v.y as f64, v.z as f64)
}

impl ReducedArm {
    /// Reads the model off `rig` at its current pose (mass properties as rapier holds them).
    pub fn from_rig(rig: &Rig) -> Self {
        let b = rig.bodies();
        let arm_pose = *rig.world.bodies[b.arm].position();
        let axis = d3(arm_pose.transform_vector(rapier3d::math::Vector::new(0.0, -1.0, 0.0)));
        let origin = d3(arm_pose.translation);
        let (mut j, mut m, mut mx, mut mz) = (0.0, 0.0, 0.0, 0.0);
        let arm_fixed: Vec<_> = rig
            .world
            .bodies
            .iter()
            .filter(|(h, _)| {
                *h != b.frame && *h != b.upper_cap && *h != b.lower_cap && *h != b.tendon
            })
            .map(|(_, body)| body)
            .collect();
        for body in arm_fixed {
            let mp = &body.mass_properties().local_mprops;
            let mass = mp.mass() as f64;
            if mass <= 0.0 {
                continue;
            }
            let pose = body.position();
            let rot = pose.rotation * mp.principal_inertia_local_frame;
            let i = mp.principal_inertia();
            let r = DMat3::from_quat(rapier3d::glamx::DQuat::from_xyzw(
                rot.x as f64,
                rot.y as f64,
                rot.z as f64,
                rot.w as f64,
            ));
            let iw = r * DMat3::from_diagonal(d3(i)) * r.transpose();
            let com = d3(pose.transform_point(mp.local_com)) - origin;
            let perp = com - axis * axis.dot(com);
            j += axis.dot(iw * axis) + mass * perp.length_squared();
            // COM in the arm frame
            let local = arm_pose.inverse_transform_point(rapier3d::math::Vector::new(
                (com.x + origin.x) as f32,
                (com.y + origin.y) as f32,
                (com.z + origin.z) as f32,
            ));
            m += mass;
            mx += mass * local.x as f64;
            mz += mass * local.z as f64;
        }
        // the lower cap and the tendon share one body when the loader folded the fixed
        // tendon into the cap: count it once
        let mut carriage = vec![b.lower_cap, b.tendon];
        carriage.dedup();
        let carriage_mass = carriage
            .iter()
            .map(|h| rig.world.bodies[*h].mass_properties().local_mprops.mass() as f64)
            .sum();
        Self {
            arm_inertia: j,
            arm_mass: m,
            arm_com_x: if m > 0.0 { mx / m } else { 0.0 },
            arm_com_z: if m > 0.0 { mz / m } else { 0.0 },
            carriage_mass,
            lever_arm: rig.sidecar().arm.lever_arm,
            gravity: rig.gravity(),
            damping: rig.elbow_dynamics().damping,
        }
    }

    /// Bundle tension that holds the arm at any angle (the arm-fixed bodies' COM on the
    /// arm axis, z_a = 0): `g (M_a x_a + m_c R) / R`, N. With the load alone (the arm's own
    /// moment and the carriage balanced) this is the thesis's `m g L / R` (578 N at 4.54 kg).
    pub fn holding_tension(&self) -> f64 {
        self.gravity * (self.arm_mass * self.arm_com_x + self.carriage_mass * self.lever_arm)
            / self.lever_arm
    }

    /// Generalised inertia J(theta), kg m^2.
    pub fn inertia(&self, theta: f64) -> f64 {
        let c = theta.cos();
        self.arm_inertia + self.carriage_mass * self.lever_arm * self.lever_arm * c * c
    }

    /// Potential energy V(theta), J.
    pub fn potential(&self, theta: f64) -> f64 {
        let (s, c) = theta.sin_cos();
        self.gravity
            * (self.arm_mass * (self.arm_com_x * s + self.arm_com_z * c)
                + self.carriage_mass * self.lever_arm * s)
    }

    /// Angular acceleration at (theta, rate) under bundle tension `tension` N, rad/s^2.
    pub fn acceleration(&self, theta: f64, rate: f64, tension: f64) -> f64 {
        let (s, c) = theta.sin_cos();
        let r = self.lever_arm;
        let dv = self.gravity
            * (self.arm_mass * (self.arm_com_x * c - self.arm_com_z * s)
                + self.carriage_mass * r * c);
        let dj = -2.0 * self.carriage_mass * r * r * c * s;
        (tension * r * c - dv - self.damping * rate - 0.5 * dj * rate * rate) / self.inertia(theta)
    }

    /// Total energy T + V - F R sin theta (conserved without damping), J.
    pub fn energy(&self, theta: f64, rate: f64, tension: f64) -> f64 {
        0.5 * self.inertia(theta) * rate * rate + self.potential(theta)
            - tension * self.lever_arm * theta.sin()
    }

    /// One classical Runge-Kutta step of length `h` s.
    pub fn rk4_step(&self, theta: f64, rate: f64, tension: f64, h: f64) -> (f64, f64) {
        let f = |t: f64, w: f64| (w, self.acceleration(t, w, tension));
        let k1 = f(theta, rate);
        let k2 = f(theta + 0.5 * h * k1.0, rate + 0.5 * h * k1.1);
        let k3 = f(theta + 0.5 * h * k2.0, rate + 0.5 * h * k2.1);
        let k4 = f(theta + h * k3.0, rate + h * k3.1);
        (
            theta + h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0),
            rate + h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1),
        )
    }
}
