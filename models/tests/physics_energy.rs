//! The energy ledger closes (Eq 2.16, 2.19, 2.20): fluid energy in = work out + losses +
//! stored change, for random command sequences, every supply model, and aerated oil.

use hydromuscle_models::physics::bundle::{Bundle, BundleInputs, BundleParams};
use hydromuscle_models::physics::fluid::FluidParams;
use hydromuscle_models::physics::supply::{SupplyModel, SupplyParams};
use hydromuscle_models::units::{bar, lpm};
use proptest::prelude::*;

/// Drives `b` through `segments` of (duration, command per unit) with chords swinging
/// sinusoidally (amplitude `amp` of strain around 9 %, fiber `i` shifted by `i phase`
/// rad), outer step `dt`.
fn drive(b: &mut Bundle, dt: f64, segments: &[(f64, Vec<f64>)], amp: f64, freq: f64, phase: f64) {
    let nf = b.fiber_count();
    let l0 = b.params().geometry.l0;
    let (mut c, mut r) = (vec![0.0; nf], vec![0.0; nf]);
    let mut t = 0.0;
    for (dur, cmds) in segments {
        let n = (dur / dt).ceil() as usize;
        for _ in 0..n {
            let w = 2.0 * std::f64::consts::PI * freq;
            for i in 0..nf {
                // fibers of different units move slightly differently
                let ph = phase * i as f64;
                c[i] = l0 * (1.0 - 0.09 - amp * (w * t + ph).sin());
                r[i] = -l0 * amp * w * (w * t + ph).cos();
            }
            b.step(
                dt,
                &BundleInputs {
                    valve_commands: cmds,
                    chords: &c,
                    chord_rates: &r,
                },
            )
            .unwrap();
            t += dt;
        }
    }
}

fn supplies() -> Vec<SupplyParams> {
    let ps = bar(8.27);
    vec![
        SupplyParams::ideal(ps),
        SupplyParams::rig_pump(lpm(2.34)),
        SupplyParams {
            pressure: ps,
            tank_pressure: 0.0,
            model: SupplyModel::FixedPumpRelief {
                pump_flow: lpm(4.0),
                relief_resistance: bar(0.5) / lpm(4.0),
            },
        },
        SupplyParams {
            pressure: ps,
            tank_pressure: bar(0.3),
            model: SupplyModel::LoadSensing { margin: bar(1.0) },
        },
    ]
}

