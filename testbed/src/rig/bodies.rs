//! The rig's parts: the rapier world with the handles of its bodies and joints
//! ([`Rig`], [`RigBodies`]), the dynamics each joint has ([`JointDynamics`]), the fibers'
//! attachment points on the end caps, the load at L and the motor-unit grouping.

use super::fold::RigPart;
use crate::error::{Result, TestbedError, non_negative};
use crate::rig::sidecar::MuscleSidecar;
use rapier3d::glamx::DVec3;
use rapier3d::prelude::*;

/// Dynamics of one joint, from the URDF `<dynamics>` and `<limit>` elements.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointDynamics {
    /// Viscous damping, N m s/rad (revolute) or N s/m (prismatic).
    pub damping: f64,
    /// Dry (Coulomb) friction, N m or N: the largest friction force.
    pub friction: f64,
    /// Effort limit, N m or N.
    pub effort: f64,
    /// Velocity limit, rad/s or m/s.
    pub velocity: f64,
    /// Lower position limit, rad or m.
    pub lower: f64,
    /// Upper position limit, rad or m.
    pub upper: f64,
}

/// Handles of the rig's bodies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigBodies {
    /// The fixed frame (multibody root).
    pub frame: RigidBodyHandle,
    /// Upper manifold end cap (fixed to the frame: the frame's body).
    pub upper_cap: RigidBodyHandle,
    /// Lower manifold end cap (on the carriage).
    pub lower_cap: RigidBodyHandle,
    /// Tendon and yoke (fixed to the lower cap: the lower cap's body).
    pub tendon: RigidBodyHandle,
    /// The arm.
    pub arm: RigidBodyHandle,
    /// The body carrying the load at L (fixed to the arm: the arm's body; the load's own
    /// frame is [`Rig::load_pose`]).
    pub load: RigidBodyHandle,
}

/// The rig in a rapier world.
///
/// Built from the URDF and its sidecar ([`Rig::thesis`] has both compiled in), then
/// stepped as [`crate::Testbed`] does: measure the chords, reset the forces, apply each
/// fiber's tension at its attachment points, step the physics.
///
/// ```
/// use hydromuscle_testbed::{Rig, RigOptions};
/// use std::path::Path;
///
/// let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("../urdf");
/// let theta0 = -10f64.to_radians();
/// let mut rig = Rig::from_files(
///     &urdf.join("arm.urdf"),
///     &urdf.join("muscles.toml"),
///     RigOptions {
///         load_mass: Some(4.54),
///         initial_angle: Some(theta0),
///         ..RigOptions::frictionless()
///     },
/// )?;
/// assert_eq!(rig.fiber_count(), 6);
/// // the load's part of the static tension is the thesis's m g L / R = 578 N; with the
/// // arm's own moment it is the tension that holds the arm, shared by the six fibers
/// let load_part = rig.sidecar().static_tension(rig.load_mass(), rig.gravity());
/// assert!((load_part - 578.0).abs() < 5.0, "{load_part} N");
/// let f = hydromuscle_testbed::rig::reduced_arm::ReducedArm::from_rig(&rig).holding_tension();
/// assert!(f > load_part);
/// let mut chords = Vec::new();
/// for _ in 0..200 {
///     rig.chords(&mut chords);
///     rig.reset_forces();
///     rig.apply_tensions(&chords, &[f / 6.0; 6])?;
///     rig.step();
/// }
/// let drift = rig.arm_angle() - theta0;
/// assert!(drift.abs() < 0.01f64.to_radians(), "{drift} rad");
/// // the Scotch yoke keeps the carriage at q = R sin theta
/// assert!(rig.yoke_error().abs() < 1e-5, "{} m", rig.yoke_error());
/// # Ok::<(), hydromuscle_testbed::TestbedError>(())
/// ```
pub struct Rig {
    /// The rapier world (bodies, colliders, joints, pipeline).
    pub world: PhysicsWorld,
    pub(super) sidecar: MuscleSidecar,
    pub(super) bodies: RigBodies,
    pub(super) elbow: MultibodyJointHandle,
    pub(super) carriage: MultibodyJointHandle,
    pub(super) yoke: ImpulseJointHandle,
    pub(super) elbow_dynamics: JointDynamics,
    pub(super) carriage_dynamics: JointDynamics,
    pub(super) upper_points: Vec<Vector>,
    pub(super) lower_points: Vec<Vector>,
    pub(super) load_mass: f64,
    pub(super) load: LoadMount,
    pub(super) clamp: Option<f64>,
    pub(super) dt: f64,
    /// The analytic yoke, when the rig models it so (`rig/yoke.rs`).
    pub(super) analytic: Option<super::yoke_model::AnalyticYoke>,
    /// The impulse elbow, when the rig models the elbow so (`rig/elbow.rs`).
    pub(super) impulse_elbow: Option<super::elbow_model::ImpulseElbow>,
    /// The rig's shapes, in the world or not (`rig/geometry.rs`).
    pub(super) geometry: Vec<super::shape::RigShape>,
    /// The attachment points where their bodies keep still (`rig/attachments.rs`).
    pub(super) attachments: super::attachment_cache::AttachmentCache,
}

