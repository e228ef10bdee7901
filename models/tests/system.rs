//! The `System`'s contract (`models/src/system.rs`): integral action and energy
//! consistency of the closed loop with the built-in arm, clone / serialize determinism,
//! input validation, communication steps, the external plant. The thesis's closed-loop
//! claims are in `thesis_ch2_lift.rs` and `thesis_ch3_closed_loop.rs`. Simulated times
//! are kept short; run with `--release` for speed.

mod common;

use common::run;
use hydromuscle_models::control::ControllerKind;
use hydromuscle_models::recruitment::RecruitmentParams;
use hydromuscle_models::reference::{ReferenceParams, SineReference};
use hydromuscle_models::system::{ExternalInputs, PlantMode, System, SystemParams};
use hydromuscle_models::units::deg;

/// PI (integral action) removes the steady-state error on the built-in arm: after
/// settling at a constant reference the error is below the encoder resolution
/// (2500 counts/rev, sec 2.5.1: 0.144 deg).
#[test]
fn pi_removes_steady_state_error_on_the_built_in_arm() {
    let p = SystemParams::chapter3(
        ControllerKind::Pi,
        ReferenceParams::Constant { angle: deg(-3.0) },
    )
    .unwrap();
    let mut s = System::new(p).unwrap();
    run(&mut s, 8.0, |_| {});
    let mut worst: f64 = 0.0;
    run(&mut s, 1.0, |s| {
        worst = worst.max((s.arm().angle() - deg(-3.0)).abs())
    });
    eprintln!("steady-state error {} deg", worst.to_degrees());
    assert!(worst < deg(0.01), "error {} deg", worst.to_degrees());
    assert!(s.controller().integral().abs() > 0.0);
}

fn bit_equal(a: &System, b: &System) {
    let (oa, ob) = (a.outputs(), b.outputs());
    assert_eq!(format!("{oa:?}"), format!("{ob:?}"));
    assert_eq!(oa.angle.to_bits(), ob.angle.to_bits());
    for (x, y) in oa.unit_pressure.iter().zip(&ob.unit_pressure) {
        assert_eq!(x.to_bits(), y.to_bits());
    }
}

/// Restoring a clone (or a serialized copy) and redoing the steps gives bit-identical
/// outputs: what the FMU's get/set/serialize state relies on.
#[test]
fn clone_and_serde_restore_are_bit_identical() {
    let p = SystemParams::chapter2_lift(4.54, RecruitmentParams::thesis_variable(3)).unwrap();
    let mut s = System::new(p).unwrap();
    run(&mut s, 1.3, |_| {});
    let saved = s.clone();
    let json = serde_json::to_string(&s).unwrap();
    run(&mut s, 0.7, |_| {});
    let mut restored = saved.clone();
    run(&mut restored, 0.7, |_| {});
    bit_equal(&s, &restored);
    let mut de: System = serde_json::from_str(&json).unwrap();
    run(&mut de, 0.7, |_| {});
    bit_equal(&s, &de);
}

/// Any communication step works; the controller samples at its own 1 ms instants, so
/// results converge with the communication step (0.25 ms vs 1 ms vs 0.7 ms).
#[test]
fn communication_step_does_not_change_the_controller_schedule() {
    let p = SystemParams::chapter3(
        ControllerKind::PiFeedforward,
        ReferenceParams::Sine(SineReference::chapter3_tracking(deg(0.0), 0.5)),
    )
    .unwrap();
    let mut angles = Vec::new();
    for h in [1e-3f64, 0.25e-3, 0.7e-3] {
        let mut s = System::new(p.clone()).unwrap();
        while s.time() < 3.0 - 1e-9 {
            let step = h.min(3.0 - s.time()).max(1e-5);
            s.advance(step).unwrap();
        }
        assert!((s.time() - 3.0).abs() < 1e-9);
        angles.push(s.arm().angle());
    }
    eprintln!("angle at 3 s: {angles:?}");
    assert!((angles[0] - angles[1]).abs() < deg(0.05));
    assert!((angles[0] - angles[2]).abs() < deg(0.05));
}

#[test]
fn invalid_inputs_are_errors_naming_the_input() {
    let p = SystemParams::chapter3(ControllerKind::Pi, ReferenceParams::External).unwrap();
    let mut s = System::new(p).unwrap();
    let good = ExternalInputs {
        angle: 0.0,
        angular_rate: 0.0,
        chords: &[],
        chord_rates: &[],
        reference_angle: 0.0,
        reference_rate: 0.0,
    };
    s.set_inputs(&good).unwrap();
    let e = s
        .set_inputs(&ExternalInputs {
            angle: f64::NAN,
            ..good
        })
        .unwrap_err();
    assert!(e.to_string().contains("`angle`"), "{e}");
    let e = s
        .set_inputs(&ExternalInputs {
            reference_rate: f64::INFINITY,
            ..good
        })
        .unwrap_err();
    assert!(e.to_string().contains("reference_rate"), "{e}");
    let chords = [0.17; 6];
    let bad = [0.17, 0.17, f64::NAN, 0.17, 0.17, 0.17];
    let e = s
        .set_inputs(&ExternalInputs {
            chords: &bad,
            chord_rates: &chords,
            ..good
        })
        .unwrap_err();
    assert!(e.to_string().contains("chords[2]"), "{e}");
    let e = s
        .set_inputs(&ExternalInputs {
            chords: &chords[..5],
            chord_rates: &chords[..5],
            ..good
        })
        .unwrap_err();
    assert!(e.to_string().contains("chords"), "{e}");
    assert!(s.advance(f64::NAN).unwrap_err().to_string().contains("`h`"));
    assert!(s.advance(1e-7).is_err());
    let mut p = SystemParams::chapter3(ControllerKind::Pi, ReferenceParams::External).unwrap();
    p.control_period = 0.0;
    assert!(
        System::new(p)
            .unwrap_err()
            .to_string()
            .contains("control_period")
    );
}

