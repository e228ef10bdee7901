//! The FMI instance shared by the FMI 2 and FMI 3 exports: state machine (an allowed-state
//! mask per API function, as in the Reference FMUs), logging through the importer's
//! callback, value access through the variable table, stepping, and panic containment.
//!
//! Error policy: a call with bad arguments (unknown value reference, NaN, out-of-range
//! value, wrong state, null pointer) returns `Error` and leaves the instance as it was,
//! so it stays usable. A failure inside the model during a step puts the instance in the
//! `Error` state, from which only getters, `Reset` and `FreeInstance` are allowed.

use std::ffi::{CString, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

use crate::model::HmbModel;
use crate::model_description::FmiVersion;
use crate::types::*;
use crate::variables::{Causality, Value, VarType, Variability, Variable, VariableTable};

/// Status common to FMI 2 and 3 (both number them 0..4 the same way).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
#[repr(u32)]
pub enum Status {
    /// All well.
    Ok = 0,
    /// Something to note, results usable.
    Warning = 1,
    /// The call could not be carried out (e.g. step size rejected).
    Discard = 2,
    /// The call failed; see the log.
    Error = 3,
    /// The instance is unusable.
    Fatal = 4,
}

/// Result of an instance call: `Err` carries the status to return after the message has
/// been logged.
pub type FmiResult<T = ()> = Result<T, Status>;

/// States of the FMI state machine (bit flags so that a function's allowed states are a mask).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[repr(u32)]
pub enum ModelState {
    /// After instantiate: parameters may be set.
    Instantiated = 1 << 0,
    /// Between enter and exit initialisation mode.
    InitializationMode = 1 << 1,
    /// Stepping (FMI 2 slaveInitialized, FMI 3 StepMode).
    StepMode = 1 << 2,
    /// After terminate.
    Terminated = 1 << 3,
    /// After a failed step: only getters, reset and free.
    Error = 1 << 4,
}

/// Allowed-state masks, one per group of API functions.
pub mod mask {
    use super::ModelState::*;
    /// Any state.
    pub const ANY: u32 = Instantiated as u32
        | InitializationMode as u32
        | StepMode as u32
        | Terminated as u32
        | Error as u32;
    /// `SetupExperiment`, `EnterInitializationMode`.
    pub const INSTANTIATED: u32 = Instantiated as u32;
    /// `ExitInitializationMode`.
    pub const INIT: u32 = InitializationMode as u32;
    /// `DoStep`, `Terminate`.
    pub const STEP: u32 = StepMode as u32;
    /// Getters.
    pub const GET: u32 =
        InitializationMode as u32 | StepMode as u32 | Terminated as u32 | Error as u32;
    /// Setters (each variable's variability narrows this further).
    pub const SET: u32 = Instantiated as u32 | InitializationMode as u32 | StepMode as u32;
    /// Setting a fixed parameter.
    pub const SET_FIXED: u32 = Instantiated as u32 | InitializationMode as u32;
    /// `GetFMUState`.
    pub const GET_STATE: u32 = Instantiated as u32
        | InitializationMode as u32
        | StepMode as u32
        | Terminated as u32
        | Error as u32;
    /// `SetFMUState`.
    pub const SET_STATE: u32 = ANY;
}

/// Log categories: name and description (listed in modelDescription.xml).
pub const LOG_CATEGORIES: [(&str, &str); 3] = [
    (
        "logStatusError",
        "Errors: rejected calls and values (always logged)",
    ),
    (
        "logEvents",
        "Events: recruitment-level shifts, initialisation, termination (on with loggingOn)",
    ),
    (
        "logVerbose",
        "Every API call (off unless enabled with SetDebugLogging)",
    ),
];

/// Where log messages go.
#[derive(Clone, Copy)]
pub enum Logger {
    /// No callback.
    None,
    /// FMI 2 logger and its environment pointer.
    Fmi2(fmi2CallbackLogger, fmi2ComponentEnvironment),
    /// FMI 3 logger and its environment pointer.
    Fmi3(fmi3LogMessageCallback, fmi3InstanceEnvironment),
}

/// One FMU instance.
pub struct Instance {
    /// Instance name given by the importer.
    pub name: String,
    name_c: CString,
    /// FMI version of the API that created it.
    pub version: FmiVersion,
    /// State machine state.
    pub state: ModelState,
    logger: Logger,
    log_events: bool,
    log_verbose: bool,
    /// The model: parameters, inputs and the `System`.
    pub model: HmbModel,
    /// Instance time: the importer's last communication point plus its step, s.
    pub time: f64,
    /// Start time from SetupExperiment / EnterInitializationMode, s.
    pub start_time: f64,
    /// The model's clock, integer nanoseconds (see [`Instance::do_step`]).
    pub clock_ns: i64,
    /// The last message logged with status Error or worse (for tests and diagnostics).
    pub last_error: String,
}

// The raw callback/environment pointers belong to the importer, which may call the
// instance from any one thread at a time (FMI forbids concurrent calls on one instance).
unsafe impl Send for Instance {}

impl Instance {
    /// A new instance with the model's default parameters.
    pub fn new(name: &str, version: FmiVersion, logger: Logger, logging_on: bool) -> Self {
        Self {
            name: name.to_string(),
            name_c: CString::new(name.replace('\0', "")).unwrap_or_default(),
            version,
            state: ModelState::Instantiated,
            logger,
            log_events: logging_on,
            log_verbose: false,
            model: HmbModel::new(),
            time: 0.0,
            start_time: 0.0,
            clock_ns: 0,
            last_error: String::new(),
        }
    }

    /// The variable table.
    pub fn table(&self) -> &'static VariableTable {
        HmbModel::table()
    }

    /// Sends a message to the importer's logger if its category is enabled. Errors are
    /// always sent (and remembered in `last_error`).
    pub fn log(&mut self, status: Status, category: &str, message: &str) {
        let enabled = match category {
            "logStatusError" => true,
            "logEvents" => self.log_events,
            _ => self.log_verbose,
        };
        if status >= Status::Error {
            self.last_error = message.to_string();
        }
        if !enabled {
            return;
        }
        let msg = CString::new(message.replace('\0', " ")).unwrap_or_default();
        let cat = CString::new(category).unwrap_or_default();
        match self.logger {
            Logger::None => {}
            Logger::Fmi2(Some(cb), env) => unsafe {
                let fmt = c"%s";
                cb(
                    env,
                    self.name_c.as_ptr(),
                    status as u32,
                    cat.as_ptr(),
                    fmt.as_ptr(),
                    msg.as_ptr(),
                );
            },
            Logger::Fmi3(Some(cb), env) => unsafe {
                cb(env, status as u32, cat.as_ptr(), msg.as_ptr());
            },
            _ => {}
        }
    }

    /// Logs an error naming `call` and returns `Err(Status::Error)` for `?`.
    pub fn fail<T>(&mut self, call: &str, message: impl AsRef<str>) -> FmiResult<T> {
        let m = format!("{call}: {}", message.as_ref());
        self.log(Status::Error, "logStatusError", &m);
        Err(Status::Error)
    }

    /// Checks that `call` is allowed in the current state.
    pub fn check_state(&mut self, call: &str, allowed: u32) -> FmiResult {
        if self.state as u32 & allowed != 0 {
            if self.log_verbose {
                self.log(
                    Status::Ok,
                    "logVerbose",
                    &format!("{call} in state {:?}", self.state),
                );
            }
            Ok(())
        } else {
            let s = self.state;
            self.fail(call, format!("not allowed in state {s:?}"))
        }
    }

    /// `SetDebugLogging`: `categories` empty means all categories.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> FmiResult {
        if categories.is_empty() {
            self.log_events = on;
            self.log_verbose = on;
            return Ok(());
        }
        for c in categories {
            match c.as_str() {
                "logEvents" => self.log_events = on,
                "logVerbose" => self.log_verbose = on,
                "logStatusError" => {}
                other => {
                    let known: Vec<&str> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
                    return self.fail(
                        "SetDebugLogging",
                        format!(
                            "unknown log category `{other}` (known: {})",
                            known.join(", ")
                        ),
                    );
                }
            }
        }
        Ok(())
    }

    /// Sets the experiment start time (FMI 2 SetupExperiment, FMI 3 EnterInitializationMode).
    pub fn setup_experiment(&mut self, call: &str, start: f64, stop: Option<f64>) -> FmiResult {
        if !start.is_finite() {
            return self.fail(call, format!("startTime = {start} is not finite"));
        }
        if let Some(stop) = stop
            && !(stop.is_finite() && stop >= start)
        {
            return self.fail(
                call,
                format!("stopTime = {stop} must be finite and >= startTime = {start}"),
            );
        }
        self.start_time = start;
        self.time = start;
        self.clock_ns = to_ns(start);
        Ok(())
    }

    /// `EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> FmiResult {
        self.state = ModelState::InitializationMode;
        Ok(())
    }

    /// `ExitInitializationMode`: builds the `System` from the parameters; an invalid
    /// parameter is reported by name and the instance stays in initialisation mode.
    pub fn exit_initialization_mode(&mut self, call: &str) -> FmiResult {
        if let Err(e) = self.model.initialize() {
            return self.fail(call, format!("invalid parameters: {e}"));
        }
        self.state = ModelState::StepMode;
        let msg = self.model.describe_configuration();
        self.log(
            Status::Ok,
            "logEvents",
            &format!("initialised at t = {} s: {msg}", self.time),
        );
        Ok(())
    }

    /// `Terminate`.
    pub fn terminate(&mut self) -> FmiResult {
        self.state = ModelState::Terminated;
        self.log(
            Status::Ok,
            "logEvents",
            &format!("terminated at t = {} s", self.time),
        );
        Ok(())
    }

    /// `Reset`: back to the instantiated state with the default parameters.
    pub fn reset(&mut self) -> FmiResult {
        self.model = HmbModel::new();
        self.state = ModelState::Instantiated;
        self.time = 0.0;
        self.start_time = 0.0;
        self.clock_ns = 0;
        Ok(())
    }

    fn variable(&mut self, call: &str, vr: u32) -> FmiResult<&'static Variable> {
        match self.table().get(vr) {
            Some(v) => Ok(v),
            None => {
                let n = self.table().variables().len();
                self.fail(
                    call,
                    format!("unknown value reference {vr} (valid: 0..{})", n - 1),
                )
            }
        }
    }

    fn type_error<T>(&mut self, call: &str, v: &Variable, wanted: &str) -> FmiResult<T> {
        let has = match v.ty {
            VarType::Real { .. } => "Real/Float64",
            VarType::Integer => "Integer/Int32",
            VarType::Boolean => "Boolean",
        };
        self.fail(
            call,
            format!("variable `{}` (vr {}) is {has}, not {wanted}", v.name, v.vr),
        )
    }

    /// Reads one value through the table.
    pub fn get_value(&mut self, call: &str, vr: u32) -> FmiResult<Value> {
        let v = self.variable(call, vr)?;
        if v.causality == Causality::Independent {
            return Ok(Value::Real(self.time));
        }
        Ok(self.model.get(v.access))
    }

    /// Reads values of one type into `out`: `extract` takes the wanted variant of a
    /// [`Value`]; any other variant is a type error naming the variable and `type_name`.
    fn get_typed<T>(
        &mut self,
        call: &str,
        vrs: &[u32],
        out: &mut [T],
        type_name: &str,
        extract: impl Fn(Value) -> Option<T>,
    ) -> FmiResult {
        self.check_state(call, mask::GET)?;
        self.model
            .ensure_outputs()
            .or_else(|e| self.fail(call, e.to_string()))?;
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            match extract(self.get_value(call, *vr)?) {
                Some(x) => *o = x,
                None => {
                    let v = self.variable(call, *vr)?;
                    return self.type_error(call, v, type_name);
                }
            }
        }
        Ok(())
    }

    /// Reads reals (FMI 2 GetReal, FMI 3 GetFloat64).
    pub fn get_reals(&mut self, call: &str, vrs: &[u32], out: &mut [f64]) -> FmiResult {
        self.get_typed(call, vrs, out, "Real/Float64", |v| match v {
            Value::Real(x) => Some(x),
            _ => None,
        })
    }

    /// Reads integers (FMI 2 GetInteger, FMI 3 GetInt32).
    pub fn get_integers(&mut self, call: &str, vrs: &[u32], out: &mut [i32]) -> FmiResult {
        self.get_typed(call, vrs, out, "Integer/Int32", |v| match v {
            Value::Integer(x) => Some(x),
            _ => None,
        })
    }

    /// Reads booleans.
    pub fn get_booleans(&mut self, call: &str, vrs: &[u32], out: &mut [bool]) -> FmiResult {
        self.get_typed(call, vrs, out, "Boolean", |v| match v {
            Value::Boolean(x) => Some(x),
            _ => None,
        })
    }

    /// Checks that variable `v` may be set now to `value`, then sets it.
    pub fn set_value(&mut self, call: &str, vr: u32, value: Value) -> FmiResult {
        let v = self.variable(call, vr)?;
        if !v.settable() {
            return self.fail(
                call,
                format!(
                    "variable `{}` (vr {vr}) is an {}, it cannot be set",
                    v.name,
                    v.causality.as_str()
                ),
            );
        }
        let allowed = if v.variability == Variability::Fixed {
            mask::SET_FIXED
        } else {
            mask::SET
        };
        if self.state as u32 & allowed == 0 {
            let s = self.state;
            return self.fail(
                call,
                format!(
                    "variable `{}` (vr {vr}) is a {} {} and cannot be set in state {s:?}",
                    v.name,
                    v.variability.as_str(),
                    v.causality.as_str()
                ),
            );
        }
        match (v.ty, value) {
            (VarType::Real { .. }, Value::Real(x)) => {
                if !x.is_finite() {
                    return self.fail(call, format!("`{}` = {x} is not finite", v.name));
                }
                self.check_range(call, v, x)?;
            }
            (VarType::Integer, Value::Integer(i)) => self.check_range(call, v, i as f64)?,
            (VarType::Boolean, Value::Boolean(_)) => {}
            (_, Value::Real(_)) => return self.type_error(call, v, "Real/Float64"),
            (_, Value::Integer(_)) => return self.type_error(call, v, "Integer/Int32"),
            (_, Value::Boolean(_)) => return self.type_error(call, v, "Boolean"),
        }
        let running = self.state == ModelState::StepMode;
        if let Err(e) = self.model.set(v.access, value, running) {
            return self.fail(call, format!("`{}`: {e}", v.name));
        }
        Ok(())
    }

    fn check_range(&mut self, call: &str, v: &Variable, x: f64) -> FmiResult {
        if let Some(min) = v.min
            && x < min
        {
            return self.fail(
                call,
                format!("`{}` = {x} is below its minimum {min}", v.name),
            );
        }
        if let Some(max) = v.max
            && x > max
        {
            return self.fail(
                call,
                format!("`{}` = {x} is above its maximum {max}", v.name),
            );
        }
        Ok(())
    }

    /// Sets several values (they are applied in order; the first bad one stops the call).
    pub fn set_values(
        &mut self,
        call: &str,
        vrs: &[u32],
        values: impl Iterator<Item = Value>,
    ) -> FmiResult {
        self.check_state(call, mask::SET)?;
        for (vr, val) in vrs.iter().zip(values) {
            self.set_value(call, *vr, val)?;
        }
        Ok(())
    }

    /// `DoStep`: checks the communication point and step size, advances the model by `h`.
    pub fn do_step(&mut self, call: &str, t: f64, h: f64) -> FmiResult {
        self.check_state(call, mask::STEP)?;
        if !(h.is_finite() && h > 0.0) {
            return self.fail(
                call,
                format!("communicationStepSize = {h} must be finite and > 0"),
            );
        }
        if !t.is_finite() || (t - self.time).abs() > 1e-9 * (1.0 + self.time.abs()) {
            let now = self.time;
            return self.fail(
                call,
                format!("currentCommunicationPoint = {t} does not match the instance time {now}"),
            );
        }
        // The model's clock counts nanoseconds: it advances to round((t + h) 1e9) ns.
        // Importers compute the same communication grid with different floating-point
        // rounding (fmpy: h = t_(k+1) - t_k; libcosim: integer ns; others: constant h),
        // and the model's iterative solves would carry those last-bit differences into
        // its results; on the ns grid all of them give bit-identical runs, and the model
        // time never drifts more than 0.5 ns from the importer's.
        let target = to_ns(t + h);
        if target <= self.clock_ns {
            let now = self.clock_ns;
            return self.fail(call, format!("communicationStepSize = {h} is below the FMU's 1 ns clock resolution (clock at {now} ns)"));
        }
        let h_model = (target - self.clock_ns) as f64 * 1e-9;
        match self.model.advance(h_model) {
            Ok(events) => {
                self.time = t + h;
                self.clock_ns = target;
                for e in events {
                    let m = format!("t = {:.6} s: {e}", self.time);
                    self.log(Status::Ok, "logEvents", &m);
                }
                Ok(())
            }
            Err(e) => {
                self.state = ModelState::Error;
                self.fail(
                    call,
                    format!(
                        "model failed at t = {t} s with h = {h} s: {e}; the instance needs Reset"
                    ),
                )
            }
        }
    }
}

