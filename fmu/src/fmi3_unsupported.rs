//! FMI 3.0 functions outside this FMU's co-simulation interface (model exchange,
//! scheduled execution, clocks, event mode, derivatives, other variable types): each is
//! exported because importers look all 75 up, logs a message naming the call, and returns
//! `fmi3Error`.

#![allow(non_snake_case)]
#![allow(clippy::missing_safety_doc)]

use super::fmi3::{no_such_type, unsupported};
use crate::types::*;

/// `fmi3EnterEventMode`: not part of this FMU's co-simulation interface; logs and returns `fmi3Error`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterEventMode(instance: fmi3Instance) -> fmi3Status {
    unsupported(instance, "fmi3EnterEventMode")
}

/// `fmi3GetFloat32`: the model has no Float32 variables; any value reference is an error.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFloat32(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _values: *mut fmi3Float32,
    _nValues: usize,
) -> fmi3Status {
    unsafe {
        no_such_type(
            instance,
            "fmi3GetFloat32",
            _valueReferences,
            _nValueReferences,
            "Float32",
        )
    }
}

/// `fmi3GetInt8`: the model has no Int8 variables; any value reference is an error.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetInt8(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _values: *mut fmi3Int8,
    _nValues: usize,
) -> fmi3Status {
    unsafe {
        no_such_type(
            instance,
            "fmi3GetInt8",
            _valueReferences,
            _nValueReferences,
            "Int8",
        )
    }
}

/// `fmi3GetUInt8`: the model has no UInt8 variables; any value reference is an error.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetUInt8(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _values: *mut fmi3UInt8,
    _nValues: usize,
) -> fmi3Status {
    unsafe {
        no_such_type(
            instance,
            "fmi3GetUInt8",
            _valueReferences,
            _nValueReferences,
            "UInt8",
        )
    }
}

/// `fmi3GetInt16`: the model has no Int16 variables; any value reference is an error.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetInt16(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _values: *mut fmi3Int16,
    _nValues: usize,
) -> fmi3Status {
    unsafe {
        no_such_type(
            instance,
            "fmi3GetInt16",
            _valueReferences,
            _nValueReferences,
            "Int16",
        )
    }
}

/// `fmi3GetUInt16`: the model has no UInt16 variables; any value reference is an error.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetUInt16(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _values: *mut fmi3UInt16,
    _nValues: usize,
) -> fmi3Status {
    unsafe {
        no_such_type(
            instance,
            "fmi3GetUInt16",
            _valueReferences,
            _nValueReferences,
            "UInt16",
        )
    }
}

/// `fmi3GetUInt32`: the model has no UInt32 variables; any value reference is an error.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetUInt32(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _values: *mut fmi3UInt32,
    _nValues: usize,
) -> fmi3Status {
    unsafe {
        no_such_type(
            instance,
            "fmi3GetUInt32",
            _valueReferences,
            _nValueReferences,
            "UInt32",
        )
    }
}

/// `fmi3GetInt64`: the model has no Int64 variables; any value reference is an error.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetInt64(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _values: *mut fmi3Int64,
    _nValues: usize,
) -> fmi3Status {
    unsafe {
        no_such_type(
            instance,
            "fmi3GetInt64",
            _valueReferences,
            _nValueReferences,
            "Int64",
        )
    }
}

/// `fmi3GetUInt64`: the model has no UInt64 variables; any value reference is an error.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetUInt64(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _values: *mut fmi3UInt64,
    _nValues: usize,
) -> fmi3Status {
    unsafe {
        no_such_type(
            instance,
            "fmi3GetUInt64",
            _valueReferences,
            _nValueReferences,
            "UInt64",
        )
    }
}

/// `fmi3GetString`: the model has no String variables; any value reference is an error.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetString(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _values: *mut fmi3String,
    _nValues: usize,
) -> fmi3Status {
    unsafe {
        no_such_type(
            instance,
            "fmi3GetString",
            _valueReferences,
            _nValueReferences,
            "String",
        )
    }
}

/// `fmi3GetBinary`: the model has no Binary variables; any value reference is an error.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetBinary(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _valueSizes: *mut usize,
    _values: *mut fmi3Binary,
    _nValues: usize,
) -> fmi3Status {
    unsafe {
        no_such_type(
            instance,
            "fmi3GetBinary",
            _valueReferences,
            _nValueReferences,
            "Binary",
        )
    }
}

/// `fmi3GetClock`: the model has no Clock variables; any value reference is an error.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetClock(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _values: *mut fmi3Clock,
) -> fmi3Status {
    unsafe {
        no_such_type(
            instance,
            "fmi3GetClock",
            _valueReferences,
            _nValueReferences,
            "Clock",
        )
    }
}

