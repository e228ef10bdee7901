//! The bridge to the renderer: a [`hydromuscle_render::Scene`] built from the live testbed
//! state each frame.
//!
//! - **Bodies**: every collider of the rig (frame, upper and lower end caps, tendon and
//!   yoke, arm, load, counterweight), with the shape and dimensions the URDF gives it, at
//!   the pose of its rapier body (rapier cylinders run along local y; the renderer's along
//!   z, so they are turned). The floor sits under the frame's base plate.
//! - **Fibers**: a taut fiber is straight between its attachment points, of the cylinder
//!   model's radius r = r0 sqrt(1 - (l / l0)^2 cos^2 alpha0) / sin alpha0 (Eq 1.8-1.10,
//!   constant braid length) at the driver's own length l, blending to r0 at the fittings;
//!   a fiber the driver reports slack follows the testbed's buckled polyline
//!   ([`crate::rig::buckling`]). Each is coloured by the gauge pressure of its motor unit
//!   (fiber i is in unit i / fibers_per_unit).
//! - **Overlay**: time, reference and measured angle (deg), recruitment level, unit
//!   pressures (bar), supply power P_S Q_S (W) and the efficiency so far (Eq 2.16:
//!   positive mechanical work over supplied fluid energy since t = 0).

use crate::driver::FiberOutput;
use crate::error::{Result, TestbedError};
use crate::rig::buckling::{BucklingParams, BundleShaper, braid_radius};
use crate::rig::{Chord, Rig, RigPart};
use hydromuscle_render::demo::colours;
use hydromuscle_render::{
    Body, Camera, Fiber, FiberColour, FiberRadius, Floor, Overlay, Pose, PressureScale, Scene,
    Shape, Srgb,
};
use rapier3d::glamx::{Quat, Vec3};
use rapier3d::parry::shape::TypedShape;
use rapier3d::prelude::*;

/// Camera presets for the testbed rig (placed from the rig's own geometry).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CameraPreset {
    /// The default: the side view of the whole rig in the left [`SIDE_FRACTION`] of the
    /// frame, with a close-up of the bundle (the [`CameraPreset::Bundle`] view) inset on
    /// the right above the overlay, so the fibers read clearly at any size
    /// ([`crate::view::recorder`] composes it).
    Side,
    /// Side view of the whole rig along +y filling the frame, the arm swinging in the
    /// image plane (Fig 2.11), the overlay top left; no inset.
    Wide,
    /// Close-up on the six-fiber bundle between its end caps, from above and to the side
    /// (Fig 2.6), so slack fibers bowing out are visible.
    Bundle,
    /// Orbit about the rig, one turn every [`ORBIT_PERIOD_S`] of simulated time.
    Orbit,
}

/// Simulated time of one turn of the orbit camera, s.
pub const ORBIT_PERIOD_S: f64 = 12.0;

/// Share of the frame's width the whole rig takes in the [`CameraPreset::Side`] layout
/// (the rest is the bundle inset and the overlay).
pub const SIDE_FRACTION: f32 = 0.6;

impl std::str::FromStr for CameraPreset {
    type Err = TestbedError;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "side" => Ok(Self::Side),
            "wide" => Ok(Self::Wide),
            "bundle" => Ok(Self::Bundle),
            "orbit" => Ok(Self::Orbit),
            other => Err(TestbedError::invalid(
                "camera",
                other,
                "must be side, wide, bundle or orbit",
            )),
        }
    }
}

/// Colour of a taut fiber when the driver reports no pressures (constant tensions).
pub const NO_PRESSURE_TAUT: Srgb = [0.93, 0.56, 0.20];
/// Colour of a slack fiber when the driver reports no pressures.
pub const NO_PRESSURE_SLACK: Srgb = [0.55, 0.58, 0.64];

/// What the overlay shows besides the rig's own state; `None` prints `-`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FrameInfo {
    /// Title line (the scenario's name).
    pub title: String,
    /// Simulated time, s.
    pub time: f64,
    /// Reference angle, rad.
    pub reference: Option<f64>,
    /// Recruitment level (number of recruited motor units).
    pub recruitment_level: Option<f64>,
    /// Gauge pressure of each motor unit, Pa (empty: the driver reports none).
    pub unit_pressures: Vec<f64>,
    /// Supply power P_S Q_S, W.
    pub supply_power: Option<f64>,
    /// Positive mechanical work over supplied fluid energy so far (Eq 2.16), 0..1.
    pub efficiency: Option<f64>,
}

