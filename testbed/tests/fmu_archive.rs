//! Unpacking FMU archives: good FMI 2 / FMI 3 layouts unpack; escaping entries, links,
//! missing model descriptions and missing platform binaries are rejected by name.

use hydromuscle_testbed::TestbedError;
use hydromuscle_testbed::fmu::archive::{FmiVersion, platform_folder, unpack};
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

/// Builds a shared library from C source with the system compiler (`cc`).
fn shared_library(dir: &std::path::Path, source: &str) -> Vec<u8> {
    let c = dir.join("lib.c");
    let so = dir.join("lib.so");
    std::fs::write(&c, source).unwrap();
    let ok = std::process::Command::new("cc")
        .args(["-shared", "-fPIC", "-o"])
        .arg(&so)
        .arg(&c)
        .status()
        .expect("a C compiler `cc` (gcc) is needed to build the test library")
        .success();
    assert!(ok, "cc failed");
    std::fs::read(&so).unwrap()
}

/// Symptom: an archive whose library lacks the FMI functions panicked
/// inside the `fmi` crate (exit 101) at the first call. Cause: the crate loads symbols
/// lazily and unwraps. Fix: the binary's export table is read (without loading it) and
/// the missing functions are named before the import.
#[test]
fn a_library_without_the_fmi_functions_is_refused_naming_them() {
    use hydromuscle_testbed::fmu::driver::{FmuDriver, FmuDriverOptions};
    let dir = scratch("no_symbols");
    let lib = shared_library(
        &dir,
        "const char* fmi3GetVersion(void) { return \"3.0\"; }\nint not_fmi(void) { return 0; }\n",
    );
    let archive = dir.join("m.fmu");
    let md = model_description("3.0");
    let bin = binary_entry(FmiVersion::Fmi3);
    write_zip(
        &archive,
        &[("modelDescription.xml", md.as_bytes()), (&bin, &lib)],
    );
    let e = FmuDriver::open(&archive, 6, &FmuDriverOptions::default())
        .err()
        .expect("refused")
        .to_string();
    assert!(
        e.contains("m.fmu")
            && e.contains("fmi3DoStep")
            && e.contains("fmi3InstantiateCoSimulation")
            && !e.contains("fmi3GetVersion,")
            && e.contains("not loaded"),
        "{e}"
    );
    // a binary that is no shared library at all
    write_zip(
        &archive,
        &[
            ("modelDescription.xml", md.as_bytes()),
            (&bin, b"\x7fELF junk"),
        ],
    );
    let e = FmuDriver::open(&archive, 6, &FmuDriverOptions::default())
        .err()
        .expect("refused")
        .to_string();
    assert!(e.contains("not a shared library"), "{e}");
}

/// Symptom: a modelDescription.xml in another encoding was reported as
/// missing. Fix: a present but non-UTF-8 file is reported as such.
#[test]
fn a_non_utf8_model_description_is_reported_as_such() {
    let dir = scratch("latin1");
    let archive = dir.join("m.fmu");
    let mut md = model_description("2.0").into_bytes();
    md.extend_from_slice(b"<!-- caf\xe9 -->\n");
    let bin = binary_entry(FmiVersion::Fmi2);
    write_zip(&archive, &[("modelDescription.xml", &md), (&bin, b"x")]);
    let e = unpack(&archive, &dir.join("out")).unwrap_err().to_string();
    assert!(
        e.contains("not UTF-8") && !e.contains("no modelDescription"),
        "{e}"
    );
}

/// Symptom: a second `modelDescription.xml` entry silently won. Fix:
/// two entries unpacking to one path are refused, naming both.
#[test]
fn a_duplicate_model_description_entry_is_refused() {
    let dir = scratch("duplicate");
    let md = model_description("3.0");
    let bin = binary_entry(FmiVersion::Fmi3);
    // the same name twice (the zip writer refuses that, so the second name is patched
    // into the bytes: local header and central directory alike)
    let archive = dir.join("m.fmu");
    write_zip(
        &archive,
        &[
            ("modelDescription.xml", md.as_bytes()),
            ("modelDescriptioX.xml", model_description("2.0").as_bytes()),
            (&bin, b"x"),
        ],
    );
    let mut bytes = std::fs::read(&archive).unwrap();
    let (from, to) = (b"modelDescriptioX.xml", b"modelDescription.xml");
    let mut k = 0;
    while let Some(i) = bytes[k..].windows(from.len()).position(|w| w == from) {
        bytes[k + i..k + i + to.len()].copy_from_slice(to);
        k += i + to.len();
    }
    std::fs::write(&archive, &bytes).unwrap();
    // and one through `./`
    let dotted = dir.join("dotted.fmu");
    write_zip(
        &dotted,
        &[
            ("modelDescription.xml", md.as_bytes()),
            (
                "./modelDescription.xml",
                model_description("2.0").as_bytes(),
            ),
            (&bin, b"x"),
        ],
    );
    for a in [&archive, &dotted] {
        let e = unpack(a, &dir.join("out")).unwrap_err().to_string();
        assert!(
            e.contains("two entries named `modelDescription.xml`")
                || e.contains("both unpack to `modelDescription.xml`"),
            "{e}"
        );
        assert!(!dir.join("out").exists(), "nothing written");
    }
}

/// Symptom: an entry that is a file where another needs a folder failed
/// with "cannot read /tmp/..." (a temporary path, and "read" for a write). Fix: the clash
/// is refused up front naming both entries; a write that fails names the entry and says
/// "write".
#[test]
fn a_file_where_a_folder_is_needed_names_the_entries() {
    let dir = scratch("clash");
    let archive = dir.join("m.fmu");
    let md = model_description("3.0");
    let bin = binary_entry(FmiVersion::Fmi3);
    write_zip(
        &archive,
        &[
            ("modelDescription.xml", md.as_bytes()),
            ("documentation", b"a file"),
            ("documentation/index.html", b"<html/>"),
            (&bin, b"x"),
        ],
    );
    let e = unpack(&archive, &dir.join("out")).unwrap_err().to_string();
    assert!(
        e.contains("m.fmu")
            && e.contains("`documentation` is a file")
            && e.contains("`documentation/index.html`")
            && !e.contains("cannot read"),
        "{e}"
    );
    // a target that cannot be written: the entry and "write"
    write_zip(
        &archive,
        &[("modelDescription.xml", md.as_bytes()), (&bin, b"x")],
    );
    std::fs::create_dir_all(dir.join("ro/modelDescription.xml")).unwrap();
    let e = unpack(&archive, &dir.join("ro")).unwrap_err().to_string();
    assert!(
        e.contains("entry `modelDescription.xml`") && e.contains("cannot write"),
        "{e}"
    );
}
