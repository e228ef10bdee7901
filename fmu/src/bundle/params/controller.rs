//! `controller.*` (but the MPC's and the per-level gains): the control law
//! (`controller.mode`), where its gains come from and which set, how it handles its
//! limits, and its period; the controller of the models' `SystemParams` built from them.

use hydromuscle_models::control::{
    AntiWindup, ControlOptions, ControllerKind, ControllerParams, FeedforwardEntry,
};
use hydromuscle_models::error::{self, Result};
use hydromuscle_models::recruitment::RecruitmentParams;
use hydromuscle_models::rig::gains::{self, GainSet};
use hydromuscle_models::system::CommandSource;
use serde::{Deserialize, Serialize};

use crate::bundle::params::{Access, FmuParams};
use crate::variables::{Variable, param};

/// `controller.mode` of an external controller: each unit's valve command is an input
/// (`unit[k].valve_command_input`, V, in +-10 V, -5 V vents, Table 2.1).
pub const EXTERNAL_CONTROLLER: i32 = 3;

/// `controller.mode` of the MPC that plans the recruitment shifts (`controller.mpc.*`).
pub const MPC_CONTROLLER: i32 = 4;

/// Where the controller's gains come from (`controller.gain_source`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GainSource {
    /// The `controller.level[i].*` parameters.
    Parameters = 0,
    /// The rig's tuning for this configuration (the default): with PI
    /// (`controller.mode` 0) the rig preset's chapter 2 lift tuning for `arm.load_mass`
    /// (nearest tuned load) and the recruitment mode (the SEM's set, one set per level, or
    /// the fixed level's); with the feedforward controllers the chapter 3 tuning (the
    /// only one the rig has for them).
    Chapter2Lift = 1,
    /// The rig preset's chapter 3 tuning (SEM at 7.6 bar, 4.54 kg) for `controller.mode`,
    /// with the feedforward and inner gain derived from this bundle and arm.
    Chapter3 = 2,
}

/// The controller's choices (SI).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Controller {
    /// Controller mode (0 PI, 1 PI+FF, 2 PI-P+FF, 3 external: the per-unit valve
    /// commands are inputs, [`EXTERNAL_CONTROLLER`]; 4 MPC planning the recruitment,
    /// [`MPC_CONTROLLER`]).
    pub mode: i32,
    /// Where the gains come from ([`GainSource`]).
    pub gain_source: i32,
    /// Gain set (0 simulated tuning; 1 hardware ultimate gain: the PI and outer-loop
    /// gains of whichever source times the models' `r`, `rig::gains`).
    pub gain_set: i32,
    /// Anti-windup: 0 none (the thesis's), 1 conditional integration.
    pub anti_windup: i32,
    /// Hold the integral while an active unit is at the supply pressure.
    pub pressure_saturation_hold: bool,
    /// Limit the cascade's pressure reference to `[0, P_S]`.
    pub limit_pressure_reference: bool,
    /// Where the feedforward enters the cascade (0 valve, 1 pressure reference).
    pub feedforward_entry: i32,
    /// Controller period, s.
    pub period: f64,
}

impl Default for Controller {
    /// PI with the rig's chapter 2 lift tuning from the hardware gain set, the thesis's
    /// options, 1 kHz.
    fn default() -> Self {
        Self {
            mode: 0,
            gain_source: GainSource::Chapter2Lift as i32,
            gain_set: GainSet::HardwareUltimateGain.code() as i32,
            anti_windup: AntiWindup::None.code() as i32,
            pressure_saturation_hold: false,
            limit_pressure_reference: false,
            feedforward_entry: FeedforwardEntry::Valve.code() as i32,
            period: 1e-3,
        }
    }
}

impl FmuParams {
    /// How the controller handles its limits (the `controller.*` options; the defaults are
    /// the thesis's, [`ControlOptions::thesis`]).
    pub fn control_options(&self) -> Result<ControlOptions> {
        let c = &self.controller;
        Ok(ControlOptions {
            anti_windup: AntiWindup::from_code("controller.anti_windup", c.anti_windup as i64)?,
            hold_at_pressure_saturation: c.pressure_saturation_hold,
            limit_pressure_reference: c.limit_pressure_reference,
            feedforward_entry: FeedforwardEntry::from_code(
                "controller.feedforward_entry",
                c.feedforward_entry as i64,
            )?,
        })
    }

    /// Where the valve commands come from: the recruitment controller, or the inputs
    /// with `controller.mode` = [`EXTERNAL_CONTROLLER`].
    pub fn command_source(&self) -> CommandSource {
        if self.controller.mode == EXTERNAL_CONTROLLER {
            CommandSource::External {
                external_level: self.recruitment.external_level,
            }
        } else {
            CommandSource::Internal
        }
    }

