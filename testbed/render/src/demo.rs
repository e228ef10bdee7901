//! A built-in scene of the thesis's arm rig (sec 2.6, Fig 2.11), so the renderer can be
//! used and tested without the physics testbed: frame, upper manifold end cap, lower
//! end cap, tendon, arm on a pivot with the bundle pulling at R = 35.6 mm, the load at
//! L = 0.46 m and a counterweight; six fibers of l0 = 17.78 cm on a hexagon, three
//! motor units of two opposite fibers. Recruited units are taut, straight and swollen
//! as the cylinder model says (constant braid length, Eq 1.8-1.10); the others keep
//! their rest length between end caps that are closer than that, so they bow outward.
//!
//! The arm kinematics is the thesis's reduced model, x = R (sin theta - sin theta_0)
//! (Eq 3.2), with theta_0 = -40 deg (fibers at full length).

use glam::Vec3;

use crate::scene::{Body, Fiber, FiberColour, Floor, Overlay, Pose, PressureScale, Scene, Shape};

/// Dimensions of the rig (m, rad); see the module docs for their sources.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rig {
    /// Lever arm of the bundle about the elbow, R (m).
    pub lever_arm: f32,
    /// Arm angle at which the fibers are at full length, theta_0 (rad).
    pub theta0: f32,
    /// Active fiber length at rest, l0 (m).
    pub l0: f32,
    /// Fiber rest radius, r0 (m).
    pub r0: f32,
    /// Initial braid angle of the bundle's fibers, alpha_0 (rad), sec 3.4.1.
    pub alpha0: f32,
    /// Distance of the load from the elbow, L (m).
    pub load_arm: f32,
    /// Circumradius of the hexagon of fiber attachment points (m).
    pub hex_radius: f32,
    /// Thickness of the lower end cap (m).
    pub lower_cap_thickness: f32,
    /// Thickness of the upper (manifold) end cap (m).
    pub upper_cap_thickness: f32,
    /// Tendon length from the lower cap to the arm (m).
    pub tendon_length: f32,
    /// Height of the floor's top face (m).
    pub floor_height: f32,
    /// Supply pressure, the top of the colour map (Pa), 827 kPa as in chapter 2.
    pub supply_pa: f32,
}

/// The rig as the thesis describes it (chapter 2 and sec 3.4.1).
pub const RIG: Rig = Rig {
    lever_arm: 0.0356,
    theta0: -40.0 * std::f32::consts::PI / 180.0,
    l0: 0.1778,
    r0: 0.00635,
    alpha0: 29.7 * std::f32::consts::PI / 180.0,
    load_arm: 0.46,
    hex_radius: 0.018,
    lower_cap_thickness: 0.02,
    upper_cap_thickness: 0.03,
    tendon_length: 0.08,
    floor_height: -0.42,
    supply_pa: 827e3,
};

/// Colours of the rig's parts (sRGB).
pub mod colours {
    use crate::scene::Srgb;
    /// Aluminium frame.
    pub const FRAME: Srgb = [0.62, 0.65, 0.70];
    /// Anodised end caps.
    pub const CAP: Srgb = [0.22, 0.26, 0.34];
    /// Tendon cable.
    pub const TENDON: Srgb = [0.10, 0.10, 0.10];
    /// Arm.
    pub const ARM: Srgb = [0.80, 0.80, 0.78];
    /// Load: a saturated red that the pressure colour map (viridis) never produces.
    pub const LOAD: Srgb = [0.85, 0.12, 0.08];
    /// Counterweight.
    pub const COUNTERWEIGHT: Srgb = [0.30, 0.30, 0.30];
    /// Floor.
    pub const FLOOR: Srgb = [0.86, 0.84, 0.80];
    /// Background.
    pub const BACKGROUND: Srgb = [0.93, 0.95, 0.98];
}

/// The state the demo scene shows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DemoState {
    /// Time shown in the overlay (s).
    pub time_s: f32,
    /// Arm angle theta (rad), 0 horizontal, positive up.
    pub arm_angle: f32,
    /// Reference angle shown in the overlay (rad).
    pub reference_angle: f32,
    /// Gauge pressure of each motor unit (Pa).
    pub unit_pressures: [f32; 3],
    /// Number of recruited (taut) motor units, 0..=3.
    pub recruited_units: usize,
}

impl Default for DemoState {
    fn default() -> Self {
        DemoState {
            time_s: 0.0,
            arm_angle: -15f32.to_radians(),
            reference_angle: -15f32.to_radians(),
            unit_pressures: [6.2e5, 0.3e5, 0.3e5],
            recruited_units: 1,
        }
    }
}