/// Seconds to the nearest integer nanosecond (times up to 292 years).
pub fn to_ns(t: f64) -> i64 {
    (t * 1e9).round() as i64
}

/// Converts a C string to Rust (None for null); invalid UTF-8 is replaced.
///
/// # Safety
/// `s` is null or a valid zero-terminated string.
pub unsafe fn c_str(s: *const c_char) -> Option<String> {
    if s.is_null() {
        None
    } else {
        Some(
            unsafe { std::ffi::CStr::from_ptr(s) }
                .to_string_lossy()
                .into_owned(),
        )
    }
}

/// Builds a slice from a C array, treating (null, 0) as empty.
///
/// # Safety
/// `p` is null or points to `n` valid elements.
pub unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        Some(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// Builds a mutable slice from a C array, treating (null, 0) as empty.
///
/// # Safety
/// `p` is null or points to `n` valid elements.
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

/// Runs `body` on the instance behind `c`, catching panics: a null instance gives
/// `Error`, a panic is logged, puts the instance in the `Error` state and gives `Error`.
///
/// # Safety
/// `c` is null or a pointer returned by this library's instantiate and not yet freed.
pub unsafe fn with_instance(
    c: *mut std::ffi::c_void,
    call: &str,
    body: impl FnOnce(&mut Instance) -> FmiResult,
) -> u32 {
    if c.is_null() {
        return Status::Error as u32;
    }
    let inst = unsafe { &mut *(c as *mut Instance) };
    match catch_unwind(AssertUnwindSafe(|| body(&mut *inst))) {
        Ok(Ok(())) => Status::Ok as u32,
        Ok(Err(s)) => s as u32,
        Err(p) => {
            let what = p
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| p.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            inst.state = ModelState::Error;
            let _ = catch_unwind(AssertUnwindSafe(|| {
                inst.log(
                    Status::Error,
                    "logStatusError",
                    &format!("{call}: internal error (panic: {what}); the instance needs Reset"),
                )
            }));
            Status::Error as u32
        }
    }
}
