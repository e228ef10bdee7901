//! The `HydraulicMuscleBundle` FMU as the rig's driver, in the order a run meets it:
//!
//! - `archive.rs`: the `.fmu` unpacked safely and its binary's exports checked
//!   ([`archive::unpack`], [`archive::check_exports`]);
//! - `logger.rs`: the FMU's own logged messages, kept so that a refused FMI call says why;
//! - `driver.rs`: [`driver::FmuDriver`], the imported FMU as a
//!   [`crate::driver::MuscleDriver`] (FMI 3 by default, FMI 2 selectable).

pub mod archive;
pub mod driver;
pub mod logger;
