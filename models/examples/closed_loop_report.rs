//! Prints the closed-loop reproduction of sec 2.6 (Table 2.2, Fig 2.15-2.16) and sec 3.5
//! (Fig 3.8-3.13, Table 3.2) with the built-in arm and the preset's tuned gains, beside
//! the thesis's numbers.
//! `cargo run --release -p hydromuscle-models --example closed_loop_report`
use hydromuscle_models::control::frequency_response::tracking_point;
use hydromuscle_models::control::rig_gains;
use hydromuscle_models::control::step_metrics::smooth_step_response;
use hydromuscle_models::recruitment::RecruitmentParams;
use hydromuscle_models::reference::{SineReference, SmoothStepReference};
use hydromuscle_models::system::{ControllerKind, System, SystemParams};
use hydromuscle_models::units::deg;

fn lift(load: f64, rec: RecruitmentParams) -> (f64, [f64; 3], usize) {
    let mut s = System::new(SystemParams::chapter2_lift(load, rec).unwrap()).unwrap();
    s.advance(8.0).unwrap(); // ramp + one cycle
    let _ = s.take_shift_events();
    let (w0, e0) = (
        s.bundle().ledger().positive_work,
        s.bundle().ledger().supply_energy,
    );
    let mut lv = [0.0; 3];
    let n = 20_000; // five cycles, as in sec 2.6.1
    for _ in 0..n {
        s.advance(1e-3).unwrap();
        lv[(s.recruitment().level() - 1).min(2)] += 100.0 / n as f64;
    }
    let l = s.bundle().ledger();
    (
        (l.positive_work - w0) / (l.supply_energy - e0),
        lv,
        s.take_shift_events().len(),
    )
}

const KINDS: [ControllerKind; 3] = [
    ControllerKind::Pi,
    ControllerKind::PiFeedforward,
    ControllerKind::PiPFeedforward,
];

fn chapter3(kind: ControllerKind) -> SystemParams {
    SystemParams::chapter3(
        kind,
        hydromuscle_models::reference::ReferenceParams::External,
    )
    .unwrap()
}

fn main() {
    println!("sec 2.6: 1/4 Hz lift -25..+5 deg, five steady cycles");
    println!("load kg | SEM eff | VR eff | VR time in RL1/RL2/RL3 % | shifts");
    let (mut a_sem, mut a_vr) = (0.0, 0.0);
    for load in [2.27, 4.54, 6.80, 9.07] {
        let (e_sem, _, _) = lift(load, RecruitmentParams::Sem);
        let (e_vr, lv, n) = lift(load, RecruitmentParams::seed_variable(3));
        a_sem += e_sem / 4.0;
        a_vr += e_vr / 4.0;
        println!(
            "{load:7.2} | {e_sem:7.3} | {e_vr:6.3} | {:5.1} {:5.1} {:5.1} | {n}",
            lv[0], lv[1], lv[2]
        );
    }
    println!(
        "average over 2.27..9.07 kg: SEM {a_sem:.3}, VR {a_vr:.3} (seed over 0..9.07 kg: 0.39, 0.57)"
    );
    let sem = SystemParams::chapter2_lift(4.54, RecruitmentParams::Sem).unwrap();
    let p = tracking_point(&sem, SineReference::chapter2_lift(), 8.0, 2).unwrap();
    println!(
        "SEM 4.54 kg lift, PI: phase lag {:.1} deg (seed, Fig 2.15 a: about 59 deg), amplitude ratio {:.2} dB, RMS error {:.2} deg",
        p.phase_lag,
        p.amplitude_ratio_db,
        p.rms_error.to_degrees()
    );

    let c3 = rig_gains::rig_gains().unwrap().chapter3;
    println!(
        "\nsec 3.5: SEM at 7.6 bar, 4.54 kg, 10 deg peak-to-peak about 0 deg; PI gains kp {:.2} V/rad, ki {:.2} V/rad/s from Ku {:.1} V/rad, Pu {:.3} s",
        c3.pi.kp.value, c3.pi.ki.value, c3.pi.ku.value, c3.pi.pu.value
    );
    println!(
        "Fig 3.11 (seed): PI -3 dB at 3/8 Hz, overshoot at 1/8 Hz, -11 dB at 1 Hz, lag 67 deg at 1/4 Hz, RMS error > 4 deg; FF and PI-P+FF near 0 dB, RMS < 1 deg"
    );
    println!(
        "controller     | f Hz | amplitude dB | lag deg | RMS err deg | max |u| V | P/P_S range"
    );
    for kind in KINDS {
        let base = chapter3(kind);
        let mut bw: Option<f64> = None;
        for k in 1..=8 {
            let f = k as f64 / 8.0;
            let sine = SineReference::chapter3_tracking(deg(0.0), f);
            let t = tracking_point(&base, sine, 4.0 + 2.0 / f.min(1.0), 2).unwrap();
            if bw.is_none() && t.amplitude_ratio_db < -3.0 {
                bw = Some(f);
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
        "Fig 3.13 (seed): |u| < 1.5 V at 1 Hz for all controllers; P/P_S spans a range wider than Merritt's"
    );

    println!("\nTable 3.2, smooth step of Eq 3.9 (times after the step's midpoint, 5.4 s)");
    println!("controller     | rise 0->100 % s | delay s | settling 5 % s | overshoot % | seed");
    let seed = [
        "0.88 / 0.26 / 7.52 / 22.8",
        "0.61 / 0.13 / 7.38 / 13.8",
        "0.27 / 0.16 / 1.81 / 20.3",
    ];
    for (kind, seed) in KINDS.into_iter().zip(seed) {
        let m = smooth_step_response(&chapter3(kind), SmoothStepReference::eq_3_9(), 9.0).unwrap();
        println!(
            "{:14} | {:15.3} | {:7.3} | {:14.3} | {:11.1} | {seed}",
            format!("{kind:?}"),
            m.rise_time,
            m.delay_time,
            m.settling_time,
            m.overshoot
        );
    }
}
