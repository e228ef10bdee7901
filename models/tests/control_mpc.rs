//! The model-predictive recruitment controller (`control::mpc`): its own
//! model against the plant's statics, its plans against their constraints, its
//! tracking with a perfect model and no shifts against PI-P + FF, and its parameter
//! errors. About 20 s in release on a loaded 2-core machine.

use hydromuscle_models::control::mpc::{MpcInputs, MpcParams, VENT};
use hydromuscle_models::control::{
    ControllerKind, ControllerParams, Mpc, ReferenceSample, VALVE_COMMAND_LIMIT,
};
use hydromuscle_models::recruitment::RecruitmentParams;
use hydromuscle_models::reference::ReferenceParams;
use hydromuscle_models::rig::gains::{GainSet, chapter3_controller_with};
use hydromuscle_models::rig::mpc_model::{MpcKnowledge, rig_mpc_model};
use hydromuscle_models::rig::system_presets::STARTUP_RAMP;
use hydromuscle_models::studies::lift::{LiftOptions, lift_params, measure_lift};
use hydromuscle_models::studies::mpc_recruitment::{LiftController, lift_system};
use hydromuscle_models::system::{System, SystemParams};
use hydromuscle_models::units::deg;

/// Holds the arm at `angle` with a fixed level under PI until it is static.
fn static_hold(load: f64, level: usize, angle: f64) -> System {
    let mut p = SystemParams::chapter2_lift(load, RecruitmentParams::Fixed { level }).unwrap();
    p.reference =
        ReferenceParams::Constant { angle }.ramped_from(p.arm.initial_angle, STARTUP_RAMP);
    let mut s = System::new(p).unwrap();
    s.advance(STARTUP_RAMP + 4.0).unwrap();
    s
}

/// The MPC's model reproduces the plant's static tensions within 2 %: at a static hold
/// (1, 2 and 3 units taut, three loads, two angles) the model's tension at the measured
/// pressure and stroke equals the bundle's, and the pressure it computes to hold the
/// bundle's tension equals the measured one. (9.07 kg in RL3 is held at -20 deg only:
/// at 0 deg, with the calibrated arm's 6.608 N m, the hardware-gain PI hunts in a
/// +-0.1 deg limit cycle, about 0.06 rad/s, so no static hold exists there to compare.)
#[test]
fn internal_model_reproduces_the_plants_static_tensions_within_2_percent() {
    for &(load, level) in &[(2.27, 1), (4.54, 2), (6.80, 3), (9.07, 3)] {
        for &angle in &[deg(-20.0), deg(0.0)] {
            if load == 9.07 && angle == 0.0 {
                continue;
            }
            let s = static_hold(load, level, angle);
            let o = s.outputs();
            assert!(
                o.angular_rate.abs() < 1e-3,
                "{load} kg RL{level} at {angle} rad: not static ({} rad/s, {} rad)",
                o.angular_rate,
                o.angle
            );
            let m = rig_mpc_model(
                &s.params().bundle,
                &s.params().arm,
                &MpcKnowledge::default(),
            )
            .unwrap();
            let x = m.stroke(o.angle);
            let n_f = level * m.fibers_per_unit;
            let p = o.unit_pressure[..level].iter().sum::<f64>() / level as f64;
            // the plant's taut fibers: the active units' tension
            let plant: f64 = o.fiber_tension[..n_f].iter().sum();
            let model = m.tension(n_f, p, x, 0.0);
            let err = (model - plant).abs() / plant;
            assert!(
                err < 0.02,
                "{load} kg RL{level} at {:.1} deg: model {model:.1} N, plant {plant:.1} N ({:.2} %)",
                o.angle.to_degrees(),
                100.0 * err
            );
            let p_model = m.required_pressure(n_f, plant, x, 0.0, o.supply_pressure);
            let err_p = (p_model - p).abs() / p;
            assert!(
                err_p < 0.02,
                "{load} kg RL{level}: holding pressure model {p_model:.0} Pa, plant {p:.0} Pa"
            );
        }
    }
}

