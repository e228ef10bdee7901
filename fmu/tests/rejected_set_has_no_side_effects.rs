//! Regression test: a rejected set has no side effects.
//!
//! Symptom: `fmi2SetReal(c, {57, 999999}, {99.0, 1.0})` returned Error yet applied 99.0
//! to value reference 57.
//! Cause: the values of a multi-value setter were checked and applied one by one; the
//! first bad one stopped the call after the earlier ones had taken effect.
//! Fix: `Instance::set_values` checks every value of the call first (reference,
//! causality, variability in this state, type, finiteness, declared range), then applies
//! them; if the model refuses one, those already applied are put back.

mod common;

use common::*;
use hydromuscle_fmu::fmi2::*;
use hydromuscle_fmu::fmi3::*;
use hydromuscle_fmu::types::*;

const UNKNOWN: u32 = 999_999;

/// Every way a value of a call can be refused, after a good value of the same type.
#[test]
fn a_rejected_multi_value_set_changes_nothing_in_fmi3_for_every_type() {
    let mut f = Fmu3::new("atomic3");
    assert_eq!(f.enter_init_at(0.0), FMI3_OK);
    let (load, r0) = (vr("arm.load_mass"), vr("bundle.r0"));
    let (before_load, before_r0) = (f.real(load), f.real(r0));
    let out = vr("arm.angle");
    for (vrs, xs) in [
        (vec![load, UNKNOWN], vec![7.0, 1.0]),
        (vec![load, r0], vec![7.0, -1.0]),     // below its minimum
        (vec![load, r0], vec![7.0, f64::NAN]), // not finite
        (vec![load, out], vec![7.0, 0.1]),     // an output
        (vec![load, vr("bundle.units")], vec![7.0, 2.0]), // an integer
    ] {
        assert_eq!(f.set_reals(&vrs, &xs), FMI3_ERROR, "{vrs:?}");
        assert_eq!(f.real(load), before_load, "{vrs:?}: {}", f.last_error());
        assert_eq!(f.real(r0), before_r0);
    }
    let (units, fpu) = (vr("bundle.units"), vr("bundle.fibers_per_unit"));
    let ints = [units, UNKNOWN];
    assert_eq!(
        unsafe { fmi3SetInt32(f.c, ints.as_ptr(), 2, [5, 1].as_ptr(), 2) },
        FMI3_ERROR
    );
    let range = [units, fpu];
    assert_eq!(
        unsafe { fmi3SetInt32(f.c, range.as_ptr(), 2, [5, 99].as_ptr(), 2) },
        FMI3_ERROR
    );
    let chords = vr("plant.external_chords");
    let bools = [chords, UNKNOWN];
    assert_eq!(
        unsafe { fmi3SetBoolean(f.c, bools.as_ptr(), 2, [true, true].as_ptr(), 2) },
        FMI3_ERROR
    );
    assert_eq!(f.int(units), 3, "bundle.units unchanged");
    assert_eq!(f.int(fpu), 2);
    assert!(!f.boolean(chords), "plant.external_chords unchanged");
    assert_eq!(f.exit_init(), FMI3_OK, "{}", f.last_error());
    // While stepping: a tunable and a fixed parameter in one call.
    let amp = vr("reference.sine.amplitude");
    let a0 = f.real(amp);
    assert_eq!(f.set_reals(&[amp, load], &[0.0, 7.0]), FMI3_ERROR);
    assert!(
        f.last_error().contains("arm.load_mass"),
        "{}",
        f.last_error()
    );
    assert_eq!(f.real(amp), a0, "the tunable part was not applied either");
    assert_eq!(f.step(0.0, 1e-3), FMI3_OK);
    // A good multi-value set applies every value.
    assert_eq!(
        f.set_reals(&[amp, vr("reference.sine.offset")], &[0.1, 0.2]),
        FMI3_OK
    );
    assert_eq!(
        (f.real(amp), f.real(vr("reference.sine.offset"))),
        (0.1, 0.2)
    );
}

#[test]
fn a_rejected_multi_value_set_changes_nothing_in_fmi2_for_every_type() {
    let f = Fmu2::new("atomic2");
    let load = vr("arm.load_mass");
    let get = |vr: u32| {
        let mut x = 0.0;
        assert_eq!(unsafe { fmi2GetReal(f.c, &vr, 1, &mut x) }, FMI2_OK);
        x
    };
    unsafe {
        assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), FMI2_OK);
        assert_eq!(fmi2EnterInitializationMode(f.c), FMI2_OK);
    }
    let before = get(load);
    let vrs = [load, UNKNOWN];
    assert_eq!(
        unsafe { fmi2SetReal(f.c, vrs.as_ptr(), 2, [99.0, 1.0].as_ptr()) },
        FMI2_ERROR
    );
    assert!(
        f.last_error().contains("unknown value reference 999999"),
        "{}",
        f.last_error()
    );
    assert_eq!(get(load), before, "99 kg was not applied");
    let units = vr("bundle.units");
    let ints = [units, UNKNOWN];
    assert_eq!(
        unsafe { fmi2SetInteger(f.c, ints.as_ptr(), 2, [5, 1].as_ptr()) },
        FMI2_ERROR
    );
    let chords = vr("plant.external_chords");
    let bools = [chords, UNKNOWN];
    assert_eq!(
        unsafe { fmi2SetBoolean(f.c, bools.as_ptr(), 2, [1, 1].as_ptr()) },
        FMI2_ERROR
    );
    let (mut n, mut b) = (0, 0);
    unsafe {
        assert_eq!(fmi2GetInteger(f.c, &units, 1, &mut n), FMI2_OK);
        assert_eq!(fmi2GetBoolean(f.c, &chords, 1, &mut b), FMI2_OK);
    }
    assert_eq!(
        (n, b),
        (3, 0),
        "bundle.units and plant.external_chords unchanged"
    );
    assert_eq!(unsafe { fmi2ExitInitializationMode(f.c) }, FMI2_OK);
}
