//! The hardware gain set (`studies::rig_gains`): the rig's ultimate gain as one number,
//! `r = K_u,hw / K_u,sim`, identified from ONE thesis figure point (Fig 3.11: the PI's
//! -11 dB at 1 Hz) and applied to every loop's Tyreus-Luyben tuning. The tests below
//! check the identification, then pin what the set predicts for figures it was NOT
//! fitted to, against the thesis's numbers, with honest bands; where the prediction
//! falls short the test name says so.
//!
//! Measured (`examples/closed_loop_report`, both sets side by side): r = 0.0936
//! (K_u,hw = 9.9 V/rad). Chapter 3 PI: lag 38.5 deg at 1/4 Hz (thesis 67, simulated
//! tuning 2.2), -3 dB near 1/2 Hz (3/8; none up to 1 Hz), overshoot +1.6 dB at 1/8 Hz
//! (significant overshoot; +0.1), Table 3.2 PI rise 0.82 s (0.88; 0.13), overshoot 29 %
//! (22.8; 18), settling 2.5 s (7.52; 0.58); PI+FF rise 0.56 s (0.61; 0.08); PI-P+FF
//! rise 0.42 s (0.27; 0.35). Chapter 2: SEM lag 48.5 deg at 4.54 kg (59; 3.3), Table
//! 2.2 split within 6 points at 4.54, 6.80 and 9.07 kg (simulated tuning: off by up to
//! 26 points, with RL1 at 6.80 and 9.07 kg), 2 shifts per cycle at 6.80 and 9.07 kg
//! (about 2; 47-60), 6 at 4.54 kg (60); average efficiency SEM 0.36 (0.39; 0.35), VR
//! 0.41 (0.57; 0.42).

use hydromuscle_models::control::ControllerKind;
use hydromuscle_models::control::{ControllerParams, PiGains};
use hydromuscle_models::recruitment::RecruitmentParams;
use hydromuscle_models::reference::{ReferenceParams, SineReference, SmoothStepReference};
use hydromuscle_models::studies::frequency_response::{TrackingPoint, tracking_point};
use hydromuscle_models::studies::hardware_ratio;
use hydromuscle_models::studies::lift::{LiftMetrics, LiftOptions, run_lift};
use hydromuscle_models::studies::rig_gains::{self, GainSet};
use hydromuscle_models::studies::step_response::smooth_step_response;
use hydromuscle_models::system::SystemParams;
use hydromuscle_models::units::deg;
use hydromuscle_signal::StepMetrics;

const HW: GainSet = GainSet::HardwareUltimateGain;

fn chapter3(kind: ControllerKind) -> SystemParams {
    SystemParams::chapter3_with_gains(kind, ReferenceParams::External, HW).unwrap()
}

fn track(kind: ControllerKind, f: f64) -> TrackingPoint {
    let sine = SineReference::chapter3_tracking(deg(0.0), f);
    tracking_point(&chapter3(kind), sine, 4.0 + 2.0 / f.min(1.0), 2).unwrap()
}

fn step(kind: ControllerKind) -> StepMetrics {
    smooth_step_response(&chapter3(kind), SmoothStepReference::eq_3_9(), 9.0).unwrap()
}

fn lift(load: f64, rec: RecruitmentParams) -> LiftMetrics {
    let o = LiftOptions {
        gain_set: HW,
        ..LiftOptions::default()
    };
    run_lift(load, rec, &o).unwrap()
}

fn pi_of(c: &ControllerParams) -> PiGains {
    match c {
        ControllerParams::Pi { gains } | ControllerParams::PiFeedforward { gains, .. } => {
            *gains.lookup(0)
        }
        ControllerParams::PiPFeedforward(c) => *c.outer.lookup(0),
        ControllerParams::Mpc(_) => unreachable!("the chapter 3 presets have no MPC"),
    }
}

