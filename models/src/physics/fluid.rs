//! Working fluid: hydraulic oil, water or air, with entrained air (sec 2.2.2) and the
//! isothermal / polytropic gas law (Eq 1.4-1.7).
//!
//! The fluid is a mixture of a liquid with constant bulk modulus `beta_l` and a volume
//! fraction `x0` of undissolved (entrained) air, both measured at tank pressure
//! (`P = 0` gauge, `P_atm` absolute). Per unit of that reference volume the mixture at
//! gauge pressure `P` occupies
//!
//! `v(P) = (1 - x0) exp(-P / beta_l) + x0 (P_atm / (P + P_atm))^(1/n)`
//!
//! (liquid of constant bulk modulus; gas compressed polytropically, `n = 1` isothermal
//! Boyle as Eq 1.4, `n = 1.4` adiabatic). The effective bulk modulus is
//! `beta_eff = -v / (dv/dP)`, the Wylie / Merritt mixture law
//! `1/beta_eff = [(1-x0) e^(-P/beta_l) / beta_l + x_g(P) / (n (P + P_atm))] / v` with the
//! gas fraction `x_g(P) = x0 (P_atm/(P+P_atm))^(1/n)`. A pneumatic muscle (chapter 1)
//! is `x0 = 1`: the content is then the free-air volume and Eq 1.6 follows.
//!
//! Below the cavitation pressure ([`CAVITATION_PRESSURE`], absolute) a vapour / released
//! air cavity opens: `v` gains `(P_cav - P) / K_cav` ([`CAVITATION_STIFFNESS`]), so
//! pressures stay near `P_cav` whatever volume the fluid must fill.
//!
//! For the energy ledger the fluid supplies two specific energies per reference volume
//! (J/m^3), both zero at `P = 0`:
//! - compression energy `u(P) = int_0^P p (-dv/dp) dp`, stored reversibly in the
//!   compressed fluid (a state function);
//! - flow energy (specific enthalpy) `h(P) = P v(P) + u(P) = int_0^P v(p) dp`, what a
//!   reference volume of fluid carries through a port at pressure `P`. For an
//!   incompressible liquid `h = P`, so `h(P_S) Q_S` is the thesis's `P_S Q_S` (Eq 2.20).
//!
//! ## Calibration of hydraulic oil to sec 2.2.2
//! The thesis (after its reference 47) states that 1 % entrained air lowers the effective bulk modulus
//! by 75 %. The loss depends on pressure; at the chapter 3 rig pressure of 7.6 bar
//! gauge with 1 % free air compressed adiabatically (`n = 1.4`, the bubbles see
//! millisecond pressure transients), the mixture law gives exactly -75 % for
//! `beta_l = 1.66 GPa`, inside the 1.4-1.9 GPa range of mineral hydraulic oils, so that
//! is the oil's modulus ([`FluidParams::hydraulic_oil`], test
//! `one_percent_air_lowers_oil_modulus_by_75_percent_at_rig_pressure`). An isothermal
//! law would need `beta_l = 2.2 GPa` (above any mineral oil) for the same number.

use serde::{Deserialize, Serialize};

use crate::error::{self, Result};
use crate::units::P_ATM;

/// Lowest absolute pressure the gas law is evaluated at, Pa (0.1 % of an atmosphere:
/// below it the gas volume is held; cavitation has taken over before, see below).
const MIN_ABSOLUTE_PRESSURE: f64 = 1e-3 * P_ATM;

/// Absolute pressure at which the fluid cavitates, Pa: vapour and released air fill any
/// volume the liquid cannot (2 kPa, about the vapour pressure of water at 20 C; oil
/// releases dissolved air near it).
pub const CAVITATION_PRESSURE: f64 = 2.0e3;

/// Pressure drop below [`CAVITATION_PRESSURE`] per unit cavity volume (per reference
/// volume of fluid), Pa: a cavity as large as the fluid itself costs 1 kPa more suction.
/// This regularises the cavitation plateau (a vertical `v(P)`) into a steep, strictly
/// monotone branch, so a unit emptied by lengthening fibers or a sucking valve stays near
/// `CAVITATION_PRESSURE` instead of putting the liquid in tension.
pub const CAVITATION_STIFFNESS: f64 = 1.0e3;

