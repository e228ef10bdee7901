//! The reduced arm (Eq 3.2, sec 2.6.1, 3.2): statics against the thesis's tensions,
//! dynamics against the analytic solution and an energy balance.

use hydromuscle_models::physics::arm::{Arm, ArmParams};
use hydromuscle_models::units::{N_PER_LBF, deg};

#[test]
fn holding_tension_matches_the_thesis_578_n_and_1157_n_within_1_percent() {
    // sec 3.2: 4.54 kg -> "approximately 578 N (130 lbf)"; sec 2.6.1: 9.07 kg -> 1157 N
    // (260 lbf).
    for (m, f_thesis) in [(4.54, 130.0 * N_PER_LBF), (9.07, 260.0 * N_PER_LBF)] {
        let p = ArmParams::rig(m).unwrap();
        // the load's part is the thesis's number; the arm's own moment adds M_a / R
        let f_load = p.load_holding_tension();
        assert!(
            (f_load / f_thesis - 1.0).abs() < 0.01,
            "{m} kg: {f_load} N vs {f_thesis} N"
        );
        let f = p.holding_tension();
        assert!((f - f_load - p.arm_moment() / p.lever_arm).abs() < 1e-9);
        // ... at every angle of the operating range: the tendon and the load torques
        // share the cos(theta) moment arm.
        for a in [-25.0, -10.0, 0.0, 5.0] {
            let th = deg(a);
            assert!((p.tendon_torque(f, th) - p.gravity_torque(th)).abs() < 1e-9);
        }
    }
}

#[test]
fn stroke_spans_the_thesis_4_4_to_14_6_percent_strain() {
    // sec 2.6.1: -25 deg .. +5 deg is 4.4 % .. 14.6 % strain of l0 = 17.78 cm.
    let p = ArmParams::rig(4.54).unwrap();
    let l0 = 0.1778;
    assert!((p.stroke(deg(-25.0)) / l0 - 0.044).abs() < 0.001);
    assert!((p.stroke(deg(5.0)) / l0 - 0.146).abs() < 0.001);
    assert_eq!(p.stroke(p.theta0), 0.0);
    assert!((p.angle_at_stroke(p.stroke(deg(3.0))) - deg(3.0)).abs() < 1e-12);
}

#[test]
fn static_hold_stays_put_at_the_holding_tension() {
    for m in [4.54, 9.07] {
        let p = ArmParams::rig(m).unwrap();
        let f = p.holding_tension();
        let mut arm = Arm::new(p).unwrap();
        arm.set_state(deg(-10.0), 0.0).unwrap();
        for _ in 0..5000 {
            arm.step(1e-3, f).unwrap();
        }
        assert!((arm.angle() - deg(-10.0)).abs() < 1e-9, "{}", arm.angle());
        // 3 % less tension: the load overcomes the joint friction and the arm falls.
        let mut arm2 = Arm::new(ArmParams::rig(m).unwrap()).unwrap();
        arm2.set_state(deg(-10.0), 0.0).unwrap();
        for _ in 0..500 {
            arm2.step(1e-3, 0.97 * f).unwrap();
        }
        assert!(arm2.angle() < deg(-11.0), "{}", arm2.angle().to_degrees());
    }
}

fn frictionless(m: f64) -> ArmParams {
    let mut p = ArmParams::rig(m).unwrap();
    p.viscous_damping = 0.0;
    p.coulomb_friction = 0.0;
    p.stop_damping = 0.0;
    p
}

/// Constant tension 20 % above holding: `I w^2 / 2 = (F R - m g L)(sin th - sin th_1)`.
#[test]
fn constant_tension_follows_the_analytic_solution() {
    let p = frictionless(4.54);
    let f = 1.2 * p.holding_tension();
    let net = f * p.lever_arm - p.unbalanced_moment();
    let th1 = deg(-25.0);
    for dt in [1e-3, 1e-4] {
        let mut arm = Arm::new(p.clone()).unwrap();
        arm.set_state(th1, 0.0).unwrap();
        while arm.angle() < deg(5.0) {
            arm.step(dt, f).unwrap();
        }
        let th = arm.angle();
        let w_exact = (2.0 * net * (th.sin() - th1.sin()) / p.total_inertia()).sqrt();
        let rel = (arm.rate() / w_exact - 1.0).abs();
        assert!(rel < 2e-3, "dt {dt}: rate {} vs {w_exact}", arm.rate());
    }
}

