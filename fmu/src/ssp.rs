//! `ssp/HydraulicArm.ssp`: the three FMI 2 archives (controller, bundle, arm) wired as a
//! system in SSP 1.0 (System Structure and Parameterization, Modelica Association:
//! `SystemStructure.ssd` with the connections and their units, `.ssv` parameter sets).
//! SSP 1.0 because the system tools this was tested with read it: libcosim's parser
//! (`ssd:`, `ssc:`, `ssv:` prefixes, `ssc:Real` connector types) and `fmpy.ssp` (the
//! `http://ssp-standard.org/SSP1/...` namespaces, validated against the SSP 1.0 XSDs).
//!
//! The description is generated from the connection table below and the models'
//! variable tables, so it cannot name a variable the archives lack or give it another
//! type or unit: every connection starts at an output and ends at an input of the same
//! type and unit, or the archive is not written.
//!
//! Parameters (SSP 1.0 sec 5.3.3: every binding applies, later ones win, and a system's
//! bindings take precedence over its components'):
//!
//! - component bindings hold what the wiring needs: `resources/Bundle.ssv` (external
//!   plant, external controller), `resources/Controller.ssv` (the rig's chapter 2 lift
//!   tuning for the load, hardware ultimate-gain set, as the shipped scenarios);
//! - system bindings hold the experiment: the load (`resources/load_<m>kg.ssv`, the five
//!   loads of sec 2.6.1) and the recruitment (`resources/recruitment_vr.ssv`, `_sem.ssv`);
//!   the description binds 4.54 kg and variable recruitment, the others are alternatives
//!   in the package for a tool or user to bind instead.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use zip::write::SimpleFileOptions;

use crate::dispatch::Served;
use crate::model::FmuModel;
use crate::model_description::{metadata_attributes, xml_escape};
use crate::package::archive_name;
use crate::types::FmiVersion;
use crate::variables::{Causality, UnitDef, Value, VarType};
use crate::with_served;

/// A component of the system: its name in the SSD and its model.
pub const COMPONENTS: [(&str, Served); 3] = [
    ("Controller", Served::Controller),
    ("Bundle", Served::Bundle),
    ("Arm", Served::Arm),
];

/// The connections: (start component, output) -> (end component, input).
pub const CONNECTIONS: &[(&str, &str, &str, &str)] = &[
    ("Arm", "arm.angle", "Controller", "angle"),
    ("Arm", "arm.angle", "Bundle", "angle"),
    ("Arm", "arm.angular_rate", "Bundle", "angular_rate"),
    ("Bundle", "bundle.tension", "Arm", "bundle.tension"),
    (
        "Bundle",
        "unit[1].pressure",
        "Controller",
        "unit[1].pressure",
    ),
    (
        "Bundle",
        "unit[2].pressure",
        "Controller",
        "unit[2].pressure",
    ),
    (
        "Bundle",
        "unit[3].pressure",
        "Controller",
        "unit[3].pressure",
    ),
    (
        "Bundle",
        "supply.rail_pressure",
        "Controller",
        "supply.rail_pressure",
    ),
    (
        "Controller",
        "unit[1].valve_command",
        "Bundle",
        "unit[1].valve_command_input",
    ),
    (
        "Controller",
        "unit[2].valve_command",
        "Bundle",
        "unit[2].valve_command_input",
    ),
    (
        "Controller",
        "unit[3].valve_command",
        "Bundle",
        "unit[3].valve_command_input",
    ),
];

/// A parameter set: file name under `resources/`, set name, description, values
/// (variable names relative to the binding's element).
pub struct ParameterSet {
    /// File name under `resources/`.
    pub file: String,
    /// The set's name.
    pub name: String,
    /// What it sets.
    pub description: String,
    /// (name, value).
    pub values: Vec<(String, Value)>,
}

