//! Writes the `.fmu` archives: modelDescription.xml at the root, the shared library of
//! each platform under `binaries/<platform folder>/` ([`platform`]),
//! `documentation/index.html`, and the reference results of the default experiment under
//! `documentation/`.

pub mod platform;

use std::io::Write;
use std::path::{Path, PathBuf};

pub use platform::Platform;

use zip::write::SimpleFileOptions;

use crate::model::FmuModel;
use crate::model_description::{fmi2_model_description, fmi3_model_description, xml_escape};
use crate::simulate::Series;
use crate::types::FmiVersion;
use crate::variables::{Causality, Value, VarType};

/// The reference results record every output each this many communication steps of the
/// default experiment.
pub const REFERENCE_RECORD_EVERY: usize = 10;

/// File name of model `M`'s archive.
pub fn archive_name<M: FmuModel>(version: FmiVersion) -> String {
    match version {
        FmiVersion::Fmi2 => format!("{}-fmi2.fmu", M::MODEL_NAME),
        FmiVersion::Fmi3 => format!("{}-fmi3.fmu", M::MODEL_NAME),
    }
}

/// Model `M`'s modelDescription.xml text for `version`.
pub fn model_description<M: FmuModel>(version: FmiVersion) -> String {
    match version {
        FmiVersion::Fmi2 => fmi2_model_description::<M>(),
        FmiVersion::Fmi3 => fmi3_model_description::<M>(),
    }
}

/// Writes model `M`'s archive for `version` into `out_dir`, with the Linux x86-64 shared
/// library `library`, the documentation page and the reference results (`reference_csv`).
/// Returns its path.
pub fn write_archive<M: FmuModel>(
    version: FmiVersion,
    library: &Path,
    out_dir: &Path,
    documentation_html: &str,
    reference_csv: &str,
) -> std::io::Result<PathBuf> {
    let files = [
        (
            "documentation/index.html".to_string(),
            documentation_html.as_bytes().to_vec(),
        ),
        (
            "documentation/reference_results.csv".to_string(),
            reference_csv.as_bytes().to_vec(),
        ),
    ];
    let binaries = [(Platform::X86_64Linux, library.to_path_buf())];
    write_archive_with::<M>(version, &binaries, out_dir, &files)
}

/// Writes model `M`'s archive for `version` into `out_dir`: modelDescription.xml, each
/// (platform, shared library) of `binaries` as `binaries/<folder>/<Model><extension>`,
/// and `files` (archive path, content) in the order given. Returns its path.
pub fn write_archive_with<M: FmuModel>(
    version: FmiVersion,
    binaries: &[(Platform, PathBuf)],
    out_dir: &Path,
    files: &[(String, Vec<u8>)],
) -> std::io::Result<PathBuf> {
    let problems = M::table().problems();
    if !problems.is_empty() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "{}: the variable table is not sound, no archive written:\n{}",
                M::MODEL_NAME,
                problems.join("\n")
            ),
        ));
    }
    std::fs::create_dir_all(out_dir)?;
    let path = out_dir.join(archive_name::<M>(version));
    let file = std::fs::File::create(&path)?;
    let mut z = zip::ZipWriter::new(file);
    let opts = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    z.start_file("modelDescription.xml", opts)?;
    z.write_all(model_description::<M>(version).as_bytes())?;
    for (platform, library) in binaries {
        let lib = std::fs::read(library)?;
        z.start_file(binary_path::<M>(version, *platform), opts)?;
        z.write_all(&lib)?;
    }
    for (name, bytes) in files {
        z.start_file(name.as_str(), opts)?;
        z.write_all(bytes)?;
    }
    z.finish()?;
    Ok(path)
}

/// Where model `M`'s library for `platform` lies in an archive of `version`.
pub fn binary_path<M: FmuModel>(version: FmiVersion, platform: Platform) -> String {
    format!(
        "binaries/{}/{}{}",
        platform.folder(version),
        M::MODEL_NAME,
        platform.extension()
    )
}