#[derive(Clone, Debug)]
struct BodyPart {
    name: &'static str,
    body: RigidBodyHandle,
    /// Collider pose relative to its body, with the y-to-z turn of cylinders applied.
    local: rapier3d::math::Pose,
    shape: Shape,
    colour: Srgb,
}

/// Builds render scenes of a rig; made once per run (it reads the collider shapes once).
#[derive(Clone, Debug)]
pub struct SceneBuilder {
    parts: Vec<BodyPart>,
    shaper: BundleShaper,
    rest_length: f64,
    rest_radius: f64,
    alpha0: f64,
    fibers_per_unit: usize,
    supply_pa: f64,
    floor_height: f32,
    /// Centre and half size of the rig's bounding box (cameras aim at it).
    centre: Vec3,
    half_size: Vec3,
    bundle_centre: Vec3,
}

fn rapier_shape(shape: TypedShape<'_>) -> Option<(Shape, Quat)> {
    // rapier's cylinders and capsules run along local y, the renderer's along z
    let y_to_z = Quat::from_rotation_x(-std::f32::consts::FRAC_PI_2);
    match shape {
        TypedShape::Cuboid(c) => Some((
            Shape::Box {
                half_extents: c.half_extents.to_array(),
            },
            Quat::IDENTITY,
        )),
        TypedShape::Cylinder(c) => Some((
            Shape::Cylinder {
                radius: c.radius,
                half_height: c.half_height,
            },
            y_to_z,
        )),
        TypedShape::Ball(b) => Some((Shape::Sphere { radius: b.radius }, Quat::IDENTITY)),
        TypedShape::Capsule(c) => {
            let d = c.segment.b - c.segment.a;
            let turn = Quat::from_rotation_arc(Vec3::Z, d.normalize_or(Vec3::Z));
            Some((
                Shape::Capsule {
                    radius: c.radius,
                    half_height: 0.5 * d.length(),
                },
                turn,
            ))
        }
        _ => None,
    }
}

fn render_pose(p: &rapier3d::math::Pose) -> Pose {
    Pose {
        translation: p.translation.to_array(),
        rotation: p.rotation.normalize().to_array(),
    }
}

fn f32p(v: rapier3d::glamx::DVec3) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

impl SceneBuilder {
    /// A builder for `rig`; `supply_pa` is the top of the pressure colour map (the supply
    /// pressure P_S, Pa).
    pub fn new(rig: &Rig, supply_pa: f64) -> Result<Self> {
        crate::error::positive("supply pressure", supply_pa)?;
        let mut parts = Vec::new();
        let (mut lo, mut hi) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
        let mut floor = f32::MAX;
        for g in rig.geometry() {
            let parent = g.body;
            let Some((shape, turn)) = rapier_shape(g.shape.as_typed_shape()) else {
                continue;
            };
            let part = g.part;
            let (name, colour) = match part {
                RigPart::Frame => ("frame", colours::FRAME),
                RigPart::UpperCap => ("upper end cap (manifold)", colours::CAP),
                RigPart::LowerCap => ("lower end cap", colours::CAP),
                RigPart::Tendon => ("tendon and yoke", colours::TENDON),
                RigPart::Arm => ("arm", colours::ARM),
                RigPart::Load => ("load", colours::LOAD),
                RigPart::Other => ("counterweight", colours::COUNTERWEIGHT),
            };
            let rel = g.local;
            let local = rel * rapier3d::math::Pose::from_parts(Vec3::ZERO, turn);
            let world = *rig.world.bodies[parent].position() * rel;
            let aabb = g.shape.compute_aabb(&world);
            lo = lo.min(aabb.mins);
            hi = hi.max(aabb.maxs);
            if part == RigPart::Frame {
                floor = floor.min(aabb.mins.z);
            }
            parts.push(BodyPart {
                name,
                body: parent,
                local,
                shape,
                colour,
            });
        }
        if parts.is_empty() {
            return Err(TestbedError::invalid(
                "rig colliders",
                0,
                "the rig has no drawable collider (box, cylinder, sphere, capsule)",
            ));
        }
        // the arm swings: at 0 deg the load reaches furthest from the elbow (the world
        // origin), further than at the pose the rig was built in
        let arm = &rig.sidecar().arm;
        let reach = (arm.load_distance + arm.load_plate_radius) as f32 + 0.01;
        hi.x = hi.x.max(reach);
        let mut chords = Vec::new();
        rig.chords(&mut chords);
        let n = chords.len().max(1) as f32;
        let bundle_centre = chords.iter().fold(Vec3::ZERO, |s, c| {
            s + Vec3::from_array(f32p(c.upper + c.lower))
        }) / (2.0 * n);
        let bundle = &rig.sidecar().bundle;
        Ok(Self {
            parts,
            shaper: BundleShaper::new(rig, BucklingParams::default())?,
            rest_length: bundle.active_length,
            rest_radius: bundle.rest_radius,
            alpha0: bundle.rest_braid_angle_deg.to_radians(),
            fibers_per_unit: bundle.fibers_per_unit.max(1),
            supply_pa,
            floor_height: if floor.is_finite() { floor } else { lo.z },
            centre: (lo + hi) * 0.5,
            half_size: (hi - lo) * 0.5,
            bundle_centre,
        })
    }

