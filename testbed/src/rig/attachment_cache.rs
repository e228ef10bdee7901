//! The fibers' attachment points cached where their bodies keep still
//! ([`AttachmentCache`]); `attachments.rs` takes and uses it.

use rapier3d::prelude::*;

/// The attachment points as far as they stay put: the upper ones in the world while the
/// upper cap's body (the fixed frame) keeps the pose they were taken at, the lower ones
/// turned into the world while the lower cap's body keeps its rotation (the analytic
/// carriage only translates). Each is used only while its pose still holds, and gives the
/// same bits as transforming the points afresh (`Pose::transform_point` is
/// rotation * p + translation).
#[derive(Clone, Debug, Default)]
pub(super) struct AttachmentCache {
    pub(super) upper_pose: Option<Pose>,
    pub(super) upper_world: Vec<Vector>,
    pub(super) lower_rotation: Option<Rotation>,
    pub(super) lower_turned: Vec<Vector>,
}