/// The identification: the stored `r` gives the fitted point (-11 dB at 1 Hz within
/// 0.3 dB), rerunning the bisection reproduces it (1 %), and the implied hardware
/// ultimate gain is near the 10 V/rad the thesis's 28 % amplitude at 1 Hz implies.
#[test]
fn stored_ratio_reproduces_fig_3_11_minus_11_db_at_1_hz_and_reidentifies() {
    let hw = rig_gains::hardware_gains().unwrap();
    let r = hw.ratio().unwrap();
    let target = hw
        .fitted_amplitude
        .si("hardware_gains", "fitted_amplitude", "dB");
    let f = hw
        .fitted_frequency
        .si("hardware_gains", "fitted_frequency", "Hz");
    let (target, f) = (target.unwrap(), f.unwrap());
    assert_eq!((target, f), (-11.0, 1.0));
    let db = hardware_ratio::chapter3_pi_amplitude_db(r, f).unwrap();
    assert!((db - target).abs() < 0.3, "{db} dB at r = {r}");
    let again = hardware_ratio::identify_ratio(target, f, 1e-3).unwrap();
    assert!((again / r - 1.0).abs() < 0.01, "{again} vs {r}");
    let ku_sim = rig_gains::rig_gains().unwrap().chapter3.pi.ku.value;
    assert!(r * ku_sim > 8.0 && r * ku_sim < 12.0, "{}", r * ku_sim);
}

/// The preset's recorded gains are `r` times the simulated set's (Tyreus-Luyben is
/// linear in `K_u` at fixed `P_u`), the model uses exactly those, and the cascade's
/// inner gain is not scaled.
#[test]
fn recorded_gains_are_r_times_the_simulated_tuning_and_the_inner_gain_is_kept() {
    let hw = rig_gains::hardware_gains().unwrap();
    let r = hw.ratio().unwrap();
    let sim = rig_gains::rig_gains().unwrap().chapter3;
    for (h, s) in [
        (&hw.chapter3_pi, &sim.pi),
        (&hw.chapter3_cascade_outer, &sim.cascade_outer),
    ] {
        for (a, b) in [(&h.kp, &s.kp), (&h.ki, &s.ki), (&h.ku, &s.ku)] {
            assert_eq!(a.unit, b.unit);
            assert!((a.value / (r * b.value) - 1.0).abs() < 1e-5, "{a:?}");
        }
        assert_eq!(h.pu.value, s.pu.value);
    }
    for kind in [ControllerKind::Pi, ControllerKind::PiPFeedforward] {
        let h = pi_of(&chapter3(kind).controller);
        let s = pi_of(
            &SystemParams::chapter3(kind, ReferenceParams::External)
                .unwrap()
                .controller,
        );
        assert!((h.kp / s.kp - r).abs() < 1e-12 && (h.ki / s.ki - r).abs() < 1e-12);
    }
    let inner = |p: SystemParams| match p.controller {
        ControllerParams::PiPFeedforward(c) => *c.inner.lookup(0),
        _ => unreachable!(),
    };
    assert_eq!(
        inner(chapter3(ControllerKind::PiPFeedforward)),
        inner(
            SystemParams::chapter3(ControllerKind::PiPFeedforward, ReferenceParams::External)
                .unwrap()
        )
    );
    // chapter 2: every level of every load scaled by the same r
    for load in [2.27, 6.80] {
        let rec = RecruitmentParams::seed_variable(3);
        let s = rig_gains::chapter2_pi(load, &rec).unwrap();
        let h = rig_gains::chapter2_pi_with(load, &rec, HW).unwrap();
        for (a, b) in h.levels.iter().zip(&s.levels) {
            assert!((a.kp / b.kp - r).abs() < 1e-12 && (a.ki / b.ki - r).abs() < 1e-12);
        }
    }
}

