//! Lifecycle, error paths, FMU state and threads, through the exported C functions
//! (in-process: the same code the shared library exports).

mod common;

use std::ffi::CString;

use common::*;
use hydromuscle_fmu::bundle::HydraulicMuscleBundle;
use hydromuscle_fmu::fmi2::*;
use hydromuscle_fmu::fmi3::*;
use hydromuscle_fmu::model::FmuModel;
use hydromuscle_fmu::model_description::instantiation_token;
use hydromuscle_fmu::types::*;
use hydromuscle_fmu::*;

const H: f64 = 1e-3;

fn run_steps(f: &mut Fmu3, from: usize, n: usize) {
    for k in from..from + n {
        assert_eq!(f.step(k as f64 * H, H), FMI3_OK, "{:?}", f.messages());
    }
}

#[test]
fn full_lifecycle_with_terminate_and_reset() {
    let mut f = Fmu3::new("life");
    f.init();
    run_steps(&mut f, 0, 50);
    let first = f.output_bits();
    assert_eq!(unsafe { fmi3Terminate(f.c) }, FMI3_OK);
    assert_eq!(f.step(0.05, H), FMI3_ERROR, "no step after terminate");
    assert!(
        f.last_error().contains("fmi3DoStep") && f.last_error().contains("Terminated"),
        "{}",
        f.last_error()
    );
    assert_eq!(unsafe { fmi3Reset(f.c) }, FMI3_OK);
    f.init();
    run_steps(&mut f, 0, 50);
    assert_eq!(f.output_bits(), first, "reset gives the same run again");
    assert!(
        f.messages().iter().any(|m| m.contains("initialised")),
        "events are logged: {:?}",
        f.messages()
    );
}

#[test]
fn environment_pointer_is_passed_back_to_the_logger() {
    // `log3` dereferences the environment pointer as the test's log: a message arriving
    // there proves the FMU passed it back unchanged.
    let mut f = Fmu3::new("env");
    let vr = 1_000_000;
    let mut x = 0.0;
    f.init();
    assert_eq!(
        unsafe { fmi3GetFloat64(f.c, &vr, 1, &mut x, 1) },
        FMI3_ERROR
    );
    let log = f.log.lock().unwrap();
    assert!(
        log.iter().any(|(s, c, m)| *s == FMI3_ERROR
            && c == "logStatusError"
            && m.contains("unknown value reference 1000000")),
        "{log:?}"
    );
}

#[test]
fn wrong_instantiation_token_is_refused_with_a_message() {
    let log = Fmu3::with_token("tok", "{00000000-0000-0000-0000-000000000000}")
        .err()
        .expect("refused");
    let log = log.lock().unwrap();
    assert!(
        log.iter().any(|(_, _, m)| m.contains("instantiationToken")),
        "{log:?}"
    );
}

#[test]
fn wrong_call_order_is_an_error_and_the_instance_stays_usable() {
    let mut f = Fmu3::new("order");
    assert_eq!(f.step(0.0, H), FMI3_ERROR);
    assert!(
        f.last_error()
            .contains("fmi3DoStep: not allowed in state Instantiated"),
        "{}",
        f.last_error()
    );
    assert_eq!(unsafe { fmi3ExitInitializationMode(f.c) }, FMI3_ERROR);
    assert!(
        f.last_error().contains("fmi3ExitInitializationMode"),
        "{}",
        f.last_error()
    );
    f.init();
    assert_eq!(
        unsafe { fmi3EnterInitializationMode(f.c, false, 0.0, 0.0, false, 0.0) },
        FMI3_ERROR
    );
    run_steps(&mut f, 0, 10);
}

#[test]
fn bad_step_sizes_and_communication_points_are_rejected_by_name() {
    let mut f = Fmu3::new("steps");
    f.init();
    for h in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        assert_eq!(f.step(0.0, h), FMI3_ERROR, "h = {h}");
        assert!(
            f.last_error().contains("communicationStepSize"),
            "{}",
            f.last_error()
        );
    }
    assert_eq!(f.step(0.5, H), FMI3_ERROR);
    assert!(
        f.last_error()
            .contains("currentCommunicationPoint = 0.5 does not match the instance time 0"),
        "{}",
        f.last_error()
    );
    // Still usable, with a variable step size.
    assert_eq!(f.step(0.0, 1e-3), FMI3_OK);
    assert_eq!(f.step(1e-3, 2.5e-3), FMI3_OK);
    assert_eq!(f.step(3.5e-3, 0.5e-3), FMI3_OK);
}

