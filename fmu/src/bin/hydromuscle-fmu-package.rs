//! Writes the FMI 2 and FMI 3 archives of every model the library serves
//! (`HydraulicMuscleBundle`, `MuscleArm`, `RecruitmentController`: `<Model>-fmi2.fmu`,
//! `<Model>-fmi3.fmu`), each with the same shared library under its model's name.
//!
//! Usage: `hydromuscle-fmu-package [--lib PATH] [--out DIR]`. The library defaults to
//! `libhydromuscle_fmu.so` next to this executable (both land in cargo's target folder),
//! the output folder to `build/fmu`.

use std::path::{Path, PathBuf};

use hydromuscle_fmu::dispatch::SERVED;
use hydromuscle_fmu::model::FmuModel;
use hydromuscle_fmu::with_served;
use hydromuscle_fmu::package::{REFERENCE_RECORD_EVERY, documentation_html, write_archive};
use hydromuscle_fmu::simulate;
use hydromuscle_fmu::types::FmiVersion;

fn main() {
    let mut lib: Option<PathBuf> = None;
    let mut out = PathBuf::from("build/fmu");
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--lib" => lib = args.next().map(PathBuf::from),
            "--out" => out = args.next().map(PathBuf::from).unwrap_or(out),
            "-h" | "--help" => {
                println!("usage: hydromuscle-fmu-package [--lib PATH] [--out DIR]");
                return;
            }
            other => {
                eprintln!("unknown argument `{other}` (try --help)");
                std::process::exit(2);
            }
        }
    }
    let lib = lib.unwrap_or_else(|| {
        let exe = std::env::current_exe().expect("current executable");
        exe.parent()
            .expect("executable folder")
            .join("libhydromuscle_fmu.so")
    });
    if !lib.is_file() {
        eprintln!(
            "shared library {} not found: build it with `cargo build --release -p hydromuscle-fmu`",
            lib.display()
        );
        std::process::exit(1);
    }
    for served in SERVED {
        let written = with_served!(served, M => package::<M>(&lib, &out));
        match written {
            Ok(paths) => {
                for p in paths {
                    println!("{}", p.display());
                }
            }
            Err(e) => {
                eprintln!("{}: {e}", served.model_name());
                std::process::exit(1);
            }
        }
    }
}

/// Both archives of model `M`: its default experiment's reference results, its
/// documentation page, the library under its name.
fn package<M: FmuModel>(lib: &Path, out: &Path) -> Result<Vec<PathBuf>, String> {
    let e = M::DEFAULT_EXPERIMENT;
    let series = simulate::run::<M>(e.stop, e.step, REFERENCE_RECORD_EVERY, &[])
        .map_err(|e| format!("default experiment failed: {e}"))?;
    let csv = series.to_csv();
    let doc = documentation_html::<M>();
    let mut paths = Vec::new();
    for v in [FmiVersion::Fmi2, FmiVersion::Fmi3] {
        let p = write_archive::<M>(v, lib, out, &doc, &csv)
            .map_err(|e| format!("writing the {v:?} archive failed: {e}"))?;
        paths.push(p);
    }
    Ok(paths)
}
