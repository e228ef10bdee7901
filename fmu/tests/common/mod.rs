//! Helpers shared by the integration tests: locating the built shared library and
//! packaging the archives into a temporary folder.

#![allow(dead_code)]

use std::path::PathBuf;

use hydromuscle_fmu::model_description::FmiVersion;
use hydromuscle_fmu::package::{documentation_html, write_archive};

/// The cdylib cargo built next to the test executable (`target/<profile>/`).
pub fn shared_library() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable");
    let profile_dir = exe
        .parent()
        .and_then(|d| d.parent())
        .expect("target/<profile>");
    let lib = profile_dir.join("libhydromuscle_fmu.so");
    assert!(lib.is_file(), "{} not built", lib.display());
    lib
}

/// Packages both archives into a fresh temporary folder named after `tag`.
pub fn package(tag: &str) -> (PathBuf, PathBuf) {
    let dir = std::env::temp_dir().join(format!("hydromuscle-fmu-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let lib = shared_library();
    let doc = documentation_html();
    let a2 = write_archive(FmiVersion::Fmi2, &lib, &dir, &doc, "time\n0\n").expect("fmi2 archive");
    let a3 = write_archive(FmiVersion::Fmi3, &lib, &dir, &doc, "time\n0\n").expect("fmi3 archive");
    (a2, a3)
}
