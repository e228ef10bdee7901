//! Statics of the chapter 2 silicone bundle on the arm rig, one test per claim of
//! Table 2.2 and sec 2.6.1, with the preset `silicone_bundle_force`.

use hydromuscle_models::physics::calibration::silicone_bundle_force;
use hydromuscle_models::physics::force::ForceBranch;
use hydromuscle_models::rig::recruitment_statics::{RecruitmentLevelStatics, RigLever};
use hydromuscle_models::units::{deg, psi};

/// Supply pressure of chapter 2, 827 kPa (120 psi).
fn p_supply() -> f64 {
    psi(120.0)
}
/// Upshift threshold, 90 % of supply (sec 2.5.4).
fn p_up() -> f64 {
    0.9 * p_supply()
}

fn bundle() -> (RecruitmentLevelStatics, RigLever) {
    let (g, f) = silicone_bundle_force().unwrap();
    (
        RecruitmentLevelStatics::new(g, f, 2).unwrap(),
        RigLever::thesis_arm().unwrap(),
    )
}

fn eps_at(b: &RecruitmentLevelStatics, lever: &RigLever, theta_deg: f64) -> f64 {
    lever.strain(b.geometry.l0, deg(theta_deg))
}

#[test]
fn preset_geometry_is_the_thesis() {
    let (g, _) = silicone_bundle_force().unwrap();
    assert!((g.r0 - 6.35e-3).abs() < 1e-12);
    assert!((g.l0 - 0.1778).abs() < 1e-12);
    assert!((g.alpha0.to_degrees() - 29.7).abs() < 1e-9);
}

#[test]
fn rig_strains_are_4_4_and_14_6_percent() {
    let (b, lever) = bundle();
    assert!((eps_at(&b, &lever, -25.0) - 0.044).abs() < 0.0005);
    assert!((eps_at(&b, &lever, 5.0) - 0.146).abs() < 0.0005);
}

#[test]
fn rig_tension_is_578_n_at_4_54_kg_and_1157_n_at_9_07_kg() {
    // The thesis's 578 N and 1157 N are 130 and 260 lbf rounded; m g L / R gives
    // 575 N and 1149 N (0.5 % and 0.7 % lower).
    // They are the load's part: the arm's own moment (preset arm_rig) adds M_a / R.
    let lever = RigLever::thesis_arm().unwrap();
    assert!((lever.load_tension(4.54) / 578.0 - 1.0).abs() < 0.01);
    assert!((lever.load_tension(9.07) / 1157.0 - 1.0).abs() < 0.01);
    let arm = lever.tension_for_load(0.0);
    assert!(arm > 0.0 && (lever.tension_for_load(4.54) - 578.0 - arm).abs() < 0.01 * 578.0);
}

#[test]
fn rl1_holds_2_27_kg_at_plus_5_deg_below_the_upshift_threshold() {
    let (b, lever) = bundle();
    let f = lever.tension_for_load(2.27);
    let p = b
        .pressure_to_hold(1, f, eps_at(&b, &lever, 5.0))
        .unwrap()
        .unwrap();
    assert!(p < p_up(), "RL1 needs {p} Pa");
}

#[test]
fn rl1_cannot_hold_4_54_kg_at_plus_5_deg_below_the_threshold() {
    let (b, lever) = bundle();
    let f = lever.tension_for_load(4.54);
    assert!(!b.holds(1, f, eps_at(&b, &lever, 5.0), p_up()).unwrap());
}

#[test]
fn rl1_holds_4_54_kg_over_the_lower_part_of_the_swing() {
    // Table 2.2: 27 % of the cycle in RL1 with 4.54 kg.
    let (b, lever) = bundle();
    let f = lever.tension_for_load(4.54);
    assert!(b.holds(1, f, eps_at(&b, &lever, -25.0), p_up()).unwrap());
    let reach: Vec<f64> = (-25..=5)
        .map(f64::from)
        .filter(|&th| b.holds(1, f, eps_at(&b, &lever, th), p_up()).unwrap())
        .collect();
    let top = reach.last().copied().unwrap();
    assert!(top > -25.0 && top < 5.0, "RL1 reaches {top} deg");
}

#[test]
fn rl2_holds_4_54_kg_at_plus_5_deg() {
    let (b, lever) = bundle();
    let f = lever.tension_for_load(4.54);
    assert!(b.holds(2, f, eps_at(&b, &lever, 5.0), p_up()).unwrap());
}

#[test]
fn rl2_cannot_hold_6_80_kg_at_plus_5_deg_but_can_at_minus_25_deg() {
    let (b, lever) = bundle();
    let f = lever.tension_for_load(6.80);
    assert!(!b.holds(2, f, eps_at(&b, &lever, 5.0), p_up()).unwrap());
    assert!(b.holds(2, f, eps_at(&b, &lever, -25.0), p_up()).unwrap());
}

#[test]
fn rl2_cannot_hold_9_07_kg_at_plus_5_deg_but_can_at_minus_25_deg() {
    // Table 2.2: 34 % of the cycle in RL2 with 9.07 kg.
    let (b, lever) = bundle();
    let f = lever.tension_for_load(9.07);
    assert!(!b.holds(2, f, eps_at(&b, &lever, 5.0), p_up()).unwrap());
    assert!(b.holds(2, f, eps_at(&b, &lever, -25.0), p_up()).unwrap());
}