impl Rig {
    /// Contraction x = R (sin theta - sin theta_0) (m), Eq 3.2.
    pub fn contraction(&self, theta: f32) -> f32 {
        self.lever_arm * (theta.sin() - self.theta0.sin())
    }

    /// Strain eps = x / l0 at arm angle theta.
    pub fn strain(&self, theta: f32) -> f32 {
        self.contraction(theta) / self.l0
    }

    /// Radius of a taut fiber at strain eps, cylinder model with constant braid length:
    /// r = r0 sqrt(1 - (1 - eps)^2 cos^2 alpha0) / sin alpha0 (Eq 1.8-1.10).
    pub fn fiber_radius(&self, eps: f32) -> f32 {
        let c = (1.0 - eps) * self.alpha0.cos();
        self.r0 * (1.0 - c * c).max(0.0).sqrt() / self.alpha0.sin()
    }

    /// x of the bundle axis (m), above the tendon attachment at theta = 0.
    pub fn bundle_x(&self) -> f32 {
        self.lever_arm
    }

    /// Height of the upper attachment plane (underside of the manifold cap) (m).
    pub fn upper_attach_z(&self) -> f32 {
        self.l0 + self.lever_arm * self.theta0.sin() + self.lower_cap_thickness + self.tendon_length
    }

    /// Height of the lower attachment plane (top of the lower end cap) at theta (m):
    /// the chord is l0 - x.
    pub fn lower_attach_z(&self, theta: f32) -> f32 {
        self.upper_attach_z() - (self.l0 - self.contraction(theta))
    }

    /// Centre of the bundle at theta = 0 (m).
    pub fn bundle_centre(&self) -> [f32; 3] {
        [
            self.bundle_x(),
            0.0,
            0.5 * (self.upper_attach_z() + self.lower_attach_z(0.0)),
        ]
    }

    /// Where fiber `i` (0..6) attaches radially: unit vector in the xy plane.
    pub fn fiber_direction(&self, i: usize) -> Vec3 {
        let a = i as f32 * std::f32::consts::TAU / 6.0 + std::f32::consts::FRAC_PI_6;
        Vec3::new(a.cos(), a.sin(), 0.0)
    }

    /// Upper and lower attachment points of fiber `i` at arm angle theta (m).
    pub fn fiber_anchors(&self, i: usize, theta: f32) -> ([f32; 3], [f32; 3]) {
        let d = self.fiber_direction(i) * self.hex_radius;
        let x = self.bundle_x();
        (
            [x + d.x, d.y, self.upper_attach_z()],
            [x + d.x, d.y, self.lower_attach_z(theta)],
        )
    }

    /// A point at distance `s` along the arm from the elbow (m), in the arm's plane.
    pub fn arm_point(&self, s: f32, theta: f32) -> [f32; 3] {
        [s * theta.cos(), 0.0, s * theta.sin()]
    }

    /// Centre of the load hanging at L (m).
    pub fn load_centre(&self, theta: f32) -> [f32; 3] {
        let p = self.arm_point(self.load_arm, theta);
        [p[0], p[1], p[2] - LOAD_DROP]
    }
}

/// How far the load's centre hangs below the arm's centre line (m).
const LOAD_DROP: f32 = 0.012 + 0.035;

fn body(name: &str, shape: Shape, pose: Pose, colour: [f32; 3]) -> Body {
    Body {
        name: name.to_string(),
        shape,
        pose,
        colour,
    }
}

/// The motor unit fiber `i` belongs to: opposite fibers (i, i + 3) form a unit, so a
/// recruited unit pulls along the bundle axis.
pub fn unit_of_fiber(i: usize) -> usize {
    i % 3
}

/// Builds the rig scene for a state.
pub fn demo_scene(state: &DemoState) -> Scene {
    let rig = RIG;
    let th = state.arm_angle;
    let mut bodies = frame_and_caps(th);
    bodies.extend(arm_bodies(th));
    let eps = rig.strain(th);
    Scene {
        bodies,
        fibers: demo_fibers(state),
        pressure_scale: PressureScale {
            max_pa: rig.supply_pa,
        },
        floor: Some(Floor {
            height: rig.floor_height,
            half_size: 0.6,
            colour: colours::FLOOR,
        }),
        background: colours::BACKGROUND,
        overlay: demo_overlay(state, eps),
    }
}