/// The paragraph of documentation/index.html that lists the platforms an archive carries
/// (`carried`) and, where it lacks any of [`Platform::ALL`], says so: such an archive
/// is incomplete (its build machine could not build those targets).
pub fn platforms_html<M: FmuModel>(carried: &[Platform]) -> String {
    let name = M::MODEL_NAME;
    let item = |p: Platform| {
        format!(
            "<li>{} (<code>{}</code>): <code>binaries/{}/{name}{ext}</code> (FMI 2), <code>binaries/{}/{name}{ext}</code> (FMI 3)</li>",
            p.description(),
            p.rust_target(),
            p.folder(FmiVersion::Fmi2),
            p.folder(FmiVersion::Fmi3),
            ext = p.extension()
        )
    };
    let mut s = String::from("<h2>Platforms</h2>\n<p>Binaries in this archive:</p><ul>");
    s.extend(carried.iter().map(|&p| item(p)));
    s.push_str("</ul>\n<p>The same sources build each; the tests run every binary (Windows under Wine, Linux ARM64 under QEMU user mode) through each archive's default experiment and a state round trip against the Linux x86-64 one (the repository's docs/platforms.md).</p>\n");
    let missing: Vec<Platform> = Platform::ALL
        .into_iter()
        .filter(|p| !carried.contains(p))
        .collect();
    if !missing.is_empty() {
        let names: Vec<&str> = missing.iter().map(|p| p.description()).collect();
        s.push_str(&format!(
            "<p><strong>Incomplete archive: no binary for {}.</strong> The machine that built it could not build that target (see the repository's docs/platforms.md).</p>\n",
            xml_escape(&names.join(", "))
        ));
    }
    s
}

/// Folder of the FMI-LS-REF layered standard in an archive (its manifest and the
/// reference files).
pub const LS_REF_DIR: &str = "extra/org.fmi-standard.fmi-ls-ref";

/// The outputs `{Model}_ref.csv` shows: [`FmuModel::REFERENCE_OUTPUTS`], or the first ten.
pub fn reference_outputs<M: FmuModel>() -> Vec<String> {
    if M::REFERENCE_OUTPUTS.is_empty() {
        M::table()
            .variables()
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .take(10)
            .map(|v| v.name.clone())
            .collect()
    } else {
        M::REFERENCE_OUTPUTS.iter().map(|s| s.to_string()).collect()
    }
}

/// The reference results in the layout of the FMI Cross-Check rules (FMI compatibility
/// information, rules 4.1 sec 9.1.4 and appendix B), with the FMI-LS-REF manifest that
/// names their roles, all under [`LS_REF_DIR`]:
///
/// - `{Model}_ref.csv`: time and at most ten important outputs of the default
///   experiment, names quoted, numbers unquoted, booleans 0/1;
/// - `{Model}_ref.opt`: `StartTime`, `StopTime`, `StepSize`, `RelTol` and
///   `OutputIntervalLength` to reproduce them;
/// - `{Model}_in.csv`: the inputs (held at their start values over the experiment);
/// - `fmi-ls-manifest.xml` (FMI-LS-REF 1.0.0-alpha.1): each file's MIME type and role.
///
/// `series` is the default experiment recorded every [`REFERENCE_RECORD_EVERY`] steps
/// (`simulate::run`); `tested_with` lists the importers the archives are tested with, for
/// `documentation/fmi-ls-ref.html`. Returns (archive path, content).
pub fn reference_files<M: FmuModel>(
    series: &Series,
    tested_with: &[String],
) -> Result<Vec<(String, Vec<u8>)>, String> {
    let name = M::MODEL_NAME;
    let outputs = reference_outputs::<M>();
    if outputs.len() > 10 {
        return Err(format!(
            "{name}: {} reference outputs, the rules recommend at most 10",
            outputs.len()
        ));
    }
    let csv = reference_csv::<M>(series, &outputs)?;
    Ok(vec![
        (
            format!("{LS_REF_DIR}/fmi-ls-manifest.xml"),
            ls_ref_manifest::<M>(outputs.len()).into_bytes(),
        ),
        (format!("{LS_REF_DIR}/{name}_ref.csv"), csv.into_bytes()),
        (
            format!("{LS_REF_DIR}/{name}_ref.opt"),
            reference_opt::<M>().into_bytes(),
        ),
        (
            format!("{LS_REF_DIR}/{name}_in.csv"),
            reference_inputs_csv::<M>().into_bytes(),
        ),
        (
            "documentation/fmi-ls-ref.html".to_string(),
            ls_ref_html::<M>(&outputs, tested_with).into_bytes(),
        ),
    ])
}

/// The reference results' output interval: [`REFERENCE_RECORD_EVERY`] communication
/// steps of the default experiment, in s.
fn reference_interval<M: FmuModel>() -> f64 {
    M::DEFAULT_EXPERIMENT.step * REFERENCE_RECORD_EVERY as f64
}

/// `{Model}_ref.csv`: time and `outputs` of `series`, names quoted, numbers unquoted.
fn reference_csv<M: FmuModel>(series: &Series, outputs: &[String]) -> Result<String, String> {
    let name = M::MODEL_NAME;
    let mut columns = vec![series.column("time").ok_or("the series has no time")?];
    for o in outputs {
        columns.push(
            series
                .column(o)
                .ok_or_else(|| format!("{name}: no output `{o}` in the series"))?,
        );
    }
    let mut csv = std::iter::once("time".to_string())
        .chain(outputs.iter().cloned())
        .map(|n| format!("\"{n}\""))
        .collect::<Vec<_>>()
        .join(",");
    csv.push('\n');
    for r in 0..columns[0].len() {
        let row: Vec<String> = columns.iter().map(|c| format!("{:?}", c[r])).collect();
        csv.push_str(&row.join(","));
        csv.push('\n');
    }
    Ok(csv)
}

