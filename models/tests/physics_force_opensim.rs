//! An independent implementation as a check of the force law: OpenSim's
//! `McKibbenActuator` (opensim-core, `OpenSim/Actuators/McKibbenActuator.cpp`) computes
//! the ideal zero-wall-thickness McKibben tension from the braid's thread length `B`
//! and number of turns `N` at actuator length `L`,
//! `F = P / (4 pi N^2) (3 L^2 - B^2)`,
//! and its test (`OpenSim/Actuators/Test/testActuators.cpp`, `testMcKibbenActuator`)
//! drives one at `P` = 5e6 Pa, `N` = 1.5, `B` = 0.2771 m along `L(t) = 0.02 t +
//! 0.13205` m for t = 1..10 s, asserting the formula to 10 N. The same braid is our
//! geometry with `l0 = B cos alpha0` and `r0 = B sin alpha0 / (2 pi N)` for any `alpha0`;
//! with its correction factors at 1 (`kappa_F = kappa_eps = 1`, Eq 1.14) our law
//! `pi r0^2 P [a (1 - eps)^2 - b]` must give OpenSim's force wherever that force pulls.
//! Where OpenSim's formula goes negative (`L < B / sqrt 3`, beyond the free strain) our
//! muscle gives 0: a McKibben muscle cannot push.

use hydromuscle_models::physics::force::ForceLaw;
use hydromuscle_models::physics::geometry::MuscleGeometry;

/// OpenSim's test values.
const PRESSURE: f64 = 5.0 * 10e5;
const TURNS: f64 = 1.5;
const THREAD: f64 = 277.1 * 10e-4;

fn opensim_force(length: f64) -> f64 {
    PRESSURE / (4.0 * TURNS * TURNS * std::f64::consts::PI)
        * (3.0 * length * length - THREAD * THREAD)
}

fn opensim_lengths() -> Vec<f64> {
    (1..=10)
        .map(|i| 20.0 * 10e-4 * f64::from(i) + 0.5 * 264.1 * 10e-4)
        .collect()
}

#[test]
fn ideal_law_reproduces_opensims_mckibben_actuator_test() {
    let law = ForceLaw::ideal();
    for alpha0_deg in [15.0f64, 25.0, 29.7, 40.0] {
        let alpha0 = alpha0_deg.to_radians();
        let r0 = THREAD * alpha0.sin() / (2.0 * std::f64::consts::PI * TURNS);
        let l0 = THREAD * alpha0.cos();
        let g = MuscleGeometry::new(r0, l0, alpha0).unwrap();
        let mut pulled = 0;
        for l in opensim_lengths() {
            let theirs = opensim_force(l);
            let ours = law.tension(&g, PRESSURE, g.strain(l));
            if theirs > 0.0 {
                // OpenSim's own tolerance is 10 N; the two closed forms agree to rounding
                assert!(
                    (ours - theirs).abs() <= 1e-9 * theirs.abs().max(1.0),
                    "alpha0 {alpha0_deg} deg, L {l} m: ours {ours} N, OpenSim {theirs} N"
                );
                pulled += 1;
            } else {
                assert_eq!(ours, 0.0, "a muscle cannot push (L {l} m)");
            }
        }
        assert!(
            pulled >= 9,
            "the test's lengths pull at {pulled} of 10 points"
        );
    }
}
