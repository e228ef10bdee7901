//! Prints the issue 16 comparison on the chapter 2 lift: every case of
//! `studies::mpc_recruitment::ComparisonCase::all` (the thesis's controllers with
//! variable recruitment, pre-fill, the MPC with a perfect estimate, with the load
//! +-10 % and with the arm's weight unknown) at the given loads (default 4.54 6.80
//! 9.07 kg), and the per-sample cost of PI-P + FF beside the MPC's solve time.
//!
//! `cargo run --release -p hydromuscle-models --example mpc_compare -- [--cycles N] [--only LABEL] [LOAD ...]`

use hydromuscle_models::studies::lift::LiftOptions;
use hydromuscle_models::studies::mpc_recruitment::ComparisonCase;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let mut loads = Vec::new();
    let mut o = LiftOptions {
        cycles: 2,
        ..LiftOptions::default()
    };
    let mut only = None;
    while let Some(a) = args.next() {
        match a.as_str() {
            "--cycles" => o.cycles = args.next().ok_or("--cycles N")?.parse()?,
            "--only" => only = Some(args.next().ok_or("--only LABEL")?),
            s => loads.push(s.parse::<f64>()?),
        }
    }
    if loads.is_empty() {
        loads = vec![4.54, 6.80, 9.07];
    }
    println!(
        "load_kg case rms_deg post_upshift_rms_deg phase_lag_deg shifts_per_cycle efficiency solve_median_ms solve_max_ms wall_s"
    );
    for &m in &loads {
        for c in ComparisonCase::all() {
            let label = c.label();
            if only.as_deref().is_some_and(|n| n != label) {
                continue;
            }
            let t = std::time::Instant::now();
            let r = c.run(m, &o)?;
            let x = &r.metrics;
            println!(
                "{m:.2} {label} {:.3} {:.3} {:.2} {:.1} {:.4} {:.3} {:.3} {:.1}",
                x.rms_error.to_degrees(),
                x.post_upshift_rms.to_degrees(),
                x.phase_lag.to_degrees(),
                x.shifts_per_cycle(o.cycles),
                x.efficiency,
                x.solve_time_median * 1e3,
                x.solve_time_max * 1e3,
                t.elapsed().as_secs_f64(),
            );
        }
    }
    Ok(())
}
