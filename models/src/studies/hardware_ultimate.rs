//! The hardware gain set's two identified numbers
//! ([`crate::rig::gains::GainSet::HardwareUltimateGain`]): the rig's ultimate
//! gain `K_u,hw` and period `P_u,hw` of the chapter 3 PI loop, the hardware test whose
//! Tyreus-Luyben gains (sec 3.3.1, `K_c = K_u / 3.2`, `tau_I = 2.2 P_u`) are the PI of
//! Fig 3.8 and 3.11. The thesis reports neither.
//!
//! **Why not the simulated test's.** The simulated ultimate-gain test oscillates at
//! ~110 V/rad, an amplitude-dependent bound of the arm's gravity return
//! (`studies::frequency_response`), ten times what the rig's PI implies; and its period
//! is bistable (0.26 s or 0.35 s for a 0.3 % change of the arm's inertia).
//!
//! **What it finds, and the conflict.** One number is identified: `K_u,hw` from the
//! magnitude at 1 Hz ([`identify_gain_on`]), at the period [`HARDWARE_PERIOD`]. The lag
//! at 1/4 Hz cannot be fitted as well: on the integrator plant of Eq 3.3-3.5 a
//! Tyreus-Luyben PI that gives -11 dB at 1 Hz lags at most ~43 deg at 1/4 Hz, at any
//! `P_u` from 0.26 to 1 s (`examples/hardware_gains` prints the scan); 67 deg needs a
//! softer loop that is 5-8 dB lower at 1 Hz, and a least-squares fit of both runs to the
//! bounds of `P_u`. So the 1 Hz row is fitted and the lag is a prediction that falls
//! short. The -3 dB bandwidth, the 1/8 Hz overshoot, the RMS errors, Table 3.2 and the
//! chapter 2 lifts are predictions too.

use serde::{Deserialize, Serialize};

use crate::control::tuning::{UltimateGain, tyreus_luyben_pi};
use crate::control::{ControllerParams, GainTable};
use crate::error::{self, Result};
use crate::reference::SineReference;
use crate::system::SystemParams;

use super::frequency_response::{TrackingPoint, tracking_point};

/// The figure points the hardware test is identified from (Fig 3.8 a, 3.11).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HardwareTargets {
    /// PI amplitude ratio at [`HardwareTargets::magnitude_frequency`], dB (-11 dB).
    pub magnitude_db: f64,
    /// Its frequency, Hz (1 Hz).
    pub magnitude_frequency: f64,
    /// PI phase lag at [`HardwareTargets::lag_frequency`], deg (about 67 deg).
    pub lag_deg: f64,
    /// Its frequency, Hz (1/4 Hz).
    pub lag_frequency: f64,
}

impl HardwareTargets {
    /// The thesis's: -11 dB at 1 Hz (Fig 3.11), 67 deg at 1/4 Hz (Fig 3.8 a, sec 3.5.1).
    pub fn thesis() -> Self {
        Self {
            magnitude_db: -11.0,
            magnitude_frequency: 1.0,
            lag_deg: 67.0,
            lag_frequency: 0.25,
        }
    }
}

/// The hardware test's period, s: the simulated test's ultimate period of the chapter 3
/// PI. The simulated test is bistable (0.26 s or 0.35 s under 0.3 % changes of the
/// plant); the longer is taken, since a lag the model lacks can only lengthen the period.
/// Longer periods (to 2 s) would not help the lag at 1/4 Hz either (module docs).
pub const HARDWARE_PERIOD: f64 = 0.3472;

/// The PI loop of `base` with the Tyreus-Luyben gains of the ultimate point `u`,
/// tracking the chapter 3 sine (10 deg peak to peak about 0 deg) at `frequency` Hz.
pub fn pi_point_on(base: &SystemParams, u: UltimateGain, frequency: f64) -> Result<TrackingPoint> {
    error::positive("hardware.ultimate_gain", u.gain)?;
    error::positive("hardware.ultimate_period", u.period)?;
    let mut p = base.clone();
    p.controller = ControllerParams::Pi {
        gains: GainTable::uniform(tyreus_luyben_pi(u)),
    };
    let sine = SineReference::chapter3_tracking(0.0, frequency);
    tracking_point(&p, sine, 4.0 + 2.0 / frequency.min(1.0), 2)
}

/// What the PI with the Tyreus-Luyben gains of `u` does at the two target points: the
/// magnitude (dB) at the magnitude frequency and the lag (deg) at the lag frequency.
pub fn pi_targets_on(
    base: &SystemParams,
    u: UltimateGain,
    t: &HardwareTargets,
) -> Result<(f64, f64)> {
    let m = pi_point_on(base, u, t.magnitude_frequency)?.amplitude_ratio_db;
    let l = pi_point_on(base, u, t.lag_frequency)?.phase_lag;
    Ok((m, l))
}

/// Identifies `K_u,hw` at the period `period`: the ultimate gain whose Tyreus-Luyben PI
/// on `base` (a chapter 3 set-up) has the target magnitude at the target frequency, by
/// bisection in `ln K_u` on `[2, 50]` V/rad to `rel_tol` (the magnitude grows with the
/// gain there). Errors name the target when it is not bracketed.
pub fn identify_gain_on(
    base: &SystemParams,
    targets: &HardwareTargets,
    period: f64,
    rel_tol: f64,
) -> Result<UltimateGain> {
    error::positive("hardware.ultimate_period", period)?;
    error::positive("hardware.rel_tol", rel_tol)?;
    let db = |gain: f64| -> Result<f64> {
        Ok(pi_point_on(
            base,
            UltimateGain { gain, period },
            targets.magnitude_frequency,
        )?
        .amplitude_ratio_db)
    };
    let (mut lo, mut hi) = (2.0f64, 50.0f64);
    let (d_lo, d_hi) = (db(lo)?, db(hi)?);
    if d_lo > targets.magnitude_db || d_hi < targets.magnitude_db {
        return Err(error::out_of_range(
            "hardware.magnitude_db",
            targets.magnitude_db,
            &format!(
                "not bracketed: the PI reaches {d_lo:.2} dB at K_u = {lo} V/rad and {d_hi:.2} dB at {hi} V/rad"
            ),
        ));
    }
    while hi / lo > 1.0 + rel_tol {
        let mid = (lo * hi).sqrt();
        if db(mid)? < targets.magnitude_db {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(UltimateGain {
        gain: (lo * hi).sqrt(),
        period,
    })
}
