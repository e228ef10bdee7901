//! One shape of the rig's geometry ([`RigShape`]): a collider's shape, the body that
//! carries it and its pose there; `geometry.rs` keeps them apart from the rapier world.

use super::fold::RigPart;
use rapier3d::prelude::*;

/// One shape of the rig: a collider's shape, the body carrying it and its pose there.
#[derive(Clone)]
pub struct RigShape {
    /// The body carrying the shape.
    pub body: RigidBodyHandle,
    /// The rig part (URDF link) it came from.
    pub part: RigPart,
    /// Pose of the shape in the body's frame, m.
    pub local: Pose,
    /// The shape.
    pub shape: SharedShape,
}

impl std::fmt::Debug for RigShape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RigShape")
            .field("body", &self.body)
            .field("part", &self.part)
            .field("local", &self.local)
            .field("shape", &self.shape.shape_type())
            .finish()
    }
}

impl RigShape {
    /// World pose of the shape at the rig's current state: its body's pose (set by a
    /// step or by `Rig::set_arm_state`) in `bodies` (the rig's `world.bodies`).
    pub fn pose(&self, bodies: &RigidBodySet) -> Pose {
        *bodies[self.body].position() * self.local
    }
}
