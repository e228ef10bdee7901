//! The thesis's robot-arm rig (sec 2.5, 3.2) as a rapier3d world loaded from `urdf/arm.urdf`
//! and its sidecar `urdf/muscles.toml`.
//!
//! The URDF tree (frame -> upper cap, frame -> carriage -> lower cap -> tendon,
//! frame -> elbow -> arm -> load, counterweight) becomes one rapier multibody with a fixed
//! root: reduced coordinates hold the elbow pivot and the carriage guide exactly. The
//! Scotch yoke that closes the loop arm -> pin -> slot -> tendon is a one-axis impulse
//! joint between two links of that multibody (rapier 0.36 builds one relative Jacobian for
//! such loop closures). What the loader drops is added here: joint damping and dry
//! friction (`<dynamics>`, as the multibody's per-DoF damping and friction), the effort
//! limit (the largest torque of the arm clamp), the velocity limit (reported), and a
//! non-zero initial pose.

use crate::error::{Result, TestbedError, finite, non_negative, positive};
use crate::sidecar::MuscleSidecar;
use rapier3d::glamx::DVec3;
use rapier3d::prelude::*;
use rapier3d_urdf::{UrdfLoaderOptions, UrdfMultibodyOptions, UrdfRobot, urdf_rs};
use std::path::{Path, PathBuf};

/// The rig's URDF, compiled in.
pub const THESIS_URDF: &str = include_str!("../../urdf/arm.urdf");
/// The rig's muscle sidecar, compiled in.
pub const THESIS_SIDECAR: &str = include_str!("../../urdf/muscles.toml");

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

/// How to build the rig.
#[derive(Clone, Debug, PartialEq)]
pub struct RigOptions {
    /// Physics step, s (default 1 ms, the thesis's controller rate).
    pub dt: f64,
    /// Gravitational acceleration, m/s^2, pointing along -z.
    pub gravity: f64,
    /// Load on the arm at L, kg (default: the URDF's 4.54 kg).
    pub load_mass: Option<f64>,
    /// Initial elbow angle, rad (default: the sidecar's `initial_angle_deg`).
    pub initial_angle: Option<f64>,
    /// Replaces the elbow's URDF damping and friction (e.g. zero for energy checks).
    pub elbow_damping_friction: Option<(f64, f64)>,
    /// Replaces the carriage's URDF damping and friction.
    pub carriage_damping_friction: Option<(f64, f64)>,
    /// Solver iterations per step (rapier's default is 4).
    pub solver_iterations: usize,
    /// Keep the rig's colliders in the contact pipeline (default false: they are geometry
    /// only; the links never touch).
    pub collide: bool,
}

impl Default for RigOptions {
    fn default() -> Self {
        Self {
            dt: 1e-3,
            gravity: 9.81,
            load_mass: None,
            initial_angle: None,
            elbow_damping_friction: None,
            carriage_damping_friction: None,
            solver_iterations: 4,
            collide: false,
        }
    }
}

impl RigOptions {
    /// Options without any joint damping or friction (for energy and pendulum checks).
    pub fn frictionless() -> Self {
        Self {
            elbow_damping_friction: Some((0.0, 0.0)),
            carriage_damping_friction: Some((0.0, 0.0)),
            ..Self::default()
        }
    }

    fn validate(&self) -> Result<()> {
        if !(self.dt.is_finite() && self.dt >= 1e-5 && self.dt <= 0.01) {
            return Err(TestbedError::invalid(
                "dt",
                self.dt,
                "must lie in [1e-5, 0.01] s",
            ));
        }
        positive("gravity", self.gravity)?;
        if let Some(m) = self.load_mass {
            non_negative("load_mass", m)?;
        }
        if let Some(a) = self.initial_angle {
            finite("initial_angle", a)?;
        }
        for (name, v) in [
            ("elbow", self.elbow_damping_friction),
            ("carriage", self.carriage_damping_friction),
        ] {
            if let Some((d, f)) = v {
                non_negative(&format!("{name} damping"), d)?;
                non_negative(&format!("{name} friction"), f)?;
            }
        }
        if self.solver_iterations == 0 {
            return Err(TestbedError::invalid(
                "solver_iterations",
                0,
                "must be >= 1",
            ));
        }
        Ok(())
    }
}

