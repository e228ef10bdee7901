//! Where the variable-recruitment lift's oil goes (sec 2.6.1-2.6.2): for one load, the
//! SEM and the orderly state machine with the hardware gains (the shipped scenarios'),
//! per measured cycle: oil each unit takes from the rail and returns to tank, mL; the
//! positive work, J; and for every upshift the recruited unit's content and chord strain
//! at the shift and at the downshift that released it.
//! `cargo run --release -p hydromuscle-models --example vr_oil_budget [-- LOAD_KG]`
//!
//! Measured 2026-12-17 (this 2-core machine, load ~5; deterministic): at 6.80 kg the SEM
//! takes 59.2 mL/cycle and swings -28.0..+10.0 deg (reference -25..+5), 22.6 J/cycle of
//! positive work, 50.0 %; VR takes 17.4 + 17.4 + 26.1 = 60.9 mL/cycle, swings
//! -26.3..+6.4 deg, 19.6 J/cycle, 41.4 %: nearly the same oil, 13 % less work. At
//! 9.07 kg the work is equal (28.1 / 28.4 J/cycle) and VR takes 8.7 mL/cycle more
//! (unit 3: 27.7 against 19.0 for units 1 and 2, the refill from its vented, buckled
//! `V(0)` at each RL2 -> RL3 upshift): 63.9 % against 56.7 %.
use hydromuscle_models::recruitment::RecruitmentParams;
use hydromuscle_models::rig::gains::GainSet;
use hydromuscle_models::rig::system_presets::rig_recruitment;
use hydromuscle_models::studies::lift::{LIFT_PERIOD, LiftOptions, lift_params};
use hydromuscle_models::system::System;

fn run(load: f64, rec: RecruitmentParams, name: &str) {
    let o = LiftOptions {
        gain_set: GainSet::HardwareUltimateGain,
        ..LiftOptions::default()
    };
    let p = lift_params(load, rec, &o).expect("params");
    let mut s = System::new(p).expect("system");
    s.advance(o.settle).expect("settle");
    let _ = s.take_shift_events();
    let n_u = s.bundle().unit_count();
    let (w0, e0) = (s.positive_mechanical_work(), s.supply_energy());
    let (mut from_rail, mut to_tank) = (vec![0.0; n_u], vec![0.0; n_u]);
    let h = 1e-3;
    let n = (o.cycles as f64 * LIFT_PERIOD / h).round() as usize;
    let l0 = 0.1778;
    let (mut a_min, mut a_max) = (f64::MAX, f64::MIN);
    for _ in 0..n {
        s.advance(h).expect("step");
        a_min = a_min.min(s.arm().angle().to_degrees());
        a_max = a_max.max(s.arm().angle().to_degrees());
        for u in 0..n_u {
            let f = s.bundle().unit(u).unwrap().flows;
            from_rail[u] += f.from_supply * h;
            to_tank[u] += f.to_tank * h;
        }
        for e in s.take_shift_events() {
            let u = e.to.max(e.from) - 1;
            let k = s.bundle().params().fibers_per_unit;
            let chord = s.bundle().fiber(u * k).unwrap().chord;
            println!(
                "  {:6.3} s RL{}->RL{}: unit {} content {:6.2} mL, p {:5.1} kPa, chord strain {:5.3}, angle {:6.2} deg",
                e.time,
                e.from,
                e.to,
                u + 1,
                1e6 * s.bundle().unit_content(u),
                1e-3 * s.bundle().unit_pressure(u),
                1.0 - chord / l0,
                s.arm().angle().to_degrees()
            );
        }
    }
    let c = o.cycles as f64;
    let (w, e) = (s.positive_mechanical_work() - w0, s.supply_energy() - e0);
    println!(
        "{name} {load:.2} kg: eta {:.1} %, angle {a_min:.2}..{a_max:.2} deg, W+ {:.2} J/cycle, E {:.2} J/cycle",
        100.0 * w / e,
        w / c,
        e / c
    );
    for u in 0..n_u {
        println!(
            "  unit {}: from rail {:6.2} mL/cycle, to tank {:6.2} mL/cycle",
            u + 1,
            1e6 * from_rail[u] / c,
            1e6 * to_tank[u] / c
        );
    }
}

fn main() {
    let load = match std::env::args().nth(1) {
        None => 6.80,
        Some(a) => match a.parse::<f64>() {
            Ok(m) if (0.0..=9.07).contains(&m) => m,
            _ => {
                eprintln!("vr_oil_budget: load {a}: must be a number of kg in [0, 9.07]");
                std::process::exit(2);
            }
        },
    };
    run(load, RecruitmentParams::Sem, "SEM");
    run(load, rig_recruitment(3), "VR");
}