/// The gain-set code of the FMU parameter `controller.gain_set` round-trips; an unknown
/// code is an error naming the parameter.
#[test]
fn gain_set_codes_round_trip_and_unknown_codes_name_the_parameter() {
    for s in [GainSet::SimulatedTuning, HW] {
        assert_eq!(GainSet::from_code("x", s.code()).unwrap(), s);
    }
    assert_eq!(GainSet::default(), GainSet::SimulatedTuning);
    assert_eq!(GainSet::SimulatedTuning.ratio().unwrap(), 1.0);
    let e = GainSet::from_code("controller.gain_set", 3)
        .unwrap_err()
        .to_string();
    assert!(e.contains("controller.gain_set"), "{e}");
    // a target the loop cannot reach on the bracket names the target
    let e = hardware_ratio::identify_ratio(10.0, 1.0, 1e-3)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("gain_set.target_db") && e.contains("not bracketed"),
        "{e}"
    );
    assert!(hardware_ratio::identify_ratio(-11.0, 1.0, 0.0).is_err());
}

/// Prediction (not fitted), Fig 3.11 and sec 3.5: overshoot at 1/8 Hz (seed:
/// "significant overshoot"; measured +1.6 dB) and a large lag at 1/4 Hz, but 38 deg
/// against the seed's 67 deg (simulated tuning: 2 deg).
#[test]
fn pi_lag_at_quarter_hz_is_38_deg_short_of_the_thesis_67_deg() {
    let e = track(ControllerKind::Pi, 0.125);
    let q = track(ControllerKind::Pi, 0.25);
    eprintln!("1/8 Hz {e:?}\n1/4 Hz {q:?}");
    assert!(e.amplitude_ratio_db > 0.5, "{}", e.amplitude_ratio_db);
    assert!(q.phase_lag > 30.0 && q.phase_lag < 50.0, "{}", q.phase_lag);
    // sec 3.5: the 1/4 Hz peak-to-peak is "reasonable": within 5 dB
    assert!(q.amplitude_ratio_db.abs() < 5.0, "{}", q.amplitude_ratio_db);
}

/// Prediction, Fig 3.11: the PI's -3 dB bandwidth. Measured between 3/8 Hz (+0.5 dB)
/// and 1/2 Hz (-3.1 dB): slightly above the seed's "about 3/8 Hz" (simulated tuning:
/// no -3 dB point up to 1 Hz). Feedforward keeps the loop within 1 dB to 1 Hz (seed:
/// attenuation "almost completely eliminated").
#[test]
fn pi_bandwidth_lies_between_3_8_and_5_8_hz_slightly_above_the_thesis_3_8_hz() {
    let a = track(ControllerKind::Pi, 0.375);
    let b = track(ControllerKind::Pi, 0.625);
    eprintln!("3/8 Hz {a:?}\n5/8 Hz {b:?}");
    assert!(a.amplitude_ratio_db > -3.0, "{}", a.amplitude_ratio_db);
    assert!(b.amplitude_ratio_db < -3.0, "{}", b.amplitude_ratio_db);
    for kind in [
        ControllerKind::PiFeedforward,
        ControllerKind::PiPFeedforward,
    ] {
        let t = track(kind, 1.0);
        assert!(t.amplitude_ratio_db.abs() < 1.0, "{kind:?} {t:?}");
        assert!(t.phase_lag.abs() < 10.0, "{kind:?} {t:?}");
    }
}

