//! The FMU's default parameters are the models crate's chapter 2 lift (sec 2.6.1):
//! silicone bundle, 3 units x 2 fibers, rig pump, 4.54 kg, variable recruitment with the
//! seed's thresholds, per-level Tyreus-Luyben PI gains, start-up ramp then the 1/4 Hz sine.

use hydromuscle_fmu::model::FmuParams;
use hydromuscle_models::recruitment::RecruitmentParams;
use hydromuscle_models::system::SystemParams;

#[test]
fn defaults_are_the_chapter2_lift_at_4_54_kg_with_variable_recruitment() {
    let ours = FmuParams::default()
        .system_params()
        .expect("defaults are valid");
    let theirs = SystemParams::chapter2_lift(4.54, RecruitmentParams::seed_variable(3)).unwrap();
    assert_eq!(ours, theirs);
}

#[test]
fn sem_mode_puts_all_fibers_on_one_valve_like_the_models_sem() {
    let p = FmuParams {
        recruitment_mode: 0,
        ..FmuParams::default()
    };
    let ours = p.system_params().unwrap();
    let theirs = SystemParams::chapter2_lift(4.54, RecruitmentParams::Sem).unwrap();
    assert_eq!(ours.bundle, theirs.bundle);
    assert_eq!(ours.recruitment, theirs.recruitment);
}