/// Which fluid a parameter set describes (informative; the physics is in the numbers).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FluidKind {
    /// Mineral hydraulic oil (chapter 2, 3).
    HydraulicOil,
    /// Water (chapter 1 hydraulic tests).
    Water,
    /// Air: a pneumatic muscle (chapter 1 comparison, Eq 1.4-1.7).
    Air,
}

/// Fluid properties.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FluidParams {
    /// Which fluid.
    pub kind: FluidKind,
    /// Bulk modulus of the pure liquid `beta_l`, Pa (unused when `air_fraction` = 1).
    pub liquid_bulk_modulus: f64,
    /// Volume fraction `x0` of undissolved air at tank pressure (`P = 0` gauge), in
    /// `[0, 1]`; 1 is a pure gas.
    pub air_fraction: f64,
    /// Polytropic exponent `n` of the gas phase, `[1, 1.67]`: 1 isothermal (Boyle), 1.4
    /// adiabatic air.
    pub polytropic_exponent: f64,
    /// Atmospheric (tank reference) pressure, Pa absolute.
    pub atmospheric_pressure: f64,
}

/// Calibrated liquid bulk modulus of hydraulic oil, Pa (see module docs).
pub const OIL_BULK_MODULUS: f64 = 1.66e9;
/// Bulk modulus of water at 20 C, Pa.
pub const WATER_BULK_MODULUS: f64 = 2.2e9;
/// Rig pressure the entrained-air calibration refers to: 7.6 bar gauge (sec 3.3.2).
pub const RIG_PRESSURE: f64 = 7.6e5;

impl FluidParams {
    /// Bled mineral hydraulic oil (no entrained air), `beta_l` = 1.66 GPa (calibrated,
    /// module docs), adiabatic bubbles if air is added.
    pub fn hydraulic_oil() -> Self {
        Self {
            kind: FluidKind::HydraulicOil,
            liquid_bulk_modulus: OIL_BULK_MODULUS,
            air_fraction: 0.0,
            polytropic_exponent: 1.4,
            atmospheric_pressure: P_ATM,
        }
    }

    /// Hydraulic oil with a volume fraction `air_fraction` of entrained air at tank pressure.
    pub fn hydraulic_oil_with_air(air_fraction: f64) -> Self {
        Self {
            air_fraction,
            ..Self::hydraulic_oil()
        }
    }

    /// Water, 2.2 GPa, no air.
    pub fn water() -> Self {
        Self {
            kind: FluidKind::Water,
            liquid_bulk_modulus: WATER_BULK_MODULUS,
            ..Self::hydraulic_oil()
        }
    }

    /// Air compressed isothermally (Boyle, Eq 1.4): the pneumatic muscle.
    pub fn air_isothermal() -> Self {
        Self {
            kind: FluidKind::Air,
            liquid_bulk_modulus: OIL_BULK_MODULUS,
            air_fraction: 1.0,
            polytropic_exponent: 1.0,
            atmospheric_pressure: P_ATM,
        }
    }

    /// Checks every field; errors name the parameter (`prefix.field`).
    pub fn validate(&self, prefix: &str) -> Result<()> {
        error::positive(
            &format!("{prefix}.liquid_bulk_modulus"),
            self.liquid_bulk_modulus,
        )?;
        error::in_closed_range(
            &format!("{prefix}.air_fraction"),
            self.air_fraction,
            0.0,
            1.0,
            "must lie in [0, 1]",
        )?;
        error::in_closed_range(
            &format!("{prefix}.polytropic_exponent"),
            self.polytropic_exponent,
            1.0,
            1.67,
            "must lie in [1, 1.67] (isothermal .. monatomic adiabatic)",
        )?;
        error::positive(
            &format!("{prefix}.atmospheric_pressure"),
            self.atmospheric_pressure,
        )?;
        Ok(())
    }

    fn abs_pressure(&self, p: f64) -> f64 {
        (p + self.atmospheric_pressure).max(MIN_ABSOLUTE_PRESSURE)
    }

