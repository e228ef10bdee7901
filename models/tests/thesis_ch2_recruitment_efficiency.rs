//! The quasi-static variable-recruitment studies of chapter 2 with the calibrated
//! silicone bundle: Fig 2.10 (Eq 2.16-2.18) and the simple model of sec 2.6.2
//! (Eq 2.21, Fig 2.16). The thesis gives these as curves, so the tests check their shape
//! and the exact ratios the thesis derives (VR = 3x SEM in RL1, 1.5x in RL2, equal in RL3).

use hydromuscle_models::physics::calibration::silicone_bundle_force;
use hydromuscle_models::rig::recruitment_statics::{RecruitmentLevelStatics, RigLever};
use hydromuscle_models::studies::recruitment_efficiency::{
    Actuation, LiftEfficiency, RecruitmentStudy,
};
use hydromuscle_models::units::{deg, psi};

fn study(threshold_fraction: f64) -> RecruitmentStudy {
    let (g, f) = silicone_bundle_force().unwrap();
    let statics = RecruitmentLevelStatics::new(g, f, 2).unwrap();
    RecruitmentStudy::new(statics, 3, psi(120.0), threshold_fraction).unwrap()
}

fn loads_0_to_204_kg() -> Vec<f64> {
    (0..=102).map(|k| 2.0 * f64::from(k)).collect()
}

fn pairs(
    s: &RecruitmentStudy,
    masses: &[f64],
) -> Vec<(f64, Option<LiftEfficiency>, Option<LiftEfficiency>)> {
    let vr = s
        .efficiency_vs_load(masses, 0.05, Actuation::VariableRecruitment)
        .unwrap();
    let sem = s
        .efficiency_vs_load(masses, 0.05, Actuation::SingleEquivalentMuscle)
        .unwrap();
    masses
        .iter()
        .zip(vr)
        .zip(sem)
        .map(|((&m, v), s)| (m, v, s))
        .collect()
}

#[test]
fn fig_2_10a_full_bundle_lifts_204_kg_to_5_percent_at_827_kpa() {
    // The study's load axis ends at 204 kg (450 lb).
    let s = study(1.0);
    let r = s
        .vertical_lift(204.0, 0.0, 0.05, Actuation::SingleEquivalentMuscle)
        .unwrap()
        .expect("204 kg within the bundle's capacity");
    assert_eq!(r.level, 3);
    assert!(r.pressure <= psi(120.0));
}

#[test]
fn fig_2_10a_variable_recruitment_is_3x_1_5x_1x_sem_per_level() {
    let s = study(1.0);
    let mut seen = [false; 3];
    for (m, vr, sem) in pairs(&s, &loads_0_to_204_kg()) {
        let (Some(vr), Some(sem)) = (vr, sem) else {
            continue;
        };
        if m == 0.0 {
            continue;
        }
        seen[vr.level - 1] = true;
        let ratio = vr.efficiency / sem.efficiency;
        let want = 3.0 / vr.level as f64;
        assert!((ratio - want).abs() < 1e-9, "{m} kg: ratio {ratio}");
        assert!(vr.efficiency >= sem.efficiency);
    }
    assert_eq!(seen, [true, true, true], "all three levels on the path");
}

#[test]
fn fig_2_10a_levels_rise_with_load_and_efficiency_is_a_sawtooth() {
    let s = study(1.0);
    let rows = pairs(&s, &loads_0_to_204_kg());
    let mut last_level = 1;
    let mut last_eta = 0.0;
    let mut drops = 0;
    for (m, vr, _) in &rows {
        let Some(vr) = vr else { continue };
        assert!(vr.efficiency >= 0.0 && vr.efficiency < 1.0, "{m} kg");
        assert!(vr.level >= last_level, "level falls at {m} kg");
        if vr.level > last_level {
            assert!(
                vr.efficiency < last_eta,
                "upshift at {m} kg must cost efficiency"
            );
            drops += 1;
        } else {
            assert!(
                vr.efficiency >= last_eta,
                "within a level efficiency rises with load"
            );
        }
        last_level = vr.level;
        last_eta = vr.efficiency;
    }
    assert_eq!(drops, 2);
    // At the highest loads variable recruitment converges to the SEM.
    let (_, vr, sem) = rows.last().unwrap();
    let (vr, sem) = (vr.as_ref().unwrap(), sem.as_ref().unwrap());
    assert_eq!(vr.level, 3);
    assert!((vr.efficiency - sem.efficiency).abs() < 1e-12);
}

#[test]
fn fig_2_10b_lower_strains_are_more_efficient_at_80_kg() {
    // Caption of Fig 2.10 (b): 80 kg (the text says 102 kg, checked below).
    let s = study(1.0);
    let strains: Vec<f64> = (1..=50).map(|k| 0.005 * f64::from(k)).collect();
    let vr = s
        .efficiency_vs_strain(80.0, &strains, Actuation::VariableRecruitment)
        .unwrap();
    let sem = s
        .efficiency_vs_strain(80.0, &strains, Actuation::SingleEquivalentMuscle)
        .unwrap();
    let mut best = [0.0_f64; 3];
    let mut last_level = 1;
    for (v, m) in vr.iter().zip(&sem) {
        let (Some(v), Some(m)) = (v, m) else { continue };
        assert!(v.level >= last_level);
        last_level = v.level;
        best[v.level - 1] = best[v.level - 1].max(v.efficiency);
        assert!(v.efficiency >= m.efficiency - 1e-15);
    }
    assert!(best[0] > best[1] && best[1] > best[2], "{best:?}");
    // The text's 102 kg: with the calibrated force constants (studies::rig_calibration)
    // one motor unit holds it at the lowest strains too.
    assert!(
        s.lift_at_level(1, 102.0 * 9.806_65, 0.0, 0.01, 1.0)
            .unwrap()
            .is_some(),
        "one unit's blocked force at 827 kPa holds 102 kg"
    );
}

