//! Writes the FMI 2 and FMI 3 archives of every model the library serves
//! (`HydraulicMuscleBundle`, `MuscleArm`, `RecruitmentController`: `<Model>-fmi2.fmu`,
//! `<Model>-fmi3.fmu`), each with the same shared library under its model's name, and
//! complete to the FMI packaging rules: modelDescription.xml with author, version,
//! copyright, licence, generation tool and time; the icon (FMI 2 `model.png`, FMI 3
//! `terminalsAndIcons/`); `documentation/index.html`; the licence texts of the
//! statically linked crates (`documentation/licenses/license.txt`, one file, from
//! `cargo metadata`); the reference results
//! (`documentation/reference_results.csv`, and the FMI Cross-Check
//! layout with the FMI-LS-REF manifest under `extra/org.fmi-standard.fmi-ls-ref/`).
//!
//! Usage: `hydromuscle-fmu-package [--lib [TUPLE=]PATH ...] [--out DIR] [--metadata FILE]
//! [--tested-with FILE]`. Each `--lib` is the shared library of one platform, named by
//! its FMI 3 platform tuple (`x86_64-linux`, `x86_64-windows`, `aarch64-linux`; a bare
//! PATH is `x86_64-linux`'s); without any, `libhydromuscle_fmu.so` next to this
//! executable (both land in cargo's target folder). An archive without every platform
//! says so in its documentation/index.html, and the packager warns. The output folder
//! defaults to `build/fmu`;
//! `--metadata` is the output of `cargo metadata --format-version 1` (default: run it,
//! offline and locked); `--tested-with` a pip requirements file whose pins name the
//! importers the tests run (listed in `documentation/fmi-ls-ref.html`).

mod icon;
mod licenses;

use std::path::{Path, PathBuf};

use hydromuscle_fmu::dispatch::SERVED;
use hydromuscle_fmu::model::FmuModel;
use hydromuscle_fmu::package::{
    Platform, REFERENCE_RECORD_EVERY, documentation_html_with, reference_files, write_archive_with,
};
use hydromuscle_fmu::simulate;
use hydromuscle_fmu::types::FmiVersion;
use hydromuscle_fmu::with_served;

struct Options {
    /// The shared library of each platform, in [`Platform::ALL`]'s order.
    libs: Vec<(Platform, PathBuf)>,
    out: PathBuf,
    metadata: Option<PathBuf>,
    tested_with: Option<PathBuf>,
}

fn parse_args() -> Result<Options, String> {
    let mut libs: Vec<(Platform, PathBuf)> = Vec::new();
    let mut out = PathBuf::from("build/fmu");
    let (mut metadata, mut tested_with) = (None, None);
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = |what: &str| {
            args.next()
                .map(PathBuf::from)
                .ok_or(format!("{what} needs a value"))
        };
        match a.as_str() {
            "--lib" => libs.push(platform_library(&value("--lib")?)?),
            "--out" => out = value("--out")?,
            "--metadata" => metadata = Some(value("--metadata")?),
            "--tested-with" => tested_with = Some(value("--tested-with")?),
            "-V" | "--version" => {
                println!("hydromuscle-fmu-package {}", env!("CARGO_PKG_VERSION"));
                std::process::exit(0);
            }
            "-h" | "--help" => {
                println!(
                    "usage: hydromuscle-fmu-package [--lib [TUPLE=]PATH ...] [--out DIR] [--metadata FILE] [--tested-with FILE] [--version]"
                );
                std::process::exit(0);
            }
            other => return Err(format!("unknown argument `{other}` (try --help)")),
        }
    }
    if libs.is_empty() {
        let lib = std::env::current_exe()
            .map_err(|e| format!("current executable: {e}"))?
            .parent()
            .ok_or("executable folder")?
            .join("libhydromuscle_fmu.so");
        libs.push((Platform::X86_64Linux, lib));
    }
    for (p, lib) in &libs {
        if !lib.is_file() {
            return Err(format!(
                "{} shared library {} not found: build it with scripts/build-fmu.sh",
                p.description(),
                lib.display()
            ));
        }
    }
    libs.sort_by_key(|(p, _)| Platform::ALL.iter().position(|q| q == p));
    if let Some(w) = libs.windows(2).find(|w| w[0].0 == w[1].0) {
        return Err(format!("--lib names {} twice", w[0].0.tuple()));
    }
    Ok(Options {
        libs,
        out,
        metadata,
        tested_with,
    })
}

/// One `--lib` value: `TUPLE=PATH`, or a bare PATH for Linux x86-64.
fn platform_library(value: &Path) -> Result<(Platform, PathBuf), String> {
    let text = value.to_string_lossy();
    match text.split_once('=') {
        Some((tuple, path)) => {
            let p = Platform::from_tuple(tuple).ok_or_else(|| {
                let known: Vec<&str> = Platform::ALL.iter().map(|p| p.tuple()).collect();
                format!(
                    "--lib {text}: unknown platform `{tuple}` (known: {})",
                    known.join(", ")
                )
            })?;
            Ok((p, PathBuf::from(path)))
        }
        None => Ok((Platform::X86_64Linux, value.to_path_buf())),
    }
}

