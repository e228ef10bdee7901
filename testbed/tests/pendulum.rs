//! Dynamics against the analytic reduced arm: with a constant tension the rig follows the
//! 1-DOF Lagrange equation of `ReducedArm` (a pendulum with the carriage's inertia
//! R^2 cos^2 theta), conserves T + V - F R sin theta without damping, loses it with damping,
//! and keeps its pivot and yoke closed.

use hydromuscle_testbed::rig::reduced_arm::ReducedArm;
use hydromuscle_testbed::*;

struct Run {
    max_angle_error: f64,
    max_energy_drift: f64,
    max_pivot_error: f64,
    max_yoke_error: f64,
    final_angle: f64,
}

fn compare(
    load: f64,
    theta0_deg: f64,
    tension_fraction: f64,
    dt: f64,
    seconds: f64,
    options: RigOptions,
) -> Run {
    let rig = Rig::thesis(RigOptions {
        load_mass: Some(load),
        initial_angle: Some(theta0_deg.to_radians()),
        dt,
        ..options
    })
    .unwrap();
    let model = ReducedArm::from_rig(&rig);
    let f = tension_fraction * model.holding_tension();
    let mut tb =
        Testbed::new(rig, ConstantTension::recruited(f, 6, 2, 3, 0.1778).unwrap()).unwrap();
    let (mut th, mut w) = (theta0_deg.to_radians(), 0.0);
    let e0 = model.energy(th, w, f);
    let scale = (model.potential(th) - model.potential(th - 0.3))
        .abs()
        .max(1.0);
    let mut run = Run {
        max_angle_error: 0.0,
        max_energy_drift: 0.0,
        max_pivot_error: 0.0,
        max_yoke_error: 0.0,
        final_angle: th,
    };
    let steps = (seconds / dt).round() as usize;
    for _ in 0..steps {
        tb.step().unwrap();
        // reference: RK4 with 10 substeps per physics step
        for _ in 0..10 {
            (th, w) = model.rk4_step(th, w, f, dt / 10.0);
        }
        let r = tb.rig();
        run.max_angle_error = run.max_angle_error.max((r.arm_angle() - th).abs());
        run.max_energy_drift = run
            .max_energy_drift
            .max((model.energy(r.arm_angle(), r.arm_rate(), f) - e0).abs() / scale);
        run.max_pivot_error = run.max_pivot_error.max(r.pivot_error());
        run.max_yoke_error = run.max_yoke_error.max(r.yoke_error().abs());
        run.final_angle = r.arm_angle();
    }
    eprintln!(
        "load {load} theta0 {theta0_deg} frac {tension_fraction} dt {dt}: angle err {:.3e} rad, energy drift {:.3e}, pivot {:.1e} m, yoke {:.1e} m, final {:.2} deg",
        run.max_angle_error,
        run.max_energy_drift,
        run.max_pivot_error,
        run.max_yoke_error,
        run.final_angle.to_degrees()
    );
    run
}

#[test]
fn reduced_model_carries_the_arms_own_moment_like_the_urdf_says() {
    let rig = Rig::thesis(RigOptions {
        load_mass: Some(0.0),
        ..RigOptions::default()
    })
    .unwrap();
    let m = ReducedArm::from_rig(&rig);
    // the counterweight balances the carriage only: the arm-fixed bodies' moment plus the
    // carriage's is the arm link's own, m_arm x_arm (urdf/arm.urdf)
    // (the link itself, read from the file: the folded rapier arm body also carries the
    // counterweight and load links)
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../urdf/arm.urdf");
    let robot = rapier3d_urdf::urdf_rs::read_file(&path).unwrap();
    let arm = robot.links.iter().find(|l| l.name == "arm").unwrap();
    let own = arm.inertial.mass.value * arm.inertial.origin.xyz.0[0];
    assert!(own > 0.4, "{own} kg m");
    assert!(
        (m.arm_mass * m.arm_com_x + m.carriage_mass * m.lever_arm - own).abs() < 1e-5,
        "{m:?}"
    );
    assert!((m.holding_tension() - m.gravity * own / m.lever_arm).abs() < 1e-3);
    assert!((m.carriage_mass - 0.420156).abs() < 1e-4);
}

