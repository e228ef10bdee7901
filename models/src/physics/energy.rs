//! Energy ledger of a bundle (Eq 1.1-1.3, 2.16, 2.19, 2.20): where the fluid energy
//! taken from the supply rail goes, accumulated over every internal step.
//!
//! Flows `Q` are reference volumes per second (see [`crate::physics::fluid`]); `h(P)` is the
//! fluid's flow energy (`h = P` for an incompressible liquid), `u(P)` its compression
//! energy. Per internal step of length `dt` ending at unit pressure `P` (the backward
//! Euler pressure), rail pressure `P_S`, tank pressure `P_T`, each term is computed from
//! its own formula:
//!
//! | term | formula, summed over units / fibers |
//! |---|---|
//! | `supply_energy` `E_S` (Eq 2.20) | `h(P_S) max(Q_S, 0) dt`, `Q_S` the valves' net flow from the rail |
//! | `returned_to_rail_energy` `E_R` | `h(P_S) max(-Q_S, 0) dt`: flow the valves push back into the rail (a unit back-driven above `P_S` by a falling load); the pump's check valve cannot take it, it leaves over the rail's relief valve |
//! | `tank_energy` | `h(P_T) Q_T dt`, `Q_T` the valves' flow to tank |
//! | `throttling_loss` | `[(h(P_S) - h(P)) Q_S + (h(P) - h(P_T)) Q_T] dt` (orifice pressure drop x flow) |
//! | `unit_relief_loss` | `(h(P) - h(P_T)) Q_r dt`, the part of `throttling_loss` over the unit lines' relief valves ([`crate::physics::valve`]; `unit_relief_volume` its volume) |
//! | `mechanical_work` (signed) | `F_i (c_i,old - c_i,new)`, tension at the step's end times the chord shortening |
//! | `positive_work` (Eq 2.19) | the positive part, step by step, of the bundle's `sum_i F_i (c_i,old - c_i,new)` |
//! | `transduction_loss` | `P (V_i,new - V_i,old) - F_i (c_i,old - c_i,new)`: fluid work on the bladder not delivered as tension (friction, `kappa_F < 1`, bladder strain, filling slack fibers; slack fibers give back their bladder energy when they empty, so this term can fall) |
//! | `stored_energy` | state function `m u(P) + V_dead C_h P^2 / 2` (fluid compression + hose wall) |
//! | `numerical_dissipation` | backward Euler's loss: the Bregman divergence `E_f(m_old, V_old) - E_f(m_new, V_new) + h(P) dm - P dV` of the fluid's (convex) stored energy, plus the hose's `V_dead C_h (P_new - P_old)^2 / 2`; `>= 0`, `O(dt)` |
//!
//! The balance `E_S - E_R - E_T = throttling + mechanical_work + transduction +
//! (stored - initial_stored) + numerical_dissipation` then holds to rounding
//! ([`EnergyLedger::closure_error`]); it fails if any flow, pressure or volume used in
//! one term differs from the one used in the state update. At the pump:
//! `pump_energy + E_R = E_S + relief_loss + relief_tank_energy` with `pump_energy` =
//! `h(P_S) Q_pump dt` and `relief_loss` = `(h(P_S) - h(P_T)) Q_relief dt`.
//!
//! Check valve. A pump cannot take oil back: the thesis's efficiency counts "the fluid
//! energy ... taken from the high pressure rail supplied by the pump" (sec 2.6.1), so
//! `E_S` integrates only the positive part of the rail's net flow, and energy pushed
//! back (`E_R`) is not credited. Crediting it let a load falling onto a pressurised unit
//! pump energy into the rail and raise the efficiency above 1 (regression test
//! `efficiency_cannot_exceed_one_when_the_arm_pumps_oil_back` in tests/physics_energy.rs).

use serde::{Deserialize, Serialize};

/// Accumulated energies of a bundle since it was built, J.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EnergyLedger {
    /// Fluid energy taken from the supply rail by the valves, `int h(P_S) Q_S dt` (Eq 2.20).
    pub supply_energy: f64,
    /// Fluid energy the valves pushed back into the rail, `int h(P_S) max(-Q_S, 0) dt`
    /// (not given back to the pump: check valve; it leaves over the relief valve).
    #[serde(default)]
    pub returned_to_rail_energy: f64,
    /// Flow energy returned to tank through the valves, `int h(P_T) Q_T dt`.
    pub tank_energy: f64,
    /// Throttling loss in the valve orifices.
    pub throttling_loss: f64,
    /// Signed mechanical work done by the fibers on their attachments.
    pub mechanical_work: f64,
    /// Positive mechanical work (Eq 2.19: only while the bundle does positive work).
    pub positive_work: f64,
    /// Muscle transduction loss (friction, bladder), `int (P dV - F dl)`.
    pub transduction_loss: f64,
    /// Energy stored now (fluid compression, hose walls).
    pub stored_energy: f64,
    /// Energy stored when the bundle was built.
    pub initial_stored_energy: f64,
    /// Numerical dissipation of the backward Euler pressure integration.
    pub numerical_dissipation: f64,
    /// Energy the pump delivered, `int h(P_S) Q_pump dt`.
    pub pump_energy: f64,
    /// Loss over the relief valve, `int (h(P_S) - h(P_T)) Q_relief dt`.
    pub relief_loss: f64,
    /// Flow energy returned to tank over the relief valve, `int h(P_T) Q_relief dt`.
    pub relief_tank_energy: f64,
    /// Reference volume taken from the supply rail by the valves, m^3.
    pub supplied_volume: f64,
    /// Reference volume returned to tank by the valves, m^3.
    pub returned_volume: f64,
    /// Reference volume the unit lines' relief valves let to tank, m^3 (part of
    /// `returned_volume`; 0 while no unit reached the cracking pressure).
    #[serde(default)]
    pub unit_relief_volume: f64,
    /// Loss over the unit lines' relief valves, `int (h(P) - h(P_T)) Q_r dt` (part of
    /// `throttling_loss`), J.
    #[serde(default)]
    pub unit_relief_loss: f64,
}

