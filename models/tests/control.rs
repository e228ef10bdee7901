//! Controllers (sec 3.3), feedforward (Eq 3.5-3.7), cascade inner gain, gain tables and
//! Tyreus-Luyben tuning maths. The closed-loop tests with the built-in arm are in
//! `tests/system.rs` and the `tests/thesis_ch*` files.

use hydromuscle_models::control::cascade::{
    datasheet_pressure_sensitivity, inner_gain, pressure_sensitivity, underlap_pressure_sensitivity,
};
use hydromuscle_models::control::feedforward::null_flow_gain;
use hydromuscle_models::control::tuning::{
    UltimateGain, UltimateGainSearch, analyse_oscillation, find_ultimate_gain, tyreus_luyben_pi,
    ziegler_nichols_pi,
};
use hydromuscle_models::control::{
    ControlInputs, ControlOptions, Controller, ControllerParams, FeedforwardParams, GainTable,
    PiGains, ReferenceSample, VALVE_COMMAND_LIMIT,
};
use hydromuscle_models::physics::geometry::{MuscleGeometry, bundle_flow_demand};
use hydromuscle_models::units::{bar, cv_from_lpm_per_v_sqrt_bar, deg, lpm, to_lpm};

fn ff_params() -> FeedforwardParams {
    FeedforwardParams {
        geometry: MuscleGeometry::new(6.35e-3, 0.1778, deg(29.7)).unwrap(),
        lever_arm: 0.0356,
        theta0: deg(-40.0),
        flow_coefficient: cv_from_lpm_per_v_sqrt_bar(1.34),
        supply_pressure: bar(7.6),
    }
}

#[test]
fn tyreus_luyben_rule_numbers() {
    let u = UltimateGain {
        gain: 32.0,
        period: 0.5,
    };
    let g = tyreus_luyben_pi(u);
    assert!((g.kp - 10.0).abs() < 1e-12);
    assert!(
        (g.ki - 10.0 / 1.1).abs() < 1e-12,
        "tau_I = 2.2 * 0.5 = 1.1 s"
    );
    let z = ziegler_nichols_pi(u);
    assert!((z.kp - 14.4).abs() < 1e-12);
    assert!((z.ki - 14.4 / (0.5 / 1.2)).abs() < 1e-9);
    // TL is the gentler rule (sec 2.5.2: ZN gave excessive overshoot).
    assert!(g.kp < z.kp && g.ki < z.ki);
}

#[test]
fn null_flow_gain_is_eq_3_5_at_7_6_bar() {
    // K_q0 = c_v sqrt(P_S / 2) = 1.34 Lpm/V/sqrt(bar) * sqrt(3.8 bar) = 2.612 Lpm/V.
    let k = null_flow_gain(cv_from_lpm_per_v_sqrt_bar(1.34), bar(7.6));
    assert!(
        (to_lpm(k) - 1.34 * 3.8f64.sqrt()).abs() < 1e-9,
        "{}",
        to_lpm(k)
    );
}

#[test]
fn feedforward_is_the_inverse_of_the_linearised_valve() {
    let ff = ff_params();
    let r = ReferenceSample {
        angle: deg(-10.0),
        rate: deg(30.0),
    };
    let u = ff.voltage(r, 6);
    // Q_m from Eq 3.3 with Eq 3.2.
    let x = 0.0356 * (deg(-10.0).sin() - deg(-40.0).sin());
    let xd = 0.0356 * deg(-10.0).cos() * deg(30.0);
    let q = bundle_flow_demand(&ff.geometry, 6, x, xd);
    // Linearised valve Q_v,lin = K_q0 u (Eq 3.6) delivers exactly the demand.
    assert!((ff.null_flow_gain() * u - q).abs() < 1e-15);
    assert!(
        u > 0.0 && u < 1.5,
        "sec 3.6: feedforward stays within 1.5 V: {u}"
    );
    // Proportional to the active fibers (RL1 = 2 of 6 fibers) and odd in the rate.
    assert!((ff.voltage(r, 2) - u / 3.0).abs() < 1e-12);
    let down = ff.voltage(ReferenceSample { rate: -r.rate, ..r }, 6);
    assert!((down + u).abs() < 1e-12);
    assert_eq!(ff.voltage(ReferenceSample { rate: 0.0, ..r }, 6), 0.0);
}

fn inputs(angle_ref: f64, angle: f64, pressure: f64) -> ControlInputs {
    ControlInputs {
        reference: ReferenceSample {
            angle: angle_ref,
            rate: 0.0,
        },
        angle,
        pressure,
        gain_index: 0,
        active_fibers: 6,
        pressure_saturated: false,
    }
}

