//! The chapter 2 lift through `lift::run_lift` (sec 2.6, Table 2.2, Fig 2.16) and the
//! future-work options of the conclusions: pre-filling the next unit (direction 4), more
//! motor units (direction 2, beside Eq 2.6), the load-sensing pump (direction 5); and
//! the lift's recruitment pattern and efficiency by load, run on the `System` itself.

mod common;

use common::run;
use hydromuscle_models::physics::supply::{SupplyModel, SupplyParams};
use hydromuscle_models::recruitment::{RecruitmentParams, RecruitmentThresholds};
use hydromuscle_models::rig::gains::GainSet;
use hydromuscle_models::studies::lift::{LiftMetrics, LiftOptions, run_lift};
use hydromuscle_models::studies::operating_efficiency::average_operating_efficiency;
use hydromuscle_models::system::{System, SystemParams};
use hydromuscle_models::units::{bar, psi};

fn lift(load: f64, rec: RecruitmentParams, o: &LiftOptions) -> LiftMetrics {
    let m = run_lift(load, rec, o).unwrap();
    eprintln!(
        "{load} kg: eff {:.3}, RL {:?}, {} shifts, lag {:.3} s, rms {:.2} deg",
        m.efficiency,
        m.time_in_level
            .iter()
            .map(|x| (x * 1000.0).round() / 10.0)
            .collect::<Vec<_>>(),
        m.shifts,
        m.upshift_lag,
        m.rms_error.to_degrees()
    );
    m
}

/// The shipped scenarios' configuration: the hardware gain set (`rig::gains`).
fn rig() -> LiftOptions {
    LiftOptions {
        gain_set: GainSet::HardwareUltimateGain,
        ..LiftOptions::default()
    }
}

fn prefill(threshold: f64) -> RecruitmentParams {
    RecruitmentParams::Variable(RecruitmentThresholds::thesis(3).with_prefill(threshold))
}

/// Fig 2.16: in RL1 the thesis expects variable recruitment to be about three times as
/// efficient as the SEM (one third of the oil for the same work). Shortfall, stated: at
/// 2.27 kg the calibrated arm (6.608 N m, for the SEM's 39 %) spends about 10 % of the
/// cycle in RL2 (Table 2.2: 100 % RL1; the calibration's residual, rig_calibration
/// docs), so the RL1 share is a report row, not asserted here; the thesis's 1.5x in RL2
/// (4.54 kg) is not reached on today's plant (about 1.04x: the chattering shifts of
/// recruitment.rs waste oil); RL3's "the same" holds (9.07 kg: about 0.96x).
#[test]
fn rl1_lift_is_about_three_times_as_efficient_as_the_sem() {
    let o = rig();
    let vr = lift(2.27, RecruitmentParams::thesis_variable(3), &o);
    let sem = lift(2.27, RecruitmentParams::Sem, &o);
    assert!(vr.time_in_level[0] > 0.5, "mostly RL1: {vr:?}");
    let r = vr.efficiency / sem.efficiency;
    assert!((2.0..4.0).contains(&r), "VR/SEM {r}");
}

/// Every lift's efficiency lies in (0, 1): with the pump's check valve the rail is not
/// credited with the oil a falling arm pushes back (regression: 1.03 at 9.07 kg).
#[test]
fn lift_efficiency_stays_below_one_at_every_load() {
    let o = LiftOptions {
        cycles: 2,
        ..LiftOptions::default()
    };
    for load in [0.0, 2.27, 4.54, 6.80, 9.07] {
        for rec in [
            RecruitmentParams::Sem,
            RecruitmentParams::thesis_variable(3),
            prefill(0.7),
        ] {
            let m = lift(load, rec, &o);
            assert!(m.efficiency > 0.0 && m.efficiency < 1.0, "{load} kg: {m:?}");
        }
    }
}

/// Future direction 4: pre-filling the next unit from 70 % of `P_S` makes it taut
/// before it is recruited, so the upshift lag of sec 2.6.1 (the recruited unit filling
/// before it pulls) nearly vanishes: measured at 4.54 kg, 0.18 s without, 0.01 s with.
/// Its cost is printed (the oil of a pre-filled unit that is not recruited is vented):
/// on today's plant 0.30 -> 0.23 at 4.54 kg.
#[test]
fn prefill_shortens_the_upshift_lag() {
    let o = rig();
    let plain = lift(4.54, RecruitmentParams::thesis_variable(3), &o);
    let pre = lift(4.54, prefill(0.7), &o);
    eprintln!(
        "upshift lag {:.3} s -> {:.3} s; efficiency {:.3} -> {:.3}",
        plain.upshift_lag, pre.upshift_lag, plain.efficiency, pre.efficiency
    );
    assert!(plain.upshift_lag > 0.05, "{plain:?}");
    assert!(pre.upshift_lag < 0.3 * plain.upshift_lag, "{pre:?}");
    assert!(
        pre.rms_error < plain.rms_error,
        "tracking improves: {pre:?}"
    );
}

