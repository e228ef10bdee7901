//! Regression test: reading back a parameter failed while the parameters set so far were
//! not yet a consistent model.
//!
//! Symptom: in initialisation mode, after `bundle.units` = 6 and
//! `bundle.fibers_per_unit` = 12 (72 fibers, more than the table's 12), `GetInteger` of
//! `bundle.units` returned Error ("exceeds the 12 fibers the FMU has variables for"),
//! although it only asked for the value just set; the dynamic validation suite's round
//! trip found it. Cause: every getter brought the whole model up to date
//! (`FmuModel::ensure_outputs`, which builds the system from the parameters) before
//! reading any variable. Fix: `Instance::get_typed` brings it up to date only when an
//! output is asked for (before initialisation ends an output of such a set reads with a
//! Warning); the invalid set is still refused at `ExitInitializationMode`,
//! naming the parameter.

use hydromuscle_fmu::bundle::HydraulicMuscleBundle;
use hydromuscle_fmu::instance::Instance;
use hydromuscle_fmu::logging::Logger;
use hydromuscle_fmu::model::FmuModel;
use hydromuscle_fmu::types::{FmiVersion, Status};
use hydromuscle_fmu::variables::Value;

#[test]
fn a_parameter_reads_back_while_the_parameter_set_is_inconsistent() {
    let mut inst =
        Instance::<HydraulicMuscleBundle>::new("regression", FmiVersion::Fmi2, Logger::None, false);
    let t = HydraulicMuscleBundle::table();
    let units = t.by_name("bundle.units").unwrap().vr;
    let fpu = t.by_name("bundle.fibers_per_unit").unwrap().vr;
    inst.set_values(
        "SetInteger",
        &[units, fpu],
        [Value::Integer(6), Value::Integer(12)].into_iter(),
    )
    .expect("in range each");
    inst.enter_initialization_mode().unwrap();
    let mut out = [0i32; 2];
    inst.get_integers("GetInteger", &[units, fpu], &mut out)
        .unwrap_or_else(|_| panic!("refused: {}", inst.last_error()));
    assert_eq!(out, [6, 12]);
    // an output still needs the model: before initialisation ends it reads with a
    // Warning (its last values), and the model refuses the set, by name, at the exit
    let tension = t.by_name("bundle.tension").unwrap().vr;
    let mut x = [0.0];
    assert_eq!(
        inst.get_reals("GetReal", &[tension], &mut x),
        Err(Status::Warning)
    );
    assert!(
        inst.exit_initialization_mode("ExitInitializationMode")
            .is_err()
    );
    assert!(
        inst.last_error().contains("bundle.fibers_per_unit"),
        "{}",
        inst.last_error()
    );
}
