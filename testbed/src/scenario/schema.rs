//! What a scenario file is (the format: [`crate::scenario`]): [`Scenario`] and
//! [`DriverSpec`], their defaults and the domain of every value; errors name the file, the
//! line and the value. Nothing here runs a scenario.

use crate::error::{Result, TestbedError, non_negative, positive};
use crate::fmu::driver::ParamValue;
use crate::rig::YokeModel;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// What drives the fibers in a scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum DriverSpec {
    /// Constant tensions.
    Constant {
        /// Bundle tension as a fraction of m g L / R.
        tension_fraction: f64,
        /// Motor units sharing it (the others are slack).
        active_units: usize,
    },
    /// The `HydraulicMuscleBundle` FMU.
    Fmu {
        /// Archive path: absolute, or relative to the scenario file's folder, else to the
        /// project root ([`crate::scenario::paths`]).
        archive: PathBuf,
        /// FMI version, 2 or 3.
        #[serde(default = "default_fmi")]
        fmi_version: u8,
        /// Parameter start values by FMU variable name.
        #[serde(default)]
        parameters: BTreeMap<String, toml::Value>,
    },
}

/// Supply pressure of the chapter 2 lifts, 827 kPa (120 psi), Pa.
pub const SUPPLY_PRESSURE_CH2: f64 = 827_370.0;

fn default_fmi() -> u8 {
    3
}

fn default_dt() -> f64 {
    1e-3
}

fn default_every() -> usize {
    10
}

/// Longest simulated duration a scenario may ask for without raising
/// [`Limits::duration`], s.
pub const MAX_DURATION_S: f64 = 600.0;

/// Largest estimated output (`timeseries.csv` + `frames.csv`) a scenario may ask for
/// without raising [`Limits::output_mb`], MB.
pub const MAX_OUTPUT_MB: f64 = 256.0;

/// The step's domain, s: the rig's (rapier at 1 kHz is the design point) and the FMU's
/// smallest communication step.
pub const DT_RANGE: (f64, f64) = (1e-5, 0.01);

/// Bounds on a run's length (`[limits]` in a scenario file). A longer run must say so:
/// `duration = 3600.0` and/or `output_mb = 1024.0` there.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    /// Longest duration allowed, s (default [`MAX_DURATION_S`]).
    #[serde(default = "default_max_duration")]
    pub duration: f64,
    /// Largest estimated output allowed, MB (default [`MAX_OUTPUT_MB`]).
    #[serde(default = "default_max_output")]
    pub output_mb: f64,
}

fn default_max_duration() -> f64 {
    MAX_DURATION_S
}

fn default_max_output() -> f64 {
    MAX_OUTPUT_MB
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            duration: MAX_DURATION_S,
            output_mb: MAX_OUTPUT_MB,
        }
    }
}

/// How the scenario builds the rapier rig (`[rig]` in a scenario file; every key optional).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigSpec {
    /// How the Scotch yoke is closed: `"joint"` (the loop-closing impulse joint) or
    /// `"analytic"` (the carriage a kinematic body at q = R sin theta, its forces mapped
    /// to the elbow; `rig/yoke.rs`). Default [`YokeModel::default`].
    #[serde(default)]
    pub yoke: YokeModel,
    /// The robot's URDF (default: the thesis's arm, `urdf/arm.urdf`); where a relative
    /// path is looked up: [`Scenario::rig_files`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub urdf: Option<PathBuf>,
    /// The robot's muscle sidecar (default: the thesis's, `urdf/muscles.toml`), looked up
    /// as `urdf` is.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub muscles: Option<PathBuf>,
}

/// FMU parameters the rig dictates, one source of truth: the scenario's `load_mass` and
/// `initial_angle_deg` set them; a scenario that also gives them in `driver.parameters`
/// must agree.
pub const RIG_PARAMETERS: [&str; 2] = ["arm.load_mass", "arm.initial_angle"];

