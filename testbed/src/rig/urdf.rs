//! Rig assembly from URDF and sidecar text: links and joints by the sidecar's names, one
//! multibody with a fixed root, the Scotch-yoke loop closure, the joint dynamics the
//! loader drops (damping, friction, effort and velocity limits), the load and the initial
//! pose. Errors name the file (and, for malformed XML, the line and column).

use super::bodies::{JointDynamics, LoadMount, Rig, RigBodies, v3};
use super::fold::{
    DPose, Folded, RigPart, fold_fixed_links, host_mass_properties, inertial_mass_properties,
};
use super::options::RigOptions;
use crate::error::{Result, TestbedError};
use crate::rig::sidecar::MuscleSidecar;
use rapier3d::prelude::*;
use rapier3d_urdf::{
    UrdfLoaderOptions, UrdfMultibodyOptions, UrdfRobot, UrdfRobotHandles, urdf_rs,
};
use std::path::{Path, PathBuf};

/// The collision and solver groups of the rig's colliders when they stay in the contact
/// pipeline (`RigOptions::collide`): members of group 1, interacting with every group but
/// their own, so the rig's links never touch each other (they overlap at their joints)
/// and touch whatever a user adds in another group (rapier's default is all groups).
pub const RIG_COLLISION_GROUPS: InteractionGroups = InteractionGroups::new(
    Group::GROUP_1,
    Group::GROUP_1.complement(),
    InteractionTestMode::And,
);

/// The rig's URDF, compiled in.
pub const THESIS_URDF: &str = include_str!("../../../urdf/arm.urdf");
/// The rig's muscle sidecar, compiled in.
pub const THESIS_SIDECAR: &str = include_str!("../../../urdf/muscles.toml");

/// Line and column (1-based) of the first XML well-formedness error in `text`, if any:
/// urdf-rs reports what is wrong but not where.
fn xml_error_position(text: &str) -> Option<(u64, u64)> {
    use xml::common::Position;
    for event in xml::reader::EventReader::new(text.as_bytes()) {
        match event {
            Err(e) => {
                let p = e.position();
                return Some((p.row + 1, p.column + 1));
            }
            Ok(xml::reader::XmlEvent::EndDocument) => return None,
            Ok(_) => {}
        }
    }
    None
}

/// The mass properties of link `name`'s own `<inertial>` (zero if it has none).
fn own_mass_properties(robot: &urdf_rs::Robot, name: &str) -> MassProperties {
    robot
        .links
        .iter()
        .find(|l| l.name == name)
        .map(|l| inertial_mass_properties(&l.inertial))
        .unwrap_or_default()
}

fn urdf_err(path: &Path, message: impl Into<String>) -> TestbedError {
    TestbedError::Urdf {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

fn joint_dynamics(robot: &urdf_rs::Robot, name: &str, path: &Path) -> Result<JointDynamics> {
    let j = robot
        .joints
        .iter()
        .find(|j| j.name == name)
        .ok_or_else(|| urdf_err(path, format!("no joint named `{name}`")))?;
    let (damping, friction) = j
        .dynamics
        .as_ref()
        .map(|d| (d.damping, d.friction))
        .unwrap_or((0.0, 0.0));
    let dynamics = JointDynamics {
        damping,
        friction,
        effort: j.limit.effort,
        velocity: j.limit.velocity,
        lower: j.limit.lower,
        upper: j.limit.upper,
    };
    for (field, v) in [
        ("damping", damping),
        ("friction", friction),
        ("effort", dynamics.effort),
        ("velocity", dynamics.velocity),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(urdf_err(
                path,
                format!("joint `{name}` {field} = {v} must be finite and >= 0"),
            ));
        }
    }
    if dynamics.lower.is_nan() || dynamics.upper.is_nan() || dynamics.lower >= dynamics.upper {
        return Err(urdf_err(
            path,
            format!(
                "joint `{name}` limit lower {} must be below upper {}",
                dynamics.lower, dynamics.upper
            ),
        ));
    }
    Ok(dynamics)
}

/// The URDF text parsed; a malformed one names the line and column of its XML error.
fn parse_urdf(urdf: &str, urdf_path: &Path) -> Result<urdf_rs::Robot> {
    urdf_rs::read_from_string(urdf).map_err(|e| {
        let at = xml_error_position(urdf)
            .map(|(line, column)| format!(" (XML error at line {line}, column {column})"))
            .unwrap_or_default();
        urdf_err(urdf_path, format!("{e:#}{at}"))
    })
}

/// How the loader builds the rig: a fixed root, dynamic bodies that never sleep.
fn loader_options() -> UrdfLoaderOptions {
    UrdfLoaderOptions {
        make_roots_fixed: true,
        rigid_body_blueprint: RigidBodyBuilder::dynamic().can_sleep(false),
        ..UrdfLoaderOptions::default()
    }
}

/// The folder meshes of the URDF at `urdf_path` are relative to.
fn mesh_dir(urdf_path: &Path) -> PathBuf {
    urdf_path
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default()
}

/// An empty world with the gravity, step and solver iterations of `options`.
fn new_world(options: &RigOptions) -> PhysicsWorld {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -(options.gravity as Real));
    world.integration_parameters.dt = options.dt as Real;
    world.integration_parameters.num_solver_iterations = options.solver_iterations;
    world
}

