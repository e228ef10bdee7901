//! Chapter 3's plant and closed loops against the thesis (sec 3.5, Fig 3.11-3.13,
//! Table 3.2) and against physics: the measured open-loop plant response, the three
//! controllers' Bode points, voltages and step metrics.
//!
//! What the simulation reaches and what it does not (see also
//! `studies::frequency_response` and `examples/plant_sensitivity`): the simulated
//! plant is an integrator `K_q / (dV/dtheta)` lagged by the 10 Hz spool up to ~20 Hz,
//! and the simulated ultimate-gain test oscillates at ~4 Hz (gravity-return bound), so
//! the Tyreus-Luyben PI is far faster than the rig's: the thesis's 67 deg PI lag at
//! 1/4 Hz, -3 dB bandwidth at 3/8 Hz, -11 dB at 1 Hz, 0.88 s rise and 7.52 s settling
//! are NOT reached (tests named `..._short_of_the_thesis_...` pin what is reached).
//! The qualitative claims (PI lags most, feedforward removes the lag, PI-P+FF settles
//! fastest, commands stay below 1.5 V at 1 Hz) hold.

mod common;

use common::run;
use hydromuscle_models::control::{ControlOptions, ControllerKind, ReferenceSample};
use hydromuscle_models::recruitment::RecruitmentParams;
use hydromuscle_models::reference::{ReferenceParams, SineReference, SmoothStepReference};
use hydromuscle_models::rig::gains as rig_gains;
use hydromuscle_models::studies::frequency_response::{
    PlantResponseSetup, TrackingPoint, plant_response, tracking_point,
};
use hydromuscle_models::studies::step_response::smooth_step_response;
use hydromuscle_models::system::{System, SystemParams};
use hydromuscle_models::units::deg;
use hydromuscle_signal::{BodePoint, Step, StepMetrics, Trace};

const KINDS: [ControllerKind; 3] = [
    ControllerKind::Pi,
    ControllerKind::PiFeedforward,
    ControllerKind::PiPFeedforward,
];

fn chapter3(kind: ControllerKind) -> SystemParams {
    SystemParams::chapter3(kind, ReferenceParams::External).unwrap()
}

fn track(kind: ControllerKind, f: f64) -> TrackingPoint {
    let sine = SineReference::chapter3_tracking(deg(0.0), f);
    tracking_point(&chapter3(kind), sine, 4.0 + 2.0 / f.min(1.0), 2).unwrap()
}

fn step(kind: ControllerKind) -> StepMetrics {
    smooth_step_response(&chapter3(kind), SmoothStepReference::eq_3_9(), 9.0).unwrap()
}

/// Physics: at low frequency the valve-to-angle plant is the integrator of Eq 3.3-3.7,
/// `theta_dot = K_q0 u / (dV/dtheta)`: its gain times `w` equals the inverse of the
/// feedforward model's volts per rad/s at 0 deg (within 10 %: the valve's flow gain at
/// the operating pressure, ~0.55 P_S, differs from the null gain at P_S / 2), and its
/// phase is -90 deg within the spool's lag.
#[test]
fn plant_is_an_integrator_with_the_valve_flow_gain_over_the_bundle_volume_per_radian() {
    let base = chapter3(ControllerKind::Pi);
    let ff = rig_gains::rig_feedforward(&base.bundle, &base.arm);
    let n = base.bundle.fiber_count();
    let u_per_rate = ff.voltage(
        ReferenceSample {
            angle: 0.0,
            rate: 1.0,
        },
        n,
    );
    let k_model = 1.0 / u_per_rate;
    for f in [0.125, 0.25, 0.5] {
        let r = plant_response(&base, f, &PlantResponseSetup::default()).unwrap();
        let k = r.gain * 2.0 * std::f64::consts::PI * f;
        eprintln!(
            "{f} Hz: K = {k:.4} rad/s/V (model {k_model:.4}), phase {:.2}",
            r.phase
        );
        assert!((k / k_model - 1.0).abs() < 0.1, "{f} Hz: {k} vs {k_model}");
        let spool = -(f / base.bundle.valve.bandwidth).atan().to_degrees();
        assert!(
            (r.phase - (-90.0 + spool)).abs() < 3.0,
            "{f} Hz: {}",
            r.phase
        );
    }
}

