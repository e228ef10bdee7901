//! `controller.mode` = 4: the MPC that plans the recruitment shifts (beyond the thesis)
//! in the FMU: its parameters reach the models' law, the built-in arm lifts under it, and bad
//! weights, horizon, steps, rate and load estimate are errors naming the FMU parameter.

use hydromuscle_fmu::bundle::FmuParams;
use hydromuscle_models::control::ControllerParams;
use hydromuscle_models::system::System;

/// `p` edited by `edit`.
fn with(mut p: FmuParams, edit: impl FnOnce(&mut FmuParams)) -> FmuParams {
    edit(&mut p);
    p
}

fn mpc() -> FmuParams {
    with(FmuParams::default(), |q| {
        q.controller.mode = 4;
    })
}

#[test]
fn mode_4_is_the_mpc_with_the_fmu_parameters_and_it_lifts_the_arm() {
    let p = with(mpc(), |q| {
        q.mpc.energy_weight = 2e-5;
        q.mpc.horizon = 0.5;
        q.mpc.steps = 10;
        q.mpc.load_factor = 1.1;
    });
    let sp = p.system_params().unwrap();
    let ControllerParams::Mpc(m) = &sp.controller else {
        panic!("mode 4 is not the MPC: {:?}", sp.controller.name());
    };
    assert_eq!((m.energy_weight, m.horizon, m.steps), (2e-5, 0.5, 10));
    assert!((m.model.load_mass - 1.1 * p.arm.load_mass).abs() < 1e-12);
    // the arm's own moment is known to the model by default, 0 with
    // controller.mpc.arm_weight_known off
    assert!((m.model.arm_weight_torque - sp.arm.arm_moment()).abs() < 1e-12);
    assert!(m.model.arm_weight_torque > 0.0);
    let unknown = with(mpc(), |q| {
        q.mpc.arm_weight_known = false;
    });
    let ControllerParams::Mpc(u) = unknown.system_params().unwrap().controller else {
        panic!("mode 4 is not the MPC");
    };
    assert_eq!(u.model.arm_weight_torque, 0.0);
    let mut s = System::new(sp).unwrap();
    let start = s.outputs().angle;
    s.advance(6.0).unwrap();
    let o = s.outputs();
    assert!(
        o.angle > start + 0.2,
        "lifted from {start} to {} rad",
        o.angle
    );
    assert!((o.reference_angle - o.angle).abs() < 0.05, "tracks: {o:?}");
}

#[test]
fn bad_mpc_parameters_are_errors_naming_the_fmu_parameter() {
    let bad = |p: FmuParams| p.system_params().unwrap_err().to_string();
    let cases = [
        (
            "controller.mpc.energy_weight",
            with(mpc(), |q| {
                q.mpc.energy_weight = -1.0;
            }),
        ),
        (
            "controller.mpc.shift_weight",
            with(mpc(), |q| {
                q.mpc.shift_weight = f64::NAN;
            }),
        ),
        (
            "controller.mpc.horizon",
            with(mpc(), |q| {
                q.mpc.horizon = 0.0;
            }),
        ),
        (
            "controller.mpc.steps",
            with(mpc(), |q| {
                q.mpc.steps = 1;
            }),
        ),
        (
            "controller.mpc.steps",
            with(mpc(), |q| {
                q.mpc.steps = -3;
            }),
        ),
        (
            "controller.mpc.period",
            with(mpc(), |q| {
                q.mpc.period = 0.5;
            }),
        ),
        (
            "controller.mpc.load_factor",
            with(mpc(), |q| {
                q.mpc.load_factor = 0.0;
            }),
        ),
        (
            "controller.mode",
            with(mpc(), |q| {
                q.controller.mode = 7;
            }),
        ),
    ];
    for (name, p) in cases {
        let e = bad(p);
        assert!(e.contains(name), "{name}: {e}");
    }
}
