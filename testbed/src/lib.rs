//! # hydromuscle-testbed
//!
//! The robot-arm rig of the thesis (sec 2.5, 3.2) in rapier3d: loaded from `urdf/arm.urdf`
//! and its muscle sidecar `urdf/muscles.toml`, driven per step by a [`driver::MuscleDriver`]
//! (the `HydraulicMuscleBundle` FMU, or constant tensions for physics checks), with the
//! buckled shapes of slack fibers computed as polylines for the renderer.
//!
//! The folders follow a run from its file to its outputs:
//!
//! - `scenario/`: a scenario file ([`scenario::Scenario`]) and its run;
//! - `rig/`: the rapier rig from URDF and sidecar, its reduced 1-DOF model and the buckled
//!   shapes of slack fibers;
//! - `driver.rs`: what drives the fibers ([`MuscleDriver`]); `fmu/`: the FMU as one;
//!   `testbed.rs`: a rig and its driver stepped together ([`Testbed`]);
//! - `run/`: what a run writes and who watches it ([`RunObserver`]: `timeseries.csv`,
//!   `frames.csv`, the measurements, the progress bars), its folder and plots;
//! - `view/`: the rig drawn (live while it runs, or afterwards from `frames.csv`) and the
//!   charts;
//! - `commands/` and `bench.rs`: what the command line's subcommands do and print;
//!   `suggest.rs`: the "did you mean" of a misspelt name.

#![warn(missing_docs)]

pub mod bench;
pub mod commands;
pub mod driver;
pub mod error;
pub mod fmu;
pub mod rig;
pub mod run;
pub mod scenario;
pub mod suggest;
pub mod testbed;
pub mod view;

pub use driver::{ConstantTension, DriverInputs, FiberOutput, MuscleDriver};
pub use error::{Result, TestbedError};
pub use rig::sidecar::MuscleSidecar;
pub use rig::{
    Chord, ElbowJoint, RIG_COLLISION_GROUPS, Rig, RigFiles, RigOptions, RigPart, RigShape,
    YokeModel,
};
pub use run::observer::{RunObserver, StepView, Tee};
pub use testbed::Testbed;