/// Where the load sits: its pose in the body that carries it (the arm, when the loader
/// folded the fixed load link into it) and the mass properties that body has besides the
/// load (its own and those of its other folded links; zero for a load body of its own).
#[derive(Clone, Copy, Debug)]
pub(super) struct LoadMount {
    pub pose: Pose,
    pub base: MassProperties,
}

/// A point or vector of the sidecar (m) as rapier's `Vector`.
pub(super) fn v3(a: [f64; 3]) -> Vector {
    Vector::new(a[0] as Real, a[1] as Real, a[2] as Real)
}

/// A rapier `Vector` in double precision (m, m/s).
pub(super) fn d3(v: Vector) -> DVec3 {
    DVec3::new(v.x as f64, v.y as f64, v.z as f64)
}

/// Mass properties of `mass` kg of steel plates of radius `r` stacked along y (arm frame),
/// centred on the arm axis: thickness t = m / (rho pi r^2), Iyy = m r^2 / 2,
/// Ixx = Izz = m (3 r^2 + t^2) / 12.
pub fn load_mass_properties(mass: f64, radius: f64, density: f64) -> MassProperties {
    if mass <= 0.0 {
        return MassProperties::new(Vector::ZERO, 0.0, Vector::ZERO);
    }
    let t = mass / (density * std::f64::consts::PI * radius * radius);
    let ixx = mass * (3.0 * radius * radius + t * t) / 12.0;
    let iyy = mass * radius * radius / 2.0;
    MassProperties::new(
        Vector::ZERO,
        mass as Real,
        Vector::new(ixx as Real, iyy as Real, ixx as Real),
    )
}

impl Rig {
    /// The sidecar the rig was built from.
    pub fn sidecar(&self) -> &MuscleSidecar {
        &self.sidecar
    }

    /// Plumbs the same fibers as motor units of `fibers_per_unit` fibers each (fiber i in
    /// unit i / fibers_per_unit): the single equivalent muscle is all six fibers on one
    /// valve (sec 2.5.2), the bundle of sec 2.2.2 three pairs. Only the grouping the
    /// scene and the plots use changes; the attachment points stay. Errors (naming
    /// `source`) unless the fiber count is a non-zero multiple of it.
    pub fn regroup_motor_units(&mut self, fibers_per_unit: usize, source: &str) -> Result<()> {
        let n = self.sidecar.fiber_count();
        if fibers_per_unit == 0 || !n.is_multiple_of(fibers_per_unit) {
            return Err(TestbedError::invalid(
                source,
                fibers_per_unit,
                format!("the rig's {n} fibers must split into motor units of this many fibers"),
            ));
        }
        self.sidecar.bundle.fibers_per_unit = fibers_per_unit;
        Ok(())
    }

    /// Body handles. A link the loader folded into its parent (every link on a fixed
    /// joint: upper cap into the frame, tendon into the lower cap, load and counterweight
    /// into the arm) shares its parent's body; each shape of [`Rig::geometry`] names its
    /// part.
    pub fn bodies(&self) -> RigBodies {
        self.bodies
    }

    /// The part of the rig (URDF link) collider `c` belongs to (the rig's own colliders
    /// are in the world only with `RigOptions::collide`; [`Rig::geometry`] has them always).
    pub fn collider_part(&self, c: &Collider) -> RigPart {
        RigPart::from_code(c.user_data)
    }

    /// Elbow dynamics in use (URDF values unless overridden).
    pub fn elbow_dynamics(&self) -> JointDynamics {
        self.elbow_dynamics
    }

    /// Carriage dynamics in use.
    pub fn carriage_dynamics(&self) -> JointDynamics {
        self.carriage_dynamics
    }

    /// Number of fibers.
    pub fn fiber_count(&self) -> usize {
        self.upper_points.len()
    }

    /// Physics step, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Gravitational acceleration magnitude, m/s^2.
    pub fn gravity(&self) -> f64 {
        -(self.world.gravity.z as f64)
    }

    /// Load on the arm, kg.
    pub fn load_mass(&self) -> f64 {
        self.load_mass
    }

    /// World pose of the load's frame (the URDF load link's), whichever body carries it.
    pub fn load_pose(&self) -> Pose {
        *self.world.bodies[self.bodies.load].position() * self.load.pose
    }

    /// Replaces the load at L by `mass` kg of steel plates (sidecar plate radius and density).
    pub fn set_load_mass(&mut self, mass: f64) -> Result<()> {
        non_negative("load_mass", mass)?;
        let props = load_mass_properties(
            mass,
            self.sidecar.arm.load_plate_radius,
            self.sidecar.arm.load_density,
        );
        let body = &mut self.world.bodies[self.bodies.load];
        body.set_additional_mass_properties(
            self.load.base + props.transform_by(&self.load.pose),
            true,
        );
        body.recompute_mass_properties_from_colliders(&self.world.colliders);
        self.load_mass = mass;
        Ok(())
    }

    /// The yoke joint handle (the loop closure; removed from the world with the analytic
    /// yoke).
    pub fn yoke_joint(&self) -> ImpulseJointHandle {
        self.yoke
    }

    /// Target of the arm clamp, rad, if clamped.
    pub fn clamp_target(&self) -> Option<f64> {
        self.clamp
    }
}
