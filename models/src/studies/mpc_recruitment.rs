//! Beyond the thesis: model-predictive recruitment (issue 16) on the chapter 2 lift.
//!
//! The MPC of [`crate::control::mpc`] against the thesis's controllers with the seed's
//! variable recruitment: PI (the chapter 2 rig's tuned gains), PI + FF and PI-P + FF
//! (the chapter 3 gains, one table for every level; the feedforward counts the active
//! fibers; PI-P + FF also with the hardware ultimate-gain set the shipped scenarios
//! use), and PI with the pre-fill of future direction 4. Each runs the lift of
//! [`super::lift`] (1/4 Hz, -25 to +5 deg, the 827 kPa rig pump) and is measured by
//! [`super::lift::measure_lift`]: RMS error over the cycle and over the 0.5 s after each
//! upshift, phase lag, shifts per cycle, efficiency, and the MPC's solve time.
//!
//! The MPC's model is built from what the controller knows ([`rig_mpc_model`]): the
//! datasheet valve, the fiber geometry and force law, the rig's lever, and a load
//! *estimate*: `load_factor` scales the load mass it assumes (1.1: a 10 % error), and
//! the arm's own weight is unknown to it (0 N m). The plant remains the full
//! [`crate::system::System`].

use serde::{Deserialize, Serialize};

use crate::control::mpc::model::MpcModel;
use crate::control::{ControllerKind, ControllerParams, MpcParams};
use crate::error::{self, Result};
use crate::physics::arm::ArmParams;
use crate::physics::bundle::BundleParams;
use crate::recruitment::{RecruitmentParams, RecruitmentThresholds};
use crate::system::SystemParams;

use super::lift::{LiftMetrics, LiftOptions, lift_params, measure_lift};
use super::rig_gains::{GainSet, chapter3_controller_with};

/// The MPC's model of the rig: every value from the bundle's and arm's parameters
/// (what a datasheet and a drawing give), the load mass times `load_factor` (the
/// controller's estimate), the arm's own weight unknown (0).
pub fn rig_mpc_model(bundle: &BundleParams, arm: &ArmParams, load_factor: f64) -> Result<MpcModel> {
    error::positive("mpc.load_factor", load_factor)?;
    let m = MpcModel {
        geometry: bundle.geometry,
        force: bundle.force.clone(),
        rate_scale: bundle.fiber.rate_scale,
        units: bundle.units,
        fibers_per_unit: bundle.fibers_per_unit,
        flow_coefficient: bundle.valve.cv,
        valve_time_constant: bundle.valve.time_constant(),
        lever_arm: arm.lever_arm,
        theta0: arm.theta0,
        load_mass: arm.load_mass * load_factor,
        load_distance: arm.load_distance,
        inertia: arm.arm_inertia + arm.load_mass * load_factor * arm.load_distance.powi(2),
        arm_weight_torque: 0.0,
        gravity: arm.gravity,
    };
    m.validate()?;
    Ok(m)
}

/// The controllers of the comparison.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LiftController {
    /// PI with the seed's variable recruitment (the chapter 2 rig).
    Pi,
    /// PI + FF with the seed's variable recruitment.
    PiFeedforward,
    /// PI-P + FF with the seed's variable recruitment.
    PiPFeedforward,
    /// PI-P + FF with the hardware ultimate-gain set (the shipped scenarios' gains,
    /// [`GainSet::HardwareUltimateGain`]) and the seed's variable recruitment.
    PiPFeedforwardHardware,
    /// PI with the seed's recruitment and pre-fill from 70 % (future direction 4).
    PiPrefill,
    /// The MPC, planning the shifts.
    Mpc,
}

impl LiftController {
    /// Every controller of the comparison, in the report's order.
    pub const ALL: [Self; 6] = [
        Self::Pi,
        Self::PiFeedforward,
        Self::PiPFeedforward,
        Self::PiPFeedforwardHardware,
        Self::PiPrefill,
        Self::Mpc,
    ];

    /// Short name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Pi => "pi",
            Self::PiFeedforward => "pi_ff",
            Self::PiPFeedforward => "pi_p_ff",
            Self::PiPFeedforwardHardware => "pi_p_ff_hw",
            Self::PiPrefill => "pi_prefill",
            Self::Mpc => "mpc",
        }
    }
}

/// Pre-fill threshold of the [`LiftController::PiPrefill`] runs, fraction of `P_S`.
pub const PREFILL_THRESHOLD: f64 = 0.7;

/// The lift's system parameters at `load_mass` kg under `controller`; `load_factor`
/// is the MPC's load estimate over the true load (ignored by the others); `tune`
/// adjusts the MPC's parameters.
pub fn lift_system(
    load_mass: f64,
    controller: LiftController,
    load_factor: f64,
    tune: impl FnOnce(&mut MpcParams),
) -> Result<SystemParams> {
    let o = LiftOptions::default();
    let seed = RecruitmentParams::seed_variable(3);
    let mut p = match controller {
        LiftController::PiPrefill => lift_params(
            load_mass,
            RecruitmentParams::Variable(
                RecruitmentThresholds::seed(3).with_prefill(PREFILL_THRESHOLD),
            ),
            &o,
        )?,
        _ => lift_params(load_mass, seed, &o)?,
    };
    let kind = match controller {
        LiftController::PiFeedforward => {
            Some((ControllerKind::PiFeedforward, GainSet::SimulatedTuning))
        }
        LiftController::PiPFeedforward => {
            Some((ControllerKind::PiPFeedforward, GainSet::SimulatedTuning))
        }
        LiftController::PiPFeedforwardHardware => Some((
            ControllerKind::PiPFeedforward,
            GainSet::HardwareUltimateGain,
        )),
        _ => None,
    };
    if let Some((kind, set)) = kind {
        p.controller = chapter3_controller_with(kind, &p.bundle, &p.arm, set)?;
    }
    if controller == LiftController::Mpc {
        let mut m = MpcParams::with_model(rig_mpc_model(&p.bundle, &p.arm, load_factor)?);
        tune(&mut m);
        p.controller = ControllerParams::Mpc(Box::new(m));
    }
    p.validate()?;
    Ok(p)
}

/// One row of the comparison.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ComparisonRow {
    /// Load mass, kg.
    pub load_mass: f64,
    /// Controller.
    pub controller: LiftController,
    /// The MPC's load estimate over the true load (1 for the others).
    pub load_factor: f64,
    /// Measured cycles.
    pub cycles: usize,
    /// What the lift measured.
    pub metrics: LiftMetrics,
}

/// Runs the lift at `load_mass` with `controller` over `options`' settle time and
/// cycles.
pub fn compare_one(
    load_mass: f64,
    controller: LiftController,
    load_factor: f64,
    options: &LiftOptions,
) -> Result<ComparisonRow> {
    let p = lift_system(load_mass, controller, load_factor, |_| {})?;
    Ok(ComparisonRow {
        load_mass,
        controller,
        load_factor,
        cycles: options.cycles,
        metrics: measure_lift(p, options)?,
    })
}
