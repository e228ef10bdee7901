//! Bundle dynamics: statics, slack fibers and the upshift lag, step-size convergence,
//! stability, volume conservation and input errors.

use hydromuscle_models::physics::bundle::{Bundle, BundleInputs, BundleParams};
use hydromuscle_models::physics::supply::SupplyParams;

fn chords_at_strain(p: &BundleParams, eps: f64) -> Vec<f64> {
    vec![p.geometry.l0 * (1.0 - eps); p.fiber_count()]
}

fn ideal(mut p: BundleParams) -> BundleParams {
    p.supply = SupplyParams::ideal(p.supply.pressure);
    p
}

#[test]
fn blocked_unit_at_constant_command_reaches_supply_pressure_and_the_force_law() {
    let p = ideal(BundleParams::silicone_bundle());
    let chords = chords_at_strain(&p, 0.1);
    let mut b = Bundle::at_rest(p.clone(), &chords).unwrap();
    let rates = vec![0.0; p.fiber_count()];
    let cmds = [2.0, -5.0, -5.0];
    for _ in 0..3000 {
        b.step(
            1e-3,
            &BundleInputs {
                valve_commands: &cmds,
                chords: &chords,
                chord_rates: &rates,
            },
        )
        .unwrap();
    }
    let ps = p.supply.pressure;
    assert!(
        (b.unit_pressure(0) - ps).abs() < 1e-6 * ps,
        "{}",
        b.unit_pressure(0)
    );
    assert!(b.unit_pressure(1).abs() < 1.0);
    let f = p
        .force
        .tension_at_rate(&p.geometry, ps, 0.1, 0.0, p.fiber.rate_scale);
    assert!(
        (b.fiber_tension(0) - f).abs() < 1e-6 * f,
        "{} vs {f}",
        b.fiber_tension(0)
    );
    assert!(!b.fiber_is_slack(0) && b.fiber_is_slack(2));
    assert!(b.fiber_tension(2) <= 0.0);
}

/// Chord lengths and rates at a time, written into the two slices.
type ChordFn<'a> = &'a dyn Fn(f64, &mut [f64], &mut [f64]);

/// Runs `bundle` for `t_end` seconds with outer step `dt`, commands `cmd(t)` held over
/// each step and chords `chord(t)` (with their rates) sampled at each step's start.
fn run(b: &mut Bundle, dt: f64, t_end: f64, cmd: &dyn Fn(f64, &mut [f64]), chord: ChordFn) {
    let (nu, nf) = (b.unit_count(), b.fiber_count());
    let (mut u, mut c, mut r) = (vec![0.0; nu], vec![0.0; nf], vec![0.0; nf]);
    let n = (t_end / dt).round() as usize;
    for k in 0..n {
        let t = k as f64 * dt;
        cmd(t, &mut u);
        chord(t, &mut c, &mut r);
        b.step(
            dt,
            &BundleInputs {
                valve_commands: &u,
                chords: &c,
                chord_rates: &r,
            },
        )
        .unwrap();
    }
}

fn fixed_chords(l: f64) -> impl Fn(f64, &mut [f64], &mut [f64]) {
    move |_t, c: &mut [f64], r: &mut [f64]| {
        c.fill(l);
        r.fill(0.0);
    }
}

/// Time for unit 0, recruited from vented at `P = 0` with 1 V, to pull `threshold` N
/// with its chord held at strain `eps`; also the fluid taken when its fibers went taut.
fn recruitment_lag(eps: f64, threshold: f64) -> (f64, f64, f64) {
    let p = ideal(BundleParams::silicone_bundle());
    let l = p.geometry.l0 * (1.0 - eps);
    let chords = vec![l; p.fiber_count()];
    let rates = vec![0.0; p.fiber_count()];
    let mut b = Bundle::at_rest(p.clone(), &chords).unwrap();
    let m0 = b.unit_content(0);
    let cmds = [1.0, -5.0, -5.0];
    let dt = 1e-4;
    let mut fill = f64::NAN;
    for k in 1..=40_000 {
        b.step(
            dt,
            &BundleInputs {
                valve_commands: &cmds,
                chords: &chords,
                chord_rates: &rates,
            },
        )
        .unwrap();
        if fill.is_nan() && !b.fiber_is_slack(0) {
            fill = b.unit_content(0) - m0;
        }
        if b.fiber_tension(0) + b.fiber_tension(1) >= threshold {
            let g = &p.geometry;
            return (k as f64 * dt, fill, 2.0 * (g.volume(eps) - g.volume(0.0)));
        }
    }
    panic!("unit never pulled {threshold} N at strain {eps}");
}

