//! FMI 2.0 co-simulation entry points: the 25 common and 9 co-simulation functions of
//! `fmi2Functions.h`, each written once with the `export!` macro: generic over
//! the model as `Fmi2::<M>::fmi2Xxx`, and exported as the C symbol `fmi2Xxx` for
//! the model of the call (`crate::dispatch`). Each checks its pointers, runs inside
//! [`with_instance`] (instance handle, panics contained by `ffi::contain`) and delegates
//! to [`Instance`].
//!
//! Safety of every function: the pointers are null or valid as the FMI 2.0 standard
//! describes, and an instance handle comes from `fmi2Instantiate` of the same model.

#![allow(non_snake_case)]
#![allow(clippy::missing_safety_doc)]

use std::ffi::c_char;
use std::marker::PhantomData;

use crate::entry::{self, ValueRefs, check_instance_name, check_token};
use crate::ffi::{c_str, contain, slice, slice_mut, with_instance};
use crate::instance::Instance;
use crate::logging::Logger;
use crate::state;
use crate::state_machine::{ModelState, mask};
use crate::types::*;
use crate::variables::Value;

/// The FMI 2 entry points for model `M` (associated functions named as in the header).
pub struct Fmi2<M>(PhantomData<M>);

unsafe fn unsupported<M: crate::model::FmuModel>(c: fmi2Component, call: &str) -> fmi2Status {
    unsafe { entry::unsupported::<M>(c, call, "not supported by this FMU") }
}