/// The component bindings (what the wiring needs), by component.
pub fn component_sets() -> Vec<(&'static str, ParameterSet)> {
    vec![
        (
            "Bundle",
            ParameterSet {
                file: "Bundle.ssv".into(),
                name: "external plant and controller".into(),
                description: "The bundle in the system: the arm is the MuscleArm component (plant.mode 0: angle and rate are inputs, the chords follow by Eq 3.2), the valve commands come from the Controller component (controller.mode 3)".into(),
                values: vec![
                    ("plant.mode".into(), Value::Integer(0)),
                    ("controller.mode".into(), Value::Integer(3)),
                ],
            },
        ),
        (
            "Controller",
            ParameterSet {
                file: "Controller.ssv".into(),
                name: "chapter 2 lift tuning".into(),
                description: "The rig's chapter 2 lift tuning for the load (controller.gain_source 1) with the hardware ultimate-gain set (controller.gain_set 1), as the shipped scenarios".into(),
                values: vec![
                    ("controller.gain_source".into(), Value::Integer(1)),
                    ("controller.gain_set".into(), Value::Integer(1)),
                ],
            },
        ),
    ]
}

/// The five loads of sec 2.6.1, kg.
pub const LOADS: [f64; 5] = [0.0, 2.27, 4.54, 6.80, 9.07];

/// The system-level experiment sets: the five loads, and variable recruitment vs the
/// single equivalent muscle. Names are `Component.variable`.
pub fn experiment_sets() -> Vec<ParameterSet> {
    let mut sets: Vec<ParameterSet> = LOADS
        .iter()
        .map(|&m| ParameterSet {
            file: format!("load_{m:.2}kg.ssv"),
            name: format!("load {m:.2} kg"),
            description: format!(
                "Load of {m:.2} kg on the arm (sec 2.6.1); the controller picks its tuning for it"
            ),
            values: vec![
                ("Arm.arm.load_mass".into(), Value::Real(m)),
                ("Controller.arm.load_mass".into(), Value::Real(m)),
            ],
        })
        .collect();
    for (mode, tag, what) in [
        (
            1,
            "vr",
            "variable recruitment: 3 motor units of 2 fibers, orderly state machine (sec 2.5.4)",
        ),
        (
            0,
            "sem",
            "single equivalent muscle: all six fibers on one valve (sec 2.5.2)",
        ),
    ] {
        sets.push(ParameterSet {
            file: format!("recruitment_{tag}.ssv"),
            name: format!("recruitment {tag}"),
            description: format!("Recruitment: {what}"),
            values: vec![
                ("Controller.recruitment.mode".into(), Value::Integer(mode)),
                ("Bundle.recruitment.mode".into(), Value::Integer(mode)),
            ],
        });
    }
    sets
}

/// The experiment sets the description binds (4.54 kg, variable recruitment).
pub const DEFAULT_EXPERIMENT_SETS: [&str; 2] = ["load_4.54kg.ssv", "recruitment_vr.ssv"];

/// The system's default experiment (the bundle archive's: 16 s), s.
pub const STOP_TIME: f64 = 16.0;
/// The communication step, s (the controller's period).
pub const STEP: f64 = 1e-3;

fn served(component: &str) -> Result<Served, String> {
    COMPONENTS
        .iter()
        .find(|(n, _)| *n == component)
        .map(|(_, s)| *s)
        .ok_or_else(|| format!("no component {component}"))
}

/// Causality, type and unit of `variable` of `component`'s model.
fn variable(
    component: &str,
    variable: &str,
) -> Result<(Causality, VarType, Option<&'static UnitDef>), String> {
    let s = served(component)?;
    with_served!(s, M => {
        let t = M::table();
        let v = t
            .by_name(variable)
            .ok_or_else(|| format!("{component} ({}) has no variable `{variable}`", M::MODEL_NAME))?;
        let unit = match v.ty {
            VarType::Real { unit } => t.unit(unit),
            _ => None,
        };
        Ok((v.causality, v.ty, unit))
    })
}

fn type_element(ty: VarType) -> String {
    match ty {
        VarType::Real { unit } => format!("<ssc:Real unit=\"{}\"/>", xml_escape(unit)),
        VarType::Integer => "<ssc:Integer/>".into(),
        VarType::Boolean => "<ssc:Boolean/>".into(),
    }
}

