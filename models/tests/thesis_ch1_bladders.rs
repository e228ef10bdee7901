//! Chapter 1: one test per number the thesis states for the latex, Viton and LDPE bladder
//! muscles (sec 1.3-1.6), with the calibrated presets and the quasi-static cycle.
//! Tolerances are the ones the model honestly reaches; where it cannot reach a thesis
//! number the test name says so.

use hydromuscle_models::physics::calibration::Bladder;
use hydromuscle_models::physics::geometry::MuscleGeometry;
use hydromuscle_models::studies::bladder_numbers;
use hydromuscle_models::studies::quasi_static::QuasiStaticMuscle;
use hydromuscle_models::units::{P_ATM, bar, deg, to_bar};

fn muscle(b: Bladder) -> QuasiStaticMuscle {
    QuasiStaticMuscle::from_calibrated(&b.muscle().unwrap()).unwrap()
}

/// Lowest pressure at which the free strain reaches `target`, Pa (the study's
/// bisection, checked to reach it below 20 bar).
fn pressure_for_free_strain(m: &QuasiStaticMuscle, target: f64) -> f64 {
    assert!(m.free_strain(bar(20.0)) >= target);
    bladder_numbers::pressure_for_free_strain(m, target)
}

fn average_blocked_force_ratio(b: Bladder) -> f64 {
    bladder_numbers::mean_blocked_force_ratio(&muscle(b), &muscle(Bladder::Latex))
}

#[test]
fn ideal_model_maximum_strain_is_34_percent_for_every_bladder() {
    // sec 1.5.1: "the 34% predicted by the model" at alpha0 = 28.7 deg.
    for b in Bladder::ALL {
        let g = muscle(b).geometry;
        assert!((g.alpha0 - deg(28.7)).abs() < 1e-12);
        assert!((g.max_strain() - 0.34).abs() < 0.005, "{b:?}");
    }
}

#[test]
fn ldpe_slenderness_is_23_and_lengths_lie_in_14_6_to_17_3_cm() {
    let ldpe = muscle(Bladder::Ldpe).geometry;
    assert!((ldpe.l0 / ldpe.r0 - 23.0).abs() < 0.05);
    for b in Bladder::ALL {
        let l0 = muscle(b).geometry.l0;
        assert!((0.146 - 1e-9..=0.173 + 1e-9).contains(&l0), "{b:?}");
        assert!(l0 >= ldpe.l0);
    }
    assert!((muscle(Bladder::Latex).geometry.l0 - 0.173).abs() < 1e-12);
}

#[test]
fn latex_reaches_20_percent_free_contraction_at_2_9_bar() {
    let p = pressure_for_free_strain(&muscle(Bladder::Latex), 0.20);
    assert!((to_bar(p) - 2.9).abs() < 0.01, "{} bar", to_bar(p));
}

#[test]
fn viton_reaches_20_percent_free_contraction_at_5_3_bar() {
    let p = pressure_for_free_strain(&muscle(Bladder::Viton), 0.20);
    assert!((to_bar(p) - 5.3).abs() < 0.01, "{} bar", to_bar(p));
}

#[test]
fn ldpe_reaches_20_percent_free_contraction_at_0_2_bar() {
    let p = pressure_for_free_strain(&muscle(Bladder::Ldpe), 0.20);
    assert!((to_bar(p) - 0.2).abs() < 0.005, "{} bar", to_bar(p));
}

#[test]
fn ldpe_needs_about_93_percent_less_pressure_for_20_percent_thesis_rounds_to_92_9() {
    // 0.2 / 2.9 bar is 93.1 % less; the thesis's 92.9 % implies 0.206 bar (rounding).
    let l = pressure_for_free_strain(&muscle(Bladder::Latex), 0.20);
    let d = pressure_for_free_strain(&muscle(Bladder::Ldpe), 0.20);
    let less = 100.0 * (1.0 - d / l);
    assert!((less - 92.9).abs() < 0.5, "{less} %");
}

