//! Scenarios: one TOML file per experiment (load, initial pose, duration, step, driver),
//! and the run that writes its folder.
//!
//! ```toml
//! name = "ch2_lift_4.54kg_sem"
//! description = "sec 2.6.1 ..."
//! duration = 28.0            # s
//! dt = 0.001                 # s
//! load_mass = 4.54           # kg
//! initial_angle_deg = -25.0
//! output_every = 10          # steps per CSV row
//!
//! [driver]
//! kind = "fmu"               # or "constant"
//! archive = "build/fmu/HydraulicMuscleBundle-fmi3.fmu"  # see "Paths" below
//! fmi_version = 3
//! [driver.parameters]        # FMU start values: float -> Real, integer -> Integer, bool -> Boolean
//! "recruitment.mode" = 0
//! "reference.sine.offset" = -0.174532925  # rad: FMU variables keep their SI units
//! ```
//!
//! Units: a scenario key and a `timeseries.csv` column carry their unit in their name
//! (`initial_angle_deg`, `angle_deg`, `reference_deg`, `bundle_tension_N`); angles a user
//! reads or writes there are in degrees. `[driver.parameters]` are FMU variables by
//! name and keep the FMU's SI units (rad, Pa, Hz, s: the model description's `unit`s).
//! `frames.csv` is the replay log, in SI (`angle_rad`).
//!
//! Paths ([`paths`]): an absolute path is taken as written; a relative one is looked up
//! relative to the scenario file's folder first, then relative to the project root, so a
//! shipped scenario copied anywhere still finds `build/fmu/`. A missing file's error
//! states the rule and every path tried, at the key's line. A misspelt FMU variable is
//! named at its line with a caret and the closest names ("did you mean"), as is a
//! misspelt scenario name given to `run`.
//!
//! A `constant` driver takes `tension_fraction` (of m g L / R) and `active_units`.
//!
//! The rig's load and initial pose are given once, by `load_mass` and `initial_angle_deg`:
//! they also set the FMU's `arm.load_mass` and `arm.initial_angle` (which the gain tables
//! and the start-up ramp use), and a `driver.parameters` entry for either must agree.
//!
//! A run is bounded: `duration` at most [`MAX_DURATION_S`] and the estimated output
//! (`timeseries.csv` + `frames.csv`) at most [`MAX_OUTPUT_MB`] unless the file says
//! otherwise:
//!
//! ```toml
//! [limits]
//! duration = 3600.0          # s
//! output_mb = 1024.0         # MB
//! ```
//!
//! The rapier rig's build (`[rig]`, every key optional):
//!
//! ```toml
//! [rig]
//! yoke = "analytic"          # or "joint": how the Scotch yoke is closed (rig/yoke.rs)
//! urdf = "my_arm.urdf"       # the robot (default: the thesis's arm, urdf/arm.urdf)
//! muscles = "my_arm.toml"    # its muscle sidecar (default: urdf/muscles.toml)
//! ```
//!
//! `urdf` and `muscles` are looked up relative to the scenario file's folder first, then
//! the project root (`rig_files.rs`, [`Scenario::rig_files`]); the error names every path
//! tried.
//!
//! Three files, one way round:
//!
//! - `schema.rs`, the scenario: what a scenario file is ([`Scenario`], [`DriverSpec`]),
//!   its defaults and the domain of every value ([`Scenario::from_file`],
//!   [`Scenario::validate`]: errors name the file, the line and the value), and [`list`]
//!   of a folder's scenario files. It knows nothing of running one.
//! - `driver.rs`, the driver a [`DriverSpec`] names opened on a rig
//!   ([`DriverSpec::open`]: constant tensions on the rig's bundle layout, or the FMU), for
//!   `run` and `bench` alike.
//! - `run.rs`, the run ([`Scenario::run`], [`Scenario::run_observed`]): the rig and its
//!   driver stepped for the scenario's duration, every step shown to its observers
//!   ([`crate::run::observer::Observers`]: the time series, the frame log, an optional
//!   caller's observer, the measurements); the run folder `<out>/<name>/` gets
//!   `timeseries.csv` ([`crate::run::timeseries`]), `frames.csv` ([`crate::run::frames`]),
//!   `summary.json` ([`RunSummary`], with the measurements of
//!   [`crate::run::measurements`]) and the PNG plots ([`crate::run::plots`]). It reads the
//!   scenario. The summary ([`RunSummary`], `summary.rs`) writes a figure it did not
//!   measure as `null` with the reason (`not_measured`), rounds each to its meaning, and
//!   gives `run` its headline lines.

mod driver;
pub mod paths;
mod rig_files;
mod run;
mod schema;
mod summary;
mod toml_lines;

pub use driver::{DriverContext, RigDriver, constant_tension};
pub use paths::PROJECT_ROOT;
pub use rig_files::THESIS_RIG_FILES;
pub use run::RunOutcome;
pub use schema::{
    DT_RANGE, DriverSpec, Limits, MAX_DURATION_S, MAX_OUTPUT_MB, RIG_PARAMETERS, RigSpec,
    SHIPPED_SCENARIOS, SUPPLY_PRESSURE_CH2, Scenario, list, resolve, scenario_dirs,
};
pub use summary::RunSummary;
