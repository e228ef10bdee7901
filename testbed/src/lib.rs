//! # hydromuscle-testbed
//!
//! The robot-arm rig of the thesis (sec 2.5, 3.2) in rapier3d: loaded from `urdf/arm.urdf`
//! and its muscle sidecar `urdf/muscles.toml`, driven per step by a [`driver::MuscleDriver`]
//! (the `HydraulicMuscleBundle` FMU, or constant tensions for physics checks), with the
//! buckled shapes of slack fibers computed as polylines for the renderer.

#![warn(missing_docs)]

pub mod bench;
pub mod buckling;
pub mod driver;
pub mod error;
pub mod fmu_archive;
pub mod fmu_driver;
pub mod fmu_log;
mod frame_sink;
pub mod frames;
pub mod interrupt;
pub mod measure;
pub mod observer;
pub mod palette;
pub mod plot;
pub mod progress;
pub mod reduced_arm;
pub mod replay;
pub mod rig;
pub mod run_folder;
pub mod run_plots;
pub mod scenario;
pub mod scene;
pub mod sidecar;
pub mod testbed;
pub mod timeseries;
pub mod video;

pub use driver::{ConstantTension, DriverInputs, FiberOutput, MuscleDriver};
pub use error::{Result, TestbedError};
pub use observer::{RunObserver, StepView, Tee};
pub use rig::{
    Chord, ElbowJoint, RIG_COLLISION_GROUPS, Rig, RigOptions, RigPart, RigShape, YokeModel,
};
pub use sidecar::MuscleSidecar;
pub use testbed::Testbed;
