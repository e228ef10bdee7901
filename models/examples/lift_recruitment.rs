//! Table 2.2 / Fig 2.16 measurement of the chapter 2 lift (sec 2.6.1): for every load,
//! SEM and variable recruitment, the time spent in each recruitment level, the shifts
//! per cycle, the efficiency (Eq 2.16, 2.19, 2.20) and the supply pressure range, over
//! steady cycles after the start-up ramp and one cycle.
//! `cargo run --release --example lift_recruitment [cycles]`
//!
//! It runs `SystemParams::chapter2_lift`, i.e. the **simulated** Tyreus-Luyben gains
//! (`GainSet::SimulatedTuning`), not the hardware set the shipped scenarios and the
//! report's lifts use: its shift counts are those of the ten-times-stiffer loops (README,
//! Known limits); `shift_trace --gains hardware` traces the other set.
use hydromuscle_models::recruitment::RecruitmentParams;
use hydromuscle_models::rig::system_presets::STARTUP_RAMP;
use hydromuscle_models::system::{System, SystemParams};

struct Row {
    eta: f64,
    levels: [f64; 3],
    shifts_per_cycle: f64,
    ps_min: f64,
    ps_nom: f64,
    p_unit_max: f64,
    rms_error_deg: f64,
}

fn lift(load: f64, rec: RecruitmentParams, cycles: usize) -> Row {
    let p = SystemParams::chapter2_lift(load, rec).unwrap();
    let ps_nom = p.bundle.supply.pressure;
    let mut s = System::new(p).unwrap();
    s.advance(STARTUP_RAMP + 4.0).unwrap(); // ramp + one cycle (sec 2.6.1: "after about one to two full cycles")
    let _ = s.take_shift_events();
    let (w0, e0) = (s.positive_mechanical_work(), s.supply_energy());
    let mut lv = [0.0; 3];
    let n = cycles * 4000;
    let (mut ps_min, mut p_unit_max, mut se) = (f64::MAX, 0.0f64, 0.0);
    for _ in 0..n {
        s.advance(1e-3).unwrap();
        lv[(s.recruitment().level() - 1).min(2)] += 100.0 / n as f64;
        let o = s.outputs();
        ps_min = ps_min.min(o.supply_pressure);
        for &pu in &o.unit_pressure {
            p_unit_max = p_unit_max.max(pu);
        }
        se += (o.reference_angle - o.angle).powi(2);
    }
    Row {
        eta: (s.positive_mechanical_work() - w0) / (s.supply_energy() - e0),
        levels: lv,
        shifts_per_cycle: s.take_shift_events().len() as f64 / cycles as f64,
        ps_min,
        ps_nom,
        p_unit_max,
        rms_error_deg: (se / n as f64).sqrt().to_degrees(),
    }
}

fn main() {
    let cycles: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(2);
    println!("sec 2.6.1 lift, 1/4 Hz -25..+5 deg, {cycles} steady cycles after ramp + 1 cycle");
    println!(
        "gains: simulated Tyreus-Luyben tuning (GainSet::SimulatedTuning), not the hardware set"
    );
    println!(
        "load kg | mode | eta   | RL1 %  RL2 %  RL3 % | shifts/cycle | min P_S/P_nom | max P_unit/P_nom | RMS err deg"
    );
    for load in [0.0, 2.27, 4.54, 6.80, 9.07] {
        for (name, rec) in [
            ("SEM", RecruitmentParams::Sem),
            ("VR ", RecruitmentParams::thesis_variable(3)),
        ] {
            let r = lift(load, rec, cycles);
            println!(
                "{load:7.2} | {name}  | {:.3} | {:5.1} {:5.1} {:5.1} | {:12.1} | {:13.3} | {:16.3} | {:.2}",
                r.eta,
                r.levels[0],
                r.levels[1],
                r.levels[2],
                r.shifts_per_cycle,
                r.ps_min / r.ps_nom,
                r.p_unit_max / r.ps_nom,
                r.rms_error_deg
            );
        }
    }
    println!(
        "thesis Table 2.2 (VR): 0, 2.27 kg 100/0/0; 4.54 kg 27/73/0; 6.80 kg 0/57/43; 9.07 kg 0/34/66"
    );
}