/// `fmi3SetFloat32`: the model has no Float32 variables; any value reference is an error.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFloat32(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _values: *const fmi3Float32,
    _nValues: usize,
) -> fmi3Status {
    unsafe {
        no_such_type(
            instance,
            "fmi3SetFloat32",
            _valueReferences,
            _nValueReferences,
            "Float32",
        )
    }
}

/// `fmi3SetInt8`: the model has no Int8 variables; any value reference is an error.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetInt8(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _values: *const fmi3Int8,
    _nValues: usize,
) -> fmi3Status {
    unsafe {
        no_such_type(
            instance,
            "fmi3SetInt8",
            _valueReferences,
            _nValueReferences,
            "Int8",
        )
    }
}

/// `fmi3SetUInt8`: the model has no UInt8 variables; any value reference is an error.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetUInt8(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _values: *const fmi3UInt8,
    _nValues: usize,
) -> fmi3Status {
    unsafe {
        no_such_type(
            instance,
            "fmi3SetUInt8",
            _valueReferences,
            _nValueReferences,
            "UInt8",
        )
    }
}

/// `fmi3SetInt16`: the model has no Int16 variables; any value reference is an error.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetInt16(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _values: *const fmi3Int16,
    _nValues: usize,
) -> fmi3Status {
    unsafe {
        no_such_type(
            instance,
            "fmi3SetInt16",
            _valueReferences,
            _nValueReferences,
            "Int16",
        )
    }
}

/// `fmi3SetUInt16`: the model has no UInt16 variables; any value reference is an error.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetUInt16(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _values: *const fmi3UInt16,
    _nValues: usize,
) -> fmi3Status {
    unsafe {
        no_such_type(
            instance,
            "fmi3SetUInt16",
            _valueReferences,
            _nValueReferences,
            "UInt16",
        )
    }
}

/// `fmi3SetUInt32`: the model has no UInt32 variables; any value reference is an error.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetUInt32(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _values: *const fmi3UInt32,
    _nValues: usize,
) -> fmi3Status {
    unsafe {
        no_such_type(
            instance,
            "fmi3SetUInt32",
            _valueReferences,
            _nValueReferences,
            "UInt32",
        )
    }
}

/// `fmi3SetInt64`: the model has no Int64 variables; any value reference is an error.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetInt64(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _values: *const fmi3Int64,
    _nValues: usize,
) -> fmi3Status {
    unsafe {
        no_such_type(
            instance,
            "fmi3SetInt64",
            _valueReferences,
            _nValueReferences,
            "Int64",
        )
    }
}

/// `fmi3SetUInt64`: the model has no UInt64 variables; any value reference is an error.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetUInt64(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _values: *const fmi3UInt64,
    _nValues: usize,
) -> fmi3Status {
    unsafe {
        no_such_type(
            instance,
            "fmi3SetUInt64",
            _valueReferences,
            _nValueReferences,
            "UInt64",
        )
    }
}

/// `fmi3SetString`: the model has no String variables; any value reference is an error.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetString(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _values: *const fmi3String,
    _nValues: usize,
) -> fmi3Status {
    unsafe {
        no_such_type(
            instance,
            "fmi3SetString",
            _valueReferences,
            _nValueReferences,
            "String",
        )
    }
}

/// `fmi3SetBinary`: the model has no Binary variables; any value reference is an error.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetBinary(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _valueSizes: *const usize,
    _values: *const fmi3Binary,
    _nValues: usize,
) -> fmi3Status {
    unsafe {
        no_such_type(
            instance,
            "fmi3SetBinary",
            _valueReferences,
            _nValueReferences,
            "Binary",
        )
    }
}

/// `fmi3SetClock`: the model has no Clock variables; any value reference is an error.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetClock(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _values: *const fmi3Clock,
) -> fmi3Status {
    unsafe {
        no_such_type(
            instance,
            "fmi3SetClock",
            _valueReferences,
            _nValueReferences,
            "Clock",
        )
    }
}

/// `fmi3GetNumberOfVariableDependencies`: not part of this FMU's co-simulation interface; logs and returns `fmi3Error`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
    instance: fmi3Instance,
    _valueReference: fmi3ValueReference,
    _nDependencies: *mut usize,
) -> fmi3Status {
    unsupported(instance, "fmi3GetNumberOfVariableDependencies")
}

