//! Four-way electrohydraulic servovalve (EHSV) with its B port blocked (sec 3.2,
//! Eq 3.4-3.6), driving one motor unit.
//!
//! Flow into the unit through the A port, spool position `x_v` in volts equivalent
//! (Eq 3.4, with the thesis's sign so that `x_v < 0` empties the unit):
//! - `x_v > 0`: `Q = c_v x_v sqrt(P_S - P_m)` (supply -> unit),
//! - `x_v < 0`: `Q = c_v x_v sqrt(P_m - P_T)` (unit -> tank),
//!
//! plus an optional laminar null leakage `k_L (P_S - P_m) - k_L (P_m - P_T)` across the
//! two metering lands of a critically lapped spool.
//!
//! **Port relief.** A relief valve on the A line (in the valve's manifold) protects the
//! unit: above its cracking pressure `P_cr` it opens to tank with the override
//! characteristic `Q_r = k_r max(0, P_m - P_cr)` (a direct-acting relief: flow grows in
//! proportion to the pressure above cracking). It bounds the pressure a load can drive
//! into a unit whose valve is closed: without it the falling arm caught on a closed
//! valve compressed the oil of a unit to 31 bar on the 8.27 bar rail. The relief flow is part of [`ValveFlows::to_tank`] (the energy ledger books it
//! as a throttling loss, from `P_m` to `P_T`) and is also kept as
//! [`ValveFlows::relief`]. `P_cr = 0` means no relief valve: the default of the
//! `silicone_bundle` preset, as the thesis names none (150 psi is the estimate the preset
//! notes for modelling one).
//!
//! **Regularisation.** `sqrt(dP)` has an infinite slope at `dP = 0`, which an implicit
//! pressure solve cannot use and which is unphysical: at small pressure drops the
//! orifice flow turns laminar. Each orifice uses
//! `g(dP) = dP / sqrt(|dP| + dP_t)`, with a transition pressure `dP_t`: odd, strictly
//! increasing, C1 (`g'(0) = 1/sqrt(dP_t)` from both sides, `g'` continuous), linear
//! (laminar) for `|dP| << dP_t` and `sign(dP) sqrt(|dP|)` (turbulent) within a relative
//! `dP_t / (2 |dP|)` for `|dP| >> dP_t`. The default `dP_t` = 50 Pa (0.5 mbar) changes
//! the flow by less than 0.03 % above 1 bar. Reverse pressure drops give reverse flow
//! (a unit above supply pressure pushes oil back into the rail).
//!
//! **Spool.** Torque motor and flapper are fast (sec 3.3.2); the main spool follows the
//! saturated command `u` (+-10 V) as a first-order lag with the 10 Hz bandwidth
//! measured at the thesis's 17.24 bar pilot pressure: `tau dx/dt = u - x`,
//! `tau = 1/(2 pi f_b)`, integrated exactly over a step with a held command:
//! `x(t+dt) = u + (x(t) - u) e^(-dt/tau)` (stable and exact for any `dt`).
//! Inactive motor units are vented with `u = -5 V` ([`VENT_COMMAND`], Table 2.1).

use serde::{Deserialize, Serialize};

use crate::error::{self, Result};
use crate::units;

/// Command that vents an inactive motor unit to tank, V (Table 2.1).
pub const VENT_COMMAND: f64 = -5.0;

/// Servovalve parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ValveParams {
    /// Orifice coefficient `c_v`, m^3/s / V / sqrt(Pa) (sec 3.4.2: 1.34 Lpm/V/sqrt(bar)).
    pub cv: f64,
    /// Spool bandwidth (first-order corner frequency), Hz (sec 3.3.2: 10 Hz at 17.24 bar pilot).
    pub bandwidth: f64,
    /// Command saturation, V (the valve driver's +-10 V).
    pub command_limit: f64,
    /// Laminar-turbulent transition pressure drop `dP_t` of the orifice law, Pa.
    pub transition_pressure: f64,
    /// Laminar leakage coefficient `k_L` of each metering land, m^3/s/Pa (0: none).
    pub leakage: f64,
    /// Cracking pressure `P_cr` of the A line's relief valve, Pa gauge (0: no relief).
    #[serde(default)]
    pub relief_pressure: f64,
    /// Override gain `k_r` of the relief valve, m^3/s/Pa (flow per pressure above
    /// cracking).
    #[serde(default)]
    pub relief_gain: f64,
}

