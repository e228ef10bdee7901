//! Regression test: a corrupted FMU state is refused.
//!
//! Symptom: a corrupted but well-formed serialized FMU state (a shortened upshift list, a
//! NaN chord, an infinite sine amplitude) was accepted by `DeserializeFMUstate` and
//! `SetFMUstate`; the next `DoStep` panicked (contained, but a Rust backtrace reached
//! the host's stderr).
//! Cause: deserialization checked only the bytes' format and the token.
//! Fix: `Instance::check_restored` refuses a state unless every number in it is finite,
//! its time lies in the supported range with a consistent clock, the model's own checks
//! pass (`FmuModel::validate_state`: for the bundle the checks of initialisation on its
//! parameters, a system built from them with one state per unit and fiber, the next
//! controller sample due) and every parameter and input lies in its declared range.
//! The panic half (nothing on stderr) is `first_order_lag.rs`'s
//! `a_contained_panic_reaches_the_fmu_logger_and_not_stderr`.
//!
//! The corruptions edit the MessagePack of a real state (`rmpv`), so the bytes stay
//! well-formed.

mod common;
mod state_edit;

use common::*;
use hydromuscle_fmu::types::*;
use rmpv::Value;
use state_edit::*;

const H: f64 = 1e-3;

/// A state after 300 steps of the default experiment, and the instance it came from.
fn stepped() -> (Fmu3, Vec<u8>) {
    let mut f = Fmu3::new("source");
    f.init();
    for k in 0..300 {
        assert_eq!(f.step(k as f64 * H, H), FMI3_OK);
    }
    let bytes = f.serialized_state();
    (f, bytes)
}

#[test]
fn the_untouched_bytes_round_trip() {
    let (_, bytes) = stepped();
    assert_eq!(
        encode(&decode(&bytes)),
        bytes,
        "rmpv re-encodes identically"
    );
    let mut g = Fmu3::new("target");
    assert_eq!(g.restore(&bytes), FMI3_OK, "{}", g.last_error());
    assert_eq!(g.step(0.3, H), FMI3_OK, "{}", g.last_error());
}

#[test]
fn a_corrupted_well_formed_state_is_refused_by_name_and_the_instance_stays_usable() {
    let (mut f, bytes) = stepped();
    let nan = |v: &mut Value| *v = Value::F64(f64::NAN);
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        (
            "a shortened upshift list (the system's parameters)",
            corrupt(&bytes, "model.system.params.recruitment.upshift", shorten),
            "recruitment.upshift",
        ),
        (
            "a shortened upshift list (the state machine's copy)",
            corrupt(
                &bytes,
                "model.system.control.recruitment.params.upshift",
                shorten,
            ),
            "the parameters of `recruitment` differ from the controller's",
        ),
        (
            "a NaN chord",
            corrupt(&bytes, "model.system.chords.0", nan),
            "state.model.system.chords[0] = NaN is not finite",
        ),
        (
            "a NaN fiber chord in the bundle",
            corrupt(&bytes, "model.system.bundle.fibers.2.chord", nan),
            "state.model.system.bundle.fibers[2].chord = NaN",
        ),
        (
            "an infinite sine amplitude",
            corrupt(&bytes, "model.params.reference.sine.amplitude", |v| {
                *v = Value::F64(f64::INFINITY)
            }),
            "state.model.params.reference.sine.amplitude = inf is not finite",
        ),
        (
            "a parameter outside its declared range",
            corrupt(&bytes, "model.params.supply.pressure", |v| {
                *v = Value::F64(-5.0)
            }),
            "`supply.pressure` = -5 is outside its declared range",
        ),
        (
            "a shortened fiber list in the bundle",
            corrupt(&bytes, "model.system.bundle.fibers", shorten),
            "state `bundle.fibers`: 5 fiber states for 6 fibers",
        ),
        (
            "a shortened chord input list",
            corrupt(&bytes, "model.chords", shorten),
            "`chord_inputs`: expected 12 values, got 11",
        ),
        (
            "a recruitment level beyond the units",
            corrupt(&bytes, "model.system.control.recruitment.level", |v| {
                *v = Value::from(7)
            }),
            "state `recruitment.level`: level 7 must lie in 1..=3",
        ),
        (
            "a controller sample long overdue (would loop for every missed sample)",
            corrupt(&bytes, "model.system.control.next_sample", |v| {
                *v = Value::from(0)
            }),
            "state `next_sample`",
        ),
        (
            "a clock that does not match the time",
            corrupt(&bytes, "clock_ns", |v| *v = Value::from(5)),
            "state.clock_ns = 5 does not match state.time = 0.3 s",
        ),
        (
            "a time outside the supported range",
            corrupt(&bytes, "time", |v| *v = Value::F64(1e10)),
            "state.time = 10000000000 s is outside the supported range",
        ),
        (
            "a bundle whose parameters differ from the system's",
            corrupt(&bytes, "model.system.bundle.params.units", |v| {
                *v = Value::from(2)
            }),
            "the parameters of `bundle` differ from the system's",
        ),
    ];
    let mut g = Fmu3::new("target");
    g.init();
    for (what, bad, expected) in cases {
        assert_ne!(bad, bytes, "{what}: the edit changed the bytes");
        assert_eq!(g.restore(&bad), FMI3_ERROR, "{what} was accepted");
        let e = g.last_error();
        assert!(
            e.starts_with("fmi3DeserializeFMUState: the serialized FMU state is refused: ")
                && e.contains(expected),
            "{what}: {e}"
        );
        // The instance is untouched and usable; so is the one the state came from.
        assert_eq!(g.step(0.0, H), FMI3_OK, "{what}: {}", g.last_error());
        assert_eq!(unsafe { hydromuscle_fmu::fmi3::fmi3Reset(g.c) }, FMI3_OK);
        g.init();
    }
    assert_eq!(f.step(0.3, H), FMI3_OK);
}

/// States saved before initialisation, with parameters not yet consistent, are valid
/// states too: they round-trip, and initialisation then reports the parameters.
#[test]
fn states_saved_in_every_fmi_state_are_accepted() {
    let mut f = Fmu3::new("early");
    assert_eq!(f.set_int(vr("bundle.units"), 6), FMI3_OK);
    assert_eq!(f.set_int(vr("bundle.fibers_per_unit"), 3), FMI3_OK);
    let instantiated = f.serialized_state();
    assert_eq!(f.enter_init_at(0.0), FMI3_OK);
    let init_mode = f.serialized_state();
    let mut g = Fmu3::new("late");
    for bytes in [&instantiated, &init_mode] {
        assert_eq!(g.restore(bytes), FMI3_OK, "{}", g.last_error());
    }
    assert_eq!(g.exit_init(), FMI3_ERROR);
    assert!(
        g.last_error().contains("bundle.fibers_per_unit"),
        "{}",
        g.last_error()
    );
    let mut h = Fmu3::new("terminated");
    h.init();
    assert_eq!(h.step(0.0, H), FMI3_OK);
    assert_eq!(
        unsafe { hydromuscle_fmu::fmi3::fmi3Terminate(h.c) },
        FMI3_OK
    );
    let terminated = h.serialized_state();
    assert_eq!(g.restore(&terminated), FMI3_OK, "{}", g.last_error());
}
