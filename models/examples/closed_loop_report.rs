//! Prints the closed-loop reproduction of sec 2.6 (Table 2.2, Fig 2.15-2.16) and sec 3.5
//! (Fig 3.8-3.13, Table 3.2) with the built-in arm and the preset's tuned gains, beside
//! the thesis's numbers, for both gain sets (`rig::gains`): the simulated
//! Tyreus-Luyben tuning and the hardware ultimate gain (the chapter 3 PI's `K_u,hw`
//! identified from Fig 3.11's -11 dB at 1 Hz, every other loop derived from it as
//! `rig::gains` describes).
//! Lifts via `lift::run_lift`, the future-work options, then the chapter 3 sweep.
//! `cargo run --release -p hydromuscle-models --example closed_loop_report`
use hydromuscle_models::control::ControllerKind;
use hydromuscle_models::physics::supply::{SupplyModel, SupplyParams};
use hydromuscle_models::recruitment::{RecruitmentParams, RecruitmentThresholds};
use hydromuscle_models::reference::{SineReference, SmoothStepReference};
use hydromuscle_models::rig::gains::{self as rig_gains, GainSet};
use hydromuscle_models::studies::frequency_response::tracking_point;
use hydromuscle_models::studies::lift::{LiftOptions, run_lift};
use hydromuscle_models::studies::operating_efficiency::average_operating_efficiency;
use hydromuscle_models::studies::step_response::smooth_step_response;
use hydromuscle_models::system::SystemParams;
use hydromuscle_models::units::{bar, deg, psi};
const KINDS: [ControllerKind; 3] = [
    ControllerKind::Pi,
    ControllerKind::PiFeedforward,
    ControllerKind::PiPFeedforward,
];