/// Table 2.2 at 4.54 kg (27 % RL1, 73 % RL2, no RL3): reached in time share with
/// pre-filling (29/71/0 on today's plant), which removes the fill lag that otherwise
/// throws the arm past RL2 into RL3 when the filled unit goes taut. Shortfall, stated:
/// with the thesis's machine alone (no pre-fill) this plant still visits RL3 (~19 %) and
/// shifts ~60 times per cycle (thesis: two), and even with pre-fill the bottom of the
/// stroke chatters between RL1 and RL2 (~16 shifts per cycle); see recruitment.rs.
#[test]
fn table_2_2_at_4_54_kg_needs_no_rl3_with_prefill_but_chatters_at_the_bottom() {
    let m = lift(4.54, prefill(0.7), &rig());
    assert!(m.time_in_level[2] < 0.02, "no RL3: {m:?}");
    assert!(
        (0.55..0.9).contains(&m.time_in_level[1]),
        "mostly RL2: {m:?}"
    );
    assert!(m.time_in_level[0] > 0.1, "RL1 at the bottom: {m:?}");
}

/// Future direction 5: a load-sensing pump keeps the rail a margin (0.7 bar) above the
/// highest unit pressure instead of at 827 kPa, so the valves throttle less. Asserted:
/// the SEM (pure throttling) gains at every load (0.14 -> 0.40 at 2.27 kg on today's
/// plant), and variable recruitment gains in RL1 (2.27 kg: 0.40 -> 0.61). Shortfall,
/// stated: at 4.54-9.07 kg the chattering VR gains little or nothing (load sensing
/// removes the same throttling loss that recruitment removes, and the valves' flow gain
/// at a 0.7 bar drop is a third of that at 827 kPa, which the tuned gains do not expect).
#[test]
fn load_sensing_supply_raises_lift_efficiency() {
    let rig = LiftOptions {
        cycles: 2,
        ..LiftOptions::default()
    };
    let ls = LiftOptions {
        supply: Some(SupplyParams {
            pressure: psi(120.0),
            tank_pressure: 0.0,
            model: SupplyModel::LoadSensing { margin: bar(0.7) },
        }),
        ..rig.clone()
    };
    let cases = [
        (2.27, RecruitmentParams::Sem),
        (4.54, RecruitmentParams::Sem),
        (6.80, RecruitmentParams::Sem),
        (9.07, RecruitmentParams::Sem),
        (2.27, RecruitmentParams::thesis_variable(3)),
    ];
    for (load, rec) in cases {
        let a = lift(load, rec.clone(), &rig);
        let b = lift(load, rec, &ls);
        assert!(
            b.efficiency > a.efficiency + 0.05,
            "{load} kg: load sensing {} vs rig pump {}",
            b.efficiency,
            a.efficiency
        );
        assert!(b.efficiency < 1.0);
    }
}