/// Prediction, Table 3.2: rise times 0.82 / 0.56 / 0.42 s for PI / PI+FF / PI-P+FF
/// (seed 0.88 / 0.61 / 0.27: the same order, simulated tuning 0.13 / 0.08 / 0.35 does
/// not have it) and PI overshoot 29 % (22.8 %); the settling times (2.5 / 1.7 / 0.26 s)
/// stay far short of the seed's 7.52 / 7.38 / 1.81 s, and the cascade barely overshoots
/// (2 %, seed 20.3 %).
#[test]
fn step_rise_follows_table_3_2_order_but_settling_is_short_of_the_thesis() {
    let [pi, ff, c] = [
        ControllerKind::Pi,
        ControllerKind::PiFeedforward,
        ControllerKind::PiPFeedforward,
    ]
    .map(step);
    eprintln!("PI {pi:?}\nFF {ff:?}\nPI-P {c:?}");
    assert!(
        pi.rise_time.unwrap() > 0.6 && pi.rise_time.unwrap() < 1.1,
        "{pi:?}"
    );
    assert!(
        ff.rise_time.unwrap() > 0.4 && ff.rise_time.unwrap() < 0.8,
        "{ff:?}"
    );
    assert!(
        c.rise_time.unwrap() > 0.2 && c.rise_time.unwrap() < 0.6,
        "{c:?}"
    );
    assert!(
        pi.rise_time.unwrap() > ff.rise_time.unwrap()
            && ff.rise_time.unwrap() > c.rise_time.unwrap()
    );
    assert!(
        pi.overshoot_percent > 15.0 && pi.overshoot_percent < 40.0,
        "{pi:?}"
    );
    assert!(
        ff.delay_time.unwrap() < pi.delay_time.unwrap()
            && c.delay_time.unwrap() < pi.delay_time.unwrap()
    );
    assert!(
        c.settling_time.unwrap() < ff.settling_time.unwrap()
            && ff.settling_time.unwrap() < pi.settling_time.unwrap()
    );
    // shortfall: settling well under the seed's
    assert!(pi.settling_time.unwrap() < 0.6 * 7.52 && ff.settling_time.unwrap() < 0.6 * 7.38);
    assert!(c.overshoot_percent < 10.0, "{c:?}");
}

/// Prediction, sec 2.6.1: the chapter 2 SEM lift at 4.54 kg lags 48 deg (seed: about
/// 59 deg; simulated tuning: 3 deg).
#[test]
fn sem_lift_lag_is_48_deg_short_of_the_thesis_59_deg() {
    let p = SystemParams::chapter2_lift_with_gains(4.54, RecruitmentParams::Sem, HW).unwrap();
    let l = tracking_point(&p, SineReference::chapter2_lift(), 8.0, 2).unwrap();
    eprintln!("{l:?}");
    assert!(l.phase_lag > 40.0 && l.phase_lag < 59.0, "{}", l.phase_lag);
}

/// Prediction, Table 2.2: the share of cycle time per recruitment level at 4.54, 6.80
/// and 9.07 kg within 8 points of the seed's (27/73/0, 0/57/43, 0/34/66; measured
/// 33/67/1, 0/58/42, 0/35/66), with RL1 unused at 6.80 and 9.07 kg as in the seed, and
/// 2 shifts per cycle there (seed: one up, one down); at 4.54 kg 6 shifts per cycle, 3x
/// the seed's (simulated tuning: 60): the seed's upshift and downshift plus two pairs
/// reversed within 35 ms (a 2 -> 1 -> 2 bounce 25 ms after the upshift, the post-upshift
/// dip, and a 32 ms excursion to RL3 while MU2 fills, the catch-up surge; both are the
/// transients documented in `recruitment.rs`). Without the pairs reversed within 50 ms,
/// 2 shifts per cycle remain.
#[test]
fn table_2_2_split_within_8_points_and_2_shifts_per_cycle_but_6_at_4_54_kg() {
    let seed = [
        (4.54, [27.0, 73.0, 0.0]),
        (6.80, [0.0, 57.0, 43.0]),
        (9.07, [0.0, 34.0, 66.0]),
    ];
    let cycles = LiftOptions::default().cycles;
    for (load, split) in seed {
        let m = lift(load, RecruitmentParams::seed_variable(3));
        let per = m.shifts_per_cycle(cycles);
        eprintln!("{load} kg: {:?}, {per} shifts/cycle", m.time_in_level);
        for (got, want) in m.time_in_level.iter().zip(split) {
            assert!(
                (100.0 * got - want).abs() < 8.0,
                "{load} kg: {:?}",
                m.time_in_level
            );
        }
        if load > 5.0 {
            assert_eq!(m.time_in_level[0], 0.0, "{load} kg uses RL1");
            assert!((1.5..=3.0).contains(&per), "{load} kg: {per}");
        } else {
            assert!((2.0..=10.0).contains(&per), "{load} kg: {per}");
            let lasting = lasting_shifts(load, 0.05) as f64 / cycles as f64;
            assert!((1.5..=2.5).contains(&lasting), "{load} kg: {lasting}");
        }
    }
}

