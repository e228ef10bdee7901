//! Buckled shapes of slack fibers: arc length conserved to 0.1 %, no fiber passes through
//! another fiber, the end caps or the tendon (checked independently with parry3d), and the
//! bow plane turns away from an obstacle in its way.

use hydromuscle_testbed::rig::buckling::{
    BucklingParams, BundleShaper, FiberShape, bowed_polyline, mode_arc_length, polyline_length,
};
use hydromuscle_testbed::*;
use proptest::prelude::*;
use rapier3d::glamx::DVec3;
use rapier3d::parry::query;
use rapier3d::parry::shape::{Capsule, Shape};
use rapier3d::prelude::*;

fn f32v(v: DVec3) -> Vector {
    Vector::new(v.x as f32, v.y as f32, v.z as f32)
}

proptest! {
    #[test]
    fn polyline_and_curve_keep_the_own_length(c in 0.05f64..0.3, ratio in 1.0f64..1.5, az in 0.0f64..std::f64::consts::TAU) {
        let a = DVec3::new(0.01, -0.02, 0.3);
        let b = a - DVec3::Z * c;
        let n = DVec3::new(az.cos(), az.sin(), 0.0);
        let own = ratio * c;
        let (points, amp) = bowed_polyline(a, b, own, n, 32).unwrap();
        let lp = polyline_length(&points);
        prop_assert!((lp / own - 1.0).abs() < 1e-9, "polyline {lp} vs {own}");
        let lc = mode_arc_length(c, amp, 4000);
        prop_assert!((lc / own - 1.0).abs() < 1e-3, "curve {lc} vs {own}");
        prop_assert!((points[0] - a).length() < 1e-12 && (points[32] - b).length() < 1e-12);
        // clamped ends: the first segment leaves along the chord
        let e = (b - a).normalize();
        let slope = |k: usize| { let t = (points[k + 1] - points[k]).normalize(); t.cross(e).length() };
        let steepest = (0..32).map(slope).fold(0.0, f64::max);
        prop_assert!(slope(0) <= 0.2 * steepest + 1e-12 && slope(31) <= 0.2 * steepest + 1e-12);
        // bows along n only
        for p in &points {
            let d = *p - a;
            let off = d - (b - a).normalize() * d.dot((b - a).normalize());
            prop_assert!(off.length() < 1e-12 || off.normalize().dot(n) > 1.0 - 1e-9);
        }
    }
}

#[test]
fn taut_fiber_is_the_straight_chord() {
    let (points, amp) = bowed_polyline(DVec3::Z, DVec3::ZERO, 0.9, DVec3::X, 8).unwrap();
    assert_eq!(amp, 0.0);
    assert!(points.iter().all(|p| p.x == 0.0 && p.y == 0.0));
    assert!(bowed_polyline(DVec3::Z, DVec3::Z, 0.9, DVec3::X, 8).is_err());
    assert!(bowed_polyline(DVec3::Z, DVec3::ZERO, -1.0, DVec3::X, 8).is_err());
}

fn outputs(chords: &[Chord], slack: &[bool], own: f64) -> Vec<FiberOutput> {
    chords
        .iter()
        .zip(slack)
        .map(|(c, &s)| {
            if s {
                FiberOutput {
                    tension: 0.0,
                    own_length: own,
                    slack: true,
                }
            } else {
                FiberOutput {
                    tension: 100.0,
                    own_length: c.length,
                    slack: false,
                }
            }
        })
        .collect()
}

/// Independent interference check: tubes of slack fibers against every other fiber's tube,
/// interior centre-line points against the caps' shapes, whole tubes against other parts.
fn assert_clear(rig: &Rig, shapes: &[FiberShape]) {
    for (i, s) in shapes.iter().enumerate().filter(|(_, s)| s.slack) {
        for (j, o) in shapes.iter().enumerate() {
            if i == j {
                continue;
            }
            for p in s.points.windows(2) {
                for q in o.points.windows(2) {
                    let c1 = Capsule::new(f32v(p[0]), f32v(p[1]), s.radius as f32);
                    let c2 = Capsule::new(f32v(q[0]), f32v(q[1]), o.radius as f32);
                    let d = query::distance(
                        &Pose::IDENTITY,
                        &c1 as &dyn Shape,
                        &Pose::IDENTITY,
                        &c2 as &dyn Shape,
                    )
                    .unwrap()
                    .distance;
                    assert!(d > 0.0, "fiber {i} touches fiber {j}");
                }
            }
        }
        for g in rig.geometry() {
            let cap = matches!(g.part, RigPart::UpperCap | RigPart::LowerCap);
            let pose = g.pose(&rig.world.bodies);
            let n = s.points.len();
            if cap {
                for p in &s.points[1..n - 1] {
                    assert!(
                        !g.shape.contains_point(&pose, f32v(*p)),
                        "fiber {i} passes through an end cap at {p:?} (cap at {:?}, ends {:?} {:?})",
                        pose.translation,
                        s.points[0],
                        s.points[n - 1]
                    );
                }
            } else {
                for p in s.points.windows(2) {
                    let tube = Capsule::new(f32v(p[0]), f32v(p[1]), s.radius as f32);
                    assert!(
                        query::distance(&Pose::IDENTITY, &tube as &dyn Shape, &pose, &*g.shape)
                            .unwrap()
                            .distance
                            > 0.0,
                        "fiber {i} hits a rig part"
                    );
                }
            }
        }
    }
}

