//! `controller.level[i].*`: the per-level gains of the gain table (sec 2.5.3), the
//! controller built from them (`controller.gain_source` 0, and the external
//! controller's placeholder law), and their defaults: the rig's tuning.

use hydromuscle_models::control::cascade::CascadeParams;
use hydromuscle_models::control::feedforward::FeedforwardParams;
use hydromuscle_models::control::gain_table::GainTable;
use hydromuscle_models::control::pi::PiGains;
use hydromuscle_models::control::{ControllerKind, ControllerParams};
use hydromuscle_models::physics::arm::ArmParams;
use hydromuscle_models::physics::bundle::BundleParams;
use hydromuscle_models::recruitment::RecruitmentParams;
use hydromuscle_models::rig::gains::{self, GainSet};
use serde::{Deserialize, Serialize};

use crate::bundle::access::Gain;
use crate::bundle::config::MAX_UNITS;
use crate::bundle::params::{Access, FmuParams};
use crate::variables::{Variable, param};

/// The gains at each recruitment level (SI).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LevelGains {
    /// Per-level PI kp, V/rad.
    pub pi_kp: [f64; MAX_UNITS],
    /// Per-level PI ki, V/(rad s).
    pub pi_ki: [f64; MAX_UNITS],
    /// Per-level outer kp, Pa/rad.
    pub outer_kp: [f64; MAX_UNITS],
    /// Per-level outer ki, Pa/(rad s).
    pub outer_ki: [f64; MAX_UNITS],
    /// Per-level inner gain, V/Pa.
    pub inner: [f64; MAX_UNITS],
}

impl Default for LevelGains {
    /// The rig's tuned preset from the hardware gain set (`rig::gains`): chapter 2 PI per
    /// recruitment level at 4.54 kg (Tyreus-Luyben from the ultimate-gain tests), the
    /// chapter 3 cascade's outer loop, the inner gain from the valve's pressure
    /// sensitivity.
    fn default() -> Self {
        let b = BundleParams::silicone_bundle();
        let arm = ArmParams::rig(4.54).expect("compiled-in arm preset is valid (tested)");
        let set = GainSet::HardwareUltimateGain;
        let pi = gains::chapter2_pi_with(4.54, &RecruitmentParams::thesis_variable(b.units), set)
            .expect("compiled-in gains presets are valid (tested)");
        let outer =
            match gains::chapter3_controller_with(ControllerKind::PiPFeedforward, &b, &arm, set)
                .expect("compiled-in gains presets are valid (tested)")
            {
                ControllerParams::PiPFeedforward(c) => *c.outer.lookup(0),
                _ => unreachable!("chapter3_controller_with(PiPFeedforward) is a cascade"),
            };
        let inner = gains::rig_inner_gain(&b);
        let level = |i: usize| pi.levels[i.min(pi.levels.len() - 1)];
        Self {
            pi_kp: std::array::from_fn(|i| level(i).kp),
            pi_ki: std::array::from_fn(|i| level(i).ki),
            outer_kp: [outer.kp; MAX_UNITS],
            outer_ki: [outer.ki; MAX_UNITS],
            inner: [inner; MAX_UNITS],
        }
    }
}

impl LevelGains {
    /// The gain `g` at recruitment level `i` (0-based).
    pub fn gain(&self, g: Gain, i: usize) -> f64 {
        match g {
            Gain::PiKp => self.pi_kp[i],
            Gain::PiKi => self.pi_ki[i],
            Gain::OuterKp => self.outer_kp[i],
            Gain::OuterKi => self.outer_ki[i],
            Gain::Inner => self.inner[i],
        }
    }

    /// The gain `g` at recruitment level `i` (0-based), to write.
    pub fn gain_mut(&mut self, g: Gain, i: usize) -> &mut f64 {
        match g {
            Gain::PiKp => &mut self.pi_kp[i],
            Gain::PiKi => &mut self.pi_ki[i],
            Gain::OuterKp => &mut self.outer_kp[i],
            Gain::OuterKi => &mut self.outer_ki[i],
            Gain::Inner => &mut self.inner[i],
        }
    }
}