/// With the conditional-integration option ([`ControlOptions::limited`]) the integral
/// holds while the valve is saturated; the thesis's default winds up (next test).
#[test]
fn pi_integrates_the_error_and_saturates_at_10_v_without_windup() {
    let gains = PiGains { kp: 20.0, ki: 10.0 };
    let mut c = Controller::with_options(
        ControllerParams::Pi {
            gains: GainTable::uniform(gains),
        },
        1e-3,
        ControlOptions::limited(),
    )
    .unwrap();
    let e = deg(1.0);
    let o = c.sample(&inputs(e, 0.0, 0.0));
    assert!((o.command - (20.0 * e + 10.0 * 1e-3 * e)).abs() < 1e-12);
    for _ in 0..999 {
        c.sample(&inputs(e, 0.0, 0.0));
    }
    assert!((c.integral() - e).abs() < 1e-12, "1 s of 1 deg error");
    // A large error saturates the valve: the integral must not grow.
    let before = c.integral();
    for _ in 0..1000 {
        let o = c.sample(&inputs(1.0, 0.0, 0.0));
        assert_eq!(o.command, VALVE_COMMAND_LIMIT);
    }
    assert_eq!(c.integral(), before, "no windup while saturated");
    // Reversing error unwinds immediately.
    c.sample(&inputs(-0.1, 0.0, 0.0));
    assert!(c.integral() < before);
}

/// The thesis's PI (the default options, sec 3.5.3: "the integrator not winding up as
/// much" with feedforward) has no anti-windup: the integral keeps integrating the error
/// while the command sits at +-10 V.
#[test]
fn thesis_pi_winds_up_while_the_valve_is_saturated() {
    assert_eq!(ControlOptions::default(), ControlOptions::thesis());
    let mut c = Controller::new(
        ControllerParams::Pi {
            gains: GainTable::uniform(PiGains { kp: 20.0, ki: 10.0 }),
        },
        1e-3,
    )
    .unwrap();
    for _ in 0..1000 {
        let o = c.sample(&inputs(1.0, 0.0, 0.0));
        assert_eq!(o.command, VALVE_COMMAND_LIMIT);
    }
    assert!((c.integral() - 1.0).abs() < 1e-9, "{}", c.integral());
}

#[test]
fn gain_table_is_looked_up_by_level() {
    let t = GainTable::per_level(vec![
        PiGains { kp: 1.0, ki: 0.1 },
        PiGains { kp: 2.0, ki: 0.2 },
        PiGains { kp: 3.0, ki: 0.3 },
    ]);
    let mut c = Controller::new(ControllerParams::Pi { gains: t.clone() }, 1e-3).unwrap();
    for (idx, kp) in [(0, 1.0), (1, 2.0), (2, 3.0), (7, 3.0)] {
        let mut inp = inputs(1e-3, 0.0, 0.0);
        inp.gain_index = idx;
        c.set_integral(0.0).unwrap();
        let o = c.sample(&inp);
        let ki = t.lookup(idx).ki;
        assert!(
            (o.command - (kp * 1e-3 + ki * 1e-6)).abs() < 1e-15,
            "level {idx}"
        );
    }
}

#[test]
fn cascade_outer_pi_sets_a_pressure_reference_tracked_by_the_inner_p() {
    let kin = inner_gain(datasheet_pressure_sensitivity(bar(7.6), 0.3, 1.0, 10.0));
    let params = ControllerParams::PiPFeedforward(hydromuscle_models::control::CascadeParams {
        outer: GainTable::uniform(PiGains {
            kp: bar(50.0),
            ki: bar(20.0),
        }),
        inner: GainTable::uniform(kin),
        feedforward: ff_params(),
        max_pressure_reference: bar(7.6),
    });
    let mut c = Controller::with_options(params.clone(), 1e-3, ControlOptions::limited()).unwrap();
    let o = c.sample(&inputs(deg(1.0), 0.0, bar(0.5)));
    let p_ref = bar(50.0) * deg(1.0) + bar(20.0) * 1e-3 * deg(1.0);
    assert!((o.pressure_reference - p_ref).abs() < 1e-6);
    assert!((o.command - kin * (p_ref - bar(0.5))).abs() < 1e-12);
    // The reference is limited to [0, P_S] and the integral does not wind up there.
    for _ in 0..100 {
        let o = c.sample(&inputs(deg(30.0), 0.0, bar(7.0)));
        assert_eq!(o.pressure_reference, bar(7.6));
    }
    assert!(c.integral() < 2e-3 * deg(1.0));
    // The thesis's cascade (default options): the outer PI's output is the pressure
    // reference, unlimited, and the feedforward enters at the valve.
    let mut c = Controller::new(params, 1e-3).unwrap();
    let mut last = 0.0;
    for _ in 0..100 {
        last = c
            .sample(&inputs(deg(30.0), 0.0, bar(7.0)))
            .pressure_reference;
    }
    assert!(last > bar(7.6), "{last}");
    assert!(c.integral() > 0.09 * deg(30.0));
}