    /// Gas volume fraction term `x0 (P_atm/P_abs)^(1/n)` (per reference volume).
    fn gas_volume(&self, p: f64) -> f64 {
        if self.air_fraction == 0.0 {
            return 0.0;
        }
        let ratio = self.atmospheric_pressure / self.abs_pressure(p);
        if self.polytropic_exponent == 1.0 {
            self.air_fraction * ratio
        } else {
            self.air_fraction * ratio.powf(1.0 / self.polytropic_exponent)
        }
    }

    /// Specific volume `v(P)`: volume at gauge pressure `p` (Pa) of one reference volume
    /// (m^3 at `P = 0`) of the mixture, dimensionless.
    pub fn specific_volume(&self, p: f64) -> f64 {
        let liquid = if self.air_fraction < 1.0 {
            (1.0 - self.air_fraction) * (-p / self.liquid_bulk_modulus).exp()
        } else {
            0.0
        };
        liquid + self.gas_volume(p) + self.cavity_volume(p)
    }

    /// Cavitation pressure as a gauge pressure, Pa.
    pub fn cavitation_gauge_pressure(&self) -> f64 {
        CAVITATION_PRESSURE - self.atmospheric_pressure
    }

    /// Cavity volume per reference volume at gauge pressure `p`.
    fn cavity_volume(&self, p: f64) -> f64 {
        (self.cavitation_gauge_pressure() - p).max(0.0) / CAVITATION_STIFFNESS
    }

    /// Cavity contributions to `(h, u)`, J per m^3 of reference volume.
    fn cavity_energies(&self, p: f64) -> (f64, f64) {
        let pc = self.cavitation_gauge_pressure();
        if p < pc {
            let d = pc - p;
            (
                -d * d / (2.0 * CAVITATION_STIFFNESS),
                (p * p - pc * pc) / (2.0 * CAVITATION_STIFFNESS),
            )
        } else {
            (0.0, 0.0)
        }
    }

    /// `dv/dP`, 1/Pa (negative).
    pub fn dspecific_volume_dp(&self, p: f64) -> f64 {
        let liquid = if self.air_fraction < 1.0 {
            -(1.0 - self.air_fraction) / self.liquid_bulk_modulus
                * (-p / self.liquid_bulk_modulus).exp()
        } else {
            0.0
        };
        let gas =
            if self.air_fraction > 0.0 && p + self.atmospheric_pressure > MIN_ABSOLUTE_PRESSURE {
                -self.gas_volume(p) / (self.polytropic_exponent * self.abs_pressure(p))
            } else {
                0.0
            };
        let cavity = if p < self.cavitation_gauge_pressure() {
            -1.0 / CAVITATION_STIFFNESS
        } else {
            0.0
        };
        liquid + gas + cavity
    }

    /// Both `v(P)` and `dv/dP` (one evaluation of the gas power law).
    pub fn specific_volume_and_slope(&self, p: f64) -> (f64, f64) {
        let (mut v, mut dv) = (0.0, 0.0);
        if self.air_fraction < 1.0 {
            let e = (1.0 - self.air_fraction) * (-p / self.liquid_bulk_modulus).exp();
            v += e;
            dv -= e / self.liquid_bulk_modulus;
        }
        if self.air_fraction > 0.0 {
            let g = self.gas_volume(p);
            v += g;
            if p + self.atmospheric_pressure > MIN_ABSOLUTE_PRESSURE {
                dv -= g / (self.polytropic_exponent * self.abs_pressure(p));
            }
        }
        if p < self.cavitation_gauge_pressure() {
            v += self.cavity_volume(p);
            dv -= 1.0 / CAVITATION_STIFFNESS;
        }
        (v, dv)
    }

    /// Effective bulk modulus `beta_eff = -v / (dv/dP)` at gauge pressure `p`, Pa
    /// (Wylie / Merritt mixture law, module docs).
    pub fn effective_bulk_modulus(&self, p: f64) -> f64 {
        let (v, dv) = self.specific_volume_and_slope(p);
        -v / dv
    }

    /// Flow energy (specific enthalpy) `h(P) = int_0^P v dp`, J per m^3 of reference
    /// volume; `h(P) ~ P` for a liquid.
    pub fn flow_energy(&self, p: f64) -> f64 {
        let mut h = 0.0;
        if self.air_fraction < 1.0 {
            let b = self.liquid_bulk_modulus;
            h += (1.0 - self.air_fraction) * (-b * (-p / b).exp_m1());
        }
        if self.air_fraction > 0.0 {
            h += self.gas_flow_energy(p);
        }
        h + self.cavity_energies(p).0
    }

