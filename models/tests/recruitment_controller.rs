//! `recruitment_controller`: the controller a system runs, run alone on the system's
//! measurements, gives the system's commands; `CommandSource::External` takes the
//! commands (and the level) from outside and refuses commands outside the valve's
//! range, by name; no shift while the measured supply pressure is not positive.

use hydromuscle_models::control::ReferenceSample;
use hydromuscle_models::recruitment::RecruitmentParams;
use hydromuscle_models::recruitment_controller::{Measurements, RecruitmentController};
use hydromuscle_models::system::{CommandSource, System, SystemParams};

fn lift() -> SystemParams {
    SystemParams::chapter2_lift(4.54, RecruitmentParams::thesis_variable(3)).unwrap()
}

#[test]
fn the_controller_alone_computes_the_systems_commands_from_the_same_measurements() {
    let p = lift();
    let mut s = System::new(p.clone()).unwrap();
    let initial = ReferenceSample {
        angle: p.arm.initial_angle,
        rate: 0.0,
    };
    let mut c = RecruitmentController::new(p.recruitment_controller(), 3, initial).unwrap();
    let mut shifts = 0;
    for _ in 0..6000 {
        // the measurements the system's controller reads at this sample instant
        let o = s.outputs();
        c.sample(&Measurements {
            angle: o.angle,
            unit_pressures: &o.unit_pressure,
            supply_pressure: o.supply_pressure,
            external_reference: initial,
        })
        .unwrap();
        s.advance(1e-3).unwrap();
        assert_eq!(
            c.commands(),
            &s.outputs().valve_command[..],
            "at t = {}",
            s.time()
        );
        assert_eq!(c.recruitment().level(), s.outputs().recruitment_level);
        shifts = c.shift_count();
    }
    assert!(shifts > 0, "the lift recruits");
}

#[test]
fn external_commands_are_held_and_refused_outside_the_valves_range_by_name() {
    let mut p = lift();
    p.commands = CommandSource::External {
        external_level: true,
    };
    let mut s = System::new(p).unwrap();
    assert_eq!(
        s.outputs().valve_command,
        vec![-5.0; 3],
        "vented until told otherwise"
    );
    s.set_valve_commands(&[3.0, -5.0, -5.0]).unwrap();
    s.set_recruitment_level(1).unwrap();
    s.advance(0.1).unwrap();
    let o = s.outputs();
    assert_eq!(o.valve_command, vec![3.0, -5.0, -5.0]);
    assert!(o.unit_pressure[0] > 1e4 && o.unit_pressure[1] < 1e3);
    assert_eq!(o.control.command, 0.0, "the system's own law does not run");
    let e = s
        .set_valve_commands(&[3.0, 10.5, -5.0])
        .unwrap_err()
        .to_string();
    assert!(e.contains("valve_commands[1]") && e.contains("10.5"), "{e}");
    let e = s
        .set_valve_commands(&[f64::NAN, 0.0, 0.0])
        .unwrap_err()
        .to_string();
    assert!(e.contains("valve_commands[0]"), "{e}");
    let e = s.set_valve_commands(&[0.0, 0.0]).unwrap_err().to_string();
    assert!(e.contains("valve_commands"), "{e}");
    assert_eq!(
        s.outputs().valve_command,
        vec![3.0, -5.0, -5.0],
        "a refused call changes nothing"
    );
    let e = s.set_recruitment_level(4).unwrap_err().to_string();
    assert!(e.contains("recruitment_level"), "{e}");
    s.set_recruitment_level(2).unwrap();
    assert_eq!(s.outputs().recruitment_level, 2);
}

#[test]
fn commands_from_outside_are_refused_when_the_system_runs_its_own_controller() {
    let mut s = System::new(lift()).unwrap();
    let e = s.set_valve_commands(&[0.0; 3]).unwrap_err().to_string();
    assert!(
        e.contains("valve_commands") && e.contains("Internal"),
        "{e}"
    );
    assert!(s.set_recruitment_level(1).is_err());
}

#[test]
fn no_shift_while_the_measured_supply_pressure_is_not_positive() {
    let p = lift();
    let initial = ReferenceSample {
        angle: p.arm.initial_angle,
        rate: 0.0,
    };
    let mut c = RecruitmentController::new(p.recruitment_controller(), 3, initial).unwrap();
    for _ in 0..10 {
        c.sample(&Measurements {
            angle: initial.angle,
            unit_pressures: &[0.0; 3],
            supply_pressure: 0.0,
            external_reference: initial,
        })
        .unwrap();
    }
    assert_eq!((c.recruitment().level(), c.shift_count()), (1, 0));
}