#[test]
fn viton_needs_about_83_percent_more_pressure_for_20_percent_thesis_says_81_2() {
    // 5.3 / 2.9 bar is 82.8 % more; the thesis's 81.2 % implies 5.25 bar: the two stated
    // numbers differ by their rounding, so 2 points of tolerance.
    let l = pressure_for_free_strain(&muscle(Bladder::Latex), 0.20);
    let v = pressure_for_free_strain(&muscle(Bladder::Viton), 0.20);
    let more = 100.0 * (v / l - 1.0);
    assert!((more - 81.2).abs() < 2.0, "{more} %");
}

#[test]
fn ldpe_blocked_force_is_28_percent_above_latex_on_average() {
    let r = average_blocked_force_ratio(Bladder::Ldpe);
    assert!((r - 1.28).abs() < 0.002, "{r}");
}

#[test]
fn viton_blocked_force_is_13_percent_below_latex_on_average() {
    let r = average_blocked_force_ratio(Bladder::Viton);
    assert!((r - 0.87).abs() < 0.002, "{r}");
}

#[test]
fn thesis_ideal_model_blocked_force_ratios_need_braid_angles_within_2_deg() {
    // sec 1.4.2: braid-angle differences of at most 2 deg make the ideal model (Eq 1.14)
    // predict LDPE +11 % and Viton -7.4 % blocked force vs latex. Check the thesis is
    // consistent: the angles that give these ratios lie within 2 deg of each other.
    let ideal_block = |alpha: f64| {
        let g = MuscleGeometry::new(6.35e-3, 0.17, alpha).unwrap();
        g.a() - g.b()
    };
    let solve = |ratio: f64| {
        let target = ratio * ideal_block(deg(28.7));
        let (mut lo, mut hi) = (deg(20.0), deg(40.0)); // a - b falls with alpha
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if ideal_block(mid) > target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo.to_degrees()
    };
    let (a_ldpe, a_viton) = (solve(1.11), solve(0.926));
    assert!(a_ldpe < 28.7 && a_viton > 28.7);
    assert!(a_viton - a_ldpe <= 2.0, "{a_ldpe} .. {a_viton} deg");
}

fn max_hysteresis(b: Bladder) -> f64 {
    let m = muscle(b);
    m.max_hysteresis(bar(5.2)).unwrap().fraction_fso
}

#[test]
fn latex_maximum_hysteresis_at_5_2_bar_is_7_0_percent_fso() {
    let h = max_hysteresis(Bladder::Latex);
    assert!((h - 0.070).abs() < 0.0005, "{h}");
}

#[test]
fn ldpe_maximum_hysteresis_at_5_2_bar_is_11_percent_fso() {
    let h = max_hysteresis(Bladder::Ldpe);
    assert!((h - 0.11).abs() < 0.0005, "{h}");
}

#[test]
fn viton_maximum_hysteresis_at_5_2_bar_is_9_9_percent_fso() {
    let h = max_hysteresis(Bladder::Viton);
    assert!((h - 0.099).abs() < 0.0005, "{h}");
}

#[test]
fn hysteresis_loops_are_counterclockwise_with_extension_above() {
    // Fig 1.10: shortening on the lower curve, lengthening on the upper one.
    for b in Bladder::ALL {
        let l = muscle(b).hysteresis_loop(bar(4.1), 200).unwrap();
        assert_eq!(l.strains.len(), 200);
        for k in 0..200 {
            assert!(
                l.extension[k] >= l.contraction[k],
                "{b:?} at {}",
                l.strains[k]
            );
        }
        assert!(l.extension[0] > l.contraction[0]);
        assert_eq!(*l.extension.last().unwrap(), 0.0);
    }
}

#[test]
fn latex_hydraulic_cycle_is_over_60_percent_efficient_at_5_2_bar() {
    // sec 1.6: "over 60% efficiency at 5.2 bar over one full action cycle"
    let c = muscle(Bladder::Latex).cycle(bar(5.2), P_ATM, None).unwrap();
    assert!(c.hydraulic_efficiency > 0.60, "{}", c.hydraulic_efficiency);
    assert!(c.hydraulic_efficiency < 0.70, "{}", c.hydraulic_efficiency);
}

