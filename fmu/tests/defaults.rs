//! The FMU's default parameters are the models crate's chapter 2 lift (sec 2.6.1) in the
//! shipped scenarios' configuration: silicone bundle, 3 units x 2 fibers, rig pump,
//! 4.54 kg, variable recruitment with the thesis's thresholds and the rig's pressure
//! filter, the hardware gain set's per-level PI tuning for the load, the thesis's control
//! options, start-up ramp then the 1/4 Hz sine.

use hydromuscle_fmu::bundle::{FmuParams, HydraulicMuscleBundle};
use hydromuscle_models::recruitment::RecruitmentParams;
use hydromuscle_models::rig::gains::GainSet;
use hydromuscle_models::rig::system_presets::{RIG_PRESSURE_FILTER, rig_recruitment};
use hydromuscle_models::system::SystemParams;

/// `p` edited by `edit`.
fn with(mut p: FmuParams, edit: impl FnOnce(&mut FmuParams)) -> FmuParams {
    edit(&mut p);
    p
}

const HW: GainSet = GainSet::HardwareUltimateGain;

#[test]
fn defaults_are_the_chapter2_lift_at_4_54_kg_with_variable_recruitment() {
    let ours = FmuParams::default()
        .system_params()
        .expect("defaults are valid");
    let theirs = SystemParams::chapter2_lift_with_gains(4.54, rig_recruitment(3), HW).unwrap();
    assert_eq!(ours, theirs);
}

#[test]
fn sem_mode_puts_all_fibers_on_one_valve_like_the_models_sem() {
    let p = with(FmuParams::default(), |q| {
        q.recruitment.mode = 0;
    });
    let ours = p.system_params().unwrap();
    let theirs = SystemParams::chapter2_lift(4.54, RecruitmentParams::Sem).unwrap();
    assert_eq!(ours.bundle, theirs.bundle);
    assert_eq!(ours.recruitment, theirs.recruitment);
}

/// The FMI layer adds nothing to the physics: a run through the exports equals the bare
/// `System` stepped with the same parameters (here PI-P+FF), output for output.
#[test]
fn fmu_run_equals_the_bare_system_run() {
    use hydromuscle_fmu::simulate;
    use hydromuscle_models::system::System;
    let steps = 7000;
    let run = simulate::run::<HydraulicMuscleBundle>(
        steps as f64 * 1e-3,
        1e-3,
        steps,
        &[("controller.mode", 2.0)],
    )
    .unwrap();
    let last = run.rows.last().unwrap();
    let col = |n: &str| last[run.names.iter().position(|c| c == n).unwrap()];
    let p = with(FmuParams::default(), |q| {
        q.controller.mode = 2;
    });
    let mut s = System::new(p.system_params().unwrap()).unwrap();
    for _ in 0..steps {
        s.advance(1e-3).unwrap();
    }
    let o = s.outputs();
    assert_eq!(
        col("arm.angle").to_bits(),
        o.angle.to_bits(),
        "{} vs {}",
        col("arm.angle"),
        o.angle
    );
    assert_eq!(col("bundle.tension").to_bits(), o.total_tension.to_bits());
    assert_eq!(
        col("unit[1].pressure").to_bits(),
        o.unit_pressure[0].to_bits()
    );
    assert_eq!(col("recruitment.shift_count") as usize, o.shift_count);
}

/// The pre-fill option (future direction 4) maps onto the models' thresholds and is
/// checked by them (an out-of-range value is an error naming the parameter).
#[test]
fn prefill_parameters_map_onto_the_recruitment_thresholds() {
    use hydromuscle_models::recruitment::RecruitmentThresholds;
    let p = with(FmuParams::default(), |q| {
        q.recruitment.prefill_threshold = 0.7;
        q.recruitment.prefill_pressure = 0.2;
    });
    let mut th = RecruitmentThresholds::thesis(3).with_prefill(0.7);
    th.prefill_pressure = 0.2;
    th.pressure_filter = RIG_PRESSURE_FILTER;
    assert_eq!(
        p.system_params().unwrap().recruitment,
        RecruitmentParams::Variable(th)
    );
    let bad = with(FmuParams::default(), |q| {
        q.recruitment.prefill_threshold = 1.5;
    });
    let e = hydromuscle_models::system::System::new(bad.system_params().unwrap())
        .unwrap_err()
        .to_string();
    assert!(e.contains("recruitment.prefill_threshold"), "{e}");
}