/// One experiment: a scenario file read and checked, ready to run.
///
/// ```
/// use hydromuscle_testbed::scenario::Scenario;
/// use std::path::Path;
///
/// let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/buckling_demo_constant.toml");
/// let mut s = Scenario::from_file(&file)?;
/// assert_eq!((s.load_mass, s.initial_angle_deg), (2.27, 5.0));
///
/// // a value outside its domain is named
/// s.dt = -1e-3;
/// assert!(s.validate().unwrap_err().to_string().contains("dt"));
/// s.dt = 1e-3;
///
/// // a 0.2 s run without the PNG plots: one motor unit's constant tension m g L / R
/// // holds the arm at +5 deg
/// s.duration = 0.2;
/// s.no_plots = true;
/// let out = tempfile::tempdir().unwrap();
/// let summary = s.run(out.path())?;
/// assert_eq!(summary.steps, 200);
/// let [lo, hi] = summary.angle_range_deg;
/// assert!((lo - 5.0).abs() < 0.1 && (hi - 5.0).abs() < 0.1, "{lo} .. {hi} deg");
/// for f in ["timeseries.csv", "frames.csv", "summary.json"] {
///     assert!(out.path().join(&s.name).join(f).is_file());
/// }
/// # Ok::<(), hydromuscle_testbed::TestbedError>(())
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name (the run folder's name).
    pub name: String,
    /// What the experiment reproduces.
    #[serde(default)]
    pub description: String,
    /// Simulated time, s.
    pub duration: f64,
    /// Step, s.
    #[serde(default = "default_dt")]
    pub dt: f64,
    /// Load at L, kg.
    pub load_mass: f64,
    /// Initial elbow angle, deg.
    pub initial_angle_deg: f64,
    /// Steps between CSV rows.
    #[serde(default = "default_every")]
    pub output_every: usize,
    /// Start of the measured window (after warm-up), s: the summary's work, energy,
    /// efficiency, tracking error and level times cover `measure_from .. duration`.
    #[serde(default)]
    pub measure_from: f64,
    /// Bounds on the run's length (defaults: [`MAX_DURATION_S`], [`MAX_OUTPUT_MB`]).
    #[serde(default)]
    pub limits: Limits,
    /// How the rapier rig is built (`[rig]`: the robot's files, the yoke model).
    #[serde(default)]
    pub rig: RigSpec,
    /// The driver.
    pub driver: DriverSpec,
    /// Folder of the scenario file (a relative archive path is looked up there first,
    /// then in the project root: [`crate::scenario::paths`]).
    #[serde(skip)]
    pub base_dir: PathBuf,
    /// The scenario file (errors of the run name it; empty for a scenario built in code).
    #[serde(skip)]
    pub file: PathBuf,
    /// Skip the run folder's PNG plots ([`crate::run::plots`]); set by `--no-plots`.
    #[serde(skip)]
    pub no_plots: bool,
}

