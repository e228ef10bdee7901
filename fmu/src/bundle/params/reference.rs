//! `reference.*`: the angle the controller tracks: external, the sine of the lifts
//! (sec 2.6.1), the smooth step of Eq 3.9 or a constant, after a start-up ramp from the
//! initial arm angle.

use hydromuscle_models::reference::{ReferenceParams, SineReference, SmoothStepReference};
use hydromuscle_models::rig::system_presets::STARTUP_RAMP;
use serde::{Deserialize, Serialize};

use crate::bundle::params::{Access, FmuParams};
use crate::variables::{Variable, param};

/// The reference (SI); each mode's constants are kept while another mode is chosen.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Reference {
    /// Reference mode (0 external, 1 sine, 2 smooth step, 3 constant).
    pub mode: i32,
    /// The sine (mode 1).
    pub sine: SineReference,
    /// The smooth step (mode 2; its `step` is `reference.step.height`).
    pub step: SmoothStepReference,
    /// Constant reference, rad (mode 3).
    pub constant: f64,
    /// Start-up ramp from the initial arm angle to the reference, s (0: none).
    pub startup_ramp: f64,
}

impl Default for Reference {
    /// The 1/4 Hz lift of sec 2.6.1 after the rig's start-up ramp.
    fn default() -> Self {
        Self {
            mode: 1,
            sine: SineReference::chapter2_lift(),
            step: SmoothStepReference {
                center: (-10.0f64).to_radians(),
                step: 10.0f64.to_radians(),
                time: 2.0,
                rise_time: 0.25,
            },
            constant: (-10.0f64).to_radians(),
            startup_ramp: STARTUP_RAMP,
        }
    }
}

impl FmuParams {
    /// The reference from the mode, after the start-up ramp (not for an external one).
    pub fn reference(&self) -> ReferenceParams {
        let r = &self.reference;
        let main = match r.mode {
            0 => ReferenceParams::External,
            1 => ReferenceParams::Sine(r.sine.clone()),
            2 => ReferenceParams::SmoothStep(r.step.clone()),
            _ => ReferenceParams::Constant { angle: r.constant },
        };
        if r.startup_ramp > 0.0 && r.mode != 0 {
            main.ramped_from(self.arm.initial_angle, r.startup_ramp)
        } else {
            main
        }
    }
}

/// The rows of `reference.*`.
pub fn rows() -> Vec<Variable<Access>> {
    vec![
        param("reference.mode", int!(reference.mode)).shared()
            .fixed()
            .integer()
            .range(0.0, 3.0)
            .description("0 external input, 1 sine, 2 smooth tanh step (Eq 3.9), 3 constant"),
        param("reference.sine.offset", real!(reference.sine.offset)).shared()
            .tunable()
            .unit("rad")
            .range(-1.57, 1.57)
            .models("reference.offset")
            .description("Sine reference offset (sec 2.6.1 lift: -10 deg)"),
        param("reference.sine.amplitude", real!(reference.sine.amplitude)).shared()
            .tunable()
            .unit("rad")
            .range(-1.57, 1.57)
            .models("reference.amplitude")
            .description("Sine reference amplitude (sec 2.6.1 lift: 15 deg)"),
        param("reference.sine.frequency", real!(reference.sine.frequency)).shared()
            .tunable()
            .unit("Hz")
            .min(1e-6)
            .max(10.0)
            .models("reference.frequency")
            .description("Sine reference frequency (sec 2.6.1: 1/4 Hz)"),
        param("reference.sine.phase", real!(reference.sine.phase)).shared()
            .tunable()
            .unit("rad")
            .range(-7.0, 7.0)
            .models("reference.phase")
            .description("Sine reference phase (-pi/2: start at the bottom)"),
        param("reference.step.center", real!(reference.step.center)).shared()
            .tunable()
            .unit("rad")
            .range(-1.57, 1.57)
            .models("reference.center")
            .description("Smooth step: mid angle (Eq 3.9)"),
        param("reference.step.height", real!(reference.step.step)).shared()
            .tunable()
            .unit("rad")
            .range(-std::f64::consts::PI, std::f64::consts::PI)
            .models("reference.step")
            .description("Smooth step: height (Eq 3.9)"),
        param("reference.step.time", real!(reference.step.time)).shared()
            .tunable()
            .unit("s")
            .range(-1e6, 1e6)
            .models("reference.time")
            .description("Smooth step: time of the mid point (Eq 3.9)"),
        param("reference.step.rise_time", real!(reference.step.rise_time)).shared()
            .tunable()
            .unit("s")
            .min(1e-6)
            .max(1e3)
            .models("reference.rise_time")
            .description("Smooth step: rise time (Eq 3.9)"),
        param("reference.constant", real!(reference.constant)).shared()
            .tunable()
            .unit("rad")
            .range(-1.57, 1.57)
            .models("reference.angle")
            .description("Constant reference angle (mode 3)"),
        param("reference.startup_ramp", real!(reference.startup_ramp)).shared()
            .tunable()
            .unit("s")
            .min(0.0)
            .max(1e3)
            .models("reference.duration")
            .description("Start-up ramp from arm.initial_angle to the reference (zero rate at both ends), s; 0: none; not applied to an external reference"),
    ]
}