/// The frame (base plate, column, top beam), the end caps and the elbow shaft with the
/// arm at `th` rad.
fn frame_and_caps(th: f32) -> Vec<Body> {
    let rig = RIG;
    let bx = rig.bundle_x();
    let zu = rig.upper_attach_z();
    let zl = rig.lower_attach_z(th);
    let fl = rig.floor_height;
    let cap_r = rig.hex_radius + 0.012;

    // frame: a column behind the arm's plane and a beam holding the manifold
    let post_y = 0.075;
    let post_x = -0.03;
    let beam_z = zu + rig.upper_cap_thickness + 0.012;
    let post_top = beam_z + 0.012;
    vec![
        body(
            "base plate",
            Shape::Box {
                half_extents: [0.20, 0.14, 0.01],
            },
            Pose::at([0.05, 0.03, fl + 0.01]),
            colours::FRAME,
        ),
        body(
            "column",
            Shape::Box {
                half_extents: [0.02, 0.02, 0.5 * (post_top - fl - 0.02)],
            },
            Pose::at([post_x, post_y, 0.5 * (post_top + fl + 0.02)]),
            colours::FRAME,
        ),
        body(
            "top beam",
            Shape::Box {
                half_extents: [
                    0.5 * (bx + cap_r - post_x + 0.02),
                    0.5 * (post_y + 0.02 + cap_r),
                    0.012,
                ],
            },
            Pose::at([
                0.5 * (post_x - 0.02 + bx + cap_r),
                0.5 * (post_y + 0.02 - cap_r),
                beam_z,
            ]),
            colours::FRAME,
        ),
        body(
            "upper end cap (manifold)",
            Shape::Cylinder {
                radius: cap_r,
                half_height: 0.5 * rig.upper_cap_thickness,
            },
            Pose::at([bx, 0.0, zu + 0.5 * rig.upper_cap_thickness]),
            colours::CAP,
        ),
        body(
            "lower end cap",
            Shape::Cylinder {
                radius: cap_r,
                half_height: 0.5 * rig.lower_cap_thickness,
            },
            Pose::at([bx, 0.0, zl - 0.5 * rig.lower_cap_thickness]),
            colours::CAP,
        ),
        body(
            "elbow shaft",
            Shape::Cylinder {
                radius: 0.008,
                half_height: 0.5 * (post_y + 0.03),
            },
            Pose::between([0.0, -0.03, 0.0], [0.0, post_y, 0.0]),
            colours::FRAME,
        ),
    ]
}

/// The tendon, the arm, its counterweight and the load at `th` rad.
fn arm_bodies(th: f32) -> Vec<Body> {
    let rig = RIG;
    let bx = rig.bundle_x();
    let zl = rig.lower_attach_z(th);
    let mut bodies = Vec::new();
    let attach = rig.arm_point(rig.lever_arm, th);
    bodies.push(body(
        "tendon",
        Shape::Capsule {
            radius: 0.0025,
            half_height: 0.5
                * (Vec3::from(attach) - Vec3::new(bx, 0.0, zl - rig.lower_cap_thickness)).length(),
        },
        Pose::between([bx, 0.0, zl - rig.lower_cap_thickness], attach),
        colours::TENDON,
    ));
    // the arm: a bar from -0.15 m to 0.48 m, rotated about y by -theta (z up, x out)
    let arm_rot = Pose::from_axis_angle([0.0; 3], [0.0, 1.0, 0.0], -th);
    let arm_at = |s: f32| arm_rot.transform_point([s, 0.0, 0.0]);
    bodies.push(body(
        "arm",
        Shape::Box {
            half_extents: [0.315, 0.008, 0.012],
        },
        Pose {
            translation: arm_at(0.165),
            ..arm_rot
        },
        colours::ARM,
    ));
    bodies.push(body(
        "counterweight",
        Shape::Box {
            half_extents: [0.03, 0.022, 0.03],
        },
        Pose {
            translation: arm_at(-0.115),
            ..arm_rot
        },
        colours::COUNTERWEIGHT,
    ));
    bodies.push(body(
        "load",
        Shape::Cylinder {
            radius: 0.03,
            half_height: 0.035,
        },
        Pose::at(rig.load_centre(th)),
        colours::LOAD,
    ));
    bodies
}