/// Where the links and joints the sidecar names ended up in the loaded robot.
struct Found {
    /// The URDF's root link.
    root: String,
    /// Host link index into the loader's output and pose in the host's frame of: the
    /// root, the upper cap, the lower cap, the yoke's slot link, the arm, the load, the
    /// yoke's pin link.
    places: [(usize, DPose); 7],
    elbow_index: usize,
    carriage_index: usize,
}

impl Found {
    fn locate(
        urdf_robot: &urdf_rs::Robot,
        folded: &Folded,
        robot: &UrdfRobot,
        sidecar: &MuscleSidecar,
        urdf_path: &Path,
    ) -> Result<Self> {
        // Where each URDF link the sidecar names ended up: its host link's index into the
        // loader's output and the link's pose in the host's frame.
        let place = |name: &str| -> Result<(usize, DPose)> {
            let p = folded
                .place(name)
                .ok_or_else(|| urdf_err(urdf_path, format!("no link named `{name}`")))?;
            let urdf_index = folded
                .robot
                .links
                .iter()
                .position(|l| l.name == p.host)
                .expect("hosts are links of the folded tree");
            let i = robot
                .links
                .iter()
                .position(|l| l.urdf_link_index == urdf_index)
                .ok_or_else(|| {
                    urdf_err(
                        urdf_path,
                        format!("link `{name}` has no body (empty links are dropped)"),
                    )
                })?;
            Ok((i, p.pose))
        };
        let joint_pos = |name: &str| -> Result<usize> {
            let urdf_index = folded
                .robot
                .joints
                .iter()
                .position(|j| j.name == name)
                .unwrap_or(usize::MAX);
            robot
                .joints
                .iter()
                .position(|j| j.urdf_joint_index == urdf_index)
                .ok_or_else(|| urdf_err(urdf_path, format!("joint `{name}` missing after loading")))
        };
        let root = urdf_robot
            .links
            .iter()
            .position(|l| !urdf_robot.joints.iter().any(|j| j.child.link == l.name))
            .map(|i| urdf_robot.links[i].name.clone())
            .ok_or_else(|| urdf_err(urdf_path, "no root link"))?;
        let places = [
            place(&root)?,
            place(&sidecar.bundle.upper_link)?,
            place(&sidecar.bundle.lower_link)?,
            place(&sidecar.yoke.link)?,
            place(&sidecar.arm.link)?,
            place(&sidecar.arm.load_link)?,
            place(&sidecar.yoke.pin_link)?,
        ];
        Ok(Self {
            root,
            places,
            elbow_index: joint_pos(&sidecar.arm.joint)?,
            carriage_index: joint_pos(&sidecar.carriage.joint)?,
        })
    }

