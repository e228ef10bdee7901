//! Cost of one 1 ms `fmi2DoStep` of the default configuration (3 motor units of 2
//! fibers, variable recruitment, PI-P+FF, built-in arm at 4.54 kg, the sec 2.6.1 lift),
//! from a Rust importer loop over the built shared library (loaded with dlopen, as an
//! importer would). Warms up for 2 s of simulated time, saves the FMU state, then times
//! batches of 1000 steps, each from the saved state. Prints figures; asserts nothing.

use std::ffi::{CString, c_void};
use std::time::Instant;

use hydromuscle_fmu::bundle::HydraulicMuscleBundle;
use hydromuscle_fmu::model::FmuModel;
use hydromuscle_fmu::model_description::instantiation_token;
use hydromuscle_fmu::types::*;

type Instantiate = unsafe extern "C" fn(
    fmi2String,
    fmi2Type,
    fmi2String,
    fmi2String,
    *const fmi2CallbackFunctions,
    fmi2Boolean,
    fmi2Boolean,
) -> fmi2Component;
type Setup =
    unsafe extern "C" fn(fmi2Component, fmi2Boolean, f64, f64, fmi2Boolean, f64) -> fmi2Status;
type Unary = unsafe extern "C" fn(fmi2Component) -> fmi2Status;
type DoStep = unsafe extern "C" fn(fmi2Component, f64, f64, fmi2Boolean) -> fmi2Status;
type StateFn = unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status;
type SetState = unsafe extern "C" fn(fmi2Component, fmi2FMUstate) -> fmi2Status;
type Free = unsafe extern "C" fn(fmi2Component);
type GetReal = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *mut fmi2Real,
) -> fmi2Status;
type SetInteger = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *const fmi2Integer,
) -> fmi2Status;