/// `fmi3GetVariableDependencies`: not part of this FMU's co-simulation interface; logs and returns `fmi3Error`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetVariableDependencies(
    instance: fmi3Instance,
    _dependent: fmi3ValueReference,
    _elementIndicesOfDependent: *mut usize,
    _independents: *mut fmi3ValueReference,
    _elementIndicesOfIndependents: *mut usize,
    _dependencyKinds: *mut fmi3DependencyKind,
    _nDependencies: usize,
) -> fmi3Status {
    unsupported(instance, "fmi3GetVariableDependencies")
}

/// `fmi3GetDirectionalDerivative`: not part of this FMU's co-simulation interface; logs and returns `fmi3Error`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
    instance: fmi3Instance,
    _unknowns: *const fmi3ValueReference,
    _nUnknowns: usize,
    _knowns: *const fmi3ValueReference,
    _nKnowns: usize,
    _seed: *const fmi3Float64,
    _nSeed: usize,
    _sensitivity: *mut fmi3Float64,
    _nSensitivity: usize,
) -> fmi3Status {
    unsupported(instance, "fmi3GetDirectionalDerivative")
}

/// `fmi3GetAdjointDerivative`: not part of this FMU's co-simulation interface; logs and returns `fmi3Error`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetAdjointDerivative(
    instance: fmi3Instance,
    _unknowns: *const fmi3ValueReference,
    _nUnknowns: usize,
    _knowns: *const fmi3ValueReference,
    _nKnowns: usize,
    _seed: *const fmi3Float64,
    _nSeed: usize,
    _sensitivity: *mut fmi3Float64,
    _nSensitivity: usize,
) -> fmi3Status {
    unsupported(instance, "fmi3GetAdjointDerivative")
}

/// `fmi3EnterConfigurationMode`: not part of this FMU's co-simulation interface; logs and returns `fmi3Error`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    unsupported(instance, "fmi3EnterConfigurationMode")
}

/// `fmi3ExitConfigurationMode`: not part of this FMU's co-simulation interface; logs and returns `fmi3Error`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ExitConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    unsupported(instance, "fmi3ExitConfigurationMode")
}

/// `fmi3GetIntervalDecimal`: not part of this FMU's co-simulation interface; logs and returns `fmi3Error`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetIntervalDecimal(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _intervals: *mut fmi3Float64,
    _qualifiers: *mut fmi3IntervalQualifier,
) -> fmi3Status {
    unsupported(instance, "fmi3GetIntervalDecimal")
}

/// `fmi3GetIntervalFraction`: not part of this FMU's co-simulation interface; logs and returns `fmi3Error`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetIntervalFraction(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _counters: *mut fmi3UInt64,
    _resolutions: *mut fmi3UInt64,
    _qualifiers: *mut fmi3IntervalQualifier,
) -> fmi3Status {
    unsupported(instance, "fmi3GetIntervalFraction")
}

/// `fmi3GetShiftDecimal`: not part of this FMU's co-simulation interface; logs and returns `fmi3Error`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetShiftDecimal(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _shifts: *mut fmi3Float64,
) -> fmi3Status {
    unsupported(instance, "fmi3GetShiftDecimal")
}

/// `fmi3GetShiftFraction`: not part of this FMU's co-simulation interface; logs and returns `fmi3Error`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetShiftFraction(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _counters: *mut fmi3UInt64,
    _resolutions: *mut fmi3UInt64,
) -> fmi3Status {
    unsupported(instance, "fmi3GetShiftFraction")
}

/// `fmi3SetIntervalDecimal`: not part of this FMU's co-simulation interface; logs and returns `fmi3Error`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetIntervalDecimal(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _intervals: *const fmi3Float64,
) -> fmi3Status {
    unsupported(instance, "fmi3SetIntervalDecimal")
}

/// `fmi3SetIntervalFraction`: not part of this FMU's co-simulation interface; logs and returns `fmi3Error`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetIntervalFraction(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _counters: *const fmi3UInt64,
    _resolutions: *const fmi3UInt64,
) -> fmi3Status {
    unsupported(instance, "fmi3SetIntervalFraction")
}

/// `fmi3SetShiftDecimal`: not part of this FMU's co-simulation interface; logs and returns `fmi3Error`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetShiftDecimal(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _shifts: *const fmi3Float64,
) -> fmi3Status {
    unsupported(instance, "fmi3SetShiftDecimal")
}

/// `fmi3SetShiftFraction`: not part of this FMU's co-simulation interface; logs and returns `fmi3Error`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetShiftFraction(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _counters: *const fmi3UInt64,
    _resolutions: *const fmi3UInt64,
) -> fmi3Status {
    unsupported(instance, "fmi3SetShiftFraction")
}

/// `fmi3EvaluateDiscreteStates`: not part of this FMU's co-simulation interface; logs and returns `fmi3Error`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(instance: fmi3Instance) -> fmi3Status {
    unsupported(instance, "fmi3EvaluateDiscreteStates")
}