#[test]
fn latex_pneumatic_cycle_is_about_27_percent_efficient_at_5_2_bar_model_gives_28_5() {
    // ~27 % pneumatic with > 60 % hydraulic needs a ratio above 2.22; the isothermal
    // compression energy gives 2.19 at 5.2 bar, so the model sits 1.5 points above 27 %.
    let c = muscle(Bladder::Latex).cycle(bar(5.2), P_ATM, None).unwrap();
    assert!(
        (c.pneumatic_efficiency - 0.27).abs() < 0.02,
        "{}",
        c.pneumatic_efficiency
    );
}

#[test]
fn hydraulic_is_over_twice_as_efficient_as_pneumatic_at_5_2_bar() {
    let c = muscle(Bladder::Latex).cycle(bar(5.2), P_ATM, None).unwrap();
    assert!(c.hydraulic_efficiency > 2.0 * c.pneumatic_efficiency);
    // and the maxima over the tested 1-5.2 bar (sec 1.6)
    let m = muscle(Bladder::Latex);
    let ps: Vec<f64> = [1.0, 2.0, 3.1, 4.1, 5.2].iter().map(|&p| bar(p)).collect();
    let cs = m.cycle_vs_pressure(&ps, P_ATM).unwrap();
    let max_h = cs
        .iter()
        .map(|c| c.hydraulic_efficiency)
        .fold(0.0, f64::max);
    let max_p = cs
        .iter()
        .map(|c| c.pneumatic_efficiency)
        .fold(0.0, f64::max);
    assert!(max_h > 2.0 * max_p, "{max_h} vs {max_p}");
}

#[test]
fn hydraulic_efficiency_rises_with_pressure_for_every_bladder() {
    // sec 1.4.2: "All of the muscle's efficiencies benefit from an increase in operating
    // pressure"; sec 1.2.2: the latex efficiency rises, then begins to plateau.
    let ps: Vec<f64> = (0..=14).map(|k| bar(0.5 + 0.45 * f64::from(k))).collect();
    for b in Bladder::ALL {
        let cs = muscle(b).cycle_vs_pressure(&ps, P_ATM).unwrap();
        for w in cs.windows(2) {
            assert!(
                w[1].hydraulic_efficiency >= w[0].hydraulic_efficiency,
                "{b:?} at {} bar",
                to_bar(w[1].p_max)
            );
            assert!(w[1].work >= w[0].work);
            assert!(
                w[1].work > w[0].work || w[1].work == 0.0,
                "below the threshold pressure"
            );
            assert!(w[1].hydraulic_energy > w[0].hydraulic_energy);
        }
    }
}

#[test]
fn ldpe_model_efficiency_levels_off_near_80_percent() {
    // Fig 1.15 (c), Eq 1.20: "The efficiency of the LDPE muscle begins to level off
    // around 80%".
    let m = muscle(Bladder::Ldpe);
    let e = |p: f64| m.model_efficiency(bar(p)).unwrap();
    assert!((e(6.9) - 0.80).abs() < 0.03, "{}", e(6.9));
    let low_slope = (e(2.0) - e(0.5)) / 1.5;
    let high_slope = (e(6.9) - e(5.2)) / 1.7;
    assert!(high_slope > 0.0 && high_slope < 0.5 * low_slope);
}

#[test]
fn ldpe_hydraulic_cycle_charges_less_than_eq_1_20_and_wastes_energy() {
    // sec 1.6: "The LDPE muscle has a maximum efficiency of almost 80%". The model's cycle
    // is at 89.7 % at 5.2 bar (outside the thesis's +-10 % band): that shortfall is kept
    // by the report (`ch1.ldpe.hydraulic_cycle_efficiency_5_2bar` in
    // report/expected_rows.txt, predicted, outside), not pinned here, so the model may
    // move toward 80 %. What must hold whatever the calibration: the cycle is lossy
    // (below 1), and it charges the slack volume at the low pressure at which the bag
    // takes it up (int P dV), never more than Eq 1.20, which charges the whole volume at
    // full pressure, so its efficiency is at least Eq 1.20's at the same pressure.
    let m = muscle(Bladder::Ldpe);
    let c = m.cycle(bar(5.2), P_ATM, None).unwrap();
    let eq_1_20 = m.model_efficiency(bar(5.2)).unwrap();
    assert!(
        c.hydraulic_efficiency < 1.0,
        "cycle {}",
        c.hydraulic_efficiency
    );
    assert!(
        c.hydraulic_efficiency >= eq_1_20 - 1e-9,
        "cycle {} below Eq 1.20 {}",
        c.hydraulic_efficiency,
        eq_1_20
    );
}

