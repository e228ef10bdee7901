//! Hydraulic supply: the pressure rail that feeds every servovalve (sec 2.5.1, 2.6.2,
//! future direction 5).
//!
//! Four models:
//! - [`SupplyModel::Ideal`]: constant pressure `P_S` whatever the flow (the thesis's
//!   efficiency model, Eq 2.18);
//! - [`SupplyModel::Droop`]: the rig's pump, whose pressure "would drop by about 10 % at
//!   peak flow conditions" (sec 2.6.2): `P_S = P_nom (1 - k min(1, (Q_S / Q_rated)^2))`
//!   for `Q_S > 0`, `P_nom` otherwise, with `k = 0.1` and `Q_rated` the peak flow of the
//!   lift ([`SupplyParams::rig_pump`]). The sag is bounded: 10 % is the largest drop the
//!   thesis measured, and a rail fed by a pump with an accumulator (or a
//!   pressure-compensated pump working below its displacement flow) sags by a bounded
//!   amount, it does not fall without limit as flow rises. Above `Q_rated` the rail holds
//!   `(1 - k) P_nom`. (An unbounded quadratic let a filling, buckled motor unit pull the
//!   rail down to 40-60 % of nominal at 2-3x rated flow, which collapsed the recruitment
//!   thresholds, relative to the measured supply pressure, and made the state machine
//!   chatter; regression test `supply_droop_is_bounded_at_high_flow`.) A pump that
//!   cannot deliver more than its displacement flow is [`SupplyModel::FixedPumpRelief`];
//! - [`SupplyModel::FixedPumpRelief`]: a fixed-displacement pump delivering `Q_p` into
//!   the rail, a relief valve cracking at `P_crack` (= `pressure`) with override
//!   resistance `r`: relief flow `max(0, P_S - P_crack) / r`. Flow the valves do not
//!   take bleeds over the relief to tank (a loss); when the valves ask for more than
//!   `Q_p` the rail pressure falls until they take exactly `Q_p`;
//! - [`SupplyModel::LoadSensing`]: a load-sensing pump (future direction 5): the rail
//!   follows the highest motor-unit pressure plus a margin, between `P_T` + margin (standby)
//!   and `pressure` (maximum), and the pump delivers exactly what the valves take.
//!
//! Every model has a check valve at the pump outlet: the pump delivers, it never takes
//! oil back. When the valves' net flow is negative (a unit back-driven above `P_S` by a
//! falling load pushes oil into the rail), the rail keeps its pressure (the relief valve
//! that guards it opens) and the returned flow goes over the relief to tank: it appears
//! as [`SupplyPoint::relief_flow`], and its energy is not counted as given back in the
//! energy ledger ([`crate::physics::energy`], `returned_to_rail_energy`).
//!
//! With a pressure-flow characteristic (droop, fixed pump) the rail pressure and the
//! valve flows depend on each other: [`crate::physics::bundle::Bundle`] solves
//! `Q_valves(P_S) = Q_available(P_S)` for `P_S` at every internal step, with the
//! backward Euler pressure solve of every unit nested inside (both sides are monotone,
//! so the root is unique). The load-sensing pump's compensator reads the unit pressures
//! at the start of each internal step (its regulator lag).

use serde::{Deserialize, Serialize};

use crate::error::{self, Result};

/// How the rail pressure depends on the flow the valves take.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum SupplyModel {
    /// `P_S = pressure` for any flow.
    Ideal,
    /// `P_S = pressure (1 - droop min(1, (Q_S / rated_flow)^2))` for `Q_S > 0`: quadratic
    /// sag up to `rated_flow`, bounded at `droop` above it.
    Droop {
        /// Relative pressure drop `k` at and above `rated_flow`, dimensionless (sec 2.6.2:
        /// 0.1, the largest drop measured).
        droop: f64,
        /// Flow at which the drop is `k`, m^3/s.
        rated_flow: f64,
    },
    /// Fixed-displacement pump and relief valve cracking at `pressure`.
    FixedPumpRelief {
        /// Pump delivery `Q_p`, m^3/s.
        pump_flow: f64,
        /// Relief override resistance `r`, Pa per m^3/s.
        relief_resistance: f64,
    },
    /// Load-sensing pump: `P_S = clamp(max_u P_u + margin, margin, pressure)`.
    LoadSensing {
        /// Pressure margin above the highest unit pressure, Pa.
        margin: f64,
    },
}