/// Physics: the measured spool phase is the 10 Hz first-order lag (sec 3.3.2),
/// `-atan(f / 10 Hz)`, within the half-sample hold (1 deg at 4 Hz).
#[test]
fn spool_lag_is_the_10_hz_first_order_lag() {
    let base = chapter3(ControllerKind::Pi);
    for f in [1.0, 4.0, 8.0] {
        let r = plant_response(&base, f, &PlantResponseSetup::default()).unwrap();
        let expect = -(f / 10.0f64).atan().to_degrees();
        assert!(
            (r.spool_phase - expect).abs() < 1.5,
            "{f} Hz: {} vs {expect}",
            r.spool_phase
        );
    }
}

/// The finding of `studies::frequency_response`: small-signal, the phase crosses -180
/// deg well above 12 Hz (the rig's implied ~0.9 Hz is not reached); at the tuning test's
/// 3 deg amplitude the gravity-return bound breaks the response above 3 Hz (with the
/// calibrated arm's 6.608 N m between 4 and 5 Hz: -155 deg at 4 Hz, -189 deg at 5 Hz;
/// with the earlier 4.50 N m below 4 Hz).
#[test]
fn small_signal_phase_crossover_lies_above_12_hz_and_the_3_deg_response_breaks_above_3_hz() {
    let base = chapter3(ControllerKind::Pi);
    let small = PlantResponseSetup::default();
    let p1 = plant_response(&base, 1.0, &small).unwrap();
    let p12 = plant_response(&base, 12.0, &small).unwrap();
    assert!(p1.phase > -100.0, "1 Hz: {}", p1.phase);
    assert!(
        p12.phase > -180.0 && p12.phase < -135.0,
        "12 Hz: {}",
        p12.phase
    );
    let large = PlantResponseSetup {
        holding_gain: 60.0,
        amplitude: deg(3.0),
        ..small
    };
    let l2 = plant_response(&base, 2.0, &large).unwrap();
    let l5 = plant_response(&base, 5.0, &large).unwrap();
    assert!(l2.phase > -110.0, "3 deg, 2 Hz: {}", l2.phase);
    assert!(l5.phase < -180.0, "3 deg, 5 Hz: {}", l5.phase);
    // the bound: m g L / I over the amplitude gives the frequency where it is reached
    let a = &base.arm;
    let alpha = a.load_mass * a.gravity * a.load_distance / a.total_inertia();
    let f_bound = (alpha / deg(3.0)).sqrt() / (2.0 * std::f64::consts::PI);
    assert!(f_bound > 2.0 && f_bound < 4.0, "{f_bound}");
}

/// Fig 3.11: PI lags most at every frequency 1/8..1 Hz, and the feedforward removes most
/// of that lag (thesis: "the phase lag has been entirely removed" at 1/4 Hz, "almost
/// completely eliminated" at 1 Hz); RMS error is lowest with feedforward.
#[test]
fn pi_lags_most_and_feedforward_removes_most_of_the_lag() {
    for f in [0.125, 0.25, 0.5, 1.0] {
        let [pi, ff, c] = KINDS.map(|k| track(k, f));
        eprintln!(
            "{f} Hz lag deg: PI {:.2} FF {:.2} PI-P {:.2}; RMS deg {:.3} {:.3} {:.3}",
            pi.phase_lag,
            ff.phase_lag,
            c.phase_lag,
            pi.rms_error.to_degrees(),
            ff.rms_error.to_degrees(),
            c.rms_error.to_degrees()
        );
        assert!(pi.phase_lag > 0.0);
        assert!(ff.phase_lag.abs() < 0.25 * pi.phase_lag, "{f} Hz FF");
        assert!(c.phase_lag.abs() < 0.25 * pi.phase_lag, "{f} Hz PI-P");
        assert!(ff.rms_error < 0.5 * pi.rms_error && c.rms_error < 0.5 * pi.rms_error);
        // Fig 3.11 b: feedforward controllers stay below 1 deg RMS error
        assert!(ff.rms_error < deg(1.0) && c.rms_error < deg(1.0));
    }
}