/// Handles of the rig's bodies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigBodies {
    /// The fixed frame (multibody root).
    pub frame: RigidBodyHandle,
    /// Upper manifold end cap (fixed to the frame).
    pub upper_cap: RigidBodyHandle,
    /// Lower manifold end cap (on the carriage).
    pub lower_cap: RigidBodyHandle,
    /// Tendon and yoke (fixed to the lower cap).
    pub tendon: RigidBodyHandle,
    /// The arm.
    pub arm: RigidBodyHandle,
    /// The load at L.
    pub load: RigidBodyHandle,
}

/// Chord of one fiber between its attachment points.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Chord {
    /// Upper attachment point, world, m.
    pub upper: DVec3,
    /// Lower attachment point, world, m.
    pub lower: DVec3,
    /// Chord length, m.
    pub length: f64,
    /// Rate of the chord length, m/s (negative while the bundle contracts).
    pub rate: f64,
}

/// The rig in a rapier world.
pub struct Rig {
    /// The rapier world (bodies, colliders, joints, pipeline).
    pub world: PhysicsWorld,
    sidecar: MuscleSidecar,
    bodies: RigBodies,
    elbow: MultibodyJointHandle,
    carriage: MultibodyJointHandle,
    yoke: ImpulseJointHandle,
    elbow_dynamics: JointDynamics,
    carriage_dynamics: JointDynamics,
    upper_points: Vec<Vector>,
    lower_points: Vec<Vector>,
    load_mass: f64,
    clamp: Option<f64>,
    dt: f64,
}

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

