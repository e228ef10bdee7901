//! The bundle model behind one FMU instance ([`HydraulicMuscleBundle`]): parameters,
//! held inputs, the `hydromuscle_models::system::System` (built at initialisation) and
//! its latest outputs, and its implementation of the glue's [`FmuModel`]: reading and
//! writing variables through the table's [`Access`] keys, building the `System`, and
//! stepping it.

use std::sync::OnceLock;

use hydromuscle_models::error::{self, ModelError, Result};
use hydromuscle_models::physics::valve::VENT_COMMAND;
use hydromuscle_models::recruitment::ShiftEvent;
use hydromuscle_models::system::{CommandSource, ExternalInputs, System, SystemOutputs};
use hydromuscle_models::window_metrics::WindowMetrics;
use serde::{Deserialize, Serialize};

use crate::bundle::access::{Input, Metric, Output};
use crate::bundle::config::{
    DEFAULT_EXPERIMENT, MAX_FIBERS, MAX_STEP, MAX_UNITS, MODEL_DESCRIPTION, MODEL_NAME,
};
use crate::bundle::names::fmu_error;
use crate::bundle::params::Access;
use crate::bundle::params::FmuParams;
use crate::bundle::units::UNITS;
use crate::bundle::variables::{REFERENCE_OUTPUTS, rows};
use crate::model::{DefaultExperiment, FmuModel};
use crate::variables::{Value, VariableTable};

/// The model behind one FMU instance: parameters, held inputs, the `System` (built at
/// initialisation) and its latest outputs.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct HydraulicMuscleBundle {
    params: FmuParams,
    angle: f64,
    rate: f64,
    reference_angle: f64,
    reference_rate: f64,
    chords: Vec<f64>,
    chord_rates: Vec<f64>,
    /// Valve commands from an external controller (`controller.mode` = 3), V.
    valve_commands: Vec<f64>,
    /// Recruitment level from an external controller.
    level_input: i32,
    system: Option<System>,
    outputs: SystemOutputs,
    /// The study metrics over the `metrics.*` window, sampled after every step.
    metrics: WindowMetrics,
    params_dirty: bool,
    inputs_dirty: bool,
    outputs_stale: bool,
}

impl Default for HydraulicMuscleBundle {
    fn default() -> Self {
        Self::new()
    }
}

impl HydraulicMuscleBundle {
    /// A model with the default parameters and inputs at their start values.
    pub fn new() -> Self {
        let params = FmuParams::default();
        Self {
            angle: params.arm.initial_angle,
            rate: 0.0,
            reference_angle: params.arm.initial_angle,
            reference_rate: 0.0,
            chords: vec![params.geometry.l0; MAX_FIBERS],
            chord_rates: vec![0.0; MAX_FIBERS],
            valve_commands: vec![VENT_COMMAND; MAX_UNITS],
            level_input: 1,
            params,
            system: None,
            outputs: SystemOutputs::default(),
            metrics: WindowMetrics::default(),
            params_dirty: true,
            inputs_dirty: true,
            outputs_stale: false,
        }
    }

    /// The parameters.
    pub fn params(&self) -> &FmuParams {
        &self.params
    }

    /// The system, once initialised.
    pub fn system(&self) -> Option<&System> {
        self.system.as_ref()
    }

    /// Whether the fibers' chords are the `fiber[k].chord_input` inputs (external plant
    /// with external chords) rather than derived from the arm angle.
    fn chords_are_inputs(&self) -> bool {
        self.params.plant.chords_are_inputs()
    }

    /// A metric over the window (0, or -1 for an undefined settle time, without one).
    fn metric(&self, m: Metric) -> Value {
        let w = &self.metrics;
        let count = |n: u64| Value::Integer(n.min(i32::MAX as u64) as i32);
        let (lag, upshifts, unfinished) = w.upshift_lag();
        match m {
            Metric::Samples => count(w.samples()),
            Metric::Shifts => count(w.shifts() as u64),
            Metric::Upshifts => count(upshifts),
            Metric::UnfinishedUpshifts => count(unfinished),
            Metric::PositiveWork => Value::Real(w.positive_work()),
            Metric::SupplyEnergy => Value::Real(w.supply_energy()),
            Metric::RmsError => Value::Real(w.rms_error()),
            Metric::PeakPressure => Value::Real(w.peak_pressure()),
            Metric::UpshiftLag => Value::Real(lag),
            Metric::SettleTime => Value::Real(
                self.system
                    .as_ref()
                    .and_then(|s| w.settle_time(&s.params().reference))
                    .unwrap_or(-1.0),
            ),
        }
    }

