//! Beyond the thesis: model-predictive recruitment on the chapter 2 lift.
//!
//! The MPC of [`crate::control::mpc`] against the thesis's controllers with its
//! variable recruitment: PI (the chapter 2 rig's tuned gains), PI + FF and PI-P + FF
//! (the chapter 3 gains, one table for every level; the feedforward counts the active
//! fibers; PI-P + FF also with the hardware ultimate-gain set the shipped scenarios
//! use), and PI with the pre-fill of future direction 4. Each runs the lift of
//! [`super::lift`] (1/4 Hz, -25 to +5 deg, the 827 kPa rig pump) and is measured by
//! [`super::lift::measure_lift`]: RMS error over the cycle and over the 0.5 s after each
//! upshift, phase lag, shifts per cycle, efficiency, and the MPC's solve time.
//!
//! The MPC's model is the rig's ([`crate::rig::mpc_model::rig_mpc_model`]), built from
//! what the controller knows ([`MpcKnowledge`]: a load estimate, the arm's own weight
//! known or not). The plant remains the full [`crate::system::System`].

use serde::{Deserialize, Serialize};

use crate::control::ReferenceSample;
use crate::control::{ControllerKind, ControllerParams, MpcParams};
use crate::error::{self, Result};
use crate::recruitment::{RecruitmentParams, RecruitmentThresholds};
use crate::reference::{ReferenceParams, SineReference};
use crate::rig::gains::{GainSet, chapter3_controller_with};
use crate::rig::mpc_model::{MpcKnowledge, rig_mpc_model};
use crate::system::{System, SystemParams};

use super::frequency_response::{TrackingPoint, tracking_point};
use super::lift::{LIFT_PERIOD, LiftMetrics, LiftOptions, lift_params, measure_lift};

/// The controllers of the comparison.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LiftController {
    /// PI with the thesis's variable recruitment (the chapter 2 rig).
    Pi,
    /// PI + FF with the thesis's variable recruitment.
    PiFeedforward,
    /// PI-P + FF with the thesis's variable recruitment.
    PiPFeedforward,
    /// PI-P + FF with the hardware ultimate-gain set (the shipped scenarios' gains,
    /// [`GainSet::HardwareUltimateGain`]) and the thesis's variable recruitment.
    PiPFeedforwardHardware,
    /// PI with the thesis's recruitment and pre-fill from 70 % (future direction 4).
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

/// The lift's system parameters at `load_mass` kg under `controller`; `knows` is what
/// the MPC's model knows of load and arm (ignored by the others); `tune` adjusts the
/// MPC's parameters.
pub fn lift_system(
    load_mass: f64,
    controller: LiftController,
    knows: &MpcKnowledge,
    tune: impl FnOnce(&mut MpcParams),
) -> Result<SystemParams> {
    let o = LiftOptions::default();
    let variable = RecruitmentParams::thesis_variable(3);
    let mut p = match controller {
        LiftController::PiPrefill => lift_params(
            load_mass,
            RecruitmentParams::Variable(
                RecruitmentThresholds::thesis(3).with_prefill(PREFILL_THRESHOLD),
            ),
            &o,
        )?,
        _ => lift_params(load_mass, variable, &o)?,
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
        let mut m = MpcParams::with_model(rig_mpc_model(&p.bundle, &p.arm, knows)?);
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
    /// What the MPC's model knew (the default for the others).
    pub knows: MpcKnowledge,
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
    knows: &MpcKnowledge,
    options: &LiftOptions,
) -> Result<ComparisonRow> {
    let p = lift_system(load_mass, controller, knows, |_| {})?;
    Ok(ComparisonRow {
        load_mass,
        controller,
        knows: *knows,
        cycles: options.cycles,
        metrics: measure_lift(p, options)?,
    })
}

/// A case of the comparison: a controller and, for the MPC, what its model knows.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ComparisonCase {
    /// Controller.
    pub controller: LiftController,
    /// What the MPC's model knows (the default for the others).
    pub knows: MpcKnowledge,
}

impl ComparisonCase {
    /// Every case of the MPC comparison, in the report's order: the thesis's
    /// controllers, the MPC with a perfect estimate, with the load 10 % over and under,
    /// and with the arm's weight unknown.
    pub fn all() -> Vec<Self> {
        let mut v: Vec<Self> = LiftController::ALL
            .iter()
            .map(|&controller| Self {
                controller,
                knows: MpcKnowledge::default(),
            })
            .collect();
        for knows in [
            MpcKnowledge::with_load_factor(1.1),
            MpcKnowledge::with_load_factor(0.9),
            MpcKnowledge::default().arm_weight_unknown(),
        ] {
            v.push(Self {
                controller: LiftController::Mpc,
                knows,
            });
        }
        v
    }

