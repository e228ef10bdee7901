//! FMI 3.0 exports: co-simulation functions hand-written here; the other 51 functions of
//! `fmi3Functions.h` are in `fmi3_unsupported.rs` (log and return `fmi3Error`).

#![allow(non_snake_case)]
#![allow(clippy::missing_safety_doc)]

use std::ffi::c_char;
use std::panic::{AssertUnwindSafe, catch_unwind};

use crate::instance::{FmiResult, Instance, Logger, c_str, mask, slice, slice_mut, with_instance};
use crate::model::HmbModel;
use crate::model_description::{FmiVersion, instantiation_token};
use crate::state::{self, Snapshot};
use crate::types::*;
use crate::variables::{Value, VarType};

fn null(inst: &mut Instance, call: &str, what: &str) -> FmiResult {
    inst.fail(call, format!("`{what}` is a null pointer"))
}

fn count(inst: &mut Instance, call: &str, nvr: usize, n_values: usize) -> FmiResult {
    if nvr != n_values {
        return inst.fail(call, format!("nValues = {n_values} must equal nValueReferences = {nvr}: every variable is a scalar"));
    }
    Ok(())
}

/// Shared body of `fmi3GetFloat64` / `Int32` / `Boolean`: checks the counts and the
/// pointers (naming the null one), then lets `get` fill `values`.
unsafe fn get_scalars<T>(
    instance: fmi3Instance,
    call: &'static str,
    vrs: *const fmi3ValueReference,
    nvr: usize,
    values: *mut T,
    n_values: usize,
    get: impl FnOnce(&mut Instance, &[fmi3ValueReference], &mut [T]) -> FmiResult,
) -> fmi3Status {
    unsafe {
        with_instance(instance, call, |inst| {
            count(inst, call, nvr, n_values)?;
            let Some(vrs) = slice(vrs, nvr) else {
                return null(inst, call, "valueReferences");
            };
            let Some(out) = slice_mut(values, n_values) else {
                return null(inst, call, "values");
            };
            get(inst, vrs, out)
        })
    }
}

/// Shared body of `fmi3SetFloat64` / `Int32` / `Boolean`: checks the counts and the
/// pointers (naming the null one), then sets each value converted by `to_value`.
unsafe fn set_scalars<T: Copy>(
    instance: fmi3Instance,
    call: &'static str,
    vrs: *const fmi3ValueReference,
    nvr: usize,
    values: *const T,
    n_values: usize,
    to_value: impl Fn(T) -> Value,
) -> fmi3Status {
    unsafe {
        with_instance(instance, call, |inst| {
            count(inst, call, nvr, n_values)?;
            let Some(vrs) = slice(vrs, nvr) else {
                return null(inst, call, "valueReferences");
            };
            let Some(vals) = slice(values, n_values) else {
                return null(inst, call, "values");
            };
            inst.set_values(call, vrs, vals.iter().map(|&x| to_value(x)))
        })
    }
}

/// Logs that `call` is not supported and returns `fmi3Error`.
pub(crate) fn unsupported(instance: fmi3Instance, call: &'static str) -> fmi3Status {
    unsafe {
        with_instance(instance, call, |inst| {
            inst.fail(call, "not supported by this co-simulation FMU")
        })
    }
}

/// Getter/setter of a type the model has no variables of: OK for an empty list, an error
/// naming the value reference otherwise.
pub(crate) unsafe fn no_such_type(
    instance: fmi3Instance,
    call: &'static str,
    vrs: *const fmi3ValueReference,
    nvr: usize,
    ty: &str,
) -> fmi3Status {
    unsafe {
        with_instance(instance, call, |inst| {
            let Some(vrs) = slice(vrs, nvr) else {
                return null(inst, call, "valueReferences");
            };
            match vrs.first() {
                None => Ok(()),
                Some(&vr) => {
                    let what = match inst.table().get(vr) {
                        Some(v) => format!(
                            "`{}` (vr {vr}) is {}",
                            v.name,
                            match v.ty {
                                VarType::Real { .. } => "Float64",
                                VarType::Integer => "Int32",
                                VarType::Boolean => "Boolean",
                            }
                        ),
                        None => format!("value reference {vr} is unknown"),
                    };
                    inst.fail(call, format!("the model has no {ty} variables: {what}"))
                }
            }
        })
    }
}

