//! The muscle sidecar checked against its URDF before the rig is built, so that a user's
//! own robot fails with the sidecar key and the URDF element at fault rather than deep in
//! the assembly:
//!
//! - every link the sidecar names exists in the URDF (`bundle.upper_link`,
//!   `bundle.lower_link`, `arm.link`, `arm.load_link`, `yoke.link`, `yoke.pin_link`);
//! - the joints it names exist and are of a type the rig drives: `arm.joint` revolute (an
//!   angle between its `<limit>`s), `carriage.joint` prismatic (the end cap's guide);
//! - every attachment point (each fiber's two ends, the yoke's pin and slot centre) lies
//!   on its link's geometry, its `<collision>` shapes (else its `<visual>` ones), within
//!   [`ATTACHMENT_TOLERANCE`]; mesh shapes are not measured (a point of a link whose only
//!   shapes are meshes passes);
//! - each fiber fits: at `arm.theta0_deg`, where the sidecar puts every fiber at its full
//!   active length (sec 3.2: theta_0 = -40 deg), the chord between its attachment points
//!   is `bundle.active_length` within [`REST_LENGTH_TOLERANCE`]. The pose there is the
//!   URDF's forward kinematics at elbow angle theta_0 and carriage q = R sin theta_0 (the
//!   Scotch yoke's relation; every other joint at 0).

use super::fold::DPose;
use crate::error::{Result, TestbedError};
use crate::rig::sidecar::MuscleSidecar;
use rapier3d::glamx::{DQuat, DVec3};
use rapier3d_urdf::urdf_rs::{self, Geometry, JointType};
use std::path::Path;

/// How far an attachment point may lie outside its link's geometry, m: 2 mm, a tenth of
/// the thesis's fitting spacing (25 mm between adjacent fibers, sec 3.2).
pub const ATTACHMENT_TOLERANCE: f64 = 0.002;

/// How far a fiber's chord at theta_0 may differ from its active length l0, m: 1 mm,
/// 0.56 % of the thesis's l0 = 17.78 cm (sec 3.2).
pub const REST_LENGTH_TOLERANCE: f64 = 0.001;

/// The files being checked, for the errors.
struct Sources<'a> {
    urdf: &'a Path,
    sidecar: &'a Path,
}

impl Sources<'_> {
    /// An error of sidecar key `key` that the URDF refutes.
    fn err(&self, key: &str, message: impl std::fmt::Display) -> TestbedError {
        TestbedError::Sidecar {
            path: self.sidecar.to_path_buf(),
            message: format!("`{key}`: {message} (URDF {})", self.urdf.display()),
        }
    }
}

/// Every check of the module docs, in order; the first failure is returned.
pub(super) fn check_against_urdf(
    sidecar: &MuscleSidecar,
    sidecar_path: &Path,
    robot: &urdf_rs::Robot,
    urdf_path: &Path,
) -> Result<()> {
    let src = Sources {
        urdf: urdf_path,
        sidecar: sidecar_path,
    };
    let links = [
        ("bundle.upper_link", &sidecar.bundle.upper_link),
        ("bundle.lower_link", &sidecar.bundle.lower_link),
        ("arm.link", &sidecar.arm.link),
        ("arm.load_link", &sidecar.arm.load_link),
        ("yoke.link", &sidecar.yoke.link),
        ("yoke.pin_link", &sidecar.yoke.pin_link),
    ];
    for (key, name) in links {
        link(robot, name)
            .ok_or_else(|| src.err(key, format!("no <link name=\"{name}\"> in the URDF")))?;
    }
    check_joint(
        robot,
        &src,
        "arm.joint",
        &sidecar.arm.joint,
        JointType::Revolute,
    )?;
    check_joint(
        robot,
        &src,
        "carriage.joint",
        &sidecar.carriage.joint,
        JointType::Prismatic,
    )?;
    check_attachments(sidecar, robot, &src)?;
    check_rest_lengths(sidecar, robot, &src)
}

fn link<'r>(robot: &'r urdf_rs::Robot, name: &str) -> Option<&'r urdf_rs::Link> {
    robot.links.iter().find(|l| l.name == name)
}

/// Joint `name` exists and is of type `want`.
fn check_joint(
    robot: &urdf_rs::Robot,
    src: &Sources,
    key: &str,
    name: &str,
    want: JointType,
) -> Result<()> {
    let j = robot
        .joints
        .iter()
        .find(|j| j.name == name)
        .ok_or_else(|| src.err(key, format!("no <joint name=\"{name}\"> in the URDF")))?;
    if j.joint_type != want {
        return Err(src.err(
            key,
            format!(
                "<joint name=\"{name}\"> is of type {:?}; the rig drives this joint only as \
                 type {want:?}",
                j.joint_type
            ),
        ));
    }
    Ok(())
}

/// Each attachment point within [`ATTACHMENT_TOLERANCE`] of its link's geometry.
fn check_attachments(sidecar: &MuscleSidecar, robot: &urdf_rs::Robot, src: &Sources) -> Result<()> {
    let b = &sidecar.bundle;
    let mut points: Vec<(String, &str, [f64; 3])> = Vec::new();
    for (i, f) in sidecar.fibers.iter().enumerate() {
        points.push((format!("fiber[{i}].upper"), &b.upper_link, f.upper));
        points.push((format!("fiber[{i}].lower"), &b.lower_link, f.lower));
    }
    points.push(("yoke.pin".into(), &sidecar.yoke.pin_link, sidecar.yoke.pin));
    points.push((
        "yoke.slot_center".into(),
        &sidecar.yoke.link,
        sidecar.yoke.slot_center,
    ));
    for (key, name, p) in points {
        let l = link(robot, name).expect("checked above");
        match distance_to_link(l, DVec3::from_array(p)) {
            None => {
                return Err(src.err(
                    &key,
                    format!("<link name=\"{name}\"> has no <collision> or <visual> geometry to attach to"),
                ));
            }
            Some(d) if d > ATTACHMENT_TOLERANCE => {
                return Err(src.err(
                    &key,
                    format!(
                        "point {p:?} m lies {:.1} mm outside the geometry of <link \
                         name=\"{name}\"> (tolerance {:.1} mm)",
                        d * 1e3,
                        ATTACHMENT_TOLERANCE * 1e3
                    ),
                ));
            }
            Some(_) => {}
        }
    }
    Ok(())
}