/// No spurious energy gain: without dissipation the mechanical energy changes only by
/// the tendon's work (bounded symplectic error, no drift) over many bounces off the
/// upper stop; with friction, the dissipated energy closes the balance.
#[test]
fn energy_balance_closes_and_does_not_drift() {
    let p = frictionless(4.54);
    let f = 1.05 * p.holding_tension();
    let mut arm = Arm::new(p).unwrap();
    arm.set_state(deg(-20.0), 0.0).unwrap();
    let e0 = arm.mechanical_energy();
    let scale = 1.05 * arm.params().holding_tension() * arm.params().lever_arm; // J per rad
    let mut worst: f64 = 0.0;
    let mut highest: f64 = -1.0;
    for k in 0..20_000 {
        arm.step(1e-3, f).unwrap();
        highest = highest.max(arm.angle());
        let imbalance = arm.mechanical_energy() - e0 - arm.tendon_work();
        worst = worst.max(imbalance.abs());
        if k == 19_999 {
            assert!(imbalance.abs() < 1e-3 * scale, "final {imbalance}");
        }
    }
    assert!(worst < 5e-3 * scale, "worst imbalance {worst} J");
    assert!(
        highest > arm.params().upper_stop,
        "bounces off the upper stop"
    );

    let mut arm = Arm::new(ArmParams::rig(4.54).unwrap()).unwrap();
    arm.set_state(deg(-20.0), 0.0).unwrap();
    let f = 1.1 * arm.params().holding_tension();
    let e0 = arm.mechanical_energy();
    for _ in 0..5000 {
        arm.step(1e-3, f).unwrap();
    }
    let imbalance = arm.mechanical_energy() - e0 - arm.tendon_work() + arm.dissipated_energy();
    assert!(arm.dissipated_energy() > 0.0);
    assert!(imbalance.abs() < 2e-3 * scale, "{imbalance}");
}

#[test]
fn rests_on_the_lower_stop_without_tension() {
    let mut arm = Arm::new(ArmParams::rig(9.07).unwrap()).unwrap();
    for _ in 0..3000 {
        arm.step(1e-3, 0.0).unwrap();
    }
    let p = arm.params();
    let pen = p.gravity_torque(p.lower_stop) / p.stop_stiffness;
    assert!((arm.angle() - (p.lower_stop - pen)).abs() < 1e-5);
    assert!(arm.rate().abs() < 1e-4);
}

#[test]
fn invalid_arm_input_names_the_value() {
    let mut p = ArmParams::rig(4.54).unwrap();
    p.lever_arm = -1.0;
    assert!(
        p.validate()
            .unwrap_err()
            .to_string()
            .contains("arm.lever_arm")
    );
    let mut arm = Arm::new(ArmParams::rig(4.54).unwrap()).unwrap();
    let e = arm.step(1e-3, f64::NAN).unwrap_err().to_string();
    assert!(e.contains("arm.tension"), "{e}");
    assert!(ArmParams::rig(-1.0).is_err());
}

/// `Arm::step_with_ends` hands out the trigonometry its integrator took (`sin_cos` per
/// substep), which the system uses for the stroke of Eq 3.2 and its rate instead of
/// evaluating them again: they must be `sin` and `cos` of the step's end angles bit for
/// bit, or the chords would move by the last bit (also over a stop, in contact substeps).
#[test]
fn step_ends_are_the_sine_and_cosine_of_the_angles() {
    let p = ArmParams::rig(4.54).unwrap();
    let mut arm = Arm::new(p.clone()).unwrap();
    let hold = p.holding_tension();
    let mut on_stop = 0;
    for k in 0..3000 {
        // pull hard enough to drive the arm onto its upper stop, then let it fall
        let tension = if k < 1500 { 3.0 * hold } else { 0.2 * hold };
        let before = arm.angle();
        let ends = arm.step_with_ends(1e-3, tension).unwrap();
        assert_eq!(ends.sin_start.to_bits(), before.sin().to_bits(), "step {k}");
        assert_eq!(
            ends.sin_end.to_bits(),
            arm.angle().sin().to_bits(),
            "step {k}"
        );
        assert_eq!(
            ends.cos_end.to_bits(),
            arm.angle().cos().to_bits(),
            "step {k}"
        );
        assert_eq!(
            p.stroke_rate(arm.angle(), arm.rate()).to_bits(),
            (p.lever_arm * ends.cos_end * arm.rate()).to_bits()
        );
        on_stop += usize::from(arm.angle() > p.upper_stop || arm.angle() < p.lower_stop);
    }
    assert!(on_stop > 10, "the arm reached a stop in {on_stop} steps");
}
