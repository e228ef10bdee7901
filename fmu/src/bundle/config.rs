//! The bundle model's identity and limits (what a Reference FMU keeps in `config.h`):
//! its name, description, default experiment, and the array sizes of its variable table.

use crate::model::DefaultExperiment;

/// Model name and FMI model identifier.
pub const MODEL_NAME: &str = "HydraulicMuscleBundle";
/// Description in modelDescription.xml.
pub const MODEL_DESCRIPTION: &str = "Variable-recruitment bundle of hydraulic McKibben muscles with servovalves, supply, orderly recruitment state machine and PI / PI+FF / PI-P+FF angle control; optional built-in 1-DOF arm";
/// Default experiment: the 4 s start-up ramp from rest, then three periods of the 1/4 Hz
/// lift of sec 2.6 at 4.54 kg with variable recruitment and the per-level PI gains, to
/// 16 s; 1 ms communication step.
pub const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment {
    start: 0.0,
    stop: 16.0,
    step: 0.001,
};
/// Most motor units the table has variables for.
pub const MAX_UNITS: usize = 6;
/// Most fibers the table has variables for.
pub const MAX_FIBERS: usize = 12;
/// Longest communication step, s. The controller samples at 1 kHz and the plant
/// sub-steps at up to 1 ms, so a step costs CPU time in proportion to its length (about
/// 3 ms per simulated second on the 2-core development machine): 100 s bounds one
/// `DoStep` call to well under a second, and covers the default experiment (16 s) in
/// one step.
pub const MAX_STEP: f64 = 100.0;
