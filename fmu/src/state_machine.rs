//! The FMI co-simulation state machine, as in the Reference FMUs: the states are bit
//! flags, and every API function has a mask of the states it is allowed in
//! (`Instance::check_state` compares the two).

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
    /// Before `ExitInitializationMode` (parameters may still be inconsistent).
    pub const BEFORE_INIT: u32 = Instantiated as u32 | InitializationMode as u32;
    /// `GetFMUState`.
    pub const GET_STATE: u32 = Instantiated as u32
        | InitializationMode as u32
        | StepMode as u32
        | Terminated as u32
        | Error as u32;
    /// `SetFMUState`.
    pub const SET_STATE: u32 = ANY;
}