#[test]
fn non_finite_values_are_rejected_naming_the_variable() {
    let mut f = Fmu3::new("nan");
    let input = real_input();
    let param = fixed_real_with_min();
    for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(f.set_real(param.vr, x), FMI3_ERROR);
        assert!(f.last_error().contains(&param.name), "{}", f.last_error());
    }
    f.init();
    let before = f.real(input.vr);
    assert_eq!(f.set_real(input.vr, f64::NAN), FMI3_ERROR);
    assert!(
        f.last_error().contains(&input.name) && f.last_error().contains("not finite"),
        "{}",
        f.last_error()
    );
    assert_eq!(
        f.real(input.vr).to_bits(),
        before.to_bits(),
        "rejected value not stored"
    );
    run_steps(&mut f, 0, 5);
}

#[test]
fn out_of_range_parameters_are_rejected_naming_the_variable() {
    let mut f = Fmu3::new("range");
    let p = fixed_real_with_min();
    let below = p.min.unwrap() - 1.0_f64.max(p.min.unwrap().abs());
    assert_eq!(f.set_real(p.vr, below), FMI3_ERROR);
    assert!(
        f.last_error().contains(&p.name) && f.last_error().contains("minimum"),
        "{}",
        f.last_error()
    );
    f.init();
}

#[test]
fn fixed_parameter_cannot_be_set_after_initialisation() {
    let mut f = Fmu3::new("fixed");
    let p = fixed_real_with_min();
    let start = match p.start {
        Some(hydromuscle_fmu::variables::Value::Real(x)) => x,
        _ => unreachable!(),
    };
    assert_eq!(f.set_real(p.vr, start), FMI3_OK, "{}", f.last_error());
    f.init();
    assert_eq!(f.set_real(p.vr, start), FMI3_ERROR);
    assert!(
        f.last_error().contains(&p.name) && f.last_error().contains("fixed"),
        "{}",
        f.last_error()
    );
    run_steps(&mut f, 0, 5);
}

#[test]
fn outputs_cannot_be_set_and_types_must_match() {
    let mut f = Fmu3::new("types");
    f.init();
    let out = real_output();
    assert_eq!(f.set_real(out.vr, 1.0), FMI3_ERROR);
    assert!(f.last_error().contains(&out.name), "{}", f.last_error());
    let mut i = 0;
    assert_eq!(
        unsafe { fmi3GetInt32(f.c, &out.vr, 1, &mut i, 1) },
        FMI3_ERROR
    );
    assert!(
        f.last_error().contains(&out.name) && f.last_error().contains("not Integer"),
        "{}",
        f.last_error()
    );
    let mut x = 0.0f32;
    assert_eq!(
        unsafe { fmi3GetFloat32(f.c, &out.vr, 1, &mut x, 1) },
        FMI3_ERROR
    );
    assert!(
        f.last_error().contains("no Float32 variables"),
        "{}",
        f.last_error()
    );
    // nValues must match.
    let mut xs = [0.0; 2];
    assert_eq!(
        unsafe { fmi3GetFloat64(f.c, &out.vr, 1, xs.as_mut_ptr(), 2) },
        FMI3_ERROR
    );
    run_steps(&mut f, 0, 3);
}

