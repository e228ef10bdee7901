//! The rig reproduces the thesis's geometry: strains at -40 / -25 / +5 deg, F = m g L / R,
//! opposite fiber pairs per motor unit; loading errors name the file.

use hydromuscle_testbed::rig::{THESIS_SIDECAR, THESIS_URDF};
use hydromuscle_testbed::*;
use std::path::Path;

fn chords_at(theta_deg: f64) -> Vec<Chord> {
    let rig = Rig::thesis(RigOptions {
        initial_angle: Some(theta_deg.to_radians()),
        ..RigOptions::default()
    })
    .unwrap();
    let mut c = Vec::new();
    rig.chords(&mut c);
    c
}

#[test]
fn fibers_are_at_full_length_at_theta0_and_reach_the_thesis_strains() {
    let l0 = 0.1778;
    for c in chords_at(-40.0) {
        assert!((c.length - l0).abs() < 2e-6, "{}", c.length);
    }
    // sec 2.6.1: -25 deg .. +5 deg is 4.4 % .. 14.6 % strain
    for (deg, strain) in [(-25.0, 0.044), (5.0, 0.146)] {
        for c in chords_at(deg) {
            let eps = 1.0 - c.length / l0;
            assert!((eps - strain).abs() < 0.0005, "{deg} deg: {eps}");
        }
    }
}

#[test]
fn stroke_follows_r_sin_theta_on_a_vertical_line() {
    let rig = Rig::thesis(RigOptions::default()).unwrap();
    let s = rig.sidecar().clone();
    for deg in [-40.0, -30.0, -15.0, 0.0, 5.0, 20.0] {
        let c = chords_at(deg);
        let th = f64::to_radians(deg);
        for ch in &c {
            assert!((0.1778 - ch.length - s.stroke(th)).abs() < 2e-6);
            // vertical chords
            assert!(
                (ch.upper.x - ch.lower.x).abs() < 1e-6 && (ch.upper.y - ch.lower.y).abs() < 1e-6
            );
        }
    }
}

#[test]
fn static_tension_matches_the_seed_within_its_rounding() {
    let rig = Rig::thesis(RigOptions::default()).unwrap();
    let s = rig.sidecar();
    // sec 3.2: "approximately 578 N" at 4.54 kg; sec 2.6.1: "about 1157 N" at 9.07 kg.
    // With R = 35.6 mm and L = 0.46 m, m g L / R is 575.5 N and 1149.7 N (0.4 % / 0.6 % off).
    assert!((s.static_tension(4.54, 9.81) / 578.0 - 1.0).abs() < 0.007);
    assert!((s.static_tension(9.07, 9.81) / 1157.0 - 1.0).abs() < 0.007);
}

#[test]
fn motor_unit_fibers_sit_opposite_each_other() {
    let rig = Rig::thesis(RigOptions::default()).unwrap();
    let s = rig.sidecar();
    assert_eq!(s.fiber_count(), 6);
    let c = chords_at(-25.0);
    let n = c.len() as f64;
    let centre = c
        .iter()
        .fold(rapier3d::glamx::DVec3::ZERO, |a, ch| a + ch.lower)
        / n;
    for u in 0..3 {
        let (a, b) = (c[2 * u].lower, c[2 * u + 1].lower);
        assert_eq!(s.unit_of(2 * u), u);
        assert_eq!(s.unit_of(2 * u + 1), u);
        assert!(
            ((a + b) * 0.5 - centre).length() < 1e-6,
            "unit {u} is not symmetric about the axis"
        );
    }
}

#[test]
fn urdf_dynamics_and_limits_are_read_back() {
    let rig = Rig::thesis(RigOptions::default()).unwrap();
    let e = rig.elbow_dynamics();
    assert_eq!((e.damping, e.friction, e.effort), (0.002, 0.01, 60.0));
    assert!((e.lower - (-40f64).to_radians()).abs() < 1e-6);
    let c = rig.carriage_dynamics();
    assert_eq!((c.damping, c.friction), (0.5, 0.5));
    assert!(
        (rig.arm_angle() - (-25f64).to_radians()).abs() < 1e-6,
        "initial pose from the sidecar"
    );
}