/// `controller.gain_source` 1 (the default): the rig preset's chapter 2 tuning for the
/// load and the recruitment, the same gains `SystemParams::chapter2_lift_with_gains`
/// uses for the gain set.
#[test]
fn gain_source_1_is_the_chapter2_lift_tuning_for_the_load() {
    for (load, mode, rec) in [
        (9.07, 1, RecruitmentParams::thesis_variable(3)),
        (2.27, 0, RecruitmentParams::Sem),
    ] {
        let p = with(FmuParams::default(), |q| {
            q.arm.load_mass = load;
            q.recruitment.mode = mode;
            q.controller.gain_source = 1;
        });
        let ours = p.system_params().unwrap();
        let theirs = SystemParams::chapter2_lift_with_gains(load, rec, HW).unwrap();
        assert_eq!(ours.controller, theirs.controller, "{load} kg");
    }
}

/// `controller.gain_source` 2: the chapter 3 tuning for the controller mode, as
/// `SystemParams::chapter3_with_gains` builds it (SEM on one valve at 7.6 bar); with a
/// feedforward controller gain source 1 gives the same (the rig's only tuning for it).
#[test]
fn gain_source_2_is_the_chapter3_tuning_for_the_controller() {
    use hydromuscle_models::control::ControllerKind;
    use hydromuscle_models::reference::ReferenceParams;
    for (mode, kind) in [
        (0, ControllerKind::Pi),
        (1, ControllerKind::PiFeedforward),
        (2, ControllerKind::PiPFeedforward),
    ] {
        let p = with(FmuParams::default(), |q| {
            q.recruitment.mode = 0;
            q.supply.pressure = 7.6e5;
            q.controller.mode = mode;
            q.controller.gain_source = 2;
        });
        let ours = p.system_params().unwrap();
        let theirs =
            SystemParams::chapter3_with_gains(kind, ReferenceParams::External, HW).unwrap();
        assert_eq!(ours.controller, theirs.controller, "{kind:?}");
        if mode > 0 {
            let one = with(p.clone(), |q| {
                q.controller.gain_source = 1;
            });
            assert_eq!(one.system_params().unwrap().controller, ours.controller);
        }
    }
}

#[test]
fn gain_source_errors_name_the_parameter() {
    let bad = |p: FmuParams| p.system_params().unwrap_err().to_string();
    let e = bad(with(FmuParams::default(), |q| {
        q.controller.gain_source = 3;
    }));
    assert!(e.contains("controller.gain_source"), "{e}");
    let e = bad(with(FmuParams::default(), |q| {
        q.controller.anti_windup = 2;
    }));
    assert!(e.contains("controller.anti_windup"), "{e}");
    let e = bad(with(FmuParams::default(), |q| {
        q.controller.feedforward_entry = 5;
    }));
    assert!(e.contains("controller.feedforward_entry"), "{e}");
}

