//! Every exported FMI function has exactly the type the official headers give it: each
//! export is assigned to the bindgen type of `fmi2Functions.h` / `fmi3Functions.h` from
//! the `fmi-sys` crate, so a wrong argument or return type fails to compile. The
//! symbol count in the built library is checked too.

mod common;

use hydromuscle_fmu::fmi2;
use hydromuscle_fmu::fmi3;

const FMI2: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

const FMI3: [&str; 75] = [
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];

#[test]
fn fmi2_exports_match_the_headers() {
    use fmi_sys::fmi2 as h;
    let typed = [
        h::fmi2GetTypesPlatformTYPE::Some(fmi2::fmi2GetTypesPlatform).is_some(),
        h::fmi2GetVersionTYPE::Some(fmi2::fmi2GetVersion).is_some(),
        h::fmi2SetDebugLoggingTYPE::Some(fmi2::fmi2SetDebugLogging).is_some(),
        // fmi2Instantiate takes the callback struct, a nominal type: see `callback_struct_layout`.
        instantiate_matches(),
        h::fmi2FreeInstanceTYPE::Some(fmi2::fmi2FreeInstance).is_some(),
        h::fmi2SetupExperimentTYPE::Some(fmi2::fmi2SetupExperiment).is_some(),
        h::fmi2EnterInitializationModeTYPE::Some(fmi2::fmi2EnterInitializationMode).is_some(),
        h::fmi2ExitInitializationModeTYPE::Some(fmi2::fmi2ExitInitializationMode).is_some(),
        h::fmi2TerminateTYPE::Some(fmi2::fmi2Terminate).is_some(),
        h::fmi2ResetTYPE::Some(fmi2::fmi2Reset).is_some(),
        h::fmi2GetRealTYPE::Some(fmi2::fmi2GetReal).is_some(),
        h::fmi2GetIntegerTYPE::Some(fmi2::fmi2GetInteger).is_some(),
        h::fmi2GetBooleanTYPE::Some(fmi2::fmi2GetBoolean).is_some(),
        h::fmi2GetStringTYPE::Some(fmi2::fmi2GetString).is_some(),
        h::fmi2SetRealTYPE::Some(fmi2::fmi2SetReal).is_some(),
        h::fmi2SetIntegerTYPE::Some(fmi2::fmi2SetInteger).is_some(),
        h::fmi2SetBooleanTYPE::Some(fmi2::fmi2SetBoolean).is_some(),
        h::fmi2SetStringTYPE::Some(fmi2::fmi2SetString).is_some(),
        h::fmi2GetFMUstateTYPE::Some(fmi2::fmi2GetFMUstate).is_some(),
        h::fmi2SetFMUstateTYPE::Some(fmi2::fmi2SetFMUstate).is_some(),
        h::fmi2FreeFMUstateTYPE::Some(fmi2::fmi2FreeFMUstate).is_some(),
        h::fmi2SerializedFMUstateSizeTYPE::Some(fmi2::fmi2SerializedFMUstateSize).is_some(),
        h::fmi2SerializeFMUstateTYPE::Some(fmi2::fmi2SerializeFMUstate).is_some(),
        h::fmi2DeSerializeFMUstateTYPE::Some(fmi2::fmi2DeSerializeFMUstate).is_some(),
        h::fmi2GetDirectionalDerivativeTYPE::Some(fmi2::fmi2GetDirectionalDerivative).is_some(),
        h::fmi2SetRealInputDerivativesTYPE::Some(fmi2::fmi2SetRealInputDerivatives).is_some(),
        h::fmi2GetRealOutputDerivativesTYPE::Some(fmi2::fmi2GetRealOutputDerivatives).is_some(),
        h::fmi2DoStepTYPE::Some(fmi2::fmi2DoStep).is_some(),
        h::fmi2CancelStepTYPE::Some(fmi2::fmi2CancelStep).is_some(),
        h::fmi2GetStatusTYPE::Some(fmi2::fmi2GetStatus).is_some(),
        h::fmi2GetRealStatusTYPE::Some(fmi2::fmi2GetRealStatus).is_some(),
        h::fmi2GetIntegerStatusTYPE::Some(fmi2::fmi2GetIntegerStatus).is_some(),
        h::fmi2GetBooleanStatusTYPE::Some(fmi2::fmi2GetBooleanStatus).is_some(),
        h::fmi2GetStringStatusTYPE::Some(fmi2::fmi2GetStringStatus).is_some(),
    ];
    assert_eq!(typed.len(), FMI2.len());
}