#[test]
fn ldpe_is_the_most_and_viton_the_least_efficient_bladder() {
    // sec 1.4.2, 1.6: LDPE superior in force, contraction and efficiency; Viton's
    // "reduced efficiencies".
    for p in [2.0, 4.1, 5.2] {
        let eta = |b| {
            muscle(b)
                .cycle(bar(p), P_ATM, None)
                .unwrap()
                .hydraulic_efficiency
        };
        let (l, v, d) = (eta(Bladder::Latex), eta(Bladder::Viton), eta(Bladder::Ldpe));
        assert!(d > l && l > v, "{p} bar: {d} {l} {v}");
    }
}

#[test]
fn ldpe_is_active_at_0_69_bar_while_the_elastomers_barely_contract() {
    // Fig 1.7 (b)
    let p = bar(0.69);
    assert!(muscle(Bladder::Ldpe).free_strain(p) > 0.2);
    assert!(muscle(Bladder::Latex).free_strain(p) < 0.1);
    assert!(muscle(Bladder::Viton).free_strain(p) < 0.05);
}

#[test]
fn slack_volume_is_minute_for_elastomers_and_much_larger_for_ldpe() {
    let v = |b: Bladder| b.muscle().unwrap().slack_volume;
    let g = muscle(Bladder::Latex).geometry;
    assert!(v(Bladder::Latex) < 0.05 * g.initial_volume());
    assert_eq!(v(Bladder::Latex), v(Bladder::Viton));
    assert!(v(Bladder::Ldpe) > 5.0 * v(Bladder::Latex));
}

#[test]
fn latex_hydraulic_efficiency_peaks_near_blocked_force_pneumatic_near_free_contraction() {
    // sec 1.3.2 and Fig 1.5 (f) at 4.1 bar
    let m = muscle(Bladder::Latex);
    let p = bar(4.1);
    let top = m.free_strain(p);
    let strains: Vec<f64> = (1..=40).map(|k| top * f64::from(k) / 40.0).collect();
    let pts = m.cycle_vs_contraction(p, P_ATM, &strains).unwrap();
    let argmax = |f: &dyn Fn(usize) -> f64| {
        (0..pts.len())
            .max_by(|&i, &j| f(i).total_cmp(&f(j)))
            .unwrap()
    };
    let ih = argmax(&|i| pts[i].hydraulic_efficiency);
    let ip = argmax(&|i| pts[i].pneumatic_efficiency);
    assert!(ih < 8, "hydraulic peak at {}", pts[ih].strain);
    assert!(ip > 20, "pneumatic peak at {}", pts[ip].strain);
    // pneumatic plateaus over the second half of the stroke
    let half = pts[20].pneumatic_efficiency;
    assert!(
        pts.iter()
            .skip(20)
            .all(|q| (q.pneumatic_efficiency - half).abs() < 0.03)
    );
}

#[test]
fn ldpe_efficiency_diminishes_less_over_the_stroke_than_the_elastomers() {
    // sec 1.4.2, Fig 1.9 (f) at 4.1 bar
    let drop = |b: Bladder| {
        let m = muscle(b);
        let p = bar(4.1);
        let top = m.free_strain(p);
        let strains: Vec<f64> = (1..=40).map(|k| top * f64::from(k) / 40.0).collect();
        let pts = m.cycle_vs_contraction(p, P_ATM, &strains).unwrap();
        let peak = pts
            .iter()
            .map(|q| q.hydraulic_efficiency)
            .fold(0.0, f64::max);
        1.0 - pts.last().unwrap().hydraulic_efficiency / peak
    };
    let (d, l, v) = (
        drop(Bladder::Ldpe),
        drop(Bladder::Latex),
        drop(Bladder::Viton),
    );
    assert!(d < 0.5 * l && d < 0.5 * v, "{d} {l} {v}");
}
