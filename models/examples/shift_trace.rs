//! Millisecond trace of a window of one chapter 2 lift around its recruitment shifts:
//! level, effective pressure over the measured supply pressure, unit pressures, valve
//! command, spools, angle, arm rate, tension.
//! `cargo run --release --example shift_trace [load_kg] [t_from_s] [t_to_s] [stride_ms] [sem|vr]`
use hydromuscle_models::recruitment::RecruitmentParams;
use hydromuscle_models::system::{System, SystemParams};

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let arg = |i: usize, d: f64| a.get(i).and_then(|s| s.parse().ok()).unwrap_or(d);
    let (load, t0, t1, stride) = (arg(1, 4.54), arg(2, 8.0), arg(3, 12.0), arg(4, 1.0));
    let rec = match a.get(5).map(String::as_str) {
        Some("sem") => RecruitmentParams::Sem,
        Some(l) if l.starts_with("rl") => RecruitmentParams::Fixed {
            level: l[2..].parse().unwrap_or(1),
        },
        _ => {
            let mut th = hydromuscle_models::recruitment::RecruitmentThresholds::seed(3);
            // PREFILL=<threshold fraction> turns on pre-filling (future direction 4)
            th.prefill_threshold = std::env::var("PREFILL")
                .ok()
                .and_then(|s| s.parse().ok())
                .unwrap_or(0.0);
            RecruitmentParams::Variable(th)
        }
    };
    let p = SystemParams::chapter2_lift(load, rec).unwrap();
    let mut s = System::new(p).unwrap();
    s.advance(t0).unwrap();
    println!(
        "t | ref | angle | rate deg/s | RL | Peff/PS | P1 P2 P3 /PS | PS kPa | cmd | x1 x2 x3 | F N | Q_S l/min"
    );
    let n = ((t1 - t0) / 1e-3).round() as usize;
    for k in 0..n {
        s.advance(1e-3).unwrap();
        for e in s.take_shift_events() {
            println!(
                "  shift {} -> {} at {:.3}, Peff/PS {:.3}",
                e.from,
                e.to,
                e.time,
                e.effective_pressure / e.supply_pressure
            );
        }
        if k % (stride as usize).max(1) == 0 {
            let o = s.outputs();
            let ps = o.supply_pressure;
            let pe = s.recruitment().effective_pressure(&o.unit_pressure);
            let g = |v: &Vec<f64>, i: usize| v.get(i).copied().unwrap_or(0.0);
            println!(
                "{:.3} | {:6.2} | {:6.2} | {:7.1} | {} | {:.3} | {:.3} {:.3} {:.3} | {:.0} | {:6.2} | {:5.2} {:5.2} {:5.2} | {:7.1} | {:.2}",
                o.time,
                o.reference_angle.to_degrees(),
                o.angle.to_degrees(),
                o.angular_rate.to_degrees(),
                o.recruitment_level,
                pe / ps,
                g(&o.unit_pressure, 0) / ps,
                g(&o.unit_pressure, 1) / ps,
                g(&o.unit_pressure, 2) / ps,
                ps / 1e3,
                o.control.command,
                g(&o.spool_position, 0),
                g(&o.spool_position, 1),
                g(&o.spool_position, 2),
                o.total_tension,
                o.supply_flow * 6e4
            );
        }
    }
}
