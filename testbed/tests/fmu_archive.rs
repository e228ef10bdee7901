//! Unpacking FMU archives: good FMI 2 / FMI 3 layouts unpack; escaping entries, links,
//! missing model descriptions and missing platform binaries are rejected by name.

use hydromuscle_testbed::TestbedError;
use hydromuscle_testbed::fmu_archive::{FmiVersion, platform_folder, unpack};
use std::io::Write;
use std::path::PathBuf;
use zip::write::SimpleFileOptions;

fn scratch(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("hydromuscle-testbed-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn model_description(version: &str) -> String {
    format!(
        "<?xml version=\"1.0\"?>\n<fmiModelDescription fmiVersion=\"{version}\" modelName=\"HydraulicMuscleBundle\">\n  <CoSimulation modelIdentifier=\"HydraulicMuscleBundle\"/>\n</fmiModelDescription>\n"
    )
}

fn write_zip(path: &PathBuf, entries: &[(&str, &[u8])]) {
    let mut zip = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
    for (name, bytes) in entries {
        zip.start_file(*name, SimpleFileOptions::default()).unwrap();
        zip.write_all(bytes).unwrap();
    }
    zip.finish().unwrap();
}

fn binary_entry(version: FmiVersion) -> String {
    format!(
        "binaries/{}/HydraulicMuscleBundle.so",
        platform_folder(version).unwrap()
    )
}

#[test]
fn fmi2_and_fmi3_layouts_unpack() {
    for (version, v) in [(FmiVersion::Fmi2, "2.0"), (FmiVersion::Fmi3, "3.0")] {
        let dir = scratch(&format!("ok{v}"));
        let archive = dir.join("m.fmu");
        let md = model_description(v);
        let bin = binary_entry(version);
        write_zip(
            &archive,
            &[
                ("modelDescription.xml", md.as_bytes()),
                (&bin, b"\x7fELF"),
                ("documentation/index.html", b"<html/>"),
            ],
        );
        let fmu = unpack(&archive, &dir.join("out")).unwrap();
        assert_eq!(fmu.version, version);
        assert_eq!(fmu.model_identifier, "HydraulicMuscleBundle");
        assert_eq!(std::fs::read(&fmu.binary).unwrap(), b"\x7fELF");
        assert!(dir.join("out/documentation/index.html").is_file());
    }
}

#[test]
fn escaping_entries_are_rejected_before_anything_is_written() {
    let md = model_description("3.0");
    let bin = binary_entry(FmiVersion::Fmi3);
    for evil in ["../evil.txt", "binaries/../../evil.txt", "/tmp/evil.txt"] {
        let dir = scratch(&format!("evil{}", evil.len()));
        let archive = dir.join("m.fmu");
        write_zip(
            &archive,
            &[
                ("modelDescription.xml", md.as_bytes()),
                (&bin, b"x"),
                (evil, b"gotcha"),
            ],
        );
        let err = unpack(&archive, &dir.join("out")).unwrap_err();
        let msg = err.to_string();
        assert!(
            matches!(err, TestbedError::Fmu { .. }) && msg.contains(evil) && msg.contains("m.fmu"),
            "{msg}"
        );
        assert!(
            !dir.join("evil.txt").exists() && !dir.join("out").exists(),
            "nothing may be written"
        );
    }
}

#[test]
fn missing_binary_for_this_platform_is_named() {
    let dir = scratch("nobin");
    let archive = dir.join("m.fmu");
    let md = model_description("2.0");
    write_zip(
        &archive,
        &[
            ("modelDescription.xml", md.as_bytes()),
            ("binaries/win64/HydraulicMuscleBundle.dll", b"MZ"),
        ],
    );
    let msg = unpack(&archive, &dir.join("out")).unwrap_err().to_string();
    assert!(
        msg.contains("binaries/linux64/HydraulicMuscleBundle.so") && msg.contains("win64"),
        "{msg}"
    );
}

#[test]
fn missing_model_description_and_non_zip_are_errors() {
    let dir = scratch("nomd");
    let archive = dir.join("m.fmu");
    write_zip(&archive, &[("README", b"x")]);
    assert!(
        unpack(&archive, &dir.join("out"))
            .unwrap_err()
            .to_string()
            .contains("modelDescription.xml")
    );
    let junk = dir.join("junk.fmu");
    std::fs::write(&junk, b"not a zip").unwrap();
    assert!(
        unpack(&junk, &dir.join("out2"))
            .unwrap_err()
            .to_string()
            .contains("not a zip")
    );
    // a missing archive names itself and how to build the archives
    let e = unpack(&dir.join("none.fmu"), &dir.join("o")).unwrap_err();
    assert!(matches!(e, TestbedError::Fmu { .. }), "{e}");
    let e = e.to_string();
    assert!(
        e.contains("none.fmu") && e.contains("scripts/build-fmu.sh"),
        "{e}"
    );
}

#[test]
fn symbolic_links_are_rejected() {
    let dir = scratch("link");
    let archive = dir.join("m.fmu");
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&archive).unwrap());
    zip.start_file("modelDescription.xml", SimpleFileOptions::default())
        .unwrap();
    zip.write_all(model_description("3.0").as_bytes()).unwrap();
    zip.add_symlink("binaries", "/usr/lib", SimpleFileOptions::default())
        .unwrap();
    zip.finish().unwrap();
    let msg = unpack(&archive, &dir.join("out")).unwrap_err().to_string();
    assert!(msg.contains("symbolic link"), "{msg}");
}