#[test]
fn inactive_units_buckle_outward_without_interference() {
    // +5 deg, unit 0 pulling, units 1 and 2 slack at full length (the Fig 2.6 picture)
    let rig = Rig::thesis(RigOptions {
        initial_angle: Some(5f64.to_radians()),
        ..RigOptions::default()
    })
    .unwrap();
    let mut chords = Vec::new();
    rig.chords(&mut chords);
    let slack = [false, false, true, true, true, true];
    let out = outputs(&chords, &slack, 0.1778);
    let shaper = BundleShaper::new(&rig, BucklingParams::default()).unwrap();
    let shapes = shaper.shapes(&rig, &chords, &out).unwrap();
    let axis = DVec3::new(0.0315, 0.0, 0.0);
    for (i, s) in shapes.iter().enumerate() {
        assert_eq!(s.slack, slack[i]);
        assert!((polyline_length(&s.points) / s.own_length - 1.0).abs() < 1e-3);
        if s.slack {
            assert!(s.amplitude > 0.03, "fiber {i} amplitude {}", s.amplitude);
            assert!(s.min_clearance >= 0.0, "fiber {i}: {}", s.min_clearance);
            // bows outward: the middle point is farther from the bundle axis than the ends
            let radial = |p: DVec3| ((p - axis) * DVec3::new(1.0, 1.0, 0.0)).length();
            assert!(radial(s.points[16]) > radial(s.points[0]) + 0.03);
        }
    }
    assert_clear(&rig, &shapes);
}

#[test]
fn every_fiber_slack_still_clears() {
    for deg in [-25.0, -10.0, 5.0, 15.0] {
        let rig = Rig::thesis(RigOptions {
            initial_angle: Some(f64::to_radians(deg)),
            ..RigOptions::default()
        })
        .unwrap();
        let mut chords = Vec::new();
        rig.chords(&mut chords);
        let out = outputs(&chords, &[true; 6], 0.1778);
        let shapes = BundleShaper::new(&rig, BucklingParams::default())
            .unwrap()
            .shapes(&rig, &chords, &out)
            .unwrap();
        assert!(shapes.iter().all(|s| s.slack && s.min_clearance >= 0.0));
        assert_clear(&rig, &shapes);
    }
}

#[test]
fn bow_plane_turns_away_from_an_obstacle() {
    let mut rig = Rig::thesis(RigOptions {
        initial_angle: Some(5f64.to_radians()),
        ..RigOptions::default()
    })
    .unwrap();
    let mut chords = Vec::new();
    rig.chords(&mut chords);
    let out = outputs(&chords, &[false, false, true, false, false, false], 0.1778);
    let shaper = BundleShaper::new(&rig, BucklingParams::default()).unwrap();
    let free = shaper.shapes(&rig, &chords, &out).unwrap();
    // a post right where fiber 2 bows radially
    let mid = free[2].points[16];
    let frame = rig.bodies().frame;
    let local = rig.world.bodies[frame].position().inverse() * Pose::from_translation(f32v(mid));
    rig.add_geometry(RigShape {
        body: frame,
        part: RigPart::Other,
        local,
        shape: SharedShape::ball(0.012),
    });
    let blocked = shaper.shapes(&rig, &chords, &out).unwrap();
    assert!(
        blocked[2].min_clearance >= 0.0,
        "{}",
        blocked[2].min_clearance
    );
    assert!(
        blocked[2].bow_direction.dot(free[2].bow_direction) < 0.99,
        "the bow plane must turn"
    );
    assert!((polyline_length(&blocked[2].points) / 0.1778 - 1.0).abs() < 1e-3);
    assert_clear(&rig, &blocked);
}

/// Regression: after `Rig::set_arm_state` the colliders kept the pose of the previous
/// state (rapier moves colliders only while stepping), so the lower cap's obstacle sat
/// 15 mm off and a bowed fiber could pass through it unnoticed.
#[test]
fn regression_obstacles_follow_a_pose_set_without_stepping() {
    let mut rig = Rig::thesis(RigOptions::default()).unwrap();
    rig.set_arm_state(10f64.to_radians(), 0.0).unwrap();
    let b = rig.bodies();
    let cap = rig.world.bodies[b.lower_cap].position().translation;
    for g in rig.geometry().iter().filter(|g| g.body == b.lower_cap) {
        let rel = g.local.translation;
        assert!((g.pose(&rig.world.bodies).translation - (cap + rel)).length() < 1e-6);
    }
    let mut chords = Vec::new();
    rig.chords(&mut chords);
    let out = outputs(&chords, &[true; 6], 0.1778);
    let shapes = BundleShaper::new(&rig, BucklingParams::default())
        .unwrap()
        .shapes(&rig, &chords, &out)
        .unwrap();
    assert_clear(&rig, &shapes);
}

/// Regression: parry reports distance 0 both for touching and for penetrating shapes, so
/// a centre line inside an end cap counted as clear; caps now need a positive distance.
#[test]
fn regression_a_centre_line_inside_a_cap_is_not_clear() {
    let rig = Rig::thesis(RigOptions {
        initial_angle: Some(5f64.to_radians()),
        ..RigOptions::default()
    })
    .unwrap();
    let mut chords = Vec::new();
    rig.chords(&mut chords);
    // a fiber whose attachment points lie inside the lower cap's disc cannot bow clear of it
    let mut c = chords[0];
    c.lower.z -= 0.02;
    c.upper = c.lower + DVec3::new(0.0, 0.0, 0.005);
    c.length = 0.005;
    let out = [FiberOutput {
        tension: 0.0,
        own_length: 0.02,
        slack: true,
    }];
    let shapes = BundleShaper::new(&rig, BucklingParams::default())
        .unwrap()
        .shapes(&rig, &[c], &out)
        .unwrap();
    assert!(shapes[0].min_clearance < 0.0, "{}", shapes[0].min_clearance);
}
