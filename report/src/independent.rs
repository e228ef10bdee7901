//! An independent implementation as a check of the force law: OpenSim's
//! `McKibbenActuator` (opensim-core, `OpenSim/Actuators/McKibbenActuator.cpp`) computes
//! the ideal zero-wall-thickness McKibben tension `F = P / (4 pi N^2) (3 L^2 - B^2)` from
//! the braid's thread length `B`, its number of turns `N` and the actuator length `L`;
//! its test (`testActuators.cpp`, `testMcKibbenActuator`) runs `P` = 5e6 Pa, `N` = 1.5,
//! `B` = 0.2771 m over `L = 0.02 t + 0.13205` m, t = 1..10 s, to 10 N. Our force law
//! with its correction factors at 1 (Eq 1.14) on the same braid (`l0 = B cos alpha0`,
//! `r0 = B sin alpha0 / (2 pi N)`) is compared with it at those points (the unit test
//! `models/tests/physics_force_opensim.rs` does the same for several `alpha0`).

use crate::band::{Row, Stated};
use crate::error::Result;
use crate::ledger::Kind;
use hydromuscle_models::physics::force::ForceLaw;
use hydromuscle_models::physics::geometry::MuscleGeometry;

/// OpenSim's test: pressure, Pa.
pub const PRESSURE: f64 = 5.0e6;
/// OpenSim's test: number of turns of the braid's thread.
pub const TURNS: f64 = 1.5;
/// OpenSim's test: thread length, m.
pub const THREAD: f64 = 0.2771;
/// OpenSim's test's tolerance, N.
pub const TOLERANCE: f64 = 10.0;

/// OpenSim's force at actuator length `length` (m), N.
pub fn opensim_force(length: f64) -> f64 {
    PRESSURE / (4.0 * TURNS * TURNS * std::f64::consts::PI)
        * (3.0 * length * length - THREAD * THREAD)
}

/// The largest |ours - OpenSim's| over OpenSim's test points where its force pulls, N,
/// on the braid with initial angle `alpha0` (rad).
pub fn largest_difference(alpha0: f64) -> Result<f64> {
    let r0 = THREAD * alpha0.sin() / (2.0 * std::f64::consts::PI * TURNS);
    let g = MuscleGeometry::new(r0, THREAD * alpha0.cos(), alpha0)?;
    let law = ForceLaw::ideal();
    Ok((1..=10)
        .map(|i| 0.02 * f64::from(i) + 0.13205)
        .filter(|&l| opensim_force(l) > 0.0)
        .map(|l| (law.tension(&g, PRESSURE, g.strain(l)) - opensim_force(l)).abs())
        .fold(0.0, f64::max))
}

/// The check row: our ideal law against OpenSim's at its test's points (the chapter 1
/// fibers' 29.7 deg braid angle; any angle gives the same force).
pub fn opensim_row() -> Result<Row> {
    Ok(Row::new(
        "ch1.force_law.opensim_mckibben",
        "ideal force law (kappa = 1) vs OpenSim McKibbenActuator, largest difference over \
         its test's points",
        "Eq 1.14; opensim-core testActuators.cpp",
        Stated::Below(TOLERANCE),
        "N",
    )
    .value(largest_difference(29.7f64.to_radians())?)
    .digits(6)
    .kind(Kind::Check))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn our_ideal_law_is_opensims_within_rounding() {
        for a in [15.0f64, 29.7, 40.0] {
            assert!(largest_difference(a.to_radians()).unwrap() < 1e-6, "{a}");
        }
        let r = opensim_row().unwrap();
        assert!(r.inside() && r.kind.name() == "check");
    }
}