#[test]
fn falling_arm_follows_the_analytic_pendulum() {
    // 90 % of the static tension at 4.54 kg from +5 deg: the arm sinks under 10 % of the load
    let run = compare(4.54, 5.0, 0.9, 1e-3, 0.6, RigOptions::frictionless());
    assert!(
        run.final_angle < 0.0,
        "the arm must fall: {}",
        run.final_angle
    );
    assert!(
        run.max_angle_error < 1e-3,
        "angle error {} rad",
        run.max_angle_error
    );
    assert!(
        run.max_energy_drift < 2e-3,
        "energy drift {}",
        run.max_energy_drift
    );
    assert!(
        run.max_pivot_error < 1e-6,
        "pivot error {}",
        run.max_pivot_error
    );
    assert!(
        run.max_yoke_error < 1e-5,
        "yoke error {}",
        run.max_yoke_error
    );
}

#[test]
fn free_fall_without_tension_matches_and_conserves_energy() {
    let run = compare(2.27, 5.0, 0.0, 1e-3, 0.25, RigOptions::frictionless());
    assert!(run.final_angle < (-10f64).to_radians());
    assert!(
        run.max_angle_error < 1.5e-3,
        "angle error {} rad",
        run.max_angle_error
    );
    assert!(
        run.max_energy_drift < 5e-3,
        "energy drift {}",
        run.max_energy_drift
    );
    assert!(
        run.max_yoke_error < 1e-5,
        "yoke error {}",
        run.max_yoke_error
    );
}

#[test]
fn lifting_arm_follows_the_analytic_pendulum() {
    let run = compare(9.07, -35.0, 1.1, 1e-3, 0.5, RigOptions::frictionless());
    assert!(run.final_angle > (-35f64).to_radians());
    assert!(
        run.max_angle_error < 1e-3,
        "angle error {} rad",
        run.max_angle_error
    );
    assert!(
        run.max_yoke_error < 1e-5,
        "yoke error {}",
        run.max_yoke_error
    );
}

#[test]
fn error_converges_at_first_order_in_the_step() {
    let coarse = compare(4.54, 5.0, 0.8, 2e-3, 0.4, RigOptions::frictionless());
    let fine = compare(4.54, 5.0, 0.8, 0.5e-3, 0.4, RigOptions::frictionless());
    // rapier's symplectic Euler is first order: a 4x smaller step cuts the error ~4x
    let ratio = coarse.max_angle_error / fine.max_angle_error;
    assert!(
        ratio > 2.5,
        "{} vs {}: ratio {ratio}",
        coarse.max_angle_error,
        fine.max_angle_error
    );
}

#[test]
fn joint_damping_dissipates_energy() {
    let options = RigOptions {
        elbow_damping_friction: Some((0.5, 0.0)),
        carriage_damping_friction: Some((0.0, 0.0)),
        ..RigOptions::default()
    };
    let rig = Rig::thesis(RigOptions {
        load_mass: Some(4.54),
        initial_angle: Some(5f64.to_radians()),
        ..options
    })
    .unwrap();
    let model = ReducedArm::from_rig(&rig);
    assert_eq!(model.damping, 0.5);
    let f = 0.9 * 9.81 * 4.54 * 0.46 / 0.0356;
    let mut tb =
        Testbed::new(rig, ConstantTension::recruited(f, 6, 2, 3, 0.1778).unwrap()).unwrap();
    let (mut th, mut w) = (5f64.to_radians(), 0.0);
    let e0 = model.energy(th, w, f);
    let mut max_err: f64 = 0.0;
    for _ in 0..400 {
        tb.step().unwrap();
        for _ in 0..10 {
            (th, w) = model.rk4_step(th, w, f, 1e-4);
        }
        max_err = max_err.max((tb.rig().arm_angle() - th).abs());
    }
    let r = tb.rig();
    assert!(
        model.energy(r.arm_angle(), r.arm_rate(), f) < e0 - 1e-3,
        "damping must remove energy"
    );
    assert!(max_err < 2e-3, "damped angle error {max_err}");
}