/// Flows through one valve, m^3/s (reference volume, see [`crate::physics::fluid`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ValveFlows {
    /// From the supply rail through the P->A land (negative: back into the rail).
    pub from_supply: f64,
    /// To the tank through the A->T land and the relief valve (negative: sucked from
    /// tank).
    pub to_tank: f64,
    /// The part of [`Self::to_tank`] over the relief valve (>= 0).
    #[serde(default)]
    pub relief: f64,
}

impl ValveFlows {
    /// Net flow into the motor unit, `from_supply - to_tank`.
    pub fn net(&self) -> f64 {
        self.from_supply - self.to_tank
    }
}

impl ValveParams {
    /// The thesis's Moog G761 at the rig's pressures: `c_v` = 1.34 Lpm/V/sqrt(bar)
    /// (sec 3.4.2), 10 Hz spool bandwidth (sec 3.3.2), +-10 V, `dP_t` = 50 Pa, no leakage.
    pub fn moog_g761() -> Self {
        Self {
            cv: units::cv_from_lpm_per_v_sqrt_bar(1.34),
            bandwidth: 10.0,
            command_limit: 10.0,
            transition_pressure: 50.0,
            leakage: 0.0,
            relief_pressure: 0.0,
            relief_gain: 0.0,
        }
    }

    /// Checks every field; errors name the parameter (`prefix.field`).
    pub fn validate(&self, prefix: &str) -> Result<()> {
        error::positive(&format!("{prefix}.cv"), self.cv)?;
        error::positive(&format!("{prefix}.bandwidth"), self.bandwidth)?;
        error::positive(&format!("{prefix}.command_limit"), self.command_limit)?;
        error::positive(
            &format!("{prefix}.transition_pressure"),
            self.transition_pressure,
        )?;
        error::non_negative(&format!("{prefix}.leakage"), self.leakage)?;
        error::non_negative(&format!("{prefix}.relief_pressure"), self.relief_pressure)?;
        if self.relief_pressure > 0.0 {
            error::positive(&format!("{prefix}.relief_gain"), self.relief_gain)?;
        } else {
            error::non_negative(&format!("{prefix}.relief_gain"), self.relief_gain)?;
        }
        Ok(())
    }

    /// Spool time constant `tau = 1/(2 pi f_b)`, s.
    pub fn time_constant(&self) -> f64 {
        1.0 / (2.0 * std::f64::consts::PI * self.bandwidth)
    }

    /// Command clipped to `+-command_limit`, V.
    pub fn saturate(&self, u: f64) -> f64 {
        u.clamp(-self.command_limit, self.command_limit)
    }

    /// Spool position after `dt` (s) with the command `u` (V) held: exact solution of the
    /// first-order lag toward the saturated command.
    pub fn spool_step(&self, x: f64, u: f64, dt: f64) -> f64 {
        self.spool_step_with_decay(x, u, self.spool_decay(dt))
    }

    /// The lag's decay over `dt` (s), `e^(-dt/tau)`: what [`spool_step`](Self::spool_step)
    /// multiplies the distance to the target by (a caller stepping many valves at one
    /// `dt` computes it once).
    pub fn spool_decay(&self, dt: f64) -> f64 {
        (-dt / self.time_constant()).exp()
    }

    /// [`spool_step`](Self::spool_step) given `decay = spool_decay(dt)`.
    pub fn spool_step_with_decay(&self, x: f64, u: f64, decay: f64) -> f64 {
        let target = self.saturate(u);
        target + (x - target) * decay
    }

    /// Regularised orifice function `g(dP) = dP / sqrt(|dP| + dP_t)`, sqrt(Pa).
    pub fn orifice(&self, dp: f64) -> f64 {
        dp / (dp.abs() + self.transition_pressure).sqrt()
    }

    /// `dg/d(dP)`, 1/sqrt(Pa) (> 0, continuous).
    pub fn orifice_slope(&self, dp: f64) -> f64 {
        let s = dp.abs() + self.transition_pressure;
        (0.5 * dp.abs() + self.transition_pressure) / (s * s.sqrt())
    }