    /// The controller from the mode, the gain source (`controller.gain_source`: the
    /// per-level gain parameters, or the rig preset's tuning for this configuration) and
    /// the gain set (`controller.gain_set`): the hardware ultimate gain scales the PI and
    /// outer-loop gains of the source by the models' `r = K_u,hw / K_u,sim`
    /// (Tyreus-Luyben redone from `r K_u` with the same `P_u`); the inner pressure gain
    /// is kept.
    pub fn controller(&self, recruitment: &RecruitmentParams) -> Result<ControllerParams> {
        let mode = self.controller.mode;
        match mode {
            MPC_CONTROLLER => return self.mpc_controller(),
            m if !(0..=3).contains(&m) => {
                return Err(error::out_of_range(
                    "controller.mode",
                    m as f64,
                    "must be 0 (PI), 1 (PI+FF), 2 (PI-P+FF), 3 (external) or 4 (MPC)",
                ));
            }
            _ => {}
        }
        let set = GainSet::from_code("controller.gain_set", self.controller.gain_set as i64)?;
        if mode == EXTERNAL_CONTROLLER {
            // Not run: the commands come from outside (the system holds a valid law).
            return Ok(self.controller_from_parameters());
        }
        match self.controller.gain_source {
            0 => Ok(self.controller_from_parameters()),
            1 if mode == 0 => Ok(ControllerParams::Pi {
                gains: gains::chapter2_pi_with(self.arm.load_mass, recruitment, set)?,
            }),
            1 | 2 => {
                let kind = match mode {
                    0 => ControllerKind::Pi,
                    1 => ControllerKind::PiFeedforward,
                    _ => ControllerKind::PiPFeedforward,
                };
                gains::chapter3_controller_with(kind, &self.bundle()?, &self.arm.build()?, set)
            }
            g => Err(error::out_of_range(
                "controller.gain_source",
                g as f64,
                "must be 0 (parameters), 1 (chapter 2 lift tuning) or 2 (chapter 3 tuning)",
            )),
        }
    }
}

/// The row of `controller.mode` (before the MPC's in the table).
pub fn mode_row() -> Variable<Access> {
    param("controller.mode", int!(controller.mode)).shared()
        .fixed()
        .integer()
        .range(0.0, 4.0)
        .description("0 PI (sec 3.3.1), 1 PI + feedforward (Eq 3.7), 2 cascaded PI-P + feedforward (sec 3.3.3), 3 external controller: each unit's valve command is the input unit[k].valve_command_input (V, +-10 V, -5 V vents, Table 2.1), 4 MPC that plans the recruitment shifts (beyond the thesis; controller.mpc.*)")
}

/// The rows of the other `controller.*` choices.
pub fn rows() -> Vec<Variable<Access>> {
    vec![
        param("controller.gain_source", int!(controller.gain_source)).shared()
            .fixed()
            .integer()
            .range(0.0, 2.0)
            .description("0 the controller.level[i] gains, 1 (default) the rig's tuning: with PI the preset's chapter 2 lift tuning for arm.load_mass and the recruitment mode (Tyreus-Luyben, sec 2.5.2-2.5.3), with PI+FF or PI-P+FF the chapter 3 tuning; 2 the rig preset's chapter 3 tuning for controller.mode (sec 3.3)"),
        param("controller.gain_set", int!(controller.gain_set)).shared()
            .fixed()
            .integer()
            .range(0.0, 1.0)
            .description("0 simulated tuning (the gains of controller.gain_source as they are), 1 (default) hardware ultimate gain: the source's PI and outer-loop gains times r = Ku_hw/Ku_sim identified from Fig 3.11 (-11 dB at 1 Hz); inner gain kept"),
        param("controller.anti_windup", int!(controller.anti_windup))
            .fixed()
            .integer()
            .range(0.0, 1.0)
            .description("0 none (the thesis's PI winds up, sec 3.5.3), 1 conditional integration: the integral holds while the valve command (or the limited pressure reference) is saturated in the direction the error pushes"),
        param("controller.pressure_saturation_hold", flag!(controller.pressure_saturation_hold))
            .fixed()
            .boolean()
            .description("Hold the (outer) integral while an active unit is at 98 % of the measured supply pressure and the error asks for more force (off: the thesis's)"),
        param("controller.limit_pressure_reference", flag!(controller.limit_pressure_reference))
            .fixed()
            .boolean()
            .description("Limit the cascade's pressure reference to [0, P_S] (off: the thesis's, the outer PI's output is the pressure reference, sec 3.3.3)"),
        param("controller.feedforward_entry", int!(controller.feedforward_entry))
            .fixed()
            .integer()
            .range(0.0, 1.0)
            .description("Where the feedforward enters the cascade: 0 added to the valve command after the inner P loop (the thesis's reading of Fig 3.5), 1 added to the pressure reference as u_ff / K_P"),
        param("controller.period", real!(controller.period)).shared()
            .fixed()
            .unit("s")
            .range(1e-4, 0.1)
            .models("control_period")
            .description("Controller sample period (sec 3.2: 1 kHz)"),
    ]
}
