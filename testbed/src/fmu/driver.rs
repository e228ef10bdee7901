//! [`FmuDriver`]: the `HydraulicMuscleBundle` FMU as a [`MuscleDriver`], imported through
//! the `fmi` crate 0.8 (FMI 3.0 by default, FMI 2.0 selectable), in external-plant mode.
//!
//! The archive is unpacked by [`crate::fmu::archive::unpack`] (which rejects escaping
//! entries and missing binaries) into a temporary folder the import owns (locked, so that a
//! killed run's folder is removed by the next one), and the binary's exports are checked
//! before it is loaded ([`crate::fmu::archive::check_exports`]). A failed FMI call's error
//! carries the FMU's own last logged message ([`crate::fmu::logger`]). Per step the
//! driver writes `angle`, `angular_rate`, `fiber[k].chord_input` and
//! `fiber[k].chord_rate_input`, calls `doStep`, and reads `fiber[k].tension`,
//! `fiber[k].own_length` and `fiber[k].slack` (names are looked up in the model
//! description, so a renamed variable is an error naming it). Instances of the `fmi` crate
//! are not `Send`: a driver lives on the thread that made it.

use crate::driver::{DriverInputs, FiberOutput, MuscleDriver};
use crate::error::{Result, TestbedError};
use crate::fmu::archive::{FmiVersion, UnpackLock, check_exports, unpack, unpack_folder};
use crate::fmu::logger;
use crate::run::timeseries::columns;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation as _, Common as _};
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{CoSimulation as _, Common as _, Fmi3Model as _, GetSet as _};
use fmi::traits::FmiImport;
use std::path::{Path, PathBuf};

/// A start value for an FMU parameter.
#[derive(Clone, Debug, PartialEq)]
pub enum ParamValue {
    /// Real / Float64.
    Real(f64),
    /// Integer / Int32 (modes, counts).
    Integer(i32),
    /// Boolean.
    Boolean(bool),
}

/// How to import the FMU.
#[derive(Clone, Debug, PartialEq)]
pub struct FmuDriverOptions {
    /// FMI version the archive must have.
    pub version: FmiVersion,
    /// Parameters set before initialisation (e.g. `controller.mode`); an unknown name is
    /// an error. `plant.mode` and `plant.external_chords` are set from `external_plant`.
    pub parameters: Vec<(String, ParamValue)>,
    /// Parameters the rig dictates (`arm.load_mass`, `arm.initial_angle`): set before
    /// `parameters` when the archive has them, skipped when it does not.
    pub rig_parameters: Vec<(String, ParamValue)>,
    /// Instance name for the FMU's log.
    pub instance_name: String,
    /// External plant (default): angle, rate and chords come from the rig. `false` runs
    /// the FMU's built-in 1-DOF arm (`plant.mode = 1`), for comparisons; the inputs are
    /// then ignored by the FMU.
    pub external_plant: bool,
}

impl Default for FmuDriverOptions {
    fn default() -> Self {
        Self {
            version: FmiVersion::Fmi3,
            parameters: Vec::new(),
            rig_parameters: Vec::new(),
            instance_name: "hydromuscle-testbed".into(),
            external_plant: true,
        }
    }
}

enum Backend {
    Fmi2 {
        inst: Box<fmi::fmi2::instance::InstanceCS>,
        _import: Box<Fmi2Import>,
    },
    Fmi3 {
        inst: Box<fmi::fmi3::instance::InstanceCS>,
        _import: Box<Fmi3Import>,
    },
}

struct Refs {
    angle: u32,
    rate: u32,
    chord: Vec<u32>,
    chord_rate: Vec<u32>,
    tension: Vec<u32>,
    own_length: Vec<u32>,
    slack: Vec<u32>,
}

