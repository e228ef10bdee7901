//! How the unstated plant parameters move the chapter 3 PI loop: for each candidate the
//! thesis supports (entrained air, hose wall compliance and volume, spool bandwidth, pump
//! flow limit, arm inertia, joint friction), changed one at a time from the presets,
//! reruns the simulated Tyreus-Luyben test (`rig_gains::pi_tuning_setup`) and prints
//! `K_u`, `P_u`, the PI loop's lag and amplitude at 1/4 and 1 Hz and its Eq 3.9 step.
//! The thesis's PI: 67 deg lag at 1/4 Hz, -11 dB at 1 Hz, rise 0.88 s, settling 7.52 s.
//! The last row imposes the ultimate gain the thesis's PI implies (~10 V/rad) with the
//! simulated period: the plant then gives the thesis's PI response (see
//! `tests/thesis_ch3_closed_loop.rs`).
//! `cargo run --release -p hydromuscle-models --example plant_sensitivity`
use hydromuscle_models::control::ControllerKind;
use hydromuscle_models::control::tuning::{UltimateGain, p_only, tyreus_luyben_pi};
use hydromuscle_models::control::{ControllerParams, GainTable};
use hydromuscle_models::physics::supply::{SupplyModel, SupplyParams};
use hydromuscle_models::reference::{ReferenceParams, SineReference, SmoothStepReference};
use hydromuscle_models::studies::closed_loop_tuning::{pi_tuning_setup, tune_closed_loop};
use hydromuscle_models::studies::frequency_response::tracking_point;
use hydromuscle_models::studies::step_response::smooth_step_response;
use hydromuscle_models::system::SystemParams;
use hydromuscle_models::units::{bar, deg, lpm};

type Change = (&'static str, fn(&mut SystemParams));

fn report(name: &str, base: &SystemParams) {
    match tune_closed_loop(base, p_only, &pi_tuning_setup(0.0)) {
        Ok(r) => report_with(name, base, r.test.ultimate),
        Err(e) => println!("{name:34} | tuning failed: {e}"),
    }
}

fn report_with(name: &str, base: &SystemParams, u: UltimateGain) {
    let gains = tyreus_luyben_pi(u);
    let mut pi = base.clone();
    pi.controller = ControllerParams::Pi {
        gains: GainTable::uniform(gains),
    };
    let q = tracking_point(&pi, SineReference::chapter3_tracking(0.0, 0.25), 12.0, 2).unwrap();
    let h = tracking_point(&pi, SineReference::chapter3_tracking(0.0, 1.0), 6.0, 2).unwrap();
    let s = smooth_step_response(&pi, SmoothStepReference::eq_3_9(), 9.0).unwrap();
    println!(
        "{name:34} | {:6.1} | {:5.3} | {:5.1} {:5.2} | {:5.1} {:6.2} | {:5.2} {:5.2} {:5.1}",
        u.gain,
        u.period,
        q.phase_lag,
        q.amplitude_ratio_db,
        h.phase_lag,
        h.amplitude_ratio_db,
        s.rise_time.unwrap_or(f64::NAN),
        s.settling_time.unwrap_or(f64::NAN),
        s.overshoot_percent
    );
}

fn main() {
    let base = SystemParams::chapter3(ControllerKind::Pi, ReferenceParams::External).unwrap();
    println!(
        "change from the presets             | Ku V/rad | Pu s | 1/4 Hz lag dB | 1 Hz lag dB | step rise settle os%"
    );
    let changes: [Change; 11] = [
        ("presets", |_| {}),
        ("1 % entrained air", |p| p.bundle.fluid.air_fraction = 0.01),
        ("5 % entrained air", |p| p.bundle.fluid.air_fraction = 0.05),
        ("hose compliance 4x (1e-3 /bar)", |p| {
            p.bundle.hose.compliance *= 4.0
        }),
        ("hose dead volume 2x (100 mL)", |p| {
            p.bundle.hose.dead_volume *= 2.0
        }),
        ("spool bandwidth 5 Hz", |p| p.bundle.valve.bandwidth = 5.0),
        ("pump limited to 3 Lpm", |p| {
            p.bundle.supply = SupplyParams {
                pressure: bar(7.6),
                tank_pressure: 0.0,
                model: SupplyModel::FixedPumpRelief {
                    pump_flow: lpm(3.0),
                    relief_resistance: bar(1.0) / lpm(10.0),
                },
            }
        }),
        ("arm inertia 10x (0.94 kg m^2)", |p| {
            p.arm.arm_inertia *= 10.0
        }),
        ("joint Coulomb friction 30x (3 N m)", |p| {
            p.arm.coulomb_friction *= 30.0
        }),
        ("joint viscous damping 40x (2 N m s)", |p| {
            p.arm.viscous_damping *= 40.0
        }),
        ("10 deg tuning step (not 3 deg)", |_| {}),
    ];
    for (name, change) in changes {
        let mut p = base.clone();
        change(&mut p);
        if name.starts_with("10 deg") {
            let r = tune_closed_loop(&p, p_only, &{
                let mut s = pi_tuning_setup(0.0);
                s.step = deg(10.0);
                s
            })
            .unwrap();
            println!(
                "{name:34} | {:6.1} | {:5.3} | (gains not used further)",
                r.test.ultimate.gain, r.test.ultimate.period
            );
            continue;
        }
        report(name, &p);
    }
    report_with(
        "presets, Ku 10 V/rad imposed (thesis-implied)",
        &base,
        UltimateGain {
            gain: 10.0,
            period: 0.25,
        },
    );
}
