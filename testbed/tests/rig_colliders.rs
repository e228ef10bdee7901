//! The rig's colliders leave the rapier world when they cannot touch (`rig/geometry.rs`):
//! the shapes stay as the rig's geometry and every body keeps the mass properties it had
//! with its colliders.

use hydromuscle_testbed::*;
use rapier3d::prelude::*;

fn rig(collide: bool) -> Rig {
    Rig::thesis(RigOptions {
        collide,
        load_mass: Some(4.54),
        ..RigOptions::default()
    })
    .unwrap()
}

/// The rig as it was before its colliders left the world: every collider in it, disabled
/// (rapier then counts none of them in a body's mass properties).
fn disabled() -> Rig {
    let mut r = rig(true);
    for (_, c) in r.world.colliders.iter_mut() {
        c.set_enabled(false);
    }
    for (_, b) in r.world.bodies.iter_mut() {
        b.recompute_mass_properties_from_colliders(&r.world.colliders);
    }
    r
}

#[test]
fn colliders_leave_the_world_and_the_masses_stay() {
    let (out, kept) = (rig(false), disabled());
    assert_eq!(
        out.world.colliders.len(),
        0,
        "no collider in the stepped world"
    );
    assert_eq!(kept.world.colliders.len(), kept.geometry().len());
    assert!(out.geometry().len() >= 6, "{} shapes", out.geometry().len());
    for (a, b) in out.geometry().iter().zip(kept.geometry()) {
        assert_eq!((a.body, a.part, a.local), (b.body, b.part, b.local));
        assert_eq!(a.shape.shape_type(), b.shape.shape_type());
    }
    let mut checked = 0;
    for (h, b) in out.world.bodies.iter() {
        let (ma, mb) = (
            b.mass_properties().local_mprops,
            kept.world.bodies[h].mass_properties().local_mprops,
        );
        assert_eq!(ma.mass(), mb.mass(), "body {h:?} mass");
        assert_eq!(ma.local_com, mb.local_com, "body {h:?} centre of mass");
        assert_eq!(
            ma.principal_inertia(),
            mb.principal_inertia(),
            "body {h:?} inertia"
        );
        checked += usize::from(ma.mass() > 0.0);
    }
    assert!(checked >= 3, "{checked} bodies with mass");
}

#[test]
fn a_new_load_on_a_collider_free_rig_weighs_what_it_does_with_colliders() {
    let (mut out, mut kept) = (rig(false), disabled());
    out.set_load_mass(2.27).unwrap();
    kept.set_load_mass(2.27).unwrap();
    let arm = out.bodies().load;
    let (a, b) = (
        out.world.bodies[arm].mass_properties().local_mprops,
        kept.world.bodies[arm].mass_properties().local_mprops,
    );
    assert_eq!(a.mass(), b.mass());
    assert_eq!(a.principal_inertia(), b.principal_inertia());
}

#[test]
fn the_collider_free_rig_swings_as_the_one_with_disabled_colliders_would() {
    // the same 300 steps with the colliders out of the world and in it, disabled: the
    // same bits
    let (mut out, mut kept) = (rig(false), disabled());
    for r in [&mut out, &mut kept] {
        for _ in 0..300 {
            r.step();
        }
    }
    assert_eq!(out.arm_angle().to_bits(), kept.arm_angle().to_bits());
    assert_eq!(out.arm_rate().to_bits(), kept.arm_rate().to_bits());
    assert!(
        (out.arm_angle() - rig(false).arm_angle()).abs() > 1e-3,
        "the arm falls"
    );
}

/// Symptom: with `RigOptions::collide` the arm left at about 1e7 rad within 300 steps.
/// Cause: the rig's colliders went into the contact pipeline as they were, and the links
/// overlap where they are jointed (the carriage in its guide, the arm on its elbow), so
/// rapier pushed them apart. Fix: kept in the pipeline, the rig's colliders share one
/// collision group that excludes itself (`RIG_COLLISION_GROUPS`): they touch what a user
/// adds to the world, never each other.
#[test]
fn the_collide_option_keeps_the_rig_together() {
    let (mut kept, mut out) = (rig(true), rig(false));
    assert!(
        !kept.world.colliders.is_empty(),
        "the colliders stay with collide"
    );
    for r in [&mut kept, &mut out] {
        for _ in 0..300 {
            r.step();
        }
    }
    let (a, b) = (kept.arm_angle(), out.arm_angle());
    assert!(
        a.is_finite() && (a - b).abs() < 1e-9,
        "collide {a} rad, without {b} rad"
    );
    // the rate to rapier's single precision (the symptom was a departure of 1e7 rad)
    assert!(
        (kept.arm_rate() - out.arm_rate()).abs() < 1e-6 * out.arm_rate().abs().max(1.0),
        "collide {} rad/s, without {} rad/s",
        kept.arm_rate(),
        out.arm_rate()
    );
}

#[test]
fn with_collide_the_arm_touches_what_a_user_adds() {
    // a fixed block (rapier's default groups) at the load's place: the falling arm rests
    // on it instead of swinging down as it does with nothing there
    let (mut blocked, mut free) = (rig(true), rig(true));
    let at = blocked.load_pose().translation;
    let world = &mut blocked.world;
    let block = world
        .bodies
        .insert(RigidBodyBuilder::fixed().translation(at - Vector::new(0.0, 0.0, 0.08)));
    world.colliders.insert_with_parent(
        ColliderBuilder::cuboid(0.3, 0.3, 0.02).build(),
        block,
        &mut world.bodies,
    );
    for r in [&mut blocked, &mut free] {
        for _ in 0..300 {
            r.step();
        }
    }
    let (a, b) = (blocked.arm_angle(), free.arm_angle());
    assert!(
        a.abs() < 1.0 && (a - b).abs() > 1e-2,
        "blocked {a} rad, free {b} rad"
    );
}