fn cargo_metadata(path: Option<&Path>) -> Result<String, String> {
    if let Some(p) = path {
        return std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()));
    }
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = std::process::Command::new(cargo)
        .args([
            "metadata",
            "--format-version",
            "1",
            "--locked",
            "--filter-platform",
            "x86_64-unknown-linux-gnu",
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .map_err(|e| format!("running cargo metadata: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "cargo metadata failed: {}",
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    String::from_utf8(out.stdout).map_err(|e| format!("cargo metadata: {e}"))
}

/// The importers the tests run: the pins of the requirements file, and the Rust `fmi`
/// crate's locked version.
fn tested_with(requirements: Option<&Path>, metadata: &str) -> Result<Vec<String>, String> {
    let mut out = Vec::new();
    if let Some(p) = requirements {
        let text = std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()))?;
        for line in text.lines().map(str::trim) {
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let what = match line.split("==").next().unwrap_or("") {
                "fmpy" => {
                    "FMPy (fmpy validate, simulate_fmu, FMU2Slave/FMU3Slave master loops, fmpy.ssp.simulate_ssp)"
                }
                "fmu-manipulation-toolbox" => "FMU Manipulation Toolbox (fmutool -check)",
                "libcosimpy" => {
                    "libcosimpy, the Open Simulation Platform's libcosim (FMI 2: CosimExecution, from_ssp_file)"
                }
                _ => continue,
            };
            out.push(format!("{line}: {what}"));
        }
    }
    let m: serde_json::Value =
        serde_json::from_str(metadata).map_err(|e| format!("cargo metadata: {e}"))?;
    if let Some(v) = m["packages"]
        .as_array()
        .into_iter()
        .flatten()
        .find(|p| p["name"] == "fmi")
        .and_then(|p| p["version"].as_str())
    {
        out.push(format!(
            "fmi=={v} (Rust crate): the rapier testbed's importer, FMI 2 and 3"
        ));
    }
    Ok(out)
}

/// Both archives of model `M`.
fn package<M: FmuModel>(
    o: &Options,
    license_files: &[(String, Vec<u8>)],
    tested: &[String],
) -> Result<Vec<PathBuf>, String> {
    let e = M::DEFAULT_EXPERIMENT;
    let carried: Vec<Platform> = o.libs.iter().map(|(p, _)| *p).collect();
    let series = simulate::run::<M>(e.stop, e.step, REFERENCE_RECORD_EVERY, &[])
        .map_err(|e| format!("default experiment failed: {e}"))?;
    let pictogram = icon::shapes(M::MODEL_NAME);
    let png = icon::png(&icon::raster(&pictogram, 128), 128, 128);
    let mut common = vec![
        (
            "documentation/index.html".to_string(),
            documentation_html_with::<M>(&carried).into_bytes(),
        ),
        (
            "documentation/reference_results.csv".to_string(),
            series.to_csv().into_bytes(),
        ),
        ("documentation/diagram.png".to_string(), png.clone()),
    ];
    common.extend(reference_files::<M>(&series, tested)?);
    common.extend(license_files.iter().cloned());
    let mut paths = Vec::new();
    for v in [FmiVersion::Fmi2, FmiVersion::Fmi3] {
        let mut files = match v {
            FmiVersion::Fmi2 => vec![("model.png".to_string(), png.clone())],
            FmiVersion::Fmi3 => vec![
                (
                    "terminalsAndIcons/terminalsAndIcons.xml".to_string(),
                    icon::terminals_and_icons_xml().into_bytes(),
                ),
                ("terminalsAndIcons/icon.png".to_string(), png.clone()),
                (
                    "terminalsAndIcons/icon.svg".to_string(),
                    icon::svg(&pictogram, M::MODEL_NAME).into_bytes(),
                ),
            ],
        };
        files.extend(common.iter().cloned());
        let p = write_archive_with::<M>(v, &o.libs, &o.out, &files)
            .map_err(|e| format!("writing the {v:?} archive failed: {e}"))?;
        paths.push(p);
    }
    Ok(paths)
}

fn run() -> Result<(), String> {
    let o = parse_args()?;
    let metadata = cargo_metadata(o.metadata.as_deref())?;
    let crates = licenses::linked_crates(&metadata, "hydromuscle-fmu")?;
    let tested = tested_with(o.tested_with.as_deref(), &metadata)?;
    let missing: Vec<&str> = Platform::ALL
        .iter()
        .filter(|p| !o.libs.iter().any(|(q, _)| q == *p))
        .map(|p| p.description())
        .collect();
    if !missing.is_empty() {
        eprintln!(
            "hydromuscle-fmu-package: warning: INCOMPLETE archives: no binary for {} (their documentation/index.html says so)",
            missing.join(", ")
        );
    }
    for served in SERVED {
        let name = served.model_name();
        let mut files: Vec<String> = Vec::new();
        for (p, _) in &o.libs {
            let file = format!("{name}{}", p.extension());
            if !files.contains(&file) {
                files.push(file);
            }
        }
        let binary = files.join(", ");
        let lic = licenses::license_files(&crates, &binary);
        let paths = with_served!(served, M => package::<M>(&o, &lic, &tested))
            .map_err(|e| format!("{name}: {e}"))?;
        for p in paths {
            println!("{}", p.display());
        }
    }
    Ok(())
}

fn main() {
    if let Err(e) = run() {
        eprintln!("hydromuscle-fmu-package: {e}");
        std::process::exit(1);
    }
}
