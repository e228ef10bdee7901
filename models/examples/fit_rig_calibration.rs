//! Fits the rig's unstated parameters (the arm's own moment, the bundle fiber's force
//! constants) by the rule of `studies::rig_calibration` and prints what the fitted set
//! measures, residual by residual, and the preset entries.
//! `cargo run --release -p hydromuscle-models --example fit_rig_calibration [-- --evaluate]`
//! (`--table-only`: fit Table 2.2 and the capacity without the SEM average;
//! `--evaluate`: only measure the presets' calibration; four numbers `M_a kappa_F a b`
//! (b in 1/bar) start from, or evaluate, that set instead).
use hydromuscle_models::optimize::NelderMead;
use hydromuscle_models::studies::rig_calibration::{
    CalibrationResiduals, FIT_SETTINGS, LOADS, Objective, RigCalibration, TABLE_2_2, evaluate,
    fit_observed,
};

fn print(r: &CalibrationResiduals) {
    let c = r.calibration;
    println!(
        "M_a = {:.3} N m, kappa_F = {:.4}, a = {:.4}, b = {:.4} 1/bar; hardware K_u {:.3} V/rad P_u {:.4} s K_ref {:.4}; cost {:.3}",
        c.arm_moment,
        c.kappa_f,
        c.a_kappa_eps,
        c.b_kappa_eps * 1e5,
        r.hardware.ultimate.gain,
        r.hardware.ultimate.period,
        r.hardware.integrator_gain,
        r.cost()
    );
    for (k, load) in LOADS.iter().enumerate() {
        let t = r.time_in_level[k];
        let s = TABLE_2_2[k];
        println!(
            "  {load:5.2} kg: RL {:3.0}/{:3.0}/{:3.0} % (Table 2.2 {:.0}/{:.0}/{:.0}), SEM {:5.1} %, VR {:5.1} %, {:.1} shifts/cycle",
            t[0],
            t[1],
            t[2],
            s[0],
            s[1],
            s[2],
            r.sem_efficiency[k],
            r.vr_efficiency[k],
            r.vr_shifts_per_cycle[k]
        );
    }
    println!(
        "  averages SEM {:.1} % (39, fitted), VR {:.1} % (57, predicted); capacity ratio {:.3}; free strain at 965 kPa {:.3} (not fitted); 102 kg vertical ratio {:.2}; table cost {:.3}",
        r.sem_average(),
        r.vr_average(),
        r.capacity_ratio,
        r.free_strain_965_kpa,
        r.vertical_lift_ratio,
        r.table_cost()
    );
    for (name, v) in r.residuals() {
        println!("  residual {name}: {v:+.3}");
    }
}

fn main() {
    let t0 = std::time::Instant::now();
    let args: Vec<String> = std::env::args().skip(1).collect();
    let start = RigCalibration::from_presets().expect("presets");
    let nums: Vec<f64> = args.iter().filter_map(|a| a.parse().ok()).collect();
    let start = if nums.len() == 4 {
        RigCalibration {
            arm_moment: nums[0],
            kappa_f: nums[1],
            a_kappa_eps: nums[2],
            b_kappa_eps: nums[3] * 1e-5,
        }
    } else {
        start
    };
    if args.iter().any(|a| a == "--evaluate") {
        print(&evaluate(&start).expect("evaluate"));
        eprintln!("took {:?}", t0.elapsed());
        return;
    }
    let env = |k: &str, d: f64| {
        std::env::var(k)
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(d)
    };
    let settings = NelderMead {
        initial_step: env("FIT_STEP", FIT_SETTINGS.initial_step),
        max_evaluations: env("FIT_MAX", FIT_SETTINGS.max_evaluations as f64) as usize,
        ..FIT_SETTINGS
    };
    let objective = if args.iter().any(|a| a == "--table-only") {
        Objective::TableOnly
    } else {
        Objective::Rule
    };
    let f = fit_observed(&start, &settings, objective, |n, r| {
        let c = r.calibration;
        eprintln!(
            "{n:4}: M {:.3} kF {:.4} a {:.4} b {:.4} -> cost {:.3} table {:.3} SEM {:.1} VR {:.1} ({:?})",
            c.arm_moment,
            c.kappa_f,
            c.a_kappa_eps,
            c.b_kappa_eps * 1e5,
            r.cost(),
            r.table_cost(),
            r.sem_average(),
            r.vr_average(),
            t0.elapsed()
        );
    })
    .expect("fit");
    println!(
        "fit: {} evaluations, converged {}",
        f.evaluations, f.converged
    );
    print(&f.best);
    eprintln!("took {:?}", t0.elapsed());
}
