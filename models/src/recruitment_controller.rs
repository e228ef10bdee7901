//! The recruitment controller of the rig (sec 2.5.3-2.5.4, Fig 2.13, Table 2.1): the
//! part of the closed loop that runs on the real-time computer at 1 kHz.
//!
//! At each sample instant `t_k = k T` (`T` the control period, 1 ms on the rig, sec 3.2)
//! it reads the measured arm angle, the unit pressures and the supply pressure, lets the
//! orderly recruitment state machine ([`crate::recruitment`]) choose the level, runs
//! the angle controller ([`crate::control`]) with that level's gains, and writes the
//! valve commands of Table 2.1 (active units: the controller's voltage; inactive: -5 V,
//! vent), which the plant holds until the next instant (zero-order hold).
//!
//! [`crate::system::System`] runs one beside its bundle; the FMU `RecruitmentController`
//! runs one alone, with the measurements as inputs, so that a system tool can put it in
//! front of another plant, or another controller in front of this bundle. Both run
//! exactly this code, so the two-archive system and the single archive compute the same
//! commands from the same measurements.
//!
//! Anti-windup (options, [`ControlOptions`]; the thesis's reading has none): with
//! [`ControlOptions::limited`] the PI integral also holds (in the direction that asks for
//! more force) while an active unit's measured pressure is at least
//! [`PRESSURE_SATURATION_FRACTION`] of the measured supply pressure.

use serde::{Deserialize, Serialize};

use crate::control::mpc::MpcInputs;
use crate::control::{
    ControlInputs, ControlOptions, ControlOutput, Controller, ControllerParams, ReferenceSample,
    VALVE_COMMAND_LIMIT,
};
use crate::error::{self, ModelError, Result};
use crate::recruitment::{RecruitmentMachine, RecruitmentParams, ShiftEvent};
use crate::reference::ReferenceParams;

/// An active motor unit whose measured pressure is at least this fraction of the
/// measured supply pressure is saturated: its valve has (almost) no pressure drop left
/// to drive more flow (the orifice flow `~ sqrt(P_S - P)` is 20 % of the flow at
/// `P_S / 2` here). With [`crate::control::ControlOptions::hold_at_pressure_saturation`]
/// the angle controller's integral then stops winding up
/// ([`crate::control::ControlInputs::pressure_saturated`]); without it (the thesis's) the
/// integral grows while a newly recruited, buckled unit fills (the upshift lag of sec
/// 2.6.1) and throws the arm up when that unit pulls.
pub const PRESSURE_SATURATION_FRACTION: f64 = 0.98;

/// What the recruitment thresholds are fractions of.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ThresholdPressure {
    /// The measured supply rail pressure (sec 2.5.4).
    Measured,
    /// A fixed pressure, Pa: with a load-sensing pump the rail follows the highest unit
    /// pressure plus a margin, so against the measured rail every active unit sits near
    /// 100 % whatever the load; the thresholds then refer to the pump's maximum
    /// pressure. (Against the measured rail the machine climbed to the top level at
    /// 2.27 kg; regression test `load_sensing_supply_raises_lift_efficiency` in
    /// tests/thesis_ch2_lift.rs.)
    Fixed(f64),
}

/// Everything that defines a recruitment controller.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RecruitmentControllerParams {
    /// SEM, variable or fixed recruitment.
    pub recruitment: RecruitmentParams,
    /// Controller architecture and gains.
    pub controller: ControllerParams,
    /// Reference trajectory.
    pub reference: ReferenceParams,
    /// Sample period `T`, s (1 ms on the rig).
    pub control_period: f64,
    /// How the angle controller handles its limits (anti-windup, pressure-saturation
    /// hold, the cascade's pressure-reference limit and feedforward entry); the default
    /// is the thesis's reading ([`ControlOptions::thesis`]).
    #[serde(default)]
    pub control_options: ControlOptions,
    /// What the recruitment thresholds are fractions of.
    pub threshold_pressure: ThresholdPressure,
    /// Fibers per motor unit (the feedforward's flow demand counts the active fibers).
    pub fibers_per_unit: usize,
}