/// Supply rail and tank.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SupplyParams {
    /// Nominal supply pressure `P_S`, Pa gauge (ideal / droop: nominal; fixed pump:
    /// relief cracking pressure; load sensing: maximum).
    pub pressure: f64,
    /// Tank (return) pressure `P_T`, Pa gauge.
    pub tank_pressure: f64,
    /// Pressure-flow behaviour.
    pub model: SupplyModel,
}

/// Operating point of the supply over one internal step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SupplyPoint {
    /// Rail pressure `P_S`, Pa.
    pub pressure: f64,
    /// Flow the valves take from the rail `Q_S`, m^3/s.
    pub valve_flow: f64,
    /// Flow the pump delivers, m^3/s.
    pub pump_flow: f64,
    /// Flow over the relief valve to tank, m^3/s.
    pub relief_flow: f64,
}

impl SupplyParams {
    /// Ideal source at `pressure` (Pa), tank at 0.
    pub fn ideal(pressure: f64) -> Self {
        Self {
            pressure,
            tank_pressure: 0.0,
            model: SupplyModel::Ideal,
        }
    }

    /// The chapter 2 rig pump: 827 kPa (sec 2.6.1) with a 10 % droop at `peak_flow`
    /// (sec 2.6.2).
    pub fn rig_pump(peak_flow: f64) -> Self {
        Self {
            pressure: crate::units::psi(120.0),
            tank_pressure: 0.0,
            model: SupplyModel::Droop {
                droop: 0.1,
                rated_flow: peak_flow,
            },
        }
    }

    /// Checks every field; errors name the parameter (`prefix.field`). `P_S <= P_T` is
    /// an error naming `prefix.pressure`.
    pub fn validate(&self, prefix: &str) -> Result<()> {
        let ps = error::finite(&format!("{prefix}.pressure"), self.pressure)?;
        let pt = error::finite(&format!("{prefix}.tank_pressure"), self.tank_pressure)?;
        if ps <= pt {
            return Err(error::out_of_range(
                &format!("{prefix}.pressure"),
                ps,
                &format!(
                    "supply pressure must exceed the tank pressure {prefix}.tank_pressure = {pt} Pa"
                ),
            ));
        }
        match &self.model {
            SupplyModel::Ideal => {}
            SupplyModel::Droop { droop, rated_flow } => {
                error::in_open_range(
                    &format!("{prefix}.model.droop"),
                    *droop,
                    0.0,
                    1.0,
                    "must lie in (0, 1)",
                )?;
                error::positive(&format!("{prefix}.model.rated_flow"), *rated_flow)?;
            }
            SupplyModel::FixedPumpRelief {
                pump_flow,
                relief_resistance,
            } => {
                error::non_negative(&format!("{prefix}.model.pump_flow"), *pump_flow)?;
                error::positive(
                    &format!("{prefix}.model.relief_resistance"),
                    *relief_resistance,
                )?;
            }
            SupplyModel::LoadSensing { margin } => {
                error::positive(&format!("{prefix}.model.margin"), *margin)?;
                if pt + margin > ps {
                    return Err(error::out_of_range(
                        &format!("{prefix}.model.margin"),
                        *margin,
                        "tank pressure + margin must not exceed the maximum supply pressure",
                    ));
                }
            }
        }
        Ok(())
    }

    /// The rail pressure if it does not depend on the valve flow (ideal: `pressure`;
    /// load sensing: from the highest unit pressure), else `None`.
    pub fn fixed_pressure(&self, max_unit_pressure: f64) -> Option<f64> {
        match &self.model {
            SupplyModel::Ideal => Some(self.pressure),
            SupplyModel::LoadSensing { margin } => {
                Some((max_unit_pressure + margin).clamp(self.tank_pressure + margin, self.pressure))
            }
            _ => None,
        }
    }