fn main() {
    let exe = std::env::current_exe().unwrap();
    let lib_path = exe
        .parent()
        .unwrap()
        .parent()
        .unwrap()
        .join("libhydromuscle_fmu.so");
    let lib = unsafe { libloading::Library::new(&lib_path) }.expect("dlopen the FMU library");
    unsafe {
        let instantiate: libloading::Symbol<Instantiate> = lib.get(b"fmi2Instantiate").unwrap();
        let setup: libloading::Symbol<Setup> = lib.get(b"fmi2SetupExperiment").unwrap();
        let enter: libloading::Symbol<Unary> = lib.get(b"fmi2EnterInitializationMode").unwrap();
        let exit: libloading::Symbol<Unary> = lib.get(b"fmi2ExitInitializationMode").unwrap();
        let do_step: libloading::Symbol<DoStep> = lib.get(b"fmi2DoStep").unwrap();
        let get_state: libloading::Symbol<StateFn> = lib.get(b"fmi2GetFMUstate").unwrap();
        let set_state: libloading::Symbol<SetState> = lib.get(b"fmi2SetFMUstate").unwrap();
        let free_state: libloading::Symbol<StateFn> = lib.get(b"fmi2FreeFMUstate").unwrap();
        let free: libloading::Symbol<Free> = lib.get(b"fmi2FreeInstance").unwrap();
        let set_integer: libloading::Symbol<SetInteger> = lib.get(b"fmi2SetInteger").unwrap();
        let get_real: libloading::Symbol<GetReal> = lib.get(b"fmi2GetReal").unwrap();
        let cb = fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut::<c_void>(),
        };
        let name = CString::new("bench").unwrap();
        let token = CString::new(instantiation_token::<HydraulicMuscleBundle>()).unwrap();
        let c = instantiate(
            name.as_ptr(),
            FMI2_CO_SIMULATION,
            token.as_ptr(),
            std::ptr::null(),
            &cb,
            0,
            0,
        );
        assert!(!c.is_null());
        // controller.mode = 2: cascaded PI-P + feedforward (the default is PI).
        let mode_vr = HydraulicMuscleBundle::table()
            .by_name("controller.mode")
            .unwrap()
            .vr;
        assert_eq!(set_integer(c, &mode_vr, 1, &2), FMI2_OK);
        assert_eq!(setup(c, 0, 0.0, 0.0, 0, 0.0), FMI2_OK);
        assert_eq!(enter(c), FMI2_OK);
        assert_eq!(exit(c), FMI2_OK);
        let h = 1e-3;
        let warm = 6000; // past the 4 s start-up ramp, into the lift
        for k in 0..warm {
            assert_eq!(do_step(c, k as f64 * h, h, 1), FMI2_OK);
        }
        let mut saved: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(get_state(c, &mut saved), FMI2_OK);
        let batch = 1000;
        let mut per_step = Vec::new();
        let mut failures = 0usize;
        for _ in 0..12 {
            assert_eq!(set_state(c, saved), FMI2_OK);
            let t0 = Instant::now();
            for k in 0..batch {
                let s = do_step(c, (warm + k) as f64 * h, h, 1);
                debug_assert_eq!(s, FMI2_OK);
                failures += (s != FMI2_OK) as usize;
            }
            per_step.push(t0.elapsed().as_secs_f64() / batch as f64);
        }
        assert_eq!(failures, 0, "every timed fmi2DoStep returned fmi2OK");
        per_step.sort_by(|a, b| a.partial_cmp(b).unwrap());
        let median = per_step[per_step.len() / 2];
        println!(
            "fmi2DoStep, 1 ms, 3 units x 2 fibers, variable recruitment, PI-P+FF, built-in arm: median {:.3} us/step (min {:.3}, max {:.3}) over {} batches of {batch} steps from t = {} s; {:.0}x real time",
            median * 1e6,
            per_step[0] * 1e6,
            per_step[per_step.len() - 1] * 1e6,
            per_step.len(),
            warm as f64 * h,
            h / median
        );

        // What an importer pays per communication step to read outputs: fmi2GetReal of
        // the first 10 outputs in one call (the first time after a step computes the
        // outputs of the step, later calls read the table), then of every output.
        let outputs: Vec<u32> = HydraulicMuscleBundle::table()
            .variables()
            .iter()
            .filter(|v| v.causality == hydromuscle_fmu::variables::Causality::Output)
            .filter(|v| matches!(v.ty, hydromuscle_fmu::variables::VarType::Real { .. }))
            .map(|v| v.vr)
            .collect();
        let mut values = vec![0.0; outputs.len()];
        for (label, vrs) in [
            ("10 outputs", &outputs[..10]),
            ("every real output", &outputs[..]),
        ] {
            let calls = 200_000;
            let t0 = Instant::now();
            for _ in 0..calls {
                let s = get_real(c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr());
                debug_assert_eq!(s, FMI2_OK);
                failures += (s != FMI2_OK) as usize;
            }
            let per = t0.elapsed().as_secs_f64() / calls as f64;
            println!(
                "fmi2GetReal of {label} ({} values) in one call: {:.1} ns per call, {:.2} ns per value",
                vrs.len(),
                per * 1e9,
                per * 1e9 / vrs.len() as f64
            );
        }
        // and per step, as a master loop reads them: fmi2DoStep then fmi2GetReal of the 10
        // outputs (the outputs of the new step computed on that call), from the saved state
        let mut with_get = Vec::new();
        for _ in 0..12 {
            assert_eq!(set_state(c, saved), FMI2_OK);
            let t0 = Instant::now();
            for k in 0..batch {
                let s = do_step(c, (warm + k) as f64 * h, h, 1);
                let g = get_real(c, outputs.as_ptr(), 10, values.as_mut_ptr());
                failures += (s != FMI2_OK) as usize + (g != FMI2_OK) as usize;
            }
            with_get.push(t0.elapsed().as_secs_f64() / batch as f64);
        }
        with_get.sort_by(|a, b| a.partial_cmp(b).unwrap());
        println!(
            "fmi2DoStep + fmi2GetReal of 10 outputs per step: median {:.3} us/step (min {:.3}): the read adds {:.3} us (min to min)",
            with_get[with_get.len() / 2] * 1e6,
            with_get[0] * 1e6,
            (with_get[0] - per_step[0]) * 1e6
        );
        assert_eq!(failures, 0, "every fmi2GetReal returned fmi2OK");
        assert_eq!(free_state(c, &mut saved), FMI2_OK);
        free(c);

        // The same run on the bare model (no FMI layer), to split the cost: the same
        // parameters (controller.mode = 2) as the FMU above.
        let mut params = hydromuscle_fmu::bundle::FmuParams::default();
        params.controller.mode = 2;
        let params = params.system_params().unwrap();
        let mut sys = hydromuscle_models::system::System::new(params).unwrap();
        for _ in 0..warm {
            sys.advance(h).unwrap();
        }
        let saved = sys.clone();
        let mut bare = Vec::new();
        let mut counters = Vec::new();
        for _ in 0..12 {
            sys = saved.clone();
            sys.reset_solver_counters();
            let t0 = Instant::now();
            for _ in 0..batch {
                sys.advance(h).unwrap();
            }
            bare.push(t0.elapsed().as_secs_f64() / batch as f64);
            counters.push(sys.solver_counters());
        }
        bare.sort_by(|a, b| a.partial_cmp(b).unwrap());
        let m = bare[bare.len() / 2];
        println!(
            "the bare System::advance (models crate linked into this benchmark, no FMI layer): median {:.3} us/step",
            m * 1e6
        );
        // every batch simulates the same second: the counters of one batch
        let c = counters[0];
        let per = |x: u64| x as f64 / c.steps.max(1) as f64;
        println!(
            "implicit solves per 1 ms step: {:.2} internal steps, {:.2} rail Newton iterations, {:.2} unit solves, {:.2} unit residual evaluations ({:.2} per unit solve)",
            per(c.internal_steps),
            per(c.rail_iterations),
            per(c.unit_solves),
            per(c.unit_evaluations),
            c.unit_evaluations as f64 / c.unit_solves.max(1) as f64
        );
    }
}
