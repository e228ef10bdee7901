//! Orderly recruitment state machine (sec 2.5.4, Fig 2.14, Table 2.1).

use hydromuscle_models::recruitment::{
    RecruitmentMachine, RecruitmentParams, RecruitmentThresholds, VENT_COMMAND,
};
use proptest::prelude::*;

const PS: f64 = 827e3; // sec 2.6.1

#[test]
fn three_level_thresholds_are_the_thesis_90_40_53_percent() {
    let t = RecruitmentThresholds::thesis(3);
    assert_eq!(t.upshift, vec![0.9, 0.9]);
    assert!((t.downshift[0] - 0.40).abs() < 1e-12, "RL2 -> RL1");
    assert!(
        (t.downshift[1] - 0.533).abs() < 5e-4,
        "RL3 -> RL2: {}",
        t.downshift[1]
    );
    t.validate(3).unwrap();
}

#[test]
fn n_level_rule_maps_every_downshift_to_80_percent_post_shift() {
    for n in 2..=8 {
        let t = RecruitmentThresholds::thesis(n);
        assert_eq!(t.level_count(), n);
        t.validate(n).unwrap();
        for i in 2..=n {
            // Equal force: pressure in RL(i-1) after the shift is P i/(i-1).
            let post = t.downshift[i - 2] * i as f64 / (i - 1) as f64;
            assert!((post - 0.8).abs() < 1e-12, "n {n} level {i}: {post}");
        }
        for i in 1..n {
            // After an upshift from RLi at 90 %, the new level holds 0.9 i/(i+1): above
            // its downshift threshold (hysteresis band).
            let post_up = t.upshift[i - 1] * i as f64 / (i + 1) as f64;
            assert!(post_up > t.downshift[i - 1], "n {n} level {i}");
        }
    }
}

#[test]
fn starts_in_rl1_and_shifts_at_the_thresholds() {
    let mut m = RecruitmentMachine::new(RecruitmentParams::thesis_variable(3), 3).unwrap();
    assert_eq!(m.level(), 1);
    // Just below 90 %: stays.
    assert!(
        m.update(0.0, &[0.899 * PS, 0.0, 0.0], PS)
            .unwrap()
            .is_none()
    );
    // At 90 %: RL1 -> RL2 (">= 90 %").
    let ev = m.update(0.001, &[0.9 * PS, 0.0, 0.0], PS).unwrap().unwrap();
    assert_eq!((ev.from, ev.to), (1, 2));
    // The mean of the active units counts: unit 2 is still empty.
    assert!((m.effective_pressure(&[0.9 * PS, 0.0, 0.0]) - 0.45 * PS).abs() < 1e-6);
    assert!(
        m.update(0.002, &[0.9 * PS, 0.0, 0.0], PS)
            .unwrap()
            .is_none()
    );
    // RL2 -> RL3 at a mean of 90 %.
    let ev = m
        .update(0.003, &[0.95 * PS, 0.85 * PS, 0.0], PS)
        .unwrap()
        .unwrap();
    assert_eq!((ev.from, ev.to), (2, 3));
    // RL3 -> RL2 at <= 53.3 %; 54 % stays.
    assert!(m.update(0.004, &[0.54 * PS; 3], PS).unwrap().is_none());
    let ev = m.update(0.005, &[0.53 * PS; 3], PS).unwrap().unwrap();
    assert_eq!((ev.from, ev.to), (3, 2));
    // RL2 -> RL1 at <= 40 %.
    assert!(m.update(0.006, &[0.41 * PS; 3], PS).unwrap().is_none());
    let ev = m.update(0.007, &[0.40 * PS; 3], PS).unwrap().unwrap();
    assert_eq!((ev.from, ev.to), (2, 1));
    assert_eq!(m.level(), 1);
}

#[test]
fn table_2_1_valve_commands() {
    let mut m = RecruitmentMachine::new(RecruitmentParams::thesis_variable(3), 3).unwrap();
    let mut u = [0.0; 3];
    m.valve_commands(1.5, &mut u).unwrap();
    assert_eq!(u, [1.5, VENT_COMMAND, VENT_COMMAND]);
    m.update(0.0, &[PS, 0.0, 0.0], PS).unwrap();
    m.valve_commands(-0.7, &mut u).unwrap();
    assert_eq!(u, [-0.7, -0.7, -5.0]);
    m.update(0.0, &[PS, PS, 0.0], PS).unwrap();
    m.valve_commands(2.0, &mut u).unwrap();
    assert_eq!(u, [2.0; 3]);
    assert!(m.valve_commands(2.0, &mut [0.0; 2]).is_err());
}