/// The FMU as a muscle driver.
pub struct FmuDriver {
    backend: Backend,
    refs: Refs,
    archive: PathBuf,
    time: f64,
    real_in: Vec<f64>,
    real_in_refs: Vec<u32>,
    real_out: Vec<f64>,
    real_out_refs: Vec<u32>,
    names: std::collections::HashMap<String, u32>,
    /// The motor units the FMU plumbs (its unit channels beyond them are not reported).
    units: usize,
    /// Held while the import lives (after `backend`, so it is dropped after the folder).
    _unpack_lock: UnpackLock,
    /// The slack flags of the last step (FMI 3 booleans; FMI 2 reads them as integers).
    slack: Vec<bool>,
    slack_fmi2: Vec<i32>,
    /// The extra signals, resolved once at [`FmuDriver::open`]: each step reads every real
    /// one with one getter call and the integer one with another, into these buffers.
    channels: Channels,
}

/// The driver's extra signals ([`FMU_CHANNELS`] and the plumbed units' pressures and
/// commands that the model declares), in [`MuscleDriver::channels`] order.
#[derive(Clone, Debug, Default)]
struct Channels {
    /// CSV column name of each.
    columns: Vec<String>,
    /// Per channel: `Ok(i)` = the i-th real read, `Err(i)` = the i-th integer read.
    slots: Vec<std::result::Result<usize, usize>>,
    real_refs: Vec<u32>,
    int_refs: Vec<u32>,
    reals: Vec<f64>,
    ints: Vec<i32>,
}

impl Channels {
    /// The channels of a model with these variable names and `units` plumbed motor units
    /// (integer: `recruitment.level`).
    fn resolve(names: &std::collections::HashMap<String, u32>, units: usize) -> Self {
        let mut c = Self::default();
        let mut add = |name: &str, column: String| {
            let Some(&vr) = names.get(name) else { return };
            c.columns.push(column);
            if name == "recruitment.level" {
                c.slots.push(Err(c.int_refs.len()));
                c.int_refs.push(vr);
            } else {
                c.slots.push(Ok(c.real_refs.len()));
                c.real_refs.push(vr);
            }
        };
        for (n, col) in FMU_CHANNELS {
            add(n, col.to_string());
        }
        for k in 1..=units.min(12) {
            add(&format!("unit[{k}].pressure"), columns::unit_pressure(k));
            add(
                &format!("unit[{k}].valve_command"),
                columns::unit_valve_command(k),
            );
        }
        c.reals = vec![0.0; c.real_refs.len()];
        c.ints = vec![0; c.int_refs.len()];
        c
    }
}

fn err(archive: &Path, message: impl Into<String>) -> TestbedError {
    TestbedError::Fmu {
        path: archive.to_path_buf(),
        message: message.into(),
    }
}

impl FmuDriver {
    /// Unpacks, imports and initialises `archive` for a bundle of `fibers` fibers.
    pub fn open(archive: &Path, fibers: usize, options: &FmuDriverOptions) -> Result<Self> {
        logger::install();
        let (dir, unpack_lock) = unpack_folder()?;
        let xml = unpack_checked(archive, dir.path(), options.version)?;
        let params = start_values(options, &xml);
        let opened = match options.version {
            FmiVersion::Fmi2 => open_fmi2(dir, &xml, archive, fibers, &params, options)?,
            FmiVersion::Fmi3 => open_fmi3(dir, &xml, archive, fibers, &params, options)?,
        };
        Self::assemble(opened, archive, fibers, unpack_lock)
    }

    /// The driver of an initialised instance, its channels resolved.
    fn assemble(
        (backend, refs, names): Opened,
        archive: &Path,
        fibers: usize,
        unpack_lock: UnpackLock,
    ) -> Result<Self> {
        let mut real_in_refs = vec![refs.angle, refs.rate];
        real_in_refs.extend(&refs.chord);
        real_in_refs.extend(&refs.chord_rate);
        let mut real_out_refs = refs.tension.clone();
        real_out_refs.extend(&refs.own_length);
        let mut driver = Self {
            backend,
            archive: archive.to_path_buf(),
            time: 0.0,
            real_in: vec![0.0; real_in_refs.len()],
            real_in_refs,
            real_out: vec![0.0; real_out_refs.len()],
            real_out_refs,
            refs,
            names,
            units: usize::MAX,
            _unpack_lock: unpack_lock,
            slack: vec![false; fibers],
            slack_fmi2: vec![0; fibers],
            channels: Channels::default(),
        };
        // the motor units as plumbed (the SEM: one valve), so that the unit channels of
        // units the bundle does not have are not reported as zeros
        if driver.names.contains_key("bundle.fibers_per_unit") {
            let per = driver.fibers_per_unit()?.max(1);
            driver.units = fibers.div_ceil(per);
        }
        driver.channels = Channels::resolve(&driver.names, driver.units);
        Ok(driver)
    }

