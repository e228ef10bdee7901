//! Fixed links folded into their parents at load time.
//!
//! A URDF `fixed` joint adds no degree of freedom, but rapier's multibody keeps every link
//! as a body of its own and recomputes its mass matrix, Coriolis terms and kinematics once
//! per substep per link. The thesis rig has seven links and two degrees of freedom
//! (elbow, carriage): four of the links (upper cap, tendon, load, counterweight) only ride
//! on their parents. Folding them before the rapier bodies are built leaves three bodies
//! (frame, carriage with lower cap and tendon, arm with load and counterweight) whose
//! masses, centres of mass and inertias are the sums of their parts; the dynamics are the
//! same rigid-body dynamics in fewer links. Measured with callgrind (`hydromuscle-testbed
//! bench`, constant tensions): 197 k instructions per 1 ms step before, 114 k after.
//!
//! [`fold_fixed_links`] returns the folded tree (collisions and visuals of a folded link
//! moved to its host with their origins composed, joints re-parented) and, for every link
//! of the source URDF, its host and its pose in the host's frame, so that the rig can
//! place attachment points, the yoke and the load in the host bodies.

use crate::rig::sidecar::MuscleSidecar;
use rapier3d::glamx::{DQuat, DVec3, EulerRot};
use rapier3d::prelude::*;
use rapier3d_urdf::urdf_rs::{self, JointType, Robot};
use std::collections::HashMap;

/// A rigid transform in double precision: `x -> rotation * x + translation`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct DPose {
    pub rotation: DQuat,
    pub translation: DVec3,
}

impl DPose {
    pub const IDENTITY: Self = Self {
        rotation: DQuat::IDENTITY,
        translation: DVec3::ZERO,
    };

    /// The pose a URDF `<origin xyz rpy>` describes (rpy: roll about x, pitch about y,
    /// yaw about z, applied as `R = Rz(yaw) Ry(pitch) Rx(roll)`).
    pub fn from_urdf(p: &urdf_rs::Pose) -> Self {
        Self {
            rotation: DQuat::from_euler(EulerRot::ZYX, p.rpy[2], p.rpy[1], p.rpy[0]),
            translation: DVec3::from_array(p.xyz.0),
        }
    }

    /// `self * other` (first `other`, then `self`).
    pub fn compose(&self, other: &Self) -> Self {
        Self {
            rotation: self.rotation * other.rotation,
            translation: self.translation + self.rotation * other.translation,
        }
    }

    /// `self * origin` as a URDF origin. A pure translation (the rig's fixed joints) keeps
    /// `origin`'s rpy exactly.
    pub fn compose_urdf(&self, origin: &urdf_rs::Pose) -> urdf_rs::Pose {
        let composed = self.compose(&Self::from_urdf(origin));
        let rpy = if self.rotation == DQuat::IDENTITY {
            origin.rpy
        } else {
            let (yaw, pitch, roll) = composed.rotation.to_euler(EulerRot::ZYX);
            urdf_rs::Vec3([roll, pitch, yaw])
        };
        urdf_rs::Pose {
            xyz: urdf_rs::Vec3(composed.translation.to_array()),
            rpy,
        }
    }

    /// A point given in the link's frame, in the host's frame (m).
    pub fn point(&self, p: [f64; 3]) -> [f64; 3] {
        (self.rotation * DVec3::from_array(p) + self.translation).to_array()
    }

    /// A direction given in the link's frame, in the host's frame.
    pub fn vector(&self, v: [f64; 3]) -> [f64; 3] {
        (self.rotation * DVec3::from_array(v)).to_array()
    }

    /// As rapier's single-precision [`Pose`].
    pub fn to_rapier(self) -> Pose {
        let (q, t) = (self.rotation, self.translation);
        Pose::from_parts(
            Vector::new(t.x as Real, t.y as Real, t.z as Real),
            Rotation::from_xyzw(q.x as Real, q.y as Real, q.z as Real, q.w as Real).normalize(),
        )
    }
}

/// Where a link of the source URDF ended up.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Placement {
    /// The link that carries it in the folded tree (itself unless folded).
    pub host: String,
    /// Its frame in the host's frame.
    pub pose: DPose,
}