#[test]
fn rl3_holds_9_07_kg_at_plus_5_deg_within_the_827_kpa_supply() {
    let (b, lever) = bundle();
    let f = lever.tension_for_load(9.07);
    let p = b
        .pressure_to_hold(3, f, eps_at(&b, &lever, 5.0))
        .unwrap()
        .unwrap();
    assert!(p <= p_supply(), "RL3 needs {p} Pa");
}

#[test]
fn shift_angles_of_4_54_kg_and_9_07_kg_coincide() {
    // sec 2.6.1: with 9.07 kg "the shift points occur at similar angles as the 4.54 kg
    // load case"; with 6.80 kg the RL2 -> RL3 shift is at a much higher angle.
    // Exactly so for the load's part of the tension (RL2 with twice the load is RL1
    // with the load); the arm's own moment (preset arm_rig, fitted) breaks that
    // symmetry: with it the calibrated rig shifts 5.5 deg apart (RL1 at 4.54 kg to
    // -18.2 deg, RL2 at 9.07 kg to -12.7 deg), a conflict between this sentence and the
    // fitted arm moment recorded in studies::rig_calibration's docs.
    let (b, lever) = bundle();
    let lever = lever.with_arm_moment(0.0);
    let top_angle = |level: usize, mass: f64| -> f64 {
        let f = lever.tension_for_load(mass);
        let mut th = -25.0;
        while th < 5.0
            && b.holds(level, f, eps_at(&b, &lever, th + 0.1), p_up())
                .unwrap()
        {
            th += 0.1;
        }
        th
    };
    let a10 = top_angle(1, 4.54);
    let a20 = top_angle(2, 9.07);
    let a15 = top_angle(2, 6.80);
    assert!((a10 - a20).abs() < 1.5, "{a10} vs {a20}");
    assert!(a15 > a10 + 5.0, "{a15} vs {a10}");
}

#[test]
fn minimum_levels_match_table_2_2_at_plus_5_deg() {
    let (b, lever) = bundle();
    let eps = eps_at(&b, &lever, 5.0);
    let expect = [(0.0, 1), (2.27, 1), (4.54, 2), (6.80, 3), (9.07, 3)];
    for (mass, level) in expect {
        let f = lever.tension_for_load(mass);
        let got = b.minimum_level(3, f, eps, p_up(), p_supply()).unwrap();
        assert_eq!(got, Some(level), "{mass} kg");
    }
}

#[test]
fn free_strain_at_965_kpa_is_the_same_for_every_level() {
    // Fig 2.5, 2.6: free strain effectively the same across levels (per fiber).
    let (b, _) = bundle();
    let p = psi(140.0);
    let zero_crossing = |level: usize| -> f64 {
        let (mut lo, mut hi) = (0.0, 0.5);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if b.tension(level, p, mid, ForceBranch::Contraction) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    };
    let e1 = zero_crossing(1);
    for level in 2..=3 {
        assert!((zero_crossing(level) - e1).abs() < 1e-9);
    }
    assert!((e1 - b.free_strain(p)).abs() < 1e-9);
    // Below the ideal 33.5 % and well past the rig's 14.6 %.
    assert!(e1 > 0.2 && e1 < b.geometry.max_strain(), "{e1}");
}

#[test]
fn blocked_force_scales_with_recruitment_level_and_extension_lies_above() {
    let (b, _) = bundle();
    let p = psi(140.0);
    let f1 = b.tension(1, p, 0.0, ForceBranch::Contraction);
    assert!((b.tension(3, p, 0.0, ForceBranch::Contraction) - 3.0 * f1).abs() < 1e-9 * f1);
    for &eps in &[0.0, 0.05, 0.1, 0.2] {
        for level in 1..=3 {
            let c = b.tension(level, p, eps, ForceBranch::Contraction);
            let e = b.tension(level, p, eps, ForceBranch::Extension);
            assert!(e > c, "level {level} eps {eps}");
        }
    }
    // Hysteresis loop width (N) grows with the number of active fibers (Fig 2.5).
    let width = |level| {
        b.tension(level, p, 0.1, ForceBranch::Extension)
            - b.tension(level, p, 0.1, ForceBranch::Contraction)
    };
    assert!(width(3) > width(2) && width(2) > width(1));
}

#[test]
fn bad_inputs_are_errors() {
    let (b, _) = bundle();
    assert!(b.pressure_to_hold(0, 100.0, 0.1).is_err());
    assert!(b.pressure_to_hold(1, -1.0, 0.1).is_err());
    assert!(b.pressure_to_hold(1, 100.0, f64::NAN).is_err());
    assert!(b.minimum_level(3, 100.0, 0.1, 9e5, 8e5).is_err());
    assert_eq!(b.pressure_to_hold(1, 100.0, 0.4).unwrap(), None);
}

#[test]
fn fiber_maximum_hysteresis_at_965_kpa_is_8_2_percent_fso_as_documented() {
    use hydromuscle_models::studies::quasi_static::{QuasiStaticMuscle, SlackSwelling};
    let (g, f) = silicone_bundle_force().unwrap();
    let m = QuasiStaticMuscle::new(g, f, SlackSwelling::none()).unwrap();
    let h = m.max_hysteresis(psi(140.0)).unwrap().fraction_fso;
    assert!((h - 0.082).abs() < 0.001, "{h}");
}