#[test]
fn upshift_lag_grows_with_the_strain_at_which_a_unit_is_recruited() {
    // sec 2.6.1: a motor unit recruited at a contracted state "is in a largely buckled
    // state and requires even more oil volume to be delivered before it starts
    // generating tension". Arm at -25 deg: 4.4 % strain; at +5 deg: 14.6 %.
    let (t_low, fill_low, geo_low) = recruitment_lag(0.044, 100.0);
    let (t_high, fill_high, geo_high) = recruitment_lag(0.146, 100.0);
    eprintln!(
        "recruitment lag at 1 V: {t_low:.3} s at 4.4 % (fill {fill_low:.3e} m3, geometric {geo_low:.3e}), {t_high:.3} s at 14.6 % (fill {fill_high:.3e}, geometric {geo_high:.3e})"
    );
    assert!(
        t_high > 2.0 * t_low,
        "lag {t_high} s at 14.6 % vs {t_low} s at 4.4 %"
    );
    // the fluid taken before the fibers pull is the geometric fill volume V(eps) - V(0)
    // of both fibers (plus a little compression of the oil and hoses at low pressure)
    for (fill, geo) in [(fill_low, geo_low), (fill_high, geo_high)] {
        assert!(
            fill >= geo && (fill - geo) < 0.02 * geo,
            "fill {fill} vs geometric {geo}"
        );
    }
    assert!(fill_high > 2.5 * fill_low);
}

fn moving_scenario(b: &mut Bundle, dt: f64) {
    let l0 = b.params().geometry.l0;
    run(
        b,
        dt,
        1.0,
        &|t, u| {
            u[0] = 4.0 * (2.0 * std::f64::consts::PI * 1.3 * t).sin() + 1.0;
            for (j, v) in u.iter_mut().enumerate().skip(1) {
                *v = if t > 0.3 * j as f64 { 2.0 } else { -5.0 };
            }
        },
        &move |t, c, r| {
            let w = 2.0 * std::f64::consts::PI * 0.5;
            for x in c.iter_mut() {
                *x = l0 * (1.0 - 0.09 - 0.05 * (w * t).sin());
            }
            for x in r.iter_mut() {
                *x = -l0 * 0.05 * w * (w * t).cos();
            }
        },
    );
}

fn unsubstepped(p: BundleParams) -> BundleParams {
    BundleParams {
        max_internal_step: 1.0,
        ..p
    }
}

#[test]
fn results_converge_with_step_size() {
    let p = unsubstepped(ideal(BundleParams::silicone_bundle()));
    let mut runs = Vec::new();
    for dt in [1e-2, 1e-3, 1e-4, 1e-5] {
        let mut b = Bundle::new(p.clone()).unwrap();
        moving_scenario(&mut b, dt);
        runs.push(b);
    }
    let reference = &runs[3];
    let err = |b: &Bundle| {
        (0..3)
            .map(|u| (b.unit_pressure(u) - reference.unit_pressure(u)).abs())
            .fold(0.0, f64::max)
            / p.supply.pressure
            + (b.total_tension() - reference.total_tension()).abs() / reference.total_tension()
    };
    let (e2, e3, e4) = (err(&runs[0]), err(&runs[1]), err(&runs[2]));
    eprintln!("relative error vs dt 1e-5: dt 1e-2 {e2:.2e}, 1e-3 {e3:.2e}, 1e-4 {e4:.2e}");
    assert!(e2 < 0.1, "dt 1e-2 differs by {e2}");
    assert!(
        e3 < 0.5 * e2 && e4 < 0.5 * e3,
        "errors {e2} {e3} {e4} must shrink"
    );
    assert!(e4 < 1e-3, "{e4}");
}