#[test]
fn sem_is_one_level_with_every_unit_active() {
    let mut m = RecruitmentMachine::new(RecruitmentParams::Sem, 3).unwrap();
    assert_eq!(m.level(), 3);
    assert_eq!(m.gain_index(), 0);
    for p in [0.0, 0.5, 0.95, 0.1] {
        assert!(m.update(0.0, &[p * PS; 3], PS).unwrap().is_none());
    }
    let mut u = [0.0; 3];
    m.valve_commands(3.0, &mut u).unwrap();
    assert_eq!(u, [3.0; 3]);
}

/// A tension demand sweeping slowly up and down with +-3 % pressure noise: each
/// threshold crossing shifts exactly once (the hysteresis absorbs the noise).
#[test]
fn no_chatter_with_noisy_pressures_near_the_thresholds() {
    let mut m = RecruitmentMachine::new(RecruitmentParams::thesis_variable(3), 3).unwrap();
    // Demand in units of "one unit at P_S": level i needs pressure F / i.
    let mut shifts = Vec::new();
    let mut seed = 12345u64;
    let mut noise = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.06
    };
    let n = 20000;
    for k in 0..n {
        let s = k as f64 / n as f64;
        // 0.3 -> 2.7 -> 0.3
        let f = 0.3 + 2.4 * (1.0 - (2.0 * s - 1.0).abs());
        let lvl = m.level() as f64;
        let p: Vec<f64> = (0..3)
            .map(|u| {
                if (u as f64) < lvl {
                    (f / lvl * (1.0 + noise())).min(1.0) * PS
                } else {
                    0.0
                }
            })
            .collect();
        if let Some(ev) = m.update(k as f64 * 1e-3, &p, PS).unwrap() {
            shifts.push((ev.from, ev.to));
        }
    }
    assert_eq!(shifts, vec![(1, 2), (2, 3), (3, 2), (2, 1)], "{shifts:?}");
}

#[test]
fn invalid_thresholds_name_the_entry() {
    let mut t = RecruitmentThresholds::thesis(3);
    // RL2 would shift down at 95 % and up at 90 %: no hysteresis band.
    t.downshift[0] = 0.95;
    let e = t.validate(3).unwrap_err().to_string();
    assert!(e.contains("recruitment.downshift[0]"), "{e}");
    let e = RecruitmentThresholds::thesis(3)
        .validate(4)
        .unwrap_err()
        .to_string();
    assert!(e.contains("recruitment.upshift"), "{e}");
    let mut t = RecruitmentThresholds::thesis(3);
    t.upshift[0] = f64::NAN;
    assert!(
        t.validate(3)
            .unwrap_err()
            .to_string()
            .contains("upshift[0]")
    );
    let e = RecruitmentMachine::new(RecruitmentParams::Fixed { level: 4 }, 3)
        .unwrap_err()
        .to_string();
    assert!(e.contains("recruitment.level"), "{e}");
    let mut m = RecruitmentMachine::new(RecruitmentParams::thesis_variable(3), 3).unwrap();
    let e = m
        .update(0.0, &[0.0, f64::NAN, 0.0], PS)
        .unwrap_err()
        .to_string();
    assert!(e.contains("unit_pressures[1]"), "{e}");
}

proptest! {
    /// Whatever the pressures, the level stays in 1..=n and moves by at most one per
    /// sample, and it only moves up at >= the upshift and down at <= the downshift.
    #[test]
    fn level_moves_one_step_at_a_time(
        n in 2usize..6,
        ps in proptest::collection::vec(proptest::collection::vec(0.0f64..1.0, 6), 1..200),
    ) {
        let th = RecruitmentThresholds::thesis(n);
        let mut m = RecruitmentMachine::new(RecruitmentParams::Variable(th.clone()), n).unwrap();
        for (k, p) in ps.iter().enumerate() {
            let p: Vec<f64> = p[..n].iter().map(|x| x * PS).collect();
            let before = m.level();
            let eff = m.effective_pressure(&p);
            let ev = m.update(k as f64, &p, PS).unwrap();
            let after = m.level();
            prop_assert!((1..=n).contains(&after));
            prop_assert!(before.abs_diff(after) <= 1);
            if after > before {
                prop_assert!(eff >= th.upshift[before - 1] * PS);
                prop_assert!(ev.is_some());
            } else if after < before {
                prop_assert!(eff <= th.downshift[before - 2] * PS);
            }
        }
    }
}