#[test]
fn null_pointers_are_errors_not_crashes() {
    let mut f = Fmu3::new("null");
    f.init();
    let vr = real_output().vr;
    let mut x = 0.0;
    unsafe {
        assert_eq!(
            fmi3GetFloat64(std::ptr::null_mut(), &vr, 1, &mut x, 1),
            FMI3_ERROR
        );
        assert_eq!(
            fmi3GetFloat64(f.c, std::ptr::null(), 1, &mut x, 1),
            FMI3_ERROR
        );
        assert_eq!(
            fmi3GetFloat64(f.c, &vr, 1, std::ptr::null_mut(), 1),
            FMI3_ERROR
        );
        assert!(
            f.last_error().contains("`values` is a null pointer"),
            "{}",
            f.last_error()
        );
        assert_eq!(
            fmi3GetFloat64(f.c, std::ptr::null(), 0, std::ptr::null_mut(), 0),
            FMI3_OK,
            "empty request"
        );
        assert_eq!(fmi3SetFloat64(f.c, std::ptr::null(), 1, &x, 1), FMI3_ERROR);
        assert_eq!(fmi3GetFMUState(f.c, std::ptr::null_mut()), FMI3_ERROR);
        assert_eq!(fmi3SetFMUState(f.c, std::ptr::null_mut()), FMI3_ERROR);
        assert_eq!(
            fmi3DoStep(
                f.c,
                0.0,
                H,
                true,
                std::ptr::null_mut(),
                std::ptr::null_mut(),
                std::ptr::null_mut(),
                std::ptr::null_mut()
            ),
            FMI3_ERROR
        );
        assert_eq!(
            fmi3DoStep(
                std::ptr::null_mut(),
                0.0,
                H,
                true,
                std::ptr::null_mut(),
                std::ptr::null_mut(),
                std::ptr::null_mut(),
                std::ptr::null_mut()
            ),
            FMI3_ERROR
        );
        fmi3FreeInstance(std::ptr::null_mut());
        assert!(
            fmi3InstantiateCoSimulation(
                std::ptr::null(),
                std::ptr::null(),
                std::ptr::null(),
                false,
                false,
                false,
                false,
                std::ptr::null(),
                0,
                std::ptr::null_mut(),
                None,
                None
            )
            .is_null()
        );
    }
    run_steps(&mut f, 0, 3);
}

#[test]
fn unsupported_functions_log_and_fail() {
    let mut f = Fmu3::new("unsupported");
    f.init();
    unsafe {
        assert_eq!(fmi3EnterEventMode(f.c), FMI3_ERROR);
        assert!(
            f.last_error().contains("fmi3EnterEventMode"),
            "{}",
            f.last_error()
        );
        assert_eq!(fmi3EnterConfigurationMode(f.c), FMI3_ERROR);
        assert!(
            fmi3InstantiateModelExchange(
                std::ptr::null(),
                std::ptr::null(),
                std::ptr::null(),
                false,
                false,
                std::ptr::null_mut(),
                None
            )
            .is_null()
        );
    }
    run_steps(&mut f, 0, 3);
}

#[test]
fn unknown_log_category_is_an_error() {
    let mut f = Fmu3::new("cats");
    let good = CString::new("logVerbose").unwrap();
    let bad = CString::new("logNonsense").unwrap();
    unsafe {
        assert_eq!(fmi3SetDebugLogging(f.c, true, 1, &good.as_ptr()), FMI3_OK);
        assert_eq!(fmi3SetDebugLogging(f.c, true, 1, &bad.as_ptr()), FMI3_ERROR);
    }
    assert!(f.last_error().contains("logNonsense"), "{}", f.last_error());
    f.init();
    assert!(
        f.log
            .lock()
            .unwrap()
            .iter()
            .any(|(_, c, _)| c == "logVerbose"),
        "verbose now on"
    );
}

#[test]
fn restoring_a_state_and_redoing_steps_is_bit_identical() {
    let mut f = Fmu3::new("state");
    f.init();
    run_steps(&mut f, 0, 200);
    let mut s: fmi3FMUState = std::ptr::null_mut();
    assert_eq!(unsafe { fmi3GetFMUState(f.c, &mut s) }, FMI3_OK);
    run_steps(&mut f, 200, 300);
    let after = f.output_bits();
    assert_eq!(unsafe { fmi3SetFMUState(f.c, s) }, FMI3_OK);
    run_steps(&mut f, 200, 300);
    assert_eq!(f.output_bits(), after);

    // Serialize, deserialize into a fresh instance, redo.
    let mut size = 0;
    assert_eq!(
        unsafe { fmi3SerializedFMUStateSize(f.c, s, &mut size) },
        FMI3_OK
    );
    let mut bytes = vec![0u8; size];
    assert_eq!(
        unsafe { fmi3SerializeFMUState(f.c, s, bytes.as_mut_ptr(), size) },
        FMI3_OK
    );
    assert_eq!(
        unsafe { fmi3SerializeFMUState(f.c, s, bytes.as_mut_ptr(), size - 1) },
        FMI3_ERROR,
        "wrong size"
    );
    let mut g = Fmu3::new("state2");
    let mut s2: fmi3FMUState = std::ptr::null_mut();
    assert_eq!(
        unsafe { fmi3DeserializeFMUState(g.c, bytes.as_ptr(), size, &mut s2) },
        FMI3_OK,
        "{}",
        g.last_error()
    );
    assert_eq!(
        unsafe { fmi3SetFMUState(g.c, s2) },
        FMI3_OK,
        "{}",
        g.last_error()
    );
    run_steps(&mut g, 200, 300);
    assert_eq!(g.output_bits(), after);
    // Garbage is refused.
    let mut s3: fmi3FMUState = std::ptr::null_mut();
    assert_eq!(
        unsafe { fmi3DeserializeFMUState(g.c, bytes.as_ptr(), size / 2, &mut s3) },
        FMI3_ERROR
    );
    assert!(s3.is_null());
    // Overwriting an existing state in place, then freeing.
    assert_eq!(unsafe { fmi3GetFMUState(f.c, &mut s) }, FMI3_OK);
    assert_eq!(unsafe { fmi3FreeFMUState(f.c, &mut s) }, FMI3_OK);
    assert!(s.is_null());
    assert_eq!(unsafe { fmi3FreeFMUState(g.c, &mut s2) }, FMI3_OK);
}