    /// Flow the supply makes available to the valves at rail pressure `p_s`, m^3/s
    /// (non-increasing in `p_s`); `None` for the fixed-pressure models.
    /// Droop: `Q_rated sqrt((1 - p_s/P_nom)/k)` between `(1 - k) P_nom` and `P_nom`,
    /// `+inf` below `(1 - k) P_nom` (the sag is bounded: the rail never falls that low),
    /// `-inf` above `P_nom` (the pump's compensator holds `P_nom` when the valves return
    /// flow).
    pub fn available_flow(&self, p_s: f64) -> Option<f64> {
        match &self.model {
            SupplyModel::Droop { droop, rated_flow } => Some(if p_s > self.pressure {
                f64::NEG_INFINITY
            } else if p_s < self.pressure * (1.0 - droop) {
                f64::INFINITY
            } else {
                rated_flow * ((1.0 - p_s / self.pressure) / droop).sqrt()
            }),
            SupplyModel::FixedPumpRelief {
                pump_flow,
                relief_resistance,
            } => Some(pump_flow - (p_s - self.pressure).max(0.0) / relief_resistance),
            _ => None,
        }
    }

    /// Residual `G(P_S)` of the rail equation of a characteristic model and its total
    /// derivative, given the valves' flow `q_d` at `p_s` and `dq_d/dP_S` (>= 0). `G` is
    /// increasing in `P_S`, so the root is unique.
    /// Droop: `G = P_S - P_droop(Q_S)` (smooth in the flow); fixed pump:
    /// `G = Q_S - Q_available(P_S)` (the pressure falls steeply once the valves ask for
    /// more than the pump gives). Fixed-pressure models return `(0, 1)`.
    pub fn characteristic_residual(&self, p_s: f64, q_d: f64, dq_d: f64) -> (f64, f64) {
        match &self.model {
            SupplyModel::Droop { droop, rated_flow } => {
                let (p, dp) = if q_d >= *rated_flow {
                    (self.pressure * (1.0 - droop), 0.0)
                } else if q_d > 0.0 {
                    let r = q_d / rated_flow;
                    (
                        self.pressure * (1.0 - droop * r * r),
                        -2.0 * self.pressure * droop * r / rated_flow,
                    )
                } else {
                    (self.pressure, 0.0)
                };
                (p_s - p, 1.0 - dp * dq_d)
            }
            SupplyModel::FixedPumpRelief {
                pump_flow,
                relief_resistance,
            } => {
                let over = p_s - self.pressure;
                let avail = pump_flow - over.max(0.0) / relief_resistance;
                let davail = if over > 0.0 {
                    -1.0 / relief_resistance
                } else {
                    0.0
                };
                (q_d - avail, dq_d - davail)
            }
            _ => (0.0, 1.0),
        }
    }

    /// Droop characteristic `P_S(Q_S)`, Pa (for reporting and tests).
    pub fn droop_pressure(&self, q_s: f64) -> f64 {
        match &self.model {
            SupplyModel::Droop { droop, rated_flow } if q_s > 0.0 => {
                self.pressure * (1.0 - droop * (q_s / rated_flow).powi(2).min(1.0))
            }
            _ => self.pressure,
        }
    }

    /// Upper end of the bracket for the rail pressure of a characteristic model, Pa.
    pub fn pressure_ceiling(&self) -> f64 {
        match &self.model {
            SupplyModel::FixedPumpRelief {
                pump_flow,
                relief_resistance,
            } => self.pressure + pump_flow * relief_resistance,
            _ => self.pressure,
        }
    }