    /// `int_0^P x_g(p) dp` with the floor of the gas law.
    fn gas_flow_energy(&self, p: f64) -> f64 {
        let pa = self.atmospheric_pressure;
        let n = self.polytropic_exponent;
        let floor_gauge = MIN_ABSOLUTE_PRESSURE - pa;
        let pc = p.max(floor_gauge);
        let ln_ratio = ((pc + pa) / pa).ln();
        let main = if n == 1.0 {
            self.air_fraction * pa * ln_ratio
        } else {
            let k = 1.0 - 1.0 / n;
            self.air_fraction * pa / k * (k * ln_ratio).exp_m1()
        };
        // below the floor the gas volume is constant
        main + (p - pc) * self.gas_volume(floor_gauge)
    }

    /// Compression energy `u(P) = int_0^P p (-dv/dp) dp = h(P) - P v(P)`, J per m^3 of
    /// reference volume, >= 0.
    pub fn compression_energy(&self, p: f64) -> f64 {
        let mut u = 0.0;
        if self.air_fraction < 1.0 {
            // (1-x0) beta [1 - e^-y (1 + y)], y = P/beta; series for small y (cancellation)
            let b = self.liquid_bulk_modulus;
            let y = p / b;
            let f = if y.abs() < 0.05 {
                let y2 = y * y;
                y2 * (0.5 + y * (-1.0 / 3.0 + y * (0.125 + y * (-1.0 / 30.0 + y * (1.0 / 144.0)))))
            } else {
                1.0 - (-y).exp() * (1.0 + y)
            };
            u += (1.0 - self.air_fraction) * b * f;
        }
        if self.air_fraction > 0.0 {
            u += self.gas_flow_energy(p) - p * self.gas_volume(p);
        }
        u + self.cavity_energies(p).1
    }
}

/// Optional compliance of the hoses and manifold between a valve and its motor unit:
/// their volume is `V_dead (1 + C_h P)`; the hose wall stores `V_dead C_h P^2 / 2`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HoseParams {
    /// Dead volume per motor unit at `P = 0` (hoses, manifold layer, fittings), m^3.
    pub dead_volume: f64,
    /// Volumetric compliance `C_h` of the hose wall, 1/Pa (0 = rigid).
    pub compliance: f64,
}

impl HoseParams {
    /// Checks every field; errors name the parameter (`prefix.field`).
    pub fn validate(&self, prefix: &str) -> Result<()> {
        error::non_negative(&format!("{prefix}.dead_volume"), self.dead_volume)?;
        error::non_negative(&format!("{prefix}.compliance"), self.compliance)?;
        Ok(())
    }

    /// Volume of the dead space at gauge pressure `p`, m^3.
    pub fn volume(&self, p: f64) -> f64 {
        self.dead_volume * (1.0 + self.compliance * p)
    }

    /// `d volume / dP`, m^3/Pa.
    pub fn dvolume_dp(&self) -> f64 {
        self.dead_volume * self.compliance
    }