/// The six fibers: taut in the recruited units, buckled at l0 in the others, each
/// coloured by its unit's pressure.
fn demo_fibers(state: &DemoState) -> Vec<Fiber> {
    let rig = RIG;
    let th = state.arm_angle;
    let eps = rig.strain(th);
    let r_taut = rig.fiber_radius(eps);
    (0..6)
        .map(|i| {
            let unit = unit_of_fiber(i);
            let (a, b) = rig.fiber_anchors(i, th);
            let taut = unit < state.recruited_units;
            let colour = FiberColour::Pressure(state.unit_pressures[unit]);
            if taut {
                Fiber::taut(a, b, r_taut, rig.r0, colour)
            } else {
                Fiber::buckled(
                    a,
                    b,
                    rig.l0,
                    rig.fiber_direction(i).to_array(),
                    rig.r0,
                    colour,
                )
            }
        })
        .collect()
}

/// The overlay: the title, the time, the angle and reference, the strain `eps`, the
/// recruitment level and the unit pressures.
fn demo_overlay(state: &DemoState, eps: f32) -> Overlay {
    let th = state.arm_angle;
    let p = state.unit_pressures;
    Overlay {
        lines: vec![
            "hydromuscle demo rig (no physics)".into(),
            format!("t = {:6.3} s", state.time_s),
        ],
        rows: vec![
            (
                "arm angle".into(),
                format!(
                    "{:+6.1}° (ref {:+6.1}°)",
                    th.to_degrees(),
                    state.reference_angle.to_degrees()
                ),
            ),
            ("strain".into(), format!("{:5.1} %", 100.0 * eps)),
            (
                "recruitment level".into(),
                format!("{} of 3", state.recruited_units),
            ),
            (
                "unit pressures".into(),
                format!(
                    "{:.2} / {:.2} / {:.2} bar",
                    p[0] / 1e5,
                    p[1] / 1e5,
                    p[2] / 1e5
                ),
            ),
        ],
        legend: Some("unit pressure".into()),
    }
}

/// A smooth arm lift for videos and benchmarks: the arm rises from -30 deg to 0 deg over
/// `duration` seconds while units are recruited one by one.
pub fn demo_animation(t: f32, duration: f32) -> DemoState {
    let s = (t / duration).clamp(0.0, 1.0);
    let smooth = s * s * (3.0 - 2.0 * s);
    let theta = (-30.0 + 30.0 * smooth).to_radians();
    let recruited = 1 + (s * 2.999) as usize;
    let mut p = [0.3e5f32; 3];
    for (u, pu) in p.iter_mut().enumerate() {
        if u < recruited {
            *pu = 3.5e5 + 3.0e5 * smooth;
        }
    }
    DemoState {
        time_s: t,
        arm_angle: theta,
        reference_angle: theta + 0.02,
        unit_pressures: p,
        recruited_units: recruited,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::fiber_centre_line;

    #[test]
    fn rig_kinematics_matches_the_seed() {
        // -25 deg .. +5 deg is 4.4 % .. 14.6 % strain (sec 3.4.1)
        assert!((RIG.strain(-25f32.to_radians()) - 0.044).abs() < 0.001);
        assert!((RIG.strain(5f32.to_radians()) - 0.146).abs() < 0.001);
        assert!(RIG.strain(RIG.theta0).abs() < 1e-6);
        // chord between the attachment planes is l0 - x
        let th = -10f32.to_radians();
        let chord = RIG.upper_attach_z() - RIG.lower_attach_z(th);
        assert!((chord - (RIG.l0 - RIG.contraction(th))).abs() < 1e-6);
    }

    #[test]
    fn taut_fiber_swells_with_contraction() {
        assert!((RIG.fiber_radius(0.0) - RIG.r0).abs() < 1e-7);
        let r = RIG.fiber_radius(0.146);
        assert!(r > 1.3 * RIG.r0 && r < 1.4 * RIG.r0, "{r}");
        // neighbouring taut fibers (hexagon side = circumradius) do not overlap
        assert!(2.0 * r < RIG.hex_radius);
    }

    #[test]
    fn slack_fiber_keeps_its_own_length_and_bows_outward() {
        let th = 0.0;
        let (a, b) = RIG.fiber_anchors(0, th);
        let out = RIG.fiber_direction(0);
        let pts = fiber_centre_line(a, b, RIG.l0, out);
        let len: f32 = pts
            .windows(2)
            .map(|w| (Vec3::from(w[1]) - Vec3::from(w[0])).length())
            .sum();
        assert!((len - RIG.l0).abs() < 1e-5, "arc length {len}");
        let mid = Vec3::from(pts[pts.len() / 2]);
        let chord_mid = (Vec3::from(a) + Vec3::from(b)) * 0.5;
        let bow = (mid - chord_mid).dot(out);
        assert!(bow > 0.02, "bow {bow} m");
    }
}