/// The optional pressure filter (not in the thesis, default off) keeps a 2 ms pressure
/// spike from shifting, while a sustained pressure still shifts.
#[test]
fn pressure_filter_ignores_millisecond_spikes() {
    let mut th = RecruitmentThresholds::thesis(3);
    let mut raw = RecruitmentMachine::new(RecruitmentParams::Variable(th.clone()), 3).unwrap();
    th.pressure_filter = 0.02;
    let mut filt = RecruitmentMachine::new(RecruitmentParams::Variable(th), 3).unwrap();
    let mut t = 0.0;
    let (mut n_raw, mut n_filt) = (0, 0);
    for k in 0..100 {
        let p = if (50..52).contains(&k) {
            1.2 * PS
        } else {
            0.6 * PS
        };
        n_raw += raw.update(t, &[p, 0.0, 0.0], PS).unwrap().is_some() as usize;
        n_filt += filt.update(t, &[p, 0.0, 0.0], PS).unwrap().is_some() as usize;
        t += 1e-3;
    }
    // Unfiltered: up on the spike, and straight back down (the new unit is empty).
    assert_eq!(n_raw, 2, "unfiltered: the spike shifts");
    assert_eq!((n_filt, filt.level()), (0, 1), "filtered: it does not");
    for _ in 0..200 {
        filt.update(t, &[0.95 * PS, 0.0, 0.0], PS).unwrap();
        t += 1e-3;
    }
    assert_eq!(filt.level(), 2, "a sustained 95 % shifts");
}

/// Pre-fill (future direction 4): from the pre-fill threshold the next unit's valve runs
/// a pressure loop towards the pre-fill pressure (filling a buckled, empty unit at a
/// positive command, closing as it reaches the pre-fill pressure, venting above it);
/// below the release band, and after a shift, it vents again; off by default.
#[test]
fn prefill_fills_the_next_unit_near_the_threshold_and_vents_it_otherwise() {
    use hydromuscle_models::recruitment::{PREFILL_GAIN, PREFILL_RELEASE_BAND};
    let th = RecruitmentThresholds::thesis(3).with_prefill(0.7);
    let pp = th.prefill_pressure;
    let mut m = RecruitmentMachine::new(RecruitmentParams::Variable(th), 3).unwrap();
    let mut u = [0.0; 3];
    let cmds = |m: &RecruitmentMachine, p: &[f64; 3], u: &mut [f64; 3]| {
        m.valve_commands_with_prefill(1.0, p, PS, 10.0, u).unwrap();
    };
    // below the threshold: Table 2.1
    let p = [0.6 * PS, 0.0, 0.0];
    m.update(0.0, &p, PS).unwrap();
    cmds(&m, &p, &mut u);
    assert!(!m.prefilling());
    assert_eq!(u, [1.0, VENT_COMMAND, VENT_COMMAND]);
    // at the threshold: unit 2 filled at PREFILL_GAIN * (pp - 0), unit 3 vented
    let p = [0.7 * PS, 0.0, 0.0];
    m.update(0.001, &p, PS).unwrap();
    cmds(&m, &p, &mut u);
    assert!(m.prefilling());
    assert!(
        (u[1] - PREFILL_GAIN * pp).abs() < 1e-12 && u[1] > 0.0,
        "{u:?}"
    );
    assert_eq!((u[0], u[2]), (1.0, VENT_COMMAND));
    // at the pre-fill pressure the valve closes; above it, it lets oil out
    let p = [0.7 * PS, pp * PS, 0.0];
    cmds(&m, &p, &mut u);
    assert!(u[1].abs() < 1e-9, "{u:?}");
    let p = [0.7 * PS, (pp + 0.1) * PS, 0.0];
    cmds(&m, &p, &mut u);
    assert!(u[1] < 0.0, "{u:?}");
    // hysteresis: still on just inside the release band, off below it
    let inside = 0.7 - 0.5 * PREFILL_RELEASE_BAND;
    m.update(0.002, &[inside * PS, pp * PS, 0.0], PS).unwrap();
    assert!(m.prefilling());
    let below = 0.7 - 1.5 * PREFILL_RELEASE_BAND;
    let p = [below * PS, pp * PS, 0.0];
    m.update(0.003, &p, PS).unwrap();
    cmds(&m, &p, &mut u);
    assert!(!m.prefilling());
    assert_eq!(u[1], VENT_COMMAND);
    // a shift ends the pre-fill; the recruited unit gets the controller's command
    m.update(0.004, &[0.75 * PS, 0.0, 0.0], PS).unwrap();
    assert!(m.prefilling());
    let p = [0.95 * PS, pp * PS, 0.0];
    let ev = m.update(0.005, &p, PS).unwrap().unwrap();
    assert_eq!((ev.from, ev.to), (1, 2));
    assert!(!m.prefilling());
    cmds(&m, &p, &mut u);
    assert_eq!(u, [1.0, 1.0, VENT_COMMAND]);
    // the thesis's machine has no pre-fill
    let mut s = RecruitmentMachine::new(RecruitmentParams::thesis_variable(3), 3).unwrap();
    s.update(0.0, &[0.85 * PS, 0.0, 0.0], PS).unwrap();
    assert!(!s.prefilling());
}
