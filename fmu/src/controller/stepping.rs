//! The controller behind one `RecruitmentController` instance ([`RecruitmentController`]):
//! the bundle archive's parameter set (the shared part is settable), the held
//! measurements, the models' recruitment controller (built at initialisation) and its
//! implementation of the glue's [`FmuModel`].
//!
//! Timing: the controller samples at `t_k = k T` with the measurements held since the
//! inputs were last set; a step `t -> t + h` takes every sample instant the bundle
//! archive's system would take in it (`hydromuscle_models::system`: the instants in
//! `[t, t + h)`, except one closer than its 10 us minimum step to `t + h`, taken at the
//! start of the next step), so the commands over a step are the ones the single archive
//! holds over it.

use std::sync::OnceLock;

use hydromuscle_models::control::ReferenceSample;
use hydromuscle_models::error::{self, ModelError, Result};
use hydromuscle_models::recruitment_controller::{self as rc, Measurements};
use hydromuscle_models::system::MIN_STEP;
use serde::{Deserialize, Serialize};

use crate::bundle::config::MAX_UNITS;
use crate::bundle::names::renamed;
use crate::bundle::stepping::shift_message;
use crate::bundle::units::UNITS;
use crate::bundle::{Access, FmuParams};
use crate::controller::variables::{ControllerAccess, ControllerInput, ControllerOutput, rows};
use crate::controller::{DEFAULT_EXPERIMENT, MODEL_DESCRIPTION, MODEL_NAME};
use crate::model::{DefaultExperiment, FmuModel};
use crate::variables::{Causality, Value, VariableTable};

/// The model behind one `RecruitmentController` instance.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RecruitmentController {
    params: FmuParams,
    angle: f64,
    reference_angle: f64,
    reference_rate: f64,
    pressures: Vec<f64>,
    supply_pressure: f64,
    control: Option<rc::RecruitmentController>,
    time: f64,
    params_dirty: bool,
}

impl Default for RecruitmentController {
    fn default() -> Self {
        let params = FmuParams::default();
        Self {
            angle: params.arm.initial_angle,
            reference_angle: params.arm.initial_angle,
            reference_rate: 0.0,
            pressures: vec![0.0; MAX_UNITS],
            supply_pressure: params.supply.pressure,
            params,
            control: None,
            time: 0.0,
            params_dirty: true,
        }
    }
}

impl RecruitmentController {
    /// The models' recruitment controller, once initialised.
    pub fn control(&self) -> Option<&rc::RecruitmentController> {
        self.control.as_ref()
    }

    /// The models' controller from the parameters.
    fn build_control(&mut self) -> Result<()> {
        let sp = self.params.system_params()?;
        sp.validate()?;
        let initial = ReferenceSample {
            angle: sp.arm.initial_angle,
            rate: 0.0,
        };
        let n_units = sp.bundle.units;
        self.control = Some(rc::RecruitmentController::new(
            sp.recruitment_controller(),
            n_units,
            initial,
        )?);
        self.time = 0.0;
        self.params_dirty = false;
        Ok(())
    }

    fn measurements(&self, n_units: usize) -> Measurements<'_> {
        Measurements {
            angle: self.angle,
            unit_pressures: &self.pressures[..n_units],
            supply_pressure: self.supply_pressure,
            external_reference: ReferenceSample {
                angle: self.reference_angle,
                rate: self.reference_rate,
            },
        }
    }
}

/// Names the FMI input of a measurement the models' controller refused (the input rows
/// name the models' measurements they stand for).
fn rename_input(e: ModelError) -> ModelError {
    match e {
        ModelError::NotFinite { name, value } => ModelError::NotFinite {
            name: RecruitmentController::table()
                .fmi_name(&name, false)
                .filter(|(v, _)| v.causality == Causality::Input)
                .map_or(name, |(_, shown)| shown),
            value,
        },
        other => other,
    }
}

impl FmuModel for RecruitmentController {
    type Access = ControllerAccess;
    type Error = ModelError;

