//! The arm model behind one `MuscleArm` instance ([`MuscleArm`]): its parameters
//! (`ArmFmuParams`), the held tension inputs, the `hydromuscle_models` arm (built at
//! initialisation) and its implementation of the glue's [`FmuModel`].

use std::sync::OnceLock;

use hydromuscle_models::error::{self, ModelError, Result};
use hydromuscle_models::physics::arm::Arm;
use serde::{Deserialize, Serialize};

use crate::arm::params::ArmFmuParams;
use crate::arm::variables::{ArmAccess, ArmInput, ArmOutput, rows};
use crate::arm::{DEFAULT_EXPERIMENT, DEFAULT_TENSION_FACTOR, MODEL_DESCRIPTION, MODEL_NAME};
use crate::bundle::config::MAX_FIBERS;
use crate::bundle::units::UNITS;
use crate::model::{DefaultExperiment, FmuModel};
use crate::variables::{Value, VariableTable};

/// Which stop the arm rests on (for the `logEvents` messages).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
enum Contact {
    Free,
    Lower,
    Upper,
}

/// The model behind one `MuscleArm` instance.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct MuscleArm {
    params: ArmFmuParams,
    tension: f64,
    fiber_tensions: Vec<f64>,
    arm: Option<Arm>,
    /// Tension applied over the latest step, N.
    applied: f64,
    mechanical_power: f64,
    positive_work: f64,
    contact: Contact,
    params_dirty: bool,
}

impl Default for MuscleArm {
    fn default() -> Self {
        let params = ArmFmuParams::default();
        let holding = params
            .arm_params()
            .map(|a| a.holding_tension())
            .unwrap_or(0.0);
        Self {
            params,
            tension: DEFAULT_TENSION_FACTOR * holding,
            fiber_tensions: vec![0.0; MAX_FIBERS],
            arm: None,
            applied: 0.0,
            mechanical_power: 0.0,
            positive_work: 0.0,
            contact: Contact::Free,
            params_dirty: true,
        }
    }
}

impl MuscleArm {
    /// The arm, once initialised.
    pub fn arm(&self) -> Option<&Arm> {
        self.arm.as_ref()
    }

    /// The tension the inputs ask for, N.
    fn input_tension(&self) -> f64 {
        if self.params.per_fiber {
            let n = (self.params.fibers.max(0) as usize).min(MAX_FIBERS);
            self.fiber_tensions[..n].iter().sum()
        } else {
            self.tension
        }
    }

    fn contact_of(a: &Arm) -> Contact {
        let p = a.params();
        if a.angle() <= p.lower_stop {
            Contact::Lower
        } else if a.angle() >= p.upper_stop {
            Contact::Upper
        } else {
            Contact::Free
        }
    }
}

impl FmuModel for MuscleArm {
    type Access = ArmAccess;
    type Error = ModelError;

