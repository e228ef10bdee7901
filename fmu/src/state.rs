//! FMU state: get / set / free by cloning the model, serialize / deserialize with serde
//! (MessagePack: self-describing, so the models' internally tagged enums round-trip, and
//! every `f64` is stored as its 8 bytes, so a restored state redoes a step with
//! bit-identical outputs). The `*FMUState` entry points of both versions share the
//! bodies at the end of this file.
//!
//! A deserialized state comes from outside: besides the token, it is checked as a whole
//! before it is accepted ([`Instance::check_restored`]): every number finite
//! ([`crate::finite`]), the instance's time inside the supported range and its clock
//! consistent with it, and the model's own checks ([`FmuModel::validate_state`]: the
//! checks of initialisation on its parameters, and its invariants). A state that passes
//! cannot make a later call fail or panic.

use std::ffi::c_void;

use serde::{Deserialize, Serialize};

use crate::ffi::{slice, slice_mut, with_instance};
use crate::instance::{Instance, MAX_TIME, to_ns};
use crate::model::FmuModel;
use crate::model_description::instantiation_token;
use crate::state_machine::{ModelState, mask};
use crate::types::FmiResult;
use crate::variables::Value;

/// A saved instance state of model `M` (what an FMU state pointer points to).
#[derive(Clone, Serialize, Deserialize)]
#[serde(bound = "M: FmuModel")]
pub struct Snapshot<M: FmuModel> {
    /// Instantiation token of the binary that wrote it.
    pub token: String,
    /// State machine state.
    pub state: ModelState,
    /// Instance time, s.
    pub time: f64,
    /// Start time, s.
    pub start_time: f64,
    /// Model clock, ns.
    pub clock_ns: i64,
    /// The model.
    pub model: M,
}

impl<M: FmuModel> Instance<M> {
    /// Takes a snapshot of the instance.
    pub fn snapshot(&mut self, call: &str) -> FmiResult<Snapshot<M>> {
        self.check_state(call, mask::GET_STATE)?;
        Ok(Snapshot {
            token: instantiation_token::<M>(),
            state: self.state,
            time: self.time,
            start_time: self.start_time,
            clock_ns: self.clock_ns,
            model: self.model.clone(),
        })
    }

    /// Restores a snapshot.
    pub fn restore(&mut self, call: &str, s: &Snapshot<M>) -> FmiResult {
        self.check_state(call, mask::SET_STATE)?;
        if s.token != instantiation_token::<M>() {
            return self.fail(call, "the FMU state was saved by a different model version");
        }
        self.state = s.state;
        self.time = s.time;
        self.start_time = s.start_time;
        self.clock_ns = s.clock_ns;
        self.model = s.model.clone();
        Ok(())
    }

    /// Overwrites an existing snapshot in place (so that `GetFMUState` on a non-null
    /// state reuses it, as the standard asks).
    pub fn snapshot_into(&mut self, call: &str, s: &mut Snapshot<M>) -> FmiResult {
        *s = self.snapshot(call)?;
        Ok(())
    }

    /// Checks a deserialized state: this binary's token, then the state as a whole
    /// (module docs); an error names what is wrong.
    pub fn check_restored(&mut self, call: &str, s: &Snapshot<M>) -> FmiResult {
        if s.token != instantiation_token::<M>() {
            return self.fail(
                call,
                "the serialized FMU state was written by a different model version",
            );
        }
        if let Err(e) = check_snapshot(s) {
            return self.fail(call, format!("the serialized FMU state is refused: {e}"));
        }
        Ok(())
    }
}

/// The checks of [`Instance::check_restored`] after the token.
fn check_snapshot<M: FmuModel>(s: &Snapshot<M>) -> Result<(), String> {
    if let Some((path, x)) = crate::finite::first_non_finite("state", s) {
        return Err(format!("{path} = {x} is not finite"));
    }
    for (name, t) in [("time", s.time), ("start_time", s.start_time)] {
        if t.abs() > MAX_TIME {
            return Err(format!(
                "state.{name} = {t} s is outside the supported range |t| <= {MAX_TIME:e} s"
            ));
        }
    }
    if (s.clock_ns - to_ns(s.time)).abs() > 1 {
        return Err(format!(
            "state.clock_ns = {} does not match state.time = {} s",
            s.clock_ns, s.time
        ));
    }
    // Every parameter and input as a setter would take it (first, as it names the
    // variable; a model whose lists are broken may not be readable yet: then its own
    // checks below say what is wrong).
    if let Ok(Some(e)) = crate::ffi::contain(|| out_of_declared_range(&s.model)) {
        return Err(e);
    }
    s.model.validate_state().map_err(|e| e.to_string())?;
    Ok(())
}

/// The first parameter or input of `model` outside its declared range, described.
fn out_of_declared_range<M: FmuModel>(model: &M) -> Option<String> {
    for v in M::table().variables().iter().filter(|v| v.settable()) {
        let value = model.get(v.access);
        let x = match value {
            Value::Real(x) => x,
            Value::Integer(i) => i as f64,
            Value::Boolean(_) => 0.0,
        };
        if !value.is_of(v.ty) || v.min.is_some_and(|m| x < m) || v.max.is_some_and(|m| x > m) {
            return Some(format!(
                "`{}` = {x} is outside its declared range [{}, {}]",
                v.name,
                v.min.map_or("-inf".to_string(), |m| m.to_string()),
                v.max.map_or("inf".to_string(), |m| m.to_string())
            ));
        }
    }
    None
}

