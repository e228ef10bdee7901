//! What the glue needs from a model: the [`FmuModel`] trait. The FMI layer (state
//! machine, logging, value checks, FMU state, the exports, modelDescription.xml, the
//! archives) is written once against it, the way the Reference FMUs keep
//! `src/fmi3Functions.c` apart from each model's `config.h` and `model.c`; a model is a
//! folder implementing it (`bundle/`, `arm/`, `controller/`). `dispatch.rs` names the
//! models the shared library serves.

use std::fmt::{Debug, Display};

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::variables::{Value, VariableTable};

/// Largest instance time the FMU supports, s (about 11.6 days): start, stop and every
/// communication point lie in `[-MAX_TIME, MAX_TIME]`. The model's clock counts integer
/// nanoseconds; up to here a double resolves a time to 0.12 ns, well inside the 1 ns
/// tolerance on the communication point (at 1e9 s it would resolve only 0.12 us, and the
/// clock overflows at 9.2e9 s).
pub const MAX_TIME: f64 = 1e6;

/// A model's default experiment (modelDescription.xml `<DefaultExperiment>`), s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultExperiment {
    /// Start time, s.
    pub start: f64,
    /// Stop time, s.
    pub stop: f64,
    /// Communication step, s.
    pub step: f64,
}

/// A model the FMI glue can wrap.
///
/// The glue has checked everything it can before calling in: the instance state, the
/// variable's causality and variability, the value's type, finiteness and the table's
/// `min`/`max`. A fresh model (`Default`) holds the start values; `Clone` is the FMU
/// state's get/set and serde its serialisation (a restored model must redo a step with
/// bit-identical outputs).
pub trait FmuModel: Default + Clone + Serialize + DeserializeOwned + 'static {
    /// How a variable of the table reaches the model's data (the table's access key).
    type Access: Copy + Debug + Send + Sync + 'static;
    /// The model's errors; their text is logged after the call's name.
    type Error: Display;

    /// Model name and FMI model identifier (the archive's and the binary's name).
    const MODEL_NAME: &'static str;
    /// Description in modelDescription.xml.
    const DESCRIPTION: &'static str;
    /// The default experiment.
    const DEFAULT_EXPERIMENT: DefaultExperiment;
    /// What the model's events are, for the `logEvents` category's description
    /// (`Events: {EVENTS}, initialisation, termination`).
    const EVENTS: &'static str;
    /// The model's part of documentation/index.html (an HTML fragment: modes and
    /// conventions; the glue adds the title and the table of every variable).
    const DOCUMENTATION_HTML: &'static str;
    /// Shortest communication step the model accepts, s (at least the 1 ns clock
    /// resolution). `DoStep` refuses a shorter one before calling in, naming this bound,
    /// and the instance stays usable.
    const MIN_STEP: f64 = 1e-9;
    /// Longest communication step the model accepts, s. A step's cost grows with its
    /// length (a model sub-steps it), so this bounds how long one `DoStep` call can run;
    /// `DoStep` refuses a longer one before calling in, naming this bound, and the
    /// instance stays usable. At most [`MAX_TIME`].
    const MAX_STEP: f64 = MAX_TIME;

    /// The outputs the compact reference results (`{Model}_ref.csv`, the FMI Cross-Check
    /// rules' "at most 10 of the important variables") show; empty: the first ten.
    const REFERENCE_OUTPUTS: &'static [&'static str] = &[];

    /// The variable table (built once, immutable).
    fn table() -> &'static VariableTable<Self::Access>;

    /// Reads a variable.
    fn get(&self, access: Self::Access) -> Value;

    /// Writes a parameter or an input. With `running` (step mode; only tunable
    /// parameters and inputs get here then), the change takes effect in the running model.
    fn set(&mut self, access: Self::Access, value: Value, running: bool)
    -> Result<(), Self::Error>;

    /// `ExitInitializationMode`: builds the model from its parameters; an error names the
    /// parameter, and the instance stays in initialisation mode.
    fn initialize(&mut self) -> Result<(), Self::Error>;

    /// Makes the outputs current before a getter (in initialisation mode from the
    /// parameters set so far).
    fn ensure_outputs(&mut self) -> Result<(), Self::Error>;

    /// The model's internal step, s: a communication step longer than it runs as whole
    /// internal steps on the glue's nanosecond clock, each exactly the model call of a
    /// communication step of that length (so the results are bit for bit those of an
    /// importer stepping at it), then the rest as one partial step (merged into the last
    /// whole one where it is shorter than [`FmuModel::MIN_STEP`]). `None` (the default):
    /// every communication step is one call of [`FmuModel::advance`].
    fn internal_step(&self) -> Option<f64> {
        None
    }

    /// `DoStep`: advances by `h` s; returns messages of events to log (`logEvents`). An
    /// error puts the instance in the error state.
    fn advance(&mut self, h: f64) -> Result<Vec<String>, Self::Error>;

    /// One line describing the configuration, logged at initialisation.
    fn describe_configuration(&self) -> String;

    /// Checks a model that came from outside (`DeserializeFMUstate`; required, there is
    /// no default): well-formed bytes can still carry values no run of the model produces
    /// (a shortened list, a parameter out of range, an index past a list's end, a
    /// derived constant that no longer matches its parameters).
    ///
    /// The glue has already checked, before calling this, that the token matches, that
    /// every `f64` anywhere in the model is finite ([`crate::finite`]), that the instance
    /// time and clock are consistent and in range, and that every parameter and input
    /// the table can read lies in its declared `min`/`max`. What is left is the model's
    /// own knowledge: run the checks of initialisation on its parameters (the
    /// relations between them) and the invariants of its state (one state per unit,
    /// lengths that agree, indices in range, state built from these parameters), so
    /// that a state that passes cannot make a later call fail or panic. Return an
    /// error naming the part that is wrong; the glue refuses the state with it and the
    /// instance keeps its own.
    ///
    /// A model whose state is a parameter struct and a few buffers:
    ///
    /// ```ignore
    /// fn validate_state(&self) -> Result<(), String> {
    ///     self.params.validate()?; // what ExitInitializationMode checks
    ///     if self.pressures.len() != self.params.units {
    ///         return Err(format!(
    ///             "state.pressures has {} entries for {} units",
    ///             self.pressures.len(),
    ///             self.params.units
    ///         ));
    ///     }
    ///     Ok(())
    /// }
    /// ```
    ///
    /// `tests/first_order_lag.rs` implements it for a one-state model;
    /// `bundle/stepping.rs` delegates to `System::validate_state` of the models crate.
    fn validate_state(&self) -> Result<(), Self::Error>;
}
