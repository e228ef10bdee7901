//! Reference trajectories for the arm angle: sine (sec 2.6.1, 3.5.1), the smooth tanh
//! step of Eq 3.9 (sec 3.5.3), and an external reference set from outside.
//!
//! Every generator returns the desired angle `theta_d` (rad) *and* its analytic time
//! derivative `theta_d_dot` (rad/s): the model-based feedforward (Eq 3.7) needs the
//! rate, and differentiating a sampled reference numerically would add noise and lag.

use serde::{Deserialize, Serialize};

use crate::error::{self, Result};
use crate::units::deg;

/// `atanh(0.8)`: a tanh step passes 10 % and 90 % of its height at `-/+ atanh(0.8)`.
const ATANH_0_8: f64 = 1.098_612_288_668_109_8;

/// Desired angle and angular rate at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ReferenceSample {
    /// Desired arm angle `theta_d`, rad (w.r.t. the horizontal).
    pub angle: f64,
    /// Desired angular rate `theta_d_dot`, rad/s.
    pub rate: f64,
}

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
/// (the seed's "0.088 s").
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
        Self::from_seed_form(deg(0.0), deg(10.0), 5.0, 0.04, 10.0)
    }

    /// Builds the step from the seed's form `center + step/2 tanh((t - t0)/tau - shift)`.
    pub fn from_seed_form(center: f64, step: f64, t0: f64, tau: f64, shift: f64) -> Self {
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
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq_3_9_matches_the_seed_form_exactly() {
        let r = ReferenceParams::SmoothStep(SmoothStepReference::eq_3_9());
        for i in 0..2000 {
            let t = 4.0 + i as f64 * 1e-3;
            let seed = 0.5 * (10.0 * ((t - 5.0) / 0.04 - 10.0).tanh());
            let got = r.sample(t, ReferenceSample::default()).angle.to_degrees();
            assert!((got - seed).abs() < 1e-9, "t {t}: {got} vs {seed}");
        }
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
