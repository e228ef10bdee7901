//! The thesis's robot-arm rig (sec 2.5, 3.2) as a rapier3d world loaded from `urdf/arm.urdf`
//! and its sidecar `urdf/muscles.toml`.
//!
//! The URDF tree (frame -> upper cap, frame -> carriage -> lower cap -> tendon,
//! frame -> elbow -> arm -> load, counterweight) becomes one rapier multibody with a fixed
//! root: reduced coordinates hold the elbow pivot and the carriage guide exactly. Links on
//! fixed joints are folded into their parents before the bodies are built (`fold.rs`), so
//! the multibody has three bodies (frame with the upper cap, carriage with lower cap and
//! tendon, arm with load and counterweight) for its two degrees of freedom. The
//! Scotch yoke that closes the loop arm -> pin -> slot -> tendon is, by default
//! ([`YokeModel::Analytic`]), analytic: the carriage leaves the multibody as a fixed
//! body the rig places at q = R sin theta after each step, mapped to the elbow (`yoke.rs`); with
//! `RigOptions::yoke` = [`YokeModel::Joint`] it is a one-axis impulse joint between two
//! links of that multibody (rapier 0.36 builds one relative Jacobian for such loop
//! closures). What the loader drops is added here: joint damping and dry
//! friction (`<dynamics>`, as the multibody's per-DoF damping and friction), the effort
//! limit (the largest torque of the arm clamp), the velocity limit (reported), and a
//! non-zero initial pose.
//!
//! One concept per file:
//!
//! - `bodies.rs`: [`Rig`] (the rapier world, the handles of its bodies and joints, the
//!   attachment points), [`RigBodies`], [`JointDynamics`], the load at L
//!   ([`load_mass_properties`]) and the motor-unit grouping;
//! - `fold.rs`: fixed links folded into their parents at load time, [`RigPart`] (the
//!   URDF link each collider came from);
//! - `geometry.rs`: the rig's geometry, the colliders' shapes on their bodies, out of the
//!   rapier world unless the rig collides (`RigOptions::collide`); `shape.rs`: [`RigShape`];
//! - `options.rs`: [`RigOptions`]; `files.rs`: [`RigFiles`], a rig's URDF and sidecar
//!   files ([`Rig::open`]);
//! - `urdf.rs`: assembly from URDF and sidecar ([`Rig::thesis`], [`Rig::from_files`],
//!   [`Rig::from_strs`], [`THESIS_URDF`], [`THESIS_SIDECAR`]);
//! - `motion.rs`: the coordinates theta and q and their rates, states and recorded poses,
//!   the arm clamp, the physics step, the energies;
//! - `yoke.rs`: the yoke analytic (the default: the carriage placed at
//!   q = R sin theta, its forces and inertia mapped to the elbow) or a loop closure;
//! - `yoke_model.rs`: [`YokeModel`] and the analytic yoke's state;
//! - `elbow.rs`: the elbow a joint of the multibody (the default) or an impulse revolute
//!   joint on the free arm (with the analytic yoke);
//! - `elbow_model.rs`: [`ElbowJoint`] and the impulse elbow's state;
//! - `attachments.rs`: [`Chord`]s of the fibers and the tensions applied at their ends;
//!   `attachment_cache.rs`: the attachment points where their bodies keep still;
//! - `sidecar.rs`: the muscle sidecar ([`sidecar::MuscleSidecar`]);
//!   `sidecar_checks.rs`: the sidecar checked against its URDF (links, joint types,
//!   attachment points on their links' geometry, each fiber's fit at theta_0);
//! - `reduced_arm.rs`: the rig reduced to the elbow angle ([`reduced_arm::ReducedArm`]);
//! - `buckling.rs`: the buckled shapes of slack fibers ([`buckling::BundleShaper`]).

mod attachment_cache;
mod attachments;
mod bodies;
pub mod buckling;
mod elbow;
mod elbow_model;
mod files;
mod fold;
mod geometry;
mod motion;
mod options;
pub mod reduced_arm;
mod shape;
pub mod sidecar;
mod sidecar_checks;
mod urdf;
mod yoke;
mod yoke_model;

pub use attachments::Chord;
pub use bodies::{JointDynamics, Rig, RigBodies, load_mass_properties};
pub use elbow_model::ElbowJoint;
pub use files::RigFiles;
pub use fold::RigPart;
pub use options::RigOptions;
pub use shape::RigShape;
pub use sidecar_checks::{ATTACHMENT_TOLERANCE, REST_LENGTH_TOLERANCE};
pub use urdf::{RIG_COLLISION_GROUPS, THESIS_SIDECAR, THESIS_URDF};
pub use yoke_model::YokeModel;
