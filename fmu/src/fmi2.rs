//! FMI 2.0 co-simulation exports: the 25 common and 9 co-simulation functions of
//! `fmi2Functions.h`, hand-written. Each checks its pointers, runs inside
//! [`with_instance`] (state mask, `catch_unwind`) and delegates to [`Instance`].

#![allow(non_snake_case)]
#![allow(clippy::missing_safety_doc)]

use std::ffi::c_char;
use std::panic::{AssertUnwindSafe, catch_unwind};

use crate::instance::{
    FmiResult, Instance, Logger, ModelState, c_str, mask, slice, slice_mut, with_instance,
};
use crate::model::HmbModel;
use crate::model_description::{FmiVersion, instantiation_token};
use crate::state::{self, Snapshot};
use crate::types::*;
use crate::variables::Value;

fn null(inst: &mut Instance, call: &str, what: &str) -> FmiResult {
    inst.fail(call, format!("`{what}` is a null pointer"))
}

/// `fmi2GetTypesPlatform`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2SetDebugLogging`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    unsafe {
        with_instance(c, "fmi2SetDebugLogging", |inst| {
            let Some(cats) = slice(categories, nCategories) else {
                return null(inst, "fmi2SetDebugLogging", "categories");
            };
            let mut names = Vec::with_capacity(cats.len());
            for &p in cats {
                match c_str(p) {
                    Some(s) => names.push(s),
                    None => return null(inst, "fmi2SetDebugLogging", "categories[i]"),
                }
            }
            inst.set_debug_logging(loggingOn != 0, &names)
        })
    }
}

/// `fmi2Instantiate`: co-simulation only; checks the GUID against the table's token.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    _fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    let r = catch_unwind(AssertUnwindSafe(|| unsafe {
        let logger = if functions.is_null() {
            Logger::None
        } else {
            Logger::Fmi2((*functions).logger, (*functions).componentEnvironment)
        };
        let name = c_str(instanceName);
        let mut inst = Box::new(Instance::new(
            name.as_deref().unwrap_or("?"),
            FmiVersion::Fmi2,
            logger,
            loggingOn != 0,
        ));
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        if name.as_deref().is_none_or(|n| n.trim().is_empty()) {
            let _ = inst.fail::<()>("fmi2Instantiate", "instanceName must be a non-empty string");
            return std::ptr::null_mut();
        }
        if fmuType != FMI2_CO_SIMULATION {
            let _ = inst.fail::<()>(
                "fmi2Instantiate",
                "this FMU supports co-simulation only (fmuType must be fmi2CoSimulation)",
            );
            return std::ptr::null_mut();
        }
        let token = instantiation_token(HmbModel::table());
        match c_str(fmuGUID) {
            Some(g) if g == token => {}
            g => {
                let _ = inst.fail::<()>(
                    "fmi2Instantiate",
                    format!("fmuGUID {g:?} does not match this binary's {token}"),
                );
                return std::ptr::null_mut();
            }
        }
        Box::into_raw(inst) as fmi2Component
    }));
    r.unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    if !c.is_null() {
        let _ = catch_unwind(|| drop(unsafe { Box::from_raw(c as *mut Instance) }));
    }
}

/// `fmi2SetupExperiment`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    _toleranceDefined: fmi2Boolean,
    _tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    unsafe {
        with_instance(c, "fmi2SetupExperiment", |inst| {
            inst.check_state("fmi2SetupExperiment", mask::INSTANTIATED)?;
            inst.setup_experiment(
                "fmi2SetupExperiment",
                startTime,
                (stopTimeDefined != 0).then_some(stopTime),
            )
        })
    }
}

/// `fmi2EnterInitializationMode`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    unsafe {
        with_instance(c, "fmi2EnterInitializationMode", |inst| {
            inst.check_state("fmi2EnterInitializationMode", mask::INSTANTIATED)?;
            inst.enter_initialization_mode()
        })
    }
}

