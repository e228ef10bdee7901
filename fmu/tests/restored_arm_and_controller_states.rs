//! Restored states of `MuscleArm` and `RecruitmentController` are checked as the
//! bundle's are (`corrupted_state_is_refused.rs`): a corrupted but well-formed
//! serialized state is refused by `DeserializeFMUState` with a message naming the part
//! (`FmuModel::validate_state`: the arm valid, built from the state's parameters, on the
//! stop its flag says; the controller's state machine and law built from its
//! parameters, one command per unit within +-10 V, the next sample due), the instance
//! stays usable, and an untouched state restores a run bit for bit.
//!
//! The corruptions edit the MessagePack of a real state (`rmpv`), so the bytes stay
//! well-formed.

mod common;
mod state_edit;

use common::*;
use hydromuscle_fmu::arm::MuscleArm;
use hydromuscle_fmu::controller::RecruitmentController;
use hydromuscle_fmu::model::FmuModel;
use hydromuscle_fmu::model_description::instantiation_token;
use hydromuscle_fmu::types::*;
use hydromuscle_fmu::variables::{Causality, VarType};
use rmpv::Value;
use state_edit::*;

const H: f64 = 1e-3;

fn vr_of<M: FmuModel>(name: &str) -> u32 {
    M::table()
        .by_name(name)
        .unwrap_or_else(|| panic!("{} has no {name}", M::MODEL_NAME))
        .vr
}

fn instance<M: FmuModel>(name: &str) -> Fmu3 {
    Fmu3::with_token(name, &instantiation_token::<M>()).expect("instantiate")
}

/// The arm pulled by 1.3 times the holding tension for 300 steps (it lifts off the
/// lower stop), the state then, and the instance.
fn stepped_arm() -> (Fmu3, Vec<u8>) {
    let mut f = instance::<MuscleArm>("arm");
    f.init();
    let t = vr_of::<MuscleArm>("bundle.tension");
    let holding = f.real(t);
    assert_eq!(f.set_real(t, 1.3 * holding), FMI3_OK);
    for k in 0..300 {
        assert_eq!(f.step(k as f64 * H, H), FMI3_OK, "{}", f.last_error());
    }
    let bytes = f.serialized_state();
    (f, bytes)
}

/// The controller with a measured angle below its reference and rising unit pressures
/// for 300 steps (it commands and shifts), the state then, and the instance.
fn stepped_controller() -> (Fmu3, Vec<u8>) {
    let mut f = instance::<RecruitmentController>("controller");
    f.init();
    let angle = vr_of::<RecruitmentController>("angle");
    let supply = vr_of::<RecruitmentController>("supply.rail_pressure");
    let p1 = vr_of::<RecruitmentController>("unit[1].pressure");
    assert_eq!(f.set_real(angle, -0.7), FMI3_OK);
    assert_eq!(f.set_real(supply, 2.0e6), FMI3_OK);
    for k in 0..300 {
        assert_eq!(f.set_real(p1, 2.0e6 * k as f64 / 300.0), FMI3_OK);
        assert_eq!(f.step(k as f64 * H, H), FMI3_OK, "{}", f.last_error());
    }
    let bytes = f.serialized_state();
    (f, bytes)
}

fn real(x: f64) -> impl FnOnce(&mut Value) {
    move |v| *v = Value::F64(x)
}

/// Every case is refused by name; the instance `g` (initialised) stays usable after each.
fn refused(g: &mut Fmu3, bytes: &[u8], cases: Vec<(&str, Vec<u8>, &str)>) {
    for (what, bad, expected) in cases {
        assert_ne!(bad, bytes, "{what}: the edit changed the bytes");
        assert_eq!(g.restore(&bad), FMI3_ERROR, "{what} was accepted");
        let e = g.last_error();
        assert!(
            e.starts_with("fmi3DeserializeFMUState: the serialized FMU state is refused: ")
                && e.contains(expected),
            "{what}: {e}"
        );
        assert_eq!(g.step(0.0, H), FMI3_OK, "{what}: {}", g.last_error());
        assert_eq!(unsafe { hydromuscle_fmu::fmi3::fmi3Reset(g.c) }, FMI3_OK);
        g.init();
    }
}