/// A connector of a component: name, kind (`input`, `output`), type.
pub type Connector = (String, &'static str, VarType);

/// Checks every connection (output to input, same type and unit); returns each
/// component's connectors in first-use order.
pub fn connectors() -> Result<Vec<(&'static str, Vec<Connector>)>, String> {
    let mut out: Vec<(&str, Vec<Connector>)> =
        COMPONENTS.iter().map(|(n, _)| (*n, Vec::new())).collect();
    for &(sc, so, ec, ei) in CONNECTIONS {
        let (c1, t1, _) = variable(sc, so)?;
        let (c2, t2, _) = variable(ec, ei)?;
        if c1 != Causality::Output {
            return Err(format!("{sc}.{so} is a {}, not an output", c1.as_str()));
        }
        if c2 != Causality::Input {
            return Err(format!("{ec}.{ei} is a {}, not an input", c2.as_str()));
        }
        if t1 != t2 {
            return Err(format!("{sc}.{so} is {t1:?} but {ec}.{ei} is {t2:?}"));
        }
        for (c, n, kind, t) in [(sc, so, "output", t1), (ec, ei, "input", t2)] {
            let list = &mut out.iter_mut().find(|(x, _)| *x == c).expect("component").1;
            if !list.iter().any(|(x, _, _)| x == n) {
                list.push((n.to_string(), kind, t));
            }
        }
    }
    Ok(out)
}

/// Checks a parameter set against the models (every name a parameter of the right
/// type, within its range); `prefixed`: names are `Component.variable`.
fn check_set(set: &ParameterSet, component: Option<&str>) -> Result<(), String> {
    for (name, value) in &set.values {
        let (c, v) = match component {
            Some(c) => (c, name.as_str()),
            None => name
                .split_once('.')
                .ok_or_else(|| format!("{}: `{name}` names no component", set.file))?,
        };
        let s = served(c)?;
        with_served!(s, M => {
            let var = M::table()
                .by_name(v)
                .ok_or_else(|| format!("{}: {c} has no variable `{v}`", set.file))?;
            if var.causality != Causality::Parameter || !value.is_of(var.ty) {
                return Err(format!("{}: `{name}` is not a {} parameter of {c}", set.file, match value { Value::Real(_) => "real", Value::Integer(_) => "integer", Value::Boolean(_) => "boolean" }));
            }
            let x = match *value { Value::Real(x) => x, Value::Integer(i) => i as f64, Value::Boolean(_) => 0.0 };
            if var.min.is_some_and(|m| x < m) || var.max.is_some_and(|m| x > m) {
                return Err(format!("{}: `{name}` = {x} is outside [{:?}, {:?}]", set.file, var.min, var.max));
            }
        });
    }
    Ok(())
}

/// SSP's top-level metadata (`author`, `fileversion`, `copyright`, `license`,
/// `generationTool`, `generationDateAndTime`): the archives' (FMI's `version` is
/// `fileversion` here; `version` is the SSP format's).
fn ssp_metadata() -> String {
    metadata_attributes().replacen(" version=\"", " fileversion=\"", 1)
}

/// The `.ssv` text of a parameter set (SSP 1.0 SystemStructureParameterValues).
pub fn ssv(set: &ParameterSet) -> String {
    let mut s = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<ssv:ParameterSet xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\" xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" version=\"1.0\" name=\"{}\" description=\"{}\"{}>\n  <ssv:Parameters>\n",
        xml_escape(&set.name),
        xml_escape(&set.description),
        ssp_metadata()
    );
    for (name, value) in &set.values {
        let v = match *value {
            Value::Real(x) => format!("<ssv:Real value=\"{x:?}\"/>"),
            Value::Integer(i) => format!("<ssv:Integer value=\"{i}\"/>"),
            Value::Boolean(b) => format!("<ssv:Boolean value=\"{b}\"/>"),
        };
        let _ = writeln!(
            s,
            "    <ssv:Parameter name=\"{}\">{v}</ssv:Parameter>",
            xml_escape(name)
        );
    }
    s.push_str("  </ssv:Parameters>\n</ssv:ParameterSet>\n");
    s
}