    fn refs(fibers: usize, vr: &dyn Fn(&str) -> Result<u32>) -> Result<Refs> {
        let per = |f: &str| {
            (1..=fibers)
                .map(|k| vr(&format!("fiber[{k}].{f}")))
                .collect::<Result<Vec<_>>>()
        };
        Ok(Refs {
            angle: vr("angle")?,
            rate: vr("angular_rate")?,
            chord: per("chord_input")?,
            chord_rate: per("chord_rate_input")?,
            tension: per("tension")?,
            own_length: per("own_length")?,
            slack: per("slack")?,
        })
    }

    /// Value reference of the FMU variable `name`, or an error naming it and the archive.
    fn value_reference(&self, name: &str) -> Result<u32> {
        self.names
            .get(name)
            .copied()
            .ok_or_else(|| err(&self.archive, format!("no variable `{name}`")))
    }

    /// Current value of the FMU's real variable `name` (an output such as `arm.angle`).
    pub fn real(&mut self, name: &str) -> Result<f64> {
        let vr = self.value_reference(name)?;
        let mut x = [0.0];
        let status = match &mut self.backend {
            Backend::Fmi2 { inst, .. } => inst
                .get_real(&[vr], &mut x)
                .map(|_| ())
                .map_err(|e| format!("{e:?}")),
            Backend::Fmi3 { inst, .. } => inst
                .get_float64(&[vr], &mut x)
                .map(|_| ())
                .map_err(|e| format!("{e:?}")),
        };
        status.map_err(|e| err(&self.archive, format!("reading `{name}`: {e}")))?;
        Ok(x[0])
    }

    /// Motor units as the FMU plumbs them (all fibers on one valve in SEM mode).
    pub fn units(&self) -> usize {
        self.units
    }

    /// Current value of the FMU's integer variable `name` (e.g. `recruitment.level`).
    pub fn integer(&mut self, name: &str) -> Result<i32> {
        let vr = self.value_reference(name)?;
        let mut x = [0];
        let status = match &mut self.backend {
            Backend::Fmi2 { inst, .. } => inst
                .get_integer(&[vr], &mut x)
                .map(|_| ())
                .map_err(|e| format!("{e:?}")),
            Backend::Fmi3 { inst, .. } => inst
                .get_int32(&[vr], &mut x)
                .map(|_| ())
                .map_err(|e| format!("{e:?}")),
        };
        status.map_err(|e| err(&self.archive, format!("reading `{name}`: {e}")))?;
        Ok(x[0])
    }

    /// Fibers per motor unit as the FMU plumbs them: all of them on one valve in SEM mode
    /// (`recruitment.mode` = 0, sec 2.5.2), else `bundle.fibers_per_unit`.
    pub fn fibers_per_unit(&mut self) -> Result<usize> {
        let fpu = self.integer("bundle.fibers_per_unit")?;
        let n = if self.integer("recruitment.mode")? == 0 {
            fpu * self.integer("bundle.units")?
        } else {
            fpu
        };
        usize::try_from(n).map_err(|_| {
            err(
                &self.archive,
                format!("bundle layout gives {n} fibers per unit"),
            )
        })
    }

    /// FMU time, s.
    pub fn time(&self) -> f64 {
        self.time
    }
}

/// An initialised instance: its backend, the value references of the per-step
/// variables, and every variable's value reference by name.
type Opened = (Backend, Refs, std::collections::HashMap<String, u32>);

