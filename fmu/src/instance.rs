//! The FMI instance shared by the FMI 2 and FMI 3 exports, generic over the model: the
//! state machine (`state_machine.rs` masks), logging, value access through the model's
//! variable table with every check the table allows, and stepping on an integer
//! nanosecond clock.
//!
//! Error policy: a call with bad arguments (unknown value reference, NaN, out-of-range
//! value, wrong state, null pointer, a step outside the model's
//! [`FmuModel::MIN_STEP`]..[`FmuModel::MAX_STEP`], a time outside [`MAX_TIME`]) returns
//! `Error` and leaves the instance as it was, so it stays usable: every argument of a
//! call is checked before any takes effect (a setter of several values applies all or
//! none). A failure inside the model during a step puts the instance in the `Error`
//! state, from which only getters, `Reset` and `FreeInstance` are allowed.

use crate::logging::{Log, Logger};
use crate::model::FmuModel;
use crate::state_machine::{ModelState, mask};
use crate::types::{FmiResult, FmiVersion, Status};
use crate::variables::{Causality, Value, VarType, Variability, Variable, VariableTable};

/// One FMU instance of model `M`.
pub struct Instance<M: FmuModel> {
    /// Instance name given by the importer.
    pub name: String,
    /// FMI version of the API that created it.
    pub version: FmiVersion,
    /// State machine state.
    pub state: ModelState,
    log: Log,
    /// The model.
    pub model: M,
    /// Instance time: the importer's last communication point plus its step, s.
    pub time: f64,
    /// Start time from SetupExperiment / EnterInitializationMode, s.
    pub start_time: f64,
    /// The model's clock, integer nanoseconds (see [`Instance::do_step`]).
    pub clock_ns: i64,
    /// The values a setter replaced, to undo them if the model refuses one (reused
    /// across calls).
    undo: Vec<Value>,
}

pub use crate::model::MAX_TIME;

/// How far `currentCommunicationPoint` may lie from the instance time, s: one tick of
/// the model's clock. Importers that compute the same grid with other rounding differ by
/// a few units in the last place (below 1e-10 s within [`MAX_TIME`]).
pub const TIME_TOLERANCE: f64 = 1e-9;

// The raw callback/environment pointers belong to the importer, which may call the
// instance from any one thread at a time (FMI forbids concurrent calls on one instance).
unsafe impl<M: FmuModel + Send> Send for Instance<M> {}

impl<M: FmuModel> Instance<M> {
    /// A new instance with the model's default parameters.
    pub fn new(name: &str, version: FmiVersion, logger: Logger, logging_on: bool) -> Self {
        Self {
            name: name.to_string(),
            version,
            state: ModelState::Instantiated,
            log: Log::new(name, logger, logging_on),
            model: M::default(),
            time: 0.0,
            start_time: 0.0,
            clock_ns: 0,
            undo: Vec::new(),
        }
    }