fn segments_strategy(units: usize) -> impl Strategy<Value = Vec<(f64, Vec<f64>)>> {
    prop::collection::vec(
        (0.01f64..0.3, prop::collection::vec(-12.0f64..12.0, units)),
        1..8,
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn ledger_closes_for_random_command_sequences(
        segments in segments_strategy(3),
        supply in 0usize..4,
        fluid in 0usize..3,
        dt_exp in -4.0f64..-1.5,
        amp in 0.0f64..0.06,
        freq in 0.1f64..2.0,
        internal_exp in -4.0f64..-1.0,
    ) {
        let mut p = BundleParams::silicone_bundle();
        p.max_internal_step = 10f64.powf(internal_exp);
        p.supply = supplies()[supply].clone();
        p.fluid = match fluid {
            0 => FluidParams::hydraulic_oil(),
            1 => FluidParams::hydraulic_oil_with_air(0.01),
            // a pneumatic bundle (isothermal air, Eq 1.4), for completeness
            _ => FluidParams::air_isothermal(),
        };
        let mut b = Bundle::new(p).unwrap();
        drive(&mut b, 10f64.powf(dt_exp), &segments, amp, freq, 0.3);
        let l = b.ledger();
        prop_assert!(l.relative_closure_error() < 1e-6, "{l:?}: {}", l.relative_closure_error());
        prop_assert!(l.pump_closure_error().abs() <= 1e-6 * l.pump_energy.abs().max(1e-9), "{l:?}");
        prop_assert!(l.throttling_loss >= -1e-12, "{l:?}");
        prop_assert!(l.numerical_dissipation >= -1e-9 * l.supply_energy.abs().max(1.0), "{l:?}");
        prop_assert!(l.relief_loss >= 0.0);
    }
}

#[test]
fn numerical_dissipation_vanishes_with_the_step() {
    let segments = vec![
        (0.3, vec![3.0, -5.0, 2.0]),
        (0.3, vec![-4.0, 6.0, 2.0]),
        (0.3, vec![1.0, 1.0, -5.0]),
    ];
    let mut d = Vec::new();
    for h in [1e-3, 1e-4] {
        let mut p = BundleParams::silicone_bundle();
        p.max_internal_step = h;
        let mut b = Bundle::new(p).unwrap();
        drive(&mut b, 1e-3, &segments, 0.04, 0.7, 0.3);
        let l = b.ledger().clone();
        assert!(l.relative_closure_error() < 1e-6);
        // relative to the throttling loss (positive; the supply energy can be negative
        // when the moving chords pump oil back into the rail)
        d.push(l.numerical_dissipation / l.throttling_loss);
    }
    assert!(
        d[0] > 0.0 && d[1] < 0.3 * d[0],
        "relative dissipation {d:?}"
    );
}

#[test]
fn a_lift_has_a_total_efficiency_between_zero_and_one() {
    // RL1-like lift: unit 1 pressurised while its chord shortens, the others vented
    let mut p = BundleParams::silicone_bundle();
    p.supply = SupplyParams::ideal(bar(8.27));
    let mut b = Bundle::new(p).unwrap();
    drive(
        &mut b,
        1e-3,
        &[(2.0, vec![2.0, -5.0, -5.0])],
        0.05,
        0.25,
        0.0,
    );
    let l = b.ledger();
    let eta = l.total_efficiency();
    eprintln!("lift: eta {eta}, ledger {l:?}");
    assert!(eta > 0.01 && eta < 1.0, "{eta}: {l:?}");
    assert!(l.positive_work >= l.mechanical_work);
    assert!((l.positive_work / l.supply_energy - eta).abs() < 1e-15);
}

#[test]
fn ideal_muscle_transduces_without_loss_while_taut() {
    // ideal Tondu law (Eq 1.14: F = P dV/dl, no friction): a taut fiber at constant
    // pressure turns P dV into F dl up to the step's chain-rule error
    use hydromuscle_models::physics::force::{ForceLaw, MuscleForceModel};
    let mut p = BundleParams::silicone_bundle();
    p.supply = SupplyParams::ideal(bar(8.27));
    p.force = MuscleForceModel::without_hysteresis(ForceLaw::ideal());
    p.max_internal_step = 1e-4;
    let mut b = Bundle::new(p).unwrap();
    drive(
        &mut b,
        1e-3,
        &[(1.0, vec![10.0, 10.0, 10.0])],
        0.0,
        0.25,
        0.0,
    );
    let before = b.ledger().clone();
    drive(
        &mut b,
        1e-3,
        &[(1.0, vec![10.0, 10.0, 10.0])],
        0.04,
        0.5,
        0.0,
    );
    let l = b.ledger();
    let work = l.mechanical_work - before.mechanical_work;
    let loss = l.transduction_loss - before.transduction_loss;
    let moved = (l.positive_work - before.positive_work).abs();
    assert!(moved > 1.0, "{moved} J");
    assert!(
        loss.abs() < 1e-3 * moved,
        "loss {loss} J of {moved} J (net {work})"
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Any valid input sequence, however violent (chords jumping across the whole braid
    /// range, commands beyond saturation, steps from 1e-5 to 0.1 s unsubstepped), is
    /// integrated without a solver failure, with finite pressures and a closed ledger.
    #[test]
    fn step_never_fails_on_valid_inputs(
        steps in prop::collection::vec(
            (
                -5.0f64..-1.0,
                prop::collection::vec(-20.0f64..20.0, 3),
                prop::collection::vec(0.0f64..1.0, 6),
                prop::collection::vec(-2.0f64..2.0, 6),
            ),
            1..40,
        ),
        supply in 0usize..4,
        internal_exp in -4.0f64..0.0,
    ) {
        let mut p = BundleParams::silicone_bundle();
        p.supply = supplies()[supply].clone();
        p.max_internal_step = 10f64.powf(internal_exp);
        let (lo, hi) = p.chord_range();
        let mut b = Bundle::new(p).unwrap();
        for (dt_exp, u, c01, rates) in &steps {
            let c: Vec<f64> = c01.iter().map(|x| lo + (hi - lo) * x).collect();
            b.step(
                10f64.powf(*dt_exp),
                &BundleInputs {
                    valve_commands: u,
                    chords: &c,
                    chord_rates: rates,
                },
            )
            .unwrap();
            for k in 0..3 {
                prop_assert!(b.unit_pressure(k).is_finite());
            }
            prop_assert!(b.total_tension().is_finite());
        }
        prop_assert!(b.ledger().relative_closure_error() < 1e-6, "{:?}", b.ledger());
    }
}

/// Regression: flow pushed back into the rail was credited against Eq 2.20, so a load
/// that back-drives pressurised units (chords stretched while the supply ports are
/// open) pumped energy into the rail and the efficiency exceeded 1. The pump's check
/// valve cannot take that oil back: `E_S` counts only the flow taken from the rail, the
/// returned energy is booked separately, and both balances still close. Run without
/// the unit lines' relief valves (the default; they cap how far the stretch can drive the
/// units above `P_S`, so that with them the old accounting no longer exceeds 1 here) and
/// with them at 150 psi (they open; their flow to tank is booked as throttling and both
/// balances close).
#[test]
fn efficiency_cannot_exceed_one_when_the_arm_pumps_oil_back() {
    let mut most_credited = f64::MIN;
    for (supply, relief) in supplies()
        .into_iter()
        .flat_map(|s| [(s.clone(), false), (s, true)])
    {
        let mut p = BundleParams::silicone_bundle();
        p.supply = supply.clone();
        // The estimated setting of silicone_bundle.toml's note: 150 psi (off by default).
        p.valve.relief_pressure = if relief { 150.0 * 6894.757 } else { 0.0 };
        let mut b = Bundle::new(p).unwrap();
        // every supply port slightly open while the chords swing hard at 2 Hz: each
        // stretch drives the unit pressures above P_S
        drive(&mut b, 1e-3, &[(3.0, vec![0.3, 0.3, 0.3])], 0.05, 2.0, 0.0);
        let l = b.ledger().clone();
        assert!(l.returned_to_rail_energy > 0.0, "{supply:?}: {l:?}");
        let credited = l.positive_work / (l.supply_energy - l.returned_to_rail_energy);
        let eta = l.total_efficiency();
        eprintln!(
            "{:?}, relief {relief}: eta {eta:.3}, with pushback credited {credited:.3}",
            supply.model
        );
        if !relief {
            most_credited = most_credited.max(credited);
        }
        assert!(eta > 0.0 && eta < 1.0, "{supply:?}: eta {eta}, {l:?}");
        // With them the relief valves open (and their loss is booked inside the
        // throttling loss); without them nothing is booked there.
        assert_eq!(l.unit_relief_volume > 0.0, relief, "{l:?}");
        assert!(l.unit_relief_loss >= 0.0 && l.unit_relief_loss <= l.throttling_loss);
        assert!(l.relative_closure_error() < 1e-6, "{l:?}");
        assert!(
            l.pump_closure_error().abs() <= 1e-6 * l.pump_energy.abs().max(1e-9),
            "{l:?}"
        );
    }
    // the old accounting (pushback credited) exceeds 1 here without the relief valves:
    // the case exercises the bug
    assert!(most_credited > 1.0, "{most_credited}");
}