impl RecruitmentControllerParams {
    /// The checks of [`RecruitmentController::new`]: the reference, the sample period in
    /// `[0.1 ms, 100 ms]`, at least one fiber per unit, a positive fixed threshold
    /// pressure. (The recruitment's and the controller's parameters are checked by the
    /// parts they build.)
    pub fn validate(&self) -> Result<()> {
        self.reference.validate()?;
        error::in_closed_range(
            "control_period",
            self.control_period,
            1e-4,
            0.1,
            "must lie in [0.1 ms, 100 ms]",
        )?;
        if self.fibers_per_unit == 0 {
            return Err(error::out_of_range(
                "fibers_per_unit",
                0.0,
                "must be at least 1",
            ));
        }
        if let ThresholdPressure::Fixed(p) = self.threshold_pressure {
            error::positive("threshold_pressure", p)?;
        }
        Ok(())
    }
}

/// What the controller measures at a sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measurements<'a> {
    /// Measured arm angle, rad.
    pub angle: f64,
    /// Gauge pressure of each motor unit, Pa.
    pub unit_pressures: &'a [f64],
    /// Measured supply rail pressure, Pa.
    pub supply_pressure: f64,
    /// Desired angle and rate from outside (used with [`ReferenceParams::External`]).
    pub external_reference: ReferenceSample,
}

/// The recruitment controller: state machine, angle controller and reference, sampled
/// every control period.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RecruitmentController {
    params: RecruitmentControllerParams,
    recruitment: RecruitmentMachine,
    controller: Controller,
    /// Index of the next sample (`t = k T`).
    next_sample: u64,
    commands: Vec<f64>,
    reference: ReferenceSample,
    shift_events: Vec<ShiftEvent>,
    shift_count: usize,
    /// The reference over the MPC's horizon (a buffer, refilled every MPC sample).
    #[serde(skip)]
    preview: Vec<ReferenceSample>,
}

impl RecruitmentController {
    /// A controller for `n_units` motor units before its first sample (at `t = 0`):
    /// recruitment in its startup state, zero integral, the commands of Table 2.1 for a
    /// zero controller output, the reference sampled at `t = 0` (an external one at
    /// `initial_reference`).
    pub fn new(
        params: RecruitmentControllerParams,
        n_units: usize,
        initial_reference: ReferenceSample,
    ) -> Result<Self> {
        params.validate()?;
        let recruitment = RecruitmentMachine::new(params.recruitment.clone(), n_units)?;
        let controller = Controller::with_options(
            params.controller.clone(),
            params.control_period,
            params.control_options,
        )?;
        let mut commands = vec![0.0; n_units];
        recruitment.valve_commands(0.0, &mut commands)?;
        let reference = params.reference.sample(0.0, initial_reference);
        Ok(Self {
            params,
            recruitment,
            controller,
            next_sample: 0,
            commands,
            reference,
            shift_events: Vec::new(),
            shift_count: 0,
            preview: Vec::new(),
        })
    }

    /// Checks a controller that came from outside (a saved state) for `n_units` motor
    /// units at time `time` (s): the checks of [`RecruitmentController::new`] on its
    /// parameters, its state machine and angle controller built from them (same
    /// parameters and sample period; [`RecruitmentMachine::validate_state`]), one valve
    /// command per unit, each within the valve's +-10 V, and the next sample due within
    /// two periods of `time`. A controller that passes cannot make a later sample index
    /// out of range. (That every number is finite is the caller's check.) Errors name
    /// the part.
    pub fn validate_state(&self, n_units: usize, time: f64) -> Result<()> {
        let p = &self.params;
        p.validate()?;
        p.recruitment.validate(n_units)?;
        let same = |ok: bool, part: &str| {
            error::state_check(ok, part, || {
                format!("the parameters of `{part}` differ from the controller's")
            })
        };
        same(self.recruitment.params() == &p.recruitment, "recruitment")?;
        same(
            self.controller.params() == &p.controller
                && self.controller.period() == p.control_period,
            "controller",
        )?;
        self.recruitment.validate_state(n_units)?;
        if self.commands.len() != n_units {
            return Err(ModelError::WrongLength {
                name: "state.commands".to_string(),
                expected: n_units,
                got: self.commands.len(),
            });
        }
        for (u, &c) in self.commands.iter().enumerate() {
            error::state_check(
                c.abs() <= VALVE_COMMAND_LIMIT,
                &format!("state.commands[{u}]"),
                || format!("{c} V lies outside the valve's +-{VALVE_COMMAND_LIMIT} V"),
            )?;
        }
        let period = p.control_period;
        let due = self.next_sample_time();
        error::state_check(
            time >= 0.0 && (due - time).abs() <= 2.0 * period,
            "next_sample",
            || {
                format!(
                    "sample {} (t = {due} s) is not due at t = {time} s",
                    self.next_sample
                )
            },
        )
    }

