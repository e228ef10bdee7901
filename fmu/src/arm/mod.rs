//! `MuscleArm`: the rig's arm, its load and the Scotch yoke that turns the arm angle
//! into the bundle's stroke (Eq 3.2), as a plant FMU of its own, so that a system tool
//! can put it behind this bundle (`ssp/HydraulicArm.ssp`), behind another actuator, or
//! replace it by its own arm.
//!
//! Inputs: the bundle's tension (or each fiber's, summed: all fibers pull along the
//! bundle axis); outputs: angle and rate, the stroke, each fiber's chord and chord rate
//! (`l0 - x`), torques, power and energies. The equations are `hydromuscle_models`'s
//! reduced arm ([`hydromuscle_models::physics::arm`]): the same code as the bundle
//! archive's built-in arm, so the two-archive system and the single archive move the arm
//! alike.
//!
//! | file | content |
//! |---|---|
//! | `mod.rs` | name, description, default experiment |
//! | `params.rs` | [`ArmFmuParams`] and the models' `ArmParams` built from them |
//! | `variables.rs` | the access keys and the rows of the table |
//! | `stepping.rs` | [`MuscleArm`]: held inputs, the arm, the `FmuModel` implementation |
//! | `documentation.html` | the model's part of documentation/index.html |

pub mod params;
pub mod stepping;
pub mod variables;

use crate::model::DefaultExperiment;

pub use params::ArmFmuParams;
pub use stepping::MuscleArm;
pub use variables::{ArmAccess, ArmInput, ArmOutput};

/// Model name and FMI model identifier.
pub const MODEL_NAME: &str = "MuscleArm";
/// Description in modelDescription.xml.
pub const MODEL_DESCRIPTION: &str = "The muscle-driven robot arm of the thesis's rig as a plant: 1-DOF arm with load, joint friction and hard stops, and the Scotch yoke x = R (sin theta - sin theta_0) (Eq 3.2); input the bundle tension (or per-fiber tensions), outputs angle, rate, stroke and each fiber's chord";
/// Default experiment: from rest on the lower stop, a constant tension 10 % above the
/// holding tension `m g L / R` lifts the 4.54 kg load to the upper stop; 2 s at 1 ms.
pub const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment {
    start: 0.0,
    stop: 2.0,
    step: 0.001,
};
/// Start value of the tension input: 10 % above the holding tension at 4.54 kg.
pub const DEFAULT_TENSION_FACTOR: f64 = 1.1;
