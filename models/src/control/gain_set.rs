//! Which Tyreus-Luyben gains the rig's loops use: those of the simulated ultimate-gain
//! test ([`GainSet::SimulatedTuning`], preset `controller_gains`), or those of the
//! hardware's ultimate gain ([`GainSet::HardwareUltimateGain`], preset
//! `hardware_gains`).
//!
//! The simulated test oscillates at ~105 V/rad for the chapter 3 SEM (a gravity-return
//! bound, `control::frequency_response`), ten times the ultimate gain the rig's PI
//! response implies; no plausible unstated plant parameter closes that gap
//! (`examples/plant_sensitivity`). The hardware set takes the rig's ultimate gain as one
//! identified number: `r = K_u,hw / K_u,sim`, identified once from Fig 3.11 (the PI's
//! amplitude ratio of -11 dB at 1 Hz, sec 3.5), and applies it to every loop: each
//! Tyreus-Luyben tuning (`K_c = K_u / 3.2`, `tau_I = 2.2 P_u`) is redone from
//! `r K_u,sim` with the simulated `P_u`, so every PI gain (chapter 2 SEM and levels,
//! chapter 3 PI and the cascade's outer loop) is scaled by `r`; the cascade's inner
//! pressure gain stays the inverse valve pressure sensitivity (sec 3.3.3), which does
//! not come from an ultimate-gain test. There is no per-figure or per-loop factor:
//! everything else the set predicts (lags, bandwidth, step metrics, chapter 2 lifts) is
//! a prediction, pinned in `tests/hardware_gains.rs`.

use serde::{Deserialize, Serialize};

use crate::error::{self, ModelError, Result};
use crate::presets::{self, Quantity};

use super::pi::PiGains;
use super::rig_gains::TunedLoop;

/// Name of the compiled-in preset of the hardware gain set.
pub const HARDWARE_GAINS_PRESET: &str = "hardware_gains";

/// Which tuned gains the rig's controllers use.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum GainSet {
    /// Tyreus-Luyben from the simulated ultimate-gain tests (preset `controller_gains`).
    #[default]
    SimulatedTuning,
    /// Tyreus-Luyben from the hardware's ultimate gain, `r K_u,sim` with the simulated
    /// `P_u` (preset `hardware_gains`, `r` identified from Fig 3.11).
    HardwareUltimateGain,
}

impl GainSet {
    /// The set with integer code `code` (FMU parameter `controller.gain_set`):
    /// 0 simulated tuning, 1 hardware ultimate gain; `name` names the parameter in the
    /// error.
    pub fn from_code(name: &str, code: i64) -> Result<Self> {
        match code {
            0 => Ok(Self::SimulatedTuning),
            1 => Ok(Self::HardwareUltimateGain),
            c => Err(error::out_of_range(
                name,
                c as f64,
                "0 (simulated tuning) or 1 (hardware ultimate gain)",
            )),
        }
    }

    /// Integer code of the set (inverse of [`GainSet::from_code`]).
    pub fn code(self) -> i64 {
        match self {
            Self::SimulatedTuning => 0,
            Self::HardwareUltimateGain => 1,
        }
    }

    /// Factor on the simulated sets' PI gains (and ultimate gains): 1 for the simulated
    /// tuning, the preset's `r` for the hardware set.
    pub fn ratio(self) -> Result<f64> {
        match self {
            Self::SimulatedTuning => Ok(1.0),
            Self::HardwareUltimateGain => hardware_gains()?.ratio(),
        }
    }

    /// `gains` (a simulated-tuning PI set) for this gain set.
    pub fn scale(self, gains: PiGains) -> Result<PiGains> {
        let r = self.ratio()?;
        Ok(PiGains {
            kp: r * gains.kp,
            ki: r * gains.ki,
        })
    }
}