/// Fig 3.13 b: at 1 Hz the commanded voltage stays below 1.5 V for every controller
/// (the valve's linear region), and the feedforward carries most of it.
#[test]
fn valve_commands_stay_below_1_5_v_at_1_hz() {
    for kind in KINDS {
        let t = track(kind, 1.0);
        eprintln!(
            "{kind:?}: max |u| {:.3} V, P/P_S {:.2}..{:.2}",
            t.max_command, t.min_pressure_ratio, t.max_pressure_ratio
        );
        assert!(t.max_command < 1.5, "{kind:?}: {}", t.max_command);
        // the load needs about half the supply pressure at 0 deg
        assert!(t.min_pressure_ratio > 0.3 && t.max_pressure_ratio < 0.8);
    }
}

/// Table 3.2: PI-P+FF settles fastest, and the feedforward reduces the delay time.
/// Holds with the model's limit options ([`ControlOptions::limited`]: anti-windup, the
/// pressure reference limited to `[0, P_S]`); with the thesis's (the default, no
/// anti-windup) the simulated tuning's PI does not settle within 9 s: the report shows
/// both.
#[test]
fn cascade_settles_fastest_and_feedforward_shortens_the_delay() {
    let [pi, ff, c] = KINDS.map(|kind| {
        let mut p = chapter3(kind);
        p.control_options = ControlOptions::limited();
        smooth_step_response(&p, SmoothStepReference::eq_3_9(), 9.0).unwrap()
    });
    eprintln!("PI {pi:?}\nFF {ff:?}\nPI-P {c:?}");
    assert!(
        c.settling_time.unwrap() < ff.settling_time.unwrap()
            && c.settling_time.unwrap() < pi.settling_time.unwrap()
    );
    assert!(
        ff.delay_time.unwrap() < pi.delay_time.unwrap()
            && c.delay_time.unwrap() < pi.delay_time.unwrap()
    );
}

/// Shortfall (the model's, stated rather than hidden): with the gains of the simulated
/// Tyreus-Luyben test (`K_u` ~ 105 V/rad, `P_u` ~ 0.25 s) the PI loop lags a few degrees
/// at 1/4 Hz (thesis: ~67 deg) and stays within 1 dB up to 1 Hz (thesis: -3 dB at 3/8 Hz,
/// -11 dB at 1 Hz); the chapter 2 SEM lift at 4.54 kg lags a few degrees (thesis: ~59 deg).
/// Pinned so that a plant change that moves them shows up here.
#[test]
fn pi_lag_is_a_few_degrees_short_of_the_thesis_67_deg_at_quarter_hz() {
    let q = track(ControllerKind::Pi, 0.25);
    let h = track(ControllerKind::Pi, 1.0);
    eprintln!("PI 1/4 Hz {q:?}\nPI 1 Hz {h:?}");
    assert!(q.phase_lag > 0.5 && q.phase_lag < 10.0, "{}", q.phase_lag);
    assert!(h.amplitude_ratio_db > -3.0, "{}", h.amplitude_ratio_db);
    let sem = SystemParams::chapter2_lift(4.54, RecruitmentParams::Sem).unwrap();
    let l = tracking_point(&sem, SineReference::chapter2_lift(), 8.0, 2).unwrap();
    eprintln!("chapter 2 SEM lift {l:?}");
    assert!(l.phase_lag > 0.0 && l.phase_lag < 20.0, "{}", l.phase_lag);
}

/// Shortfall: Table 3.2's PI rise (0.88 s) and settling (7.52 s) are far slower than the
/// simulated PI's (~0.13 s, ~0.6 s); the overshoot (22.8 %) is of the same order.
#[test]
fn pi_step_is_faster_than_the_thesis_0_88_s_rise() {
    let m = step(ControllerKind::Pi);
    assert!(
        m.rise_time.unwrap() < 0.5 && m.settling_time.unwrap() < 2.0,
        "{m:?}"
    );
    assert!(
        m.overshoot_percent > 5.0 && m.overshoot_percent < 40.0,
        "{m:?}"
    );
}