    /// Flow over the A line's relief valve at unit pressure `p` (Pa), m^3/s.
    pub fn relief_flow(&self, p: f64) -> f64 {
        if self.relief_pressure > 0.0 && p > self.relief_pressure {
            self.relief_gain * (p - self.relief_pressure)
        } else {
            0.0
        }
    }

    /// Flows at spool position `x` (V), unit pressure `p`, supply `p_s`, tank `p_t` (Pa).
    pub fn flows(&self, x: f64, p: f64, p_s: f64, p_t: f64) -> ValveFlows {
        let ds = p_s - p;
        let dt = p - p_t;
        let relief = self.relief_flow(p);
        ValveFlows {
            from_supply: self.cv * x.max(0.0) * self.orifice(ds) + self.leakage * ds,
            to_tank: self.cv * (-x).max(0.0) * self.orifice(dt) + self.leakage * dt + relief,
            relief,
        }
    }

    /// Net flow into the unit (Eq 3.4, regularised, with leakage), m^3/s.
    pub fn flow(&self, x: f64, p: f64, p_s: f64, p_t: f64) -> f64 {
        self.flows(x, p, p_s, p_t).net()
    }

    /// Flow and its derivative with respect to the unit pressure `p` (m^3/s/Pa, <= 0).
    ///
    /// The same arithmetic as [`flows`](Self::flows) and [`orifice_slope`](Self::orifice_slope)
    /// (the value differs at most in the sign of an exact zero), evaluating only the open
    /// metering land's orifice and sharing its square root between flow and slope: the
    /// pressure solves call this at every iteration.
    pub fn flow_and_slope(&self, x: f64, p: f64, p_s: f64, p_t: f64) -> (f64, f64) {
        let ds = p_s - p;
        let dt = p - p_t;
        let mut from_supply = self.leakage * ds;
        let mut to_tank = self.leakage * dt;
        let mut dq = -2.0 * self.leakage;
        if self.relief_pressure > 0.0 && p > self.relief_pressure {
            dq -= self.relief_gain;
        }
        if x > 0.0 {
            let s = ds.abs() + self.transition_pressure;
            let root = s.sqrt();
            from_supply = self.cv * x * (ds / root) + self.leakage * ds;
            dq -= self.cv * x * ((0.5 * ds.abs() + self.transition_pressure) / (s * root));
        } else if x < 0.0 {
            let s = dt.abs() + self.transition_pressure;
            let root = s.sqrt();
            to_tank = self.cv * (-x) * (dt / root) + self.leakage * dt;
            dq += self.cv * x * ((0.5 * dt.abs() + self.transition_pressure) / (s * root));
        }
        (from_supply - to_tank, dq)
    }

    /// Null flow gain `K_q0 = c_v sqrt(P_S / 2)` (Eq 3.5), m^3/s/V, for tank pressure 0
    /// and the actuator at half supply pressure.
    pub fn flow_gain(&self, p_s: f64) -> f64 {
        self.cv * (0.5 * p_s.max(0.0)).sqrt()
    }

    /// Linearised flow `Q_v,lin = K_q0 u` (Eq 3.6), m^3/s.
    pub fn linearised_flow(&self, u: f64, p_s: f64) -> f64 {
        self.flow_gain(p_s) * u
    }

