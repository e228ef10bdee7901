//! Static holds (sec 2.6.1, 3.2): at every thesis load and over the stroke, the constant
//! bundle tension F = (m g L + M_a) / R (the load's m g L / R, 578 N at 4.54 kg, plus the
//! arm's own moment M_a over R) holds the arm, and 1 % less or more lets it fall or lift.

use hydromuscle_testbed::rig::reduced_arm::ReducedArm;
use hydromuscle_testbed::*;

const LOADS: [f64; 5] = [0.0, 2.27, 4.54, 6.80, 9.07];

/// Elbow drift (rad) after `steps` 1 ms steps from rest at `theta_deg` under `tension` N.
fn run(load: f64, theta_deg: f64, tension: f64, steps: usize) -> f64 {
    let rig = Rig::thesis(RigOptions {
        load_mass: Some(load),
        initial_angle: Some(theta_deg.to_radians()),
        ..RigOptions::frictionless()
    })
    .unwrap();
    let driver = ConstantTension::recruited(tension, 6, 2, 3, 0.1778).unwrap();
    let mut tb = Testbed::new(rig, driver).unwrap();
    tb.run(steps).unwrap();
    tb.rig().arm_angle() - theta_deg.to_radians()
}

#[test]
fn static_tension_holds_every_load_within_one_percent() {
    for &m in &LOADS {
        for theta in [-25.0, -10.0, 5.0] {
            let rig = Rig::thesis(RigOptions {
                load_mass: Some(m),
                ..RigOptions::frictionless()
            })
            .unwrap();
            let f = ReducedArm::from_rig(&rig).holding_tension();
            // the load's part is the thesis's m g L / R, the rest the arm's own weight: its
            // fitted 6.608 N m (models/presets/arm_rig.toml) over R = 35.6 mm, 185.6 N
            let arm_part = f - rig.sidecar().static_tension(m, rig.gravity());
            assert!((arm_part - 6.608 / 0.0356).abs() < 2.0, "{arm_part} N");
            // exact tension: the arm stays (drift over 0.5 s well below 0.01 deg)
            let drift = run(m, theta, f, 500);
            assert!(
                drift.abs() < 0.01f64.to_radians(),
                "m {m} theta {theta}: drift {drift}"
            );
            {
                // 1 % too little falls, 1 % too much lifts: the equilibrium tension is
                // within 1 % of (m g L + M_a) / R
                let down = run(m, theta, 0.99 * f, 300);
                let up = run(m, theta, 1.01 * f, 300);
                assert!(
                    down < -1e-3 && up > 1e-3,
                    "m {m} theta {theta}: {down} {up}"
                );
            }
        }
    }
}

#[test]
fn unloaded_arm_falls_without_tension() {
    // the arm's own weight is not balanced (sec 2.6.2: the bundle lifts "the robot arm and
    // load"): with no load and no tension the arm falls from every angle
    for theta in [-30.0, 0.0, 10.0] {
        let drift = run(0.0, theta, 0.0, 200);
        assert!(drift < -0.01, "theta {theta}: drift {drift}");
    }
}

#[test]
fn arm_rests_on_the_lower_stop_without_tension() {
    let drift = run(4.54, -25.0, 0.0, 1500);
    assert!(
        ((-25.0f64).to_radians() + drift - (-40f64).to_radians()).abs() < 0.3f64.to_radians(),
        "{drift}"
    );
}