#[test]
fn sec_2_6_2_simple_model_levels_and_ratios() {
    // Table 2.2 levels at +5 deg with the 90 % threshold; VR/SEM = 3, 1.5, 1.
    let s = study(0.9);
    let lever = RigLever::thesis_arm().unwrap();
    let (th1, th2) = (deg(-25.0), deg(5.0));
    let want = [(2.27, 1), (4.54, 2), (6.80, 3), (9.07, 3)];
    for (mass, level) in want {
        let vr = s
            .arm_lift(&lever, mass, th1, th2, Actuation::VariableRecruitment)
            .unwrap()
            .unwrap();
        let sem = s
            .arm_lift(&lever, mass, th1, th2, Actuation::SingleEquivalentMuscle)
            .unwrap()
            .unwrap();
        assert_eq!(vr.level, level, "{mass} kg");
        assert_eq!(sem.level, 3);
        let ratio = vr.efficiency / sem.efficiency;
        assert!(
            (ratio - 3.0 / level as f64).abs() < 1e-9,
            "{mass} kg: {ratio}"
        );
        assert!(vr.efficiency > 0.0 && vr.efficiency < 1.0);
        // Eq 2.21 equals Eq 2.17 here: F R (sin th2 - sin th1) = F l0 (eps2 - eps1).
        let l0 = s.statics.geometry.l0;
        let w17 =
            lever.tension_for_load(mass) * l0 * (lever.strain(l0, th2) - lever.strain(l0, th1));
        assert!((vr.work - w17).abs() < 1e-9 * w17);
    }
    let zero = s
        .arm_lift(&lever, 0.0, th1, th2, Actuation::VariableRecruitment)
        .unwrap()
        .unwrap();
    // With no load the bundle still lifts the arm's own weight (sec 2.6.2: "the robot
    // arm and load"; preset arm_rig): RL1, the same 3x over the SEM.
    let zero_sem = s
        .arm_lift(&lever, 0.0, th1, th2, Actuation::SingleEquivalentMuscle)
        .unwrap()
        .unwrap();
    assert_eq!(zero.level, 1);
    assert!(zero.efficiency > 0.0 && zero.efficiency < 1.0, "{zero:?}");
    assert!((zero.efficiency / zero_sem.efficiency - 3.0).abs() < 1e-9);
}

#[test]
fn bad_lifts_are_errors() {
    let s = study(1.0);
    assert!(
        s.vertical_lift(10.0, 0.1, 0.05, Actuation::VariableRecruitment)
            .is_err()
    );
    assert!(
        s.vertical_lift(-1.0, 0.0, 0.05, Actuation::VariableRecruitment)
            .is_err()
    );
    assert!(
        s.vertical_lift(10.0, 0.0, 0.5, Actuation::VariableRecruitment)
            .is_err()
    );
    assert!(s.lift_at_level(4, 10.0, 0.0, 0.05, 1.0).is_err());
    assert!(
        s.efficiency_vs_load(&[f64::NAN], 0.05, Actuation::VariableRecruitment)
            .is_err()
    );
    let (g, f) = silicone_bundle_force().unwrap();
    let st = RecruitmentLevelStatics::new(g, f, 2).unwrap();
    assert!(RecruitmentStudy::new(st.clone(), 0, 8e5, 0.9).is_err());
    assert!(RecruitmentStudy::new(st, 3, 8e5, 1.2).is_err());
}

/// The refill-aware simple model: a cyclic lift that releases a motor unit at the bottom
/// of its stroke refills it from its vented volume every cycle, 2 fibers' volume change
/// at the -25 deg strain (4.4 %, sec 2.6.1) per released unit, about 9.4 mL; a lift that
/// keeps one level (RL1 at 0 kg, the SEM) refills nothing, and the refill only lowers
/// the efficiency.
#[test]
fn released_units_cost_their_refill_volume_every_cycle() {
    let s = study(0.9);
    let lever = RigLever::thesis_arm().unwrap();
    let g = &s.statics.geometry;
    let (lo, hi) = (deg(-25.0), deg(5.0));
    let (e1, e2) = (lever.strain(g.l0, lo), lever.strain(g.l0, hi));
    assert!((e1 - 0.044).abs() < 0.002, "{e1}");
    let unit = 2.0 * (g.volume(e1) - g.volume(0.0));
    assert!((9.0e-6..9.8e-6).contains(&unit), "{unit}");
    let mut released_somewhere = false;
    for m in [0.0, 2.27, 4.54, 6.80, 9.07] {
        let refill = s
            .cycle_refill_volume(lever.tension_for_load(m), e1, e2)
            .unwrap();
        let k = refill / unit;
        assert!(
            (k - k.round()).abs() < 1e-9 && (0.0..=2.0).contains(&k),
            "{m} kg: {k}"
        );
        released_somewhere |= k > 0.5;
        let plain = s
            .arm_lift(&lever, m, lo, hi, Actuation::VariableRecruitment)
            .unwrap()
            .unwrap();
        let with = s.arm_cycle_with_refill(&lever, m, lo, hi).unwrap().unwrap();
        let want = plain.work / (plain.fluid_energy + s.p_supply * refill);
        assert!((with.efficiency - want).abs() < 1e-12, "{m} kg");
        assert!(with.efficiency <= plain.efficiency, "{m} kg");
    }
    let at_0 = s.cycle_refill_volume(lever.tension_for_load(0.0), e1, e2);
    assert_eq!(at_0.unwrap(), 0.0, "RL1 all the way at 0 kg");
    assert!(
        released_somewhere,
        "the heavier loads shift within the stroke"
    );
}