/// External plant: angle (and chords from it, Eq 3.2) come from outside; holding the
/// arm still, the bundle's tension rises with the controller's pressure and it does no
/// mechanical work.
#[test]
fn external_plant_uses_the_given_angle_and_chords() {
    let mut p = SystemParams::chapter3(ControllerKind::Pi, ReferenceParams::External).unwrap();
    p.plant = PlantMode::External;
    let mut s = System::new(p.clone()).unwrap();
    let inp = ExternalInputs {
        angle: deg(-10.0),
        angular_rate: 0.0,
        chords: &[],
        chord_rates: &[],
        reference_angle: deg(-5.0),
        reference_rate: 0.0,
    };
    s.set_inputs(&inp).unwrap();
    run(&mut s, 0.5, |_| {});
    let o = s.outputs();
    let chord = p.bundle.geometry.l0 - p.arm.stroke(deg(-10.0));
    assert!(o.fiber_chord.iter().all(|&c| (c - chord).abs() < 1e-12));
    assert_eq!(o.angle, deg(-10.0));
    assert!(o.control.command > 0.0, "error +5 deg: the valve opens");
    assert!(
        o.total_tension > 100.0,
        "pressure builds: {} N",
        o.total_tension
    );
    assert!(o.mechanical_power.abs() < 1e-9);
    // Explicit chords equal to those derived from the angle give the same result.
    let mut s2 = System::new(p).unwrap();
    let c = [chord; 6];
    let r = [0.0; 6];
    s2.set_inputs(&ExternalInputs {
        chords: &c,
        chord_rates: &r,
        ..inp
    })
    .unwrap();
    run(&mut s2, 0.5, |_| {});
    assert_eq!(
        s2.outputs().total_tension.to_bits(),
        o.total_tension.to_bits()
    );
}

/// The FMU keeps instances on separate threads and saves state by clone.
#[test]
fn system_is_send_sync_and_clone() {
    fn check<T: Send + Sync + Clone + serde::Serialize + serde::de::DeserializeOwned>() {}
    check::<System>();
    check::<SystemParams>();
}

/// Energy consistency of the arm-bundle coupling over a lift: the work the tendon does on
/// the arm equals the bundle's mechanical work in its ledger (the staggered coupling
/// neither creates nor loses energy beyond a small discretisation error), the
/// arm's energy balance closes, and the bundle's ledger closes.
#[test]
fn arm_bundle_coupling_conserves_energy_over_a_lift() {
    let p = SystemParams::chapter2_lift(4.54, RecruitmentParams::Sem).unwrap();
    let s = lift_energy_balance(p, 12.0);
    assert_eq!(
        s.bundle().ledger().unit_relief_volume,
        0.0,
        "no relief valves"
    );
}

/// The same balances while the unit lines' relief valves open (150 psi, the estimate
/// of silicone_bundle.toml; variable recruitment with the simulated gains, whose stiff
/// loop catches the falling arm on closed valves): the relief flow is booked as a
/// throttling loss from the unit pressure to tank and everything still closes.
#[test]
fn arm_bundle_coupling_conserves_energy_with_the_relief_valves_open() {
    let mut p = SystemParams::chapter2_lift(4.54, RecruitmentParams::thesis_variable(3)).unwrap();
    p.bundle.valve.relief_pressure = 150.0 * 6894.757;
    let s = lift_energy_balance(p, 16.0);
    let l = s.bundle().ledger();
    eprintln!(
        "relief: {:.3e} m^3, {:.3} J of {:.3} J throttling",
        l.unit_relief_volume, l.unit_relief_loss, l.throttling_loss
    );
    assert!(
        l.unit_relief_volume > 0.0 && l.unit_relief_loss > 0.0,
        "it opens"
    );
    assert!(l.unit_relief_loss < l.throttling_loss);
}

/// Runs a lift of `seconds` and checks the arm's and the bundle's energy balances.
fn lift_energy_balance(p: SystemParams, seconds: f64) -> System {
    let mut s = System::new(p).unwrap();
    let e0 = s.arm().mechanical_energy();
    run(&mut s, seconds, |_| {});
    let arm = s.arm();
    let l = s.bundle().ledger();
    let scale = l.positive_work;
    eprintln!(
        "tendon work on arm {:.3} J, bundle mechanical work {:.3} J, positive work {:.3} J, ledger closure {:.2e}",
        arm.tendon_work(),
        l.mechanical_work,
        l.positive_work,
        l.relative_closure_error()
    );
    assert!((arm.tendon_work() - l.mechanical_work).abs() < 0.02 * scale);
    let arm_balance = arm.mechanical_energy() - e0 - arm.tendon_work() + arm.dissipated_energy();
    assert!(
        arm_balance.abs() < 0.01 * scale,
        "arm balance {arm_balance} J"
    );
    assert!(l.relative_closure_error().abs() < 0.01);
    s
}