/// Where the shortfall lies: the plant, not the tuning rule. With the PI gains that
/// Tyreus-Luyben gives for an ultimate gain near 10 V/rad (the thesis's implied value:
/// its 28 % amplitude at 1 Hz needs `K kp` ~ 1.7 rad/s, i.e. `Kc` ~ 3.1 V/rad) and the
/// simulated `P_u` = 0.25 s, the simulated loop shows the thesis's PI (Fig 3.11, Table
/// 3.2): overshoot at 1/8 Hz, about -11 dB at 1 Hz, RMS error near 4 deg, a 0.8 s rise
/// and ~29 % overshoot. Its 1/4 Hz lag (~38 deg) is still below the thesis's 67 deg and its
/// settling (~2.5 s) shorter than 7.52 s. So the simulated plant's dynamics are
/// consistent with the rig's closed loop; what the simulation does not reproduce is the
/// rig's ultimate-gain test (10x lower `K_u` in hardware; see `studies::frequency_response`).
/// `GainSet::HardwareUltimateGain` (`rig::gains`) makes this a selectable gain set
/// with `K_u,hw` identified from the -11 dB point; `tests/thesis_ch3_hardware_gains.rs` pins what it
/// predicts for the other figures.
#[test]
fn thesis_pi_response_follows_from_the_plant_with_ku_near_10_v_per_rad() {
    use hydromuscle_models::control::tuning::{UltimateGain, tyreus_luyben_pi};
    use hydromuscle_models::control::{ControllerParams, GainTable};
    let gains = tyreus_luyben_pi(UltimateGain {
        gain: 10.0,
        period: 0.25,
    });
    let mut p = chapter3(ControllerKind::Pi);
    p.controller = ControllerParams::Pi {
        gains: GainTable::uniform(gains),
    };
    let at = |f: f64| {
        let sine = SineReference::chapter3_tracking(deg(0.0), f);
        tracking_point(&p, sine, 4.0 + 2.0 / f.min(1.0), 2).unwrap()
    };
    let (e, q, h) = (at(0.125), at(0.25), at(1.0));
    eprintln!("1/8 Hz {e:?}\n1/4 Hz {q:?}\n1 Hz {h:?}");
    assert!(
        e.amplitude_ratio_db > 0.5,
        "overshoot at 1/8 Hz: {}",
        e.amplitude_ratio_db
    );
    assert!(h.amplitude_ratio_db > -14.0 && h.amplitude_ratio_db < -8.0);
    assert!(q.phase_lag > 25.0 && q.phase_lag < 80.0, "{}", q.phase_lag);
    assert!(h.rms_error > deg(3.0), "{}", h.rms_error.to_degrees());
    let m = smooth_step_response(&p, SmoothStepReference::eq_3_9(), 9.0).unwrap();
    eprintln!("{m:?}");
    assert!(
        m.rise_time.unwrap() > 0.5 && m.rise_time.unwrap() < 1.2,
        "{m:?}"
    );
    assert!(
        m.overshoot_percent > 15.0 && m.overshoot_percent < 40.0,
        "{m:?}"
    );
}

/// Phase lag (deg) and amplitude ratio of the arm behind the reference over
/// `[t0, t1]` (least-squares sine fits, `hydromuscle_signal::BodePoint::from_sine_fits`).
fn lag_and_gain(s: &mut System, f: f64, t0: f64, t1: f64) -> (f64, f64) {
    let (mut ts, mut th, mut rf) = (Vec::new(), Vec::new(), Vec::new());
    run(s, t1, |s| {
        let o = s.outputs();
        if o.time >= t0 {
            ts.push(o.time);
            th.push(o.angle);
            rf.push(o.reference_angle);
        }
    });
    let p = BodePoint::from_sine_fits(
        Trace::new("angle", &ts, &th).unwrap(),
        Trace::new("reference", &ts, &rf).unwrap(),
        f,
    )
    .unwrap();
    (p.phase_lag_deg, p.amplitude_ratio)
}

