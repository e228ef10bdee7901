//! PROVISIONAL binding used to build the FMI glue before `models::system::System` lands:
//! a first-order lag so that every variable kind (fixed / tunable parameter, input,
//! output; real, integer, boolean) exists. Replaced by the binding to `System`.

use std::sync::OnceLock;

use hydromuscle_models::error::{ModelError, Result};
use serde::{Deserialize, Serialize};

use crate::variables::{Causality, Value, VarType, Variability, Variable, VariableTable};

/// Model name and FMI model identifier.
pub const MODEL_NAME: &str = "HydraulicMuscleBundle";
/// Description in modelDescription.xml.
pub const MODEL_DESCRIPTION: &str = "provisional";
/// Modes, as HTML.
pub const DOCUMENTATION_HTML: &str = "<p>provisional</p>";
/// Default experiment: start, stop, step (s).
pub const DEFAULT_EXPERIMENT: (f64, f64, f64) = (0.0, 12.0, 0.001);

/// How a variable is read and written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Access {
    /// Time constant.
    Tau,
    /// Gain.
    Gain,
    /// Count.
    Count,
    /// Enable.
    Enable,
    /// Input.
    U,
    /// Output.
    Y,
    /// Level.
    Level,
    /// High.
    High,
    /// Time.
    Time,
}

/// The model state.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct HmbModel {
    tau: f64,
    gain: f64,
    count: i32,
    enable: bool,
    u: f64,
    y: f64,
    initialized: bool,
}

impl Default for HmbModel {
    fn default() -> Self {
        Self::new()
    }
}

impl HmbModel {
    /// Defaults.
    pub fn new() -> Self {
        Self {
            tau: 0.1,
            gain: 1.0,
            count: 3,
            enable: true,
            u: 0.0,
            y: 0.0,
            initialized: false,
        }
    }

    /// The table.
    pub fn table() -> &'static VariableTable {
        static T: OnceLock<VariableTable> = OnceLock::new();
        T.get_or_init(|| {
            let r = |name: &str, c, v, unit, start: Option<f64>, a, d: &str| Variable {
                name: name.into(),
                vr: 0,
                causality: c,
                variability: v,
                ty: VarType::Real { unit },
                start: start.map(Value::Real),
                min: None,
                max: None,
                description: d.into(),
                access: a,
            };
            let mut vars = vec![r(
                "time",
                Causality::Independent,
                Variability::Continuous,
                "s",
                None,
                Access::Time,
                "time",
            )];
            let mut tau = r(
                "tau",
                Causality::Parameter,
                Variability::Fixed,
                "s",
                Some(0.1),
                Access::Tau,
                "time constant",
            );
            tau.min = Some(1e-3);
            vars.push(tau);
            vars.push(r(
                "gain",
                Causality::Parameter,
                Variability::Tunable,
                "1",
                Some(1.0),
                Access::Gain,
                "gain",
            ));
            vars.push(Variable {
                ty: VarType::Integer,
                start: Some(Value::Integer(3)),
                min: Some(1.0),
                max: Some(6.0),
                ..r(
                    "count",
                    Causality::Parameter,
                    Variability::Fixed,
                    "1",
                    None,
                    Access::Count,
                    "count",
                )
            });
            vars.push(Variable {
                ty: VarType::Boolean,
                start: Some(Value::Boolean(true)),
                ..r(
                    "enable",
                    Causality::Parameter,
                    Variability::Fixed,
                    "1",
                    None,
                    Access::Enable,
                    "enable",
                )
            });
            vars.push(r(
                "u",
                Causality::Input,
                Variability::Continuous,
                "Pa",
                Some(0.0),
                Access::U,
                "input",
            ));
            vars.push(r(
                "y",
                Causality::Output,
                Variability::Continuous,
                "Pa",
                None,
                Access::Y,
                "output",
            ));
            vars.push(Variable {
                ty: VarType::Integer,
                ..r(
                    "level",
                    Causality::Output,
                    Variability::Discrete,
                    "1",
                    None,
                    Access::Level,
                    "level",
                )
            });
            vars.push(Variable {
                ty: VarType::Boolean,
                ..r(
                    "high",
                    Causality::Output,
                    Variability::Discrete,
                    "1",
                    None,
                    Access::High,
                    "y > 0.5",
                )
            });
            VariableTable::new(vars)
        })
    }

    /// Reads a variable.
    pub fn get(&self, a: Access) -> Value {
        match a {
            Access::Tau => Value::Real(self.tau),
            Access::Gain => Value::Real(self.gain),
            Access::Count => Value::Integer(self.count),
            Access::Enable => Value::Boolean(self.enable),
            Access::U => Value::Real(self.u),
            Access::Y => Value::Real(self.y),
            Access::Level => Value::Integer((self.y * self.count as f64) as i32),
            Access::High => Value::Boolean(self.y > 0.5),
            Access::Time => Value::Real(0.0),
        }
    }

    /// Writes a variable.
    pub fn set(&mut self, a: Access, v: Value, _running: bool) -> Result<()> {
        match (a, v) {
            (Access::Tau, Value::Real(x)) => self.tau = x,
            (Access::Gain, Value::Real(x)) => self.gain = x,
            (Access::Count, Value::Integer(x)) => self.count = x,
            (Access::Enable, Value::Boolean(x)) => self.enable = x,
            (Access::U, Value::Real(x)) => self.u = x,
            _ => {
                return Err(hydromuscle_models::error::out_of_range(
                    "?",
                    0.0,
                    "not settable",
                ));
            }
        }
        Ok(())
    }

    /// Validates parameters.
    pub fn initialize(&mut self) -> Result<()> {
        self.initialized = true;
        Ok(())
    }

    /// Nothing to do.
    pub fn ensure_outputs(&mut self) -> Result<()> {
        Ok(())
    }

    /// Summary.
    pub fn describe_configuration(&self) -> String {
        format!("count = {}", self.count)
    }

    /// One step.
    pub fn advance(&mut self, h: f64) -> Result<Vec<String>> {
        if !self.enable {
            return Err(ModelError::Convergence {
                solver: "lag".into(),
                reason: "disabled".into(),
            });
        }
        self.y += (self.gain * self.u - self.y) * (1.0 - (-h / self.tau).exp());
        Ok(vec![])
    }
}