/// Unpacks `archive` into `dir`, checks its binary's exports and its FMI version against
/// `version`, and returns its model description.
fn unpack_checked(archive: &Path, dir: &Path, version: FmiVersion) -> Result<String> {
    let unpacked = unpack(archive, dir)?;
    check_exports(&unpacked).map_err(|e| match e {
        TestbedError::Fmu { message, .. } => err(archive, message),
        other => other,
    })?;
    if unpacked.version != version {
        return Err(err(
            archive,
            format!("is {:?}, {:?} was asked for", unpacked.version, version),
        ));
    }
    let md = dir.join("modelDescription.xml");
    std::fs::read_to_string(&md).map_err(|source| TestbedError::Io { path: md, source })
}

/// The start values set before initialisation, in order: the plant mode, the rig's
/// parameters the model description names, then the caller's.
fn start_values(options: &FmuDriverOptions, xml: &str) -> Vec<(String, ParamValue)> {
    let external = options.external_plant;
    let mut params = vec![
        (
            "plant.mode".to_string(),
            ParamValue::Integer(if external { 0 } else { 1 }),
        ),
        (
            "plant.external_chords".to_string(),
            ParamValue::Boolean(external),
        ),
    ];
    let xml_names = |name: &str| xml.contains(&format!("name=\"{name}\""));
    params.extend(
        options
            .rig_parameters
            .iter()
            .filter(|(n, _)| xml_names(n))
            .cloned(),
    );
    params.extend(options.parameters.iter().cloned());
    params
}

/// The value reference of each start value's variable in `names` (the archive's); a name
/// the archive lacks is a [`TestbedError::UnknownVariable`] with its closest names.
fn start_refs(
    params: &[(String, ParamValue)],
    names: &std::collections::HashMap<String, u32>,
    archive: &Path,
) -> Result<Vec<(u32, ParamValue)>> {
    params
        .iter()
        .map(|(n, v)| match names.get(n) {
            Some(r) => Ok((*r, v.clone())),
            None => {
                let mut known: Vec<&str> = names.keys().map(String::as_str).collect();
                known.sort_unstable();
                Err(TestbedError::UnknownVariable {
                    archive: archive.to_path_buf(),
                    name: n.clone(),
                    close: crate::suggest::close_names(n, known, 3),
                })
            }
        })
        .collect()
}

/// An FMI call's error, with the FMU's own logged reason since `mark`.
fn fmi_err(archive: &Path, what: &str, e: &dyn std::fmt::Debug, mark: u64) -> TestbedError {
    err(archive, format!("{what}: {}", logger::with_reason(e, mark)))
}

/// Imports, instantiates, parameterises and initialises an FMI 2 archive.
fn open_fmi2(
    dir: tempfile::TempDir,
    xml: &str,
    archive: &Path,
    fibers: usize,
    params: &[(String, ParamValue)],
    options: &FmuDriverOptions,
) -> Result<Opened> {
    let import = Fmi2Import::new(dir, xml)
        .map_err(|e| err(archive, format!("parsing the FMI 2 model description: {e}")))?;
    let md = import.model_description();
    let vr = |name: &str| -> Result<u32> {
        md.model_variables
            .variables
            .iter()
            .find(|v| v.name == name)
            .map(|v| v.value_reference)
            .ok_or_else(|| err(archive, format!("no variable `{name}`")))
    };
    let refs = FmuDriver::refs(fibers, &vr)?;
    let names = md
        .model_variables
        .variables
        .iter()
        .map(|v| (v.name.clone(), v.value_reference))
        .collect();
    let typed = start_refs(params, &names, archive)?;
    let m = logger::mark();
    let mut inst = import
        .instantiate_cs(&options.instance_name, false, false)
        .map_err(|e| fmi_err(archive, "instantiating", &e, m))?;
    for ((r, v), (name, _)) in typed.iter().zip(params) {
        let m = logger::mark();
        let status = match v {
            ParamValue::Real(x) => inst.set_real(&[*r], &[*x]).map(|_| ()),
            ParamValue::Integer(x) => inst.set_integer(&[*r], &[*x]).map(|_| ()),
            ParamValue::Boolean(x) => inst.set_boolean(&[*r], &[*x as i32]).map(|_| ()),
        };
        status.map_err(|e| fmi_err(archive, &format!("setting `{name}`"), &e, m))?;
    }
    let m = logger::mark();
    inst.setup_experiment(None, 0.0, None)
        .map_err(|e| fmi_err(archive, "setupExperiment", &e, m))?;
    inst.enter_initialization_mode()
        .map_err(|e| fmi_err(archive, "enterInitializationMode", &e, m))?;
    inst.exit_initialization_mode()
        .map_err(|e| fmi_err(archive, "exitInitializationMode", &e, m))?;
    let backend = Backend::Fmi2 {
        inst: Box::new(inst),
        _import: Box::new(import),
    };
    Ok((backend, refs, names))
}