/// The solver substeps (`RigOptions::solver_iterations`) against the analytic pendulum:
/// rapier integrates each substep of dt / n on its own, so the angle error is first order
/// in the substep: twice the default's substeps halve it. The default takes 2 (rapier's
/// is 4: the substeps are most of the step's cost); its error stays within the
/// pendulum tests' 1e-3 rad and it keeps pivot and yoke closed.
#[test]
fn angle_error_is_first_order_in_the_solver_substep() {
    let run = |n: usize| {
        compare(
            4.54,
            5.0,
            0.9,
            1e-3,
            0.6,
            RigOptions {
                solver_iterations: n,
                ..RigOptions::frictionless()
            },
        )
    };
    let default = RigOptions::default().solver_iterations;
    let ours = run(default);
    let twice = run(2 * default);
    let ratio = ours.max_angle_error / twice.max_angle_error;
    eprintln!(
        "{default} substeps: {:.3e} rad, {}: {:.3e} rad (ratio {ratio:.2})",
        ours.max_angle_error,
        2 * default,
        twice.max_angle_error
    );
    assert!(
        (1.6..2.5).contains(&ratio),
        "{default} substeps: angle error {} rad, {}: {} rad",
        ours.max_angle_error,
        2 * default,
        twice.max_angle_error
    );
    assert!(ours.max_angle_error < 1e-3, "{}", ours.max_angle_error);
    assert!(
        ours.max_pivot_error < 1e-6,
        "pivot {}",
        ours.max_pivot_error
    );
    assert!(ours.max_yoke_error < 1e-5, "yoke {}", ours.max_yoke_error);
}

/// The rig of `options` with 4.54 kg at L, starting at `theta0_deg`, under `frac` of its
/// holding tension (six fibers in three motor units, all recruited).
fn under_holding_tension(
    theta0_deg: f64,
    frac: f64,
    options: RigOptions,
) -> Testbed<ConstantTension> {
    let rig = Rig::thesis(RigOptions {
        load_mass: Some(4.54),
        initial_angle: Some(theta0_deg.to_radians()),
        ..options
    })
    .unwrap();
    let f = frac * ReducedArm::from_rig(&rig).holding_tension();
    Testbed::new(rig, ConstantTension::recruited(f, 6, 2, 3, 0.1778).unwrap()).unwrap()
}

/// The analytic yoke (`YokeModel::Analytic`: the carriage placed at q = R sin theta,
/// its weight, fiber forces and inertia mapped to the elbow) against the same analytic
/// pendulum, within the tolerances the jointed rig meets above.
fn analytic() -> RigOptions {
    RigOptions {
        yoke: YokeModel::Analytic,
        ..RigOptions::frictionless()
    }
}

#[test]
fn analytic_yoke_falling_arm_follows_the_analytic_pendulum() {
    let run = compare(4.54, 5.0, 0.9, 1e-3, 0.6, analytic());
    assert!(run.final_angle < 0.0, "{}", run.final_angle);
    assert!(run.max_angle_error < 1e-3, "{}", run.max_angle_error);
    assert!(run.max_energy_drift < 2e-3, "{}", run.max_energy_drift);
    assert!(run.max_pivot_error < 1e-6, "{}", run.max_pivot_error);
    assert!(run.max_yoke_error < 1e-5, "{}", run.max_yoke_error);
}

#[test]
fn analytic_yoke_free_fall_and_lift_follow_the_analytic_pendulum() {
    let fall = compare(2.27, 5.0, 0.0, 1e-3, 0.25, analytic());
    assert!(fall.final_angle < (-10f64).to_radians());
    assert!(fall.max_angle_error < 1.5e-3, "{}", fall.max_angle_error);
    assert!(fall.max_energy_drift < 5e-3, "{}", fall.max_energy_drift);
    let lift = compare(9.07, -35.0, 1.1, 1e-3, 0.5, analytic());
    assert!(lift.final_angle > (-35f64).to_radians());
    assert!(lift.max_angle_error < 1e-3, "{}", lift.max_angle_error);
    assert!(lift.max_yoke_error < 1e-5, "{}", lift.max_yoke_error);
}