fn unit_definitions(units: &[&UnitDef]) -> String {
    let mut s = String::from("  <ssd:Units>\n");
    for u in units {
        let names = ["kg", "m", "s", "A", "rad"];
        let mut base = String::new();
        for (n, e) in names.iter().zip(u.base) {
            if e != 0 {
                let _ = write!(base, " {n}=\"{e}\"");
            }
        }
        let _ = writeln!(
            s,
            "    <ssc:Unit name=\"{}\"><ssc:BaseUnit{base}/></ssc:Unit>",
            xml_escape(u.name)
        );
    }
    s.push_str("  </ssd:Units>\n");
    s
}

/// `SystemStructure.ssd`.
pub fn system_structure() -> Result<String, String> {
    let conns = connectors()?;
    for (c, set) in component_sets() {
        check_set(&set, Some(c))?;
    }
    let experiments = experiment_sets();
    for set in &experiments {
        check_set(set, None)?;
    }
    let mut units: Vec<&'static UnitDef> = Vec::new();
    let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        x,
        "<ssd:SystemStructureDescription xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\" xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" xmlns:osp=\"http://opensimulationplatform.com/SSP/OSPAnnotations\" version=\"1.0\" name=\"HydraulicArm\" description=\"{}\"{}>",
        xml_escape(
            "The thesis's rig as a system of three FMUs: RecruitmentController (state machine and angle controller) -> HydraulicMuscleBundle (valves, supply, motor units, fibers) -> MuscleArm (arm, load, Scotch yoke), fed back by the arm angle and the unit and supply pressures"
        ),
        ssp_metadata()
    );
    x.push_str("  <ssd:System name=\"HydraulicArm\" description=\"Chapter 2 lift (sec 2.6.1): 1/4 Hz, -25..+5 deg\">\n");
    x.push_str("    <ssd:ParameterBindings>\n");
    for f in DEFAULT_EXPERIMENT_SETS {
        let _ = writeln!(x, "      <ssd:ParameterBinding source=\"resources/{f}\"/>");
    }
    x.push_str("    </ssd:ParameterBindings>\n    <ssd:Elements>\n");
    let sets = component_sets();
    for ((name, served), (_, cs)) in COMPONENTS.iter().zip(&conns) {
        let file = with_served!(*served, M => archive_name::<M>(FmiVersion::Fmi2));
        let _ = writeln!(
            x,
            "      <ssd:Component name=\"{name}\" type=\"application/x-fmu-sharedlibrary\" source=\"resources/{file}\">"
        );
        x.push_str("        <ssd:Connectors>\n");
        for (n, kind, ty) in cs {
            if let (_, _, Some(u)) = variable(name, n)?
                && !units.iter().any(|x| x.name == u.name)
            {
                units.push(u);
            }
            let _ = writeln!(
                x,
                "          <ssd:Connector name=\"{}\" kind=\"{kind}\">{}</ssd:Connector>",
                xml_escape(n),
                type_element(*ty)
            );
        }
        x.push_str("        </ssd:Connectors>\n");
        if let Some((_, set)) = sets.iter().find(|(c, _)| c == name) {
            let _ = writeln!(
                x,
                "        <ssd:ParameterBindings>\n          <ssd:ParameterBinding source=\"resources/{}\"/>\n        </ssd:ParameterBindings>",
                set.file
            );
        }
        x.push_str("      </ssd:Component>\n");
    }
    x.push_str("    </ssd:Elements>\n    <ssd:Connections>\n");
    for &(sc, so, ec, ei) in CONNECTIONS {
        let _ = writeln!(
            x,
            "      <ssd:Connection startElement=\"{sc}\" startConnector=\"{}\" endElement=\"{ec}\" endConnector=\"{}\"/>",
            xml_escape(so),
            xml_escape(ei)
        );
    }
    x.push_str("    </ssd:Connections>\n  </ssd:System>\n");
    x.push_str(&unit_definitions(&units));
    let _ = writeln!(
        x,
        "  <ssd:DefaultExperiment startTime=\"0.0\" stopTime=\"{STOP_TIME:?}\">\n    <ssd:Annotations>\n      <ssc:Annotation type=\"com.opensimulationplatform\">\n        <osp:Algorithm><osp:FixedStepAlgorithm baseStepSize=\"{STEP:?}\"/></osp:Algorithm>\n      </ssc:Annotation>\n    </ssd:Annotations>\n  </ssd:DefaultExperiment>"
    );
    x.push_str("</ssd:SystemStructureDescription>\n");
    Ok(x)
}

