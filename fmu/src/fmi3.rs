//! FMI 3.0 co-simulation entry points, each written once with
//! the `export!` macro: generic over the model as `Fmi3::<M>::fmi3Xxx`, and
//! exported as the C symbol `fmi3Xxx` for the model of the call (`crate::dispatch`). The other 51
//! functions of `fmi3Functions.h` (model exchange, scheduled execution, clocks, event
//! mode, derivatives, other variable types) are the table in `fmi3_unsupported.rs`.
//!
//! Safety of every function: the pointers are null or valid as the FMI 3.0 standard
//! describes, and an instance handle comes from `fmi3InstantiateCoSimulation` of the
//! same model.

#![allow(non_snake_case)]
#![allow(clippy::missing_safety_doc)]

use std::ffi::c_char;
use std::marker::PhantomData;

use crate::entry::{self, ValueRefs, check_instance_name, check_token};
use crate::ffi::{c_str, contain, with_instance};
use crate::instance::Instance;
use crate::logging::Logger;
use crate::model::FmuModel;
use crate::state;
use crate::state_machine::mask;
use crate::types::*;
use crate::variables::Value;

/// The FMI 3 entry points for model `M` (associated functions named as in the header).
pub struct Fmi3<M>(PhantomData<M>);

/// `fmi3InstantiateModelExchange` and `fmi3InstantiateScheduledExecution`: logs the
/// refusal through the importer's logger (there is no instance to log through).
fn refuse_instantiation<M: FmuModel>(call: &str, logger: Logger) -> fmi3Instance {
    let _ = contain(|| {
        let mut inst = Instance::<M>::new(call, FmiVersion::Fmi3, logger, true);
        let _ = inst.fail::<()>(call, "this FMU supports co-simulation only");
    });
    std::ptr::null_mut()
}