fn chapter3(kind: ControllerKind, set: GainSet) -> SystemParams {
    SystemParams::chapter3_with_gains(
        kind,
        hydromuscle_models::reference::ReferenceParams::External,
        set,
    )
    .unwrap()
}
/// One summary row: what, the thesis's value, this set's value.
type Row = (String, &'static str, String);

/// Prints the full report for `set` and returns its summary rows.
fn report(set: GainSet) -> Vec<Row> {
    let mut rows: Vec<Row> = Vec::new();
    lift_report(set, &mut rows);
    tracking_report(set, &mut rows);
    step_report(set, &mut rows);
    rows
}

/// Sec 2.6: the lifts per load, their averages and the SEM's lag at 4.54 kg.
fn lift_report(set: GainSet, rows: &mut Vec<Row>) {
    let thesis_split = [
        ("2.27", "100/0/0"),
        ("4.54", "27/73/0"),
        ("6.80", "0/57/43"),
        ("9.07", "0/34/66"),
    ];
    println!(
        "\n=== gain set {set:?} (r = {:.4}) ===",
        set.ratio().unwrap()
    );
    println!("sec 2.6: 1/4 Hz lift -25..+5 deg, five steady cycles (lift::run_lift)");
    println!(
        "load kg | SEM eff | VR eff | VR time in RL1/RL2/RL3 % | shifts/cycle | upshift lag s | VR lag deg | SEM lag deg"
    );
    let o = LiftOptions {
        gain_set: set,
        ..LiftOptions::default()
    };
    let (mut a_sem, mut a_vr) = (0.0, 0.0);
    for load in [2.27, 4.54, 6.80, 9.07] {
        let sem = run_lift(load, RecruitmentParams::Sem, &o).unwrap();
        let vr = run_lift(load, RecruitmentParams::thesis_variable(3), &o).unwrap();
        a_sem += sem.efficiency / 4.0;
        a_vr += vr.efficiency / 4.0;
        let t = &vr.time_in_level;
        let thesis = thesis_split
            .iter()
            .find(|(l, _)| *l == format!("{load:.2}"))
            .map_or("?", |(_, s)| *s);
        rows.push((
            format!("Table 2.2 RL1/RL2/RL3 % at {load:.2} kg"),
            thesis,
            format!(
                "{:.0}/{:.0}/{:.0}",
                100.0 * t[0],
                100.0 * t[1],
                100.0 * t[2]
            ),
        ));
        rows.push((
            format!("VR shifts per cycle at {load:.2} kg"),
            if load < 3.0 { "0" } else { "about 2" },
            format!("{:.1}", vr.shifts_per_cycle(o.cycles)),
        ));
        println!(
            "{load:7.2} | {:7.3} | {:6.3} | {:5.1} {:5.1} {:5.1} | {:12.1} | {:.3} | {:.1} | {:.1}",
            sem.efficiency,
            vr.efficiency,
            100.0 * t[0],
            100.0 * t[1],
            100.0 * t[2],
            vr.shifts_per_cycle(o.cycles),
            vr.upshift_lag,
            vr.phase_lag.to_degrees(),
            sem.phase_lag.to_degrees()
        );
    }
    println!(
        "average over 2.27..9.07 kg: SEM {a_sem:.3}, VR {a_vr:.3} (thesis over 0..9.07 kg: 0.39, 0.57); Table 2.2 (thesis): 4.54 kg about 2 shifts per cycle"
    );

    rows.push((
        "average efficiency SEM / VR".to_string(),
        "0.39 / 0.57",
        format!("{a_sem:.2} / {a_vr:.2}"),
    ));
    let sem = SystemParams::chapter2_lift_with_gains(4.54, RecruitmentParams::Sem, set).unwrap();
    let p = tracking_point(&sem, SineReference::chapter2_lift(), 8.0, 2).unwrap();
    rows.push((
        "SEM lift lag at 4.54 kg, deg".to_string(),
        "about 59",
        format!("{:.1}", p.phase_lag),
    ));
    println!(
        "SEM 4.54 kg lift, PI: phase lag {:.1} deg (thesis, Fig 2.15 a: about 59 deg), amplitude ratio {:.2} dB, RMS error {:.2} deg",
        p.phase_lag,
        p.amplitude_ratio_db,
        p.rms_error.to_degrees()
    );
}

/// Sec 3.5: the chapter 3 sweep 1/8..1 Hz per controller (Fig 3.11, 3.13).
fn tracking_report(set: GainSet, rows: &mut Vec<Row>) {
    let c3 = rig_gains::rig_gains().unwrap().chapter3;
    let r = set.ratio().unwrap();
    println!(
        "\nsec 3.5: SEM at 7.6 bar, 4.54 kg, 10 deg peak-to-peak about 0 deg; PI gains kp {:.2} V/rad, ki {:.2} V/rad/s from Ku {:.1} V/rad, Pu {:.3} s",
        r * c3.pi.kp.value,
        r * c3.pi.ki.value,
        r * c3.pi.ku.value,
        c3.pi.pu.value
    );
    println!(
        "Fig 3.11 (thesis): PI -3 dB at 3/8 Hz, overshoot at 1/8 Hz, -11 dB at 1 Hz, lag 67 deg at 1/4 Hz, RMS error > 4 deg; FF and PI-P+FF near 0 dB, RMS < 1 deg"
    );
    println!(
        "controller     | f Hz | amplitude dB | lag deg | RMS err deg | max |u| V | P/P_S range"
    );
    for kind in KINDS {
        let base = chapter3(kind, set);
        let mut bw: Option<f64> = None;
        for k in 1..=8 {
            let f = k as f64 / 8.0;
            let sine = SineReference::chapter3_tracking(deg(0.0), f);
            let t = tracking_point(&base, sine, 4.0 + 2.0 / f.min(1.0), 2).unwrap();
            if bw.is_none() && t.amplitude_ratio_db < -3.0 {
                bw = Some(f);
            }
            if kind == ControllerKind::Pi {
                let thesis = match k {
                    1 => "overshoot",
                    2 => "lag 67 deg",
                    3 => "-3 dB",
                    8 => "-11 dB (fitted)",
                    _ => "",
                };
                if !thesis.is_empty() {
                    rows.push((
                        format!("PI at {f:.3} Hz: dB / lag deg"),
                        thesis,
                        format!("{:.1} / {:.1}", t.amplitude_ratio_db, t.phase_lag),
                    ));
                }
            }
            println!(
                "{:14} | {f:5.3} | {:12.2} | {:7.1} | {:11.2} | {:9.2} | {:.2}..{:.2}",
                format!("{kind:?}"),
                t.amplitude_ratio_db,
                t.phase_lag,
                t.rms_error.to_degrees(),
                t.max_command,
                t.min_pressure_ratio,
                t.max_pressure_ratio
            );
        }
        println!(
            "{kind:?}: first 1/8 Hz point below -3 dB: {}",
            bw.map_or("none up to 1 Hz".to_string(), |f| format!("{f} Hz"))
        );
    }
    println!(
        "Fig 3.13 (thesis): |u| < 1.5 V at 1 Hz for all controllers; P/P_S spans a range wider than Merritt's"
    );
}

/// Table 3.2: the smooth step of Eq 3.9 per controller.
fn step_report(set: GainSet, rows: &mut Vec<Row>) {
    println!("\nTable 3.2, smooth step of Eq 3.9 (times after the step's midpoint, 5.4 s)");
    println!("controller     | rise 0->100 % s | delay s | settling 5 % s | overshoot % | thesis");
    let thesis = [
        "0.88 / 0.26 / 7.52 / 22.8",
        "0.61 / 0.13 / 7.38 / 13.8",
        "0.27 / 0.16 / 1.81 / 20.3",
    ];
    for (kind, thesis) in KINDS.into_iter().zip(thesis) {
        let m =
            smooth_step_response(&chapter3(kind, set), SmoothStepReference::eq_3_9(), 9.0).unwrap();
        rows.push((
            format!("{kind:?} step rise / settle s / overshoot %"),
            match kind {
                ControllerKind::Pi => "0.88 / 7.52 / 22.8",
                ControllerKind::PiFeedforward => "0.61 / 7.38 / 13.8",
                ControllerKind::PiPFeedforward => "0.27 / 1.81 / 20.3",
            },
            format!(
                "{:.2} / {:.2} / {:.1}",
                m.rise_time.unwrap_or(f64::NAN),
                m.settling_time.unwrap_or(f64::NAN),
                m.overshoot_percent
            ),
        ));
        println!(
            "{:14} | {:15.3} | {:7.3} | {:14.3} | {:11.1} | {thesis}",
            format!("{kind:?}"),
            m.rise_time.unwrap_or(f64::NAN),
            m.delay_time.unwrap_or(f64::NAN),
            m.settling_time.unwrap_or(f64::NAN),
            m.overshoot_percent
        );
    }
}

fn future_work() {
    println!("\nfuture direction 4: pre-filling the next unit from 70 % of P_S");
    let pre = RecruitmentParams::Variable(RecruitmentThresholds::thesis(3).with_prefill(0.7));
    for set in [GainSet::SimulatedTuning, GainSet::HardwareUltimateGain] {
        let o = LiftOptions {
            gain_set: set,
            ..LiftOptions::default()
        };
        for load in [4.54, 6.80, 9.07] {
            let vr = run_lift(load, pre.clone(), &o).unwrap();
            let t = &vr.time_in_level;
            println!(
                "{set:?} {load:7.2} kg: eff {:.3}, RL1/RL2/RL3 {:.1} {:.1} {:.1} %, {:.1} shifts/cycle, upshift lag {:.3} s, RMS error {:.2} deg",
                vr.efficiency,
                100.0 * t[0],
                100.0 * t[1],
                100.0 * t[2],
                vr.shifts_per_cycle(o.cycles),
                vr.upshift_lag,
                vr.rms_error.to_degrees()
            );
        }
    }

    println!("\nfuture direction 5: load-sensing pump (margin 0.7 bar, max 827 kPa)");
    let ls = LiftOptions {
        supply: Some(SupplyParams {
            pressure: psi(120.0),
            tank_pressure: 0.0,
            model: SupplyModel::LoadSensing { margin: bar(0.7) },
        }),
        ..LiftOptions::default()
    };
    for load in [2.27, 4.54, 6.80, 9.07] {
        let sem = run_lift(load, RecruitmentParams::Sem, &ls).unwrap();
        let vr = run_lift(load, RecruitmentParams::thesis_variable(3), &ls).unwrap();
        println!(
            "{load:7.2} kg: SEM {:.3}, VR {:.3}",
            sem.efficiency, vr.efficiency
        );
    }

    println!(
        "\nfuture direction 2: n units of 2 fibers, loads 2.27/4.54/6.80 kg x n/3, ideal 827 kPa rail"
    );
    for n in [1usize, 2, 3, 4, 6, 8, 10] {
        let (mut vr, mut sem) = (0.0, 0.0);
        for l3 in [2.27, 4.54, 6.80] {
            let o = LiftOptions {
                layout: Some((n, 2)),
                supply: Some(SupplyParams::ideal(psi(120.0))),
                gains_from_sem_at: Some(l3),
                ..LiftOptions::default()
            };
            let load = l3 * n as f64 / 3.0;
            vr += run_lift(load, RecruitmentParams::thesis_variable(n), &o)
                .unwrap()
                .efficiency
                / 3.0;
            sem += run_lift(load, RecruitmentParams::Sem, &o)
                .unwrap()
                .efficiency
                / 3.0;
        }
        println!(
            "n = {n:2}: VR {vr:.3}, SEM {sem:.3}, Eq 2.6 (throttling only) {:.3}",
            average_operating_efficiency(n).unwrap()
        );
    }
}

fn main() {
    let sim = report(GainSet::SimulatedTuning);
    let hw = report(GainSet::HardwareUltimateGain);
    println!(
        "\n=== side by side: simulated tuning vs hardware ultimate gain (one r from Fig 3.11's 1 Hz point) ==="
    );
    println!(
        "{:42} | {:20} | {:20} | {:20}",
        "", "thesis", "simulated tuning", "hardware Ku"
    );
    for ((what, thesis, a), (_, _, b)) in sim.iter().zip(&hw) {
        println!("{what:50} | {thesis:20} | {a:20} | {b:20}");
    }
    println!("\n=== future work (simulated tuning unless named) ===");
    future_work();
}
