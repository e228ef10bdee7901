//! Cascaded PI-P control with model-based feedforward (sec 3.3.3, Fig 3.5).
//!
//! The outer PI loop on the arm angle outputs a pressure reference `P_ref` (Pa); the
//! inner proportional loop drives the valve with `K_P (P_ref - P)` on the measured
//! (effective level) pressure; the feedforward voltage of Eq 3.7 is added:
//! `u_v = K_P (P_ref - P) + u_ff`. P rather than PI inside avoids competing integrators;
//! the outer integral removes the steady-state angle error (sec 3.3.3).
//!
//! Inner gain (sec 3.3.3: "the inverse of the valve's pressure sensitivity"). The
//! pressure sensitivity of a servovalve is the slope of the blocked-port load pressure
//! with the input, `K_p = dP/du |_(Q = 0) = K_q / K_c` (flow gain over flow-pressure
//! coefficient, Merritt). For a valve whose metering edges leak like an equivalent
//! underlap `u_0` (V), with `Q = c_v (u_0 + u) sqrt(P_S - P) - c_v (u_0 - u) sqrt(P)`
//! near null, the blocked null pressure is `P_S / 2`, `K_q = 2 c_v sqrt(P_S/2)`,
//! `K_c = c_v u_0 / sqrt(P_S/2)`, hence `K_p = P_S / u_0` and `K_P = u_0 / P_S`.
//! [`pressure_sensitivity`] computes `K_p` numerically from any valve flow function;
//! an ideal critically centred valve has no leakage and infinite `K_p`, in which case the
//! datasheet's pressure gain ([`datasheet_pressure_sensitivity`]) is the measured value
//! to use.

use serde::{Deserialize, Serialize};

use crate::error::{self, ModelError, Result};

use super::feedforward::FeedforwardParams;
use super::gain_table::GainTable;
use super::pi::PiGains;

/// Parameters of the cascaded PI-P + feedforward controller.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CascadeParams {
    /// Outer angle loop, per level: `kp` in Pa/rad, `ki` in Pa/(rad s).
    pub outer: GainTable<PiGains>,
    /// Inner pressure loop, per level: proportional gain in V/Pa.
    pub inner: GainTable<f64>,
    /// Feedforward model (Eq 3.7).
    pub feedforward: FeedforwardParams,
    /// Largest pressure reference the outer loop may ask for, Pa (the supply pressure:
    /// more cannot be reached); the smallest is 0.
    pub max_pressure_reference: f64,
}

impl CascadeParams {
    /// Checks every gain and limit.
    pub fn validate(&self) -> Result<()> {
        self.outer.validate_len("controller.outer")?;
        self.inner.validate_len("controller.inner")?;
        for (i, g) in self.outer.levels.iter().enumerate() {
            g.validate(&format!("controller.outer[{i}]"))?;
        }
        for (i, &k) in self.inner.levels.iter().enumerate() {
            error::non_negative(&format!("controller.inner[{i}]"), k)?;
        }
        self.feedforward.validate()?;
        error::positive(
            "controller.max_pressure_reference",
            self.max_pressure_reference,
        )?;
        Ok(())
    }
}

/// Pressure sensitivity of a valve with the equivalent underlap `u0` (V) at supply
/// pressure `p_s` (Pa): `K_p = P_S / u_0`, Pa/V (see the module text).
pub fn underlap_pressure_sensitivity(p_s: f64, u0: f64) -> f64 {
    p_s / u0
}

/// Pressure sensitivity from a datasheet pressure gain: `fraction` of the supply
/// pressure per `percent` % of the rated input `rated` (V); Pa/V. The Moog G761 series
/// (sec 3.2) specifies at least 30 % of `P_S` per 1 % of rated current.
pub fn datasheet_pressure_sensitivity(p_s: f64, fraction: f64, percent: f64, rated: f64) -> f64 {
    fraction * p_s / (percent / 100.0 * rated)
}

/// Inner proportional gain, the inverse of the pressure sensitivity, V/Pa (sec 3.3.3).
pub fn inner_gain(pressure_sensitivity: f64) -> f64 {
    1.0 / pressure_sensitivity
}

/// Pressure sensitivity `dP/du` at the blocked null point of a valve whose steady flow
/// into the load is `flow(u, p)` (m^3/s at spool input `u` V and load pressure `p` Pa),
/// Pa/V. Finds the null pressure `P0` with `flow(0, P0) = 0` in `[0, p_s]`, then
/// `K_p = -(dQ/du) / (dQ/dP)` by central differences. Errors when the valve has no
/// flow-pressure coefficient at null (ideal critically centred valve: infinite `K_p`).
pub fn pressure_sensitivity<F: Fn(f64, f64) -> f64>(flow: F, p_s: f64) -> Result<f64> {
    error::positive("supply_pressure", p_s)?;
    let (mut lo, mut hi) = (0.0, p_s);
    let (f_lo, f_hi) = (flow(0.0, lo), flow(0.0, hi));
    if !(f_lo > 0.0 && f_hi < 0.0) {
        return Err(ModelError::Identification {
            name: "pressure_sensitivity".to_string(),
            reason: format!(
                "no leakage at null (flow(0, 0) = {f_lo:e}, flow(0, P_S) = {f_hi:e}): \
                 an ideal critically centred valve has infinite pressure sensitivity"
            ),
        });
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if flow(0.0, mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-9 * p_s {
            break;
        }
    }
    let p0 = 0.5 * (lo + hi);
    let (du, dp) = (1e-4, 1e-5 * p_s);
    let q_u = (flow(du, p0) - flow(-du, p0)) / (2.0 * du);
    let q_p = (flow(0.0, p0 + dp) - flow(0.0, p0 - dp)) / (2.0 * dp);
    if q_p.is_nan() || q_p >= 0.0 {
        return Err(ModelError::Identification {
            name: "pressure_sensitivity".to_string(),
            reason: format!("flow-pressure coefficient at null is {q_p:e}, not negative"),
        });
    }
    Ok(-q_u / q_p)
}