export! {
    impl Fmi3;

    /// `fmi3GetVersion`.
    fn fmi3GetVersion() -> *const c_char {
        c"3.0".as_ptr()
    }

    /// `fmi3SetDebugLogging`.
    fn fmi3SetDebugLogging(
        instance: fmi3Instance,
        loggingOn: fmi3Boolean,
        nCategories: usize,
        categories: *const fmi3String,
    ) -> fmi3Status as call {
        unsafe { entry::set_debug_logging::<M>(instance, call, loggingOn, nCategories, categories) }
    }

    /// `fmi3InstantiateModelExchange`: not supported (co-simulation only); returns null.
    fn fmi3InstantiateModelExchange(
        _instanceName: fmi3String,
        _instantiationToken: fmi3String,
        _resourcePath: fmi3String,
        _visible: fmi3Boolean,
        _loggingOn: fmi3Boolean,
        instanceEnvironment: fmi3InstanceEnvironment,
        logMessage: fmi3LogMessageCallback,
    ) -> fmi3Instance as call {
        refuse_instantiation::<M>(call, Logger::Fmi3(logMessage, instanceEnvironment))
    }

    /// `fmi3InstantiateScheduledExecution`: not supported (co-simulation only); returns null.
    fn fmi3InstantiateScheduledExecution(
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
    ) -> fmi3Instance as call {
        refuse_instantiation::<M>(call, Logger::Fmi3(logMessage, instanceEnvironment))
    }

    /// `fmi3InstantiateCoSimulation`: checks the instantiation token; event mode and
    /// intermediate updates are not used by this FMU.
    fn fmi3InstantiateCoSimulation(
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
    ) -> fmi3Instance as call {
        let r = contain(|| unsafe {
            let name = c_str(instanceName);
            let mut inst = Box::new(Instance::<M>::new(
                name.as_deref().unwrap_or("?"),
                FmiVersion::Fmi3,
                Logger::Fmi3(logMessage, instanceEnvironment),
                loggingOn,
            ));
            let ok = check_instance_name(&mut inst, call, name.as_deref())
                .and_then(|()| {
                    check_token(&mut inst, call, "instantiationToken", c_str(instantiationToken))
                })
                .and_then(|()| {
                    if eventModeUsed {
                        let e = "eventModeUsed = true, but the FMU has no event mode \
                                 (hasEventMode=\"false\")";
                        return inst.fail(call, e);
                    }
                    if nRequiredIntermediateVariables > 0 {
                        return inst.fail(call, "intermediate variables are not provided");
                    }
                    Ok(())
                });
            match ok {
                Ok(()) => Box::into_raw(inst) as fmi3Instance,
                Err(_) => std::ptr::null_mut(),
            }
        });
        r.unwrap_or(std::ptr::null_mut())
    }

    /// `fmi3FreeInstance`.
    fn fmi3FreeInstance(instance: fmi3Instance) {
        if !instance.is_null() {
            let _ = contain(|| drop(unsafe { Box::from_raw(instance as *mut Instance<M>) }));
        }
    }

    /// `fmi3EnterInitializationMode`: sets the start time.
    fn fmi3EnterInitializationMode(
        instance: fmi3Instance,
        _toleranceDefined: fmi3Boolean,
        _tolerance: fmi3Float64,
        startTime: fmi3Float64,
        stopTimeDefined: fmi3Boolean,
        stopTime: fmi3Float64,
    ) -> fmi3Status as call {
        unsafe {
            with_instance::<M>(instance, call, |inst| {
                inst.check_state(call, mask::INSTANTIATED)?;
                inst.setup_experiment(call, startTime, stopTimeDefined.then_some(stopTime))?;
                inst.enter_initialization_mode()
            })
        }
    }

    /// `fmi3ExitInitializationMode`: builds the model; the instance enters step mode.
    fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status as call {
        unsafe {
            with_instance::<M>(instance, call, |inst| {
                inst.check_state(call, mask::INIT)?;
                inst.exit_initialization_mode(call)
            })
        }
    }

    /// `fmi3EnterStepMode`: the instance is already in step mode after initialisation
    /// (no event mode), so this is accepted there and refused elsewhere.
    fn fmi3EnterStepMode(instance: fmi3Instance) -> fmi3Status as call {
        unsafe { with_instance::<M>(instance, call, |inst| inst.check_state(call, mask::STEP)) }
    }

    /// `fmi3Terminate`.
    fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status as call {
        unsafe {
            with_instance::<M>(instance, call, |inst| {
                inst.check_state(call, mask::STEP)?;
                inst.terminate()
            })
        }
    }

    /// `fmi3Reset`.
    fn fmi3Reset(instance: fmi3Instance) -> fmi3Status as call {
        unsafe {
            with_instance::<M>(instance, call, |inst| {
                inst.check_state(call, mask::ANY)?;
                inst.reset()
            })
        }
    }

    /// `fmi3GetFloat64`.
    fn fmi3GetFloat64(
        instance: fmi3Instance,
        valueReferences: *const fmi3ValueReference,
        nValueReferences: usize,
        values: *mut fmi3Float64,
        nValues: usize,
    ) -> fmi3Status as call {
        let refs = ValueRefs::fmi3(valueReferences, nValueReferences, nValues);
        unsafe { entry::get_values(instance, call, refs, values, Instance::<M>::get_reals) }
    }

    /// `fmi3GetInt32`.
    fn fmi3GetInt32(
        instance: fmi3Instance,
        valueReferences: *const fmi3ValueReference,
        nValueReferences: usize,
        values: *mut fmi3Int32,
        nValues: usize,
    ) -> fmi3Status as call {
        let refs = ValueRefs::fmi3(valueReferences, nValueReferences, nValues);
        unsafe { entry::get_values(instance, call, refs, values, Instance::<M>::get_integers) }
    }

    /// `fmi3GetBoolean`.
    fn fmi3GetBoolean(
        instance: fmi3Instance,
        valueReferences: *const fmi3ValueReference,
        nValueReferences: usize,
        values: *mut fmi3Boolean,
        nValues: usize,
    ) -> fmi3Status as call {
        let refs = ValueRefs::fmi3(valueReferences, nValueReferences, nValues);
        unsafe { entry::get_values(instance, call, refs, values, Instance::<M>::get_booleans) }
    }

    /// `fmi3SetFloat64`.
    fn fmi3SetFloat64(
        instance: fmi3Instance,
        valueReferences: *const fmi3ValueReference,
        nValueReferences: usize,
        values: *const fmi3Float64,
        nValues: usize,
    ) -> fmi3Status as call {
        let refs = ValueRefs::fmi3(valueReferences, nValueReferences, nValues);
        unsafe { entry::set_values::<M, _>(instance, call, refs, values, Value::Real) }
    }

    /// `fmi3SetInt32`.
    fn fmi3SetInt32(
        instance: fmi3Instance,
        valueReferences: *const fmi3ValueReference,
        nValueReferences: usize,
        values: *const fmi3Int32,
        nValues: usize,
    ) -> fmi3Status as call {
        let refs = ValueRefs::fmi3(valueReferences, nValueReferences, nValues);
        unsafe { entry::set_values::<M, _>(instance, call, refs, values, Value::Integer) }
    }

    /// `fmi3SetBoolean`.
    fn fmi3SetBoolean(
        instance: fmi3Instance,
        valueReferences: *const fmi3ValueReference,
        nValueReferences: usize,
        values: *const fmi3Boolean,
        nValues: usize,
    ) -> fmi3Status as call {
        let refs = ValueRefs::fmi3(valueReferences, nValueReferences, nValues);
        // Read as bytes: a C `bool` other than 0/1 is not a valid Rust bool.
        let bytes = values as *const u8;
        let to_value = |x: u8| Value::Boolean(x != 0);
        unsafe { entry::set_values::<M, _>(instance, call, refs, bytes, to_value) }
    }

    /// `fmi3GetFMUState`: allocates a new state, or overwrites `*FMUState` if non-null.
    fn fmi3GetFMUState(instance: fmi3Instance, FMUState: *mut fmi3FMUState) -> fmi3Status as call {
        unsafe { state::get::<M>(instance, call, "FMUState", FMUState) }
    }

    /// `fmi3SetFMUState`.
    fn fmi3SetFMUState(instance: fmi3Instance, FMUState: fmi3FMUState) -> fmi3Status as call {
        unsafe { state::set::<M>(instance, call, "FMUState", FMUState) }
    }

    /// `fmi3FreeFMUState`.
    fn fmi3FreeFMUState(instance: fmi3Instance, FMUState: *mut fmi3FMUState) -> fmi3Status as call {
        unsafe { state::free::<M>(instance, call, "FMUState", FMUState) }
    }

    /// `fmi3SerializedFMUStateSize`.
    fn fmi3SerializedFMUStateSize(
        instance: fmi3Instance,
        FMUState: fmi3FMUState,
        size: *mut usize,
    ) -> fmi3Status as call {
        unsafe { state::serialized_size::<M>(instance, call, "FMUState", FMUState, size) }
    }

    /// `fmi3SerializeFMUState`.
    fn fmi3SerializeFMUState(
        instance: fmi3Instance,
        FMUState: fmi3FMUState,
        serializedState: *mut fmi3Byte,
        size: usize,
    ) -> fmi3Status as call {
        let out = serializedState;
        unsafe { state::serialize_into::<M>(instance, call, "FMUState", FMUState, out, size) }
    }

    /// `fmi3DeserializeFMUState`.
    fn fmi3DeserializeFMUState(
        instance: fmi3Instance,
        serializedState: *const fmi3Byte,
        size: usize,
        FMUState: *mut fmi3FMUState,
    ) -> fmi3Status as call {
        let bytes = serializedState;
        unsafe { state::deserialize_into::<M>(instance, call, "FMUState", bytes, size, FMUState) }
    }

    /// `fmi3DoStep`: synchronous, no events, no early return.
    fn fmi3DoStep(
        instance: fmi3Instance,
        currentCommunicationPoint: fmi3Float64,
        communicationStepSize: fmi3Float64,
        _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
        eventHandlingNeeded: *mut fmi3Boolean,
        terminateSimulation: *mut fmi3Boolean,
        earlyReturn: *mut fmi3Boolean,
        lastSuccessfulTime: *mut fmi3Float64,
    ) -> fmi3Status as call {
        unsafe {
            with_instance::<M>(instance, call, |inst| {
                for (p, n) in [
                    (eventHandlingNeeded, "eventHandlingNeeded"),
                    (terminateSimulation, "terminateSimulation"),
                    (earlyReturn, "earlyReturn"),
                ] {
                    if p.is_null() {
                        return inst.null(call, n);
                    }
                }
                if lastSuccessfulTime.is_null() {
                    return inst.null(call, "lastSuccessfulTime");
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
}
