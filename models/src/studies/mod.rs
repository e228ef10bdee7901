//! Studies (layer 5, the top): everything that builds and runs a
//! [`System`](crate::system::System) or reproduces a figure of the thesis, on the rig's
//! configuration ([`crate::rig`]: its set-ups, tuned gains and the MPC's model).
//!
//! - chapter 1: the Instron cycle of one muscle ([`quasi_static`]) and the numbers the
//!   chapter states for the three bladders ([`bladder_numbers`]);
//! - chapter 2: the quasi-static efficiency studies ([`recruitment_efficiency`], on the
//!   rig's recruitment-level statics, [`crate::rig::recruitment_statics`]), the average
//!   operating efficiency of Eq 2.1-2.6 ([`operating_efficiency`]), the lift of sec 2.6
//!   ([`lift`]);
//! - chapter 3: tracking Bode points and the plant's response ([`frequency_response`]),
//!   Table 3.2's step response ([`step_response`]) and disturbance rejection
//!   ([`disturbance_rejection`]: a load step during a hold), the simulated Tyreus-Luyben
//!   test ([`closed_loop_tuning`]) and the hardware gain set's identified ultimate point
//!   ([`hardware_ultimate`]);
//! - least-squares identification of the braid angle, `c_v` and the force constants
//!   ([`identification`]);
//! - the one calibration of the rig's unstated parameters (the arm's own moment, the
//!   bundle's force constants), fitted by a stated rule to Table 2.2, the SEM average,
//!   the 827 kPa capacity and Fig 2.5's free strain ([`rig_calibration`]).
//!
//! Rule: a file here may import from every layer below (the rig included) and from other
//! studies, never the other way round: nothing below, and not the FMU, imports a study.

pub mod bladder_numbers;
pub mod closed_loop_tuning;
pub mod disturbance_rejection;
pub mod frequency_response;
pub mod hardware_ultimate;
pub mod identification;
pub mod lift;
pub mod mpc_recruitment;
pub mod operating_efficiency;
pub mod quasi_static;
pub mod recruitment_efficiency;
pub mod rig_calibration;
pub mod step_response;
