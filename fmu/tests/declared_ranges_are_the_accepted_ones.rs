//! Regression tests: the declared ranges are the accepted ones.
//!
//! Symptom: once the parameters were inconsistent (`arm.initial_angle = 1.57`, or more
//! fibers than the FMU has variables for), every getter in initialisation mode failed,
//! even of an empty list; declared `min`s the model rejected (`fiber.activation_pressure`
//! min 0 but must be > 0, `supply.droop` min 0 but must lie in (0, 1)).
//! Cause: getters rebuilt the model from the parameters before reading anything; the
//! table's ranges were written apart from the model's checks.
//! Fix: getters read parameters and inputs as they are and return `Warning` for outputs
//! that cannot be computed yet (validation belongs to `ExitInitializationMode`); every
//! declared range is the accepted one: the walk below sets each bound (accepted by the
//! setter, by `ExitInitializationMode` and by the first steps) and just beyond it
//! (refused by the setter, naming the variable).

mod common;

use common::*;
use hydromuscle_fmu::bundle::HydraulicMuscleBundle;
use hydromuscle_fmu::fmi3::*;
use hydromuscle_fmu::model::FmuModel;
use hydromuscle_fmu::types::*;
use hydromuscle_fmu::variables::{Causality, VarType, Variable};

const H: f64 = 1e-3;

#[test]
fn getters_work_in_initialisation_mode_with_inconsistent_parameters() {
    let mut f = Fmu3::new("inconsistent");
    // 6 units x 3 fibers: more fibers than the FMU has variables for.
    assert_eq!(f.set_int(vr("bundle.units"), 6), FMI3_OK);
    assert_eq!(f.set_int(vr("bundle.fibers_per_unit"), 3), FMI3_OK);
    assert_eq!(f.enter_init_at(0.0), FMI3_OK);
    assert_eq!(f.int(vr("bundle.units")), 6, "parameters read as set");
    assert!((f.real(vr("arm.load_mass")) - 4.54).abs() < 1e-12);
    assert!(f.real(vr("time")) == 0.0);
    let none: [u32; 0] = [];
    let mut x = [0.0; 0];
    assert_eq!(
        unsafe { fmi3GetFloat64(f.c, none.as_ptr(), 0, x.as_mut_ptr(), 0) },
        FMI3_OK,
        "an empty list"
    );
    // An output cannot be computed yet: Warning, the reason logged, a value read.
    let out = vr("bundle.tension");
    let mut t = f64::NAN;
    assert_eq!(
        unsafe { fmi3GetFloat64(f.c, &out, 1, &mut t, 1) },
        FMI3_WARNING
    );
    assert_eq!(t, 0.0, "0 before the model was built");
    let log = f.log.lock().unwrap().clone();
    let (status, category, message) = log.last().unwrap();
    assert_eq!(
        (*status, category.as_str()),
        (FMI3_WARNING, "logStatusWarning")
    );
    assert!(
        message.contains("outputs not computed") && message.contains("bundle.fibers_per_unit"),
        "{message}"
    );
    // ExitInitializationMode refuses the parameters by name; fixing one is enough.
    assert_eq!(f.exit_init(), FMI3_ERROR);
    assert!(
        f.last_error().contains("bundle.fibers_per_unit"),
        "{}",
        f.last_error()
    );
    assert_eq!(f.set_int(vr("bundle.fibers_per_unit"), 2), FMI3_OK);
    assert_eq!(
        f.real(out),
        0.0,
        "consistent again: computed, nothing pulls at rest"
    );
    assert_eq!(f.exit_init(), FMI3_OK, "{}", f.last_error());
}

/// Parameters that a bound of another parameter needs (cross-parameter constraints,
/// documented in fmu/README.md): (variable, bound, other variable, its value).
const PARTNERS: &[(&str, f64, &str, f64)] = &[
    // bundle.units x bundle.fibers_per_unit <= 12 fibers
    ("bundle.fibers_per_unit", 12.0, "bundle.units", 1.0),
    // recruitment.fixed_level <= bundle.units (fixed level recruitment)
    ("recruitment.fixed_level", 6.0, "bundle.units", 6.0),
    // the downshift thresholds lie below the upshift threshold (hysteresis band)
    (
        "recruitment.upshift_fraction",
        0.01,
        "recruitment.post_downshift_fraction",
        0.01,
    ),
    // with the built-in arm the stroke to the upper stop must fit in bundle.l0
    ("bundle.l0", 1e-3, "plant.mode", 0.0),
    ("arm.lever_arm", 0.5, "plant.mode", 0.0),
    // arm.initial_angle within 0.1 rad of the stops arm.theta0 and 30 deg
    ("arm.initial_angle", -1.67, "arm.theta0", -1.57),
    ("arm.theta0", 0.52, "arm.initial_angle", 0.52),
];

fn set(f: &mut Fmu3, v: &Variable<hydromuscle_fmu::bundle::Access>, x: f64) -> u32 {
    match v.ty {
        VarType::Real { .. } => f.set_real(v.vr, x),
        VarType::Integer => f.set_int(v.vr, x as i32),
        VarType::Boolean => unreachable!("booleans have no range"),
    }
}

/// Just beyond a bound: the next integer, or the next double.
fn beyond(v: &Variable<hydromuscle_fmu::bundle::Access>, bound: f64, up: bool) -> f64 {
    match (v.ty, up) {
        (VarType::Integer, true) => bound + 1.0,
        (VarType::Integer, false) => bound - 1.0,
        (_, true) => bound.next_up(),
        (_, false) => bound.next_down(),
    }
}

#[test]
fn every_declared_bound_is_accepted_and_just_beyond_it_is_refused() {
    let mut checked = 0;
    let mut problems = Vec::new();
    for v in HydraulicMuscleBundle::table().variables() {
        if !matches!(v.causality, Causality::Parameter | Causality::Input) {
            continue;
        }
        for (bound, up) in [(v.min, false), (v.max, true)] {
            let Some(bound) = bound else { continue };
            checked += 1;
            // The bound: set, initialised, stepped.
            let mut f = Fmu3::new("bound");
            for (name, b, other, x) in PARTNERS {
                if *name == v.name && *b == bound {
                    let o = HydraulicMuscleBundle::table().by_name(other).unwrap();
                    assert_eq!(set(&mut f, o, *x), FMI3_OK);
                }
            }
            if set(&mut f, v, bound) != FMI3_OK {
                problems.push(format!("{} = {bound}: setter: {}", v.name, f.last_error()));
                continue;
            }
            if f.enter_init_at(0.0) != FMI3_OK || f.exit_init() != FMI3_OK {
                problems.push(format!(
                    "{} = {bound}: initialisation: {}",
                    v.name,
                    f.last_error()
                ));
                continue;
            }
            for k in 0..5 {
                if f.step(k as f64 * H, H) != FMI3_OK {
                    problems.push(format!(
                        "{} = {bound}: step {k}: {}",
                        v.name,
                        f.last_error()
                    ));
                    break;
                }
            }
            // Just beyond: refused by the setter, naming the variable and the bound.
            let mut g = Fmu3::new("beyond");
            let x = beyond(v, bound, up);
            if set(&mut g, v, x) != FMI3_ERROR {
                problems.push(format!("{} = {x} (beyond {bound}) was accepted", v.name));
            } else if !g.last_error().contains(&format!("`{}` = ", v.name)) {
                problems.push(format!("{} = {x}: {}", v.name, g.last_error()));
            }
        }
    }
    assert!(
        problems.is_empty(),
        "{} problems:\n{}",
        problems.len(),
        problems.join("\n")
    );
    assert!(checked > 100, "{checked} bounds");
}