fn urdf_err(path: &Path, message: impl Into<String>) -> TestbedError {
    TestbedError::Urdf {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

fn v3(a: [f64; 3]) -> Vector {
    Vector::new(a[0] as Real, a[1] as Real, a[2] as Real)
}

fn d3(v: Vector) -> DVec3 {
    DVec3::new(v.x as f64, v.y as f64, v.z as f64)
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
        let loader = UrdfLoaderOptions {
            make_roots_fixed: true,
            rigid_body_blueprint: RigidBodyBuilder::dynamic().can_sleep(false),
            ..UrdfLoaderOptions::default()
        };
        let mesh_dir: PathBuf = urdf_path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default();
        let (robot, urdf_robot) = UrdfRobot::from_str(urdf, loader, &mesh_dir).map_err(|e| {
            let at = xml_error_position(urdf)
                .map(|(line, column)| format!(" (XML error at line {line}, column {column})"))
                .unwrap_or_default();
            urdf_err(urdf_path, format!("{e:#}{at}"))
        })?;
        let elbow_dynamics = joint_dynamics(&urdf_robot, &sidecar.arm.joint, urdf_path)?;
        let carriage_dynamics = joint_dynamics(&urdf_robot, &sidecar.carriage.joint, urdf_path)?;

        // Map URDF link / joint names to indices into the loader's output.
        let link_pos = |name: &str| -> Result<usize> {
            let urdf_index = urdf_robot
                .links
                .iter()
                .position(|l| l.name == name)
                .ok_or_else(|| urdf_err(urdf_path, format!("no link named `{name}`")))?;
            robot
                .links
                .iter()
                .position(|l| l.urdf_link_index == urdf_index)
                .ok_or_else(|| {
                    urdf_err(
                        urdf_path,
                        format!("link `{name}` has no body (empty links are dropped)"),
                    )
                })
        };
        let joint_pos = |name: &str| -> Result<usize> {
            let urdf_index = urdf_robot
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
        let idx = [
            link_pos(&root)?,
            link_pos(&sidecar.bundle.upper_link)?,
            link_pos(&sidecar.bundle.lower_link)?,
            link_pos(&sidecar.yoke.link)?,
            link_pos(&sidecar.arm.link)?,
            link_pos(&sidecar.arm.load_link)?,
            link_pos(&sidecar.yoke.pin_link)?,
        ];
        let elbow_index = joint_pos(&sidecar.arm.joint)?;
        let carriage_index = joint_pos(&sidecar.carriage.joint)?;

        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -(options.gravity as Real));
        world.integration_parameters.dt = options.dt as Real;
        world.integration_parameters.num_solver_iterations = options.solver_iterations;
        let handles = robot.insert_using_multibody_joints(
            &mut world.bodies,
            &mut world.colliders,
            &mut world.multibody_joints,
            UrdfMultibodyOptions::DISABLE_SELF_CONTACTS,
        );
        let h = |i: usize| handles.links[i].body;
        let bodies = RigBodies {
            frame: h(idx[0]),
            upper_cap: h(idx[1]),
            lower_cap: h(idx[2]),
            tendon: h(idx[3]),
            arm: h(idx[4]),
            load: h(idx[5]),
        };
        let pin_body = h(idx[6]);
        let elbow = handles.joints[elbow_index]
            .joint
            .ok_or_else(|| urdf_err(urdf_path, "elbow is not a multibody joint"))?;
        let carriage = handles.joints[carriage_index]
            .joint
            .ok_or_else(|| urdf_err(urdf_path, "carriage is not a multibody joint"))?;

        // The Scotch yoke: lock the pin's position along the slot link's `locked_axis`.
        let axis = v3(sidecar.yoke.locked_axis);
        let frame1 = Pose::from_parts(
            v3(sidecar.yoke.slot_center),
            GenericJoint::complete_ang_frame(axis),
        );
        let yoke_joint = GenericJointBuilder::new(JointAxesMask::LIN_X)
            .local_frame1(frame1)
            .local_frame2(Pose::from_parts(
                v3(sidecar.yoke.pin),
                GenericJoint::complete_ang_frame(axis),
            ))
            .contacts_enabled(false)
            .build();
        let yoke = world
            .impulse_joints
            .insert(bodies.tendon, pin_body, yoke_joint, true);

        // The rig's colliders are geometry (buckling obstacles, rendering), not contact
        // bodies: the links never touch in the thesis rig. Disabled, they stay out of the
        // broad and narrow phases.
        if !options.collide {
            for (_, c) in world.colliders.iter_mut() {
                c.set_enabled(false);
            }
        }
        let upper_points = sidecar.fibers.iter().map(|f| v3(f.upper)).collect();
        let lower_points = sidecar.fibers.iter().map(|f| v3(f.lower)).collect();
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
            clamp: None,
            dt: options.dt,
        };
        if let Some((d, f)) = options.elbow_damping_friction {
            rig.elbow_dynamics.damping = d;
            rig.elbow_dynamics.friction = f;
        }
        if let Some((d, f)) = options.carriage_damping_friction {
            rig.carriage_dynamics.damping = d;
            rig.carriage_dynamics.friction = f;
        }
        rig.apply_joint_dynamics();
        // rapier computes mass properties lazily at the first step; do it now so that the
        // rig's masses can be read before stepping
        for (_, body) in rig.world.bodies.iter_mut() {
            body.recompute_mass_properties_from_colliders(&rig.world.colliders);
        }
        let urdf_load = urdf_robot
            .links
            .iter()
            .find(|l| l.name == rig.sidecar.arm.load_link)
            .map(|l| l.inertial.mass.value)
            .unwrap_or(0.0);
        rig.set_load_mass(options.load_mass.unwrap_or(urdf_load))?;
        let theta = options
            .initial_angle
            .unwrap_or(rig.sidecar.arm.initial_angle_deg.to_radians());
        rig.set_arm_state(theta, 0.0)?;
        Ok(rig)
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

    /// Body handles.
    pub fn bodies(&self) -> RigBodies {
        self.bodies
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

    /// Replaces the load at L by `mass` kg of steel plates (sidecar plate radius and density).
    pub fn set_load_mass(&mut self, mass: f64) -> Result<()> {
        non_negative("load_mass", mass)?;
        let props = load_mass_properties(
            mass,
            self.sidecar.arm.load_plate_radius,
            self.sidecar.arm.load_density,
        );
        let body = &mut self.world.bodies[self.bodies.load];
        body.set_additional_mass_properties(props, true);
        body.recompute_mass_properties_from_colliders(&self.world.colliders);
        self.load_mass = mass;
        Ok(())
    }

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
        self.coordinate(self.elbow, 3)
    }

    /// Elbow rate, rad/s.
    pub fn arm_rate(&self) -> f64 {
        self.rate(self.elbow)
    }

    /// Carriage coordinate q (lower cap height above its height with the arm horizontal), m.
    pub fn carriage_position(&self) -> f64 {
        self.coordinate(self.carriage, 0)
    }

    /// Carriage rate, m/s.
    pub fn carriage_rate(&self) -> f64 {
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
        let (_, elbow_dof) = self.dof(self.elbow);
        let (_, carriage_dof) = self.dof(self.carriage);
        let d_theta = theta - self.arm_angle();
        let d_q = carriage.unwrap_or(r * theta.sin()) - self.carriage_position();
        let (mb, _) = self
            .world
            .multibody_joints
            .get_mut(self.elbow)
            .expect("rig joint handle is valid");
        let mut disp = vec![0.0; mb.ndofs()];
        disp[elbow_dof] = d_theta as Real;
        disp[carriage_dof] = d_q as Real;
        mb.apply_displacements(&disp);
        {
            let mut v = mb.generalized_velocity_mut();
            v.fill(0.0);
            v[elbow_dof] = rate as Real;
            v[carriage_dof] = (r * theta.cos() * rate) as Real;
        }
        mb.forward_kinematics(&self.world.bodies, false);
        mb.update_rigid_bodies(&mut self.world.bodies, false);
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
        let (mb, link) = self
            .world
            .multibody_joints
            .get_mut(self.elbow)
            .expect("rig joint handle is valid");
        let joint = &mut mb.link_mut(link).expect("rig link exists").joint.data;
        match target {
            Some(t) => {
                finite("clamp target", t)?;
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
        Ok(())
    }

    /// Chord of each fiber (attachment points on the two end caps) with its rate.
    pub fn chords(&self, out: &mut Vec<Chord>) {
        out.clear();
        let upper = &self.world.bodies[self.bodies.upper_cap];
        let lower = &self.world.bodies[self.bodies.lower_cap];
        for (pu, pl) in self.upper_points.iter().zip(&self.lower_points) {
            let a = upper.position().transform_point(*pu);
            let b = lower.position().transform_point(*pl);
            let (va, vb) = (
                d3(upper.velocity_at_point(a)),
                d3(lower.velocity_at_point(b)),
            );
            let (a, b) = (d3(a), d3(b));
            let d = a - b;
            let length = d.length();
            let rate = if length > 0.0 {
                d.dot(va - vb) / length
            } else {
                0.0
            };
            out.push(Chord {
                upper: a,
                lower: b,
                length,
                rate,
            });
        }
    }

    /// Clears every body's user forces and torques (rapier keeps both between steps).
    pub fn reset_forces(&mut self) {
        for (_, body) in self.world.bodies.iter_mut() {
            body.reset_forces(false);
            body.reset_torques(false);
        }
    }

    /// Applies tension `tensions[i]` (N) of fiber `i` at both of its attachment points
    /// along the chord: the lower cap is pulled up towards the upper cap and the upper cap
    /// down. A negative value pushes the caps apart (the post-buckling resistive force of
    /// a slack fiber, if the driver models one). `chords` must come from [`Rig::chords`] of this step.
    pub fn apply_tensions(&mut self, chords: &[Chord], tensions: &[f64]) -> Result<()> {
        if chords.len() != self.fiber_count() || tensions.len() != self.fiber_count() {
            return Err(TestbedError::invalid(
                "tensions",
                tensions.len(),
                format!("need {} fibers", self.fiber_count()),
            ));
        }
        for (i, (c, &t)) in chords.iter().zip(tensions).enumerate() {
            if !t.is_finite() {
                return Err(TestbedError::invalid(
                    format!("fiber[{i}] tension"),
                    t,
                    "must be finite",
                ));
            }
            if c.length <= 0.0 || t == 0.0 {
                continue;
            }
            let dir = (c.upper - c.lower) / c.length;
            let f = dir * t;
            let fv = Vector::new(f.x as Real, f.y as Real, f.z as Real);
            let (pl, pu) = (
                Vector::new(c.lower.x as Real, c.lower.y as Real, c.lower.z as Real),
                Vector::new(c.upper.x as Real, c.upper.y as Real, c.upper.z as Real),
            );
            self.world.bodies[self.bodies.lower_cap].add_force_at_point(fv, pl, false);
            self.world.bodies[self.bodies.upper_cap].add_force_at_point(-fv, pu, false);
        }
        Ok(())
    }

    /// Advances the world by one step.
    pub fn step(&mut self) {
        self.world.step();
    }

    /// Kinetic energy of every body, J.
    pub fn kinetic_energy(&self) -> f64 {
        self.world
            .bodies
            .iter()
            .filter(|(_, b)| b.is_dynamic())
            .map(|(_, b)| b.kinetic_energy() as f64)
            .sum()
    }

    /// Gravitational potential energy of every dynamic body (zero at z = 0), J.
    pub fn potential_energy(&self) -> f64 {
        let g = self.gravity();
        self.world
            .bodies
            .iter()
            .filter(|(_, b)| b.is_dynamic())
            .map(|(_, b)| b.mass() as f64 * g * b.center_of_mass().z as f64)
            .sum()
    }

    /// The yoke joint handle (the loop closure).
    pub fn yoke_joint(&self) -> ImpulseJointHandle {
        self.yoke
    }

    /// Target of the arm clamp, rad, if clamped.
    pub fn clamp_target(&self) -> Option<f64> {
        self.clamp
    }
}