    /// The rig's bodies and the yoke pin's body among the inserted links.
    fn bodies(
        &self,
        handles: &UrdfRobotHandles<Option<MultibodyJointHandle>>,
    ) -> (RigBodies, RigidBodyHandle) {
        let h = |i: usize| handles.links[self.places[i].0].body;
        let bodies = RigBodies {
            frame: h(0),
            upper_cap: h(1),
            lower_cap: h(2),
            tendon: h(3),
            arm: h(4),
            load: h(5),
        };
        (bodies, h(6))
    }

    /// The fibers' upper and lower attachment points in their host bodies' frames.
    fn attachment_points(&self, sidecar: &MuscleSidecar) -> [Vec<Vector>; 2] {
        let (upper_pose, lower_pose) = (self.places[1].1, self.places[2].1);
        [
            sidecar
                .fibers
                .iter()
                .map(|f| v3(upper_pose.point(f.upper)))
                .collect(),
            sidecar
                .fibers
                .iter()
                .map(|f| v3(lower_pose.point(f.lower)))
                .collect(),
        ]
    }
}

/// Each collider remembers the rig part (URDF link) it came from: a folded link shares
/// its host's body.
fn tag_rig_parts(
    world: &mut PhysicsWorld,
    handles: &UrdfRobotHandles<Option<MultibodyJointHandle>>,
    link_urdf: &[usize],
    folded: &Folded,
    root: &str,
    sidecar: &MuscleSidecar,
) {
    for (host, link) in handles.links.iter().enumerate() {
        let urdf_index = link_urdf[host];
        let sources = &folded.collision_sources[urdf_index];
        let host_name = &folded.robot.links[urdf_index].name;
        for (k, c) in link.colliders.iter().enumerate() {
            // one collider per <collision> of a primitive shape, in order
            let source = if link.colliders.len() == sources.len() {
                &sources[k]
            } else {
                host_name
            };
            if let Some(collider) = world.colliders.get_mut(c.handle) {
                collider.user_data = RigPart::of_link(source, root, sidecar).code();
            }
        }
    }
}

/// The Scotch yoke: locks the pin's position along the slot link's `locked_axis` (slot
/// and pin given in their links' frames, placed in their host bodies).
fn insert_yoke(
    world: &mut PhysicsWorld,
    found: &Found,
    sidecar: &MuscleSidecar,
    tendon: RigidBodyHandle,
    pin_body: RigidBodyHandle,
) -> ImpulseJointHandle {
    let (slot_pose, pin_pose) = (found.places[3].1, found.places[6].1);
    let slot_axis = v3(slot_pose.vector(sidecar.yoke.locked_axis));
    let pin_axis = v3(pin_pose.vector(sidecar.yoke.locked_axis));
    let frame1 = Pose::from_parts(
        v3(slot_pose.point(sidecar.yoke.slot_center)),
        GenericJoint::complete_ang_frame(slot_axis),
    );
    let yoke_joint = GenericJointBuilder::new(JointAxesMask::LIN_X)
        .local_frame1(frame1)
        .local_frame2(Pose::from_parts(
            v3(pin_pose.point(sidecar.yoke.pin)),
            GenericJoint::complete_ang_frame(pin_axis),
        ))
        .contacts_enabled(false)
        .build();
    world
        .impulse_joints
        .insert(tendon, pin_body, yoke_joint, true)
}

/// The rig's colliders are geometry (buckling obstacles, rendering), not contact bodies:
/// the links never touch in the thesis rig. Disabled, they stay out of the broad and
/// narrow phases. Kept in the pipeline (`collide`), they share one group that excludes
/// itself: the links overlap where they are jointed, so they touch what a user adds to
/// the world, never each other.
fn set_collision_groups(world: &mut PhysicsWorld, collide: bool) {
    for (_, c) in world.colliders.iter_mut() {
        if collide {
            c.set_collision_groups(RIG_COLLISION_GROUPS);
            c.set_solver_groups(RIG_COLLISION_GROUPS);
        } else {
            c.set_enabled(false);
        }
    }
}