/// Inner gain = 1 / pressure sensitivity, derived from a valve flow law with an
/// equivalent underlap: the numerical derivation reproduces `K_p = P_S / u0`.
#[test]
fn pressure_sensitivity_of_an_underlapped_valve_is_ps_over_u0() {
    let (cv, ps, u0) = (cv_from_lpm_per_v_sqrt_bar(1.34), bar(7.6), 0.3);
    let flow = |u: f64, p: f64| {
        let open_s = (u0 + u).max(0.0);
        let open_t = (u0 - u).max(0.0);
        cv * (open_s * (ps - p).max(0.0).sqrt() - open_t * p.max(0.0).sqrt())
    };
    let kp = pressure_sensitivity(flow, ps).unwrap();
    let exact = underlap_pressure_sensitivity(ps, u0);
    assert!((kp / exact - 1.0).abs() < 1e-4, "{kp} vs {exact}");
    // The G761's datasheet gain (30 % P_S per 1 % of 10 V) is the same as u0 = 1/3 V.
    let ds = datasheet_pressure_sensitivity(ps, 0.3, 1.0, 10.0);
    assert!((ds - underlap_pressure_sensitivity(ps, 1.0 / 3.0)).abs() < 1e-6);
    // An ideal critically centred valve has none: the derivation says so.
    let ideal = |u: f64, p: f64| {
        if u > 0.0 {
            cv * u * (ps - p).max(0.0).sqrt()
        } else {
            cv * u * p.max(0.0).sqrt()
        }
    };
    assert!(pressure_sensitivity(ideal, ps).is_err());
    let _ = lpm(1.0);
}

