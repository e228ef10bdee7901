//! Proportional-integral control (sec 3.3.1, Fig 3.3; sec 2.5.2-2.5.3, Fig 2.13(b)).
//!
//! Discrete form at sample period `T`: the error integral is accumulated by the
//! backward rectangle rule, `I_k = I_{k-1} + T e_k`, and multiplied by the integral
//! gain of the current recruitment level, `y_k = Kp e_k + Ki I_k` (Fig 2.13(b): "the
//! integral of the error is multiplied with the integral gain lookup table output", so
//! a level shift changes the integral action with the gain, as on the rig).
//!
//! Anti-windup ([`AntiWindup`], an option of this model; the thesis describes none):
//! with [`AntiWindup::ConditionalIntegration`] (clamping) the integral is not updated
//! at a sample where the final actuator command is saturated *and* the error would
//! drive it further into saturation, so it never grows while the valve is at its +-10 V
//! limit. The default, [`AntiWindup::None`], is the thesis's: its PI+FF overshoots less
//! "due to the integrator not winding up as much because the feedforward term reduces
//! the initial error" (sec 3.5.3), i.e. its integrator winds up.

use serde::{Deserialize, Serialize};

use crate::error::{self, Result};

/// Gains of one PI controller. For the angle loop `kp` is in V/rad and `ki` in
/// V/(rad s); for the outer loop of the cascade, Pa/rad and Pa/(rad s).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PiGains {
    /// Proportional gain.
    pub kp: f64,
    /// Integral gain (`kp / tau_I`).
    pub ki: f64,
}

impl PiGains {
    /// Gains from a controller gain `kc` and integral time `tau_i` (s): `ki = kc/tau_i`.
    pub fn from_time_constant(kc: f64, tau_i: f64) -> Self {
        Self {
            kp: kc,
            ki: kc / tau_i,
        }
    }

    /// Checks both gains are finite and not negative; `name` prefixes the error.
    pub fn validate(&self, name: &str) -> Result<()> {
        error::non_negative(&format!("{name}.kp"), self.kp)?;
        error::non_negative(&format!("{name}.ki"), self.ki)?;
        Ok(())
    }
}

/// How the integral treats a saturated actuator.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AntiWindup {
    /// The integral always integrates the error (the thesis's PI, sec 3.5.3).
    #[default]
    None,
    /// Conditional integration: the integral holds while the actuator is saturated in the
    /// direction the error pushes (an option of this model).
    ConditionalIntegration,
}

impl AntiWindup {
    /// The mode with integer code `code` (FMU parameter `controller.anti_windup`):
    /// 0 none (the thesis's), 1 conditional integration; `name` names the parameter.
    pub fn from_code(name: &str, code: i64) -> Result<Self> {
        match code {
            0 => Ok(Self::None),
            1 => Ok(Self::ConditionalIntegration),
            c => Err(error::out_of_range(
                name,
                c as f64,
                "0 (none, the thesis's) or 1 (conditional integration)",
            )),
        }
    }

    /// Integer code (inverse of [`AntiWindup::from_code`]).
    pub fn code(self) -> i64 {
        match self {
            Self::None => 0,
            Self::ConditionalIntegration => 1,
        }
    }
}

/// State of a discrete PI controller: the error integral.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct PiState {
    /// Integral of the error, (unit of the error) s.
    pub integral: f64,
}

impl PiState {
    /// Tentative output `kp e + ki (I + T e)` and the tentative integral.
    pub fn propose(&self, gains: &PiGains, error: f64, period: f64) -> (f64, f64) {
        let i = self.integral + period * error;
        (gains.kp * error + gains.ki * i, i)
    }

    /// Accepts the tentative integral unless `hold` (an anti-windup condition holds).
    pub fn commit(&mut self, tentative_integral: f64, hold: bool) {
        if !hold {
            self.integral = tentative_integral;
        }
    }
}

/// Whether a loop saturated in direction `saturated_dir` (+1 at the upper limit, -1 at
/// the lower, 0 free) is pushed further into saturation by `error`.
pub fn pushes_into_saturation(saturated_dir: f64, error: f64) -> bool {
    saturated_dir != 0.0 && saturated_dir * error >= 0.0
}