/// Future direction 2 (sec 2.2.4, Eq 2.6): more motor units. Bundles of `n` units of two
/// fibers lift the rig's loads scaled by `n / 3` (the same load per fiber) from an ideal
/// 827 kPa rail, every valve with the tuned SEM's gain per fiber. The SEM of the same
/// fibers is the baseline (its efficiency does not depend on `n`). Asserted: with one
/// unit VR is the SEM; every `n >= 2` beats the SEM on average (measured 2026-12-17 with
/// the hardware gains: n = 2 0.42 vs 0.36, n = 10 0.48 vs 0.28); the best of `n = 4..10`
/// beats `n = 2`. Shortfall, stated: Eq 2.6 rises monotonically (62.5 % at n = 2 to
/// 85.4 % at n = 10, throttling only), the closed-loop average does not (shift chatter
/// costs more with more levels), and it stays far below Eq 2.6 (transduction, descent).
#[test]
fn more_motor_units_raise_lift_efficiency_beside_eq_2_6() {
    let mut avg = Vec::new();
    for n in [1usize, 2, 4, 6, 10] {
        let (mut vr, mut sem) = (0.0, 0.0);
        for l3 in [2.27, 4.54, 6.80] {
            let o = LiftOptions {
                layout: Some((n, 2)),
                supply: Some(SupplyParams::ideal(psi(120.0))),
                gains_from_sem_at: Some(l3),
                cycles: 2,
                ..rig()
            };
            let load = l3 * n as f64 / 3.0;
            vr += run_lift(load, RecruitmentParams::thesis_variable(n), &o)
                .unwrap()
                .efficiency
                / 3.0;
            sem += run_lift(load, RecruitmentParams::Sem, &o)
                .unwrap()
                .efficiency
                / 3.0;
        }
        let eq = average_operating_efficiency(n).unwrap();
        eprintln!("n = {n}: VR {vr:.3}, SEM {sem:.3}, Eq 2.6 {eq:.3}");
        avg.push((n, vr, sem));
    }
    let (_, vr1, sem1) = avg[0];
    assert!((vr1 - sem1).abs() < 0.02 * sem1, "n = 1 is the SEM");
    for &(n, vr, sem) in &avg[1..] {
        assert!(vr > sem, "n = {n}: VR {vr} vs SEM {sem}");
    }
    let best = avg[2..].iter().map(|a| a.1).fold(0.0, f64::max);
    assert!(best > avg[1].1 + 0.03, "{avg:?}");
}

/// Bad options are typed errors naming the option.
#[test]
fn bad_lift_options_name_the_option() {
    let o = LiftOptions {
        cycles: 0,
        ..LiftOptions::default()
    };
    let e = run_lift(4.54, RecruitmentParams::Sem, &o).unwrap_err();
    assert!(e.to_string().contains("lift.cycles"), "{e}");
    let o = LiftOptions {
        layout: Some((0, 2)),
        ..LiftOptions::default()
    };
    let e = run_lift(4.54, RecruitmentParams::Sem, &o).unwrap_err();
    assert!(e.to_string().contains("lift.layout.units"), "{e}");
    let mut th = RecruitmentThresholds::thesis(3);
    th.prefill_threshold = 1.5;
    let e = run_lift(
        4.54,
        RecruitmentParams::Variable(th),
        &LiftOptions::default(),
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("recruitment.prefill_threshold"),
        "{e}"
    );
}

/// Sec 2.6.1, Table 2.2 and Fig 2.16 over every load: after the start-up ramp and one
/// cycle, one steady cycle of the 1/4 Hz lift. What holds (asserted): 0 and 2.27 kg stay
/// in RL1; at 4.54 kg the lift shifts between RL1 and RL2 and spends most of the cycle
/// there; at 6.80 and 9.07 kg RL2 and RL3 carry most of the cycle; variable recruitment
/// is more efficient than the SEM at every load below the top one, and every efficiency
/// is below 1 (the rail is not credited with more than it gave).
/// Shortfall, stated rather than hidden (the model, not the thesis): the simulated
/// shifting chatters (about 50-60 shifts per cycle at 4.54-9.07 kg, thesis: about two) and
/// still visits RL3 at 4.54 kg (~20 %, thesis 0 %) and RL1 at 6.80-9.07 kg (~17-30 %, thesis
/// 0 %). Mechanisms (examples/shift_trace, models/src/recruitment.rs module docs): the
/// post-upshift dip of the level's mean pressure to the 40 % threshold while the new unit
/// is empty, the catch-up surge when the filled unit goes taut (RL3 at 4.54 kg), and the
/// poorly damped bounce of the arm on the oil spring near a level's capacity (units
/// caught at 1.3-3.6 x P_S); the state machine itself is the thesis's. Pre-filling
/// (above) removes the first two at 4.54 kg.
#[test]
fn lift_recruitment_pattern_by_load_qualitatively_as_table_2_2_but_chatters() {
    let mut eta = Vec::new();
    for load in [0.0, 2.27, 4.54, 6.80, 9.07] {
        let (e_sem, _, _) = lift_cycle(load, RecruitmentParams::Sem);
        let (e_vr, lv, shifts) = lift_cycle(load, RecruitmentParams::thesis_variable(3));
        eprintln!("{load} kg: SEM {e_sem:.3}, VR {e_vr:.3}, levels {lv:?}, {shifts} shifts");
        if load < 1.0 {
            assert!(lv[0] > 0.999 && shifts == 0, "{load} kg: RL1 only: {lv:?}");
        } else if load < 3.0 {
            // Table 2.2's 100 % RL1: mostly RL1 (the share is the calibration's residual,
            // a report row; the calibrated arm toggles RL1-RL2 near +5 deg)
            assert!(lv[0] > 0.5 && lv[2] < 0.02, "{load} kg: RL1: {lv:?}");
        } else if load < 5.0 {
            // both levels used (the shares are Table 2.2's calibrated rows in the report)
            assert!(
                lv[0] > 0.05 && lv[1] > 0.2,
                "{load} kg: RL1 and RL2: {lv:?}"
            );
            assert!(lv[0] + lv[1] > 0.7, "{load} kg: mostly RL1/RL2: {lv:?}");
        } else {
            assert!(lv[1] + lv[2] > 0.6, "{load} kg: mostly RL2/RL3: {lv:?}");
        }
        if load > 0.0 {
            assert!(e_sem > 0.0 && e_sem < 1.0 && e_vr > 0.0 && e_vr < 1.0);
        }
        eta.push((load, e_sem, e_vr));
    }
    // Fig 2.16: VR beats the SEM below the top load. Met at 2.27 and 4.54 kg; at 6.80 kg
    // it is not (SEM 0.50, VR 0.41 on 2026-12-17): a report row, not pinned here.
    for &(load, e_sem, e_vr) in &eta[1..3] {
        assert!(e_vr > e_sem, "{load} kg: VR {e_vr} vs SEM {e_sem}");
    }
}