    const MODEL_NAME: &'static str = MODEL_NAME;
    const DESCRIPTION: &'static str = MODEL_DESCRIPTION;
    const DEFAULT_EXPERIMENT: DefaultExperiment = DEFAULT_EXPERIMENT;
    const EVENTS: &'static str = "recruitment-level shifts";
    const MAX_STEP: f64 = crate::bundle::config::MAX_STEP;
    const DOCUMENTATION_HTML: &'static str = include_str!("documentation.html");
    const REFERENCE_OUTPUTS: &'static [&'static str] = &[
        "reference.angle",
        "reference.rate",
        "recruitment.level",
        "unit[1].valve_command",
        "unit[2].valve_command",
        "unit[3].valve_command",
        "control.command",
        "control.error",
    ];

    fn table() -> &'static VariableTable<ControllerAccess> {
        static TABLE: OnceLock<VariableTable<ControllerAccess>> = OnceLock::new();
        TABLE.get_or_init(|| {
            let fresh = Self::default();
            VariableTable::new(UNITS, rows(), |a| fresh.get(a))
        })
    }

    fn get(&self, a: ControllerAccess) -> Value {
        match a {
            ControllerAccess::Time => Value::Real(self.time),
            ControllerAccess::Param(p) => match p {
                Access::Param(f) => f.get(&self.params),
                Access::LevelGain(g, i) => Value::Real(self.params.level_gains.gain(g, i)),
                _ => Value::Real(0.0),
            },
            ControllerAccess::In(i) => Value::Real(match i {
                ControllerInput::Angle => self.angle,
                ControllerInput::ReferenceAngle => self.reference_angle,
                ControllerInput::ReferenceRate => self.reference_rate,
                ControllerInput::Pressure(u) => self.pressures[u],
                ControllerInput::SupplyPressure => self.supply_pressure,
            }),
            ControllerAccess::Out(o) => {
                let Some(c) = self.control.as_ref() else {
                    return match o {
                        ControllerOutput::Level | ControllerOutput::Shifts => Value::Integer(0),
                        _ => Value::Real(0.0),
                    };
                };
                let last = c.last_output();
                match o {
                    ControllerOutput::Level => Value::Integer(c.recruitment().level() as i32),
                    ControllerOutput::Shifts => Value::Integer(c.shift_count() as i32),
                    ControllerOutput::Command(u) => {
                        Value::Real(c.commands().get(u).copied().unwrap_or(0.0))
                    }
                    ControllerOutput::ReferenceAngle => Value::Real(c.reference().angle),
                    ControllerOutput::ReferenceRate => Value::Real(c.reference().rate),
                    ControllerOutput::ControlCommand => Value::Real(last.command),
                    ControllerOutput::Feedforward => Value::Real(last.feedforward),
                    ControllerOutput::PressureReference => Value::Real(last.pressure_reference),
                    ControllerOutput::Error => Value::Real(last.error),
                }
            }
        }
    }

    fn set(&mut self, a: ControllerAccess, v: Value, running: bool) -> Result<()> {
        match (a, v) {
            (ControllerAccess::In(i), Value::Real(x)) => {
                match i {
                    ControllerInput::Angle => self.angle = x,
                    ControllerInput::ReferenceAngle => self.reference_angle = x,
                    ControllerInput::ReferenceRate => self.reference_rate = x,
                    ControllerInput::Pressure(u) => self.pressures[u] = x,
                    ControllerInput::SupplyPressure => self.supply_pressure = x,
                }
                return Ok(());
            }
            (ControllerAccess::Param(p), v) => {
                match (p, v) {
                    (Access::Param(f), v) if f.set(&mut self.params, v) => {}
                    (Access::LevelGain(g, i), Value::Real(x)) => {
                        *self.params.level_gains.gain_mut(g, i) = x
                    }
                    _ => {
                        return Err(error::out_of_range(
                            "value",
                            0.0,
                            "type does not match the variable",
                        ));
                    }
                }
                self.params_dirty = true;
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
            let p = self.params.clone();
            if let Some(c) = self.control.as_mut() {
                c.set_reference(p.reference())?;
                let law = p.controller(&c.params().recruitment)?;
                c.set_controller(law, true)?;
            }
            self.params_dirty = false;
        }
        Ok(())
    }

    /// Builds the controller from the parameters; an error names the variable the user
    /// set (the rows name the models' values they stand for).
    fn initialize(&mut self) -> Result<()> {
        self.build_control().map_err(|e| {
            renamed(e, |name| {
                Self::table()
                    .fmi_name(&name, false)
                    .map_or(name.clone(), |(_, shown)| shown)
            })
        })
    }

    fn ensure_outputs(&mut self) -> Result<()> {
        if self.control.is_none() || self.params_dirty {
            self.initialize()?;
        }
        Ok(())
    }

    fn advance(&mut self, h: f64) -> Result<Vec<String>> {
        if self.control.is_none() {
            self.initialize()?;
        }
        let (t, t_end) = (self.time, self.time + h);
        let mut c = self.control.take().expect("initialised");
        let n = c.recruitment().unit_count();
        let r = (|| {
            loop {
                let ts = c.next_sample_time();
                if !(ts <= t + 0.999 * MIN_STEP || t_end - ts >= MIN_STEP) {
                    return Ok(());
                }
                c.sample(&self.measurements(n)).map_err(rename_input)?;
            }
        })();
        let events = c.take_shift_events();
        self.control = Some(c);
        r?;
        self.time = t_end;
        Ok(events.iter().map(shift_message).collect())
    }

    /// Checks a deserialized controller: one pressure input per unit variable, a time
    /// not negative, and the models' controller (if built) valid for its units at this
    /// time ([`rc::RecruitmentController::validate_state`]: its next sample due) and,
    /// while the parameters are current, made from them. (The glue has checked that every
    /// number is finite and, after this, that every parameter and input lies in its
    /// declared range.) Errors name the part.
    fn validate_state(&self) -> Result<()> {
        if self.pressures.len() != MAX_UNITS {
            return Err(ModelError::WrongLength {
                name: "pressure_inputs".to_string(),
                expected: MAX_UNITS,
                got: self.pressures.len(),
            });
        }
        error::state_check(self.time >= 0.0, "time", || {
            format!("{} s must be >= 0", self.time)
        })?;
        let Some(c) = &self.control else {
            return Ok(());
        };
        let n_units = c.recruitment().unit_count();
        error::state_check((1..=MAX_UNITS).contains(&n_units), "control.units", || {
            format!("{n_units} units must lie in 1..={MAX_UNITS}")
        })?;
        c.validate_state(n_units, self.time)?;
        if !self.params_dirty {
            let sp = self.params.system_params()?;
            error::state_check(
                c.params() == &sp.recruitment_controller() && n_units == sp.bundle.units,
                "control",
                || "the controller was not built from the state's parameters".to_string(),
            )?;
        }
        Ok(())
    }

    fn describe_configuration(&self) -> String {
        let p = &self.params;
        format!(
            "{} units x {} fibers, {}, period {} s",
            p.geometry.units,
            p.geometry.fibers_per_unit,
            p.describe_modes(),
            p.controller.period
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_is_sound_and_shares_the_bundles_parameters() {
        let t = RecruitmentController::table();
        assert_eq!(t.problems(), Vec::<String>::new());
        let b = crate::bundle::HydraulicMuscleBundle::table();
        for v in t.variables().iter().filter(|v| v.settable()) {
            if let Some(bv) = b.by_name(&v.name)
                && bv.causality == crate::variables::Causality::Parameter
            {
                assert_eq!(v.start, bv.start, "{}", v.name);
                assert_eq!(v.variability, bv.variability, "{}", v.name);
            }
        }
        assert!(t.by_name("controller.level[6].inner.kp").is_some());
        assert!(t.by_name("recruitment.external_level").is_none());
        assert_eq!(t.by_name("controller.mode").unwrap().max, Some(2.0));
    }
}