/// The preset `hardware_gains`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct HardwareGains {
    /// `r = K_u,hw / K_u,sim`, dimensionless, with how it was identified.
    pub ratio: Quantity,
    /// The figure point `r` was fitted to: the PI's amplitude ratio at
    /// [`HardwareGains::fitted_frequency`], dB (Fig 3.11: -11 dB).
    pub fitted_amplitude: Quantity,
    /// Frequency of the fitted point (Fig 3.11: 1 Hz).
    pub fitted_frequency: Quantity,
    /// Resulting chapter 3 PI loop (`r` times the simulated set's), recorded for the
    /// reader; the model computes it from `ratio` and `controller_gains`.
    pub chapter3_pi: TunedLoop,
    /// Resulting outer loop of the cascade (`r` times the simulated set's).
    pub chapter3_cascade_outer: TunedLoop,
}

impl HardwareGains {
    /// `r`, checked positive and finite.
    pub fn ratio(&self) -> Result<f64> {
        let r = self.ratio.si(HARDWARE_GAINS_PRESET, "ratio", "1")?;
        if r <= 0.0 {
            return Err(ModelError::Preset {
                preset: HARDWARE_GAINS_PRESET.to_string(),
                message: format!("`ratio` must be positive, got {r}"),
            });
        }
        Ok(r)
    }
}

/// Parses the compiled-in preset `hardware_gains`.
pub fn hardware_gains() -> Result<HardwareGains> {
    static CACHE: std::sync::OnceLock<HardwareGains> = std::sync::OnceLock::new();
    presets::load_cached(&CACHE, HARDWARE_GAINS_PRESET)
}

/// Amplitude ratio (dB) of the chapter 3 PI loop at `frequency` Hz (10 deg peak to
/// peak about 0 deg, as in Fig 3.11) with the simulated PI gains times `ratio`.
pub fn chapter3_pi_amplitude_db(ratio: f64, frequency: f64) -> Result<f64> {
    use crate::control::{ControllerParams, GainTable};
    use crate::reference::{ReferenceParams, SineReference};
    use crate::system::{ControllerKind, SystemParams};
    error::positive("gain_set.ratio", ratio)?;
    error::positive("gain_set.fitted_frequency", frequency)?;
    let mut p = SystemParams::chapter3(ControllerKind::Pi, ReferenceParams::External)?;
    let sim = super::rig_gains::rig_gains()?
        .chapter3
        .pi
        .gains("V/rad", "V/rad/s")?;
    p.controller = ControllerParams::Pi {
        gains: GainTable::uniform(PiGains {
            kp: ratio * sim.kp,
            ki: ratio * sim.ki,
        }),
    };
    let sine = SineReference::chapter3_tracking(0.0, frequency);
    let t = super::frequency_response::tracking_point(&p, sine, 4.0 + 2.0 / frequency.min(1.0), 2)?;
    Ok(t.amplitude_ratio_db)
}

/// Identifies `r`: the factor on the simulated chapter 3 PI gains at which the loop's
/// amplitude ratio at `frequency` Hz is `target_db` (Fig 3.11: -11 dB at 1 Hz), by
/// bisection in `ln r` on `[0.05, 1]` to `rel_tol`. On that bracket the amplitude
/// ratio grows with the gain (-22 dB at 0.05, +0.6 dB at 1); below it the loop is too
/// soft to lift the arm off its stop within the test and the "amplitude ratio" of the
/// clipped response is meaningless (it jumps between -4 and -12 dB). Errors when the
/// target is not bracketed.
pub fn identify_ratio(target_db: f64, frequency: f64, rel_tol: f64) -> Result<f64> {
    error::finite("gain_set.target_db", target_db)?;
    error::positive("gain_set.rel_tol", rel_tol)?;
    let (mut lo, mut hi) = (0.05f64, 1.0f64);
    let f_lo = chapter3_pi_amplitude_db(lo, frequency)? - target_db;
    let f_hi = chapter3_pi_amplitude_db(hi, frequency)? - target_db;
    if f_lo > 0.0 || f_hi < 0.0 {
        return Err(error::out_of_range(
            "gain_set.target_db",
            target_db,
            &format!(
                "not bracketed: the PI reaches {:.2} dB at r = {lo} and {:.2} dB at r = {hi}",
                f_lo + target_db,
                f_hi + target_db
            ),
        ));
    }
    while hi / lo > 1.0 + rel_tol {
        let mid = (lo * hi).sqrt();
        if chapter3_pi_amplitude_db(mid, frequency)? < target_db {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok((lo * hi).sqrt())
}