/// The load's host link and mount: the host carries the other folded links' masses
/// always and the load's as set per scenario (`Rig::set_load_mass`).
fn load_mount(
    urdf_robot: &urdf_rs::Robot,
    folded: &Folded,
    found: &Found,
    sidecar: &MuscleSidecar,
) -> (String, LoadMount) {
    let load_host = folded
        .place(&sidecar.arm.load_link)
        .map(|p| p.host.clone())
        .unwrap_or_default();
    let load = LoadMount {
        pose: found.places[5].1.to_rapier(),
        base: if load_host == sidecar.arm.load_link {
            MassProperties::default()
        } else {
            host_mass_properties(urdf_robot, folded, &load_host, &[&sidecar.arm.load_link])
                + own_mass_properties(urdf_robot, &load_host)
        },
    };
    (load_host, load)
}

impl Rig {
    /// The thesis rig from the compiled-in `urdf/arm.urdf` and `urdf/muscles.toml`.
    pub fn thesis(options: RigOptions) -> Result<Self> {
        Self::from_strs(
            THESIS_URDF,
            Path::new("urdf/arm.urdf"),
            THESIS_SIDECAR,
            Path::new("urdf/muscles.toml"),
            options,
        )
    }

    /// A rig from a URDF file and its sidecar file.
    pub fn from_files(urdf: &Path, sidecar: &Path, options: RigOptions) -> Result<Self> {
        let read = |p: &Path| {
            std::fs::read_to_string(p).map_err(|source| TestbedError::Io {
                path: p.to_path_buf(),
                source,
            })
        };
        let urdf_text = read(urdf)?;
        let sidecar_text = read(sidecar)?;
        Self::from_strs(&urdf_text, urdf, &sidecar_text, sidecar, options)
    }

    /// A rig from URDF and sidecar text; the paths only name the sources in errors.
    pub fn from_strs(
        urdf: &str,
        urdf_path: &Path,
        sidecar: &str,
        sidecar_path: &Path,
        options: RigOptions,
    ) -> Result<Self> {
        options.validate()?;
        let sidecar = MuscleSidecar::from_str_at(sidecar, sidecar_path)?;
        let urdf_robot = parse_urdf(urdf, urdf_path)?;
        super::sidecar_checks::check_against_urdf(&sidecar, sidecar_path, &urdf_robot, urdf_path)?;
        let elbow_dynamics = joint_dynamics(&urdf_robot, &sidecar.arm.joint, urdf_path)?;
        let carriage_dynamics = joint_dynamics(&urdf_robot, &sidecar.carriage.joint, urdf_path)?;
        // Fixed links ride on their parents (rig/fold.rs): fold them before rapier builds
        // one body per link.
        let folded = fold_fixed_links(&urdf_robot);
        let robot = UrdfRobot::from_robot(&folded.robot, loader_options(), &mesh_dir(urdf_path));
        let found = Found::locate(&urdf_robot, &folded, &robot, &sidecar, urdf_path)?;
        let mut world = new_world(&options);
        // the folded tree's link index of each loader link (the loader is consumed below)
        let link_urdf: Vec<usize> = robot.links.iter().map(|l| l.urdf_link_index).collect();
        let handles = robot.insert_using_multibody_joints(
            &mut world.bodies,
            &mut world.colliders,
            &mut world.multibody_joints,
            UrdfMultibodyOptions::DISABLE_SELF_CONTACTS,
        );
        tag_rig_parts(
            &mut world,
            &handles,
            &link_urdf,
            &folded,
            &found.root,
            &sidecar,
        );
        let (bodies, pin_body) = found.bodies(&handles);
        let joint = |i: usize, what: &str| {
            handles.joints[i]
                .joint
                .ok_or_else(|| urdf_err(urdf_path, format!("{what} is not a multibody joint")))
        };
        let elbow = joint(found.elbow_index, "elbow")?;
        let carriage = joint(found.carriage_index, "carriage")?;
        let yoke = insert_yoke(&mut world, &found, &sidecar, bodies.tendon, pin_body);
        set_collision_groups(&mut world, options.collide);
        let [upper_points, lower_points] = found.attachment_points(&sidecar);
        let (load_host, load) = load_mount(&urdf_robot, &folded, &found, &sidecar);
        let mut rig = Self {
            world,
            sidecar,
            bodies,
            elbow,
            carriage,
            yoke,
            elbow_dynamics,
            carriage_dynamics,
            upper_points,
            lower_points,
            load_mass: 0.0,
            load,
            clamp: None,
            dt: options.dt,
            analytic: None,
            impulse_elbow: None,
            geometry: Vec::new(),
            attachments: Default::default(),
        };
        rig.set_joint_dynamics(&options);
        let hosts = handles.links.iter().map(|l| l.body).zip(&link_urdf);
        rig.add_folded_masses(hosts, &urdf_robot, &folded, &load_host);
        rig.finish_assembly(&options, &urdf_robot)?;
        Ok(rig)
    }