impl EnergyLedger {
    /// A ledger starting with `stored` J stored.
    pub fn new(stored: f64) -> Self {
        Self {
            stored_energy: stored,
            initial_stored_energy: stored,
            ..Self::default()
        }
    }

    /// Net fluid energy in: `E_S - E_R - E_T`, J.
    pub fn net_fluid_energy(&self) -> f64 {
        self.supply_energy - self.returned_to_rail_energy - self.tank_energy
    }

    /// Change of stored energy since the start, J.
    pub fn stored_change(&self) -> f64 {
        self.stored_energy - self.initial_stored_energy
    }

    /// Sum of all losses (throttling, transduction, numerical), J.
    pub fn losses(&self) -> f64 {
        self.throttling_loss + self.transduction_loss + self.numerical_dissipation
    }

    /// `E_in - (W + losses + stored change)`, J; zero up to rounding.
    pub fn closure_error(&self) -> f64 {
        self.net_fluid_energy() - (self.mechanical_work + self.losses() + self.stored_change())
    }

    /// Closure error relative to the largest term of the balance.
    pub fn relative_closure_error(&self) -> f64 {
        let scale = [
            self.supply_energy.abs(),
            self.returned_to_rail_energy.abs(),
            self.tank_energy.abs(),
            self.throttling_loss.abs(),
            self.mechanical_work.abs(),
            self.transduction_loss.abs(),
            self.stored_energy.abs(),
            self.initial_stored_energy.abs(),
        ]
        .into_iter()
        .fold(0.0, f64::max);
        if scale > 0.0 {
            self.closure_error().abs() / scale
        } else {
            0.0
        }
    }

    /// Pump-level closure `pump + E_R - (E_S + relief loss + relief tank energy)`, J.
    pub fn pump_closure_error(&self) -> f64 {
        self.pump_energy + self.returned_to_rail_energy
            - (self.supply_energy + self.relief_loss + self.relief_tank_energy)
    }

    /// Total efficiency (Eq 2.16 without the factor 100): positive mechanical work over
    /// the fluid energy taken from the rail; 0 before any energy was taken.
    pub fn total_efficiency(&self) -> f64 {
        if self.supply_energy > 0.0 {
            self.positive_work / self.supply_energy
        } else {
            0.0
        }
    }

    /// Efficiency at the pump: positive work over the pump's energy (includes relief loss).
    pub fn pump_efficiency(&self) -> f64 {
        if self.pump_energy > 0.0 {
            self.positive_work / self.pump_energy
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closure_and_efficiency_from_terms() {
        let l = EnergyLedger {
            supply_energy: 10.0,
            tank_energy: 1.0,
            throttling_loss: 4.0,
            mechanical_work: 2.0,
            positive_work: 3.0,
            transduction_loss: 1.5,
            stored_energy: 1.0,
            initial_stored_energy: 0.5,
            numerical_dissipation: 1.0,
            ..EnergyLedger::default()
        };
        assert!(l.closure_error().abs() < 1e-15);
        assert!((l.total_efficiency() - 0.3).abs() < 1e-15);
        // oil pushed back into the rail is booked apart (check valve): the balance
        // closes with it, the efficiency does not credit it
        let back = EnergyLedger {
            supply_energy: 12.0,
            returned_to_rail_energy: 2.0,
            ..l.clone()
        };
        assert!(back.closure_error().abs() < 1e-15);
        assert!((back.total_efficiency() - 0.25).abs() < 1e-15);
        let pump = EnergyLedger {
            pump_energy: 10.0,
            returned_to_rail_energy: 2.0,
            supply_energy: 10.0,
            relief_loss: 2.0,
            ..EnergyLedger::default()
        };
        assert!(pump.pump_closure_error().abs() < 1e-15);
        assert_eq!(EnergyLedger::new(0.0).total_efficiency(), 0.0);
    }
}