/// P-only on `K / (s+1)^3` (RK4, sampled at 1 kHz with ZOH): `K_u = 8`,
/// `P_u = 2 pi / sqrt 3 = 3.628 s` analytically (continuous loop).
#[test]
fn ultimate_gain_search_finds_the_analytic_ku_of_a_third_order_lag() {
    let dt = 1e-3;
    let simulate = |k: f64| -> hydromuscle_models::Result<Vec<f64>> {
        let mut x = [0.0f64; 3];
        let mut out = Vec::new();
        let f = |x: &[f64; 3], u: f64| [u - x[0], x[0] - x[1], x[1] - x[2]];
        for _ in 0..40_000 {
            let e = 0.01 - x[2];
            let u = k * e;
            out.push(e);
            let k1 = f(&x, u);
            let a = |s: &[f64; 3], h: f64, d: &[f64; 3]| {
                [s[0] + h * d[0], s[1] + h * d[1], s[2] + h * d[2]]
            };
            let k2 = f(&a(&x, dt / 2.0, &k1), u);
            let k3 = f(&a(&x, dt / 2.0, &k2), u);
            let k4 = f(&a(&x, dt, &k3), u);
            for i in 0..3 {
                x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        Ok(out)
    };
    let t = find_ultimate_gain(
        simulate,
        dt,
        UltimateGainSearch {
            lower: 2.0,
            upper: 20.0,
            rel_tol: 0.002,
            cycles: 6,
            max_expansions: 4,
        },
    )
    .unwrap();
    let u = t.ultimate;
    assert!((u.gain / 8.0 - 1.0).abs() < 0.01, "Ku {}", u.gain);
    let pu = 2.0 * std::f64::consts::PI / 3f64.sqrt();
    assert!((u.period / pu - 1.0).abs() < 0.01, "Pu {}", u.period);
}

#[test]
fn oscillation_analysis_measures_growth_and_period() {
    let dt = 1e-3;
    let s: Vec<f64> = (0..10_000)
        .map(|i| {
            let t = i as f64 * dt;
            (0.1 * t).exp() * (2.0 * std::f64::consts::PI * t / 0.8).sin() + 0.3
        })
        .collect();
    let o = analyse_oscillation(&s, dt, 5);
    assert!((o.period - 0.8).abs() < 2e-3, "{}", o.period);
    assert!(
        (o.growth - (0.1f64 * 0.8).exp()).abs() < 0.01,
        "{}",
        o.growth
    );
    let flat: Vec<f64> = (0..1000).map(|i| (-(i as f64) * 1e-2).exp()).collect();
    assert_eq!(analyse_oscillation(&flat, dt, 5).growth, 0.0);
}

#[test]
fn invalid_controller_parameters_name_the_entry() {
    let e = Controller::new(
        ControllerParams::Pi {
            gains: GainTable::uniform(PiGains {
                kp: f64::NAN,
                ki: 1.0,
            }),
        },
        1e-3,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("controller.gains[0].kp"), "{e}");
    let e = Controller::new(
        ControllerParams::Pi {
            gains: GainTable::per_level(vec![]),
        },
        1e-3,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("controller.gains"), "{e}");
    let e = Controller::new(
        ControllerParams::Pi {
            gains: GainTable::uniform(PiGains { kp: 1.0, ki: 1.0 }),
        },
        0.0,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("control_period"), "{e}");
}

proptest::proptest! {
    /// Whatever the (finite) measurements, every controller's command is finite and
    /// within the valve's +-10 V, and (with the limit option) the cascade's pressure
    /// reference within [0, P_S].
    #[test]
    fn commands_stay_within_the_valve_range(
        angle_ref in -1.0f64..1.0, rate in -5.0f64..5.0, angle in -1.0f64..1.0,
        p in 0.0f64..2e6, level in 0usize..3, steps in 1usize..50,
    ) {
        let ff = ff_params();
        let kin = inner_gain(datasheet_pressure_sensitivity(bar(7.6), 0.3, 1.0, 10.0));
        let all = [
            ControllerParams::Pi { gains: GainTable::uniform(PiGains { kp: 60.0, ki: 400.0 }) },
            ControllerParams::PiFeedforward {
                gains: GainTable::uniform(PiGains { kp: 60.0, ki: 400.0 }),
                feedforward: ff.clone(),
            },
            ControllerParams::PiPFeedforward(hydromuscle_models::control::CascadeParams {
                outer: GainTable::uniform(PiGains { kp: 2.7e8, ki: 2e9 }),
                inner: GainTable::uniform(kin),
                feedforward: ff,
                max_pressure_reference: bar(7.6),
            }),
        ];
        for (params, options) in all
            .iter()
            .flat_map(|p| [(p.clone(), ControlOptions::thesis()), (p.clone(), ControlOptions::limited())])
        {
            let limited = options.limit_pressure_reference;
            let mut c = Controller::with_options(params, 1e-3, options).unwrap();
            for _ in 0..steps {
                let o = c.sample(&ControlInputs {
                    reference: ReferenceSample { angle: angle_ref, rate },
                    angle,
                    pressure: p,
                    gain_index: level,
                    active_fibers: 2 * (level + 1),
                    pressure_saturated: false,
                });
                proptest::prop_assert!(o.command.is_finite());
                proptest::prop_assert!(o.command.abs() <= VALVE_COMMAND_LIMIT);
                proptest::prop_assert!(o.pressure_reference.is_finite());
                if limited {
                    proptest::prop_assert!((0.0..=bar(7.6)).contains(&o.pressure_reference));
                }
            }
        }
    }
}

/// Regression: with the pressure-saturation option, while an active unit sits at the
/// supply pressure its valve cannot raise the force further, so the integral stops
/// growing (anti-windup); it integrates again once the unit leaves saturation. (The
/// thesis's default integrates throughout.)
#[test]
fn integral_holds_while_the_pressure_is_saturated() {
    use hydromuscle_models::control::{GainTable, PiGains};
    let gains = GainTable::uniform(PiGains { kp: 10.0, ki: 20.0 });
    let mut plain = Controller::new(
        ControllerParams::Pi {
            gains: gains.clone(),
        },
        1e-3,
    )
    .unwrap();
    let mut sat = inputs(deg(3.0), 0.0, bar(8.0));
    sat.pressure_saturated = true;
    plain.sample(&sat);
    assert!(plain.integral() > 0.0);
    let mut c = Controller::with_options(
        ControllerParams::Pi { gains },
        1e-3,
        ControlOptions {
            hold_at_pressure_saturation: true,
            ..ControlOptions::thesis()
        },
    )
    .unwrap();
    let mut inp = inputs(deg(3.0), 0.0, bar(8.0));
    inp.pressure_saturated = true;
    for _ in 0..100 {
        c.sample(&inp);
    }
    assert_eq!(c.integral(), 0.0);
    // a negative error (less force) still integrates while saturated
    let mut down = inp;
    down.reference.angle = -deg(3.0);
    c.sample(&down);
    assert!(c.integral() < 0.0);
    inp.pressure_saturated = false;
    let i0 = c.integral();
    c.sample(&inp);
    assert!(c.integral() > i0);
}
