//! The one calibration of the rig's unstated parameters (`studies::rig_calibration`):
//! the presets hold the fitted set (the arm's own moment in `arm_rig`, the contraction
//! branch's constants in `silicone_bundle_force`), they measure what their sources say,
//! and the stated rule's cost does not fall when any one number moves off it alone to
//! another set the rule admits (a local minimum along each axis of the constrained
//! problem: the SEM average within 0.5 point of 39 %). What the set predicts beyond its targets (the VR
//! average, VR vs SEM per load) is the report's.

use hydromuscle_models::physics::arm::ArmParams;
use hydromuscle_models::studies::rig_calibration::{
    LOADS, RigCalibration, SEM_AVERAGE, SEM_TOLERANCE, TABLE_2_2, evaluate,
};

/// The presets' calibration, with the numbers their `source` strings quote.
#[test]
fn presets_hold_the_fitted_calibration_and_it_measures_what_the_sources_say() {
    let c = RigCalibration::from_presets().unwrap();
    c.validate().unwrap();
    let arm = ArmParams::rig(0.0).unwrap();
    assert!((arm.arm_moment() - c.arm_moment).abs() < 1e-12);
    assert!((c.arm_moment - 6.608).abs() < 5e-3, "{c:?}");
    let r = evaluate(&c).unwrap();
    eprintln!(
        "SEM {:?} avg {:.1}, VR {:?} avg {:.1}, capacity {:.3}, free strain {:.3}, 102 kg {:.2}",
        r.sem_efficiency,
        r.sem_average(),
        r.vr_efficiency,
        r.vr_average(),
        r.capacity_ratio,
        r.free_strain_965_kpa,
        r.vertical_lift_ratio
    );
    // the SEM average is the one fitted average, at its value: the rule admits it
    assert!(
        r.admissible() && (r.sem_average() - SEM_AVERAGE).abs() <= SEM_TOLERANCE,
        "{}",
        r.sem_average()
    );
    // Fig 2.10 (b)'s 102 kg vertical lift is a check the calibration must pass
    assert!(r.vertical_lift_ratio >= 1.0, "{}", r.vertical_lift_ratio);
    // Table 2.2's zero cells where the thesis's pattern is structural: RL1 only at 0 kg,
    // no RL3 up to 4.54 kg, no RL1 at 6.80 and 9.07 kg (2.27 kg's RL2 cell is not
    // structural: it is where Table 2.2 and the 39 % pull apart, the fit's residual,
    // module docs of rig_calibration)
    for ((load, got), want) in LOADS.iter().zip(&r.time_in_level).zip(&TABLE_2_2) {
        for (level, (g, w)) in got.iter().zip(want).enumerate() {
            if *w == 0.0 && !(*load == 2.27 && level == 1) {
                assert!(*g < 10.0, "{load} kg RL{}: {got:?}", level + 1);
            }
        }
    }
}

/// A local minimum of the rule along each axis (not the unconstrained fit's minimum:
/// that set's SEM average leaves the rule's 0.5 point, `rig_calibration` docs): moving
/// any one of the four numbers by a small step either way gives a set the rule rejects
/// or one that does not lower the cost (within 2 %: the lifts' shift timing makes the
/// cost slightly rough).
#[test]
fn the_preset_calibration_is_a_local_minimum_along_each_number() {
    let c = RigCalibration::from_presets().unwrap();
    let base = evaluate(&c).unwrap().cost();
    for (name, step) in [
        ("arm_moment", 0.1),
        ("kappa_f", 0.005),
        ("a_kappa_eps", 0.03),
        ("b_kappa_eps", 0.01e-5),
    ] {
        for sign in [-1.0, 1.0] {
            let mut m = c;
            match name {
                "arm_moment" => m.arm_moment += sign * step,
                "kappa_f" => m.kappa_f = (m.kappa_f + sign * step).min(0.999),
                "a_kappa_eps" => m.a_kappa_eps += sign * step,
                _ => m.b_kappa_eps += sign * step,
            }
            let cost = evaluate(&m)
                .ok()
                .filter(|r| r.admissible())
                .map_or(f64::INFINITY, |r| r.cost());
            eprintln!("{name} {sign:+}: cost {cost:.3} (preset {base:.3}; inf: rejected)");
            assert!(cost >= 0.98 * base, "{name} {sign:+}: {cost} < {base}");
        }
    }
}

/// Bad input: a calibration outside its bounds is an error naming the value.
#[test]
fn out_of_bounds_calibration_is_an_error_naming_it() {
    let mut c = RigCalibration::from_presets().unwrap();
    c.kappa_f = 1.2;
    let e = c.validate().unwrap_err().to_string();
    assert!(e.contains("kappa_f"), "{e}");
    let mut c = RigCalibration::from_presets().unwrap();
    c.arm_moment = -1.0;
    let e = c.validate().unwrap_err().to_string();
    assert!(e.contains("arm_moment"), "{e}");
}