fn law(load_factor: f64) -> (Mpc, usize) {
    let p = lift_system(
        9.07,
        LiftController::Mpc,
        &MpcKnowledge::with_load_factor(load_factor),
        |_| {},
    )
    .unwrap();
    let ControllerParams::Mpc(m) = p.controller else {
        unreachable!()
    };
    let n = m.steps;
    (Mpc::new(*m, p.control_period, 1).unwrap(), n)
}

/// Every command the law gives lies in the valve's range; inactive units vent; the
/// level stays within the allowed range and moves at most one level per sample; with
/// the supply pressure too low for the load the plan does not predict a lift.
#[test]
fn the_plan_respects_every_constraint() {
    let (mut mpc, n) = law(1.0);
    let dt = mpc.params().step();
    let mut commands = vec![0.0; 3];
    let mut level = 1;
    let mut pressures = [0.0; 3];
    // a steep rise from the bottom stop to +5 deg and back, with pressures that rise
    // with the level's load share
    for i in 0..600 {
        let t = i as f64 * 1e-3;
        let preview: Vec<ReferenceSample> = (0..=n)
            .map(|k| {
                let tk = t + k as f64 * dt;
                ReferenceSample {
                    angle: deg(-40.0) + deg(45.0) * (tk / 0.3).min(1.0),
                    rate: if tk < 0.3 { deg(45.0) / 0.3 } else { 0.0 },
                }
            })
            .collect();
        for (u, p) in pressures.iter_mut().enumerate() {
            *p = if u < level { 6.0e5 } else { 0.0 };
        }
        let angle = deg(-40.0) + deg(20.0) * (t / 0.6);
        let out = mpc
            .sample(
                &MpcInputs {
                    time: t,
                    angle,
                    unit_pressures: &pressures,
                    supply_pressure: 8.27e5,
                    preview: &preview,
                    levels: (1, 3),
                },
                &mut commands,
            )
            .unwrap();
        assert!(out.level.abs_diff(level) <= 1, "one level per sample");
        level = out.level;
        assert!((1..=3).contains(&level));
        for (u, &c) in commands.iter().enumerate() {
            assert!(
                (-VALVE_COMMAND_LIMIT..=VALVE_COMMAND_LIMIT).contains(&c),
                "unit {u}: {c} V"
            );
            if u >= level {
                assert_eq!(c, VENT, "inactive unit {u} vents");
            }
        }
    }
    assert!(level > 1, "9.07 kg on a steep rise recruits");
    // a fixed level never shifts, and a level that cannot hold the load at P_S
    // predicts no rise
    let (mut mpc, _) = law(1.0);
    let preview: Vec<ReferenceSample> = (0..=n)
        .map(|k| ReferenceSample {
            angle: deg(-10.0) + 0.2 * k as f64 * dt,
            rate: 0.2,
        })
        .collect();
    let out = mpc
        .sample(
            &MpcInputs {
                time: 0.0,
                angle: deg(-10.0),
                unit_pressures: &[8.27e5, 0.0, 0.0],
                supply_pressure: 8.27e5,
                preview: &preview,
                levels: (1, 1),
            },
            &mut commands,
        )
        .unwrap();
    assert_eq!(out.level, 1);
    assert!(
        out.predicted_angle <= deg(-10.0) + 1e-6,
        "RL1 cannot lift 9.07 kg at 827 kPa: predicted {} deg",
        out.predicted_angle.to_degrees()
    );
}