fn sequential_run(name: &str, steps: usize) -> Vec<u64> {
    let mut f = Fmu3::new(name);
    f.init();
    run_steps(&mut f, 0, steps);
    f.output_bits()
}

#[test]
fn instances_on_separate_threads_give_the_sequential_results() {
    const N: usize = 4;
    const STEPS: usize = 500;
    let seq: Vec<Vec<u64>> = (0..N)
        .map(|i| sequential_run(&format!("seq{i}"), STEPS + 100 * i))
        .collect();
    let par: Vec<Vec<u64>> = std::thread::scope(|sc| {
        let hs: Vec<_> = (0..N)
            .map(|i| sc.spawn(move || sequential_run(&format!("par{i}"), STEPS + 100 * i)))
            .collect();
        hs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(seq, par);
}

// --- FMI 2 ---

#[test]
fn fmi2_lifecycle_logging_state_and_errors() {
    let log: Log2 = Default::default();
    let cb = fmi2_callbacks(&log);
    let name = CString::new("two").unwrap();
    let token = CString::new(instantiation_token::<HydraulicMuscleBundle>()).unwrap();
    let bad = CString::new("{bad}").unwrap();
    unsafe {
        assert!(
            fmi2Instantiate(
                name.as_ptr(),
                FMI2_CO_SIMULATION,
                bad.as_ptr(),
                std::ptr::null(),
                &cb,
                0,
                1
            )
            .is_null()
        );
        assert!(
            log.lock()
                .unwrap()
                .iter()
                .any(|(_, n, _, m)| n == "two" && m.contains("fmuGUID"))
        );
        assert!(
            fmi2Instantiate(
                name.as_ptr(),
                0,
                token.as_ptr(),
                std::ptr::null(),
                &cb,
                0,
                1
            )
            .is_null(),
            "model exchange refused"
        );
        let c = fmi2Instantiate(
            name.as_ptr(),
            FMI2_CO_SIMULATION,
            token.as_ptr(),
            std::ptr::null(),
            &cb,
            0,
            1,
        );
        assert!(!c.is_null());
        assert_eq!(fmi2DoStep(c, 0.0, H, 1), FMI2_ERROR);
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 5.0), FMI2_OK);
        assert_eq!(fmi2EnterInitializationMode(c), FMI2_OK);
        assert_eq!(fmi2ExitInitializationMode(c), FMI2_OK);
        for k in 0..100 {
            assert_eq!(fmi2DoStep(c, k as f64 * H, H, 1), FMI2_OK);
        }
        let mut t = 0.0;
        assert_eq!(
            fmi2GetRealStatus(c, FMI2_LAST_SUCCESSFUL_TIME, &mut t),
            FMI2_OK
        );
        assert!((t - 0.1).abs() < 1e-12);
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut st), FMI2_OK);
        let vr = real_output().vr;
        for k in 100..200 {
            assert_eq!(fmi2DoStep(c, k as f64 * H, H, 1), FMI2_OK);
        }
        let (mut a, mut b) = (0.0, 0.0);
        assert_eq!(fmi2GetReal(c, &vr, 1, &mut a), FMI2_OK);
        assert_eq!(fmi2SetFMUstate(c, st), FMI2_OK);
        for k in 100..200 {
            assert_eq!(fmi2DoStep(c, k as f64 * H, H, 1), FMI2_OK);
        }
        assert_eq!(fmi2GetReal(c, &vr, 1, &mut b), FMI2_OK);
        assert_eq!(a.to_bits(), b.to_bits());
        let mut size = 0;
        assert_eq!(fmi2SerializedFMUstateSize(c, st, &mut size), FMI2_OK);
        let mut bytes = vec![0 as fmi2Byte; size];
        assert_eq!(
            fmi2SerializeFMUstate(c, st, bytes.as_mut_ptr(), size),
            FMI2_OK
        );
        let mut st2: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(c, bytes.as_ptr(), size, &mut st2),
            FMI2_OK
        );
        assert_eq!(fmi2FreeFMUstate(c, &mut st), FMI2_OK);
        assert_eq!(fmi2FreeFMUstate(c, &mut st2), FMI2_OK);
        let unknown = 999_999;
        assert_eq!(fmi2GetReal(c, &unknown, 1, &mut a), FMI2_ERROR);
        assert!(
            log.lock()
                .unwrap()
                .iter()
                .any(|(s, _, c, m)| *s == FMI2_ERROR
                    && c == "logStatusError"
                    && m.contains("fmi2GetReal: unknown value reference 999999"))
        );
        assert_eq!(
            fmi2GetDirectionalDerivative(c, &vr, 1, &vr, 1, &a, &mut b),
            FMI2_ERROR
        );
        assert_eq!(fmi2Terminate(c), FMI2_OK);
        let mut term = 0;
        assert_eq!(fmi2GetBooleanStatus(c, FMI2_TERMINATED, &mut term), FMI2_OK);
        assert_eq!(term, 1);
        assert_eq!(s(fmi2GetVersion()), "2.0");
        assert_eq!(s(fmi2GetTypesPlatform()), "default");
        assert_eq!(s(fmi3GetVersion()), "3.0");
        fmi2FreeInstance(c);
    }
    assert!(
        log.lock()
            .unwrap()
            .iter()
            .any(|(_, _, c, m)| c == "logEvents" && m.contains("terminated"))
    );
}