/// `fmi3GetVersion`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// `fmi3SetDebugLogging`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: fmi3Instance,
    loggingOn: fmi3Boolean,
    nCategories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    unsafe {
        with_instance(instance, "fmi3SetDebugLogging", |inst| {
            let Some(cats) = slice(categories, nCategories) else {
                return null(inst, "fmi3SetDebugLogging", "categories");
            };
            let mut names = Vec::with_capacity(cats.len());
            for &p in cats {
                match c_str(p) {
                    Some(s) => names.push(s),
                    None => return null(inst, "fmi3SetDebugLogging", "categories[i]"),
                }
            }
            inst.set_debug_logging(loggingOn, &names)
        })
    }
}

fn log_refusal(call: &str, logger: Logger, message: &str) {
    let mut inst = Instance::new(call, FmiVersion::Fmi3, logger, true);
    let _ = inst.fail::<()>(call, message);
}

/// `fmi3InstantiateModelExchange`: not supported (co-simulation only); returns null.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    _instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
) -> fmi3Instance {
    let _ = catch_unwind(|| {
        log_refusal(
            "fmi3InstantiateModelExchange",
            Logger::Fmi3(logMessage, instanceEnvironment),
            "this FMU supports co-simulation only",
        )
    });
    std::ptr::null_mut()
}

/// `fmi3InstantiateScheduledExecution`: not supported (co-simulation only); returns null.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    _instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _clockUpdate: fmi3ClockUpdateCallback,
    _lockPreemption: fmi3LockPreemptionCallback,
    _unlockPreemption: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    let _ = catch_unwind(|| {
        log_refusal(
            "fmi3InstantiateScheduledExecution",
            Logger::Fmi3(logMessage, instanceEnvironment),
            "this FMU supports co-simulation only",
        )
    });
    std::ptr::null_mut()
}

/// `fmi3InstantiateCoSimulation`: checks the instantiation token; event mode and
/// intermediate updates are not used by this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    eventModeUsed: fmi3Boolean,
    _earlyReturnAllowed: fmi3Boolean,
    _requiredIntermediateVariables: *const fmi3ValueReference,
    nRequiredIntermediateVariables: usize,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _intermediateUpdate: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    let r = catch_unwind(AssertUnwindSafe(|| unsafe {
        let name = c_str(instanceName);
        let mut inst = Box::new(Instance::new(
            name.as_deref().unwrap_or("?"),
            FmiVersion::Fmi3,
            Logger::Fmi3(logMessage, instanceEnvironment),
            loggingOn,
        ));
        let call = "fmi3InstantiateCoSimulation";
        if name.as_deref().is_none_or(|n| n.trim().is_empty()) {
            let _ = inst.fail::<()>(call, "instanceName must be a non-empty string");
            return std::ptr::null_mut();
        }
        let token = instantiation_token(HmbModel::table());
        match c_str(instantiationToken) {
            Some(t) if t == token => {}
            t => {
                let _ = inst.fail::<()>(
                    call,
                    format!("instantiationToken {t:?} does not match this binary's {token}"),
                );
                return std::ptr::null_mut();
            }
        }
        if eventModeUsed {
            let _ = inst.fail::<()>(
                call,
                "eventModeUsed = true, but the FMU has no event mode (hasEventMode=\"false\")",
            );
            return std::ptr::null_mut();
        }
        if nRequiredIntermediateVariables > 0 {
            let _ = inst.fail::<()>(call, "intermediate variables are not provided");
            return std::ptr::null_mut();
        }
        Box::into_raw(inst) as fmi3Instance
    }));
    r.unwrap_or(std::ptr::null_mut())
}

/// `fmi3FreeInstance`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    if !instance.is_null() {
        let _ = catch_unwind(|| drop(unsafe { Box::from_raw(instance as *mut Instance) }));
    }
}