export! {
    impl Fmi2;

    /// `fmi2GetTypesPlatform`.
    fn fmi2GetTypesPlatform() -> *const c_char {
        c"default".as_ptr()
    }

    /// `fmi2GetVersion`.
    fn fmi2GetVersion() -> *const c_char {
        c"2.0".as_ptr()
    }

    /// `fmi2SetDebugLogging`.
    fn fmi2SetDebugLogging(
        c: fmi2Component,
        loggingOn: fmi2Boolean,
        nCategories: usize,
        categories: *const fmi2String,
    ) -> fmi2Status as call {
        unsafe { entry::set_debug_logging::<M>(c, call, loggingOn != 0, nCategories, categories) }
    }

    /// `fmi2Instantiate`: co-simulation only; checks the GUID against the table's token.
    fn fmi2Instantiate(
        instanceName: fmi2String,
        fmuType: fmi2Type,
        fmuGUID: fmi2String,
        _fmuResourceLocation: fmi2String,
        functions: *const fmi2CallbackFunctions,
        _visible: fmi2Boolean,
        loggingOn: fmi2Boolean,
    ) -> fmi2Component as call {
        let r = contain(|| unsafe {
            let logger = if functions.is_null() {
                Logger::None
            } else {
                Logger::Fmi2((*functions).logger, (*functions).componentEnvironment)
            };
            let name = c_str(instanceName);
            let mut inst = Box::new(Instance::<M>::new(
                name.as_deref().unwrap_or("?"),
                FmiVersion::Fmi2,
                logger,
                loggingOn != 0,
            ));
            if functions.is_null() {
                return std::ptr::null_mut();
            }
            let ok = check_instance_name(&mut inst, call, name.as_deref()).and_then(|()| {
                if fmuType != FMI2_CO_SIMULATION {
                    let e = "this FMU supports co-simulation only (fmuType must be fmi2CoSimulation)";
                    return inst.fail(call, e);
                }
                check_token(&mut inst, call, "fmuGUID", c_str(fmuGUID))
            });
            match ok {
                Ok(()) => Box::into_raw(inst) as fmi2Component,
                Err(_) => std::ptr::null_mut(),
            }
        });
        r.unwrap_or(std::ptr::null_mut())
    }

    /// `fmi2FreeInstance`.
    fn fmi2FreeInstance(c: fmi2Component) {
        if !c.is_null() {
            let _ = contain(|| drop(unsafe { Box::from_raw(c as *mut Instance<M>) }));
        }
    }

    /// `fmi2SetupExperiment`.
    fn fmi2SetupExperiment(
        c: fmi2Component,
        _toleranceDefined: fmi2Boolean,
        _tolerance: fmi2Real,
        startTime: fmi2Real,
        stopTimeDefined: fmi2Boolean,
        stopTime: fmi2Real,
    ) -> fmi2Status as call {
        unsafe {
            with_instance::<M>(c, call, |inst| {
                inst.check_state(call, mask::INSTANTIATED)?;
                inst.setup_experiment(call, startTime, (stopTimeDefined != 0).then_some(stopTime))
            })
        }
    }

    /// `fmi2EnterInitializationMode`.
    fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status as call {
        unsafe {
            with_instance::<M>(c, call, |inst| {
                inst.check_state(call, mask::INSTANTIATED)?;
                inst.enter_initialization_mode()
            })
        }
    }

    /// `fmi2ExitInitializationMode`.
    fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status as call {
        unsafe {
            with_instance::<M>(c, call, |inst| {
                inst.check_state(call, mask::INIT)?;
                inst.exit_initialization_mode(call)
            })
        }
    }

    /// `fmi2Terminate`.
    fn fmi2Terminate(c: fmi2Component) -> fmi2Status as call {
        unsafe {
            with_instance::<M>(c, call, |inst| {
                inst.check_state(call, mask::STEP)?;
                inst.terminate()
            })
        }
    }

    /// `fmi2Reset`.
    fn fmi2Reset(c: fmi2Component) -> fmi2Status as call {
        unsafe {
            with_instance::<M>(c, call, |inst| {
                inst.check_state(call, mask::ANY)?;
                inst.reset()
            })
        }
    }

    /// `fmi2GetReal`.
    fn fmi2GetReal(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *mut fmi2Real,
    ) -> fmi2Status as call {
        let refs = ValueRefs::fmi2(vr, nvr);
        unsafe { entry::get_values(c, call, refs, value, Instance::<M>::get_reals) }
    }

    /// `fmi2GetInteger`.
    fn fmi2GetInteger(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *mut fmi2Integer,
    ) -> fmi2Status as call {
        let refs = ValueRefs::fmi2(vr, nvr);
        unsafe { entry::get_values(c, call, refs, value, Instance::<M>::get_integers) }
    }

    /// `fmi2GetBoolean`.
    fn fmi2GetBoolean(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *mut fmi2Boolean,
    ) -> fmi2Status as call {
        let refs = ValueRefs::fmi2(vr, nvr);
        unsafe {
            entry::get_values::<M, _>(c, call, refs, value, |inst, call, vrs, out| {
                let mut b = vec![false; nvr];
                let r = inst.get_booleans(call, vrs, &mut b);
                // `Warning`: read, outputs not current; any other error: nothing read.
                if r.is_ok() || r == Err(Status::Warning) {
                    for (o, x) in out.iter_mut().zip(b) {
                        *o = x as fmi2Boolean;
                    }
                }
                r
            })
        }
    }

    /// `fmi2GetString`: the model has no string variables.
    fn fmi2GetString(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *mut fmi2String,
    ) -> fmi2Status as call {
        unsafe {
            with_instance::<M>(c, call, |inst| {
                inst.check_state(call, mask::GET)?;
                let Some(vrs) = slice(vr, nvr) else {
                    return inst.null(call, "vr");
                };
                if slice_mut(value, nvr).is_none() {
                    return inst.null(call, "value");
                }
                no_strings(inst, call, vrs)
            })
        }
    }

    /// `fmi2SetReal`.
    fn fmi2SetReal(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *const fmi2Real,
    ) -> fmi2Status as call {
        let refs = ValueRefs::fmi2(vr, nvr);
        unsafe { entry::set_values::<M, _>(c, call, refs, value, Value::Real) }
    }

    /// `fmi2SetInteger`.
    fn fmi2SetInteger(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *const fmi2Integer,
    ) -> fmi2Status as call {
        let refs = ValueRefs::fmi2(vr, nvr);
        unsafe { entry::set_values::<M, _>(c, call, refs, value, Value::Integer) }
    }

    /// `fmi2SetBoolean`.
    fn fmi2SetBoolean(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *const fmi2Boolean,
    ) -> fmi2Status as call {
        let refs = ValueRefs::fmi2(vr, nvr);
        unsafe { entry::set_values::<M, _>(c, call, refs, value, |x| Value::Boolean(x != 0)) }
    }

    /// `fmi2SetString`: the model has no string variables.
    fn fmi2SetString(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        nvr: usize,
        value: *const fmi2String,
    ) -> fmi2Status as call {
        unsafe {
            with_instance::<M>(c, call, |inst| {
                inst.check_state(call, mask::SET)?;
                let Some(vrs) = slice(vr, nvr) else {
                    return inst.null(call, "vr");
                };
                if slice(value, nvr).is_none() {
                    return inst.null(call, "value");
                }
                no_strings(inst, call, vrs)
            })
        }
    }

    /// `fmi2GetFMUstate`: allocates a new state, or overwrites `*FMUstate` if non-null.
    fn fmi2GetFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status as call {
        unsafe { state::get::<M>(c, call, "FMUstate", FMUstate) }
    }

    /// `fmi2SetFMUstate`.
    fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status as call {
        unsafe { state::set::<M>(c, call, "FMUstate", FMUstate) }
    }

    /// `fmi2FreeFMUstate`: frees `*FMUstate` and sets it to null.
    fn fmi2FreeFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status as call {
        unsafe { state::free::<M>(c, call, "FMUstate", FMUstate) }
    }

    /// `fmi2SerializedFMUstateSize`.
    fn fmi2SerializedFMUstateSize(
        c: fmi2Component,
        FMUstate: fmi2FMUstate,
        size: *mut usize,
    ) -> fmi2Status as call {
        unsafe { state::serialized_size::<M>(c, call, "FMUstate", FMUstate, size) }
    }

    /// `fmi2SerializeFMUstate`.
    fn fmi2SerializeFMUstate(
        c: fmi2Component,
        FMUstate: fmi2FMUstate,
        serializedState: *mut fmi2Byte,
        size: usize,
    ) -> fmi2Status as call {
        let out = serializedState as *mut u8;
        unsafe { state::serialize_into::<M>(c, call, "FMUstate", FMUstate, out, size) }
    }

    /// `fmi2DeSerializeFMUstate`.
    fn fmi2DeSerializeFMUstate(
        c: fmi2Component,
        serializedState: *const fmi2Byte,
        size: usize,
        FMUstate: *mut fmi2FMUstate,
    ) -> fmi2Status as call {
        let bytes = serializedState as *const u8;
        unsafe { state::deserialize_into::<M>(c, call, "FMUstate", bytes, size, FMUstate) }
    }

    /// `fmi2GetDirectionalDerivative`: not provided (`providesDirectionalDerivative="false"`).
    fn fmi2GetDirectionalDerivative(
        c: fmi2Component,
        _vUnknown_ref: *const fmi2ValueReference,
        _nUnknown: usize,
        _vKnown_ref: *const fmi2ValueReference,
        _nKnown: usize,
        _dvKnown: *const fmi2Real,
        _dvUnknown: *mut fmi2Real,
    ) -> fmi2Status as call {
        unsafe { unsupported::<M>(c, call) }
    }

    /// `fmi2SetRealInputDerivatives`: not supported (`canInterpolateInputs="false"`).
    fn fmi2SetRealInputDerivatives(
        c: fmi2Component,
        _vr: *const fmi2ValueReference,
        _nvr: usize,
        _order: *const fmi2Integer,
        _value: *const fmi2Real,
    ) -> fmi2Status as call {
        unsafe { unsupported::<M>(c, call) }
    }

    /// `fmi2GetRealOutputDerivatives`: not supported (`maxOutputDerivativeOrder="0"`).
    fn fmi2GetRealOutputDerivatives(
        c: fmi2Component,
        _vr: *const fmi2ValueReference,
        _nvr: usize,
        _order: *const fmi2Integer,
        _value: *mut fmi2Real,
    ) -> fmi2Status as call {
        unsafe { unsupported::<M>(c, call) }
    }

    /// `fmi2DoStep`: synchronous; the communication point must equal the instance time.
    fn fmi2DoStep(
        c: fmi2Component,
        currentCommunicationPoint: fmi2Real,
        communicationStepSize: fmi2Real,
        _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
    ) -> fmi2Status as call {
        unsafe {
            with_instance::<M>(c, call, |inst| {
                inst.do_step(call, currentCommunicationPoint, communicationStepSize)
            })
        }
    }

    /// `fmi2CancelStep`: steps are synchronous, there is nothing to cancel.
    fn fmi2CancelStep(c: fmi2Component) -> fmi2Status as call {
        unsafe { unsupported::<M>(c, call) }
    }

    /// `fmi2GetStatus`: steps are synchronous, so there is no pending status.
    fn fmi2GetStatus(
        c: fmi2Component,
        _s: fmi2StatusKind,
        _value: *mut fmi2Status,
    ) -> fmi2Status as call {
        unsafe { unsupported::<M>(c, call) }
    }

    /// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` gives the instance time.
    fn fmi2GetRealStatus(
        c: fmi2Component,
        s: fmi2StatusKind,
        value: *mut fmi2Real,
    ) -> fmi2Status as call {
        unsafe {
            with_instance::<M>(c, call, |inst| {
                if value.is_null() {
                    return inst.null(call, "value");
                }
                if s == FMI2_LAST_SUCCESSFUL_TIME {
                    *value = inst.time;
                    Ok(())
                } else {
                    inst.fail(call, format!("status kind {s} is not a real status"))
                }
            })
        }
    }

    /// `fmi2GetIntegerStatus`: no integer status kinds exist.
    fn fmi2GetIntegerStatus(
        c: fmi2Component,
        _s: fmi2StatusKind,
        _value: *mut fmi2Integer,
    ) -> fmi2Status as call {
        unsafe { unsupported::<M>(c, call) }
    }

    /// `fmi2GetBooleanStatus`: `fmi2Terminated` is true after Terminate.
    fn fmi2GetBooleanStatus(
        c: fmi2Component,
        s: fmi2StatusKind,
        value: *mut fmi2Boolean,
    ) -> fmi2Status as call {
        unsafe {
            with_instance::<M>(c, call, |inst| {
                if value.is_null() {
                    return inst.null(call, "value");
                }
                if s == FMI2_TERMINATED {
                    *value = (inst.state == ModelState::Terminated) as fmi2Boolean;
                    Ok(())
                } else {
                    inst.fail(call, format!("status kind {s} is not a boolean status"))
                }
            })
        }
    }

    /// `fmi2GetStringStatus`: no pending status strings (steps are synchronous).
    fn fmi2GetStringStatus(
        c: fmi2Component,
        _s: fmi2StatusKind,
        _value: *mut fmi2String,
    ) -> fmi2Status as call {
        unsafe { unsupported::<M>(c, call) }
    }
}

/// String getters and setters: an empty list is fine, any value reference an error.
fn no_strings<M: crate::model::FmuModel>(
    inst: &mut Instance<M>,
    call: &str,
    vrs: &[u32],
) -> FmiResult {
    match vrs.first() {
        None => Ok(()),
        Some(v) => inst.fail(
            call,
            format!("value reference {v} is not a String variable (the model has none)"),
        ),
    }
}