#[test]
fn fmi3_exports_match_the_headers() {
    use fmi_sys::fmi3 as h;
    let typed = [
        h::fmi3GetVersionTYPE::Some(fmi3::fmi3GetVersion).is_some(),
        h::fmi3SetDebugLoggingTYPE::Some(fmi3::fmi3SetDebugLogging).is_some(),
        h::fmi3InstantiateModelExchangeTYPE::Some(fmi3::fmi3InstantiateModelExchange).is_some(),
        h::fmi3InstantiateCoSimulationTYPE::Some(fmi3::fmi3InstantiateCoSimulation).is_some(),
        h::fmi3InstantiateScheduledExecutionTYPE::Some(fmi3::fmi3InstantiateScheduledExecution)
            .is_some(),
        h::fmi3FreeInstanceTYPE::Some(fmi3::fmi3FreeInstance).is_some(),
        h::fmi3EnterInitializationModeTYPE::Some(fmi3::fmi3EnterInitializationMode).is_some(),
        h::fmi3ExitInitializationModeTYPE::Some(fmi3::fmi3ExitInitializationMode).is_some(),
        h::fmi3EnterEventModeTYPE::Some(hydromuscle_fmu::fmi3EnterEventMode).is_some(),
        h::fmi3TerminateTYPE::Some(fmi3::fmi3Terminate).is_some(),
        h::fmi3ResetTYPE::Some(fmi3::fmi3Reset).is_some(),
        h::fmi3GetFloat32TYPE::Some(hydromuscle_fmu::fmi3GetFloat32).is_some(),
        h::fmi3GetFloat64TYPE::Some(fmi3::fmi3GetFloat64).is_some(),
        h::fmi3GetInt8TYPE::Some(hydromuscle_fmu::fmi3GetInt8).is_some(),
        h::fmi3GetUInt8TYPE::Some(hydromuscle_fmu::fmi3GetUInt8).is_some(),
        h::fmi3GetInt16TYPE::Some(hydromuscle_fmu::fmi3GetInt16).is_some(),
        h::fmi3GetUInt16TYPE::Some(hydromuscle_fmu::fmi3GetUInt16).is_some(),
        h::fmi3GetInt32TYPE::Some(fmi3::fmi3GetInt32).is_some(),
        h::fmi3GetUInt32TYPE::Some(hydromuscle_fmu::fmi3GetUInt32).is_some(),
        h::fmi3GetInt64TYPE::Some(hydromuscle_fmu::fmi3GetInt64).is_some(),
        h::fmi3GetUInt64TYPE::Some(hydromuscle_fmu::fmi3GetUInt64).is_some(),
        h::fmi3GetBooleanTYPE::Some(fmi3::fmi3GetBoolean).is_some(),
        h::fmi3GetStringTYPE::Some(hydromuscle_fmu::fmi3GetString).is_some(),
        h::fmi3GetBinaryTYPE::Some(hydromuscle_fmu::fmi3GetBinary).is_some(),
        h::fmi3GetClockTYPE::Some(hydromuscle_fmu::fmi3GetClock).is_some(),
        h::fmi3SetFloat32TYPE::Some(hydromuscle_fmu::fmi3SetFloat32).is_some(),
        h::fmi3SetFloat64TYPE::Some(fmi3::fmi3SetFloat64).is_some(),
        h::fmi3SetInt8TYPE::Some(hydromuscle_fmu::fmi3SetInt8).is_some(),
        h::fmi3SetUInt8TYPE::Some(hydromuscle_fmu::fmi3SetUInt8).is_some(),
        h::fmi3SetInt16TYPE::Some(hydromuscle_fmu::fmi3SetInt16).is_some(),
        h::fmi3SetUInt16TYPE::Some(hydromuscle_fmu::fmi3SetUInt16).is_some(),
        h::fmi3SetInt32TYPE::Some(fmi3::fmi3SetInt32).is_some(),
        h::fmi3SetUInt32TYPE::Some(hydromuscle_fmu::fmi3SetUInt32).is_some(),
        h::fmi3SetInt64TYPE::Some(hydromuscle_fmu::fmi3SetInt64).is_some(),
        h::fmi3SetUInt64TYPE::Some(hydromuscle_fmu::fmi3SetUInt64).is_some(),
        h::fmi3SetBooleanTYPE::Some(fmi3::fmi3SetBoolean).is_some(),
        h::fmi3SetStringTYPE::Some(hydromuscle_fmu::fmi3SetString).is_some(),
        h::fmi3SetBinaryTYPE::Some(hydromuscle_fmu::fmi3SetBinary).is_some(),
        h::fmi3SetClockTYPE::Some(hydromuscle_fmu::fmi3SetClock).is_some(),
        h::fmi3GetNumberOfVariableDependenciesTYPE::Some(
            hydromuscle_fmu::fmi3GetNumberOfVariableDependencies,
        )
        .is_some(),
        h::fmi3GetVariableDependenciesTYPE::Some(hydromuscle_fmu::fmi3GetVariableDependencies)
            .is_some(),
        h::fmi3GetFMUStateTYPE::Some(fmi3::fmi3GetFMUState).is_some(),
        h::fmi3SetFMUStateTYPE::Some(fmi3::fmi3SetFMUState).is_some(),
        h::fmi3FreeFMUStateTYPE::Some(fmi3::fmi3FreeFMUState).is_some(),
        h::fmi3SerializedFMUStateSizeTYPE::Some(fmi3::fmi3SerializedFMUStateSize).is_some(),
        h::fmi3SerializeFMUStateTYPE::Some(fmi3::fmi3SerializeFMUState).is_some(),
        h::fmi3DeserializeFMUStateTYPE::Some(fmi3::fmi3DeserializeFMUState).is_some(),
        h::fmi3GetDirectionalDerivativeTYPE::Some(hydromuscle_fmu::fmi3GetDirectionalDerivative)
            .is_some(),
        h::fmi3GetAdjointDerivativeTYPE::Some(hydromuscle_fmu::fmi3GetAdjointDerivative).is_some(),
        h::fmi3EnterConfigurationModeTYPE::Some(hydromuscle_fmu::fmi3EnterConfigurationMode)
            .is_some(),
        h::fmi3ExitConfigurationModeTYPE::Some(hydromuscle_fmu::fmi3ExitConfigurationMode)
            .is_some(),
        h::fmi3GetIntervalDecimalTYPE::Some(hydromuscle_fmu::fmi3GetIntervalDecimal).is_some(),
        h::fmi3GetIntervalFractionTYPE::Some(hydromuscle_fmu::fmi3GetIntervalFraction).is_some(),
        h::fmi3GetShiftDecimalTYPE::Some(hydromuscle_fmu::fmi3GetShiftDecimal).is_some(),
        h::fmi3GetShiftFractionTYPE::Some(hydromuscle_fmu::fmi3GetShiftFraction).is_some(),
        h::fmi3SetIntervalDecimalTYPE::Some(hydromuscle_fmu::fmi3SetIntervalDecimal).is_some(),
        h::fmi3SetIntervalFractionTYPE::Some(hydromuscle_fmu::fmi3SetIntervalFraction).is_some(),
        h::fmi3SetShiftDecimalTYPE::Some(hydromuscle_fmu::fmi3SetShiftDecimal).is_some(),
        h::fmi3SetShiftFractionTYPE::Some(hydromuscle_fmu::fmi3SetShiftFraction).is_some(),
        h::fmi3EvaluateDiscreteStatesTYPE::Some(hydromuscle_fmu::fmi3EvaluateDiscreteStates)
            .is_some(),
        h::fmi3UpdateDiscreteStatesTYPE::Some(hydromuscle_fmu::fmi3UpdateDiscreteStates).is_some(),
        h::fmi3EnterContinuousTimeModeTYPE::Some(hydromuscle_fmu::fmi3EnterContinuousTimeMode)
            .is_some(),
        h::fmi3CompletedIntegratorStepTYPE::Some(hydromuscle_fmu::fmi3CompletedIntegratorStep)
            .is_some(),
        h::fmi3SetTimeTYPE::Some(hydromuscle_fmu::fmi3SetTime).is_some(),
        h::fmi3SetContinuousStatesTYPE::Some(hydromuscle_fmu::fmi3SetContinuousStates).is_some(),
        h::fmi3GetContinuousStateDerivativesTYPE::Some(
            hydromuscle_fmu::fmi3GetContinuousStateDerivatives,
        )
        .is_some(),
        h::fmi3GetEventIndicatorsTYPE::Some(hydromuscle_fmu::fmi3GetEventIndicators).is_some(),
        h::fmi3GetContinuousStatesTYPE::Some(hydromuscle_fmu::fmi3GetContinuousStates).is_some(),
        h::fmi3GetNominalsOfContinuousStatesTYPE::Some(
            hydromuscle_fmu::fmi3GetNominalsOfContinuousStates,
        )
        .is_some(),
        h::fmi3GetNumberOfEventIndicatorsTYPE::Some(
            hydromuscle_fmu::fmi3GetNumberOfEventIndicators,
        )
        .is_some(),
        h::fmi3GetNumberOfContinuousStatesTYPE::Some(
            hydromuscle_fmu::fmi3GetNumberOfContinuousStates,
        )
        .is_some(),
        h::fmi3EnterStepModeTYPE::Some(fmi3::fmi3EnterStepMode).is_some(),
        h::fmi3GetOutputDerivativesTYPE::Some(hydromuscle_fmu::fmi3GetOutputDerivatives).is_some(),
        h::fmi3DoStepTYPE::Some(fmi3::fmi3DoStep).is_some(),
        h::fmi3ActivateModelPartitionTYPE::Some(hydromuscle_fmu::fmi3ActivateModelPartition)
            .is_some(),
    ];
    assert_eq!(typed.len(), FMI3.len());
}

