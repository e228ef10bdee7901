//! `HydraulicMuscleBundle`: the binding of `hydromuscle_models::system::System` to FMI
//! variables, the one model folder of this crate (Reference-FMUs style: the model, no
//! FMI logic; the glue around it is written against [`crate::model::FmuModel`]).
//!
//! | file | content |
//! |---|---|
//! | `config.rs` | name, description, default experiment, array limits |
//! | `names.rs` | the models' parameter paths in errors renamed to the FMI variables the user set (from the table) |
//! | `params/` | [`FmuParams`], one file per parameter group (`geometry`, `force`, ..., `arm`): its fields, defaults, build step and rows; the `SystemParams` built from them |
//! | `access.rs` | the per-level gains, inputs and outputs that [`Access`] (in `params/`) names |
//! | `units.rs` | the units of the variables, with display units |
//! | `variables.rs` | the rows of the variable table: `time`, the parameter groups' rows, the inputs and outputs |
//! | `stepping.rs` | [`HydraulicMuscleBundle`]: the `FmuModel` implementation (get/set, initialise, step) |
//! | `documentation.html` | the model's part of documentation/index.html |

pub mod access;
pub mod config;
pub mod names;
pub mod params;
pub mod stepping;
pub mod units;
pub mod variables;

pub use access::{Gain, Input, Metric, Output};
pub use config::{DEFAULT_EXPERIMENT, MAX_FIBERS, MAX_UNITS, MODEL_DESCRIPTION, MODEL_NAME};
pub use params::{Access, FmuParams, GainSource};
pub use stepping::HydraulicMuscleBundle;