#[test]
fn model_description_and_token_come_from_one_table() {
    let t = HydraulicMuscleBundle::table();
    let x2 = package::model_description::<HydraulicMuscleBundle>(types::FmiVersion::Fmi2);
    let x3 = package::model_description::<HydraulicMuscleBundle>(types::FmiVersion::Fmi3);
    let token = instantiation_token::<HydraulicMuscleBundle>();
    assert!(x2.contains(&format!("guid=\"{token}\"")));
    assert!(x3.contains(&format!("instantiationToken=\"{token}\"")));
    for v in t.variables() {
        let needle = format!("name=\"{}\" valueReference=\"{}\"", v.name, v.vr);
        assert!(x3.contains(&needle), "{needle} in FMI 3");
        if v.causality != variables::Causality::Independent {
            assert!(x2.contains(&needle), "{needle} in FMI 2");
        }
        assert!(!v.description.is_empty(), "{} has a description", v.name);
    }
    // FMI 3: no unit attribute on <Float64> itself (the fmi crate's parser rejects it).
    assert!(
        x3.lines()
            .filter(|l| l.trim_start().starts_with("<Float64 "))
            .all(|l| !l.contains(" unit="))
    );
}

/// Regression: importers compute the same 1 ms grid with different last bits (fmpy:
/// `t_(k+1) - t_k`; libcosim: integer ns; constant `h`); the model's iterative solves
/// amplified those bits into different recruitment timing until the FMU's clock moved to
/// integer nanoseconds.
#[test]
fn communication_grid_rounding_does_not_change_results() {
    let mut a = Fmu3::new("const");
    let mut b = Fmu3::new("diff");
    a.init();
    b.init();
    for k in 0..3000 {
        let t = k as f64 * H;
        assert_eq!(a.step(t, H), FMI3_OK);
        let (t0, t1) = (k as f64 * 1e-3, (k + 1) as f64 * 1e-3);
        assert_eq!(b.step(t0, t1 - t0), FMI3_OK);
    }
    assert_eq!(a.output_bits(), b.output_bits());
    // Steps below the model's minimum (and so below the 1 ns clock resolution) are
    // refused by name.
    assert_eq!(a.step(3.0, 1e-10), FMI3_ERROR);
    assert!(
        a.last_error().contains("below the model's minimum step"),
        "{}",
        a.last_error()
    );
}