/// `fmi2ExitInitializationMode`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    unsafe {
        with_instance(c, "fmi2ExitInitializationMode", |inst| {
            inst.check_state("fmi2ExitInitializationMode", mask::INIT)?;
            inst.exit_initialization_mode("fmi2ExitInitializationMode")
        })
    }
}

/// `fmi2Terminate`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    unsafe {
        with_instance(c, "fmi2Terminate", |inst| {
            inst.check_state("fmi2Terminate", mask::STEP)?;
            inst.terminate()
        })
    }
}

/// `fmi2Reset`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    unsafe {
        with_instance(c, "fmi2Reset", |inst| {
            inst.check_state("fmi2Reset", mask::ANY)?;
            inst.reset()
        })
    }
}

/// `fmi2GetReal`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        with_instance(c, "fmi2GetReal", |inst| {
            let Some(vrs) = slice(vr, nvr) else {
                return null(inst, "fmi2GetReal", "vr");
            };
            let Some(out) = slice_mut(value, nvr) else {
                return null(inst, "fmi2GetReal", "value");
            };
            inst.get_reals("fmi2GetReal", vrs, out)
        })
    }
}

/// `fmi2GetInteger`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe {
        with_instance(c, "fmi2GetInteger", |inst| {
            let Some(vrs) = slice(vr, nvr) else {
                return null(inst, "fmi2GetInteger", "vr");
            };
            let Some(out) = slice_mut(value, nvr) else {
                return null(inst, "fmi2GetInteger", "value");
            };
            inst.get_integers("fmi2GetInteger", vrs, out)
        })
    }
}

/// `fmi2GetBoolean`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        with_instance(c, "fmi2GetBoolean", |inst| {
            let Some(vrs) = slice(vr, nvr) else {
                return null(inst, "fmi2GetBoolean", "vr");
            };
            let Some(out) = slice_mut(value, nvr) else {
                return null(inst, "fmi2GetBoolean", "value");
            };
            let mut b = vec![false; nvr];
            inst.get_booleans("fmi2GetBoolean", vrs, &mut b)?;
            for (o, x) in out.iter_mut().zip(b) {
                *o = x as fmi2Boolean;
            }
            Ok(())
        })
    }
}

/// `fmi2GetString`: the model has no string variables.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        with_instance(c, "fmi2GetString", |inst| {
            inst.check_state("fmi2GetString", mask::GET)?;
            let Some(vrs) = slice(vr, nvr) else {
                return null(inst, "fmi2GetString", "vr");
            };
            if slice_mut(value, nvr).is_none() {
                return null(inst, "fmi2GetString", "value");
            }
            match vrs.first() {
                None => Ok(()),
                Some(v) => inst.fail(
                    "fmi2GetString",
                    format!("value reference {v} is not a String variable (the model has none)"),
                ),
            }
        })
    }
}

/// `fmi2SetReal`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    unsafe {
        with_instance(c, "fmi2SetReal", |inst| {
            let Some(vrs) = slice(vr, nvr) else {
                return null(inst, "fmi2SetReal", "vr");
            };
            let Some(vals) = slice(value, nvr) else {
                return null(inst, "fmi2SetReal", "value");
            };
            inst.set_values("fmi2SetReal", vrs, vals.iter().map(|&x| Value::Real(x)))
        })
    }
}

/// `fmi2SetInteger`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    unsafe {
        with_instance(c, "fmi2SetInteger", |inst| {
            let Some(vrs) = slice(vr, nvr) else {
                return null(inst, "fmi2SetInteger", "vr");
            };
            let Some(vals) = slice(value, nvr) else {
                return null(inst, "fmi2SetInteger", "value");
            };
            inst.set_values(
                "fmi2SetInteger",
                vrs,
                vals.iter().map(|&x| Value::Integer(x)),
            )
        })
    }
}