/// `fmi3UpdateDiscreteStates`: not part of this FMU's co-simulation interface; logs and returns `fmi3Error`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
    instance: fmi3Instance,
    _discreteStatesNeedUpdate: *mut fmi3Boolean,
    _terminateSimulation: *mut fmi3Boolean,
    _nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
    _valuesOfContinuousStatesChanged: *mut fmi3Boolean,
    _nextEventTimeDefined: *mut fmi3Boolean,
    _nextEventTime: *mut fmi3Float64,
) -> fmi3Status {
    unsupported(instance, "fmi3UpdateDiscreteStates")
}

/// `fmi3EnterContinuousTimeMode`: not part of this FMU's co-simulation interface; logs and returns `fmi3Error`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(instance: fmi3Instance) -> fmi3Status {
    unsupported(instance, "fmi3EnterContinuousTimeMode")
}

/// `fmi3CompletedIntegratorStep`: not part of this FMU's co-simulation interface; logs and returns `fmi3Error`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
    instance: fmi3Instance,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    _enterEventMode: *mut fmi3Boolean,
    _terminateSimulation: *mut fmi3Boolean,
) -> fmi3Status {
    unsupported(instance, "fmi3CompletedIntegratorStep")
}

/// `fmi3SetTime`: not part of this FMU's co-simulation interface; logs and returns `fmi3Error`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetTime(instance: fmi3Instance, _time: fmi3Float64) -> fmi3Status {
    unsupported(instance, "fmi3SetTime")
}

/// `fmi3SetContinuousStates`: not part of this FMU's co-simulation interface; logs and returns `fmi3Error`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetContinuousStates(
    instance: fmi3Instance,
    _continuousStates: *const fmi3Float64,
    _nContinuousStates: usize,
) -> fmi3Status {
    unsupported(instance, "fmi3SetContinuousStates")
}

/// `fmi3GetContinuousStateDerivatives`: not part of this FMU's co-simulation interface; logs and returns `fmi3Error`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
    instance: fmi3Instance,
    _derivatives: *mut fmi3Float64,
    _nContinuousStates: usize,
) -> fmi3Status {
    unsupported(instance, "fmi3GetContinuousStateDerivatives")
}

/// `fmi3GetEventIndicators`: not part of this FMU's co-simulation interface; logs and returns `fmi3Error`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetEventIndicators(
    instance: fmi3Instance,
    _eventIndicators: *mut fmi3Float64,
    _nEventIndicators: usize,
) -> fmi3Status {
    unsupported(instance, "fmi3GetEventIndicators")
}

/// `fmi3GetContinuousStates`: not part of this FMU's co-simulation interface; logs and returns `fmi3Error`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetContinuousStates(
    instance: fmi3Instance,
    _continuousStates: *mut fmi3Float64,
    _nContinuousStates: usize,
) -> fmi3Status {
    unsupported(instance, "fmi3GetContinuousStates")
}

/// `fmi3GetNominalsOfContinuousStates`: not part of this FMU's co-simulation interface; logs and returns `fmi3Error`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
    instance: fmi3Instance,
    _nominals: *mut fmi3Float64,
    _nContinuousStates: usize,
) -> fmi3Status {
    unsupported(instance, "fmi3GetNominalsOfContinuousStates")
}

/// `fmi3GetNumberOfEventIndicators`: not part of this FMU's co-simulation interface; logs and returns `fmi3Error`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
    instance: fmi3Instance,
    _nEventIndicators: *mut usize,
) -> fmi3Status {
    unsupported(instance, "fmi3GetNumberOfEventIndicators")
}

/// `fmi3GetNumberOfContinuousStates`: not part of this FMU's co-simulation interface; logs and returns `fmi3Error`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
    instance: fmi3Instance,
    _nContinuousStates: *mut usize,
) -> fmi3Status {
    unsupported(instance, "fmi3GetNumberOfContinuousStates")
}

/// `fmi3GetOutputDerivatives`: not part of this FMU's co-simulation interface; logs and returns `fmi3Error`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetOutputDerivatives(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _orders: *const fmi3Int32,
    _values: *mut fmi3Float64,
    _nValues: usize,
) -> fmi3Status {
    unsupported(instance, "fmi3GetOutputDerivatives")
}

/// `fmi3ActivateModelPartition`: not part of this FMU's co-simulation interface; logs and returns `fmi3Error`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ActivateModelPartition(
    instance: fmi3Instance,
    _clockReference: fmi3ValueReference,
    _activationTime: fmi3Float64,
) -> fmi3Status {
    unsupported(instance, "fmi3ActivateModelPartition")
}
