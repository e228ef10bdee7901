//! `hydromuscle-testbed hold`: the equilibrium bundle tension at each thesis load and angle
//! (bisection on the arm's drift under constant tensions), against m g L / R.

use crate::error::Result;
use crate::rig::{Rig, RigOptions};
use crate::scenario::constant_tension;
use crate::testbed::Testbed;

/// How far the frictionless thesis rig with `load` kg at `theta` rad drifts in 200 steps
/// under a bundle tension `tension` N shared by all its motor units (the bundle layout of
/// its sidecar), rad.
fn drift(load: f64, theta: f64, tension: f64) -> Result<f64> {
    let rig = Rig::thesis(RigOptions {
        load_mass: Some(load),
        initial_angle: Some(theta),
        ..RigOptions::frictionless()
    })?;
    let bundle = &rig.sidecar().bundle;
    let units = rig.fiber_count().div_ceil(bundle.fibers_per_unit.max(1));
    let driver = constant_tension(&rig, tension, units)?;
    let mut tb = Testbed::new(rig, driver)?;
    tb.run(200)?;
    Ok(tb.rig().arm_angle() - theta)
}

/// Prints, for each thesis load and angle, the equilibrium tension found by bisection
/// against m g L / R, and the largest error.
pub fn hold() -> Result<()> {
    println!("load kg  angle deg   m g L / R N   equilibrium N   error %");
    let mut worst: f64 = 0.0;
    for load in [2.27, 4.54, 6.80, 9.07] {
        for deg in [-25.0, -10.0, 5.0] {
            let theta = f64::to_radians(deg);
            let f0 = load * 9.81 * 0.46 / 0.0356;
            let (mut lo, mut hi) = (0.95 * f0, 1.05 * f0);
            for _ in 0..30 {
                let mid = 0.5 * (lo + hi);
                if drift(load, theta, mid)? > 0.0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            let eq = 0.5 * (lo + hi);
            let err = (eq / f0 - 1.0) * 100.0;
            worst = worst.max(err.abs());
            println!("{load:7.2}  {deg:9.1}   {f0:11.2}   {eq:13.3}   {err:+8.4}");
        }
    }
    println!("largest error: {worst:.4} % (must be < 1 %)");
    Ok(())
}