impl FmuParams {
    /// The controller from the per-level gain parameters, as they are (the gain set
    /// applies to the rig's tunings, not to gains given by hand).
    pub(crate) fn controller_from_parameters(&self) -> ControllerParams {
        let n = self.levels();
        let g = &self.level_gains;
        let table = |kp: &[f64], ki: &[f64]| {
            GainTable::per_level(
                (0..n)
                    .map(|i| PiGains {
                        kp: kp[i],
                        ki: ki[i],
                    })
                    .collect(),
            )
        };
        let pi = table(&g.pi_kp, &g.pi_ki);
        let ff = FeedforwardParams {
            geometry: self.geometry.muscle(),
            lever_arm: self.arm.lever_arm,
            theta0: self.arm.theta0,
            flow_coefficient: self.valve.cv,
            supply_pressure: self.supply.pressure,
        };
        match self.controller.mode {
            0 => ControllerParams::Pi { gains: pi },
            1 => ControllerParams::PiFeedforward {
                gains: pi,
                feedforward: ff,
            },
            _ => ControllerParams::PiPFeedforward(CascadeParams {
                outer: table(&g.outer_kp, &g.outer_ki),
                inner: GainTable::per_level(g.inner[..n].to_vec()),
                feedforward: ff,
                max_pressure_reference: self.supply.pressure,
            }),
        }
    }
}

/// The rows of `controller.level[i].*`, level by level.
pub fn rows() -> Vec<Variable<Access>> {
    // The largest gains: the valve command saturates at +-10 V and the pressure
    // reference at the supply's largest pressure (50 MPa), so each maximum already
    // saturates on an error of about 1 mrad (or 1 kPa for the inner gain); larger gains
    // only make the loop a relay.
    let gains = [
        (
            Gain::PiKp,
            "pi.kp",
            "V/rad",
            1e4,
            "PI proportional gain (modes 0, 1)",
        ),
        (
            Gain::PiKi,
            "pi.ki",
            "V/(rad.s)",
            1e5,
            "PI integral gain (modes 0, 1)",
        ),
        (
            Gain::OuterKp,
            "outer.kp",
            "Pa/rad",
            1e11,
            "Outer PI proportional gain, pressure reference per angle error (mode 2)",
        ),
        (
            Gain::OuterKi,
            "outer.ki",
            "Pa/(rad.s)",
            1e12,
            "Outer PI integral gain (mode 2)",
        ),
        (
            Gain::Inner,
            "inner.kp",
            "V/Pa",
            1e-2,
            "Inner proportional pressure gain (mode 2)",
        ),
    ];
    let mut v = Vec::new();
    for i in 0..MAX_UNITS {
        let l = i + 1;
        for (g, n, unit, max, descr) in gains {
            let row = param(
                format!("controller.level[{l}].{n}"),
                Access::LevelGain(g, i),
            )
            .shared()
            .tunable()
            .unit(unit)
            .min(0.0)
            .max(max)
            .description(format!(
                "{descr} at recruitment level {l} (gain table, sec 2.5.3)"
            ));
            // The models name a level's pair of gains: `controller.gains[i]` (PI),
            // `controller.outer[i]`, and the inner gain `controller.inner[i]`.
            let part = n.split('.').next().expect("a gain's name has a part");
            v.push(match g {
                Gain::PiKp => row.models_as(
                    format!("controller.gains[{i}]"),
                    format!("controller.level[{l}].{part}"),
                ),
                Gain::OuterKp => row.models_as(
                    format!("controller.outer[{i}]"),
                    format!("controller.level[{l}].{part}"),
                ),
                Gain::Inner => row.models(format!("controller.inner[{i}]")),
                _ => row,
            });
        }
    }
    v
}