/// With the URDF's damping and dry friction on both joints (the carriage's 0.5 N s/m and
/// 0.5 N mapped to the elbow through R cos theta) the analytic rig follows the jointed
/// one: a lift under 110 % of the holding tension and a fall under 90 %, over 0.5 s.
#[test]
fn analytic_yoke_matches_the_jointed_rig_with_urdf_damping_and_friction() {
    for (theta0, frac) in [(-30.0, 1.1), (5.0, 0.9)] {
        let run = |yoke: YokeModel| {
            let mut tb = under_holding_tension(
                theta0,
                frac,
                RigOptions {
                    yoke,
                    ..RigOptions::default()
                },
            );
            assert_eq!(tb.rig().yoke_model(), yoke);
            let mut trace = Vec::new();
            for _ in 0..500 {
                tb.step().unwrap();
                let r = tb.rig();
                trace.push((r.arm_angle(), r.carriage_position(), r.yoke_error()));
            }
            trace
        };
        let (joint, analytic) = (run(YokeModel::Joint), run(YokeModel::Analytic));
        let mut max_diff: f64 = 0.0;
        for (j, a) in joint.iter().zip(&analytic) {
            max_diff = max_diff.max((j.0 - a.0).abs());
            assert!(a.2.abs() < 1e-6, "analytic yoke error {}", a.2);
        }
        let moved = (joint[499].0 - f64::to_radians(theta0)).abs();
        eprintln!(
            "theta0 {theta0} frac {frac}: moved {:.2} deg, joint vs analytic max {max_diff:.2e} rad",
            moved.to_degrees()
        );
        assert!(moved > 0.05, "the arm must move: {moved} rad");
        assert!(max_diff < 1e-3, "joint vs analytic: {max_diff} rad");
    }
}

/// The carriage's stops become elbow stops asin(q / R) with the analytic yoke: with the
/// carriage's upper stop lowered to 10 mm (below R sin 20 deg = 12.2 mm, the elbow's own
/// stop) a lift under twice the holding tension ends with the carriage on its stop in both
/// yoke models, and the analytic rig's elbow on asin(10 / 35.6 mm) = 16.3 deg. (The
/// jointed rig's loop closure opens by up to ~1 mm there, its elbow at ~18 deg: the
/// impulse joint gives against the multibody's limit; its elbow is printed, not bounded.
/// 2500 steps: the arm's own 6.6 N m weight makes the lift to the stop take over 1.5 s.)
#[test]
fn analytic_yoke_maps_the_carriage_stop_to_the_elbow() {
    let urdf = hydromuscle_testbed::rig::THESIS_URDF.replace(
        r#"<limit lower="-0.030" upper="0.020""#,
        r#"<limit lower="-0.030" upper="0.010""#,
    );
    assert_ne!(
        urdf,
        hydromuscle_testbed::rig::THESIS_URDF,
        "the carriage limit moved in urdf/arm.urdf"
    );
    let end = |yoke: YokeModel| {
        let rig = Rig::from_strs(
            &urdf,
            std::path::Path::new("arm.urdf"),
            hydromuscle_testbed::rig::THESIS_SIDECAR,
            std::path::Path::new("muscles.toml"),
            RigOptions {
                load_mass: Some(2.27),
                initial_angle: Some(0.0),
                yoke,
                ..RigOptions::frictionless()
            },
        )
        .unwrap();
        let f = 2.0 * ReducedArm::from_rig(&rig).holding_tension();
        let mut tb =
            Testbed::new(rig, ConstantTension::recruited(f, 6, 2, 3, 0.1778).unwrap()).unwrap();
        tb.run(2500).unwrap();
        let r = tb.rig();
        eprintln!(
            "{yoke:?}: carriage {:.4} m, yoke error {:.2e} m",
            r.carriage_position(),
            r.yoke_error()
        );
        (r.arm_angle(), r.carriage_position())
    };
    let stop = (0.010 / 0.0356f64).asin();
    let (joint, analytic) = (end(YokeModel::Joint), end(YokeModel::Analytic));
    eprintln!(
        "stop {:.3} deg: joint {:.3} deg, analytic {:.3} deg",
        stop.to_degrees(),
        joint.0.to_degrees(),
        analytic.0.to_degrees()
    );
    // Both carriages reach their stop. The analytic one stops on it; the jointed one's
    // impulse-joint loop gives against the multibody's limit by up to the ~1 mm the
    // docs state (0.9 mm under twice the holding tension of the 6.6 N m arm).
    assert!(
        (analytic.1 - 0.010).abs() < 2e-4,
        "analytic rig's carriage at {} m",
        analytic.1
    );
    assert!(
        joint.1 > 0.010 - 2e-4 && joint.1 < 0.010 + 1e-3,
        "joint rig's carriage at {} m",
        joint.1
    );
    assert!(
        (analytic.0 - stop).abs() < 5e-3,
        "analytic rig at {} rad",
        analytic.0
    );
}

