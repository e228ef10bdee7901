//! Regression tests for the step and clock bounds.
//!
//! Symptom: `fmi2DoStep(c, 0, 9.99e-6)` (or `h = 1e-9`) failed inside the model ("h out
//! of range ... needs Reset") and every later call was refused; nothing bounded a step
//! from above (`h = 1e6` would have run for most of an hour, `1e300` overflowed the
//! nanosecond clock); a start time of 1e10 s was accepted and every step then failed
//! with a misleading clock message; at 1e9 s the relative tolerance of the communication
//! point was a whole second.
//! Cause: the glue checked only `h > 0`; the model's 10 us minimum was checked inside
//! the model, whose failure puts the instance in the error state; the clock's range and
//! the tolerance `1e-9 (1 + |t|)` were implicit.
//! Fix: `FmuModel::MIN_STEP` / `MAX_STEP` (the bundle: 10 us and 100 s) and the glue's
//! supported time range `|t| <= instance::MAX_TIME` (1e6 s) are checked before the model
//! is touched, with errors naming the bound; the communication point must match the
//! instance time within one 1 ns clock tick.

mod common;

use common::*;
use hydromuscle_fmu::bundle::HydraulicMuscleBundle;
use hydromuscle_fmu::fmi2::fmi2SetupExperiment;
use hydromuscle_fmu::instance::{MAX_TIME, TIME_TOLERANCE};
use hydromuscle_fmu::model::FmuModel;
use hydromuscle_fmu::types::*;

const H: f64 = 1e-3;

#[test]
fn a_step_just_below_the_minimum_is_refused_up_front_and_the_instance_stays_usable() {
    assert_eq!(HydraulicMuscleBundle::MIN_STEP, 1e-5);
    let mut f = Fmu3::new("min3");
    f.init();
    for h in [9.99e-6, 1e-9, 1e-12] {
        assert_eq!(f.step(0.0, h), FMI3_ERROR, "h = {h}");
        let e = f.last_error();
        assert!(
            e.contains(&format!(
                "communicationStepSize = {h} s is below the model's minimum step 0.00001 s"
            )),
            "{e}"
        );
    }
    assert_eq!(f.step(0.0, 1e-5), FMI3_OK, "{}", f.last_error());
    assert_eq!(f.step(1e-5, H), FMI3_OK, "{}", f.last_error());

    let mut g = Fmu2::new("min2");
    g.init_at(0.0);
    assert_eq!(g.step(0.0, 9.99e-6), FMI2_ERROR);
    assert!(
        g.last_error().contains("below the model's minimum step"),
        "{}",
        g.last_error()
    );
    assert_eq!(g.step(0.0, 1e-9), FMI2_ERROR);
    for k in 0..10 {
        assert_eq!(g.step(k as f64 * H, H), FMI2_OK, "{}", g.last_error());
    }
}

/// A step that is above the minimum but rounds below it on the 1 ns clock (a
/// communication point inside the tolerance, just before the instance time) is refused
/// too, rather than failing inside the model.
#[test]
fn a_step_that_rounds_below_the_minimum_on_the_clock_is_refused() {
    let mut f = Fmu3::new("round");
    f.init();
    assert_eq!(f.step(0.0, H), FMI3_OK);
    assert_eq!(f.step(H - 0.6e-9, 1e-5), FMI3_ERROR);
    assert!(
        f.last_error().contains("rounds to 9999 ns"),
        "{}",
        f.last_error()
    );
    assert_eq!(f.step(H, 1e-5), FMI3_OK, "{}", f.last_error());
}

#[test]
fn a_step_above_the_maximum_is_refused_by_name_and_the_maximum_is_accepted() {
    assert_eq!(HydraulicMuscleBundle::MAX_STEP, 100.0);
    let mut f = Fmu3::new("max");
    f.init();
    for h in [100.000001, 1e6, 1e300] {
        assert_eq!(f.step(0.0, h), FMI3_ERROR, "h = {h}");
        assert!(
            f.last_error()
                .contains("is above the model's maximum step 100 s"),
            "{}",
            f.last_error()
        );
    }
    assert_eq!(f.step(0.0, 100.0), FMI3_OK, "{}", f.last_error());
    assert!(f.real(vr("arm.angle")).is_finite());
    assert_eq!(f.step(100.0, H), FMI3_OK, "{}", f.last_error());
}

#[test]
fn times_outside_the_supported_range_are_refused_by_name() {
    assert_eq!(MAX_TIME, 1e6);
    for start in [1e10, -1e10, 1.0000001e6, f64::NAN] {
        let mut f = Fmu3::new("start");
        assert_eq!(f.enter_init_at(start), FMI3_ERROR, "start {start}");
        assert!(
            f.last_error()
                .contains("outside the supported range |t| <= 1e6 s"),
            "{}",
            f.last_error()
        );
        // Still instantiated: a start in range is taken.
        assert_eq!(f.enter_init_at(0.0), FMI3_OK);
    }
    let g = Fmu2::new("stop");
    assert_eq!(
        unsafe { fmi2SetupExperiment(g.c, 0, 0.0, 0.0, 1, 2e6) },
        FMI2_ERROR
    );
    assert!(
        g.last_error().contains("stopTime = 2000000 s"),
        "{}",
        g.last_error()
    );
    // Near the end of the range: steps run, the one crossing it is refused.
    let t0 = MAX_TIME - 2.5e-3;
    let mut f = Fmu3::new("end");
    assert_eq!(f.enter_init_at(t0), FMI3_OK);
    assert_eq!(f.exit_init(), FMI3_OK, "{}", f.last_error());
    assert_eq!(f.step(t0, H), FMI3_OK, "{}", f.last_error());
    assert_eq!(f.step(t0 + H, 2.0 * H), FMI3_ERROR);
    assert!(
        f.last_error().contains("the step would end at t = ")
            && f.last_error().contains("|t| <= 1e6 s"),
        "{}",
        f.last_error()
    );
    assert_eq!(f.step(t0 + H, H), FMI3_OK, "{}", f.last_error());
}

/// At large times the communication point must still match within one clock tick (the
/// old relative tolerance accepted 0.9 ms of mismatch at 9e5 s).
#[test]
fn the_communication_point_tolerance_is_one_clock_tick_at_any_time() {
    assert_eq!(TIME_TOLERANCE, 1e-9);
    let t0 = 9e5;
    let mut f = Fmu3::new("tol");
    assert_eq!(f.enter_init_at(t0), FMI3_OK);
    assert_eq!(f.exit_init(), FMI3_OK);
    assert_eq!(f.step(t0 + 1e-4, H), FMI3_ERROR);
    assert!(
        f.last_error()
            .contains("does not match the instance time 900000 (tolerance 0.000000001 s)"),
        "{}",
        f.last_error()
    );
    // The grid as importers compute it: constant h, t_k = t0 + k h, integer ns.
    let mut t = t0;
    for k in 0..100 {
        let next = t0 + (k + 1) as f64 * H;
        assert_eq!(f.step(t, next - t), FMI3_OK, "k = {k}: {}", f.last_error());
        t = next;
    }
    assert!((f.real(vr("time")) - (t0 + 0.1)).abs() < 1e-9);
}