    /// Motor unit of fiber `i` (sidecar: fiber i is in unit i / fibers_per_unit).
    pub fn unit_of_fiber(&self, i: usize) -> usize {
        i / self.fibers_per_unit
    }

    /// The camera for `preset` at simulated time `time` (s), for an image of `aspect`
    /// (width / height).
    pub fn camera(&self, preset: CameraPreset, time: f64, aspect: f32) -> Camera {
        let fov_y = 36f32.to_radians();
        // distance that fits the rig's height (and width at this aspect) with a margin
        let fit = |half_w: f32, half_h: f32| {
            let t = (0.5 * fov_y).tan();
            1.12 * (half_h / t).max(half_w / (t * aspect.max(0.1)))
        };
        let c = self.centre;
        match preset {
            CameraPreset::Side | CameraPreset::Wide => {
                // the rig fits the left `frac` of the frame: fit it at that aspect, then
                // look right of its centre so that it lands at frac / 2 of the width
                let frac = if preset == CameraPreset::Side {
                    SIDE_FRACTION
                } else {
                    1.0
                };
                let t = (0.5 * fov_y).tan();
                let fit_w = |half_w: f32, half_h: f32| {
                    1.06 * (half_h / t).max(half_w / (t * (frac * aspect).max(0.1)))
                };
                let d = fit_w(self.half_size.x, self.half_size.z) + self.half_size.y;
                let visible_w = 2.0 * d * t * aspect;
                let shift = (0.5 - 0.5 * frac) * visible_w;
                Camera {
                    eye: [c.x + shift, c.y - d, c.z + 0.08 * d],
                    target: [c.x + shift, c.y, c.z],
                    up: [0.0, 0.0, 1.0],
                    fov_y,
                    near: 0.05,
                    far: 10.0,
                }
            }
            CameraPreset::Bundle => {
                let b = self.bundle_centre;
                // the six fibers between the caps, with room for bowed ones
                let d = fit(0.06, 0.5 * self.rest_length as f32 + 0.03) + 0.02;
                let dir = Vec3::new(0.45, -1.0, 0.2).normalize();
                Camera {
                    eye: (b + dir * d).to_array(),
                    target: b.to_array(),
                    up: [0.0, 0.0, 1.0],
                    fov_y,
                    near: 0.02,
                    far: 10.0,
                }
            }
            CameraPreset::Orbit => {
                let r = self.half_size.x.max(self.half_size.y);
                let d = fit(r, self.half_size.z) + r;
                let a = -std::f32::consts::FRAC_PI_2
                    + (std::f64::consts::TAU * time / ORBIT_PERIOD_S) as f32;
                Camera {
                    eye: [c.x + d * a.cos(), c.y + d * a.sin(), c.z + 0.35 * d],
                    target: c.to_array(),
                    up: [0.0, 0.0, 1.0],
                    fov_y,
                    near: 0.05,
                    far: 10.0,
                }
            }
        }
    }