    /// The joint dynamics of the URDF, or of `options` where they say, applied.
    fn set_joint_dynamics(&mut self, options: &RigOptions) {
        if let Some((d, f)) = options.elbow_damping_friction {
            self.elbow_dynamics.damping = d;
            self.elbow_dynamics.friction = f;
        }
        if let Some((d, f)) = options.carriage_damping_friction {
            self.carriage_dynamics.damping = d;
            self.carriage_dynamics.friction = f;
        }
        self.apply_joint_dynamics();
    }

    /// Every host body except the load's carries its folded links' masses (the load's
    /// host gets them with the load in `set_load_mass`). `hosts`: each loader link's body
    /// and its folded-tree link index.
    fn add_folded_masses<'a>(
        &mut self,
        hosts: impl Iterator<Item = (RigidBodyHandle, &'a usize)>,
        urdf_robot: &urdf_rs::Robot,
        folded: &Folded,
        load_host: &str,
    ) {
        for (body, &urdf_index) in hosts {
            let name = &folded.robot.links[urdf_index].name;
            if *name == load_host {
                continue;
            }
            let extra = host_mass_properties(urdf_robot, folded, name, &[]);
            if extra.mass() > 0.0 {
                let own = own_mass_properties(urdf_robot, name);
                self.world.bodies[body].set_additional_mass_properties(own + extra, false);
            }
        }
    }

    /// The masses computed, the load and the initial pose set, the yoke and elbow modelled
    /// as `options` say, the geometry taken out and the attachments cached.
    fn finish_assembly(&mut self, options: &RigOptions, urdf_robot: &urdf_rs::Robot) -> Result<()> {
        // rapier computes mass properties lazily at the first step; do it now so that the
        // rig's masses can be read before stepping
        for (_, body) in self.world.bodies.iter_mut() {
            body.recompute_mass_properties_from_colliders(&self.world.colliders);
        }
        let urdf_load = urdf_robot
            .links
            .iter()
            .find(|l| l.name == self.sidecar.arm.load_link)
            .map(|l| l.inertial.mass.value)
            .unwrap_or(0.0);
        self.set_load_mass(options.load_mass.unwrap_or(urdf_load))?;
        let theta = options
            .initial_angle
            .unwrap_or(self.sidecar.arm.initial_angle_deg.to_radians());
        self.set_arm_state(theta, 0.0)?;
        if options.yoke == super::yoke_model::YokeModel::Analytic {
            self.make_yoke_analytic()?;
            self.set_arm_state(theta, 0.0)?;
        }
        if options.elbow == super::elbow_model::ElbowJoint::Impulse {
            self.make_elbow_impulse()?;
        }
        // colliders that can never touch leave the world, their shapes stay (geometry.rs)
        self.take_geometry(options.collide);
        self.cache_attachments();
        Ok(())
    }

    fn apply_joint_dynamics(&mut self) {
        for (handle, dynamics) in [
            (self.elbow, self.elbow_dynamics),
            (self.carriage, self.carriage_dynamics),
        ] {
            if let Some((mb, link)) = self.world.multibody_joints.get_mut(handle) {
                let dof = mb.link(link).map(|l| l.assembly_id()).unwrap_or(0);
                mb.damping_mut()[dof] = dynamics.damping as Real;
                mb.frictions_mut()[dof] = dynamics.friction as Real;
            }
        }
    }
}
