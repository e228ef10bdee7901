//! ns per 1 ms closed-loop step of the `System`: 3 motor units, variable recruitment,
//! cascaded PI-P + feedforward, built-in arm, on the chapter 2 lift at 4.54 kg. Warms
//! up 5 s of simulated time, then times batches of 1000 steps restarted from the saved
//! state (a clone), so every batch simulates the same second. Also times the bundle's
//! own step (valves, pressures, fibers, supply, ledger) with the same inputs.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use hydromuscle_models::control::ControllerKind;
use hydromuscle_models::physics::bundle::{Bundle, BundleInputs};
use hydromuscle_models::recruitment::RecruitmentParams;
use hydromuscle_models::rig::gains as rig_gains;
use hydromuscle_models::system::{System, SystemParams};

fn setup() -> System {
    let mut p = SystemParams::chapter2_lift(4.54, RecruitmentParams::thesis_variable(3)).unwrap();
    p.controller =
        rig_gains::chapter3_controller(ControllerKind::PiPFeedforward, &p.bundle, &p.arm).unwrap();
    let mut s = System::new(p).unwrap();
    s.advance(5.0).unwrap();
    s
}

fn bench(c: &mut Criterion) {
    let saved = setup();
    let mut g = c.benchmark_group("closed_loop");
    g.measurement_time(Duration::from_secs(3));
    g.sample_size(20);
    g.bench_function("system_1000_steps_of_1ms", |b| {
        b.iter_batched_ref(
            || saved.clone(),
            |s| {
                for _ in 0..1000 {
                    s.advance(black_box(1e-3)).unwrap();
                }
            },
            criterion::BatchSize::LargeInput,
        )
    });
    let bundle: Bundle = saved.bundle().clone();
    let o = saved.outputs();
    let commands = o.valve_command.clone();
    let chords = o.fiber_chord.clone();
    let rates = vec![0.0; chords.len()];
    g.bench_function("bundle_1000_steps_of_1ms", |b| {
        b.iter_batched_ref(
            || bundle.clone(),
            |bd| {
                let inp = BundleInputs {
                    valve_commands: &commands,
                    chords: &chords,
                    chord_rates: &rates,
                };
                for _ in 0..1000 {
                    bd.step(black_box(1e-3), &inp).unwrap();
                }
            },
            criterion::BatchSize::LargeInput,
        )
    });
    g.finish();

    // Plain figures (ns per 1 ms step), independent of criterion's report format.
    let n = 20_000;
    let mut s = saved.clone();
    let t = std::time::Instant::now();
    for _ in 0..n {
        s.advance(1e-3).unwrap();
    }
    let sys_ns = t.elapsed().as_nanos() as f64 / n as f64;
    let mut bd = bundle.clone();
    let inp = BundleInputs {
        valve_commands: &commands,
        chords: &chords,
        chord_rates: &rates,
    };
    let t = std::time::Instant::now();
    for _ in 0..n {
        bd.step(1e-3, &inp).unwrap();
    }
    let b_ns = t.elapsed().as_nanos() as f64 / n as f64;
    println!(
        "closed-loop System step (1 ms, 3 units, variable recruitment, PI-P+FF, built-in arm): {sys_ns:.0} ns; bundle step alone: {b_ns:.0} ns; controller+recruitment+arm: {:.0} ns",
        sys_ns - b_ns
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