/// The folded tree and where every source link went.
#[derive(Clone, Debug)]
pub(super) struct Folded {
    /// The URDF tree without fixed joints.
    pub robot: Robot,
    /// Every source link by name.
    pub placement: HashMap<String, Placement>,
    /// Per link of `robot` (same order), the source link each of its `<collision>`
    /// elements came from.
    pub collision_sources: Vec<Vec<String>>,
}

impl Folded {
    /// Where the source link `name` is, if it exists.
    pub fn place(&self, name: &str) -> Option<&Placement> {
        self.placement.get(name)
    }
}

/// Folds every `fixed` joint's child into its parent (recursively: a chain of fixed
/// joints ends in the first link that moves). Joints whose parent was folded are
/// re-parented to the host with their origins composed. Inertials stay with their own
/// links in [`Folded::placement`]: the rig sums them into the host bodies
/// ([`host_mass_properties`]). Links are visited from the roots down, so a joint list in
/// any order works.
pub(super) fn fold_fixed_links(source: &Robot) -> Folded {
    let (placement, order) = place_links(source);
    let mut robot = Robot {
        name: source.name.clone(),
        links: Vec::new(),
        joints: Vec::new(),
        materials: source.materials.clone(),
    };
    let mut collision_sources = Vec::new();
    let mut index: HashMap<String, usize> = HashMap::new();
    for link in &source.links {
        if placement
            .get(&link.name)
            .is_some_and(|p| p.host == link.name)
        {
            index.insert(link.name.clone(), robot.links.len());
            robot.links.push(urdf_rs::Link {
                name: link.name.clone(),
                inertial: link.inertial.clone(),
                visual: Vec::new(),
                collision: Vec::new(),
            });
            collision_sources.push(Vec::new());
        }
    }
    move_geometry(
        source,
        &placement,
        &order,
        &index,
        &mut robot,
        &mut collision_sources,
    );
    for &j in &order {
        let joint = &source.joints[j];
        if joint.joint_type == JointType::Fixed {
            continue;
        }
        let parent = &placement[&joint.parent.link];
        let mut joint = joint.clone();
        joint.parent.link = parent.host.clone();
        joint.origin = parent.pose.compose_urdf(&joint.origin);
        robot.joints.push(joint);
    }
    Folded {
        robot,
        placement,
        collision_sources,
    }
}

/// Where every link of `source` lands (a link on a fixed joint on its parent's host, at
/// the composed pose; any other link is its own host), and the joints from the roots to
/// the leaves.
fn place_links(source: &Robot) -> (HashMap<String, Placement>, Vec<usize>) {
    let children: HashMap<&str, Vec<usize>> =
        source
            .joints
            .iter()
            .enumerate()
            .fold(HashMap::new(), |mut m, (i, j)| {
                m.entry(j.parent.link.as_str()).or_default().push(i);
                m
            });
    let is_child: std::collections::HashSet<&str> = source
        .joints
        .iter()
        .map(|j| j.child.link.as_str())
        .collect();
    let mut placement: HashMap<String, Placement> = HashMap::new();
    let mut order: Vec<usize> = Vec::new(); // joints from the roots to the leaves
    let mut stack: Vec<&str> = source
        .links
        .iter()
        .map(|l| l.name.as_str())
        .filter(|n| !is_child.contains(n))
        .collect();
    for root in &stack {
        placement.insert(
            root.to_string(),
            Placement {
                host: root.to_string(),
                pose: DPose::IDENTITY,
            },
        );
    }
    while let Some(link) = stack.pop() {
        for &j in children.get(link).map(Vec::as_slice).unwrap_or(&[]) {
            let joint = &source.joints[j];
            let parent = placement[link].clone();
            let child = joint.child.link.as_str();
            let place = if joint.joint_type == JointType::Fixed {
                Placement {
                    host: parent.host.clone(),
                    pose: parent.pose.compose(&DPose::from_urdf(&joint.origin)),
                }
            } else {
                Placement {
                    host: child.to_string(),
                    pose: DPose::IDENTITY,
                }
            };
            placement.insert(child.to_string(), place);
            order.push(j);
            stack.push(child);
        }
    }
    (placement, order)
}

