//! The FMI 3.0 functions outside this FMU's co-simulation interface, as a table: each is
//! exported because importers look all 75 up, logs a message naming the call, and
//! returns `fmi3Error`. A row gives the name and the header's parameter types after the
//! instance (`tests/signatures.rs` checks them against `fmi3Functions.h`); getters and
//! setters of a type the model has no variables of also name the type, and accept an
//! empty list.

#![allow(non_snake_case)]
#![allow(clippy::missing_safety_doc)]

use crate::entry::{no_such_type, unsupported};
use crate::types::*;

macro_rules! unsupported_fmi3 {
    (
        no_variables_of_type { $($get:ident => $tyname:literal ($($gt:ty),*);)* }
        not_co_simulation { $($name:ident ($($t:ty),*);)* }
    ) => {
        $(
            #[doc = concat!("`", stringify!($get), "`: the model has no ", $tyname,
                " variables; any value reference is an error.")]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $get(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                $(_: $gt),*
            ) -> fmi3Status {
                let (served, instance) = unsafe { crate::dispatch::open(instance) };
                crate::with_served!(served, M => unsafe {
                    no_such_type::<M>(
                        instance,
                        stringify!($get),
                        valueReferences,
                        nValueReferences,
                        $tyname,
                    )
                })
            }
        )*
        $(
            #[doc = concat!("`", stringify!($name), "`: not part of this FMU's co-simulation \
                interface; logs and returns `fmi3Error`.")]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $name(instance: fmi3Instance, $(_: $t),*) -> fmi3Status {
                let message = "not supported by this co-simulation FMU";
                let (served, instance) = unsafe { crate::dispatch::open(instance) };
                crate::with_served!(served, M => unsafe {
                    unsupported::<M>(instance, stringify!($name), message)
                })
            }
        )*
    };
}

unsupported_fmi3! {
    no_variables_of_type {
        fmi3GetFloat32 => "Float32" (*mut fmi3Float32, usize);
        fmi3GetInt8 => "Int8" (*mut fmi3Int8, usize);
        fmi3GetUInt8 => "UInt8" (*mut fmi3UInt8, usize);
        fmi3GetInt16 => "Int16" (*mut fmi3Int16, usize);
        fmi3GetUInt16 => "UInt16" (*mut fmi3UInt16, usize);
        fmi3GetUInt32 => "UInt32" (*mut fmi3UInt32, usize);
        fmi3GetInt64 => "Int64" (*mut fmi3Int64, usize);
        fmi3GetUInt64 => "UInt64" (*mut fmi3UInt64, usize);
        fmi3GetString => "String" (*mut fmi3String, usize);
        fmi3GetBinary => "Binary" (*mut usize, *mut fmi3Binary, usize);
        fmi3GetClock => "Clock" (*mut fmi3Clock);
        fmi3SetFloat32 => "Float32" (*const fmi3Float32, usize);
        fmi3SetInt8 => "Int8" (*const fmi3Int8, usize);
        fmi3SetUInt8 => "UInt8" (*const fmi3UInt8, usize);
        fmi3SetInt16 => "Int16" (*const fmi3Int16, usize);
        fmi3SetUInt16 => "UInt16" (*const fmi3UInt16, usize);
        fmi3SetUInt32 => "UInt32" (*const fmi3UInt32, usize);
        fmi3SetInt64 => "Int64" (*const fmi3Int64, usize);
        fmi3SetUInt64 => "UInt64" (*const fmi3UInt64, usize);
        fmi3SetString => "String" (*const fmi3String, usize);
        fmi3SetBinary => "Binary" (*const usize, *const fmi3Binary, usize);
        fmi3SetClock => "Clock" (*const fmi3Clock);
    }
    not_co_simulation {
        fmi3EnterEventMode ();
        fmi3GetNumberOfVariableDependencies (fmi3ValueReference, *mut usize);
        fmi3GetVariableDependencies (fmi3ValueReference, *mut usize, *mut fmi3ValueReference,
            *mut usize, *mut fmi3DependencyKind, usize);
        fmi3GetDirectionalDerivative (*const fmi3ValueReference, usize, *const fmi3ValueReference,
            usize, *const fmi3Float64, usize, *mut fmi3Float64, usize);
        fmi3GetAdjointDerivative (*const fmi3ValueReference, usize, *const fmi3ValueReference,
            usize, *const fmi3Float64, usize, *mut fmi3Float64, usize);
        fmi3EnterConfigurationMode ();
        fmi3ExitConfigurationMode ();
        fmi3GetIntervalDecimal (*const fmi3ValueReference, usize, *mut fmi3Float64,
            *mut fmi3IntervalQualifier);
        fmi3GetIntervalFraction (*const fmi3ValueReference, usize, *mut fmi3UInt64,
            *mut fmi3UInt64, *mut fmi3IntervalQualifier);
        fmi3GetShiftDecimal (*const fmi3ValueReference, usize, *mut fmi3Float64);
        fmi3GetShiftFraction (*const fmi3ValueReference, usize, *mut fmi3UInt64, *mut fmi3UInt64);
        fmi3SetIntervalDecimal (*const fmi3ValueReference, usize, *const fmi3Float64);
        fmi3SetIntervalFraction (*const fmi3ValueReference, usize, *const fmi3UInt64,
            *const fmi3UInt64);
        fmi3SetShiftDecimal (*const fmi3ValueReference, usize, *const fmi3Float64);
        fmi3SetShiftFraction (*const fmi3ValueReference, usize, *const fmi3UInt64,
            *const fmi3UInt64);
        fmi3EvaluateDiscreteStates ();
        fmi3UpdateDiscreteStates (*mut fmi3Boolean, *mut fmi3Boolean, *mut fmi3Boolean,
            *mut fmi3Boolean, *mut fmi3Boolean, *mut fmi3Float64);
        fmi3EnterContinuousTimeMode ();
        fmi3CompletedIntegratorStep (fmi3Boolean, *mut fmi3Boolean, *mut fmi3Boolean);
        fmi3SetTime (fmi3Float64);
        fmi3SetContinuousStates (*const fmi3Float64, usize);
        fmi3GetContinuousStateDerivatives (*mut fmi3Float64, usize);
        fmi3GetEventIndicators (*mut fmi3Float64, usize);
        fmi3GetContinuousStates (*mut fmi3Float64, usize);
        fmi3GetNominalsOfContinuousStates (*mut fmi3Float64, usize);
        fmi3GetNumberOfEventIndicators (*mut usize);
        fmi3GetNumberOfContinuousStates (*mut usize);
        fmi3GetOutputDerivatives (*const fmi3ValueReference, usize, *const fmi3Int32,
            *mut fmi3Float64, usize);
        fmi3ActivateModelPartition (fmi3ValueReference, fmi3Float64);
    }
}
