//! The rig (layer 4): the configuration the shipped FMU and the scenarios run with,
//! between the closed loop ([`crate::system`], layer 3) and the studies (layer 5) that
//! reproduce the thesis's figures with it.
//!
//! - the rig's set-ups per chapter ([`system_presets`]: `SystemParams::chapter2_lift`,
//!   `SystemParams::chapter3`), the start-up ramp off the lower stop
//!   ([`system_presets::STARTUP_RAMP`]) and the low-pass filter on the pressures the
//!   recruitment machine reads ([`system_presets::RIG_PRESSURE_FILTER`],
//!   [`system_presets::rig_recruitment`]);
//! - their tuned gains ([`gains`]: the simulated tuning and the hardware ultimate
//!   gain's, selected by [`gains::GainSet`]; the rig's feedforward and inner gain), each
//!   loop's integrator gain they scale by ([`plant_gain`]), and the statics of a
//!   recruitment level on the rig's lever that it needs ([`recruitment_statics`]);
//! - the MPC's model of the rig from what the controller knows ([`mpc_model`]).
//!
//! Rule: a file here imports from the layers below (`system` and down) and from other
//! files here, never from [`crate::studies`]; the FMU (`hydromuscle-fmu`) imports this
//! layer and never the studies.

pub mod gains;
pub mod mpc_model;
pub mod plant_gain;
pub mod recruitment_statics;
pub mod system_presets;