    /// Flow gain `dQ/dx_v` at unit pressure `p` (not regularised), m^3/s/V: the fraction
    /// of the maximum flow gain left at a pressure (sec 2.5.4: 32 % at 90 % of `P_S`).
    pub fn flow_gain_at(&self, x: f64, p: f64, p_s: f64, p_t: f64) -> f64 {
        if x >= 0.0 {
            self.cv * (p_s - p).max(0.0).sqrt()
        } else {
            self.cv * (p - p_t).max(0.0).sqrt()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::{bar, lpm, to_lpm};

    #[test]
    fn flow_gain_follows_eq_3_5_with_the_identified_cv() {
        // sec 3.4.2: c_v = 1.34 Lpm/V/sqrt(bar); Eq 3.5 at 7.6 bar: 1.34 sqrt(3.8) Lpm/V
        let v = ValveParams::moog_g761();
        let kq = to_lpm(v.flow_gain(bar(7.6)));
        assert!((kq - 1.34 * 3.8_f64.sqrt()).abs() < 1e-9, "{kq}");
        assert!((to_lpm(v.linearised_flow(2.0, bar(7.6))) - 2.0 * kq).abs() < 1e-9);
        // sec 2.5.4: at 90 % of supply pressure 32 % of the maximum flow gain remains
        let ps = bar(8.27);
        let frac = v.flow_gain_at(1.0, 0.9 * ps, ps, 0.0) / v.flow_gain_at(1.0, 0.0, ps, 0.0);
        assert!((frac - 0.316).abs() < 0.001, "{frac}");
    }

    #[test]
    fn orifice_law_matches_eq_3_4_away_from_zero() {
        let v = ValveParams::moog_g761();
        let (ps, pm) = (bar(7.6), bar(3.0));
        let q = v.flow(5.0, pm, ps, 0.0);
        let exact = v.cv * 5.0 * (ps - pm).sqrt();
        assert!((q - exact).abs() < 1e-3 * exact);
        let q = v.flow(-5.0, pm, ps, 0.0);
        let exact = -v.cv * 5.0 * pm.sqrt();
        assert!((q - exact).abs() < 1e-3 * exact.abs());
        assert!((to_lpm(v.flow(10.0, 0.0, bar(1.0), 0.0)) - 13.4).abs() < 0.01);
        assert_eq!(v.flow(0.0, pm, ps, 0.0), 0.0);
        let _ = lpm(1.0);
    }

    #[test]
    fn spool_is_a_10_hz_first_order_lag_saturated_at_10_v() {
        let v = ValveParams::moog_g761();
        let tau = v.time_constant();
        assert!((tau - 1.0 / (20.0 * std::f64::consts::PI)).abs() < 1e-15);
        let x = v.spool_step(0.0, 4.0, tau);
        assert!((x - 4.0 * (1.0 - (-1.0_f64).exp())).abs() < 1e-12);
        // exact: two half steps equal one full step
        let a = v.spool_step(v.spool_step(0.0, 4.0, 0.003), 4.0, 0.003);
        assert!((a - v.spool_step(0.0, 4.0, 0.006)).abs() < 1e-14);
        assert!((v.spool_step(0.0, 25.0, 10.0) - 10.0).abs() < 1e-12);
        assert!((v.spool_step(0.0, -25.0, 10.0) + 10.0).abs() < 1e-12);
        assert_eq!(v.saturate(VENT_COMMAND), -5.0);
    }

    #[test]
    fn regularised_orifice_is_c1_and_monotone() {
        let v = ValveParams::moog_g761();
        let t = v.transition_pressure;
        assert!((v.orifice_slope(0.0) - 1.0 / t.sqrt()).abs() < 1e-15);
        for &dp in &[-1e5, -t, -1.0, 0.0, 1.0, t, 1e5] {
            let h = 1e-4 * (dp.abs() + 1.0);
            let fd = (v.orifice(dp + h) - v.orifice(dp - h)) / (2.0 * h);
            assert!((fd - v.orifice_slope(dp)).abs() < 1e-5 * fd, "{dp}");
            assert!(v.orifice_slope(dp) > 0.0);
        }
    }

    #[test]
    fn leakage_centres_a_null_valve_between_supply_and_tank() {
        let v = ValveParams {
            leakage: 1e-12,
            ..ValveParams::moog_g761()
        };
        let ps = bar(8.0);
        assert!(v.flow(0.0, 0.5 * ps, ps, 0.0).abs() < 1e-20);
        assert!(v.flow(0.0, 0.2 * ps, ps, 0.0) > 0.0);
        let (q, dq) = v.flow_and_slope(0.3, bar(2.0), ps, 0.0);
        let h = 1.0;
        let fd = (v.flow(0.3, bar(2.0) + h, ps, 0.0) - v.flow(0.3, bar(2.0) - h, ps, 0.0)) / 2.0;
        assert!((dq - fd).abs() < 1e-6 * fd.abs());
        assert!(q > 0.0);
    }

    #[test]
    fn invalid_valve_names_the_parameter() {
        let v = ValveParams {
            cv: -1.0,
            ..ValveParams::moog_g761()
        };
        assert!(
            v.validate("valve")
                .unwrap_err()
                .to_string()
                .contains("valve.cv")
        );
        let v = ValveParams {
            bandwidth: f64::INFINITY,
            ..ValveParams::moog_g761()
        };
        assert!(
            v.validate("valve")
                .unwrap_err()
                .to_string()
                .contains("valve.bandwidth")
        );
    }
}