/// `{Model}_ref.opt`: the Cross-Check options that reproduce the reference results.
fn reference_opt<M: FmuModel>() -> String {
    let e = M::DEFAULT_EXPERIMENT;
    format!(
        "StartTime, {:?}\nStopTime, {:?}\nStepSize, {:?}\nRelTol, 0.0001\nOutputIntervalLength, {:?}\n",
        e.start,
        e.stop,
        e.step,
        reference_interval::<M>()
    )
}

/// `{Model}_in.csv`: every input at its start value, at the start and the stop time.
fn reference_inputs_csv<M: FmuModel>() -> String {
    let e = M::DEFAULT_EXPERIMENT;
    let inputs: Vec<_> = M::table()
        .variables()
        .iter()
        .filter(|v| v.causality == Causality::Input)
        .collect();
    let mut input_csv = std::iter::once("\"time\"".to_string())
        .chain(inputs.iter().map(|v| format!("\"{}\"", v.name)))
        .collect::<Vec<_>>()
        .join(",");
    input_csv.push('\n');
    for t in [e.start, e.stop] {
        let mut row = vec![format!("{t:?}")];
        for v in &inputs {
            row.push(match v.start {
                Some(Value::Real(x)) => format!("{x:?}"),
                Some(Value::Integer(i)) => i.to_string(),
                Some(Value::Boolean(b)) => (b as i32).to_string(),
                None => "0".to_string(),
            });
        }
        input_csv.push_str(&row.join(","));
        input_csv.push('\n');
    }
    input_csv
}

/// `fmi-ls-manifest.xml` (FMI-LS-REF 1.0.0-alpha.1): each reference file's MIME type
/// and role; `n_outputs` is the number of outputs `{Model}_ref.csv` shows.
fn ls_ref_manifest<M: FmuModel>(n_outputs: usize) -> String {
    let name = M::MODEL_NAME;
    let e = M::DEFAULT_EXPERIMENT;
    let interval = reference_interval::<M>();
    let related = |ty: &str, source: &str, role: &str, description: &str| {
        format!(
            "  <Related type=\"{ty}\" source=\"{}\" role=\"{role}\" description=\"{}\"/>\n",
            xml_escape(source),
            xml_escape(description)
        )
    };
    let mut manifest = String::from(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiReferences xmlns:fmi-ls=\"http://fmi-standard.org/fmi-ls-manifest\" fmi-ls:fmi-ls-name=\"org.fmi-standard.fmi-ls-ref\" fmi-ls:fmi-ls-version=\"1.0.0-alpha.1\" fmi-ls:fmi-ls-description=\"Layered Standard providing information on related files included in an FMU.\">\n",
    );
    manifest.push_str(&related("text/csv", &format!("{name}_ref.csv"), "result", &format!("Reference results of the default experiment ({} .. {} s, step {} s): time and {n_outputs} outputs every {interval} s (FMI Cross-Check rules)", e.start, e.stop, e.step)));
    manifest.push_str(&related("text/csv", &format!("{name}_ref.opt"), "experiment/validation", "FMI Cross-Check options that reproduce the reference results: StartTime, StopTime, StepSize, RelTol, OutputIntervalLength"));
    manifest.push_str(&related(
        "text/csv",
        &format!("{name}_in.csv"),
        "testcase",
        "Inputs of the reference run (held at their start values)",
    ));
    manifest.push_str(&related(
        "text/csv",
        "../../documentation/reference_results.csv",
        "result",
        "Every output of the default experiment at the same interval",
    ));
    manifest.push_str(&related(
        "text/html",
        "../../documentation/index.html",
        "document",
        "Modes, conventions and every variable",
    ));
    manifest.push_str(&related(
        "text/plain",
        "../../documentation/licenses/license.txt",
        "document",
        "Licences of this code and of the statically linked crates",
    ));
    manifest.push_str("</fmiReferences>\n");
    manifest
}

