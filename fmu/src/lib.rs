//! The hydromuscle FMUs: `HydraulicMuscleBundle` (the bundle, its servovalves, supply,
//! recruitment state machine and controllers, optionally with the built-in arm),
//! `MuscleArm` (the arm, load and yoke as a plant) and `RecruitmentController` (the
//! state machine and the angle controllers alone), as FMI 2.0 and FMI 3.0 co-simulation
//! FMUs.
//!
//! One `cdylib` exports both APIs (34 FMI 2 functions, 75 FMI 3 functions) for the three
//! models, the instantiation token choosing the model (`dispatch.rs`); the
//! `hydromuscle-fmu-package` binary writes two archives per model. The crate follows the
//! Reference FMUs: model-agnostic glue written once against the [`model::FmuModel`]
//! trait, and one folder per model.
//!
//! - glue: `types.rs` (C types), `variables.rs` (the generic variable table and its row
//!   builder), `model.rs` (the trait), `state_machine.rs`, `logging.rs`, `instance.rs`
//!   (`Instance<M>`), `ffi.rs` (pointers, panic containment), `state.rs` (FMU state),
//!   `finite.rs` (every number of a state finite?), `entry.rs` (bodies both versions share), `export.rs` (the `export!` macro),
//!   `fmi2.rs` / `fmi3.rs` / `fmi3_unsupported.rs` (the entry points),
//!   `model_description.rs` (XML and token from the table), `package.rs` (archives),
//!   `simulate.rs` (in-process master loop), `ssp.rs` (the system of the three archives);
//! - models: `bundle/` (`HydraulicMuscleBundle` around `hydromuscle_models::system`),
//!   `arm/` (`MuscleArm` around `hydromuscle_models::physics::arm`), `controller/`
//!   (`RecruitmentController` around `hydromuscle_models::recruitment_controller`).
//!
//! [`dispatch::Served`] lists the models the shared library's C symbols serve. No global
//! mutable state: every instance owns its model, so instances may run on separate threads.

#![warn(missing_docs)]

#[macro_use]
mod export;

pub mod arm;
pub mod bundle;
pub mod controller;
pub mod dispatch;
mod entry;
pub mod ffi;
pub mod finite;
pub mod fmi2;
pub mod fmi3;
mod fmi3_unsupported;
pub mod instance;
pub mod logging;
pub mod model;
pub mod model_description;
pub mod package;
pub mod simulate;
pub mod ssp;
pub mod state;
pub mod state_machine;
pub mod types;
pub mod variables;

pub use fmi3_unsupported::*;