    /// The variable table.
    pub fn table(&self) -> &'static VariableTable<M::Access> {
        M::table()
    }

    /// The last message logged with status Error or worse (for tests and diagnostics).
    pub fn last_error(&self) -> &str {
        self.log.last_error()
    }

    /// Sends a message to the importer's logger if its category is enabled. Errors are
    /// always sent (and remembered as the last error).
    pub fn log(&mut self, status: Status, category: &str, message: &str) {
        self.log.write(status, category, message);
    }

    /// Logs an error naming `call` and returns `Err(Status::Error)` for `?`.
    pub fn fail<T>(&mut self, call: &str, message: impl AsRef<str>) -> FmiResult<T> {
        let m = format!("{call}: {}", message.as_ref());
        self.log(Status::Error, "logStatusError", &m);
        Err(Status::Error)
    }

    /// Logs that the pointer argument `what` of `call` is null; returns `Error`.
    pub fn null<T>(&mut self, call: &str, what: &str) -> FmiResult<T> {
        self.fail(call, format!("`{what}` is a null pointer"))
    }

    /// Checks that `call` is allowed in the current state.
    pub fn check_state(&mut self, call: &str, allowed: u32) -> FmiResult {
        if self.state as u32 & allowed != 0 {
            if self.log.verbose() {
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
        match self.log.set_categories(on, categories) {
            Ok(()) => Ok(()),
            Err(e) => self.fail("SetDebugLogging", e),
        }
    }

    /// Sets the experiment start time (FMI 2 SetupExperiment, FMI 3 EnterInitializationMode).
    /// Start and stop time must lie within the supported range `|t| <=` [`MAX_TIME`].
    pub fn setup_experiment(&mut self, call: &str, start: f64, stop: Option<f64>) -> FmiResult {
        if !(start.is_finite() && start.abs() <= MAX_TIME) {
            return self.fail(
                call,
                format!(
                    "startTime = {start} s is outside the supported range {}",
                    time_range()
                ),
            );
        }
        if let Some(stop) = stop
            && !(stop.is_finite() && stop >= start && stop <= MAX_TIME)
        {
            return self.fail(
                call,
                format!(
                    "stopTime = {stop} s must be >= startTime = {start} s and inside the supported range {}",
                    time_range()
                ),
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

    /// `ExitInitializationMode`: builds the model from its parameters
    /// ([`FmuModel::initialize`]); an invalid parameter is reported by name and the
    /// instance stays in initialisation mode.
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
        self.model = M::default();
        self.state = ModelState::Instantiated;
        self.time = 0.0;
        self.start_time = 0.0;
        self.clock_ns = 0;
        Ok(())
    }

    fn variable(&mut self, call: &str, vr: u32) -> FmiResult<&'static Variable<M::Access>> {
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

    fn type_error<T>(&mut self, call: &str, v: &Variable<M::Access>, wanted: &str) -> FmiResult<T> {
        let has = v.ty.describe();
        self.fail(
            call,
            format!("variable `{}` (vr {}) is {has}, not {wanted}", v.name, v.vr),
        )
    }

    /// Reads one value through the table (outputs as the model holds them: see
    /// [`Instance::get_reals`]).
    pub fn get_value(&mut self, call: &str, vr: u32) -> FmiResult<Value> {
        let v = self.variable(call, vr)?;
        Ok(self.read(v))
    }

    /// The value of variable `v` (`time` from the instance clock, the rest from the model).
    fn read(&self, v: &Variable<M::Access>) -> Value {
        if v.causality == Causality::Independent {
            Value::Real(self.time)
        } else {
            self.model.get(v.access)
        }
    }

    /// Reads values of one type into `out`. Every value reference and its type
    /// (`is_type`, named `type_name` in the error) is checked before anything is read.
    /// Parameters, inputs and `time` are read as they are; outputs are made current first
    /// ([`FmuModel::ensure_outputs`]). Before `ExitInitializationMode` the parameters may
    /// not be consistent yet (validation belongs there): then the outputs keep the values
    /// they had (0 before the model was first built), and the call returns `Warning` with
    /// the model's reason under `logStatusWarning`.
    fn get_typed<T>(
        &mut self,
        call: &str,
        vrs: &[u32],
        out: &mut [T],
        type_name: &str,
        is_type: fn(VarType) -> bool,
        extract: impl Fn(Value) -> Option<T>,
    ) -> FmiResult {
        self.check_state(call, mask::GET)?;
        // One pass checks every reference and type (nothing is read before all are
        // valid); the read pass below indexes the same table without checking again.
        // Per value: one bounds-checked index and a match, no allocation.
        let table = self.table();
        let mut outputs = false;
        for &vr in vrs {
            let Some(v) = table.get(vr) else {
                return self.variable(call, vr).map(|_| ());
            };
            if !is_type(v.ty) {
                return self.type_error(call, v, type_name);
            }
            outputs |= v.causality == Causality::Output;
        }
        let mut warning = None;
        if outputs && let Err(e) = self.model.ensure_outputs() {
            if self.state as u32 & mask::BEFORE_INIT == 0 {
                return self.fail(call, e.to_string());
            }
            warning = Some(format!(
                "{call}: outputs not computed, they keep their last values (0 before the model was built): {e}; ExitInitializationMode will refuse these parameters"
            ));
        }
        for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
            if let Some(x) = extract(self.read(&table.variables()[vr as usize])) {
                *o = x;
            }
        }
        match warning {
            None => Ok(()),
            Some(w) => {
                self.log(Status::Warning, "logStatusWarning", &w);
                Err(Status::Warning)
            }
        }
    }

    /// Reads reals (FMI 2 GetReal, FMI 3 GetFloat64); see `Instance::get_typed`'s rules:
    /// `Err(Status::Warning)` means the values were read, outputs not current.
    pub fn get_reals(&mut self, call: &str, vrs: &[u32], out: &mut [f64]) -> FmiResult {
        let is = |t| matches!(t, VarType::Real { .. });
        self.get_typed(call, vrs, out, "Real/Float64", is, |v| match v {
            Value::Real(x) => Some(x),
            _ => None,
        })
    }

    /// Reads integers (FMI 2 GetInteger, FMI 3 GetInt32); as [`Instance::get_reals`].
    pub fn get_integers(&mut self, call: &str, vrs: &[u32], out: &mut [i32]) -> FmiResult {
        let is = |t| matches!(t, VarType::Integer);
        self.get_typed(call, vrs, out, "Integer/Int32", is, |v| match v {
            Value::Integer(x) => Some(x),
            _ => None,
        })
    }

    /// Reads booleans; as [`Instance::get_reals`].
    pub fn get_booleans(&mut self, call: &str, vrs: &[u32], out: &mut [bool]) -> FmiResult {
        let is = |t| matches!(t, VarType::Boolean);
        self.get_typed(call, vrs, out, "Boolean", is, |v| match v {
            Value::Boolean(x) => Some(x),
            _ => None,
        })
    }

    /// Sets one value (see [`Instance::set_values`]).
    pub fn set_value(&mut self, call: &str, vr: u32, value: Value) -> FmiResult {
        self.set_values(call, &[vr], std::iter::once(value))
    }

    /// Checks that variable `vr` may be set now to `value`: it exists, it is a parameter
    /// or an input, its variability allows the current state, the value is of its type,
    /// finite and inside the table's `min`/`max`.
    fn check_set(&mut self, call: &str, vr: u32, value: Value) -> FmiResult {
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
                self.check_range(call, v, x)
            }
            (VarType::Integer, Value::Integer(i)) => self.check_range(call, v, i as f64),
            (VarType::Boolean, Value::Boolean(_)) => Ok(()),
            (_, Value::Real(_)) => self.type_error(call, v, "Real/Float64"),
            (_, Value::Integer(_)) => self.type_error(call, v, "Integer/Int32"),
            (_, Value::Boolean(_)) => self.type_error(call, v, "Boolean"),
        }
    }

    fn check_range(&mut self, call: &str, v: &Variable<M::Access>, x: f64) -> FmiResult {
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

    /// Sets several values, all or none: every value is checked first
    /// (`Instance::check_set`: the first bad one is named and nothing is applied), then
    /// they are applied in order; should the model refuse one ([`FmuModel::set`]), the
    /// values already applied are put back in reverse order and the call fails naming it.
    pub fn set_values(
        &mut self,
        call: &str,
        vrs: &[u32],
        values: impl Iterator<Item = Value> + Clone,
    ) -> FmiResult {
        self.check_state(call, mask::SET)?;
        for (&vr, value) in vrs.iter().zip(values.clone()) {
            self.check_set(call, vr, value)?;
        }
        let running = self.state == ModelState::StepMode;
        let table = M::table();
        let mut undo = std::mem::take(&mut self.undo);
        undo.clear();
        let mut refused = None;
        for (&vr, value) in vrs.iter().zip(values) {
            let v = table.get(vr).expect("checked above");
            undo.push(self.model.get(v.access));
            if let Err(e) = self.model.set(v.access, value, running) {
                refused = Some((v, e.to_string()));
                break;
            }
        }
        if let Some((v, e)) = refused {
            for (&vr, &old) in vrs[..undo.len()].iter().zip(&undo).rev() {
                let access = table.get(vr).expect("checked above").access;
                let _ = self.model.set(access, old, running);
            }
            self.undo = undo;
            return self.fail(
                call,
                format!("`{}`: {e} (no value of this call was applied)", v.name),
            );
        }
        self.undo = undo;
        Ok(())
    }

    /// `DoStep`: checks the step size (finite, `>=` [`FmuModel::MIN_STEP`], `<=`
    /// [`FmuModel::MAX_STEP`]), the communication point (the instance time within
    /// [`TIME_TOLERANCE`]) and the end of the step (within [`MAX_TIME`]) before the model
    /// is touched, so that a refused step leaves the instance usable; then advances the
    /// model by `h`.
    pub fn do_step(&mut self, call: &str, t: f64, h: f64) -> FmiResult {
        self.check_state(call, mask::STEP)?;
        if !(h.is_finite() && h > 0.0) {
            return self.fail(
                call,
                format!("communicationStepSize = {h} must be finite and > 0"),
            );
        }
        if h < M::MIN_STEP {
            return self.fail(
                call,
                format!(
                    "communicationStepSize = {h} s is below the model's minimum step {} s",
                    M::MIN_STEP
                ),
            );
        }
        if h > M::MAX_STEP {
            return self.fail(
                call,
                format!(
                    "communicationStepSize = {h} s is above the model's maximum step {} s (a step's cost grows with its length: take several steps)",
                    M::MAX_STEP
                ),
            );
        }
        if !t.is_finite() || (t - self.time).abs() > TIME_TOLERANCE {
            let now = self.time;
            return self.fail(
                call,
                format!(
                    "currentCommunicationPoint = {t} does not match the instance time {now} (tolerance {TIME_TOLERANCE} s)"
                ),
            );
        }
        let end = t + h;
        if end > MAX_TIME {
            return self.fail(
                call,
                format!(
                    "the step would end at t = {end} s, outside the supported range {}",
                    time_range()
                ),
            );
        }
        // The model's clock counts nanoseconds: it advances to round((t + h) 1e9) ns.
        // Importers compute the same communication grid with different floating-point
        // rounding (fmpy: h = t_(k+1) - t_k; libcosim: integer ns; others: constant h),
        // and the model's iterative solves would carry those last-bit differences into
        // its results; on the ns grid all of them give bit-identical runs, and the model
        // time never drifts more than 0.5 ns from the importer's.
        let target = to_ns(end);
        let min_ns = to_ns(M::MIN_STEP).max(1);
        if target - self.clock_ns < min_ns {
            let now = self.clock_ns;
            return self.fail(
                call,
                format!(
                    "communicationStepSize = {h} s rounds to {} ns on the FMU's 1 ns clock (at {now} ns), below the model's minimum step {} s",
                    target - now,
                    M::MIN_STEP
                ),
            );
        }
        match self.advance_to(target, min_ns) {
            Ok(()) => {
                self.time = end;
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

impl<M: FmuModel> Instance<M> {
    /// Advances the model's clock to `target` ns: in whole internal steps
    /// ([`FmuModel::internal_step`]) while more than one remains, then the rest (a rest
    /// below `min_ns` joins the last whole step); logs each step's events at its end.
    fn advance_to(&mut self, target: i64, min_ns: i64) -> Result<(), M::Error> {
        let internal = self.model.internal_step().map_or(0, to_ns);
        let internal = if internal >= min_ns { internal } else { 0 };
        while self.clock_ns < target {
            let left = target - self.clock_ns;
            let step = if internal > 0 && left > internal && left - internal >= min_ns {
                internal
            } else {
                left
            };
            let events = self.model.advance(step as f64 * 1e-9)?;
            self.clock_ns += step;
            for e in events {
                let m = format!("t = {:.6} s: {e}", self.clock_ns as f64 * 1e-9);
                self.log(Status::Ok, "logEvents", &m);
            }
        }
        Ok(())
    }
}

/// The supported time range, for messages.
fn time_range() -> String {
    format!("|t| <= {MAX_TIME:e} s (the FMU's clock counts integer nanoseconds)")
}

/// Seconds to the nearest integer nanosecond (exact for `|t| <=` [`MAX_TIME`]; the
/// instance never passes a time outside it).
pub fn to_ns(t: f64) -> i64 {
    (t * 1e9).round() as i64
}
