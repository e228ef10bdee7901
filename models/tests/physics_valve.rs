//! Servovalve flow law (Eq 3.4): continuity and smoothness in the pressure drop,
//! monotonicity, and the thesis's numbers.

use hydromuscle_models::physics::valve::ValveParams;
use hydromuscle_models::units::bar;
use proptest::prelude::*;

proptest! {
    #[test]
    fn flow_is_continuous_and_lipschitz_in_the_pressure_drop(
        x in -10.0f64..10.0,
        ps in bar(1.0)..bar(20.0),
        p in -bar(1.0)..bar(25.0),
        dp in -100.0f64..100.0,
    ) {
        let v = ValveParams::moog_g761();
        let q0 = v.flow(x, p, ps, 0.0);
        let q1 = v.flow(x, p + dp, ps, 0.0);
        // finite slope everywhere, at most the laminar slope at dP = 0
        let lmax = v.cv * x.abs() / v.transition_pressure.sqrt() + 2.0 * v.leakage;
        prop_assert!((q1 - q0).abs() <= lmax * dp.abs() * (1.0 + 1e-12) + 1e-30);
        // the flow never increases with the unit pressure
        if dp > 0.0 {
            prop_assert!(q1 <= q0 + 1e-30);
        }
        // the slope is continuous: the analytic slope matches a finite difference
        let (_, s) = v.flow_and_slope(x, p, ps, 0.0);
        let h = 1e-3;
        let fd = (v.flow(x, p + h, ps, 0.0) - v.flow(x, p - h, ps, 0.0)) / (2.0 * h);
        prop_assert!((s - fd).abs() <= 1e-5 * s.abs().max(1e-18) + 1e-18, "{s} vs {fd}");
    }

    #[test]
    fn flow_is_continuous_across_zero_pressure_drop(
        x in 0.1f64..10.0,
        ps in bar(1.0)..bar(20.0),
        eps in 1e-9f64..1e-3,
    ) {
        let v = ValveParams::moog_g761();
        let (p_lo, p_hi) = (ps - eps, ps + eps);
        let below = v.flow(x, p_lo, ps, 0.0);
        let above = v.flow(x, p_hi, ps, 0.0);
        prop_assert!(below > 0.0 && above < 0.0);
        let slope = v.cv * x / v.transition_pressure.sqrt();
        // (the pressures as represented, not eps: ps +- eps rounds)
        prop_assert!((below - above) <= (p_hi - p_lo) * slope * (1.0 + 1e-9));
    }
}

#[test]
fn spool_command_saturates_and_vent_empties_the_unit() {
    use hydromuscle_models::physics::valve::VENT_COMMAND;
    let v = ValveParams::moog_g761();
    let x = v.spool_step(0.0, VENT_COMMAND, 1.0);
    assert!((x + 5.0).abs() < 1e-12);
    assert!(v.flow(x, bar(5.0), bar(8.27), 0.0) < 0.0);
    assert_eq!(v.spool_step(3.0, 50.0, 1e3), 10.0);
}