    /// Elastic energy in the hose wall `int_0^P p dV = V_dead C_h P^2 / 2`, J.
    pub fn stored_energy(&self, p: f64) -> f64 {
        0.5 * self.dead_volume * self.compliance * p * p
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::bar;

    #[test]
    fn one_percent_air_lowers_oil_modulus_by_75_percent_at_rig_pressure() {
        // sec 2.2.2: "as little as 1% entrained air can result in a decrease in the
        // effective bulk modulus by 75%"
        let p = RIG_PRESSURE;
        let pure = FluidParams::hydraulic_oil().effective_bulk_modulus(p);
        let aerated = FluidParams::hydraulic_oil_with_air(0.01).effective_bulk_modulus(p);
        let drop = 1.0 - aerated / pure;
        assert!((drop - 0.75).abs() < 0.005, "drop {drop}");
        // more air, more loss; the loss shrinks at higher pressure (bubbles shrink)
        let more = FluidParams::hydraulic_oil_with_air(0.02).effective_bulk_modulus(p);
        assert!(more < aerated);
        let high = FluidParams::hydraulic_oil_with_air(0.01).effective_bulk_modulus(bar(100.0));
        assert!(high > aerated);
        // free air compressed isothermally has shrunk more by 7.6 bar than adiabatically
        // compressed air and is stiffer there: the isothermal law gives only -70 %
        let iso = FluidParams {
            polytropic_exponent: 1.0,
            ..FluidParams::hydraulic_oil_with_air(0.01)
        };
        let iso_drop = 1.0 - iso.effective_bulk_modulus(p) / pure;
        assert!(
            iso_drop < drop && (iso_drop - 0.70).abs() < 0.01,
            "{iso_drop}"
        );
    }

    #[test]
    fn pure_liquid_has_its_bulk_modulus() {
        let f = FluidParams::hydraulic_oil();
        for &p in &[0.0, bar(8.0), bar(100.0)] {
            assert!((f.effective_bulk_modulus(p) - OIL_BULK_MODULUS).abs() < 1e-3);
        }
    }

    #[test]
    fn isothermal_air_follows_boyle() {
        // Eq 1.4/1.6: P_abs V = const
        let f = FluidParams::air_isothermal();
        let p = bar(4.0);
        let v = f.specific_volume(p);
        assert!((v * (p + P_ATM) - P_ATM).abs() < 1e-9 * P_ATM);
        assert!((f.effective_bulk_modulus(p) - (p + P_ATM)).abs() < 1e-6 * P_ATM);
    }

    #[test]
    fn energies_are_integrals_of_their_definitions() {
        for f in [
            FluidParams::hydraulic_oil(),
            FluidParams::hydraulic_oil_with_air(0.01),
            FluidParams::air_isothermal(),
            FluidParams {
                polytropic_exponent: 1.4,
                ..FluidParams::air_isothermal()
            },
        ] {
            for p_end in [bar(8.27), -bar(1.0)] {
                // midpoint rule, split at the cavitation kink
                let pc = f.cavitation_gauge_pressure();
                let nodes: Vec<f64> = if p_end < pc {
                    vec![0.0, pc, p_end]
                } else {
                    vec![0.0, p_end]
                };
                let n = 200_000;
                let (mut h, mut u) = (0.0, 0.0);
                for w in nodes.windows(2) {
                    let dp = (w[1] - w[0]) / n as f64;
                    for k in 0..n {
                        let p = w[0] + (k as f64 + 0.5) * dp;
                        h += f.specific_volume(p) * dp;
                        u += p * (-f.dspecific_volume_dp(p)) * dp;
                    }
                }
                let scale = (p_end.abs() * f.specific_volume(0.0)).max(u.abs());
                assert!((f.flow_energy(p_end) - h).abs() < 1e-7 * scale, "{f:?}");
                assert!(
                    (f.compression_energy(p_end) - u).abs() < 1e-7 * scale,
                    "{f:?}: {} vs {u}",
                    f.compression_energy(p_end)
                );
                let hv = f.flow_energy(p_end) - p_end * f.specific_volume(p_end);
                assert!((hv - f.compression_energy(p_end)).abs() < 1e-9 * scale);
                // slope matches a finite difference
                let d = 0.1;
                let fd = (f.specific_volume(p_end + d) - f.specific_volume(p_end - d)) / (2.0 * d);
                assert!((fd - f.dspecific_volume_dp(p_end)).abs() < 1e-6 * fd.abs());
            }
        }
    }

    #[test]
    fn invalid_fluid_names_the_parameter() {
        let f = FluidParams {
            air_fraction: 1.5,
            ..FluidParams::hydraulic_oil()
        };
        assert!(
            f.validate("fluid")
                .unwrap_err()
                .to_string()
                .contains("fluid.air_fraction")
        );
        let f = FluidParams {
            liquid_bulk_modulus: f64::NAN,
            ..FluidParams::hydraulic_oil()
        };
        let e = f.validate("fluid").unwrap_err().to_string();
        assert!(e.contains("fluid.liquid_bulk_modulus"), "{e}");
        let h = HoseParams {
            dead_volume: -1.0,
            compliance: 0.0,
        };
        assert!(
            h.validate("hose")
                .unwrap_err()
                .to_string()
                .contains("hose.dead_volume")
        );
    }
}