/// `fmi3EnterInitializationMode`: sets the start time.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    _toleranceDefined: fmi3Boolean,
    _tolerance: fmi3Float64,
    startTime: fmi3Float64,
    stopTimeDefined: fmi3Boolean,
    stopTime: fmi3Float64,
) -> fmi3Status {
    unsafe {
        with_instance(instance, "fmi3EnterInitializationMode", |inst| {
            inst.check_state("fmi3EnterInitializationMode", mask::INSTANTIATED)?;
            inst.setup_experiment(
                "fmi3EnterInitializationMode",
                startTime,
                stopTimeDefined.then_some(stopTime),
            )?;
            inst.enter_initialization_mode()
        })
    }
}

/// `fmi3ExitInitializationMode`: builds the system; the instance enters step mode.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
    unsafe {
        with_instance(instance, "fmi3ExitInitializationMode", |inst| {
            inst.check_state("fmi3ExitInitializationMode", mask::INIT)?;
            inst.exit_initialization_mode("fmi3ExitInitializationMode")
        })
    }
}

/// `fmi3EnterStepMode`: the instance is already in step mode after initialisation
/// (no event mode), so this is accepted there and refused elsewhere.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterStepMode(instance: fmi3Instance) -> fmi3Status {
    unsafe {
        with_instance(instance, "fmi3EnterStepMode", |inst| {
            inst.check_state("fmi3EnterStepMode", mask::STEP)
        })
    }
}

/// `fmi3Terminate`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
    unsafe {
        with_instance(instance, "fmi3Terminate", |inst| {
            inst.check_state("fmi3Terminate", mask::STEP)?;
            inst.terminate()
        })
    }
}

/// `fmi3Reset`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
    unsafe {
        with_instance(instance, "fmi3Reset", |inst| {
            inst.check_state("fmi3Reset", mask::ANY)?;
            inst.reset()
        })
    }
}

/// `fmi3GetFloat64`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    unsafe {
        get_scalars(
            instance,
            "fmi3GetFloat64",
            valueReferences,
            nValueReferences,
            values,
            nValues,
            |inst, vrs, out| inst.get_reals("fmi3GetFloat64", vrs, out),
        )
    }
}

/// `fmi3GetInt32`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Int32,
    nValues: usize,
) -> fmi3Status {
    unsafe {
        get_scalars(
            instance,
            "fmi3GetInt32",
            valueReferences,
            nValueReferences,
            values,
            nValues,
            |inst, vrs, out| inst.get_integers("fmi3GetInt32", vrs, out),
        )
    }
}

/// `fmi3GetBoolean`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetBoolean(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Boolean,
    nValues: usize,
) -> fmi3Status {
    unsafe {
        get_scalars(
            instance,
            "fmi3GetBoolean",
            valueReferences,
            nValueReferences,
            values,
            nValues,
            |inst, vrs, out| inst.get_booleans("fmi3GetBoolean", vrs, out),
        )
    }
}

/// `fmi3SetFloat64`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    unsafe {
        set_scalars(
            instance,
            "fmi3SetFloat64",
            valueReferences,
            nValueReferences,
            values,
            nValues,
            Value::Real,
        )
    }
}

/// `fmi3SetInt32`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Int32,
    nValues: usize,
) -> fmi3Status {
    unsafe {
        set_scalars(
            instance,
            "fmi3SetInt32",
            valueReferences,
            nValueReferences,
            values,
            nValues,
            Value::Integer,
        )
    }
}

/// `fmi3SetBoolean`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetBoolean(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Boolean,
    nValues: usize,
) -> fmi3Status {
    unsafe {
        set_scalars(
            instance,
            "fmi3SetBoolean",
            valueReferences,
            nValueReferences,
            // Read as bytes: a C `bool` other than 0/1 is not a valid Rust bool.
            values as *const u8,
            nValues,
            |x: u8| Value::Boolean(x != 0),
        )
    }
}