#[test]
fn sub_stepping_makes_long_outer_steps_agree_with_the_internal_step() {
    let p = ideal(BundleParams::silicone_bundle());
    let mut fine = Bundle::new(p.clone()).unwrap();
    let mut coarse = Bundle::new(p.clone()).unwrap();
    moving_scenario(&mut fine, 1e-3);
    moving_scenario(&mut coarse, 1e-2);
    for u in 0..3 {
        let d = (fine.unit_pressure(u) - coarse.unit_pressure(u)).abs();
        assert!(d < 0.02 * p.supply.pressure, "unit {u}: {d} Pa");
    }
}

#[test]
fn stable_at_the_longest_and_shortest_outer_steps() {
    for dt in [0.1, 1e-5] {
        let p = unsubstepped(ideal(BundleParams::silicone_bundle()));
        let ps = p.supply.pressure;
        let mut b = Bundle::new(p.clone()).unwrap();
        let t_end = if dt > 1e-3 { 3.0 } else { 0.2 };
        moving_scenario(&mut b, dt);
        let l = p.geometry.l0 * 0.9;
        run(&mut b, dt, t_end, &|_t, u| u.fill(10.0), &fixed_chords(l));
        for u in 0..3 {
            let pu = b.unit_pressure(u);
            assert!(
                pu.is_finite() && pu > -1e3 && pu <= ps * (1.0 + 1e-9),
                "dt {dt}: {pu}"
            );
        }
        if dt > 1e-3 {
            // a blocked unit at full opening settles at the supply pressure
            assert!((b.unit_pressure(0) - ps).abs() < 1e-6 * ps);
        }
        assert!(b.total_tension().is_finite());
    }
}

#[test]
fn valve_flow_integral_equals_the_change_of_fluid_content() {
    let p = ideal(BundleParams::silicone_bundle());
    let mut b = Bundle::new(p).unwrap();
    let m0: f64 = (0..3).map(|u| b.unit_content(u)).sum();
    moving_scenario(&mut b, 1e-3);
    let m1: f64 = (0..3).map(|u| b.unit_content(u)).sum();
    let l = b.ledger();
    let net = l.supplied_volume - l.returned_volume;
    assert!(((m1 - m0) - net).abs() < 1e-12 * m0, "{} vs {net}", m1 - m0);
    assert!(l.supplied_volume > 1e-5, "the scenario moves fluid");
}

#[test]
fn single_equivalent_muscle_holds_six_fibers_on_one_valve() {
    let p = ideal(BundleParams::single_equivalent_muscle());
    assert_eq!((p.units, p.fibers_per_unit), (1, 6));
    let l = p.geometry.l0 * (1.0 - 0.146);
    let mut b = Bundle::at_rest(p.clone(), &[l; 6]).unwrap();
    run(&mut b, 1e-3, 3.0, &|_t, u| u[0] = 3.0, &fixed_chords(l));
    let ps = p.supply.pressure;
    let f = p
        .force
        .tension_at_rate(&p.geometry, ps, 0.146, 0.0, p.fiber.rate_scale);
    assert!((b.total_tension() - 6.0 * f).abs() < 1e-6 * f);
    assert!((0..6).all(|i| !b.fiber_is_slack(i)));
}

#[test]
fn n_units_of_k_fibers_generalise_the_bundle() {
    let p = ideal(BundleParams::silicone_bundle()).with_layout(4, 3);
    let l = p.geometry.l0 * 0.92;
    let mut b = Bundle::at_rest(p.clone(), &[l; 12]).unwrap();
    run(
        &mut b,
        1e-3,
        2.0,
        &|_t, u| {
            u.fill(-5.0);
            u[0] = 3.0;
            u[2] = 3.0;
        },
        &fixed_chords(l),
    );
    assert_eq!((b.unit_count(), b.fiber_count()), (4, 12));
    for i in 0..12 {
        let active = i / 3 == 0 || i / 3 == 2;
        assert_eq!(b.fiber_is_slack(i), !active, "fiber {i}");
    }
}

