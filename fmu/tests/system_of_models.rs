//! The three models of the library as one system, in process through the `FmuModel`
//! trait (what the archives run): `RecruitmentController` -> `HydraulicMuscleBundle`
//! (external plant, external controller) -> `MuscleArm`, stepped in the order
//! controller, arm, bundle, repeats the single bundle with its built-in arm; stepped
//! Jacobi-style at 1 ms (what fixed-step masters do) it stays within the issue's
//! 0.5 deg RMS; the instantiation token picks each model; the external-controller
//! inputs are refused outside the valve's range, by name.

use hydromuscle_fmu::arm::MuscleArm;
use hydromuscle_fmu::bundle::HydraulicMuscleBundle;
use hydromuscle_fmu::controller::RecruitmentController;
use hydromuscle_fmu::dispatch::{SERVED, Served};
use hydromuscle_fmu::model::FmuModel;
use hydromuscle_fmu::model_description::instantiation_token;
use hydromuscle_fmu::variables::Value;

fn set<M: FmuModel>(m: &mut M, name: &str, v: Value, running: bool) {
    let var = M::table()
        .by_name(name)
        .unwrap_or_else(|| panic!("{} has no {name}", M::MODEL_NAME));
    m.set(var.access, v, running)
        .map_err(|e| e.to_string())
        .unwrap();
}

fn real<M: FmuModel>(m: &mut M, name: &str) -> f64 {
    m.ensure_outputs().map_err(|e| e.to_string()).unwrap();
    match m.get(M::table().by_name(name).unwrap().access) {
        Value::Real(x) => x,
        v => panic!("{name} is {v:?}"),
    }
}

fn gains<M: FmuModel>(m: &mut M) {
    set(m, "controller.gain_source", Value::Integer(1), false);
    set(m, "controller.gain_set", Value::Integer(1), false);
}

/// Arm angle every 10 ms of the single archive with its built-in arm.
fn single(t_end: f64, h: f64) -> Vec<f64> {
    let mut b = HydraulicMuscleBundle::default();
    gains(&mut b);
    b.initialize().map_err(|e| e.to_string()).unwrap();
    let n = (t_end / h).round() as usize;
    let mut out = Vec::new();
    for k in 0..n {
        b.advance(h).map_err(|e| e.to_string()).unwrap();
        if (k + 1) % 10 == 0 {
            out.push(real(&mut b, "arm.angle"));
        }
    }
    out
}

/// The same through the three models; `gauss_seidel`: each model's inputs are the
/// others' latest outputs (controller, arm, bundle), else all step from the values of
/// the previous communication point.
fn system(t_end: f64, h: f64, gauss_seidel: bool) -> Vec<f64> {
    let (mut c, mut b, mut a) = (
        RecruitmentController::default(),
        HydraulicMuscleBundle::default(),
        MuscleArm::default(),
    );
    gains(&mut c);
    set(&mut b, "plant.mode", Value::Integer(0), false);
    set(&mut b, "controller.mode", Value::Integer(3), false);
    c.initialize().map_err(|e| e.to_string()).unwrap();
    b.initialize().map_err(|e| e.to_string()).unwrap();
    a.initialize().map_err(|e| e.to_string()).unwrap();
    fn to_controller(
        c: &mut RecruitmentController,
        b: &mut HydraulicMuscleBundle,
        a: &mut MuscleArm,
    ) {
        let angle = real(a, "arm.angle");
        set(c, "angle", Value::Real(angle), true);
        for k in 1..=3 {
            let p = real(b, &format!("unit[{k}].pressure"));
            set(c, &format!("unit[{k}].pressure"), Value::Real(p), true);
        }
        let ps = real(b, "supply.rail_pressure");
        set(c, "supply.rail_pressure", Value::Real(ps), true);
    }
    fn to_bundle(c: &mut RecruitmentController, b: &mut HydraulicMuscleBundle, a: &mut MuscleArm) {
        let (angle, rate) = (real(a, "arm.angle"), real(a, "arm.angular_rate"));
        set(b, "angle", Value::Real(angle), true);
        set(b, "angular_rate", Value::Real(rate), true);
        for k in 1..=3 {
            let u = real(c, &format!("unit[{k}].valve_command"));
            set(
                b,
                &format!("unit[{k}].valve_command_input"),
                Value::Real(u),
                true,
            );
        }
    }
    fn to_arm(b: &mut HydraulicMuscleBundle, a: &mut MuscleArm) {
        let f = real(b, "bundle.tension");
        set(a, "bundle.tension", Value::Real(f), true);
    }
    to_controller(&mut c, &mut b, &mut a);
    to_bundle(&mut c, &mut b, &mut a);
    to_arm(&mut b, &mut a);
    let n = (t_end / h).round() as usize;
    let mut out = Vec::new();
    for k in 0..n {
        if gauss_seidel {
            to_controller(&mut c, &mut b, &mut a);
            c.advance(h).map_err(|e| e.to_string()).unwrap();
            to_arm(&mut b, &mut a);
            a.advance(h).map_err(|e| e.to_string()).unwrap();
            to_bundle(&mut c, &mut b, &mut a);
            b.advance(h).map_err(|e| e.to_string()).unwrap();
        } else {
            c.advance(h).map_err(|e| e.to_string()).unwrap();
            b.advance(h).map_err(|e| e.to_string()).unwrap();
            a.advance(h).map_err(|e| e.to_string()).unwrap();
            to_controller(&mut c, &mut b, &mut a);
            to_bundle(&mut c, &mut b, &mut a);
            to_arm(&mut b, &mut a);
        }
        if (k + 1) % 10 == 0 {
            out.push(real(&mut a, "arm.angle"));
        }
    }
    out
}

