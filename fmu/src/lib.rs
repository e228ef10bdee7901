//! `HydraulicMuscleBundle`: the hydromuscle bundle, its servovalves, supply, recruitment
//! state machine and controllers as an FMI 2.0 and FMI 3.0 co-simulation FMU.
//!
//! One `cdylib` exports both APIs (34 FMI 2 functions, 75 FMI 3 functions); the
//! `hydromuscle-fmu-package` binary writes one archive per version. The glue follows the
//! Reference FMUs: the model (`model.rs`, equations in `hydromuscle_models`) is separate
//! from the FMI layer (`instance.rs` state machine and logging, `fmi2.rs` / `fmi3.rs`
//! exports, `state.rs` FMU state, `model_description.rs` XML from the one variable table
//! in `variables.rs` + `model.rs`).
//!
//! No global mutable state: every instance owns its model, so instances may run on
//! separate threads.

#![warn(missing_docs)]

pub mod fmi2;
pub mod fmi3;
mod fmi3_unsupported;
pub mod instance;
pub mod model;
pub mod model_description;
pub mod package;
pub mod simulate;
pub mod state;
pub mod types;
pub mod variables;

pub use fmi3_unsupported::*;