/// RMS error of the chapter 2 lift (the 1/4 Hz sine, -25 to +5 deg, the 827 kPa rig
/// pump) with the SEM (one level: no shifts) over one cycle after settling, under PI-P +
/// FF (the chapter 3 gains) or the MPC with a perfect load estimate.
fn rms_sem_lift(mpc: bool) -> f64 {
    let o = LiftOptions {
        cycles: 1,
        ..LiftOptions::default()
    };
    let mut p = lift_params(4.54, RecruitmentParams::Sem, &o).unwrap();
    p.controller = if mpc {
        let m = rig_mpc_model(&p.bundle, &p.arm, &MpcKnowledge::default()).unwrap();
        ControllerParams::Mpc(Box::new(MpcParams::with_model(m)))
    } else {
        chapter3_controller_with(
            ControllerKind::PiPFeedforward,
            &p.bundle,
            &p.arm,
            GainSet::SimulatedTuning,
        )
        .unwrap()
    };
    let m = measure_lift(p, &o).unwrap();
    assert_eq!(m.shifts, 0);
    m.rms_error
}

/// With a perfect model and no shifts (the SEM: one level) the MPC tracks the slow
/// 1/4 Hz lift sine with a smaller RMS error than PI-P + FF (measured 2026-12-17 on the
/// calibrated rig plant, 20 ms re-plan: 0.019 against 0.032 deg). A perfect model knows the arm's own
/// weight (`MpcKnowledge::default`).
///
/// Regression (the test was ignored until this fix). Symptom: MPC 0.070 deg
/// against PI-P + FF's 0.032; the arm stopped 0.1-0.3 deg short of each reversal of the
/// sine with the valve closed. Cause: the fluid energy was a linear cost inside each
/// plan's QP, so a volt of opening had to buy more tracking than it cost: errors up to
/// `e / (2 w b)` (about 0.4 deg with the default weight) were a dead band, and near the
/// bottom following the reference down meant paying to lift back. Fix
/// (`control::mpc::qp`): the QP tracks (a 1e-8 rad^2 s/V opening cost only fixes the
/// spool's split) and the energy is counted on its optimum where the plans are
/// compared; the arm's weight known to the model is worth 0.039 -> 0.024 deg.
#[test]
fn with_a_perfect_model_and_no_shifts_mpc_tracks_a_slow_sine_better_than_pi_p_ff() {
    let mpc = rms_sem_lift(true);
    let cascade = rms_sem_lift(false);
    assert!(
        mpc < cascade,
        "RMS: MPC {:.3} deg, PI-P + FF {:.3} deg",
        mpc.to_degrees(),
        cascade.to_degrees()
    );
}

/// Bad weights, horizon and rate are errors naming the parameter.
#[test]
fn bad_mpc_parameters_name_the_parameter() {
    let p = lift_system(4.54, LiftController::Mpc, &MpcKnowledge::default(), |_| {}).unwrap();
    let ControllerParams::Mpc(good) = p.controller else {
        unreachable!()
    };
    type Spoil = fn(&mut MpcParams);
    let cases: [(&str, Spoil); 8] = [
        ("mpc.energy_weight", |m| m.energy_weight = -1.0),
        ("mpc.shift_weight", |m| m.shift_weight = f64::NAN),
        ("mpc.smooth_weight", |m| m.smooth_weight = -1e-3),
        ("mpc.horizon", |m| m.horizon = 0.0),
        ("mpc.steps", |m| m.steps = 1),
        ("mpc.period", |m| m.period = 0.5),
        ("mpc.period", |m| m.period = 0.09),
        ("mpc.model.load_mass", |m| m.model.load_mass = 0.0),
    ];
    for (name, bad) in cases {
        let mut m = (*good).clone();
        bad(&mut m);
        let e = m.validate().unwrap_err().to_string();
        assert!(e.contains(name), "{name}: {e}");
        let e = Mpc::new(m, 1e-3, 1).unwrap_err().to_string();
        assert!(e.contains(name), "{name}: {e}");
    }
    // the model's units must match the bundle's
    let mut p = lift_system(4.54, LiftController::Mpc, &MpcKnowledge::default(), |m| {
        m.model.units = 2
    })
    .unwrap();
    p.recruitment = RecruitmentParams::thesis_variable(3);
    let e = System::new(p).unwrap_err().to_string();
    assert!(e.contains("controller.mpc.model.units"), "{e}");
}