/// The shared library exports every name (fmpy looks them all up when it loads it).
#[test]
fn shared_library_exports_all_109_symbols() {
    let lib = unsafe { libloading::Library::new(common::shared_library()) }.expect("dlopen");
    for name in FMI2.iter().chain(FMI3.iter()) {
        let sym: Result<libloading::Symbol<'_, *const ()>, _> = unsafe { lib.get(name.as_bytes()) };
        assert!(sym.is_ok(), "{name} is not exported");
    }
}

/// `fmi2Instantiate`'s type with the header's callback struct swapped for ours, whose
/// layout `callback_struct_layout` checks field by field.
fn instantiate_matches() -> bool {
    type Ours = unsafe extern "C" fn(
        fmi_sys::fmi2::fmi2String,
        fmi_sys::fmi2::fmi2Type,
        fmi_sys::fmi2::fmi2String,
        fmi_sys::fmi2::fmi2String,
        *const hydromuscle_fmu::types::fmi2CallbackFunctions,
        fmi_sys::fmi2::fmi2Boolean,
        fmi_sys::fmi2::fmi2Boolean,
    ) -> fmi_sys::fmi2::fmi2Component;
    let f: Ours = fmi2::fmi2Instantiate;
    let _ = f;
    true
}

#[test]
fn callback_struct_layout() {
    use hydromuscle_fmu::types::fmi2CallbackFunctions as Ours;
    use std::mem::{align_of, offset_of, size_of};
    type Theirs = fmi_sys::fmi2::fmi2CallbackFunctions;
    assert_eq!(size_of::<Ours>(), size_of::<Theirs>());
    assert_eq!(align_of::<Ours>(), align_of::<Theirs>());
    assert_eq!(offset_of!(Ours, logger), offset_of!(Theirs, logger));
    assert_eq!(
        offset_of!(Ours, allocateMemory),
        offset_of!(Theirs, allocateMemory)
    );
    assert_eq!(offset_of!(Ours, freeMemory), offset_of!(Theirs, freeMemory));
    assert_eq!(
        offset_of!(Ours, stepFinished),
        offset_of!(Theirs, stepFinished)
    );
    assert_eq!(
        offset_of!(Ours, componentEnvironment),
        offset_of!(Theirs, componentEnvironment)
    );
    // The logger itself has the header's (variadic) type.
    let l: fmi_sys::fmi2::fmi2CallbackLogger = None;
    let _: hydromuscle_fmu::types::fmi2CallbackLogger = l;
}