/// Imports, instantiates, parameterises and initialises an FMI 3 archive.
fn open_fmi3(
    dir: tempfile::TempDir,
    xml: &str,
    archive: &Path,
    fibers: usize,
    params: &[(String, ParamValue)],
    options: &FmuDriverOptions,
) -> Result<Opened> {
    let import = Fmi3Import::new(dir, xml)
        .map_err(|e| err(archive, format!("parsing the FMI 3 model description: {e}")))?;
    let md = import.model_description();
    let vr = |name: &str| -> Result<u32> {
        md.model_variables
            .find_by_name(name)
            .map(|v| v.value_reference())
            .ok_or_else(|| err(archive, format!("no variable `{name}`")))
    };
    let refs = FmuDriver::refs(fibers, &vr)?;
    let names = md
        .model_variables
        .iter_abstract()
        .map(|v| (v.name().to_string(), v.value_reference()))
        .collect();
    let typed = start_refs(params, &names, archive)?;
    let m = logger::mark();
    let mut inst = import
        .instantiate_cs(&options.instance_name, false, false, false, false, &[])
        .map_err(|e| fmi_err(archive, "instantiating", &e, m))?;
    for ((r, v), (name, _)) in typed.iter().zip(params) {
        let m = logger::mark();
        let status = match v {
            ParamValue::Real(x) => inst.set_float64(&[*r], &[*x]).map(|_| ()),
            ParamValue::Integer(x) => inst.set_int32(&[*r], &[*x]).map(|_| ()),
            ParamValue::Boolean(x) => inst.set_boolean(&[*r], &[*x]).map(|_| ()),
        };
        status.map_err(|e| fmi_err(archive, &format!("setting `{name}`"), &e, m))?;
    }
    let m = logger::mark();
    inst.enter_initialization_mode(None, 0.0, None)
        .map_err(|e| fmi_err(archive, "enterInitializationMode", &e, m))?;
    inst.exit_initialization_mode()
        .map_err(|e| fmi_err(archive, "exitInitializationMode", &e, m))?;
    let backend = Backend::Fmi3 {
        inst: Box::new(inst),
        _import: Box::new(import),
    };
    Ok((backend, refs, names))
}

/// FMU outputs reported as channels when the archive has them: (FMU name, channel name).
/// The channel names are `timeseries.csv`'s ([`columns`]).
pub const FMU_CHANNELS: [(&str, &str); 6] = [
    ("reference.angle", columns::REFERENCE_CHANNEL),
    ("recruitment.level", columns::RECRUITMENT_LEVEL),
    ("supply.rail_pressure", columns::SUPPLY_PRESSURE),
    ("supply.flow", columns::SUPPLY_FLOW),
    ("power.fluid", columns::FLUID_POWER),
    ("power.mechanical", columns::MECHANICAL_POWER),
];

impl MuscleDriver for FmuDriver {
    fn fiber_count(&self) -> usize {
        self.refs.tension.len()
    }

    fn channels(&self) -> Vec<String> {
        self.channels.columns.clone()
    }

