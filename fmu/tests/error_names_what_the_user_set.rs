//! Regression tests: error texts name what the user set.
//!
//! Symptom: `fmuGUID Some("{nope}") does not match ...` (Rust debug formatting); an
//! error about `fiber[1].chord_input` when the user had set `bundle.l0` or
//! `bundle.alpha0` with the built-in arm (whose chords are not inputs).
//! Cause: the token check formatted an `Option` with `{:?}`; the models' errors name
//! their own paths (`chords[0]`, `bundle.geometry.l0`), and the FMU renamed chords to
//! the external plant's inputs whatever the plant; with the built-in arm nothing checked
//! that the arm's stroke fits the fibers, and the arm resting on its (slightly
//! compliant) stop stretched a tight braid past its range.
//! Fix: tokens quoted as text; `bundle/names.rs` renames every models path to the FMI
//! variable the user set (chords only to `fiber[k].chord_input` with external chords);
//! `SystemParams::validate` checks the stroke between the stops against the braid's
//! range, naming `bundle.l0` and the arm parameters; the built-in arm's chords are kept
//! inside the braid's range.

mod common;

use std::ffi::CString;

use common::*;
use hydromuscle_fmu::fmi2::fmi2Instantiate;
use hydromuscle_fmu::types::*;

#[test]
fn a_wrong_token_is_quoted_as_text() {
    let log: Log2 = Default::default();
    let cb = fmi2_callbacks(&log);
    let (name, guid) = (
        CString::new("tok").unwrap(),
        CString::new("{nope}").unwrap(),
    );
    let c = unsafe {
        fmi2Instantiate(
            name.as_ptr(),
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            std::ptr::null(),
            &cb,
            0,
            0,
        )
    };
    assert!(c.is_null());
    let c = unsafe {
        fmi2Instantiate(
            name.as_ptr(),
            FMI2_CO_SIMULATION,
            std::ptr::null(),
            std::ptr::null(),
            &cb,
            0,
            0,
        )
    };
    assert!(c.is_null());
    let log = log.lock().unwrap();
    let m: Vec<&str> = log.iter().map(|(_, _, _, m)| m.as_str()).collect();
    assert!(
        m[0].starts_with("fmi2Instantiate: fmuGUID \"{nope}\" does not match this binary's {"),
        "{}",
        m[0]
    );
    assert!(!m[0].contains("Some("), "{}", m[0]);
    assert_eq!(m[1], "fmi2Instantiate: `fmuGUID` is a null pointer");
}

#[test]
fn a_stroke_that_does_not_fit_the_fibers_names_bundle_l0_and_the_arm() {
    let mut f = Fmu3::new("stroke");
    assert_eq!(f.set_real(vr("bundle.l0"), 0.03), FMI3_OK);
    assert_eq!(f.enter_init_at(0.0), FMI3_OK);
    assert_eq!(f.exit_init(), FMI3_ERROR);
    let e = f.last_error();
    assert!(
        e.contains("invalid parameters: `bundle.l0` = 0.03 is out of range: with the built-in arm")
            && e.contains("upper stop (30.0 deg)")
            && e.contains("arm.lever_arm")
            && e.contains("arm.theta0"),
        "{e}"
    );
    assert!(!e.contains("chord_input"), "{e}");
    // The external plant has no stroke to fit.
    assert_eq!(f.set_int(vr("plant.mode"), 0), FMI3_OK);
    assert_eq!(f.exit_init(), FMI3_OK, "{}", f.last_error());
}

/// A braid almost fully stretched at rest (`alpha0` near 0) with the built-in arm on its
/// lower stop: the stop yields a fraction of a milliradian under the load, which pulled
/// the chords past the braid's length and failed the first step naming
/// `fiber[1].chord_input`.
#[test]
fn built_in_arm_on_its_stop_does_not_overstretch_a_tight_braid() {
    let mut f = Fmu3::new("tight");
    assert_eq!(f.set_real(vr("bundle.alpha0"), 0.001), FMI3_OK);
    f.init();
    for k in 0..1000 {
        assert_eq!(f.step(k as f64 * 1e-3, 1e-3), FMI3_OK, "{}", f.last_error());
    }
    let l0 = f.real(vr("bundle.l0"));
    assert!(f.real(vr("fiber[1].chord")) <= l0 * (1.0 + 1e-6));
}

/// With external chords, a chord the braid cannot reach names the input; with chords
/// derived from the angle, the angle and the geometry that made it.
#[test]
fn a_chord_out_of_range_names_the_input_or_the_geometry() {
    let mut f = Fmu3::new("ext");
    assert_eq!(f.set_int(vr("plant.mode"), 0), FMI3_OK);
    let p = vr("plant.external_chords");
    assert_eq!(
        unsafe { hydromuscle_fmu::fmi3::fmi3SetBoolean(f.c, &p, 1, &true, 1) },
        FMI3_OK
    );
    f.init();
    assert_eq!(f.set_real(vr("fiber[2].chord_input"), 1.0), FMI3_OK);
    assert_eq!(f.step(0.0, 1e-3), FMI3_ERROR);
    assert!(
        f.last_error()
            .contains("`fiber[2].chord_input` = 1 is out of range"),
        "{}",
        f.last_error()
    );

    let mut g = Fmu3::new("derived");
    assert_eq!(g.set_int(vr("plant.mode"), 0), FMI3_OK);
    assert_eq!(g.set_real(vr("bundle.alpha0"), 0.01), FMI3_OK);
    g.init();
    // An angle below the full-length angle stretches the derived chords of a tight
    // braid past its range.
    assert_eq!(g.set_real(vr("angle"), -1.5), FMI3_OK);
    assert_eq!(g.step(0.0, 1e-3), FMI3_ERROR);
    let e = g.last_error();
    assert!(
        e.contains("fiber[1].chord (from the arm angle by Eq 3.2 with bundle.l0, arm.lever_arm, arm.theta0)"),
        "{e}"
    );
}
