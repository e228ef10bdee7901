//! `RecruitmentController`: the rig's real-time controller as an FMU of its own: the
//! orderly recruitment state machine (sec 2.5.4, Table 2.1) and the PI / PI + FF /
//! PI-P + FF angle controllers (sec 2.5.3, 3.3) with per-level gains, sampled every
//! `controller.period` (1 ms), with the measured angle, unit pressures and supply
//! pressure as inputs and each unit's valve command and the recruitment level as
//! outputs. A system tool can put it in front of the bundle (`ssp/HydraulicArm.ssp`)
//! or in front of its own plant.
//!
//! It runs `hydromuscle_models::recruitment_controller`, the code the bundle archive
//! runs inside; its parameters are the bundle archive's controller, recruitment,
//! reference and layout parameters (same names, meanings, ranges and defaults).
//!
//! | file | content |
//! |---|---|
//! | `mod.rs` | name, description, default experiment |
//! | `variables.rs` | the access keys and the rows of the table: the bundle archive's parameter rows marked `.shared()`, then its own inputs and outputs |
//! | `stepping.rs` | [`RecruitmentController`]: the `FmuModel` implementation |
//! | `documentation.html` | the model's part of documentation/index.html |

pub mod stepping;
pub mod variables;

use crate::model::DefaultExperiment;

pub use stepping::RecruitmentController;
pub use variables::{ControllerAccess, ControllerInput, ControllerOutput};

/// Model name and FMI model identifier.
pub const MODEL_NAME: &str = "RecruitmentController";
/// Description in modelDescription.xml.
pub const MODEL_DESCRIPTION: &str = "Real-time controller of a variable-recruitment hydraulic muscle bundle: orderly recruitment state machine with hysteretic pressure thresholds (Table 2.1) and PI / PI+FF / PI-P+FF angle control with per-level gains at 1 kHz; inputs measured angle, unit pressures and supply pressure, outputs each unit's valve command and the recruitment level";
/// Default experiment: the controller alone in front of an arm that does not move (all
/// inputs at their start values): the reference's start-up ramp and lift, and the
/// commands it sends; 6 s at 1 ms.
pub const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment {
    start: 0.0,
    stop: 6.0,
    step: 0.001,
};