    /// One getter call for the real channels and one for the integer one
    /// (`recruitment.level`), into buffers sized at [`FmuDriver::open`]: no lookup, no
    /// allocation per step.
    fn read_channels(&mut self, out: &mut [f64]) -> Result<()> {
        let c = &mut self.channels;
        let status = match &mut self.backend {
            Backend::Fmi2 { inst, .. } => inst
                .get_real(&c.real_refs, &mut c.reals)
                .and_then(|_| inst.get_integer(&c.int_refs, &mut c.ints))
                .map(|_| ())
                .map_err(|e| format!("{e:?}")),
            Backend::Fmi3 { inst, .. } => inst
                .get_float64(&c.real_refs, &mut c.reals)
                .and_then(|_| inst.get_int32(&c.int_refs, &mut c.ints))
                .map(|_| ())
                .map_err(|e| format!("{e:?}")),
        };
        status.map_err(|e| {
            err(
                &self.archive,
                format!("reading the channels at t = {} s: {e}", self.time),
            )
        })?;
        for (o, slot) in out.iter_mut().zip(&c.slots) {
            *o = match *slot {
                Ok(i) => c.reals[i],
                Err(i) => c.ints[i] as f64,
            };
        }
        Ok(())
    }

    fn step(&mut self, inputs: &DriverInputs<'_>, out: &mut [FiberOutput]) -> Result<()> {
        let n = self.fiber_count();
        if inputs.chords.len() != n || inputs.chord_rates.len() != n || out.len() != n {
            return Err(TestbedError::invalid(
                "chords",
                inputs.chords.len(),
                format!("the FMU drives {n} fibers"),
            ));
        }
        self.real_in[0] = inputs.joint_angle;
        self.real_in[1] = inputs.joint_rate;
        self.real_in[2..2 + n].copy_from_slice(inputs.chords);
        self.real_in[2 + n..].copy_from_slice(inputs.chord_rates);
        // per step: no allocation, no lookup (the value references were resolved at
        // `open`); the error path alone formats
        let (archive, time) = (&self.archive, self.time);
        let mark = logger::mark();
        let e = |what: &str, x: &dyn std::fmt::Debug| {
            err(
                archive,
                format!("{what} at t = {time} s: {}", logger::with_reason(x, mark)),
            )
        };
        let (slack, slack_fmi2) = (&mut self.slack, &mut self.slack_fmi2);
        match &mut self.backend {
            Backend::Fmi2 { inst, .. } => {
                inst.set_real(&self.real_in_refs, &self.real_in)
                    .map_err(|x| e("setReal", &x))?;
                inst.do_step(self.time, inputs.dt, true)
                    .map_err(|x| e("doStep", &x))?;
                inst.get_real(&self.real_out_refs, &mut self.real_out)
                    .map_err(|x| e("getReal", &x))?;
                inst.get_boolean(&self.refs.slack, slack_fmi2)
                    .map_err(|x| e("getBoolean", &x))?;
                for (s, &v) in slack.iter_mut().zip(slack_fmi2.iter()) {
                    *s = v != 0;
                }
            }
            Backend::Fmi3 { inst, .. } => {
                inst.set_float64(&self.real_in_refs, &self.real_in)
                    .map_err(|x| e("setFloat64", &x))?;
                let (mut ev, mut term, mut early, mut last) = (false, false, false, 0.0);
                inst.do_step(
                    self.time, inputs.dt, true, &mut ev, &mut term, &mut early, &mut last,
                )
                .map_err(|x| e("doStep", &x))?;
                if term {
                    return Err(e("doStep", &"the FMU asked to terminate"));
                }
                inst.get_float64(&self.real_out_refs, &mut self.real_out)
                    .map_err(|x| e("getFloat64", &x))?;
                inst.get_boolean(&self.refs.slack, slack)
                    .map_err(|x| e("getBoolean", &x))?;
            }
        }
        self.time += inputs.dt;
        for (i, o) in out.iter_mut().enumerate() {
            *o = FiberOutput {
                tension: self.real_out[i],
                own_length: self.real_out[n + i],
                slack: self.slack[i],
            };
        }
        Ok(())
    }
}
