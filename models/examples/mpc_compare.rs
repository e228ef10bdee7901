//! Prints the MPC comparison on the chapter 2 lift: every case of
//! `studies::mpc_recruitment::ComparisonCase::all` (the thesis's controllers with
//! variable recruitment, pre-fill, the MPC with a perfect estimate, with the load
//! +-10 % and with the arm's weight unknown) at the given loads (default 4.54 6.80
//! 9.07 kg), and the per-sample cost of PI-P + FF beside the MPC's solve time.
//!
//! `cargo run --release -p hydromuscle-models --example mpc_compare -- [--cycles N] [--only LABEL] [LOAD ...]`
//! `cargo run --release -p hydromuscle-models --example mpc_compare -- --sines` (the chapter 3 sines instead)
//!
//! The PI-P + FF's cost per 1 ms controller sample is timed first (median of 7
//! batches of 100 000 samples, wall clock), for the MPC's solve time per period.

use std::hint::black_box;

use hydromuscle_models::control::{ControlInputs, Controller, ReferenceSample};
use hydromuscle_models::rig::mpc_model::MpcKnowledge;
use hydromuscle_models::studies::lift::LiftOptions;
use hydromuscle_models::studies::mpc_recruitment::{
    CHAPTER3_SINES, ComparisonCase, LiftController, chapter3_sine, lift_system,
};

/// Wall-clock cost of one PI-P + FF sample (the hardware gain set at 6.80 kg), s.
fn pi_p_ff_sample_cost() -> Result<f64, Box<dyn std::error::Error>> {
    let p = lift_system(
        6.80,
        LiftController::PiPFeedforwardHardware,
        &MpcKnowledge::default(),
        |_| {},
    )?;
    let mut c = Controller::new(p.controller, p.control_period)?;
    let n = 100_000;
    let mut batches = Vec::new();
    for _ in 0..7 {
        let t = std::time::Instant::now();
        for i in 0..n {
            let x = i as f64 * 1e-3;
            let out = c.sample(black_box(&ControlInputs {
                reference: ReferenceSample {
                    angle: -0.2 + 0.2 * x.sin(),
                    rate: 0.2 * x.cos(),
                },
                angle: -0.2 + 0.2 * (x - 0.01).sin(),
                pressure: 5.0e5,
                gain_index: 1,
                active_fibers: 4,
                pressure_saturated: false,
            }));
            black_box(out);
        }
        batches.push(t.elapsed().as_secs_f64() / n as f64);
    }
    batches.sort_by(f64::total_cmp);
    Ok(batches[3])
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let mut loads = Vec::new();
    let mut o = LiftOptions {
        cycles: 2,
        ..LiftOptions::default()
    };
    let (mut only, mut sines) = (None, false);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--cycles" => o.cycles = args.next().ok_or("--cycles N")?.parse()?,
            "--only" => only = Some(args.next().ok_or("--only LABEL")?),
            "--sines" => sines = true,
            s => loads.push(s.parse::<f64>()?),
        }
    }
    if sines {
        println!("frequency_hz controller rms_deg phase_lag_deg amplitude_ratio_db");
        for f in CHAPTER3_SINES {
            for c in [
                LiftController::PiPFeedforward,
                LiftController::PiPFeedforwardHardware,
                LiftController::Mpc,
            ] {
                let t = chapter3_sine(c, f)?;
                println!(
                    "{f} {} {:.4} {:.2} {:.2}",
                    c.name(),
                    t.rms_error.to_degrees(),
                    t.phase_lag,
                    t.amplitude_ratio_db
                );
            }
        }
        return Ok(());
    }
    if loads.is_empty() {
        loads = vec![4.54, 6.80, 9.07];
    }
    println!(
        "PI-P+FF controller sample: {:.3} us (median of 7 batches of 100000)",
        pi_p_ff_sample_cost()? * 1e6
    );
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