/// `controller.gain_set` = 1 (the default) gives the models' hardware gain set
/// (`rig::gains`), 0 the simulated tuning: the same controllers as
/// `SystemParams::chapter2_lift_with_gains`, and the cascade's outer loop scaled by `r`
/// with the inner gain kept; an unknown code is an error naming the parameter.
#[test]
fn gain_set_1_is_the_models_hardware_ultimate_gain_set() {
    use hydromuscle_models::control::ControllerParams;
    use hydromuscle_models::rig::gains::GainSet;
    assert_eq!(FmuParams::default().controller.gain_set, 1);
    for (code, set) in [(0, GainSet::SimulatedTuning), (1, HW)] {
        let p = with(FmuParams::default(), |q| {
            q.controller.gain_set = code;
        });
        let ours = p.system_params().unwrap();
        let theirs = SystemParams::chapter2_lift_with_gains(
            4.54,
            RecruitmentParams::thesis_variable(3),
            set,
        )
        .unwrap();
        assert_eq!(ours.controller, theirs.controller, "{set:?}");
    }
    let r = GainSet::HardwareUltimateGain.ratio().unwrap();
    let cascade = |gain_set| {
        with(FmuParams::default(), |q| {
            q.controller.gain_set = gain_set;
            q.controller.mode = 2;
        })
        .controller(&RecruitmentParams::thesis_variable(3))
        .unwrap()
    };
    match (cascade(0), cascade(1)) {
        (ControllerParams::PiPFeedforward(sim), ControllerParams::PiPFeedforward(hw)) => {
            assert_eq!(hw.inner, sim.inner);
            let (s, h) = (sim.outer.lookup(0), hw.outer.lookup(0));
            // the preset records the simulated gains to 7 digits
            assert!((h.kp / s.kp / r - 1.0).abs() < 1e-5 && (h.ki / s.ki / r - 1.0).abs() < 1e-5);
        }
        other => panic!("not cascades: {other:?}"),
    }
    let bad = with(FmuParams::default(), |q| {
        q.controller.gain_set = 2;
    });
    let e = bad.system_params().unwrap_err().to_string();
    assert!(e.contains("controller.gain_set"), "{e}");
}

/// `controller.gain_set` set through the FMI variable table reaches the run: the default
/// FMU run (gain set 1) equals the bare `System` with the hardware gain set, and the run
/// with gain set 0 (the simulated tuning) differs from it.
#[test]
fn gain_set_parameter_reaches_the_run() {
    use hydromuscle_fmu::simulate;
    use hydromuscle_models::system::System;
    let steps = 6000;
    let angle = |params: &[(&str, f64)]| {
        let run = simulate::run::<HydraulicMuscleBundle>(steps as f64 * 1e-3, 1e-3, steps, params)
            .unwrap();
        let last = run.rows.last().unwrap();
        last[run.names.iter().position(|c| c == "arm.angle").unwrap()]
    };
    let hw = angle(&[]);
    let sim = angle(&[("controller.gain_set", 0.0)]);
    let p = with(FmuParams::default(), |q| {
        q.controller.gain_set = 1;
    });
    let mut s = System::new(p.system_params().unwrap()).unwrap();
    for _ in 0..steps {
        s.advance(1e-3).unwrap();
    }
    assert_eq!(hw.to_bits(), s.outputs().angle.to_bits(), "{hw}");
    assert!((hw - sim).abs() > 1e-3, "{hw} vs {sim}");
}

/// `controller.gain_set` composes with `controller.gain_source`: the hardware set scales
/// the preset tuning the source picks (chapter 2 lift: equal to the models' chapter 2
/// lift with the hardware set; chapter 3 cascade: outer loop times r, inner kept).
#[test]
fn gain_set_scales_the_preset_tuning_of_each_gain_source() {
    use hydromuscle_models::control::ControllerParams;
    use hydromuscle_models::rig::gains::GainSet;
    let hw = GainSet::HardwareUltimateGain;
    let p = with(FmuParams::default(), |q| {
        q.controller.gain_source = 1;
        q.controller.gain_set = 1;
        q.recruitment.mode = 0;
        q.arm.load_mass = 6.80;
    });
    let theirs = SystemParams::chapter2_lift_with_gains(6.80, RecruitmentParams::Sem, hw).unwrap();
    assert_eq!(p.system_params().unwrap().controller, theirs.controller);
    let r = hw.ratio().unwrap();
    let c3 = |gain_set| {
        with(FmuParams::default(), |q| {
            q.controller.gain_source = 2;
            q.controller.gain_set = gain_set;
            q.controller.mode = 2;
            q.recruitment.mode = 0;
        })
        .system_params()
        .unwrap()
        .controller
    };
    match (c3(0), c3(1)) {
        (ControllerParams::PiPFeedforward(sim), ControllerParams::PiPFeedforward(h)) => {
            assert_eq!(h.inner, sim.inner);
            let (s, h) = (sim.outer.lookup(0), h.outer.lookup(0));
            // the preset records the simulated gains to 7 digits
            assert!((h.kp / s.kp / r - 1.0).abs() < 1e-5 && (h.ki / s.ki / r - 1.0).abs() < 1e-5);
        }
        other => panic!("not cascades: {other:?}"),
    }
}