#[test]
fn droop_supply_follows_its_characteristic_and_drops_10_percent_at_rated_flow() {
    let p = BundleParams::single_equivalent_muscle();
    let hydromuscle_models::physics::supply::SupplyModel::Droop { rated_flow, .. } = p.supply.model
    else {
        panic!("preset supply is the drooping rig pump");
    };
    let mut b = Bundle::new(p.clone()).unwrap();
    let l0 = p.geometry.l0;
    // contract the chords so the unit takes flow while the rail droops
    run(&mut b, 1e-3, 0.6, &|_t, u| u[0] = 0.9, &move |t, c, r| {
        c.fill(l0 * (1.0 - 0.02 - 0.2 * t));
        r.fill(-0.2 * l0);
    });
    let (ps, q) = (b.supply_pressure(), b.supply_flow());
    assert!(q > 0.0);
    // bounded droop: quadratic up to rated flow, 10 % at and above it (sec 2.6.2)
    let expected = p.supply.pressure * (1.0 - 0.1 * (q / rated_flow).powi(2).min(1.0));
    assert!((ps - expected).abs() < 1e-6 * ps, "{ps} vs {expected}");
    assert!((p.supply.droop_pressure(rated_flow) / p.supply.pressure - 0.9).abs() < 1e-12);
}

#[test]
fn fixed_pump_bleeds_excess_over_the_relief() {
    use hydromuscle_models::physics::supply::SupplyModel;
    use hydromuscle_models::units::{bar, lpm};
    let mut p = BundleParams::silicone_bundle();
    p.supply = SupplyParams {
        pressure: bar(8.0),
        tank_pressure: 0.0,
        model: SupplyModel::FixedPumpRelief {
            pump_flow: lpm(3.0),
            relief_resistance: bar(0.5) / lpm(3.0),
        },
    };
    let l = p.geometry.l0 * 0.9;
    let mut b = Bundle::at_rest(p.clone(), &[l; 6]).unwrap();
    // a wide-open valve asks for more than 3 Lpm: the rail falls below cracking
    run(&mut b, 1e-3, 0.002, &|_t, u| u.fill(10.0), &fixed_chords(l));
    let sp = *b.supply_point();
    assert!(sp.pressure < bar(8.0) && sp.relief_flow == 0.0);
    assert!((sp.valve_flow - lpm(3.0)).abs() < 1e-6 * lpm(3.0), "{sp:?}");
    // blocked units: all pump flow goes over the relief
    run(&mut b, 1e-3, 3.0, &|_t, u| u.fill(10.0), &fixed_chords(l));
    let sp = *b.supply_point();
    assert!(sp.valve_flow.abs() < 1e-9 && (sp.relief_flow - lpm(3.0)).abs() < 1e-6 * lpm(3.0));
    assert!((sp.pressure - bar(8.5)).abs() < 10.0, "{}", sp.pressure);
    let l = b.ledger();
    assert!(l.relief_loss > 0.0 && l.pump_closure_error().abs() < 1e-6 * l.pump_energy);
}

#[test]
fn load_sensing_supply_rides_a_margin_above_the_highest_unit() {
    use hydromuscle_models::physics::supply::SupplyModel;
    use hydromuscle_models::units::bar;
    let mut p = BundleParams::silicone_bundle();
    p.supply = SupplyParams {
        pressure: bar(8.27),
        tank_pressure: 0.0,
        model: SupplyModel::LoadSensing { margin: bar(1.0) },
    };
    let l0 = p.geometry.l0;
    let mut b = Bundle::new(p).unwrap();
    moving_scenario(&mut b, 1e-3);
    let pmax = (0..3).map(|u| b.unit_pressure(u)).fold(f64::MIN, f64::max);
    assert!(b.supply_pressure() <= bar(8.27) + 1e-9);
    assert!(b.supply_pressure() >= bar(1.0));
    assert!((b.supply_pressure() - (pmax + bar(1.0)).min(bar(8.27))).abs() < bar(0.5));
    let _ = l0;
}

