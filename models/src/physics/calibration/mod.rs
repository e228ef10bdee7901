//! Calibrated muscle presets: constants chosen or fitted so that the thesis's stated
//! numbers hold (sec 1.4-1.5, Fig 1.8, 1.13 for the chapter 1 bladders; Table 2.2 and
//! sec 2.6.1 for the chapter 2 bundle fiber).

pub mod bladders;
pub mod preset_schema;
pub mod silicone_bundle;

pub use bladders::Bladder;
pub use preset_schema::{CalibratedMuscle, MusclePreset, load_muscle};
pub use silicone_bundle::{SILICONE_BUNDLE_FORCE, silicone_bundle_force, silicone_bundle_muscle};
