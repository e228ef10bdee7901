//! Prints the issue 16 comparison on the chapter 2 lift: every controller of
//! `studies::mpc_recruitment` at the given loads (default 4.54 6.80 9.07 kg).
//!
//! `cargo run --release -p hydromuscle-models --example mpc_compare -- [--cycles N] [--only mpc] [--load-factor F] [LOAD ...]`

use hydromuscle_models::studies::lift::LiftOptions;
use hydromuscle_models::studies::mpc_recruitment::{LiftController, compare_one};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let mut loads = Vec::new();
    let mut o = LiftOptions {
        cycles: 2,
        ..LiftOptions::default()
    };
    let (mut only, mut factor) = (None, 1.0);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--cycles" => o.cycles = args.next().ok_or("--cycles N")?.parse()?,
            "--only" => only = Some(args.next().ok_or("--only NAME")?),
            "--load-factor" => factor = args.next().ok_or("--load-factor F")?.parse()?,
            s => loads.push(s.parse::<f64>()?),
        }
    }
    if loads.is_empty() {
        loads = vec![4.54, 6.80, 9.07];
    }
    println!(
        "load_kg controller rms_deg post_upshift_rms_deg phase_lag_deg shifts_per_cycle efficiency solve_median_ms solve_max_ms"
    );
    for &m in &loads {
        for c in LiftController::ALL {
            if only.as_deref().is_some_and(|n| n != c.name()) {
                continue;
            }
            let r = compare_one(m, c, factor, &o)?;
            let x = &r.metrics;
            println!(
                "{m:.2} {} {:.3} {:.3} {:.1} {:.1} {:.4} {:.3} {:.3}",
                c.name(),
                x.rms_error.to_degrees(),
                x.post_upshift_rms.to_degrees(),
                x.phase_lag.to_degrees(),
                x.shifts_per_cycle(o.cycles),
                x.efficiency,
                x.solve_time_median * 1e3,
                x.solve_time_max * 1e3,
            );
        }
    }
    Ok(())
}