#[test]
fn bad_inputs_name_the_input_and_leave_the_state_unchanged() {
    let p = BundleParams::silicone_bundle();
    let mut b = Bundle::new(p.clone()).unwrap();
    let l = p.geometry.l0;
    let ok_c = vec![l; 6];
    let r = vec![0.0; 6];
    let u = [1.0, 1.0, 1.0];
    let mut bad = ok_c.clone();
    bad[3] = f64::NAN;
    let step = |b: &mut Bundle, dt: f64, u: &[f64], c: &[f64], r: &[f64]| {
        b.step(
            dt,
            &BundleInputs {
                valve_commands: u,
                chords: c,
                chord_rates: r,
            },
        )
        .unwrap_err()
        .to_string()
    };
    let e = step(&mut b, 1e-3, &u, &bad, &r);
    assert!(e.contains("chords[3]"), "{e}");
    bad[3] = -0.1;
    assert!(step(&mut b, 1e-3, &u, &bad, &r).contains("chords[3]"));
    bad[3] = 2.0 * l;
    assert!(step(&mut b, 1e-3, &u, &bad, &r).contains("chords[3]"));
    let e = step(&mut b, 1e-3, &u, &ok_c[..5], &r);
    assert!(e.contains("chords") && e.contains("expected 6"), "{e}");
    let e = step(&mut b, 1e-3, &[1.0, f64::INFINITY, 1.0], &ok_c, &r);
    assert!(e.contains("valve_commands[1]"), "{e}");
    let mut br = r.clone();
    br[5] = f64::NAN;
    assert!(step(&mut b, 1e-3, &u, &ok_c, &br).contains("chord_rates[5]"));
    for dt in [0.0, -1e-3, f64::NAN] {
        assert!(step(&mut b, dt, &u, &ok_c, &r).contains("dt"));
    }
    assert_eq!(b.time(), 0.0);
    assert_eq!(b.unit_pressure(0), 0.0);
    assert!(b.unit_pressure(7).is_nan());
}

#[test]
fn invalid_parameters_name_the_parameter() {
    use hydromuscle_models::units::deg;
    let base = BundleParams::silicone_bundle();
    let check = |p: BundleParams, name: &str| {
        let e = Bundle::new(p).unwrap_err().to_string();
        assert!(e.contains(name), "expected `{name}` in: {e}");
    };
    let mut p = base.clone();
    p.geometry.r0 = 0.0;
    check(p, "geometry.r0");
    let mut p = base.clone();
    p.geometry.alpha0 = deg(60.0);
    check(p, "geometry.alpha0");
    let mut p = base.clone();
    p.geometry.alpha0 = 0.0;
    check(p, "geometry.alpha0");
    let mut p = base.clone();
    p.supply.tank_pressure = p.supply.pressure;
    check(p, "supply.pressure");
    check(base.clone().with_layout(0, 2), "bundle.units");
    check(base.clone().with_layout(3, 0), "bundle.fibers_per_unit");
    let mut p = base.clone();
    p.fluid.liquid_bulk_modulus = f64::NAN;
    check(p, "fluid.liquid_bulk_modulus");
    let mut p = base.clone();
    p.valve.cv = f64::NAN;
    check(p, "valve.cv");
    let mut p = base.clone();
    p.max_internal_step = 0.0;
    check(p, "max_internal_step");
    let mut p = base.clone();
    p.hose.dead_volume = f64::NAN;
    check(p, "hose.dead_volume");
    let mut p = base;
    p.fiber.activation_pressure = -1.0;
    check(p, "fiber.activation_pressure");
}

#[test]
fn a_cloned_bundle_continues_identically() {
    let p = BundleParams::silicone_bundle();
    let mut a = Bundle::new(p).unwrap();
    moving_scenario(&mut a, 1e-3);
    let mut b = a.clone();
    moving_scenario(&mut a, 1e-3);
    moving_scenario(&mut b, 1e-3);
    assert_eq!(a.unit_pressure(0), b.unit_pressure(0));
    assert_eq!(a.ledger(), b.ledger());
}

#[test]
fn a_serialized_bundle_restores_and_continues_identically() {
    let mut a = Bundle::new(BundleParams::silicone_bundle()).unwrap();
    moving_scenario(&mut a, 1e-3);
    let text = toml::to_string(&a).unwrap();
    let mut b: Bundle = toml::from_str(&text).unwrap();
    moving_scenario(&mut a, 1e-3);
    moving_scenario(&mut b, 1e-3);
    assert_eq!(a.unit_pressure(2), b.unit_pressure(2));
    assert_eq!(a.fiber_own_length(5), b.fiber_own_length(5));
    assert_eq!(a.ledger(), b.ledger());
}