    /// Parameters.
    pub fn params(&self) -> &RecruitmentControllerParams {
        &self.params
    }

    /// The recruitment state machine.
    pub fn recruitment(&self) -> &RecruitmentMachine {
        &self.recruitment
    }

    /// The angle controller.
    pub fn controller(&self) -> &Controller {
        &self.controller
    }

    /// Mutable access to the angle controller (e.g. to preset its integral).
    pub fn controller_mut(&mut self) -> &mut Controller {
        &mut self.controller
    }

    /// Time of the next sample `k T`, s.
    pub fn next_sample_time(&self) -> f64 {
        self.next_sample as f64 * self.params.control_period
    }

    /// Valve commands of the latest sample (held until the next), V.
    pub fn commands(&self) -> &[f64] {
        &self.commands
    }

    /// Desired angle and rate at the latest sample.
    pub fn reference(&self) -> ReferenceSample {
        self.reference
    }

    /// Output of the angle controller at the latest sample.
    pub fn last_output(&self) -> ControlOutput {
        self.controller.last_output()
    }

    /// Number of recruitment shifts so far.
    pub fn shift_count(&self) -> usize {
        self.shift_count
    }

    /// Recruitment shifts since the last call (for logging).
    pub fn take_shift_events(&mut self) -> Vec<ShiftEvent> {
        std::mem::take(&mut self.shift_events)
    }

    /// Replaces the angle controller (new architecture or gains), keeping the error
    /// integral if `keep_integral`.
    pub fn set_controller(&mut self, params: ControllerParams, keep_integral: bool) -> Result<()> {
        let integral = self.controller.integral();
        let mut c = Controller::with_options(
            params.clone(),
            self.params.control_period,
            self.params.control_options,
        )?;
        if keep_integral {
            c.set_integral(integral)?;
        }
        self.controller = c;
        self.params.controller = params;
        Ok(())
    }

    /// Replaces the reference trajectory (takes effect at the next sample).
    pub fn set_reference(&mut self, reference: ReferenceParams) -> Result<()> {
        reference.validate()?;
        self.params.reference = reference;
        Ok(())
    }

    fn check(&self, m: &Measurements) -> Result<()> {
        let n = self.recruitment.unit_count();
        if m.unit_pressures.len() != n {
            return Err(ModelError::WrongLength {
                name: "unit_pressures".to_string(),
                expected: n,
                got: m.unit_pressures.len(),
            });
        }
        error::finite("angle", m.angle)?;
        error::finite_slice("unit_pressures", m.unit_pressures, n)?;
        error::finite("supply_pressure", m.supply_pressure)?;
        error::finite("reference_angle", m.external_reference.angle)?;
        error::finite("reference_rate", m.external_reference.rate)?;
        Ok(())
    }

