//! Reference trajectories for the arm angle: sine (sec 2.6.1, 3.5.1), the smooth tanh
//! step of Eq 3.9 (sec 3.5.3), and an external reference set from outside.
//!
//! Every generator returns the desired angle `theta_d` (rad) *and* its analytic time
//! derivative `theta_d_dot` (rad/s): the model-based feedforward (Eq 3.7) needs the
//! rate, and differentiating a sampled reference numerically would add noise and lag.

use serde::{Deserialize, Serialize};

use crate::control::ReferenceSample;
use crate::error::{self, Result};
use crate::units::deg;

/// `atanh(0.8)`: a tanh step passes 10 % and 90 % of its height at `-/+ atanh(0.8)`.
const ATANH_0_8: f64 = 1.098_612_288_668_109_8;

/// Sinusoidal reference `offset + amplitude sin(2 pi f t + phase)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SineReference {
    /// Mean angle, rad.
    pub offset: f64,
    /// Amplitude (half the peak-to-peak swing), rad.
    pub amplitude: f64,
    /// Frequency, Hz.
    pub frequency: f64,
    /// Phase at `t = 0`, rad (`-pi/2` starts at the bottom of the swing).
    pub phase: f64,
}

impl SineReference {
    /// The chapter-2 lift (sec 2.6.1): -25 deg to +5 deg at 1/4 Hz, starting at the bottom.
    pub fn chapter2_lift() -> Self {
        Self {
            offset: deg(-10.0),
            amplitude: deg(15.0),
            frequency: 0.25,
            phase: -std::f64::consts::FRAC_PI_2,
        }
    }

    /// The chapter-3 tracking test (sec 3.5.1): 10 deg peak-to-peak at `frequency`
    /// (1/8 .. 1 Hz), about `offset`, starting at the bottom.
    pub fn chapter3_tracking(offset: f64, frequency: f64) -> Self {
        Self {
            offset,
            amplitude: deg(5.0),
            frequency,
            phase: -std::f64::consts::FRAC_PI_2,
        }
    }

    fn sample(&self, t: f64) -> ReferenceSample {
        let w = 2.0 * std::f64::consts::PI * self.frequency;
        let arg = w * t + self.phase;
        ReferenceSample {
            angle: self.offset + self.amplitude * arg.sin(),
            rate: self.amplitude * w * arg.cos(),
        }
    }
}

/// Smooth (hyperbolic tangent) step `center + step/2 tanh((t - time)/tau)` with
/// `tau = rise_time / (2 atanh 0.8)`, so that `rise_time` is the 10-90 % rise time
/// (sec 3.5.3). Eq 3.9 is `theta_d = 1/2 [10 tanh((t - 5)/0.04 - 10)]` deg: `center = 0`,
/// `step = 10 deg`, `time = 5.4 s`, `tau = 0.04 s`, i.e. a 10-90 % rise time of 0.0879 s
/// (the thesis's "0.088 s").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SmoothStepReference {
    /// Angle halfway through the step, rad.
    pub center: f64,
    /// Step height (final minus initial angle), rad.
    pub step: f64,
    /// Time of the step's midpoint, s.
    pub time: f64,
    /// 10-90 % rise time, s.
    pub rise_time: f64,
}

impl SmoothStepReference {
    /// Eq 3.9 exactly: a 10 deg step from -5 deg to +5 deg with its midpoint at 5.4 s and
    /// `tau = 0.04 s`.
    pub fn eq_3_9() -> Self {
        Self::from_thesis_form(deg(0.0), deg(10.0), 5.0, 0.04, 10.0)
    }

    /// Builds the step from the thesis's form `center + step/2 tanh((t - t0)/tau - shift)`.
    pub fn from_thesis_form(center: f64, step: f64, t0: f64, tau: f64, shift: f64) -> Self {
        Self {
            center,
            step,
            time: t0 + shift * tau,
            rise_time: 2.0 * ATANH_0_8 * tau,
        }
    }

    /// Time constant `tau` of the tanh, s.
    pub fn tau(&self) -> f64 {
        self.rise_time / (2.0 * ATANH_0_8)
    }

    /// Initial angle (long before the step), rad.
    pub fn initial_angle(&self) -> f64 {
        self.center - 0.5 * self.step
    }

    /// Final angle (long after the step), rad.
    pub fn final_angle(&self) -> f64 {
        self.center + 0.5 * self.step
    }

    fn sample(&self, t: f64) -> ReferenceSample {
        let tau = self.tau();
        let th = ((t - self.time) / tau).tanh();
        ReferenceSample {
            angle: self.center + 0.5 * self.step * th,
            rate: 0.5 * self.step * (1.0 - th * th) / tau,
        }
    }
}

/// Which reference the controller tracks.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ReferenceParams {
    /// A constant angle, rad (rate 0).
    Constant {
        /// The angle, rad.
        angle: f64,
    },
    /// Sinusoid.
    Sine(SineReference),
    /// Smooth tanh step (Eq 3.9).
    SmoothStep(SmoothStepReference),
    /// Angle and rate supplied from outside at every communication point (held
    /// constant between them).
    External,
    /// A start-up ramp from `from` to the main reference's value at `duration`, with zero
    /// rate at both ends (`theta = a + (b - a)(1 - cos(pi t / T))/2`), then the main
    /// reference. The rig's arm starts at rest on its stop; ramping to the start of a
    /// test keeps the valve out of saturation (an experimenter does the same).
    Ramped {
        /// Angle at `t = 0`, rad.
        from: f64,
        /// Ramp duration `T`, s.
        duration: f64,
        /// Reference after the ramp.
        main: Box<ReferenceParams>,
    },
}