#[test]
fn preset_loads_with_units_and_names_bad_entries() {
    use hydromuscle_models::physics::bundle_preset::BundlePreset;
    use hydromuscle_models::presets;
    let p = BundleParams::try_silicone_bundle().unwrap();
    assert_eq!((p.units, p.fibers_per_unit), (3, 2));
    assert!((p.supply.pressure - 827_370.9).abs() < 1.0);
    assert!((hydromuscle_models::units::cv_to_lpm_per_v_sqrt_bar(p.valve.cv) - 1.34).abs() < 1e-12);
    assert!((p.geometry.alpha0.to_degrees() - 29.7).abs() < 1e-12);
    let text = presets::preset_text("silicone_bundle").unwrap();
    let bad = text.replacen("unit = \"Lpm/V/sqrt(bar)\"", "unit = \"bar\"", 1);
    let preset: BundlePreset = presets::parse("probe", &bad).unwrap();
    let e = preset.to_params().unwrap_err().to_string();
    assert!(e.contains("valve.cv"), "{e}");
    let bad = text.replacen("kind = \"droop\"", "kind = \"magic\"", 1);
    let preset: BundlePreset = presets::parse("probe", &bad).unwrap();
    assert!(
        preset
            .to_params()
            .unwrap_err()
            .to_string()
            .contains("supply.kind")
    );
}

#[test]
fn pressure_rises_by_the_delivered_volume_over_the_unit_compliance() {
    // Blocked, taut fibers (chord = l0): the only compliance is the fluid's
    // (V / beta_eff, sec 2.2.2) and the hose wall's (V_dead C_h), so a small delivered
    // volume dm raises the pressure by dm / C. 1 % entrained air makes C ~40x larger.
    use hydromuscle_models::physics::fluid::FluidParams;
    let mut rises = Vec::new();
    for fluid in [
        FluidParams::hydraulic_oil(),
        FluidParams::hydraulic_oil_with_air(0.01),
    ] {
        let mut p = ideal(BundleParams::silicone_bundle());
        p.fluid = fluid.clone();
        let l0 = p.geometry.l0;
        let mut b = Bundle::new(p.clone()).unwrap();
        let m0 = b.unit_content(0);
        b.step(
            1e-4,
            &BundleInputs {
                valve_commands: &[10.0, 0.0, 0.0],
                chords: &[l0; 6],
                chord_rates: &[0.0; 6],
            },
        )
        .unwrap();
        let dm = b.unit_content(0) - m0;
        let v_total = 2.0 * p.geometry.initial_volume() + p.hose.dead_volume;
        let c =
            v_total / fluid.effective_bulk_modulus(0.0) + p.hose.dead_volume * p.hose.compliance;
        let dp = b.unit_pressure(0);
        assert!(
            dm > 0.0 && (dp - dm / c).abs() < 0.02 * dp,
            "{dp} vs {}",
            dm / c
        );
        rises.push(dp);
    }
    assert!(rises[1] < rises[0] / 20.0, "{rises:?}");
}

#[test]
fn load_sensing_rail_is_the_highest_unit_pressure_plus_the_margin() {
    use hydromuscle_models::physics::supply::SupplyModel;
    use hydromuscle_models::units::bar;
    let mut p = BundleParams::silicone_bundle();
    p.supply = SupplyParams {
        pressure: bar(8.27),
        tank_pressure: 0.0,
        model: SupplyModel::LoadSensing { margin: bar(1.0) },
    };
    let l = p.geometry.l0 * 0.93;
    let mut b = Bundle::at_rest(p, &[l; 6]).unwrap();
    for k in 0..800 {
        let before = (0..3).map(|u| b.unit_pressure(u)).fold(f64::MIN, f64::max);
        let cmd = if k < 400 { 2.0 } else { -1.0 };
        b.step(
            1e-3,
            &BundleInputs {
                valve_commands: &[cmd, 0.5 * cmd, -5.0],
                chords: &[l; 6],
                chord_rates: &[0.0; 6],
            },
        )
        .unwrap();
        let expected = (before + bar(1.0)).clamp(bar(1.0), bar(8.27));
        assert!((b.supply_pressure() - expected).abs() < 1e-6, "step {k}");
    }
    // the rail stays a margin above the loaded unit, below its maximum
    assert!(b.unit_pressure(0) < bar(8.27) - bar(1.0) + 1.0);
}

