//! Time series of one chapter 2 lift (sec 2.6.1, Fig 2.15 b-d): angle, reference,
//! recruitment level, unit and supply pressures, valve command, tension, every
//! `stride` ms. `cargo run --release --example lift_trace [load_kg] [t_end_s] [stride_ms]`
use hydromuscle_models::recruitment::RecruitmentParams;
use hydromuscle_models::system::{System, SystemParams};

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let load: f64 = a.get(1).and_then(|s| s.parse().ok()).unwrap_or(4.54);
    let t_end: f64 = a.get(2).and_then(|s| s.parse().ok()).unwrap_or(12.0);
    let stride: usize = a.get(3).and_then(|s| s.parse().ok()).unwrap_or(20);
    let p = SystemParams::chapter2_lift(load, RecruitmentParams::thesis_variable(3)).unwrap();
    let ps0 = p.bundle.supply.pressure;
    let mut s = System::new(p).unwrap();
    println!(
        "t s | ref deg | angle deg | RL | P1 P2 P3 / P_nom | P_S / P_nom | cmd V | tension N | slack"
    );
    let n = (t_end / 1e-3).round() as usize;
    for k in 0..n {
        s.advance(1e-3).unwrap();
        for e in s.take_shift_events() {
            println!(
                "  shift {} -> {} at {:.3} s, P_eff/P_S {:.3}",
                e.from,
                e.to,
                e.time,
                e.effective_pressure / e.supply_pressure
            );
        }
        if k % stride == 0 {
            let o = s.outputs();
            let sl: String = o
                .fiber_slack
                .iter()
                .map(|&b| if b { 'S' } else { '.' })
                .collect();
            println!(
                "{:.3} | {:6.2} | {:6.2} | {} | {:.3} {:.3} {:.3} | {:.3} | {:6.2} | {:7.1} | {sl}",
                o.time,
                o.reference_angle.to_degrees(),
                o.angle.to_degrees(),
                o.recruitment_level,
                o.unit_pressure[0] / ps0,
                o.unit_pressure.get(1).copied().unwrap_or(0.0) / ps0,
                o.unit_pressure.get(2).copied().unwrap_or(0.0) / ps0,
                o.supply_pressure / ps0,
                o.valve_command[0],
                o.total_tension
            );
        }
    }
}
