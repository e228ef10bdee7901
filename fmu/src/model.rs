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

    /// `DoStep`: advances by `h` s; returns messages of events to log (`logEvents`). An
    /// error puts the instance in the error state.
    fn advance(&mut self, h: f64) -> Result<Vec<String>, Self::Error>;

    /// One line describing the configuration, logged at initialisation.
    fn describe_configuration(&self) -> String;
}