/// The elbow as an impulse revolute joint on the free arm (`ElbowJoint::Impulse`, issue
/// 15) against the multibody's reduced coordinate, with the URDF's damping and friction
/// and the analytic yoke: a lift under 110 % of the holding tension and a fall under 90 %
/// over 0.5 s, and the frictionless falling arm against the analytic pendulum within the
/// multibody's tolerances above. (Where it falls short, a held arm's creep and its stop,
/// is in `rig/elbow.rs`.) With the jointed yoke it is refused.
#[test]
fn impulse_elbow_follows_the_multibody_elbow() {
    for (theta0, frac) in [(-30.0, 1.1), (5.0, 0.9)] {
        let run = |elbow: ElbowJoint| {
            let mut tb = under_holding_tension(
                theta0,
                frac,
                RigOptions {
                    elbow,
                    ..RigOptions::default()
                },
            );
            assert_eq!(tb.rig().elbow_joint(), elbow);
            let mut trace = Vec::new();
            let mut pivot: f64 = 0.0;
            for _ in 0..500 {
                tb.step().unwrap();
                let r = tb.rig();
                pivot = pivot.max(r.pivot_error());
                trace.push((r.arm_angle(), r.arm_rate()));
            }
            (trace, pivot)
        };
        let (mb, _) = run(ElbowJoint::Multibody);
        let (imp, pivot) = run(ElbowJoint::Impulse);
        let (mut d_angle, mut d_rate): (f64, f64) = (0.0, 0.0);
        for (m, i) in mb.iter().zip(&imp) {
            d_angle = d_angle.max((m.0 - i.0).abs());
            d_rate = d_rate.max((m.1 - i.1).abs());
        }
        let moved = (mb[499].0 - f64::to_radians(theta0)).abs();
        eprintln!(
            "theta0 {theta0} frac {frac}: moved {:.2} deg, impulse vs multibody elbow max {d_angle:.2e} rad, rate {d_rate:.2e} rad/s, pivot {pivot:.1e} m",
            moved.to_degrees()
        );
        assert!(moved > 0.05, "the arm must move: {moved} rad");
        assert!(d_angle < 1e-4, "impulse vs multibody: {d_angle} rad");
        assert!(pivot < 1e-6, "pivot {pivot} m");
    }
    for elbow in [ElbowJoint::Multibody, ElbowJoint::Impulse] {
        let run = compare(
            4.54,
            5.0,
            0.9,
            1e-3,
            0.6,
            RigOptions {
                elbow,
                ..analytic()
            },
        );
        eprintln!("{elbow} elbow: falling arm {:.3e} rad", run.max_angle_error);
        assert!(run.max_angle_error < 1e-3, "{}", run.max_angle_error);
        assert!(run.max_energy_drift < 2e-3, "{}", run.max_energy_drift);
        assert!(run.max_pivot_error < 1e-6, "{}", run.max_pivot_error);
    }
    let e = Rig::thesis(RigOptions {
        yoke: YokeModel::Joint,
        elbow: ElbowJoint::Impulse,
        ..RigOptions::default()
    })
    .err()
    .expect("the jointed yoke with the impulse elbow is refused")
    .to_string();
    assert!(e.contains("elbow") && e.contains("analytic yoke"), "{e}");
}