    fn apply_inputs(&mut self) -> Result<()> {
        let ext = self.chords_are_inputs();
        let Some(s) = self.system.as_mut() else {
            return Ok(());
        };
        let n = s.bundle().fiber_count();
        s.set_inputs(&ExternalInputs {
            angle: self.angle,
            angular_rate: self.rate,
            chords: if ext { &self.chords[..n] } else { &[] },
            chord_rates: if ext { &self.chord_rates[..n] } else { &[] },
            reference_angle: self.reference_angle,
            reference_rate: self.reference_rate,
        })
        .map_err(|e| fmu_error(e, ext))?;
        if let CommandSource::External { external_level } = s.params().commands {
            let nu = s.bundle().unit_count();
            s.set_valve_commands(&self.valve_commands[..nu])
                .map_err(|e| fmu_error(e, ext))?;
            if external_level {
                s.set_recruitment_level(self.level_input as usize)
                    .map_err(|e| fmu_error(e, ext))?;
            }
        }
        self.inputs_dirty = false;
        Ok(())
    }
}

impl FmuModel for HydraulicMuscleBundle {
    type Access = Access;
    type Error = ModelError;

    const MODEL_NAME: &'static str = MODEL_NAME;
    const DESCRIPTION: &'static str = MODEL_DESCRIPTION;
    const DEFAULT_EXPERIMENT: DefaultExperiment = DEFAULT_EXPERIMENT;
    const EVENTS: &'static str = "recruitment-level shifts";
    const DOCUMENTATION_HTML: &'static str = include_str!("documentation.html");
    const REFERENCE_OUTPUTS: &'static [&'static str] = REFERENCE_OUTPUTS;
    const MIN_STEP: f64 = hydromuscle_models::system::MIN_STEP;
    const MAX_STEP: f64 = MAX_STEP;

    /// The variable table (built once; immutable); parameters and inputs start at a fresh
    /// model's values.
    fn table() -> &'static VariableTable<Access> {
        static TABLE: OnceLock<VariableTable<Access>> = OnceLock::new();
        TABLE.get_or_init(|| {
            let fresh = Self::new();
            VariableTable::new(UNITS, rows(), |a| fresh.get(a))
        })
    }

    /// Reads a variable.
    fn get(&self, a: Access) -> Value {
        let o = &self.outputs;
        let at = |v: &Vec<f64>, i: usize| v.get(i).copied().unwrap_or(0.0);
        match a {
            Access::Time => Value::Real(o.time),
            Access::Param(f) => f.get(&self.params),
            Access::LevelGain(g, i) => Value::Real(self.params.level_gains.gain(g, i)),
            Access::In(Input::Level) => Value::Integer(self.level_input),
            Access::In(i) => Value::Real(match i {
                Input::Angle => self.angle,
                Input::Rate => self.rate,
                Input::ReferenceAngle => self.reference_angle,
                Input::ReferenceRate => self.reference_rate,
                Input::Chord(k) => self.chords[k],
                Input::ChordRate(k) => self.chord_rates[k],
                Input::ValveCommand(u) => self.valve_commands[u],
                Input::Level => unreachable!("handled above"),
            }),
            Access::Out(out) => match out {
                Output::Level => Value::Integer(o.recruitment_level as i32),
                Output::Shifts => Value::Integer(o.shift_count as i32),
                Output::Slack(i) => Value::Boolean(o.fiber_slack.get(i).copied().unwrap_or(false)),
                Output::Metric(m) => self.metric(m),
                _ => Value::Real(match out {
                    Output::Angle => o.angle,
                    Output::Rate => o.angular_rate,
                    Output::ReferenceAngle => o.reference_angle,
                    Output::ReferenceRate => o.reference_rate,
                    Output::Tension(i) => at(&o.fiber_tension, i),
                    Output::OwnLength(i) => at(&o.fiber_own_length, i),
                    Output::Chord(i) => at(&o.fiber_chord, i),
                    Output::Pressure(u) => at(&o.unit_pressure, u),
                    Output::Command(u) => at(&o.valve_command, u),
                    Output::Spool(u) => at(&o.spool_position, u),
                    Output::UnitFlow(u) => at(&o.unit_flow, u),
                    Output::TotalTension => o.total_tension,
                    Output::SupplyPressure => o.supply_pressure,
                    Output::SupplyFlow => o.supply_flow,
                    Output::FluidPower => o.fluid_power,
                    Output::MechanicalPower => o.mechanical_power,
                    Output::PositiveWork => o.positive_mechanical_work,
                    Output::SupplyEnergy => o.supply_energy,
                    Output::Efficiency => {
                        if o.supply_energy > 0.0 {
                            o.positive_mechanical_work / o.supply_energy
                        } else {
                            0.0
                        }
                    }
                    Output::ThrottlingLoss => o.ledger.throttling_loss,
                    Output::UnitReliefLoss => o.ledger.unit_relief_loss,
                    Output::TransductionLoss => o.ledger.transduction_loss,
                    Output::StoredEnergy => o.ledger.stored_energy,
                    Output::ControlCommand => o.control.command,
                    Output::ControlFeedforward => o.control.feedforward,
                    Output::PressureReference => o.control.pressure_reference,
                    Output::ControlError => o.control.error,
                    Output::Level | Output::Shifts | Output::Slack(_) | Output::Metric(_) => {
                        unreachable!("handled above")
                    }
                }),
            },
        }
    }

    /// Writes a variable (the instance has checked causality, variability, type,
    /// finiteness and range). With `running`, tunable parameters take effect in the
    /// running system at once.
    fn set(&mut self, a: Access, v: Value, running: bool) -> Result<()> {
        match (a, v) {
            (Access::Param(f), v) if f.set(&mut self.params, v) => {
                self.params_dirty = true;
            }
            (Access::LevelGain(g, i), Value::Real(x)) => {
                *self.params.level_gains.gain_mut(g, i) = x;
                self.params_dirty = true;
            }
            (Access::In(Input::Level), Value::Integer(x)) => {
                self.level_input = x;
                self.inputs_dirty = true;
                return Ok(());
            }
            (Access::In(i), Value::Real(x)) => {
                match i {
                    Input::Angle => self.angle = x,
                    Input::Rate => self.rate = x,
                    Input::ReferenceAngle => self.reference_angle = x,
                    Input::ReferenceRate => self.reference_rate = x,
                    Input::Chord(k) => self.chords[k] = x,
                    Input::ChordRate(k) => self.chord_rates[k] = x,
                    Input::ValveCommand(u) => self.valve_commands[u] = x,
                    Input::Level => {
                        let e = error::out_of_range("recruitment_level", x, "is an integer");
                        return Err(fmu_error(e, self.chords_are_inputs()));
                    }
                }
                self.inputs_dirty = true;
                return Ok(());
            }
            _ => {
                return Err(error::out_of_range(
                    "value",
                    0.0,
                    "type does not match the variable",
                ));
            }
        }
        if running {
            // Only tunable parameters reach here while stepping: reference and gains.
            let ext = self.chords_are_inputs();
            let p = &self.params;
            if let Some(s) = self.system.as_mut() {
                s.set_reference(p.reference())
                    .map_err(|e| fmu_error(e, ext))?;
                let c = p
                    .controller(&s.params().recruitment)
                    .map_err(|e| fmu_error(e, ext))?;
                s.set_controller(c, true).map_err(|e| fmu_error(e, ext))?;
            }
            self.params_dirty = false;
        }
        Ok(())
    }

    /// Builds the `System` from the parameters (errors name the parameter) and applies
    /// the inputs.
    fn initialize(&mut self) -> Result<()> {
        let ext = self.chords_are_inputs();
        let sp = self.params.system_params().map_err(|e| fmu_error(e, ext))?;
        let window = self
            .params
            .metrics
            .window()
            .map_err(|e| fmu_error(e, ext))?;
        self.system = Some(System::new(sp).map_err(|e| fmu_error(e, ext))?);
        self.metrics = WindowMetrics::new(window);
        self.params_dirty = false;
        self.apply_inputs()?;
        let s = self.system.as_ref().expect("just built");
        s.outputs_into(&mut self.outputs);
        self.outputs_stale = false;
        Ok(())
    }

    /// Makes the outputs current: in initialisation mode the system is (re)built from
    /// the parameters set so far.
    fn ensure_outputs(&mut self) -> Result<()> {
        if self.system.is_none() || self.params_dirty {
            self.initialize()?;
        } else if self.inputs_dirty || self.outputs_stale {
            if self.inputs_dirty {
                self.apply_inputs()?;
            }
            let s = self.system.as_ref().expect("built");
            s.outputs_into(&mut self.outputs);
            self.outputs_stale = false;
        }
        Ok(())
    }

    /// One line describing the configuration (logged at initialisation).
    fn describe_configuration(&self) -> String {
        let p = &self.params;
        let s = |m: i32, names: &[&str]| names.get(m as usize).copied().unwrap_or("?").to_string();
        format!(
            "{} units x {} fibers, {}, plant {}, P_S = {} Pa, load {} kg",
            p.geometry.units,
            p.geometry.fibers_per_unit,
            p.describe_modes(),
            s(p.plant.mode, &["external", "built-in arm"]),
            p.supply.pressure,
            p.arm.load_mass
        )
    }

    /// Checks a deserialized model: one chord and chord rate input per fiber variable,
    /// and the system (if built) made from these parameters and consistent
    /// ([`System::validate_state`]); with the parameters current (the system built from
    /// them, as after initialisation), the checks of initialisation on them too. (The
    /// glue has checked that every number is finite and, after this, that every parameter
    /// and input lies in its declared range.) Errors name the part.
    fn validate_state(&self) -> Result<()> {
        let ext = self.chords_are_inputs();
        for (name, len) in [
            ("chord_inputs", self.chords.len()),
            ("chord_rate_inputs", self.chord_rates.len()),
        ] {
            if len != MAX_FIBERS {
                return Err(ModelError::WrongLength {
                    name: name.to_string(),
                    expected: MAX_FIBERS,
                    got: len,
                });
            }
        }
        let Some(system) = &self.system else {
            return Ok(());
        };
        system.validate_state().map_err(|e| fmu_error(e, ext))?;
        if !self.params_dirty {
            let sp = self.params.system_params().map_err(|e| fmu_error(e, ext))?;
            error::state_check(system.params() == &sp, "system", || {
                "the system was not built from the state's parameters".to_string()
            })?;
        }
        let (n_units, n_fibers) = (system.bundle().unit_count(), system.bundle().fiber_count());
        self.metrics
            .validate(n_units)
            .map_err(|reason| ModelError::InvalidState {
                name: "metrics".to_string(),
                reason,
            })?;
        let o = &self.outputs;
        error::state_check(
            o.fiber_tension.len() == n_fibers
                && o.fiber_own_length.len() == n_fibers
                && o.fiber_chord.len() == n_fibers
                && o.fiber_slack.len() == n_fibers
                && o.unit_pressure.len() == n_units
                && o.valve_command.len() == n_units
                && o.spool_position.len() == n_units
                && o.unit_flow.len() == n_units,
            "outputs",
            || "the outputs do not match the system's units and fibers".to_string(),
        )
    }

    /// The controller period (`controller.period`): a longer communication step runs as
    /// whole periods (fmu/README.md, "Internal step").
    fn internal_step(&self) -> Option<f64> {
        Some(self.params.controller.period)
    }

    /// Advances by `h`; returns event messages (recruitment shifts).
    fn advance(&mut self, h: f64) -> Result<Vec<String>> {
        if self.system.is_none() {
            self.initialize()?;
        }
        if self.inputs_dirty {
            self.apply_inputs()?;
        }
        let ext = self.chords_are_inputs();
        let s = self.system.as_mut().expect("initialised");
        s.advance(h).map_err(|e| fmu_error(e, ext))?;
        self.metrics.sample(s, h);
        // Outputs are copied out lazily, on the next get: a master that reads only a few
        // variables every step does not pay for all of them.
        self.outputs_stale = true;
        Ok(s.take_shift_events().iter().map(shift_message).collect())
    }
}

/// The `logEvents` message of a recruitment shift (the bundle's and the controller's).
pub fn shift_message(e: &ShiftEvent) -> String {
    format!(
        "recruitment shift RL{} -> RL{} at t = {:.4} s (effective pressure {:.0} Pa, supply {:.0} Pa)",
        e.from, e.to, e.time, e.effective_pressure, e.supply_pressure
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::Causality;

    #[test]
    fn the_table_is_sound_and_every_variable_reads_its_declared_type() {
        let t = HydraulicMuscleBundle::table();
        assert_eq!(t.problems(), Vec::<String>::new());
        let fresh = HydraulicMuscleBundle::new();
        for v in t.variables() {
            assert!(
                fresh.get(v.access).is_of(v.ty),
                "{}: {:?} read as {:?}",
                v.name,
                v.ty,
                fresh.get(v.access)
            );
            if v.settable() {
                assert_eq!(v.start, Some(fresh.get(v.access)), "{}", v.name);
            }
        }
        assert_eq!(t.variables()[0].causality, Causality::Independent);
    }
}