/// Shifts over the lift's measured cycles (hardware gains) that are not undone by the
/// next shift within `window` s.
fn lasting_shifts(load: f64, window: f64) -> usize {
    use hydromuscle_models::studies::lift::lift_params;
    use hydromuscle_models::system::System;
    let o = LiftOptions {
        gain_set: HW,
        ..LiftOptions::default()
    };
    let p = lift_params(load, RecruitmentParams::seed_variable(3), &o).unwrap();
    let mut s = System::new(p).unwrap();
    s.advance(o.settle).unwrap();
    let _ = s.take_shift_events();
    let mut ev = Vec::new();
    let n =
        (o.cycles as f64 * hydromuscle_models::studies::lift::LIFT_PERIOD / 1e-3).round() as usize;
    for _ in 0..n {
        s.advance(1e-3).unwrap();
        ev.extend(s.take_shift_events());
    }
    // drop pairs a -> b -> a whose second shift follows within the window
    let mut kept: Vec<(f64, usize, usize)> = Vec::new();
    for e in ev {
        match kept.last() {
            Some(&(t, from, to)) if to == e.from && from == e.to && e.time - t < window => {
                kept.pop();
            }
            _ => kept.push((e.time, e.from, e.to)),
        }
    }
    kept.len()
}

/// Prediction, Fig 2.16 and sec 2.6.2: the average efficiency over 2.27..9.07 kg is
/// 0.36 for the SEM (seed 0.39 over 0..9.07 kg) but 0.41 for variable recruitment, short
/// of the seed's 0.57 (simulated tuning: 0.35 and 0.42: the gains barely move it);
/// variable recruitment still beats the SEM on average and at 2.27 kg (RL1 only).
#[test]
fn vr_efficiency_stays_short_of_the_thesis_57_percent_with_hardware_gains() {
    let (mut sem, mut vr) = (0.0, 0.0);
    let mut low = (0.0, 0.0);
    for load in [2.27, 4.54, 6.80, 9.07] {
        let s = lift(load, RecruitmentParams::Sem).efficiency;
        let v = lift(load, RecruitmentParams::seed_variable(3)).efficiency;
        eprintln!("{load} kg: SEM {s:.3} VR {v:.3}");
        if load < 3.0 {
            low = (s, v);
        }
        sem += s / 4.0;
        vr += v / 4.0;
    }
    assert!(sem > 0.30 && sem < 0.45, "SEM {sem}");
    assert!(vr > 0.35 && vr < 0.50, "VR {vr}");
    assert!(vr > sem && low.1 > 2.0 * low.0, "{vr} {sem} {low:?}");
}

/// Bad input: a `ratio` with a dimensioned unit or a non-positive value is an error
/// naming `ratio` and the preset.
#[test]
fn bad_ratio_in_the_preset_is_an_error_naming_ratio() {
    use hydromuscle_models::presets;
    let text = presets::preset_text(rig_gains::HARDWARE_GAINS_PRESET).unwrap();
    let value = format!(
        "value = {:.6e}",
        rig_gains::hardware_gains().unwrap().ratio.value
    );
    assert!(text.contains(&value), "{value}");
    for bad in [
        text.replacen(
            &format!("{value}, unit = \"1\""),
            &format!("{value}, unit = \"bar\""),
            1,
        ),
        text.replacen(&value, "value = -0.1", 1),
    ] {
        assert_ne!(bad, text);
        let p: rig_gains::HardwareGains = presets::parse("probe", &bad).unwrap();
        let e = p.ratio().unwrap_err().to_string();
        assert!(e.contains("ratio") && e.contains("hardware_gains"), "{e}");
    }
}