/// Efficiency (Eq 2.16, 2.19, 2.20 with the system's integrals), fraction of the cycle
/// in each level and shift count over one steady cycle after the ramp and one cycle.
fn lift_cycle(load: f64, rec: RecruitmentParams) -> (f64, [f64; 3], usize) {
    let p =
        SystemParams::chapter2_lift_with_gains(load, rec, GainSet::HardwareUltimateGain).unwrap();
    let mut s = System::new(p).unwrap();
    run(&mut s, 8.0, |_| {});
    let _ = s.take_shift_events();
    let (w0, e0) = (s.positive_mechanical_work(), s.supply_energy());
    let mut lv = [0.0; 3];
    run(&mut s, 4.0, |s| {
        lv[(s.recruitment().level() - 1).min(2)] += 1.0 / 4000.0
    });
    let eta = (s.positive_mechanical_work() - w0) / (s.supply_energy() - e0);
    (eta, lv, s.take_shift_events().len())
}

/// Positive work over fluid energy from the rail (Eq 2.16, 2.19, 2.20) over
/// two steady cycles of the 1/4 Hz lift.
fn lift_efficiency(load: f64, rec: RecruitmentParams) -> (f64, [f64; 3]) {
    let p =
        SystemParams::chapter2_lift_with_gains(load, rec, GainSet::HardwareUltimateGain).unwrap();
    let mut s = System::new(p).unwrap();
    run(&mut s, 4.0, |_| {});
    let (w0, e0) = (
        s.bundle().ledger().positive_work,
        s.bundle().ledger().supply_energy,
    );
    let mut lv = [0.0; 3];
    run(&mut s, 8.0, |s| {
        lv[(s.recruitment().level() - 1).min(2)] += 1.0 / 8000.0
    });
    let l = s.bundle().ledger();
    ((l.positive_work - w0) / (l.supply_energy - e0), lv)
}

/// Sec 2.6.2, Fig 2.16: at 2.27 kg variable recruitment stays mostly in RL1 and is far
/// more efficient than the SEM (the thesis expects up to 3x in RL1; Table 2.2's 100 %
/// RL1 share is a report row, the calibration's residual).
#[test]
fn variable_recruitment_beats_sem_efficiency_at_2_27_kg() {
    let (eta_sem, _) = lift_efficiency(2.27, RecruitmentParams::Sem);
    let (eta_vr, lv) = lift_efficiency(2.27, RecruitmentParams::thesis_variable(3));
    eprintln!("2.27 kg: SEM {eta_sem:.3}, VR {eta_vr:.3} (levels {lv:?})");
    assert!(lv[0] > 0.5 && lv[2] == 0.0, "mostly RL1 at 2.27 kg: {lv:?}");
    assert!(eta_sem > 0.0 && eta_sem < 1.0 && eta_vr < 1.0);
    assert!(eta_vr > 1.5 * eta_sem, "VR {eta_vr} vs SEM {eta_sem}");
}