    /// The operating point once the rail pressure `p_s` and the valve flow `q_s` are known.
    pub fn operating_point(&self, p_s: f64, q_s: f64) -> SupplyPoint {
        match &self.model {
            SupplyModel::FixedPumpRelief {
                pump_flow,
                relief_resistance,
            } => SupplyPoint {
                pressure: p_s,
                valve_flow: q_s,
                pump_flow: *pump_flow,
                relief_flow: (p_s - self.pressure).max(0.0) / relief_resistance,
            },
            // check valve at the pump outlet: flow the valves push back leaves over
            // the relief valve
            _ => SupplyPoint {
                pressure: p_s,
                valve_flow: q_s,
                pump_flow: q_s.max(0.0),
                relief_flow: (-q_s).max(0.0),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::{bar, lpm};

    #[test]
    fn supply_at_or_below_tank_names_the_pressure() {
        let mut s = SupplyParams::ideal(bar(8.0));
        s.tank_pressure = bar(8.0);
        let e = s.validate("supply").unwrap_err().to_string();
        assert!(e.contains("supply.pressure") && e.contains("tank"), "{e}");
        let s = SupplyParams::ideal(f64::NAN);
        assert!(
            s.validate("supply")
                .unwrap_err()
                .to_string()
                .contains("supply.pressure")
        );
        let s = SupplyParams {
            model: SupplyModel::Droop {
                droop: 1.5,
                rated_flow: 1.0,
            },
            ..SupplyParams::ideal(bar(8.0))
        };
        assert!(
            s.validate("supply")
                .unwrap_err()
                .to_string()
                .contains("supply.model.droop")
        );
    }

    #[test]
    fn droop_is_ten_percent_at_peak_flow_and_inverts() {
        let q = lpm(2.3);
        let s = SupplyParams::rig_pump(q);
        assert!((s.droop_pressure(q) / s.pressure - 0.9).abs() < 1e-12);
        assert_eq!(s.droop_pressure(-q), s.pressure);
        let p = s.droop_pressure(0.5 * q);
        assert!((s.available_flow(p).unwrap() - 0.5 * q).abs() < 1e-12 * q);
        assert_eq!(s.available_flow(s.pressure * 1.01), Some(f64::NEG_INFINITY));
    }

    /// Regression: the quadratic droop was unbounded, so at 2-3x rated flow (a buckled
    /// unit filling through a wide-open valve) the rail fell to 40-60 % of nominal.
    #[test]
    fn supply_droop_is_bounded_at_high_flow() {
        let q = lpm(2.34);
        let s = SupplyParams::rig_pump(q);
        for m in [1.0, 1.5, 2.0, 3.0, 10.0, 1e3] {
            let p = s.droop_pressure(m * q);
            assert!((p / s.pressure - 0.9).abs() < 1e-12, "{m} x rated: {p}");
        }
        // the rail equation stays monotone with a unique root above rated flow
        let (g, dg) = s.characteristic_residual(0.9 * s.pressure, 3.0 * q, 1e-9);
        assert!(g.abs() < 1e-9 * s.pressure && dg > 0.0);
        let (g, _) = s.characteristic_residual(0.8 * s.pressure, 3.0 * q, 1e-9);
        assert!(g < 0.0, "below the bounded sag the residual is negative");
        assert_eq!(s.available_flow(0.85 * s.pressure), Some(f64::INFINITY));
        assert!((s.available_flow(0.9 * s.pressure).unwrap() - q).abs() < 1e-12 * q);
    }

    #[test]
    fn relief_bleeds_what_the_valves_do_not_take() {
        let s = SupplyParams {
            pressure: bar(8.0),
            tank_pressure: 0.0,
            model: SupplyModel::FixedPumpRelief {
                pump_flow: lpm(5.0),
                relief_resistance: bar(0.5) / lpm(5.0),
            },
        };
        let p = bar(8.2);
        let q = s.available_flow(p).unwrap();
        let op = s.operating_point(p, q);
        assert!((op.pump_flow - op.valve_flow - op.relief_flow).abs() < 1e-15);
        assert!((op.relief_flow - lpm(2.0)).abs() < 1e-12);
        assert_eq!(s.available_flow(bar(5.0)), Some(lpm(5.0)));
    }

    #[test]
    fn load_sensing_follows_the_highest_unit() {
        let s = SupplyParams {
            pressure: bar(10.0),
            tank_pressure: 0.0,
            model: SupplyModel::LoadSensing { margin: bar(1.5) },
        };
        assert_eq!(s.fixed_pressure(bar(3.0)), Some(bar(4.5)));
        assert_eq!(s.fixed_pressure(bar(9.0)), Some(bar(10.0)));
        assert_eq!(s.fixed_pressure(-bar(1.0)), Some(bar(1.5)));
    }
}
