//! Opening what a [`DriverSpec`] names on a rig, for `run` and `bench` alike: constant
//! tensions laid out on the rig's bundle (its sidecar's fibers per motor unit and rest
//! length l0), or the `HydraulicMuscleBundle` FMU, whose plumbing of the fibers into motor
//! units (the SEM: one unit of six) the rig then takes for its scene colours and plots.

use super::paths::resolve_scenario_path;
use super::schema::{DriverSpec, RIG_PARAMETERS, param_value};
use crate::driver::{ConstantTension, DriverInputs, FiberOutput, MuscleDriver};
use crate::error::Result;
use crate::fmu::archive::FmiVersion;
use crate::fmu::driver::{FmuDriver, FmuDriverOptions, ParamValue};
use crate::rig::Rig;
use crate::testbed::Testbed;
use std::path::PathBuf;

/// The scenario key that names the FMU archive.
pub const ARCHIVE_KEY: &str = "driver.archive";

/// How to make a missing archive.
const ARCHIVE_HINT: &str = "build the archives with scripts/build-fmu.sh (they land in build/fmu/)";

/// A driver a [`DriverSpec`] opened.
pub enum RigDriver {
    /// Constant tensions.
    Constant(ConstantTension),
    /// The FMU.
    Fmu(Box<FmuDriver>),
}

/// What opening a [`DriverSpec`] needs besides the rig.
#[derive(Clone, Debug)]
pub struct DriverContext {
    /// The folder of the scenario file: a relative archive path is looked up there first,
    /// then in the project root ([`super::paths`]).
    pub base_dir: PathBuf,
    /// The static tension that holds the rig's arm and load, N (a constant driver's
    /// `tension_fraction` is of it).
    pub static_tension: f64,
    /// The FMU instance's name (for its log).
    pub instance_name: String,
    /// FMU parameters the rig dictates (`arm.load_mass`, `arm.initial_angle`), set when the
    /// archive has them.
    pub rig_parameters: Vec<(String, ParamValue)>,
}

impl DriverSpec {
    /// The rig and the driver this spec names on it, as a testbed. Opening the FMU
    /// regroups the rig's motor units as the FMU plumbs them.
    pub fn open(&self, mut rig: Rig, context: &DriverContext) -> Result<Testbed<RigDriver>> {
        let driver = match self {
            DriverSpec::Constant {
                tension_fraction,
                active_units,
            } => RigDriver::Constant(constant_tension(
                &rig,
                tension_fraction * context.static_tension,
                *active_units,
            )?),
            DriverSpec::Fmu {
                archive,
                fmi_version,
                parameters,
            } => {
                let options = fmu_options(*fmi_version, parameters, context)?;
                let path =
                    resolve_scenario_path(archive, &context.base_dir, ARCHIVE_KEY, ARCHIVE_HINT)?;
                let mut driver = FmuDriver::open(&path, rig.fiber_count(), &options)?;
                let per_unit = driver.fibers_per_unit()?;
                rig.regroup_motor_units(per_unit, "the FMU's bundle layout")?;
                RigDriver::Fmu(Box::new(driver))
            }
        };
        Testbed::new(rig, driver)
    }
}

/// A bundle tension `total` N shared by the fibers of the first `active_units` motor units
/// of `rig`'s bundle (the others slack at the rest length l0).
pub fn constant_tension(rig: &Rig, total: f64, active_units: usize) -> Result<ConstantTension> {
    let s = rig.sidecar();
    ConstantTension::recruited(
        total,
        s.fiber_count(),
        s.bundle.fibers_per_unit,
        active_units,
        s.bundle.active_length,
    )
}

/// The import options of an FMU spec: its FMI version (2, else 3), its start values (the
/// rig's own parameters left to `context`) and the context's instance name and rig
/// parameters, in external-plant mode.
fn fmu_options(
    fmi_version: u8,
    parameters: &std::collections::BTreeMap<String, toml::Value>,
    context: &DriverContext,
) -> Result<FmuDriverOptions> {
    let version = if fmi_version == 2 {
        FmiVersion::Fmi2
    } else {
        FmiVersion::Fmi3
    };
    let parameters = parameters
        .iter()
        .filter(|(k, _)| !RIG_PARAMETERS.contains(&k.as_str()))
        .map(|(k, v)| param_value(k, v).map(|p| (k.clone(), p)))
        .collect::<Result<Vec<_>>>()?;
    Ok(FmuDriverOptions {
        version,
        parameters,
        rig_parameters: context.rig_parameters.clone(),
        instance_name: context.instance_name.clone(),
        external_plant: true,
    })
}

impl MuscleDriver for RigDriver {
    fn fiber_count(&self) -> usize {
        match self {
            Self::Constant(d) => d.fiber_count(),
            Self::Fmu(d) => d.fiber_count(),
        }
    }

    fn step(&mut self, inputs: &DriverInputs<'_>, out: &mut [FiberOutput]) -> Result<()> {
        match self {
            Self::Constant(d) => d.step(inputs, out),
            Self::Fmu(d) => d.step(inputs, out),
        }
    }

    fn channels(&self) -> Vec<String> {
        match self {
            Self::Constant(d) => d.channels(),
            Self::Fmu(d) => d.channels(),
        }
    }

    fn read_channels(&mut self, out: &mut [f64]) -> Result<()> {
        match self {
            Self::Constant(d) => d.read_channels(out),
            Self::Fmu(d) => d.read_channels(out),
        }
    }
}
