//! Writes `ssp/HydraulicArm.ssp`: the FMI 2 archives of the controller, the bundle and
//! the arm wired as a system in SSP 1.0 (`hydromuscle_fmu::ssp`).
//!
//! Usage: `hydromuscle-fmu-ssp [--fmu-dir DIR] [--out FILE]` (defaults `build/fmu`,
//! `ssp/HydraulicArm.ssp`); the archives must be packaged first.

use std::path::PathBuf;

fn main() {
    let mut fmu_dir = PathBuf::from("build/fmu");
    let mut out = PathBuf::from("ssp/HydraulicArm.ssp");
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        if a == "--version" || a == "-V" {
            println!("hydromuscle-fmu-ssp {}", env!("CARGO_PKG_VERSION"));
            return;
        }
        match (a.as_str(), args.next()) {
            ("--fmu-dir", Some(v)) => fmu_dir = PathBuf::from(v),
            ("--out", Some(v)) => out = PathBuf::from(v),
            _ => {
                eprintln!("usage: hydromuscle-fmu-ssp [--fmu-dir DIR] [--out FILE] [--version]");
                std::process::exit(2);
            }
        }
    }
    match hydromuscle_fmu::ssp::write_ssp(&fmu_dir, &out) {
        Ok(p) => println!("{}", p.display()),
        Err(e) => {
            eprintln!("hydromuscle-fmu-ssp: {e}");
            std::process::exit(1);
        }
    }
}