/// Distance of `p` (link frame, m) from the link's nearest shape: its collision shapes,
/// else its visual ones; `None` without any; 0 for a mesh (not measured).
fn distance_to_link(l: &urdf_rs::Link, p: DVec3) -> Option<f64> {
    let shapes: Vec<(&urdf_rs::Pose, &Geometry)> = if l.collision.is_empty() {
        l.visual.iter().map(|v| (&v.origin, &v.geometry)).collect()
    } else {
        l.collision
            .iter()
            .map(|c| (&c.origin, &c.geometry))
            .collect()
    };
    shapes
        .into_iter()
        .map(|(origin, g)| {
            let pose = DPose::from_urdf(origin);
            let q = pose.rotation.inverse() * (p - pose.translation);
            distance_to_shape(g, q)
        })
        .reduce(f64::min)
}

/// Distance of `q` (in the shape's own frame, m) from a URDF shape (0 inside it).
fn distance_to_shape(g: &Geometry, q: DVec3) -> f64 {
    match g {
        Geometry::Box { size } => {
            let h = DVec3::from_array(size.0) * 0.5;
            (q.abs() - h).max(DVec3::ZERO).length()
        }
        Geometry::Cylinder { radius, length } => {
            let radial = ((q.x * q.x + q.y * q.y).sqrt() - radius).max(0.0);
            let axial = (q.z.abs() - 0.5 * length).max(0.0);
            radial.hypot(axial)
        }
        Geometry::Capsule { radius, length } => {
            let z = q.z.clamp(-0.5 * length, 0.5 * length);
            ((q - DVec3::new(0.0, 0.0, z)).length() - radius).max(0.0)
        }
        Geometry::Sphere { radius } => (q.length() - radius).max(0.0),
        Geometry::Mesh { .. } => 0.0,
    }
}

/// Each fiber's chord at theta_0 is l0 within [`REST_LENGTH_TOLERANCE`].
fn check_rest_lengths(
    sidecar: &MuscleSidecar,
    robot: &urdf_rs::Robot,
    src: &Sources,
) -> Result<()> {
    let theta0 = sidecar.arm.theta0_deg.to_radians();
    let q0 = sidecar.arm.lever_arm * theta0.sin();
    let coordinate = |joint: &str| {
        if joint == sidecar.arm.joint {
            theta0
        } else if joint == sidecar.carriage.joint {
            q0
        } else {
            0.0
        }
    };
    let b = &sidecar.bundle;
    let upper = world_pose(robot, &b.upper_link, &coordinate);
    let lower = world_pose(robot, &b.lower_link, &coordinate);
    let (Some(upper), Some(lower)) = (upper, lower) else {
        return Err(src.err(
            "bundle.upper_link",
            "the end caps are not both on one tree from the URDF's root",
        ));
    };
    for (i, f) in sidecar.fibers.iter().enumerate() {
        let a = DVec3::from_array(upper.point(f.upper));
        let c = DVec3::from_array(lower.point(f.lower));
        let chord = (a - c).length();
        if (chord - b.active_length).abs() > REST_LENGTH_TOLERANCE {
            return Err(src.err(
                &format!("fiber[{i}]"),
                format!(
                    "the chord between its attachment points is {:.2} mm at arm.theta0_deg = \
                     {} deg, where the fiber is at its active length bundle.active_length = \
                     {:.2} mm (tolerance {:.1} mm): the bundle does not fit between its \
                     attachments",
                    chord * 1e3,
                    sidecar.arm.theta0_deg,
                    b.active_length * 1e3,
                    REST_LENGTH_TOLERANCE * 1e3
                ),
            ));
        }
    }
    Ok(())
}

/// World pose of link `name` with each joint at `coordinate(joint name)` (rad or m), by
/// the URDF's kinematics: child = parent * origin * motion(axis, coordinate). `None` if
/// the link is not on a tree from a root (a cycle).
fn world_pose(
    robot: &urdf_rs::Robot,
    name: &str,
    coordinate: &dyn Fn(&str) -> f64,
) -> Option<DPose> {
    let mut pose = DPose::IDENTITY;
    let mut link = name;
    for _ in 0..=robot.joints.len() {
        let Some(j) = robot.joints.iter().find(|j| j.child.link == link) else {
            return Some(pose);
        };
        let axis = DVec3::from_array(j.axis.xyz.0).normalize_or_zero();
        let x = coordinate(&j.name);
        let motion = match j.joint_type {
            JointType::Revolute | JointType::Continuous => DPose {
                rotation: DQuat::from_axis_angle(axis, x),
                translation: DVec3::ZERO,
            },
            JointType::Prismatic => DPose {
                rotation: DQuat::IDENTITY,
                translation: axis * x,
            },
            _ => DPose::IDENTITY,
        };
        pose = DPose::from_urdf(&j.origin).compose(&motion).compose(&pose);
        link = &j.parent.link;
    }
    None
}
