//! Bundle dynamics: statics, slack fibers and the upshift lag, step-size convergence,
//! stability, volume conservation and input errors.

use hydromuscle_models::bundle::{Bundle, BundleInputs, BundleParams};
use hydromuscle_models::supply::SupplyParams;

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