#[test]
fn feedforward_lift_holds_half_supply_pressure_and_the_rig_pump_droops_10_percent_at_peak_flow() {
    // The SEM lifts along the 1/4 Hz sine from -25 to +5 deg (sec 2.6.1) with the arm
    // kinematics x = R (sin th - sin th0) (Eq 3.2, R = 35.6 mm, th0 = -40 deg) prescribed
    // on every fiber's chord, and the valve commanded with the model-based feedforward
    // u = Q_m(x, x_dot) / K_q0 (Eq 3.3, 3.5, 3.7). The linearisation of Eq 3.5 is about
    // the actuator at half supply pressure, so the muscles must sit near P_S / 2 while
    // they move; the rig pump's droop (sec 2.6.2) brings the rail 10 % down at peak flow.
    use hydromuscle_models::physics::geometry::bundle_flow_demand;
    use hydromuscle_models::units::deg;
    use std::f64::consts::PI;
    let p = BundleParams::single_equivalent_muscle();
    let g = p.geometry;
    let (r, th0) = (0.0356, deg(-40.0));
    let kq0 = p.valve.flow_gain(p.supply.pressure);
    let arm = |t: f64| {
        let th = deg(-10.0) + deg(15.0) * (2.0 * PI * 0.25 * t - PI / 2.0).sin();
        let thd = deg(15.0) * 2.0 * PI * 0.25 * (2.0 * PI * 0.25 * t - PI / 2.0).cos();
        (r * (th.sin() - th0.sin()), r * th.cos() * thd)
    };
    let (x0, _) = arm(0.0);
    let c0 = [g.l0 - x0; 6];
    let mut b = Bundle::at_rest(p.clone(), &c0).unwrap();
    let hold = |b: &mut Bundle, u: f64| {
        b.step(
            1e-3,
            &BundleInputs {
                valve_commands: &[u],
                chords: &c0,
                chord_rates: &[0.0; 6],
            },
        )
        .unwrap()
    };
    // fill the slack fibers, then vent down to half supply pressure and hold
    for _ in 0..1000 {
        hold(&mut b, 1.0);
    }
    while b.unit_pressure(0) > 0.5 * p.supply.pressure {
        hold(&mut b, -0.2);
    }
    for _ in 0..200 {
        hold(&mut b, 0.0);
    }
    let (mut p_min, mut p_max, mut ps_min, mut q_max) = (f64::MAX, f64::MIN, f64::MAX, 0.0f64);
    let dt = 1e-3;
    for k in 0..8000 {
        let t = k as f64 * dt;
        let (x, xd) = arm(t);
        let u = bundle_flow_demand(&g, 6, x, xd) / kq0;
        b.step(
            dt,
            &BundleInputs {
                valve_commands: &[u],
                chords: &[g.l0 - x; 6],
                chord_rates: &[-xd; 6],
            },
        )
        .unwrap();
        let phase = (t * 0.25).fract();
        if t >= 4.0 && (0.15..0.35).contains(&phase) {
            // mid-stroke of the second cycle's lift
            p_min = p_min.min(b.unit_pressure(0));
            p_max = p_max.max(b.unit_pressure(0));
        }
        if t >= 4.0 {
            ps_min = ps_min.min(b.supply_pressure());
            q_max = q_max.max(b.supply_flow());
        }
    }
    let ps = p.supply.pressure;
    eprintln!(
        "feedforward SEM lift: P/P_S in [{:.3}, {:.3}] mid-stroke, rail min {:.3} P_S at peak flow {:.2} Lpm",
        p_min / ps,
        p_max / ps,
        ps_min / ps,
        q_max / hydromuscle_models::units::lpm(1.0)
    );
    assert!(p_min > 0.35 * ps && p_max < 0.55 * ps, "{p_min} {p_max}");
    assert!((ps_min / ps - 0.9).abs() < 0.01, "{}", ps_min / ps);
    assert!((b.fiber_is_slack(0), b.fiber_is_slack(5)) == (false, false));
}

#[test]
fn a_leaking_null_valve_settles_its_unit_midway_between_supply_and_tank() {
    // critically centred spool with laminar land leakage (sec 3.3.2): at x_v = 0 the
    // two lands leak equally at P = (P_S + P_T) / 2
    let mut p = ideal(BundleParams::silicone_bundle());
    p.valve.leakage = 1e-11;
    let l = p.geometry.l0 * 0.95;
    let mut b = Bundle::at_rest(p.clone(), &[l; 6]).unwrap();
    run(&mut b, 1e-3, 1.0, &|_t, u| u.fill(1.0), &fixed_chords(l));
    run(&mut b, 1e-2, 60.0, &|_t, u| u.fill(0.0), &fixed_chords(l));
    let mid = 0.5 * (p.supply.pressure + p.supply.tank_pressure);
    assert!(
        (b.unit_pressure(0) - mid).abs() < 1e-3 * mid,
        "{}",
        b.unit_pressure(0)
    );
    assert!(b.spool_position(0).abs() < 1e-9);
}