    /// Label: the controller's name, for the MPC with what its model gets wrong
    /// (`mpc_load+10%`, `mpc_load-10%`, `mpc_no_arm_weight`).
    pub fn label(&self) -> String {
        let mut s = self.controller.name().to_string();
        if self.controller == LiftController::Mpc {
            let f = self.knows.load_factor;
            if (f - 1.0).abs() > 1e-9 {
                s += &format!("_load{:+.0}%", 100.0 * (f - 1.0));
            }
            if !self.knows.arm_weight_known {
                s += "_no_arm_weight";
            }
        }
        s
    }

    /// Runs this case at `load_mass` over `options`.
    pub fn run(&self, load_mass: f64, options: &LiftOptions) -> Result<ComparisonRow> {
        compare_one(load_mass, self.controller, &self.knows, options)
    }
}

/// One sample of a traced MPC lift ([`trace_cycle`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TracePoint {
    /// Time from the start of the traced cycle, s.
    pub time: f64,
    /// Reference angle, rad.
    pub reference: f64,
    /// Arm angle, rad.
    pub angle: f64,
    /// Recruitment level held.
    pub level: usize,
    /// Level the MPC's chosen plan holds at the end of its horizon.
    pub planned_level: usize,
}

/// One lift cycle at `load_mass` kg under the MPC with `knows`, after `options`'
/// settle time, sampled every `every` s: reference, angle, level and planned level.
pub fn trace_cycle(
    load_mass: f64,
    knows: &MpcKnowledge,
    options: &LiftOptions,
    every: f64,
) -> Result<Vec<TracePoint>> {
    error::positive("trace.every", every)?;
    let p = lift_system(load_mass, LiftController::Mpc, knows, |_| {})?;
    let mut s = System::new(p)?;
    if options.settle > 0.0 {
        s.advance(options.settle)?;
    }
    let t0 = s.time();
    let n = (LIFT_PERIOD / every).round() as usize;
    let mut v = Vec::with_capacity(n + 1);
    for i in 0..=n {
        if i > 0 {
            s.advance(every)?;
        }
        let t = s.time();
        let planned = s
            .controller()
            .mpc()
            .map_or(s.recruitment().level(), |m| m.last_output().planned_level);
        v.push(TracePoint {
            time: t - t0,
            reference: s
                .params()
                .reference
                .sample(t, ReferenceSample::default())
                .angle,
            angle: s.arm().angle(),
            level: s.recruitment().level(),
            planned_level: planned,
        });
    }
    Ok(v)
}

/// The chapter 3 sine frequencies (sec 3.5.1), Hz.
pub const CHAPTER3_SINES: [f64; 4] = [0.125, 0.25, 0.5, 1.0];

/// The chapter 3 tracking test (sec 3.5.1: the SEM on the ideal 7.6 bar supply,
/// 4.54 kg, 10 deg peak to peak about 0 deg at `frequency` Hz) under `controller`
/// (PI-P + FF with either gain set, or the MPC with a perfect estimate; the others
/// are refused), measured over two periods after `4 + 2 / f` s (as the chapter 3
/// acceptance tests).
pub fn chapter3_sine(controller: LiftController, frequency: f64) -> Result<TrackingPoint> {
    let set = match controller {
        LiftController::PiPFeedforwardHardware => GainSet::HardwareUltimateGain,
        _ => GainSet::SimulatedTuning,
    };
    let mut p = SystemParams::chapter3_with_gains(
        ControllerKind::PiPFeedforward,
        ReferenceParams::External,
        set,
    )?;
    match controller {
        LiftController::PiPFeedforward | LiftController::PiPFeedforwardHardware => {}
        LiftController::Mpc => {
            let m = rig_mpc_model(&p.bundle, &p.arm, &MpcKnowledge::default())?;
            p.controller = ControllerParams::Mpc(Box::new(MpcParams::with_model(m)));
        }
        c => {
            return Err(error::out_of_range(
                "chapter3_sine.controller",
                0.0,
                &format!("{} is not compared on the chapter 3 sines", c.name()),
            ));
        }
    }
    let sine = SineReference::chapter3_tracking(0.0, frequency);
    tracking_point(&p, sine, 4.0 + 2.0 / frequency.min(1.0), 2)
}