    /// The recruitment machine's part of a sample: the level from the measured
    /// pressures; returns the sample time. The thresholds are fractions of a supply
    /// pressure, so while the measured one is not positive (no supply yet, or an
    /// importer's unset input) the level is held.
    fn update_level(&mut self, m: &Measurements) -> Result<f64> {
        self.check(m)?;
        let t = self.next_sample_time();
        let ps_thresholds = match self.params.threshold_pressure {
            ThresholdPressure::Measured => m.supply_pressure,
            ThresholdPressure::Fixed(p) => p,
        };
        if ps_thresholds > 0.0
            && let Some(ev) = self
                .recruitment
                .update(t, m.unit_pressures, ps_thresholds)?
        {
            self.shift_count += 1;
            self.shift_events.push(ev);
        }
        Ok(t)
    }

    /// One sample at the next sample instant: level, reference, controller, commands.
    pub fn sample(&mut self, m: &Measurements) -> Result<()> {
        if self.controller.mpc().is_some() {
            return self.mpc_sample(m);
        }
        let t = self.update_level(m)?;
        self.reference = self.params.reference.sample(t, m.external_reference);
        let level = self.recruitment.level();
        let p = m.unit_pressures;
        let ps = m.supply_pressure;
        let inputs = ControlInputs {
            reference: self.reference,
            angle: m.angle,
            pressure: self.recruitment.effective_pressure(p),
            gain_index: self.recruitment.gain_index(),
            active_fibers: level * self.params.fibers_per_unit,
            pressure_saturated: ps > 0.0
                && p[..level]
                    .iter()
                    .any(|&pu| pu >= PRESSURE_SATURATION_FRACTION * ps),
        };
        let out = self.controller.sample(&inputs);
        let ps_thresholds = match self.params.threshold_pressure {
            ThresholdPressure::Measured => ps,
            ThresholdPressure::Fixed(p) => p,
        };
        self.recruitment.valve_commands_with_prefill(
            out.command,
            p,
            ps_thresholds,
            VALVE_COMMAND_LIMIT,
            &mut self.commands,
        )?;
        self.next_sample += 1;
        Ok(())
    }

    /// One sample of the MPC (`crate::control::mpc`) at the next sample instant: it
    /// reads every unit's pressure and the reference over its horizon, chooses the
    /// level (the state machine follows it, [`RecruitmentMachine::command_level`]) and
    /// writes every valve command.
    fn mpc_sample(&mut self, m: &Measurements) -> Result<()> {
        self.check(m)?;
        let t = self.next_sample_time();
        self.reference = self.params.reference.sample(t, m.external_reference);
        let levels = self.recruitment.level_range();
        let Some(mpc) = self.controller.mpc_mut() else {
            return Ok(());
        };
        let (steps, dt) = (mpc.params().steps, mpc.params().step());
        self.preview.clear();
        for k in 0..=steps {
            self.preview.push(
                self.params
                    .reference
                    .sample(t + k as f64 * dt, m.external_reference),
            );
        }
        let out = mpc.sample(
            &MpcInputs {
                time: t,
                angle: m.angle,
                unit_pressures: m.unit_pressures,
                supply_pressure: m.supply_pressure,
                preview: &self.preview,
                levels,
            },
            &mut self.commands,
        )?;
        let p_eff = self.recruitment.effective_pressure(m.unit_pressures);
        if let Some(ev) = self
            .recruitment
            .command_level(t, out.level, p_eff, m.supply_pressure)?
        {
            self.shift_count += 1;
            self.shift_events.push(ev);
        }
        self.controller.set_last_output(ControlOutput {
            command: out.command,
            feedforward: 0.0,
            feedback: out.command,
            pressure_reference: 0.0,
            error: self.reference.angle - m.angle,
        });
        self.next_sample += 1;
        Ok(())
    }

    /// A sample of the state machine alone (the level as an observer of a plant driven
    /// by another controller): no reference, no control law, commands unchanged.
    pub fn sample_level(&mut self, m: &Measurements) -> Result<()> {
        self.update_level(m)?;
        self.next_sample += 1;
        Ok(())
    }

    /// Passes the next sample instant without sampling (the level and commands come
    /// from outside).
    pub fn skip_sample(&mut self) -> Result<()> {
        self.next_sample += 1;
        Ok(())
    }
}