#[test]
fn load_mass_is_replaced_per_scenario() {
    let mut rig = Rig::thesis(RigOptions::default()).unwrap();
    assert!((rig.load_mass() - 4.54).abs() < 1e-6);
    // the fixed load link is folded into the arm: the body carrying it gains the difference
    let before = rig.world.bodies[rig.bodies().load].mass();
    rig.set_load_mass(9.07).unwrap();
    let after = rig.world.bodies[rig.bodies().load].mass();
    assert!(
        (after - before - (9.07 - 4.54)).abs() < 1e-5,
        "{before} -> {after} kg"
    );
    // and its centre of mass moves toward the load at L
    let com = rig.world.bodies[rig.bodies().load].center_of_mass();
    let load = rig.load_pose().translation;
    assert!(
        (com - load).length() < 0.1,
        "{com:?} vs the load at {load:?}"
    );
    assert!(rig.set_load_mass(-1.0).is_err());
}

#[test]
fn malformed_urdf_names_the_file() {
    let err = Rig::from_strs(
        "<robot name='x'><link",
        Path::new("bad.urdf"),
        THESIS_SIDECAR,
        Path::new("m.toml"),
        RigOptions::default(),
    )
    .err()
    .unwrap();
    assert!(matches!(err, TestbedError::Urdf { .. }), "{err}");
    assert!(err.to_string().contains("bad.urdf"));
}

#[test]
fn missing_link_is_reported() {
    let sidecar = THESIS_SIDECAR.replace("lower_link = \"lower_cap\"", "lower_link = \"nope\"");
    let err = Rig::from_strs(
        THESIS_URDF,
        Path::new("arm.urdf"),
        &sidecar,
        Path::new("m.toml"),
        RigOptions::default(),
    )
    .err()
    .unwrap();
    assert!(err.to_string().contains("nope"), "{err}");
}

#[test]
fn sidecar_syntax_error_names_file_and_line() {
    let sidecar = THESIS_SIDECAR.replace("active_length = 0.1778", "active_length = = 0.1778");
    let err = Rig::from_strs(
        THESIS_URDF,
        Path::new("arm.urdf"),
        &sidecar,
        Path::new("muscles.toml"),
        RigOptions::default(),
    )
    .err()
    .unwrap();
    let msg = err.to_string();
    assert!(
        msg.contains("muscles.toml") && msg.contains("line"),
        "{msg}"
    );
}

#[test]
fn bad_values_are_rejected_by_name() {
    let sidecar = THESIS_SIDECAR.replace("lever_arm = 0.0356", "lever_arm = -0.0356");
    let err = Rig::from_strs(
        THESIS_URDF,
        Path::new("arm.urdf"),
        &sidecar,
        Path::new("m.toml"),
        RigOptions::default(),
    )
    .err()
    .unwrap();
    assert!(err.to_string().contains("arm.lever_arm"), "{err}");
    let err = Rig::thesis(RigOptions {
        dt: 0.0,
        ..RigOptions::default()
    })
    .err()
    .unwrap();
    assert!(err.to_string().contains("dt"));
    let err = Rig::thesis(RigOptions {
        initial_angle: Some(1.0),
        ..RigOptions::default()
    })
    .err()
    .unwrap();
    assert!(err.to_string().contains("theta"));
    assert!(ConstantTension::new(vec![f64::NAN; 6], 0.1778).is_err());
}

#[test]
fn files_on_disk_load_too() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let rig = Rig::from_files(
        &root.join("urdf/arm.urdf"),
        &root.join("urdf/muscles.toml"),
        RigOptions::default(),
    )
    .unwrap();
    assert_eq!(rig.fiber_count(), 6);
    let err = Rig::from_files(
        &root.join("urdf/none.urdf"),
        &root.join("urdf/muscles.toml"),
        RigOptions::default(),
    )
    .err()
    .unwrap();
    assert!(matches!(err, TestbedError::Io { .. }));
}