/// documentation/index.html of the package.
fn documentation() -> String {
    let mut rows = String::new();
    for &(sc, so, ec, ei) in CONNECTIONS {
        let _ = write!(
            rows,
            "<tr><td>{sc}.<code>{}</code></td><td>{ec}.<code>{}</code></td></tr>",
            xml_escape(so),
            xml_escape(ei)
        );
    }
    let sets: String = experiment_sets()
        .iter()
        .map(|s| {
            format!(
                "<li><code>resources/{}</code>: {}</li>",
                s.file,
                xml_escape(&s.description)
            )
        })
        .collect();
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>HydraulicArm</title></head><body>\n<h1>HydraulicArm: controller, bundle and arm as three FMUs</h1>\n<p>SSP 1.0. <code>SystemStructure.ssd</code> wires <code>resources/RecruitmentController-fmi2.fmu</code> (Controller), <code>resources/HydraulicMuscleBundle-fmi2.fmu</code> (Bundle, external plant and external controller) and <code>resources/MuscleArm-fmi2.fmu</code> (Arm). Default experiment: {STOP_TIME} s at a {STEP} s communication step (the controller's period). With a fixed-step master that steps every FMU from the values of the previous communication point (libcosim, fmpy) the valve commands reach the bundle one step after the controller computed them, and the bundle sees the arm one step late: at 1 ms the arm angle stays within a few hundredths of a degree RMS of the single archive with its built-in arm; at 2 ms and more the loop's delay grows (see the repository's README).</p>\n<h2>Connections</h2><table><tr><th>from (output)</th><th>to (input)</th></tr>{rows}</table>\n<h2>Parameter sets</h2><p>Bound by the description: <code>resources/Bundle.ssv</code> and <code>resources/Controller.ssv</code> (components), <code>resources/load_4.54kg.ssv</code> and <code>resources/recruitment_vr.ssv</code> (system). Alternatives to bind instead:</p><ul>{sets}</ul>\n</body></html>\n"
    )
}

/// Writes the package to `out` with the FMI 2 archives from `fmu_dir`.
pub fn write_ssp(fmu_dir: &Path, out: &Path) -> Result<PathBuf, String> {
    let ssd = system_structure()?;
    if let Some(parent) = out.parent() {
        std::fs::create_dir_all(parent).map_err(|e| format!("{}: {e}", parent.display()))?;
    }
    let file = std::fs::File::create(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut z = zip::ZipWriter::new(file);
    let opts = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    let mut put = |name: &str, bytes: &[u8]| -> Result<(), String> {
        z.start_file(name, opts)
            .map_err(|e| format!("{name}: {e}"))?;
        z.write_all(bytes).map_err(|e| format!("{name}: {e}"))
    };
    put("SystemStructure.ssd", ssd.as_bytes())?;
    for (_, s) in COMPONENTS {
        let name = with_served!(s, M => archive_name::<M>(FmiVersion::Fmi2));
        let p = fmu_dir.join(&name);
        let bytes = std::fs::read(&p)
            .map_err(|e| format!("{}: {e} (run the packager first)", p.display()))?;
        put(&format!("resources/{name}"), &bytes)?;
    }
    for (_, set) in component_sets() {
        put(&format!("resources/{}", set.file), ssv(&set).as_bytes())?;
    }
    for set in experiment_sets() {
        put(&format!("resources/{}", set.file), ssv(&set).as_bytes())?;
    }
    put("documentation/index.html", documentation().as_bytes())?;
    z.finish().map_err(|e| format!("{}: {e}", out.display()))?;
    Ok(out.to_path_buf())
}