    /// Radius of a taut fiber of own length `own_length` (m): the cylinder model with
    /// constant braid length (Eq 1.8-1.10), from the sidecar's r0 and alpha0.
    pub fn taut_radius(&self, own_length: f64) -> f64 {
        braid_radius(own_length, self.rest_length, self.rest_radius, self.alpha0)
    }

    /// The scene of the rig now: `chords` and `outputs` are the testbed's of the last step
    /// (same fiber order), `info` fills the overlay and the unit pressures colour the
    /// fibers.
    pub fn scene(
        &self,
        rig: &Rig,
        chords: &[Chord],
        outputs: &[FiberOutput],
        info: &FrameInfo,
    ) -> Result<Scene> {
        let bodies = self
            .parts
            .iter()
            .map(|p| Body {
                name: p.name.to_string(),
                shape: p.shape,
                pose: render_pose(&(*rig.world.bodies[p.body].position() * p.local)),
                colour: p.colour,
            })
            .collect();
        let shapes = self.shaper.shapes(rig, chords, outputs)?;
        let fibers = shapes
            .iter()
            .zip(chords.iter().zip(outputs))
            .enumerate()
            .map(|(i, (s, (c, o)))| {
                let colour = match info.unit_pressures.get(self.unit_of_fiber(i)) {
                    Some(&p) => FiberColour::Pressure(p as f32),
                    // a driver without pressures (constant tensions): no pressure colour
                    // at all, so that nothing reads as a pressure it does not have
                    None if o.slack => FiberColour::Fixed(NO_PRESSURE_SLACK),
                    None => FiberColour::Fixed(NO_PRESSURE_TAUT),
                };
                if s.slack {
                    Fiber {
                        polyline: s.points.iter().map(|&p| f32p(p)).collect(),
                        radius: FiberRadius::Uniform(s.radius as f32),
                        colour,
                    }
                } else {
                    Fiber::taut(
                        f32p(c.upper),
                        f32p(c.lower),
                        self.taut_radius(o.own_length.min(self.rest_length)) as f32,
                        self.rest_radius as f32,
                        colour,
                    )
                }
            })
            .collect();
        let scene = Scene {
            bodies,
            fibers,
            pressure_scale: PressureScale {
                max_pa: self.supply_pa as f32,
            },
            floor: Some(Floor {
                height: self.floor_height,
                half_size: 0.9,
                colour: colours::FLOOR,
            }),
            background: colours::BACKGROUND,
            overlay: self.overlay(rig, outputs, info),
        };
        Ok(scene)
    }