/// `fmi2SetBoolean`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    unsafe {
        with_instance(c, "fmi2SetBoolean", |inst| {
            let Some(vrs) = slice(vr, nvr) else {
                return null(inst, "fmi2SetBoolean", "vr");
            };
            let Some(vals) = slice(value, nvr) else {
                return null(inst, "fmi2SetBoolean", "value");
            };
            inst.set_values(
                "fmi2SetBoolean",
                vrs,
                vals.iter().map(|&x| Value::Boolean(x != 0)),
            )
        })
    }
}

/// `fmi2SetString`: the model has no string variables.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    unsafe {
        with_instance(c, "fmi2SetString", |inst| {
            inst.check_state("fmi2SetString", mask::SET)?;
            let Some(vrs) = slice(vr, nvr) else {
                return null(inst, "fmi2SetString", "vr");
            };
            if slice(value, nvr).is_none() {
                return null(inst, "fmi2SetString", "value");
            }
            match vrs.first() {
                None => Ok(()),
                Some(v) => inst.fail(
                    "fmi2SetString",
                    format!("value reference {v} is not a String variable (the model has none)"),
                ),
            }
        })
    }
}

/// `fmi2GetFMUstate`: allocates a new state, or overwrites `*FMUstate` if non-null.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        with_instance(c, "fmi2GetFMUstate", |inst| {
            if FMUstate.is_null() {
                return null(inst, "fmi2GetFMUstate", "FMUstate");
            }
            if (*FMUstate).is_null() {
                let s = inst.snapshot("fmi2GetFMUstate")?;
                *FMUstate = Box::into_raw(Box::new(s)) as fmi2FMUstate;
                Ok(())
            } else {
                inst.snapshot_into("fmi2GetFMUstate", &mut *(*FMUstate as *mut Snapshot))
            }
        })
    }
}

/// `fmi2SetFMUstate`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    unsafe {
        with_instance(c, "fmi2SetFMUstate", |inst| {
            if FMUstate.is_null() {
                return null(inst, "fmi2SetFMUstate", "FMUstate");
            }
            inst.restore("fmi2SetFMUstate", &*(FMUstate as *const Snapshot))
        })
    }
}

/// `fmi2FreeFMUstate`: frees `*FMUstate` and sets it to null.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        with_instance(c, "fmi2FreeFMUstate", |inst| {
            if FMUstate.is_null() {
                return null(inst, "fmi2FreeFMUstate", "FMUstate");
            }
            if !(*FMUstate).is_null() {
                drop(Box::from_raw(*FMUstate as *mut Snapshot));
                *FMUstate = std::ptr::null_mut();
            }
            Ok(())
        })
    }
}

/// `fmi2SerializedFMUstateSize`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    unsafe {
        with_instance(c, "fmi2SerializedFMUstateSize", |inst| {
            if FMUstate.is_null() {
                return null(inst, "fmi2SerializedFMUstateSize", "FMUstate");
            }
            if size.is_null() {
                return null(inst, "fmi2SerializedFMUstateSize", "size");
            }
            match state::serialize(&*(FMUstate as *const Snapshot)) {
                Ok(b) => {
                    *size = b.len();
                    Ok(())
                }
                Err(e) => inst.fail("fmi2SerializedFMUstateSize", e),
            }
        })
    }
}

/// `fmi2SerializeFMUstate`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    unsafe {
        with_instance(c, "fmi2SerializeFMUstate", |inst| {
            if FMUstate.is_null() {
                return null(inst, "fmi2SerializeFMUstate", "FMUstate");
            }
            let Some(out) = slice_mut(serializedState as *mut u8, size) else {
                return null(inst, "fmi2SerializeFMUstate", "serializedState");
            };
            match state::serialize(&*(FMUstate as *const Snapshot)) {
                Ok(b) if b.len() == size => {
                    out.copy_from_slice(&b);
                    Ok(())
                }
                Ok(b) => inst.fail(
                    "fmi2SerializeFMUstate",
                    format!("size = {size}, but the state needs {} bytes", b.len()),
                ),
                Err(e) => inst.fail("fmi2SerializeFMUstate", e),
            }
        })
    }
}