fn vr(name: &str) -> u32 {
    HydraulicMuscleBundle::table()
        .by_name(name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr
}

#[test]
fn tunable_reference_takes_effect_while_stepping() {
    let mut a = Fmu3::new("tune-a");
    let mut b = Fmu3::new("tune-b");
    a.init();
    b.init();
    run_steps(&mut a, 0, 500);
    run_steps(&mut b, 0, 500);
    assert_eq!(
        b.set_real(vr("reference.sine.amplitude"), 0.0),
        FMI3_OK,
        "{}",
        b.last_error()
    );
    assert_eq!(
        b.set_real(vr("reference.sine.offset"), (-20.0f64).to_radians()),
        FMI3_OK
    );
    assert_eq!(
        b.set_real(vr("controller.level[1].outer.kp"), 2.0e6),
        FMI3_OK
    );
    assert_eq!(b.set_real(vr("reference.startup_ramp"), 0.0), FMI3_OK);
    run_steps(&mut a, 500, 10);
    run_steps(&mut b, 500, 10);
    let ra = a.real(vr("reference.angle"));
    let rb = b.real(vr("reference.angle"));
    assert!(
        (rb - (-20.0f64).to_radians()).abs() < 1e-12,
        "new constant reference: {rb}"
    );
    assert!(
        (ra - rb).abs() > 1e-3,
        "the untouched instance still follows the sine: {ra}"
    );
    // A fixed parameter is refused while stepping, naming it.
    assert_eq!(b.set_real(vr("arm.load_mass"), 2.27), FMI3_ERROR);
    assert!(
        b.last_error().contains("arm.load_mass"),
        "{}",
        b.last_error()
    );
}

#[test]
fn invalid_parameter_combination_is_reported_at_initialisation_by_name() {
    let mut f = Fmu3::new("combo");
    // 6 units x 3 fibers = 18 > 12 fibers the FMU has variables for.
    assert_eq!(f.set_int(vr("bundle.units"), 6), FMI3_OK);
    assert_eq!(f.set_int(vr("bundle.fibers_per_unit"), 3), FMI3_OK);
    unsafe {
        assert_eq!(
            fmi3EnterInitializationMode(f.c, false, 0.0, 0.0, false, 0.0),
            FMI3_OK
        );
        assert_eq!(fmi3ExitInitializationMode(f.c), FMI3_ERROR);
    }
    assert!(
        f.last_error().contains("bundle.fibers_per_unit"),
        "{}",
        f.last_error()
    );
    // Fix it and carry on: the instance stayed usable.
    assert_eq!(f.set_int(vr("bundle.fibers_per_unit"), 2), FMI3_OK);
    assert_eq!(
        unsafe { fmi3ExitInitializationMode(f.c) },
        FMI3_OK,
        "{}",
        f.last_error()
    );
    run_steps(&mut f, 0, 20);
    // Fibers beyond the configured 12 read 0; fiber 12 exists (6 x 2).
    assert!(f.real(vr("fiber[12].own_length")) > 0.0);
}

#[test]
fn model_error_during_a_step_needs_reset() {
    let mut f = Fmu3::new("model-error");
    assert_eq!(f.set_int(vr("plant.mode"), 0), FMI3_OK);
    let p = vr("plant.external_chords");
    assert_eq!(unsafe { fmi3SetBoolean(f.c, &p, 1, &true, 1) }, FMI3_OK);
    f.init();
    run_steps(&mut f, 0, 10);
    // A chord of 1 m (inside the declared range, the longest fiber's twice) cannot be
    // reached by a 17.78 cm fiber.
    assert_eq!(f.set_real(vr("fiber[1].chord_input"), 1.0), FMI3_OK);
    assert_eq!(f.step(0.01, H), FMI3_ERROR);
    let e = f.last_error();
    assert!(
        e.contains("fiber[1].chord_input") && e.contains("needs Reset"),
        "{e}"
    );
    assert!(f.real(vr("arm.angle")).is_finite(), "getters still work");
    assert_eq!(f.step(0.01, H), FMI3_ERROR, "no step in the error state");
    assert_eq!(unsafe { fmi3Reset(f.c) }, FMI3_OK);
    f.init();
    run_steps(&mut f, 0, 10);
}