fn rms_deg(a: &[f64], b: &[f64]) -> (f64, f64) {
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| (x - y).to_degrees()).collect();
    let rms = (d.iter().map(|x| x * x).sum::<f64>() / d.len() as f64).sqrt();
    (rms, d.iter().fold(0.0f64, |m, x| m.max(x.abs())))
}

#[test]
fn the_three_models_stepped_in_order_repeat_the_single_archive() {
    let (t, h) = (8.0, 1e-3);
    let want = single(t, h);
    let got = system(t, h, true);
    let (rms, max) = rms_deg(&got, &want);
    // only the plant step's rounding differs (its length from the sample instants)
    assert!(
        max < 0.01,
        "Gauss-Seidel: RMS {rms:.5} deg, max {max:.5} deg"
    );
    assert!(
        want.iter().cloned().fold(f64::MIN, f64::max).to_degrees() > 0.0,
        "the load is lifted"
    );
}

#[test]
fn stepped_from_the_previous_values_at_1_ms_the_system_stays_within_half_a_degree() {
    let (t, h) = (8.0, 1e-3);
    let (rms, max) = rms_deg(&system(t, h, false), &single(t, h));
    assert!(
        rms < 0.5,
        "Jacobi at 1 ms: RMS {rms:.4} deg, max {max:.4} deg"
    );
}

#[test]
fn each_token_picks_its_model() {
    let tokens = [
        instantiation_token::<HydraulicMuscleBundle>(),
        instantiation_token::<MuscleArm>(),
        instantiation_token::<RecruitmentController>(),
    ];
    for (s, t) in SERVED.iter().zip(&tokens) {
        assert_eq!(Served::from_token(Some(t)), Some(*s));
        assert_eq!(s.token(), t);
    }
    assert_eq!(
        SERVED.map(|s| s.model_name()),
        [
            "HydraulicMuscleBundle",
            "MuscleArm",
            "RecruitmentController"
        ]
    );
    assert!(tokens[0] != tokens[1] && tokens[1] != tokens[2]);
    assert_eq!(
        Served::from_token(Some("{00000000-0000-0000-0000-000000000000}")),
        None
    );
    assert_eq!(Served::from_token(None), None);
}

#[test]
fn external_commands_are_held_and_the_bundles_own_law_does_not_run() {
    let mut b = HydraulicMuscleBundle::default();
    set(&mut b, "controller.mode", Value::Integer(3), false);
    b.initialize().map_err(|e| e.to_string()).unwrap();
    set(
        &mut b,
        "unit[1].valve_command_input",
        Value::Real(6.0),
        true,
    );
    b.advance(0.05).map_err(|e| e.to_string()).unwrap();
    assert_eq!(real(&mut b, "unit[1].valve_command"), 6.0);
    assert_eq!(real(&mut b, "unit[2].valve_command"), -5.0);
    assert!(
        real(&mut b, "unit[1].pressure") > 1e4,
        "the user's 6 V fills unit 1"
    );
    assert_eq!(real(&mut b, "control.command"), 0.0);
}