#[test]
fn bundles_can_move_between_threads() {
    fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<Bundle>();
    assert_send_sync::<BundleParams>();
}

#[test]
fn a_sucking_valve_cavitates_the_unit_instead_of_stretching_the_liquid() {
    // blocked units whose fibers, stretched beyond l0, are released to l0: their volume
    // grows with no fluid to fill it; the pressure stops near the cavitation pressure
    // (2 kPa absolute) instead of putting the oil in tension
    let mut p = ideal(BundleParams::silicone_bundle());
    p.hose.compliance = 0.0;
    let (_, c_hi) = p.chord_range();
    let stretched = 0.5 * (p.geometry.l0 + c_hi);
    let mut b = Bundle::at_rest(p.clone(), &[stretched; 6]).unwrap();
    // closed valves; the chords shorten to l0 in one 10 ms step, enlarging the fibers
    b.step(
        1e-2,
        &BundleInputs {
            valve_commands: &[0.0; 3],
            chords: &[p.geometry.l0; 6],
            chord_rates: &[0.0; 6],
        },
    )
    .unwrap();
    let pc = p.fluid.cavitation_gauge_pressure();
    for u in 0..3 {
        let pu = b.unit_pressure(u);
        assert!(pu < 0.0 && pu > pc - 1e4, "{pu} Pa (cavitation at {pc} Pa)");
    }
    assert!(b.ledger().relative_closure_error() < 1e-9);
}

/// The step takes one fiber's state for the next fiber of its unit when both sit at the
/// same chord and chord rate (fibers on one arm), and one rate-blend `tanh` per chord
/// rate: every fiber's state must still be the one its own chord, rate and unit pressure
/// give, also when the fibers of a unit (and of different units) differ by a hair.
#[test]
fn every_fiber_state_is_its_own_when_fibers_share_or_differ_in_chord_and_rate() {
    let p = BundleParams::silicone_bundle();
    let l0 = p.geometry.l0;
    let mut b = Bundle::new(p.clone()).unwrap();
    // unit 1: two fibers a hair apart in chord; unit 2: equal chords, rates a hair apart;
    // unit 3: both equal (shared state), at unit 1's rate (shared blend)
    let chords = [
        0.95 * l0,
        0.95 * l0 * (1.0 + 1e-12),
        0.96 * l0,
        0.96 * l0,
        0.97 * l0,
        0.97 * l0,
    ];
    // rates near zero, where the rate blend is steep
    let rates = [-1e-4, -1e-4, 1e-4, 1e-4 * (1.0 + 1e-9), -1e-4, -1e-4];
    let cmds = [2.0, 1.5, 3.0];
    let fm = p.fiber_model();
    for step in 0..400 {
        b.step(
            1e-3,
            &BundleInputs {
                valve_commands: &cmds,
                chords: &chords,
                chord_rates: &rates,
            },
        )
        .unwrap();
        if step % 50 != 49 {
            continue;
        }
        for i in 0..6 {
            let pu = b.unit_pressure(i / 2);
            let f = b.fiber(i).unwrap();
            let own = fm.state(f.chord, f.chord_rate, pu, fm.free_strain(pu).0);
            assert_eq!(
                (f.tension, f.volume, f.own_length, f.slack),
                (own.tension, own.volume, own.own_length, own.slack),
                "fiber {i} at step {step}"
            );
        }
    }
    // every unit pulls by the end (taut fibers: the rates matter), and only the fibers
    // whose chord or rate differ have different tensions
    assert!((0..6).all(|i| !b.fiber_is_slack(i) && b.fiber_tension(i) > 1.0));
    assert_ne!(b.fiber_tension(0), b.fiber_tension(1), "chords differ");
    assert_ne!(b.fiber_tension(2), b.fiber_tension(3), "rates differ");
    assert_eq!(b.fiber_tension(4), b.fiber_tension(5));
}