impl ReferenceParams {
    /// Checks that every number is finite and that frequencies and rise times are > 0.
    pub fn validate(&self) -> Result<()> {
        match self {
            Self::Constant { angle } => {
                error::finite("reference.angle", *angle)?;
            }
            Self::Sine(s) => {
                error::finite("reference.offset", s.offset)?;
                error::finite("reference.amplitude", s.amplitude)?;
                error::positive("reference.frequency", s.frequency)?;
                error::finite("reference.phase", s.phase)?;
            }
            Self::SmoothStep(s) => {
                error::finite("reference.center", s.center)?;
                error::finite("reference.step", s.step)?;
                error::finite("reference.time", s.time)?;
                error::positive("reference.rise_time", s.rise_time)?;
            }
            Self::External => {}
            Self::Ramped {
                from,
                duration,
                main,
            } => {
                error::finite("reference.from", *from)?;
                error::positive("reference.duration", *duration)?;
                main.validate()?;
            }
        }
        Ok(())
    }

    /// Desired angle and rate at time `t` (s); `external` is returned for
    /// [`ReferenceParams::External`].
    pub fn sample(&self, t: f64, external: ReferenceSample) -> ReferenceSample {
        match self {
            Self::Constant { angle } => ReferenceSample {
                angle: *angle,
                rate: 0.0,
            },
            Self::Sine(s) => s.sample(t),
            Self::SmoothStep(s) => s.sample(t),
            Self::External => external,
            Self::Ramped {
                from,
                duration,
                main,
            } => {
                if t >= *duration {
                    main.sample(t, external)
                } else {
                    let b = main.sample(*duration, external).angle;
                    let x = std::f64::consts::PI * t.max(0.0) / duration;
                    ReferenceSample {
                        angle: from + (b - from) * 0.5 * (1.0 - x.cos()),
                        rate: (b - from) * 0.5 * std::f64::consts::PI / duration * x.sin(),
                    }
                }
            }
        }
    }

    /// This reference preceded by a start-up ramp from `from` lasting `duration` s.
    pub fn ramped_from(self, from: f64, duration: f64) -> Self {
        Self::Ramped {
            from,
            duration,
            main: Box::new(self),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq_3_9_matches_the_thesis_form_exactly() {
        let r = ReferenceParams::SmoothStep(SmoothStepReference::eq_3_9());
        for i in 0..2000 {
            let t = 4.0 + i as f64 * 1e-3;
            let thesis = 0.5 * (10.0 * ((t - 5.0) / 0.04 - 10.0).tanh());
            let got = r.sample(t, ReferenceSample::default()).angle.to_degrees();
            assert!((got - thesis).abs() < 1e-9, "t {t}: {got} vs {thesis}");
        }
    }

    #[test]
    fn startup_ramp_joins_the_main_reference_smoothly() {
        let main = ReferenceParams::Sine(SineReference::chapter2_lift());
        let r = main.clone().ramped_from(deg(-40.0), 4.0);
        r.validate().unwrap();
        let z = ReferenceSample::default();
        assert!((r.sample(0.0, z).angle - deg(-40.0)).abs() < 1e-12);
        assert_eq!(r.sample(0.0, z).rate, 0.0);
        let end = r.sample(4.0 - 1e-9, z);
        assert!((end.angle - main.sample(4.0, z).angle).abs() < 1e-9);
        assert!(end.rate.abs() < 1e-6);
        assert_eq!(r.sample(5.0, z), main.sample(5.0, z));
        for &t in &[0.5, 2.0, 3.5] {
            let h = 1e-6;
            let fd = (r.sample(t + h, z).angle - r.sample(t - h, z).angle) / (2.0 * h);
            assert!((fd - r.sample(t, z).rate).abs() < 1e-6);
        }
        let bad = main.ramped_from(f64::NAN, 4.0);
        assert!(
            bad.validate()
                .unwrap_err()
                .to_string()
                .contains("reference.from")
        );
    }

    #[test]
    fn smooth_step_rise_time_is_0_088_s() {
        // sec 3.5.3: "a 10 degree step with a 10 to 90% rise time of 0.088 s".
        let st = SmoothStepReference::eq_3_9();
        let r = ReferenceParams::SmoothStep(st.clone());
        let z = ReferenceSample::default();
        let (lo, hi) = (deg(-4.0), deg(4.0)); // 10 % and 90 % of -5 .. +5 deg
        let (mut t10, mut t90) = (None, None);
        for i in 0..400_000 {
            let t = 5.2 + i as f64 * 1e-6;
            let a = r.sample(t, z).angle;
            if t10.is_none() && a >= lo {
                t10 = Some(t);
            }
            if t90.is_none() && a >= hi {
                t90 = Some(t);
            }
        }
        let rise = t90.unwrap() - t10.unwrap();
        assert!((rise - 0.088).abs() < 5e-4, "{rise}");
        assert!((st.rise_time - rise).abs() < 2e-6);
        assert_eq!(st.initial_angle(), deg(-5.0));
        assert_eq!(st.final_angle(), deg(5.0));
    }

    #[test]
    fn sine_rate_is_the_derivative() {
        let r = ReferenceParams::Sine(SineReference::chapter2_lift());
        let z = ReferenceSample::default();
        assert!((r.sample(0.0, z).angle - deg(-25.0)).abs() < 1e-12);
        assert!((r.sample(2.0, z).angle - deg(5.0)).abs() < 1e-12);
        for &t in &[0.3, 1.1, 2.7] {
            let h = 1e-6;
            let fd = (r.sample(t + h, z).angle - r.sample(t - h, z).angle) / (2.0 * h);
            assert!((fd - r.sample(t, z).rate).abs() < 1e-7);
        }
    }
}