/// Sec 3.5.1-3.5.2, Fig 3.8-3.11: the PI loop lags the reference and the feedforward
/// removes (most of) the lag. Shortfall, quantitative: with Tyreus-Luyben gains from the
/// simulated ultimate-gain test the simulated PI loop is much faster than the rig's (the
/// thesis: 67 deg lag at 1/4 Hz, -3 dB at 3/8 Hz; here about 2 deg at 1/4 Hz and 20 deg at
/// 1 Hz), so only the ordering is checked.
#[test]
fn feedforward_reduces_the_phase_lag_of_pi_qualitatively() {
    for (f, t0, t1) in [(0.25, 4.0, 12.0), (1.0, 5.0, 9.0)] {
        let reference = ReferenceParams::Sine(SineReference::chapter3_tracking(deg(0.0), f));
        let mut lags = Vec::new();
        for kind in [ControllerKind::Pi, ControllerKind::PiFeedforward] {
            let p = SystemParams::chapter3(kind, reference.clone()).unwrap();
            let mut s = System::new(p).unwrap();
            let (lag, gain) = lag_and_gain(&mut s, f, t0, t1);
            eprintln!("{f} Hz {kind:?}: lag {lag:.2} deg, amplitude ratio {gain:.3}");
            lags.push(lag);
        }
        if f == 1.0 {
            assert!(lags[0] > 1.0, "PI lags at 1 Hz: {}", lags[0]);
            assert!(
                lags[1].abs() < 0.5 * lags[0],
                "PI+FF {} vs PI {}",
                lags[1],
                lags[0]
            );
        }
    }
}

/// 5 % settling time (s after the step's midpoint) and overshoot (%) of the smooth
/// step of Eq 3.9 (Table 3.2's definitions, `hydromuscle_signal::step`, against the
/// ideal step at the midpoint).
fn settling_and_overshoot_over_4_s(kind: ControllerKind) -> (f64, f64) {
    // Start-up ramp to -5 deg over 4 s, then Eq 3.9 (which is at -5 deg until ~5.2 s).
    let st = SmoothStepReference::eq_3_9();
    let mut p = SystemParams::chapter3(kind, ReferenceParams::SmoothStep(st.clone())).unwrap();
    // the model's limit options (see cascade_settles_fastest_...)
    p.control_options = ControlOptions::limited();
    let mut s = System::new(p).unwrap();
    run(&mut s, 5.0, |_| {});
    let (mut t, mut angle) = (Vec::new(), Vec::new());
    run(&mut s, 4.0, |s| {
        let o = s.outputs();
        t.push(o.time);
        angle.push(o.angle);
    });
    let step = Step::ideal(st.time, st.initial_angle(), st.final_angle());
    let m = StepMetrics::table_3_2(&step, Trace::new("angle", &t, &angle).unwrap());
    (
        m.settling_time.expect("settled within 4 s"),
        m.overshoot_percent,
    )
}

/// Sec 3.5.3, Table 3.2: the cascaded PI-P + FF settles faster than PI.
#[test]
fn cascade_settles_faster_than_pi_on_the_smooth_step() {
    let (ts_pi, os_pi) = settling_and_overshoot_over_4_s(ControllerKind::Pi);
    let (ts_ff, os_ff) = settling_and_overshoot_over_4_s(ControllerKind::PiFeedforward);
    let (ts_c, os_c) = settling_and_overshoot_over_4_s(ControllerKind::PiPFeedforward);
    eprintln!(
        "settling 5 %: PI {ts_pi:.3} s ({os_pi:.1} %), PI+FF {ts_ff:.3} s ({os_ff:.1} %), PI-P+FF {ts_c:.3} s ({os_c:.1} %)"
    );
    assert!(ts_c < ts_pi, "PI-P+FF {ts_c} s vs PI {ts_pi} s");
}