/// `documentation/fmi-ls-ref.html`: what the reference files are, and the importers the
/// archives are tested with (`tested_with`).
fn ls_ref_html<M: FmuModel>(outputs: &[String], tested_with: &[String]) -> String {
    let name = M::MODEL_NAME;
    let e = M::DEFAULT_EXPERIMENT;
    let interval = reference_interval::<M>();
    let tested: String = tested_with
        .iter()
        .map(|t| format!("<li>{}</li>", xml_escape(t)))
        .collect();
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{name}: reference results</title></head><body>\n<h1>{name}: reference results (FMI-LS-REF)</h1>\n<p>The folder <code>{LS_REF_DIR}/</code> holds the reference results of the default experiment in the layout of the FMI Cross-Check rules: <code>{name}_ref.csv</code> (time and {} outputs: {}), <code>{name}_ref.opt</code> (start {} s, stop {} s, communication step {} s, output interval {interval} s), <code>{name}_in.csv</code> (the inputs, at their start values), and <code>fmi-ls-manifest.xml</code>, which names each file's role. <code>documentation/reference_results.csv</code> has every output. The results come from this library's own master loop (FMI 2 calls in process, the communication points t<sub>k</sub> = t<sub>0</sub> + k h); an importer stepping the same grid gets them to the last bit, because the model counts integer nanoseconds.</p>\n<p>Tested with (scripts/test.sh loads the binary in each):</p><ul>{tested}</ul>\n</body></html>\n",
        outputs.len(),
        xml_escape(&outputs.join(", ")),
        e.start,
        e.stop,
        e.step
    )
}

/// documentation/index.html of an archive with the Linux x86-64 library only
/// ([`write_archive`]): [`documentation_html_with`] for that platform.
pub fn documentation_html<M: FmuModel>() -> String {
    documentation_html_with::<M>(&[Platform::X86_64Linux])
}

/// documentation/index.html: the model's own page (`FmuModel::DOCUMENTATION_HTML`),
/// every variable of its table, and the platforms the archive carries (`carried`,
/// [`platforms_html`]).
pub fn documentation_html_with<M: FmuModel>(carried: &[Platform]) -> String {
    let esc = xml_escape;
    let t = M::table();
    let name = M::MODEL_NAME;
    let mut s = format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{name}</title>\
         <style>body{{font-family:sans-serif;max-width:70em}}td,th{{border:1px solid #ccc;padding:2px 6px}}table{{border-collapse:collapse}}</style>\
         </head><body>\n<h1>{name}</h1>\n{}\n<h2>Variables</h2>\n<table><tr><th>vr</th><th>name</th><th>causality</th>\
         <th>variability</th><th>type</th><th>unit (display)</th><th>start</th><th>range</th><th>description</th></tr>\n",
        M::DOCUMENTATION_HTML.trim_end()
    );
    for v in t.variables() {
        let (ty, unit) = match v.ty {
            VarType::Real { unit } => {
                let u = t.unit(unit).expect("unit in the table's units (tested)");
                let d: Vec<&str> = u.display.iter().map(|(n, _)| *n).collect();
                (
                    "Real",
                    if d.is_empty() {
                        unit.to_string()
                    } else {
                        format!("{unit} ({})", d.join(", "))
                    },
                )
            }
            VarType::Integer => ("Integer", String::new()),
            VarType::Boolean => ("Boolean", String::new()),
        };
        let start = match v.start {
            Some(Value::Real(x)) => format!("{x}"),
            Some(Value::Integer(i)) => i.to_string(),
            Some(Value::Boolean(b)) => b.to_string(),
            None => String::new(),
        };
        let range = match (v.min, v.max) {
            (None, None) => String::new(),
            (a, b) => format!(
                "[{}, {}]",
                a.map(|x| x.to_string()).unwrap_or("-inf".into()),
                b.map(|x| x.to_string()).unwrap_or("inf".into())
            ),
        };
        s.push_str(&format!(
            "<tr><td>{}</td><td><code>{}</code></td><td>{}</td><td>{}</td><td>{ty}</td><td>{}</td><td>{start}</td><td>{range}</td><td>{}</td></tr>\n",
            v.vr,
            esc(&v.name),
            v.causality.as_str(),
            v.variability.as_str(),
            esc(&unit),
            esc(&v.description)
        ));
    }
    let step_ms = M::DEFAULT_EXPERIMENT.step * 1e3;
    let interval_ms = step_ms * REFERENCE_RECORD_EVERY as f64;
    s.push_str("</table>\n");
    s.push_str(&platforms_html::<M>(carried));
    s.push_str(&format!("<p>Reference results of the default experiment: <code>reference_results.csv</code> (every output, {interval_ms} ms interval, {step_ms} ms communication step); in the layout of the FMI Cross-Check rules with the FMI-LS-REF manifest: <a href=\"fmi-ls-ref.html\">fmi-ls-ref.html</a>. Licences: <a href=\"licenses/license.txt\">licenses/license.txt</a>.</p>\n</body></html>\n"));
    s
}
