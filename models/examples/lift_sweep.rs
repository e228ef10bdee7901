//! Lift metrics (time in level, shifts, efficiency) over the chapter 2 loads for the
//! recruitment options given on the command line, for experiments with the mechanisms
//! of models/src/recruitment.rs. Environment: `UNIFORM=1` gives every level RL2's gains,
//! `HOSE_C=<factor>` scales the hose compliance, `DAMP=<N m s/rad>` sets the arm's
//! viscous damping.
//! `cargo run --release --example lift_sweep [filter_s] [dwell_s] [prefill_threshold] [prefill_pressure]`
use hydromuscle_models::control::{ControllerParams, GainTable};
use hydromuscle_models::recruitment::{RecruitmentParams, RecruitmentThresholds};
use hydromuscle_models::studies::lift::{LiftOptions, lift_params, measure_lift, run_lift};

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let arg = |i: usize, d: f64| a.get(i).and_then(|s| s.parse().ok()).unwrap_or(d);
    let mut th = RecruitmentThresholds::thesis(3);
    th.pressure_filter = arg(1, 0.0);
    th.min_dwell = arg(2, 0.0);
    th.prefill_threshold = arg(3, 0.0);
    th.prefill_pressure = arg(4, th.prefill_pressure);
    let o = LiftOptions::default();
    for load in [2.27, 4.54, 6.80, 9.07] {
        let mut p = lift_params(load, RecruitmentParams::Variable(th.clone()), &o).unwrap();
        if std::env::var("UNIFORM").is_ok()
            && let ControllerParams::Pi { gains } = &mut p.controller
        {
            let g = gains.levels[1];
            *gains = GainTable::uniform(g);
        }
        if let Some(c) = std::env::var("HOSE_C")
            .ok()
            .and_then(|s| s.parse::<f64>().ok())
        {
            p.bundle.hose.compliance *= c;
        }
        if let Some(c) = std::env::var("DAMP")
            .ok()
            .and_then(|s| s.parse::<f64>().ok())
        {
            p.arm.viscous_damping = c;
        }
        let m = measure_lift(p, &o).unwrap();
        let sem = run_lift(load, RecruitmentParams::Sem, &o).unwrap();
        println!(
            "{load:5.2} kg: RL {:5.1} {:5.1} {:5.1} % | shifts {:3} (up {:3}) | eff VR {:.3} SEM {:.3} | rms {:.2} deg lag {:.0} deg (SEM {:.0})",
            100.0 * m.time_in_level[0],
            100.0 * m.time_in_level[1],
            100.0 * m.time_in_level[2],
            m.shifts,
            m.upshifts,
            m.efficiency,
            sem.efficiency,
            m.rms_error.to_degrees(),
            m.phase_lag.to_degrees(),
            sem.phase_lag.to_degrees()
        );
    }
}
