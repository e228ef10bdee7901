//! The chords use the attachment points cached where their bodies keep still (the fixed
//! frame's upper points, the translating carriage's turned lower points;
//! `rig/attachments.rs`): a body moved past what the cache assumed is transformed afresh.

use hydromuscle_testbed::*;
use rapier3d::glamx::DVec3;
use rapier3d::prelude::*;

fn chords(rig: &Rig) -> Vec<Chord> {
    let mut c = Vec::new();
    rig.chords(&mut c);
    c
}

#[test]
fn a_moved_frame_and_a_turned_carriage_move_the_chords() {
    let mut rig = Rig::thesis(RigOptions::default()).unwrap();
    let before = chords(&rig);
    let b = rig.bodies();
    // shift the frame (and with it the upper cap) 10 mm along x
    let mut frame = *rig.world.bodies[b.upper_cap].position();
    frame.translation.x += 0.01;
    rig.world.bodies[b.upper_cap].set_position(frame, false);
    let shifted = chords(&rig);
    for (a, s) in before.iter().zip(&shifted) {
        assert!((s.upper - a.upper - DVec3::new(0.01, 0.0, 0.0)).length() < 1e-6);
        assert_eq!(s.lower, a.lower);
    }
    // turn the carriage's body 10 degrees about z around its origin
    let mut carriage = *rig.world.bodies[b.lower_cap].position();
    let turn = Rotation::from_axis_angle(Vector::Z, 10f32.to_radians());
    carriage.rotation = turn * carriage.rotation;
    rig.world.bodies[b.lower_cap].set_position(carriage, false);
    let turned = chords(&rig);
    let origin = rapier3d::glamx::DVec3::new(
        carriage.translation.x as f64,
        carriage.translation.y as f64,
        carriage.translation.z as f64,
    );
    let mut moved = 0;
    for (s, t) in shifted.iter().zip(&turned) {
        // the lower point turned about the body's origin by 10 degrees
        let (r0, r1) = (s.lower - origin, t.lower - origin);
        assert!((r0.length() - r1.length()).abs() < 1e-6);
        let (a0, a1) = (r0.y.atan2(r0.x), r1.y.atan2(r1.x));
        if r0.truncate().length() > 1e-3 {
            let d = (a1 - a0 - 10f64.to_radians() + std::f64::consts::PI)
                .rem_euclid(2.0 * std::f64::consts::PI)
                - std::f64::consts::PI;
            assert!(d.abs() < 1e-5, "{d} rad");
            moved += 1;
        }
    }
    assert!(moved >= 3, "{moved} fibers off the turning axis");
}

#[test]
fn cached_chords_follow_the_carriage_through_a_swing() {
    // the lower points ride on the carriage: every chord's lower point moves with its
    // body's translation, the upper ones stay
    let mut rig = Rig::thesis(RigOptions {
        initial_angle: Some(0.0),
        ..RigOptions::default()
    })
    .unwrap();
    let b = rig.bodies();
    let (c0, p0) = (
        chords(&rig),
        rig.world.bodies[b.lower_cap].position().translation,
    );
    for _ in 0..200 {
        rig.step();
    }
    let (c1, p1) = (
        chords(&rig),
        rig.world.bodies[b.lower_cap].position().translation,
    );
    let shift = p1 - p0;
    assert!(shift.length() > 1e-4, "the carriage moves: {shift:?}");
    let shift = DVec3::new(shift.x as f64, shift.y as f64, shift.z as f64);
    for (a, c) in c0.iter().zip(&c1) {
        assert_eq!(a.upper, c.upper);
        assert!((c.lower - a.lower - shift).length() < 1e-6);
    }
    // the rate is the length's derivative: (l(t + dt) - l(t)) / dt against the rate
    let rate = c1[0].rate;
    rig.step();
    let c2 = chords(&rig);
    let fd = (c2[0].length - c1[0].length) / rig.dt();
    assert!(
        (fd - rate).abs() < 0.05 * rate.abs().max(1e-3),
        "{fd} vs {rate}"
    );
}