/// `fmi2DeSerializeFMUstate`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        with_instance(c, "fmi2DeSerializeFMUstate", |inst| {
            if FMUstate.is_null() {
                return null(inst, "fmi2DeSerializeFMUstate", "FMUstate");
            }
            let Some(bytes) = slice(serializedState as *const u8, size) else {
                return null(inst, "fmi2DeSerializeFMUstate", "serializedState");
            };
            let s = match state::deserialize(bytes) {
                Ok(s) => s,
                Err(e) => {
                    return inst.fail(
                        "fmi2DeSerializeFMUstate",
                        format!("not a state of this FMU: {e}"),
                    );
                }
            };
            state::check_token(inst, "fmi2DeSerializeFMUstate", &s)?;
            if (*FMUstate).is_null() {
                *FMUstate = Box::into_raw(Box::new(s)) as fmi2FMUstate;
            } else {
                *(*FMUstate as *mut Snapshot) = s;
            }
            Ok(())
        })
    }
}

/// `fmi2GetDirectionalDerivative`: not provided (`providesDirectionalDerivative="false"`).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _vUnknown_ref: *const fmi2ValueReference,
    _nUnknown: usize,
    _vKnown_ref: *const fmi2ValueReference,
    _nKnown: usize,
    _dvKnown: *const fmi2Real,
    _dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    unsupported(c, "fmi2GetDirectionalDerivative")
}

fn unsupported(c: fmi2Component, call: &'static str) -> fmi2Status {
    unsafe { with_instance(c, call, |inst| inst.fail(call, "not supported by this FMU")) }
}

/// `fmi2SetRealInputDerivatives`: not supported (`canInterpolateInputs="false"`).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    unsupported(c, "fmi2SetRealInputDerivatives")
}

/// `fmi2GetRealOutputDerivatives`: not supported (`maxOutputDerivativeOrder="0"`).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    unsupported(c, "fmi2GetRealOutputDerivatives")
}

/// `fmi2DoStep`: synchronous; the communication point must equal the instance time.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    unsafe {
        with_instance(c, "fmi2DoStep", |inst| {
            inst.do_step(
                "fmi2DoStep",
                currentCommunicationPoint,
                communicationStepSize,
            )
        })
    }
}

/// `fmi2CancelStep`: steps are synchronous, there is nothing to cancel.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    unsupported(c, "fmi2CancelStep")
}

/// `fmi2GetStatus`: steps are synchronous, so there is no pending status.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    _s: fmi2StatusKind,
    _value: *mut fmi2Status,
) -> fmi2Status {
    unsupported(c, "fmi2GetStatus")
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` gives the instance time.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        with_instance(c, "fmi2GetRealStatus", |inst| {
            if value.is_null() {
                return null(inst, "fmi2GetRealStatus", "value");
            }
            if s == FMI2_LAST_SUCCESSFUL_TIME {
                *value = inst.time;
                Ok(())
            } else {
                inst.fail(
                    "fmi2GetRealStatus",
                    format!("status kind {s} is not a real status"),
                )
            }
        })
    }
}

/// `fmi2GetIntegerStatus`: no integer status kinds exist.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    _s: fmi2StatusKind,
    _value: *mut fmi2Integer,
) -> fmi2Status {
    unsupported(c, "fmi2GetIntegerStatus")
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated` is true after Terminate.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        with_instance(c, "fmi2GetBooleanStatus", |inst| {
            if value.is_null() {
                return null(inst, "fmi2GetBooleanStatus", "value");
            }
            if s == FMI2_TERMINATED {
                *value = (inst.state == ModelState::Terminated) as fmi2Boolean;
                Ok(())
            } else {
                inst.fail(
                    "fmi2GetBooleanStatus",
                    format!("status kind {s} is not a boolean status"),
                )
            }
        })
    }
}

/// `fmi2GetStringStatus`: no pending status strings (steps are synchronous).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    _s: fmi2StatusKind,
    _value: *mut fmi2String,
) -> fmi2Status {
    unsupported(c, "fmi2GetStringStatus")
}