impl Scenario {
    /// Reads and validates a scenario file (errors carry the path and the line).
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|source| TestbedError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let mut s: Self = toml::from_str(&text).map_err(|e| TestbedError::Scenario {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        s.base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        s.file = path.to_path_buf();
        s.validate().map_err(|e| TestbedError::Scenario {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        Ok(s)
    }

    /// Checks every value's domain, the run's length against [`Scenario::limits`] and
    /// that FMU parameters the rig dictates ([`RIG_PARAMETERS`]) agree with it.
    pub fn validate(&self) -> Result<()> {
        positive("duration", self.duration)?;
        positive("limits.duration", self.limits.duration)?;
        positive("limits.output_mb", self.limits.output_mb)?;
        if self.duration > self.limits.duration {
            return Err(TestbedError::invalid(
                "duration",
                format!("{:e}", self.duration),
                format!(
                    "is longer than the limit of {} s; a longer run must say so with \
                     `[limits] duration = ...` (s)",
                    self.limits.duration
                ),
            ));
        }
        if !(self.dt.is_finite() && self.dt >= DT_RANGE.0 && self.dt <= DT_RANGE.1) {
            return Err(TestbedError::invalid(
                "dt",
                self.dt,
                format!("must lie in [{}, {}] s", DT_RANGE.0, DT_RANGE.1),
            ));
        }
        non_negative("load_mass", self.load_mass)?;
        crate::error::finite("initial_angle_deg", self.initial_angle_deg)?;
        if !(self.measure_from >= 0.0 && self.measure_from < self.duration) {
            return Err(TestbedError::invalid(
                "measure_from",
                self.measure_from,
                "must lie in [0, duration)",
            ));
        }
        if self.output_every == 0 {
            return Err(TestbedError::invalid("output_every", 0, "must be >= 1"));
        }
        if self.name.is_empty() || self.name.contains(['/', '\\']) || self.name.starts_with('.') {
            return Err(TestbedError::invalid(
                "name",
                &self.name,
                "must be a plain folder name",
            ));
        }
        match &self.driver {
            DriverSpec::Constant {
                tension_fraction,
                active_units,
            } => {
                non_negative("driver.tension_fraction", *tension_fraction)?;
                if *active_units == 0 && *tension_fraction > 0.0 {
                    return Err(TestbedError::invalid(
                        "driver.active_units",
                        0,
                        "a tension needs an active unit",
                    ));
                }
            }
            DriverSpec::Fmu {
                fmi_version,
                parameters,
                ..
            } => {
                if *fmi_version != 2 && *fmi_version != 3 {
                    return Err(TestbedError::invalid(
                        "driver.fmi_version",
                        fmi_version,
                        "must be 2 or 3",
                    ));
                }
                for (k, v) in parameters {
                    param_value(k, v)?;
                }
                for (key, ours, what) in self.rig_parameters() {
                    let Some(v) = parameters.get(key) else {
                        continue;
                    };
                    let given = match param_value(key, v)? {
                        ParamValue::Real(x) => x,
                        ParamValue::Integer(i) => f64::from(i),
                        ParamValue::Boolean(_) => f64::NAN,
                    };
                    // a NaN (a boolean given) disagrees too
                    let agrees = (given - ours).abs() <= 1e-6 * ours.abs().max(1.0);
                    if !agrees {
                        return Err(TestbedError::invalid(
                            format!("driver.parameters.\"{key}\""),
                            v,
                            format!(
                                "disagrees with {what} = {ours}: the rig and the FMU must \
                                 see one value; give it once, as {what}"
                            ),
                        ));
                    }
                }
            }
        }
        let mb = self.estimated_output_bytes() as f64 / 1e6;
        if mb > self.limits.output_mb {
            return Err(TestbedError::invalid(
                "output",
                format!("{mb:.0} MB"),
                format!(
                    "timeseries.csv and frames.csv would be about {mb:.0} MB for duration = {} \
                     s, dt = {} s, output_every = {}; over the limit of {} MB (raise \
                     output_every, or say so with `[limits] output_mb = ...`)",
                    self.duration, self.dt, self.output_every, self.limits.output_mb
                ),
            ));
        }
        Ok(())
    }

    /// The FMU parameters the rig dictates, with the value the scenario gives them (SI)
    /// and the scenario key that gives it.
    pub fn rig_parameters(&self) -> [(&'static str, f64, &'static str); 2] {
        [
            (RIG_PARAMETERS[0], self.load_mass, "load_mass"),
            (
                RIG_PARAMETERS[1],
                self.initial_angle_deg.to_radians(),
                "initial_angle_deg (in rad)",
            ),
        ]
    }

    /// An upper estimate of the run's output, bytes: `timeseries.csv` (a row every
    /// `output_every` steps of 4 + 4 per fiber + the driver's channels, at most 16 bytes a
    /// field) and `frames.csv` (60 rows per simulated second of at most 24 bytes a
    /// field), for the thesis rig's six fibers and up to six motor units.
    pub fn estimated_output_bytes(&self) -> u64 {
        let steps = (self.duration / self.dt).ceil();
        let rows = steps / self.output_every as f64;
        let fibers = 6.0;
        let channels = 6.0 + 2.0 * 6.0;
        let ts = rows * 16.0 * (4.0 + 4.0 * fibers + channels);
        let frames =
            self.duration * crate::run::frames::RECORD_FPS * 24.0 * (7.0 + 3.0 * fibers + 6.0);
        (ts + frames).min(u64::MAX as f64) as u64
    }

    /// `e` as an error of the scenario file, naming `key` (a rig or driver error that a
    /// scenario value caused).
    pub fn key_error(&self, key: &str, e: TestbedError) -> TestbedError {
        let message = format!("{key}: {e}");
        if self.file.as_os_str().is_empty() {
            TestbedError::invalid(key, "(scenario)", message)
        } else {
            TestbedError::Scenario {
                path: self.file.clone(),
                message,
            }
        }
    }

    /// The supply pressure P_S the scenario sets (`supply.pressure`), Pa, else the
    /// chapter 2 value of 827 kPa (120 psi).
    pub fn supply_pressure(&self) -> f64 {
        match &self.driver {
            DriverSpec::Fmu { parameters, .. } => parameters
                .get("supply.pressure")
                .and_then(toml::Value::as_float)
                .filter(|p| p.is_finite() && *p > 0.0)
                .unwrap_or(SUPPLY_PRESSURE_CH2),
            DriverSpec::Constant { .. } => SUPPLY_PRESSURE_CH2,
        }
    }

    /// The FMU reference's sine frequency, Hz, when the scenario sets a sine reference.
    pub(super) fn sine_frequency(&self) -> Option<f64> {
        let DriverSpec::Fmu { parameters, .. } = &self.driver else {
            return None;
        };
        (parameters.get("reference.mode")?.as_integer()? == 1).then_some(())?;
        parameters.get("reference.sine.frequency")?.as_float()
    }
}

/// A scenario's FMU start value `name` as the FMI type it maps to (float -> Real,
/// integer -> Integer, bool -> Boolean); errors name `driver.parameters.<name>`.
pub(super) fn param_value(name: &str, v: &toml::Value) -> Result<ParamValue> {
    match v {
        toml::Value::Float(x) if x.is_finite() => Ok(ParamValue::Real(*x)),
        toml::Value::Integer(i) => i32::try_from(*i).map(ParamValue::Integer).map_err(|_| {
            TestbedError::invalid(format!("driver.parameters.{name}"), i, "out of Int32 range")
        }),
        toml::Value::Boolean(b) => Ok(ParamValue::Boolean(*b)),
        other => Err(TestbedError::invalid(
            format!("driver.parameters.{name}"),
            other,
            "must be a finite float, an integer or a boolean",
        )),
    }
}

/// The shipped scenario folder (`scenarios/` of the source tree this binary was built
/// from), used when the working directory has none.
pub const SHIPPED_SCENARIOS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenarios");

/// Where `list` and `run <name>` look: `./scenarios` if there is one, then the shipped
/// folder ([`SHIPPED_SCENARIOS`]).
pub fn scenario_dirs() -> Vec<PathBuf> {
    let mut v = Vec::new();
    for d in [PathBuf::from("scenarios"), PathBuf::from(SHIPPED_SCENARIOS)] {
        let d = if d.is_relative() {
            d
        } else {
            std::fs::canonicalize(&d).unwrap_or(d)
        };
        if d.is_dir()
            && !v
                .iter()
                .any(|x: &PathBuf| std::fs::canonicalize(x).ok() == std::fs::canonicalize(&d).ok())
        {
            v.push(d);
        }
    }
    v
}

/// The scenario file `arg` names: an existing file, else `<dir>/<arg>.toml` or the file
/// whose `name` is `arg` in the [`scenario_dirs`] (so `run ch3_step_pi` works with a name
/// `list` prints). The error says where it looked.
pub fn resolve(arg: &Path) -> Result<PathBuf> {
    if arg.is_file() {
        return Ok(arg.to_path_buf());
    }
    let dirs = scenario_dirs();
    let name = arg.to_string_lossy();
    if !name.contains(['/', '\\']) {
        for d in &dirs {
            for candidate in [d.join(format!("{name}.toml")), d.join(&*name)] {
                if candidate.is_file() {
                    return Ok(candidate);
                }
            }
        }
        for d in &dirs {
            for f in list(d).unwrap_or_default() {
                let text = std::fs::read_to_string(&f).unwrap_or_default();
                let named = toml::from_str::<toml::Table>(&text)
                    .ok()
                    .and_then(|t| t.get("name").and_then(|n| n.as_str().map(String::from)));
                if named.as_deref() == Some(&*name) {
                    return Ok(f);
                }
            }
        }
    }
    let known = known_names(&dirs);
    let close = crate::suggest::close_names(&name, known.iter().map(String::as_str), 3);
    Err(TestbedError::Io {
        path: arg.to_path_buf(),
        source: std::io::Error::new(
            std::io::ErrorKind::NotFound,
            format!(
                "no such scenario file, nor a scenario of that name in {}{} \
                 (`hydromuscle-testbed list` prints the names)",
                if dirs.is_empty() {
                    "./scenarios (there is none here)".to_string()
                } else {
                    dirs.iter()
                        .map(|d| d.display().to_string())
                        .collect::<Vec<_>>()
                        .join(" or ")
                },
                crate::suggest::did_you_mean(&close)
            ),
        ),
    })
}

/// The scenario names in `dirs`: each file's stem and its `name`.
fn known_names(dirs: &[PathBuf]) -> Vec<String> {
    let mut v = Vec::new();
    for f in dirs.iter().flat_map(|d| list(d).unwrap_or_default()) {
        if let Some(stem) = f.file_stem() {
            v.push(stem.to_string_lossy().into_owned());
        }
        let text = std::fs::read_to_string(&f).unwrap_or_default();
        if let Some(n) = toml::from_str::<toml::Table>(&text)
            .ok()
            .and_then(|t| t.get("name").and_then(|n| n.as_str().map(String::from)))
        {
            v.push(n);
        }
    }
    v
}

/// Scenario files (`*.toml`) in `dir`, sorted by name.
pub fn list(dir: &Path) -> Result<Vec<PathBuf>> {
    let rd = std::fs::read_dir(dir).map_err(|source| TestbedError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut v: Vec<PathBuf> = rd
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    v.sort();
    Ok(v)
}