/// Every output of `M` (as bits) after `n` more steps from `t`.
fn run_on<M: FmuModel>(f: &mut Fmu3, t: f64, n: usize) -> Vec<u64> {
    for k in 0..n {
        assert_eq!(f.step(t + k as f64 * H, H), FMI3_OK, "{}", f.last_error());
    }
    let mut out = Vec::new();
    for v in M::table().variables() {
        if v.causality != Causality::Output {
            continue;
        }
        match v.ty {
            VarType::Real { .. } => out.push(f.real(v.vr).to_bits()),
            _ => {
                let mut x = 0;
                let s = unsafe { hydromuscle_fmu::fmi3::fmi3GetInt32(f.c, &v.vr, 1, &mut x, 1) };
                assert_eq!(s, FMI3_OK, "{}", v.name);
                out.push(x as u64);
            }
        }
    }
    out
}

#[test]
fn a_corrupted_arm_state_is_refused_by_name_and_the_instance_stays_usable() {
    let (mut f, bytes) = stepped_arm();
    let cases = vec![
        (
            "a shortened per-fiber tension list",
            corrupt(&bytes, "model.fiber_tensions", shorten),
            "`fiber_tensions`: expected 12 values, got 11",
        ),
        (
            "an arm far beyond its upper stop",
            corrupt(&bytes, "model.arm.angle", real(3.0)),
            "state `arm.angle`: 3 rad lies more than 0.1 rad beyond the stops",
        ),
        (
            "an arm built from another load than the parameters say",
            corrupt(&bytes, "model.arm.params.load_mass", real(9.07)),
            "state `arm`: the arm was not built from the state's parameters",
        ),
        (
            "an arm whose own parameters are invalid",
            corrupt(&bytes, "model.arm.params.max_substep", real(1.0)),
            "arm.max_substep",
        ),
        (
            "a stop flag that does not match the angle",
            corrupt(&bytes, "model.contact", |v| *v = Value::from("Upper")),
            "state `contact`: Upper does not match the arm",
        ),
        (
            "negative positive work",
            corrupt(&bytes, "model.positive_work", real(-1.0)),
            "state `positive_work`",
        ),
    ];
    let mut g = instance::<MuscleArm>("target");
    g.init();
    refused(&mut g, &bytes, cases);
    // The untouched state restores the run bit for bit.
    let mut h = instance::<MuscleArm>("restored");
    h.init();
    assert_eq!(h.restore(&bytes), FMI3_OK, "{}", h.last_error());
    assert_eq!(
        run_on::<MuscleArm>(&mut h, 0.3, 200),
        run_on::<MuscleArm>(&mut f, 0.3, 200)
    );
}

#[test]
fn a_corrupted_controller_state_is_refused_by_name_and_the_instance_stays_usable() {
    let (mut f, bytes) = stepped_controller();
    let cases = vec![
        (
            "a shortened pressure input list",
            corrupt(&bytes, "model.pressures", shorten),
            "`pressure_inputs`: expected 6 values, got 5",
        ),
        (
            "a sample long overdue (would loop for every missed sample)",
            corrupt(&bytes, "model.control.next_sample", |v| *v = Value::from(0)),
            "state `next_sample`",
        ),
        (
            "a recruitment level beyond the units",
            corrupt(&bytes, "model.control.recruitment.level", |v| {
                *v = Value::from(7)
            }),
            "state `recruitment.level`: level 7 must lie in 1..=3",
        ),
        (
            "a shortened command list",
            corrupt(&bytes, "model.control.commands", shorten),
            "`state.commands`: expected 3 values, got 2",
        ),
        (
            "a command beyond the valve's range",
            corrupt(&bytes, "model.control.commands.0", real(50.0)),
            "state `state.commands[0]`: 50 V lies outside the valve's +-10 V",
        ),
        (
            "a state machine built from other thresholds",
            corrupt(&bytes, "model.control.recruitment.params.upshift", shorten),
            "the parameters of `recruitment` differ from the controller's",
        ),
        (
            "a sample period out of range",
            corrupt(&bytes, "model.control.params.control_period", real(0.5)),
            "control_period",
        ),
        (
            "a controller built from other parameters than the state's",
            corrupt(&bytes, "model.control.params.fibers_per_unit", |v| {
                *v = Value::from(5)
            }),
            "state `control`: the controller was not built from the state's parameters",
        ),
        (
            "a negative time",
            corrupt(&bytes, "model.time", real(-1.0)),
            "state `time`",
        ),
    ];
    let mut g = instance::<RecruitmentController>("target");
    g.init();
    refused(&mut g, &bytes, cases);
    let mut h = instance::<RecruitmentController>("restored");
    h.init();
    assert_eq!(h.restore(&bytes), FMI3_OK, "{}", h.last_error());
    assert_eq!(
        run_on::<RecruitmentController>(&mut h, 0.3, 200),
        run_on::<RecruitmentController>(&mut f, 0.3, 200)
    );
}