/// Serializes a snapshot.
pub fn serialize<M: FmuModel>(s: &Snapshot<M>) -> Result<Vec<u8>, String> {
    rmp_serde::to_vec_named(s).map_err(|e| e.to_string())
}

/// Deserializes a snapshot written by [`serialize`].
pub fn deserialize<M: FmuModel>(bytes: &[u8]) -> Result<Snapshot<M>, String> {
    let mut de = rmp_serde::Deserializer::new(bytes);
    let s: Snapshot<M> = serde::Deserialize::deserialize(&mut de).map_err(|e| e.to_string())?;
    let rest = de.into_inner().len();
    if rest != 0 {
        return Err(format!("{rest} trailing bytes after the state"));
    }
    Ok(s)
}

// The bodies of the FMU-state entry points, shared by FMI 2 (`FMUstate`) and FMI 3
// (`FMUState`); `what` is the version's spelling of the state argument, for messages.

/// Runs `body` on the instance behind `c` and the state argument `state` (a null one is
/// an error naming `what`).
///
/// # Safety
/// `c` is an instance handle of model `M` or null; `state` is null or valid.
unsafe fn with_state<M: FmuModel, P>(
    c: *mut c_void,
    call: &str,
    what: &str,
    state: *mut P,
    body: impl FnOnce(&mut Instance<M>, &mut P) -> FmiResult,
) -> u32 {
    unsafe {
        with_instance::<M>(c, call, |inst| match state.as_mut() {
            Some(s) => body(inst, s),
            None => inst.null(call, what),
        })
    }
}

/// `GetFMUState`: allocates a new state, or overwrites `*state` if non-null.
///
/// # Safety
/// `c` is an instance handle of model `M` or null; `state` is null or points to null or
/// to a state of model `M`.
pub unsafe fn get<M: FmuModel>(
    c: *mut c_void,
    call: &str,
    what: &str,
    state: *mut *mut c_void,
) -> u32 {
    unsafe {
        with_state::<M, _>(c, call, what, state, |inst, state| {
            if state.is_null() {
                let s = inst.snapshot(call)?;
                *state = Box::into_raw(Box::new(s)) as *mut c_void;
                Ok(())
            } else {
                inst.snapshot_into(call, &mut *(*state as *mut Snapshot<M>))
            }
        })
    }
}

/// `SetFMUState`.
///
/// # Safety
/// As [`get`]; `state` is null or a state of model `M`.
pub unsafe fn set<M: FmuModel>(c: *mut c_void, call: &str, what: &str, state: *mut c_void) -> u32 {
    let state = state as *mut Snapshot<M>;
    unsafe { with_state::<M, _>(c, call, what, state, |inst, s| inst.restore(call, s)) }
}

/// `FreeFMUState`: frees `*state` and sets it to null.
///
/// # Safety
/// As [`get`].
pub unsafe fn free<M: FmuModel>(
    c: *mut c_void,
    call: &str,
    what: &str,
    state: *mut *mut c_void,
) -> u32 {
    unsafe {
        with_state::<M, _>(c, call, what, state, |_, state| {
            if !state.is_null() {
                drop(Box::from_raw(*state as *mut Snapshot<M>));
                *state = std::ptr::null_mut();
            }
            Ok(())
        })
    }
}

/// `SerializedFMUStateSize`.
///
/// # Safety
/// As [`set`]; `size` is null or writable.
pub unsafe fn serialized_size<M: FmuModel>(
    c: *mut c_void,
    call: &str,
    what: &str,
    state: *mut c_void,
    size: *mut usize,
) -> u32 {
    let state = state as *mut Snapshot<M>;
    unsafe {
        with_state::<M, _>(c, call, what, state, |inst, s| {
            if size.is_null() {
                return inst.null(call, "size");
            }
            match serialize(s) {
                Ok(b) => {
                    *size = b.len();
                    Ok(())
                }
                Err(e) => inst.fail(call, e),
            }
        })
    }
}

/// `SerializeFMUState` into `size` bytes at `out`.
///
/// # Safety
/// As [`set`]; `out` is null or points to `size` writable bytes.
pub unsafe fn serialize_into<M: FmuModel>(
    c: *mut c_void,
    call: &str,
    what: &str,
    state: *mut c_void,
    out: *mut u8,
    size: usize,
) -> u32 {
    let state = state as *mut Snapshot<M>;
    unsafe {
        with_state::<M, _>(c, call, what, state, |inst, s| {
            let Some(out) = slice_mut(out, size) else {
                return inst.null(call, "serializedState");
            };
            match serialize(s) {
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

/// `DeserializeFMUState` from `size` bytes at `bytes` into a new state or `*state`.
///
/// # Safety
/// As [`get`]; `bytes` is null or points to `size` readable bytes.
pub unsafe fn deserialize_into<M: FmuModel>(
    c: *mut c_void,
    call: &str,
    what: &str,
    bytes: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> u32 {
    unsafe {
        with_state::<M, _>(c, call, what, state, |inst, state| {
            let Some(bytes) = slice(bytes, size) else {
                return inst.null(call, "serializedState");
            };
            let s = match deserialize::<M>(bytes) {
                Ok(s) => s,
                Err(e) => return inst.fail(call, format!("not a state of this FMU: {e}")),
            };
            inst.check_restored(call, &s)?;
            if state.is_null() {
                *state = Box::into_raw(Box::new(s)) as *mut c_void;
            } else {
                *(*state as *mut Snapshot<M>) = s;
            }
            Ok(())
        })
    }
}
