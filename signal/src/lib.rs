//! # hydromuscle-signal
//!
//! One definition of each measurement the workspace takes on a sampled response, in
//! the words of the thesis (sec 3.5.2-3.5.3, Fig 3.11, Table 3.2). Physics-free: plain numbers in, plain numbers out, std only.
//! The models and the report measure through this crate, so that a number in a test
//! and in the report means the same thing; it reproduces the testbed's sine fit and
//! Bode point bit for bit and its classical step metrics by name, for `summary.json`.
//!
//! | module | measurement |
//! |---|---|
//! | [`trace`] | [`Trace`]: values `y[k]` at times `t[k]`, checked once |
//! | [`step`] | Table 3.2's step metrics: rise time 0 -> 100 %, delay time, settling time (5 %), maximum overshoot; the classical 10-90 % rise and 2 % settling by name |
//! | [`sine_fit`] | least-squares sine `a sin wt + b cos wt + c`: amplitude and phase |
//! | [`fourier`] | the Fourier coefficient at one frequency and the ratio of two |
//! | [`disturbance`] | the response of a held output to a disturbance: peak deviation, recovery time into a band (Table 3.2's "disturbance rejection") |
//! | [`bode`] | a Bode point of one signal against another (from sine fits or from Fourier coefficients), phase wrapping, the -3 dB bandwidth |
//!
//! Units are the caller's: times in s, frequencies in Hz, the values in whatever unit
//! the signal has (a ratio of two signals is then unitless).

#![warn(missing_docs)]

pub mod bode;
pub mod disturbance;
pub mod fourier;
pub mod sine_fit;
pub mod step;
pub mod trace;

pub use bode::{BodePoint, bandwidth_3db, wrap_phase_deg};
pub use disturbance::{DisturbanceMetrics, disturbance_response};
pub use fourier::{Phasor, coefficient_ratio, fourier_coefficient};
pub use sine_fit::{SineFit, fit_sine};
pub use step::{Step, StepClock, StepMetrics};
pub use trace::{SignalError, Trace};