/// The collision and visual geometry of every link moved onto its host (`index`: host
/// name to its link in `robot`): the hosts' own first, then that of the folded links in
/// tree order; each collision's source link recorded.
fn move_geometry(
    source: &Robot,
    placement: &HashMap<String, Placement>,
    order: &[usize],
    index: &HashMap<String, usize>,
    robot: &mut Robot,
    collision_sources: &mut [Vec<String>],
) {
    let mut sources: Vec<&str> = source
        .links
        .iter()
        .map(|l| l.name.as_str())
        .filter(|n| placement.get(*n).is_some_and(|p| p.host == *n))
        .collect();
    sources.extend(
        order
            .iter()
            .map(|&j| source.joints[j].child.link.as_str())
            .filter(|n| placement[*n].host != *n),
    );
    for name in sources {
        let link = source
            .links
            .iter()
            .find(|l| l.name == name)
            .expect("placed links exist");
        let place = &placement[name];
        let h = index[&place.host];
        for c in &link.collision {
            let mut c = c.clone();
            c.origin = place.pose.compose_urdf(&c.origin);
            robot.links[h].collision.push(c);
            collision_sources[h].push(name.to_string());
        }
        for v in &link.visual {
            let mut v = v.clone();
            v.origin = place.pose.compose_urdf(&v.origin);
            robot.links[h].visual.push(v);
        }
    }
}

/// Mass properties of a URDF `<inertial>` in its link's frame, as the URDF loader builds
/// them (centre of mass at the origin's translation, the inertia matrix as given).
pub(super) fn inertial_mass_properties(inertial: &urdf_rs::Inertial) -> MassProperties {
    let i = &inertial.inertia;
    let t = inertial.origin.xyz.0;
    MassProperties::with_inertia_matrix(
        Vector::new(t[0] as Real, t[1] as Real, t[2] as Real),
        inertial.mass.value as Real,
        rapier3d::math::Matrix::from_cols(
            Vector::new(i.ixx as Real, i.ixy as Real, i.ixz as Real),
            Vector::new(i.ixy as Real, i.iyy as Real, i.iyz as Real),
            Vector::new(i.ixz as Real, i.iyz as Real, i.izz as Real),
        ),
    )
}

/// The mass properties every link folded into `host` adds to it (in the host's frame),
/// leaving out the links named in `except` (the load, which the rig sets per scenario).
pub(super) fn host_mass_properties(
    source: &Robot,
    folded: &Folded,
    host: &str,
    except: &[&str],
) -> MassProperties {
    source
        .links
        .iter()
        .filter(|l| l.name != host && !except.contains(&l.name.as_str()))
        .filter_map(|l| {
            let place = folded.place(&l.name)?;
            (place.host == host).then(|| {
                inertial_mass_properties(&l.inertial).transform_by(&place.pose.to_rapier())
            })
        })
        .fold(MassProperties::default(), |a, b| a + b)
}

/// The part of the rig a collider belongs to, from the URDF link it came from (set at
/// load time in the collider's `user_data`, since a folded link shares its host's body).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RigPart {
    /// The fixed frame (the URDF root).
    Frame,
    /// The upper manifold end cap.
    UpperCap,
    /// The lower end cap on the carriage.
    LowerCap,
    /// The tendon and its yoke.
    Tendon,
    /// The arm.
    Arm,
    /// The load at L.
    Load,
    /// Any other link (the counterweight).
    Other,
}

impl RigPart {
    /// The part the sidecar names `link` (`root`: the URDF's root link).
    pub(super) fn of_link(link: &str, root: &str, sidecar: &MuscleSidecar) -> Self {
        if link == root {
            Self::Frame
        } else if link == sidecar.bundle.upper_link {
            Self::UpperCap
        } else if link == sidecar.bundle.lower_link {
            Self::LowerCap
        } else if link == sidecar.yoke.link {
            Self::Tendon
        } else if link == sidecar.arm.load_link {
            Self::Load
        } else if link == sidecar.arm.link {
            Self::Arm
        } else {
            Self::Other
        }
    }

    /// The code stored in a collider's `user_data`.
    pub(super) fn code(self) -> u128 {
        1 + self as u128
    }

    /// The part a collider's `user_data` names (`Other` for a collider the rig did not make).
    pub(super) fn from_code(code: u128) -> Self {
        [
            Self::Frame,
            Self::UpperCap,
            Self::LowerCap,
            Self::Tendon,
            Self::Arm,
            Self::Load,
        ]
        .into_iter()
        .find(|p| p.code() == code)
        .unwrap_or(Self::Other)
    }
}