    const MODEL_NAME: &'static str = MODEL_NAME;
    const DESCRIPTION: &'static str = MODEL_DESCRIPTION;
    const DEFAULT_EXPERIMENT: DefaultExperiment = DEFAULT_EXPERIMENT;
    const EVENTS: &'static str = "the arm reaching or leaving a hard stop";
    const MAX_STEP: f64 = crate::bundle::config::MAX_STEP;
    const DOCUMENTATION_HTML: &'static str = include_str!("documentation.html");
    const REFERENCE_OUTPUTS: &'static [&'static str] = &[
        "arm.angle",
        "arm.angular_rate",
        "yoke.stroke",
        "fiber[1].chord",
        "arm.tension",
        "arm.tendon_torque",
        "power.mechanical",
        "energy.positive_work",
        "energy.dissipated",
        "energy.mechanical",
    ];

    fn table() -> &'static VariableTable<ArmAccess> {
        static TABLE: OnceLock<VariableTable<ArmAccess>> = OnceLock::new();
        TABLE.get_or_init(|| {
            let fresh = Self::default();
            VariableTable::new(UNITS, rows(), |a| fresh.get(a))
        })
    }

    fn get(&self, a: ArmAccess) -> Value {
        let p = &self.params;
        let n = (p.fibers.max(0) as usize).min(MAX_FIBERS);
        match a {
            ArmAccess::Time => Value::Real(0.0),
            ArmAccess::Param(f) => f.get(p),
            ArmAccess::In(ArmInput::Tension) => Value::Real(self.tension),
            ArmAccess::In(ArmInput::FiberTension(i)) => Value::Real(self.fiber_tensions[i]),
            ArmAccess::Out(o) => {
                let Some(arm) = self.arm.as_ref() else {
                    return Value::Real(0.0);
                };
                let ap = arm.params();
                let (th, w) = (arm.angle(), arm.rate());
                Value::Real(match o {
                    ArmOutput::Angle => th,
                    ArmOutput::Rate => w,
                    ArmOutput::Stroke => arm.stroke(),
                    ArmOutput::StrokeRate => arm.stroke_rate(),
                    ArmOutput::Chord(i) if i < n => p.l0 - arm.stroke(),
                    ArmOutput::ChordRate(i) if i < n => -arm.stroke_rate(),
                    ArmOutput::Chord(_) | ArmOutput::ChordRate(_) => 0.0,
                    ArmOutput::Tension => self.applied,
                    ArmOutput::TendonTorque => ap.tendon_torque(self.applied, th),
                    ArmOutput::GravityTorque => ap.gravity_torque(th),
                    ArmOutput::HoldingTension => ap.holding_tension(),
                    ArmOutput::MechanicalPower => self.mechanical_power,
                    ArmOutput::PositiveWork => self.positive_work,
                    ArmOutput::TendonWork => arm.tendon_work(),
                    ArmOutput::Dissipated => arm.dissipated_energy(),
                    ArmOutput::MechanicalEnergy => arm.mechanical_energy(),
                })
            }
        }
    }

    fn set(&mut self, a: ArmAccess, v: Value, _running: bool) -> Result<()> {
        match (a, v) {
            (ArmAccess::Param(f), v) if f.set(&mut self.params, v) => {
                self.params_dirty = true;
            }
            (ArmAccess::In(ArmInput::Tension), Value::Real(x)) => self.tension = x,
            (ArmAccess::In(ArmInput::FiberTension(i)), Value::Real(x)) => {
                self.fiber_tensions[i] = x
            }
            _ => {
                return Err(hydromuscle_models::error::out_of_range(
                    "value",
                    0.0,
                    "type does not match the variable",
                ));
            }
        }
        Ok(())
    }

    fn initialize(&mut self) -> Result<()> {
        let arm = Arm::new(self.params.arm_params()?)?;
        self.contact = Self::contact_of(&arm);
        self.arm = Some(arm);
        self.applied = self.input_tension();
        self.params_dirty = false;
        Ok(())
    }

    fn ensure_outputs(&mut self) -> Result<()> {
        if self.arm.is_none() || self.params_dirty {
            self.initialize()?;
        }
        self.applied = self.input_tension();
        Ok(())
    }

    fn advance(&mut self, h: f64) -> Result<Vec<String>> {
        if self.arm.is_none() {
            self.initialize()?;
        }
        let f = self.input_tension();
        let arm = self.arm.as_mut().expect("initialised");
        let x0 = arm.stroke();
        arm.step(h, f)?;
        let work = f * (arm.stroke() - x0);
        self.applied = f;
        self.mechanical_power = work / h;
        if work > 0.0 {
            self.positive_work += work;
        }
        let contact = Self::contact_of(arm);
        let mut events = Vec::new();
        if contact != self.contact {
            let what = match contact {
                Contact::Free => "left the stop",
                Contact::Lower => "reached the lower stop",
                Contact::Upper => "reached the upper stop",
            };
            events.push(format!(
                "arm {what} at {:.2} deg (tension {f:.1} N)",
                arm.angle().to_degrees()
            ));
            self.contact = contact;
        }
        Ok(events)
    }

    /// Checks a deserialized arm: one tension input per fiber variable, and the arm (if
    /// built) valid ([`Arm::validate_state`]), made from these parameters (while they are
    /// current) and resting where its stop flag says. (The glue has checked that every
    /// number is finite and, after this, that every parameter and input lies in its
    /// declared range.) Errors name the part.
    fn validate_state(&self) -> Result<()> {
        if self.fiber_tensions.len() != MAX_FIBERS {
            return Err(ModelError::WrongLength {
                name: "fiber_tensions".to_string(),
                expected: MAX_FIBERS,
                got: self.fiber_tensions.len(),
            });
        }
        error::state_check(self.positive_work >= 0.0, "positive_work", || {
            format!("{} J of positive work must be >= 0", self.positive_work)
        })?;
        let Some(arm) = &self.arm else {
            return Ok(());
        };
        arm.validate_state()?;
        if !self.params_dirty {
            let ap = self.params.arm_params()?;
            error::state_check(arm.params() == &ap, "arm", || {
                "the arm was not built from the state's parameters".to_string()
            })?;
        }
        error::state_check(self.contact == Self::contact_of(arm), "contact", || {
            format!(
                "{:?} does not match the arm at {} rad",
                self.contact,
                arm.angle()
            )
        })
    }

    fn describe_configuration(&self) -> String {
        let p = &self.params;
        format!(
            "load {} kg at {} m, R = {} m, theta_0 = {:.2} deg, {} fibers of l0 = {} m, tension from {}",
            p.arm.load_mass,
            p.arm.load_distance,
            p.arm.lever_arm,
            p.arm.theta0.to_degrees(),
            p.fibers,
            p.l0,
            if p.per_fiber {
                "the per-fiber inputs"
            } else {
                "bundle.tension"
            }
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_is_sound_and_every_variable_reads_its_declared_type() {
        let t = MuscleArm::table();
        assert_eq!(t.problems(), Vec::<String>::new());
        let mut fresh = MuscleArm::default();
        fresh.ensure_outputs().unwrap();
        for v in t.variables() {
            assert!(fresh.get(v.access).is_of(v.ty), "{}", v.name);
        }
    }

    #[test]
    fn the_default_arm_is_the_bundle_archives_built_in_arm() {
        let built_in = crate::bundle::FmuParams::default()
            .system_params()
            .unwrap()
            .arm;
        assert_eq!(ArmFmuParams::default().arm_params().unwrap(), built_in);
    }
}