    fn overlay(&self, rig: &Rig, outputs: &[FiberOutput], info: &FrameInfo) -> Overlay {
        let dash = || "-".to_string();
        // -0.00 reads as a sign that is not there: round first, then drop the sign of 0
        let fixed = |x: f64, digits: usize| {
            let s = format!("{x:.digits$}");
            if s.trim_start_matches('-')
                .chars()
                .all(|c| c == '0' || c == '.')
            {
                s.trim_start_matches('-').to_string()
            } else {
                s
            }
        };
        let theta = rig.arm_angle().to_degrees();
        let no_pressures = info.unit_pressures.is_empty();
        let pressures = if no_pressures {
            "none (constant tensions)".to_string()
        } else {
            let v: Vec<String> = info
                .unit_pressures
                .iter()
                .map(|p| fixed(p / 1e5, 2))
                .collect();
            format!("{} bar", v.join(" / "))
        };
        let units = rig.sidecar().fiber_count().div_ceil(self.fibers_per_unit);
        let tensions: Vec<String> = (0..units)
            .map(|u| {
                let t: f64 = outputs
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| self.unit_of_fiber(*i) == u)
                    .map(|(_, o)| o.tension)
                    .sum();
                fixed(t, 0)
            })
            .collect();
        Overlay {
            lines: vec![info.title.clone(), format!("t = {:7.3} s", info.time)],
            rows: vec![
                ("measured angle".into(), format!("{theta:+6.1} deg")),
                (
                    "reference angle".into(),
                    info.reference
                        .map(|r| format!("{:+6.1} deg", r.to_degrees()))
                        .unwrap_or_else(dash),
                ),
                (
                    "recruitment level".into(),
                    info.recruitment_level
                        .map(|l| format!("{l:.0} of {units}"))
                        .unwrap_or_else(dash),
                ),
                ("unit pressures".into(), pressures),
                (
                    "unit tensions".into(),
                    format!("{} N", tensions.join(" / ")),
                ),
                (
                    "supply power".into(),
                    info.supply_power
                        .map(|p| format!("{p:7.1} W"))
                        .unwrap_or_else(dash),
                ),
                (
                    "efficiency so far".into(),
                    info.efficiency
                        .map(|e| format!("{:5.1} %", 100.0 * e))
                        .unwrap_or_else(dash),
                ),
            ],
            legend: (!no_pressures)
                .then(|| format!("unit pressure (0 .. {:.2} bar)", self.supply_pa / 1e5)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::driver::{ConstantTension, MuscleDriver};
    use crate::rig::RigOptions;
    use crate::testbed::Testbed;

    fn held_rig() -> Testbed<ConstantTension> {
        let load = 2.27;
        let rig = Rig::thesis(RigOptions {
            load_mass: Some(load),
            initial_angle: Some(5f64.to_radians()),
            ..RigOptions::default()
        })
        .unwrap();
        let f = crate::rig::reduced_arm::ReducedArm::from_rig(&rig).holding_tension();
        let d = ConstantTension::recruited(f, 6, 2, 1, rig.sidecar().bundle.active_length).unwrap();
        assert_eq!(d.fiber_count(), 6);
        let mut tb = Testbed::new(rig, d).unwrap();
        tb.run(5).unwrap();
        tb
    }

    #[test]
    fn bodies_sit_where_rapier_has_them_with_the_urdf_dimensions() {
        let tb = held_rig();
        let b = SceneBuilder::new(tb.rig(), 827e3).unwrap();
        let scene = b
            .scene(tb.rig(), tb.chords(), tb.outputs(), &FrameInfo::default())
            .unwrap();
        scene.validate().unwrap();
        let load = scene.bodies.iter().find(|b| b.name == "load").unwrap();
        let p = tb.rig().load_pose().translation;
        for k in 0..3 {
            assert!((load.pose.translation[k] - p.to_array()[k]).abs() < 1e-6);
        }
        // URDF: load plates r = 50.8 mm, 71.336 mm thick, axis along y
        let Shape::Cylinder {
            radius,
            half_height,
        } = load.shape
        else {
            panic!("load is a cylinder in the URDF: {:?}", load.shape)
        };
        assert!((radius - 0.0508).abs() < 1e-6 && (half_height - 0.035668).abs() < 1e-6);
        let tip = load.pose.transform_point([0.0, 0.0, 1.0]);
        let axis: Vec<f32> = (0..3).map(|k| tip[k] - load.pose.translation[k]).collect();
        assert!(axis[1].abs() > 0.999, "load axis {axis:?} must run along y");
        for name in ["frame", "upper end cap (manifold)", "lower end cap", "arm"] {
            assert!(
                scene.bodies.iter().any(|b| b.name == name),
                "{name} missing"
            );
        }
    }

    #[test]
    fn taut_fibers_are_straight_and_swollen_slack_ones_follow_the_buckled_shape() {
        let tb = held_rig();
        let b = SceneBuilder::new(tb.rig(), 827e3).unwrap();
        let info = FrameInfo {
            unit_pressures: vec![6e5, 0.0, 0.0],
            ..FrameInfo::default()
        };
        let scene = b.scene(tb.rig(), tb.chords(), tb.outputs(), &info).unwrap();
        assert_eq!(scene.fibers.len(), 6);
        for (i, (f, (c, o))) in scene
            .fibers
            .iter()
            .zip(tb.chords().iter().zip(tb.outputs()))
            .enumerate()
        {
            let (a, z) = (f.polyline[0], *f.polyline.last().unwrap());
            let up = [c.upper.x as f32, c.upper.y as f32, c.upper.z as f32];
            let lo = [c.lower.x as f32, c.lower.y as f32, c.lower.z as f32];
            for k in 0..3 {
                assert!((a[k] - up[k]).abs() < 1e-5 && (z[k] - lo[k]).abs() < 1e-5);
            }
            let expected = if b.unit_of_fiber(i) == 0 { 6e5 } else { 0.0 };
            assert_eq!(f.colour, FiberColour::Pressure(expected));
            let mid = f.polyline[f.polyline.len() / 2];
            let off = ((mid[0] - 0.5 * (up[0] + lo[0])).powi(2)
                + (mid[1] - 0.5 * (up[1] + lo[1])).powi(2))
            .sqrt();
            if o.slack {
                assert!(off > 0.01, "slack fiber {i} bows {off} m");
            } else {
                assert!(off < 1e-6, "taut fiber {i} is straight");
                // +5 deg: 14.6 % strain, r about 1.35 r0 (Eq 1.8-1.10)
                let r = f.radius_at(f.polyline.len() / 2) as f64;
                assert!((r - b.taut_radius(o.own_length)).abs() < 1e-7);
                assert!(r > 1.3 * 0.00635 && r < 1.4 * 0.00635, "{r}");
            }
        }
        assert_eq!(tb.outputs().iter().filter(|o| o.slack).count(), 4);
    }

    /// Symptom: the buckling demo (constant tensions, no pressures)
    /// showed "unit pressures -" in the overlay while its fibers were drawn in the colour
    /// of 8.3 bar, under a pressure colour bar. Cause: a missing unit pressure fell back
    /// to the supply's colour. Fix: without pressures the fibers take fixed taut / slack
    /// colours, the overlay says there are none and shows the unit tensions, and there is
    /// no colour bar.
    #[test]
    fn a_driver_without_pressures_draws_no_pressure_colours() {
        let tb = held_rig();
        let b = SceneBuilder::new(tb.rig(), 827e3).unwrap();
        let scene = b
            .scene(tb.rig(), tb.chords(), tb.outputs(), &FrameInfo::default())
            .unwrap();
        for (f, o) in scene.fibers.iter().zip(tb.outputs()) {
            let want = if o.slack {
                NO_PRESSURE_SLACK
            } else {
                NO_PRESSURE_TAUT
            };
            assert_eq!(f.colour, FiberColour::Fixed(want));
        }
        let row = |name: &str| {
            scene
                .overlay
                .rows
                .iter()
                .find(|r| r.0 == name)
                .unwrap_or_else(|| panic!("no {name} row: {:?}", scene.overlay.rows))
                .1
                .clone()
        };
        assert_eq!(row("unit pressures"), "none (constant tensions)");
        assert!(scene.overlay.legend.is_none(), "no pressure colour bar");
        // the tensions the driver holds: unit 1 pulls, units 2 and 3 are slack
        let tensions = row("unit tensions");
        let t: Vec<f64> = tensions
            .trim_end_matches(" N")
            .split(" / ")
            .map(|x| x.parse().unwrap())
            .collect();
        let unit1: f64 = tb.outputs()[0..2].iter().map(|o| o.tension).sum();
        assert_eq!(t.len(), 3, "{tensions}");
        assert!((t[0] - unit1).abs() <= 0.5 && t[0] > 10.0, "{tensions}");
        // with pressures: every fiber in its unit's pressure colour, and the colour bar
        let info = FrameInfo {
            unit_pressures: vec![8.3e5, 0.0, 0.0],
            ..FrameInfo::default()
        };
        let scene = b.scene(tb.rig(), tb.chords(), tb.outputs(), &info).unwrap();
        assert!(
            scene
                .fibers
                .iter()
                .all(|f| matches!(f.colour, FiberColour::Pressure(_)))
        );
        assert!(scene.overlay.legend.is_some());
    }

    #[test]
    fn camera_names_parse_and_bad_ones_are_named() {
        assert_eq!(
            "orbit".parse::<CameraPreset>().unwrap(),
            CameraPreset::Orbit
        );
        let e = "top".parse::<CameraPreset>().unwrap_err().to_string();
        assert!(
            e.contains("camera") && e.contains("side, wide, bundle or orbit"),
            "{e}"
        );
    }
}