/// `fmi3GetFMUState`: allocates a new state, or overwrites `*FMUState` if non-null.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    let call = "fmi3GetFMUState";
    unsafe {
        with_instance(instance, call, |inst| {
            if FMUState.is_null() {
                return null(inst, call, "FMUState");
            }
            if (*FMUState).is_null() {
                let s = inst.snapshot(call)?;
                *FMUState = Box::into_raw(Box::new(s)) as fmi3FMUState;
                Ok(())
            } else {
                inst.snapshot_into(call, &mut *(*FMUState as *mut Snapshot))
            }
        })
    }
}

/// `fmi3SetFMUState`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
) -> fmi3Status {
    let call = "fmi3SetFMUState";
    unsafe {
        with_instance(instance, call, |inst| {
            if FMUState.is_null() {
                return null(inst, call, "FMUState");
            }
            inst.restore(call, &*(FMUState as *const Snapshot))
        })
    }
}

/// `fmi3FreeFMUState`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    let call = "fmi3FreeFMUState";
    unsafe {
        with_instance(instance, call, |inst| {
            if FMUState.is_null() {
                return null(inst, call, "FMUState");
            }
            if !(*FMUState).is_null() {
                drop(Box::from_raw(*FMUState as *mut Snapshot));
                *FMUState = std::ptr::null_mut();
            }
            Ok(())
        })
    }
}

/// `fmi3SerializedFMUStateSize`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    let call = "fmi3SerializedFMUStateSize";
    unsafe {
        with_instance(instance, call, |inst| {
            if FMUState.is_null() {
                return null(inst, call, "FMUState");
            }
            if size.is_null() {
                return null(inst, call, "size");
            }
            match state::serialize(&*(FMUState as *const Snapshot)) {
                Ok(b) => {
                    *size = b.len();
                    Ok(())
                }
                Err(e) => inst.fail(call, e),
            }
        })
    }
}

/// `fmi3SerializeFMUState`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    serializedState: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    let call = "fmi3SerializeFMUState";
    unsafe {
        with_instance(instance, call, |inst| {
            if FMUState.is_null() {
                return null(inst, call, "FMUState");
            }
            let Some(out) = slice_mut(serializedState, size) else {
                return null(inst, call, "serializedState");
            };
            match state::serialize(&*(FMUState as *const Snapshot)) {
                Ok(b) if b.len() == size => {
                    out.copy_from_slice(&b);
                    Ok(())
                }
                Ok(b) => inst.fail(
                    call,
                    format!("size = {size}, but the state needs {} bytes", b.len()),
                ),
                Err(e) => inst.fail(call, e),
            }
        })
    }
}

/// `fmi3DeserializeFMUState`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    serializedState: *const fmi3Byte,
    size: usize,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    let call = "fmi3DeserializeFMUState";
    unsafe {
        with_instance(instance, call, |inst| {
            if FMUState.is_null() {
                return null(inst, call, "FMUState");
            }
            let Some(bytes) = slice(serializedState, size) else {
                return null(inst, call, "serializedState");
            };
            let s = match state::deserialize(bytes) {
                Ok(s) => s,
                Err(e) => return inst.fail(call, format!("not a state of this FMU: {e}")),
            };
            state::check_token(inst, call, &s)?;
            if (*FMUState).is_null() {
                *FMUState = Box::into_raw(Box::new(s)) as fmi3FMUState;
            } else {
                *(*FMUState as *mut Snapshot) = s;
            }
            Ok(())
        })
    }
}

/// `fmi3DoStep`: synchronous, no events, no early return.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> fmi3Status {
    let call = "fmi3DoStep";
    unsafe {
        with_instance(instance, call, |inst| {
            for (p, n) in [
                (eventHandlingNeeded, "eventHandlingNeeded"),
                (terminateSimulation, "terminateSimulation"),
                (earlyReturn, "earlyReturn"),
            ] {
                if p.is_null() {
                    return null(inst, call, n);
                }
            }
            if lastSuccessfulTime.is_null() {
                return null(inst, call, "lastSuccessfulTime");
            }
            let r = inst.do_step(call, currentCommunicationPoint, communicationStepSize);
            *eventHandlingNeeded = false;
            *terminateSimulation = false;
            *earlyReturn = false;
            *lastSuccessfulTime = inst.time;
            r
        })
    }
}
