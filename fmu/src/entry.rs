//! Bodies shared by the FMI 2 and FMI 3 entry points (`fmi2.rs`, `fmi3.rs`): debug
//! logging, the instance name and token checks of instantiation, getting and setting
//! arrays of scalars, and the refusals of what this FMU does not support. Each takes the
//! entry point's name (`call`) for its messages and the version's spelling of the
//! argument names.

use std::ffi::{c_char, c_void};

use crate::ffi::{c_str, slice, slice_mut, with_instance};
use crate::instance::Instance;
use crate::model::FmuModel;
use crate::model_description::instantiation_token;
use crate::types::FmiResult;
use crate::variables::{Value, VarType};

/// `SetDebugLogging`: the category names from the C array, then the instance's switch.
///
/// # Safety
/// `c` is an instance handle of model `M` or null; `categories` is null or points to
/// `n` C strings (each null or valid).
pub unsafe fn set_debug_logging<M: FmuModel>(
    c: *mut c_void,
    call: &str,
    on: bool,
    n: usize,
    categories: *const *const c_char,
) -> u32 {
    unsafe {
        with_instance::<M>(c, call, |inst| {
            let Some(cats) = slice(categories, n) else {
                return inst.null(call, "categories");
            };
            let mut names = Vec::with_capacity(cats.len());
            for &p in cats {
                match c_str(p) {
                    Some(s) => names.push(s),
                    None => return inst.null(call, "categories[i]"),
                }
            }
            inst.set_debug_logging(on, &names)
        })
    }
}

/// Instantiation: the instance name must be a non-empty string.
pub fn check_instance_name<M: FmuModel>(
    inst: &mut Instance<M>,
    call: &str,
    name: Option<&str>,
) -> FmiResult {
    if name.is_none_or(|n| n.trim().is_empty()) {
        return inst.fail(call, "instanceName must be a non-empty string");
    }
    Ok(())
}

/// Instantiation: the token the importer read from the archive (`what`: `fmuGUID`,
/// `instantiationToken`) must be this binary's.
pub fn check_token<M: FmuModel>(
    inst: &mut Instance<M>,
    call: &str,
    what: &str,
    given: Option<String>,
) -> FmiResult {
    let token = instantiation_token::<M>();
    match given {
        Some(g) if g == token => Ok(()),
        Some(g) => {
            let served = if crate::dispatch::serves::<M>() {
                crate::dispatch::served_tokens()
            } else {
                format!("{} {token}", M::MODEL_NAME)
            };
            inst.fail(
                call,
                format!(
                    "{what} \"{g}\" does not match this binary's {token} (the modelDescription.xml read is not this binary's; the models this binary serves: {served})"
                ),
            )
        }
        None => inst.null(call, what),
    }
}

/// The value references of a getter or setter as the C call passes them, with the
/// number of values (FMI 3 passes it, FMI 2 has one per reference) and the argument
/// names in the version's spelling, for messages.
pub struct ValueRefs {
    vrs: *const u32,
    nvr: usize,
    n_values: Option<usize>,
    names: [&'static str; 2],
}

impl ValueRefs {
    /// FMI 2: `(vr, nvr)`, one value each.
    pub fn fmi2(vr: *const u32, nvr: usize) -> Self {
        Self {
            vrs: vr,
            nvr,
            n_values: None,
            names: ["vr", "value"],
        }
    }

    /// FMI 3: `(valueReferences, nValueReferences)` and `nValues`.
    pub fn fmi3(value_references: *const u32, n_value_references: usize, n_values: usize) -> Self {
        Self {
            vrs: value_references,
            nvr: n_value_references,
            n_values: Some(n_values),
            names: ["valueReferences", "values"],
        }
    }

    /// Checks that every variable is a scalar (FMI 3: `nValues` = `nValueReferences`),
    /// then the pointer (naming it when null); returns the value references and the
    /// number of values.
    ///
    /// # Safety
    /// The pointer is null or points to `nvr` value references.
    unsafe fn check<'a, M: FmuModel>(
        &self,
        inst: &mut Instance<M>,
        call: &str,
    ) -> FmiResult<(&'a [u32], usize)> {
        let nvr = self.nvr;
        if let Some(n) = self.n_values
            && n != nvr
        {
            return inst.fail(
                call,
                format!(
                    "nValues = {n} must equal nValueReferences = {nvr}: every variable is a scalar"
                ),
            );
        }
        match unsafe { slice(self.vrs, nvr) } {
            Some(vrs) => Ok((vrs, nvr)),
            None => inst.null(call, self.names[0]),
        }
    }
}

/// A getter: the value references (see [`ValueRefs`]), the value pointer (named when
/// null), then `get` (e.g. [`Instance::get_reals`]) fills the values.
///
/// # Safety
/// `c` is an instance handle of model `M` or null; the pointers are null or point to as
/// many elements as the call says.
pub unsafe fn get_values<M: FmuModel, T>(
    c: *mut c_void,
    call: &str,
    refs: ValueRefs,
    values: *mut T,
    get: impl FnOnce(&mut Instance<M>, &str, &[u32], &mut [T]) -> FmiResult,
) -> u32 {
    unsafe {
        with_instance::<M>(c, call, |inst| {
            let (vrs, n) = refs.check(inst, call)?;
            match slice_mut(values, n) {
                Some(out) => get(inst, call, vrs, out),
                None => inst.null(call, refs.names[1]),
            }
        })
    }
}

/// A setter: the value references (see [`ValueRefs`]), the value pointer (named when
/// null), then sets each value converted by `to_value`.
///
/// # Safety
/// As [`get_values`].
pub unsafe fn set_values<M: FmuModel, T: Copy>(
    c: *mut c_void,
    call: &str,
    refs: ValueRefs,
    values: *const T,
    to_value: impl Fn(T) -> Value,
) -> u32 {
    unsafe {
        with_instance::<M>(c, call, |inst| {
            let (vrs, n) = refs.check(inst, call)?;
            match slice(values, n) {
                Some(vals) => inst.set_values(call, vrs, vals.iter().map(|&x| to_value(x))),
                None => inst.null(call, refs.names[1]),
            }
        })
    }
}

/// A function this FMU does not provide: logs `call: {message}` and returns `Error`.
///
/// # Safety
/// `c` is an instance handle of model `M` or null.
pub unsafe fn unsupported<M: FmuModel>(c: *mut c_void, call: &str, message: &str) -> u32 {
    unsafe { with_instance::<M>(c, call, |inst| inst.fail(call, message)) }
}

/// A getter or setter of a type the model has no variables of (`ty`, in FMI 3 spelling):
/// OK for an empty list, an error naming the first value reference otherwise.
///
/// # Safety
/// `c` is an instance handle of model `M` or null; `vrs` is null or points to `nvr`
/// value references.
pub unsafe fn no_such_type<M: FmuModel>(
    c: *mut c_void,
    call: &str,
    vrs: *const u32,
    nvr: usize,
    ty: &str,
) -> u32 {
    unsafe {
        with_instance::<M>(c, call, |inst| {
            let Some(vrs) = slice(vrs, nvr) else {
                return inst.null(call, "valueReferences");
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
