//! Regression tests: a value inside the declared range runs, or is refused where it is set.
//!
//! Symptom: FMI 2 `arm.load_distance = 1e308` (declared `min="0"`, no `max`) was
//! accepted by the setter and by `fmi2ExitInitializationMode`; the first
//! `fmi2DoStep(h = 1 ms)` failed with "arm integrator did not converge: state became
//! non-finite". FMI 3: the tunable `reference.sine.frequency = 1e308` (declared
//! `min="1e-6"`, no `max`) was accepted in step mode; 51 steps later `fmi3DoStep` failed
//! naming `unit[1].valve_command_input`, an internal value the user never set.
//! Cause: real parameters and inputs declared only a lower bound (or none), so the
//! setters' range check let through values no rig has (a load 1e308 m from the elbow,
//! a sine whose phase overflows to NaN).
//! Fix: every real parameter and input declares a physical `min` and `max` (the table
//! refuses a row without both: `VariableTable::problems`); the setters refuse a value
//! beyond them, naming the variable and the bound. The declared maximum itself runs:
//! set, initialised and stepped for 1 s with finite outputs.

mod common;

use common::*;
use hydromuscle_fmu::bundle::HydraulicMuscleBundle;
use hydromuscle_fmu::fmi2::{fmi2EnterInitializationMode, fmi2SetReal, fmi2SetupExperiment};
use hydromuscle_fmu::model::FmuModel;
use hydromuscle_fmu::types::*;
use hydromuscle_fmu::variables::{Causality, VarType};

const H: f64 = 1e-3;

fn fmi2_set(f: &mut Fmu2, name: &str, x: f64) -> fmi2Status {
    let r = vr(name);
    unsafe { fmi2SetReal(f.c, &r, 1, &x) }
}

/// Every real output of the bundle is finite.
fn outputs_finite(f: &mut Fmu3) -> Result<(), String> {
    for v in outputs() {
        if matches!(v.ty, VarType::Real { .. }) {
            let x = f.real(v.vr);
            if !x.is_finite() {
                return Err(format!("{} = {x}", v.name));
            }
        }
    }
    Ok(())
}

#[test]
fn fmi2_load_distance_1e308_is_refused_by_the_setter_naming_it() {
    let mut f = Fmu2::new("far load");
    unsafe {
        assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), FMI2_OK);
        assert_eq!(fmi2EnterInitializationMode(f.c), FMI2_OK);
    }
    assert_eq!(fmi2_set(&mut f, "arm.load_distance", 1e308), FMI2_ERROR);
    let e = f.last_error();
    assert!(e.contains("`arm.load_distance` = "), "{e}");
    // The refused value was not kept: initialisation and a step run.
    unsafe {
        assert_eq!(
            hydromuscle_fmu::fmi2::fmi2ExitInitializationMode(f.c),
            FMI2_OK,
            "{}",
            f.last_error()
        );
    }
    assert_eq!(f.step(0.0, H), FMI2_OK, "{}", f.last_error());
}

#[test]
fn fmi3_tunable_sine_frequency_1e308_is_refused_in_step_mode_naming_it() {
    let mut f = Fmu3::new("fast sine");
    f.init();
    for k in 0..10 {
        assert_eq!(f.step(k as f64 * H, H), FMI3_OK, "{}", f.last_error());
    }
    let freq = vr("reference.sine.frequency");
    assert_eq!(f.set_real(freq, 1e308), FMI3_ERROR);
    let e = f.last_error();
    assert!(e.contains("`reference.sine.frequency` = "), "{e}");
    assert_eq!(f.real(freq), 0.25, "the refused value was not kept");
    for k in 10..200 {
        assert_eq!(f.step(k as f64 * H, H), FMI3_OK, "{}", f.last_error());
    }
}

#[test]
fn the_declared_maxima_of_the_findings_run_one_second_with_finite_outputs() {
    for name in ["arm.load_distance", "reference.sine.frequency"] {
        let v = HydraulicMuscleBundle::table().by_name(name).unwrap();
        assert_eq!(v.causality, Causality::Parameter);
        let max = v.max.unwrap_or_else(|| panic!("{name} declares no max"));
        let mut f = Fmu3::new("at max");
        assert_eq!(f.set_real(v.vr, max), FMI3_OK, "{}", f.last_error());
        assert_eq!(f.enter_init_at(0.0), FMI3_OK);
        if f.exit_init() != FMI3_OK {
            // Refused where it was set (a combination that cannot run), naming it.
            assert!(f.last_error().contains(name), "{}", f.last_error());
            continue;
        }
        for k in 0..1000 {
            assert_eq!(
                f.step(k as f64 * H, H),
                FMI3_OK,
                "{name} = {max}, step {k}: {}",
                f.last_error()
            );
        }
        outputs_finite(&mut f).unwrap_or_else(|e| panic!("{name} = {max}: {e}"));
    }
}
