//! # hydromuscle-models
//!
//! Physics and control of hydraulic McKibben artificial muscles and of a
//! variable-recruitment bundle of motor units, after the thesis (chapter 1: energetics
//! and bladder materials; chapter 2: variable recruitment; chapter 3: feedforward and
//! cascade control).
//!
//! SI units everywhere inside (m, m^3, Pa, N, s, rad, m^3/s, V); [`units`] converts at
//! the edges. No FFI, no I/O besides the compiled-in [`presets`].
//!
//! ## Layers
//!
//! A file imports only from its own layer or a layer below it:
//!
//! | layer | modules | what |
//! |---|---|---|
//! | 5 | [`studies`] | everything that runs a [`System`] to reproduce a figure or compare designs; the FMU never imports it |
//! | 4 | [`rig`] | the configuration the shipped FMU and the scenarios run with: the rig's set-ups, tuned gains (and the integrator gain and level statics they follow from), the start-up ramp, the recruitment's pressure filter, the MPC's rig model |
//! | 3 | [`system`], [`window_metrics`], [`recruitment_controller`], [`recruitment`], [`reference`](mod@reference) | the closed loop the FMU wraps; the study metrics it integrates over a window; the recruitment controller it runs at 1 kHz (state machine, angle controller, reference), which the controller FMU runs alone; the state machine and reference trajectories |
//! | 2 | [`control`] | the control laws: PI, feedforward, cascade, gain tables, Tyreus-Luyben and the ultimate-gain search |
//! | 1 | [`physics`] | the components: geometry, force, fluid, valve, supply, fiber, motor unit, bundle, energy, arm |
//! | 0 | [`error`], [`units`], [`presets`], [`quadrature`], [`optimize`] | the vocabulary every layer shares |

#![warn(missing_docs)]

pub mod control;
pub mod error;
pub mod optimize;
pub mod physics;
pub mod presets;
pub mod quadrature;
pub mod recruitment;
pub mod recruitment_controller;
pub mod reference;
pub mod rig;
pub mod studies;
pub mod system;
pub mod system_params;
pub mod units;
pub mod window_metrics;

pub use control::{ControllerKind, ControllerParams};
pub use error::{ModelError, Result};
pub use physics::arm::ArmParams;
pub use physics::bundle::{Bundle, BundleInputs, BundleParams, SolverCounters};
pub use recruitment::{RecruitmentParams, RecruitmentThresholds};
pub use reference::ReferenceParams;
pub use rig::gains::GainSet;
pub use studies::lift::{LiftMetrics, LiftOptions, run_lift};
pub use system::{CommandSource, ExternalInputs, PlantMode, System, SystemOutputs, SystemParams};
