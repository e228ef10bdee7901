//! Unpacking an FMU archive safely before the FMI importer loads it.
//!
//! An `.fmu` is a zip archive. Unpacking rejects, with an error naming the archive and the
//! entry: entries that would land outside the target folder (`../`, absolute paths, drive
//! letters, backslash separators), symbolic links, archives larger than a bound when
//! unpacked, a missing `modelDescription.xml`, and a missing co-simulation binary for this
//! platform (`binaries/linux64/<id>.so` for FMI 2.0, `binaries/x86_64-linux/<id>.so` for
//! FMI 3.0), listing the platforms the archive does carry.

use crate::error::{Result, TestbedError};
use std::io::Read;
use std::path::{Component, Path, PathBuf};

/// Largest total unpacked size accepted, bytes (zip bombs).
pub const MAX_UNPACKED_BYTES: u64 = 512 * 1024 * 1024;

/// FMI standard version of an archive.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FmiVersion {
    /// FMI 2.0.
    Fmi2,
    /// FMI 3.0.
    Fmi3,
}

/// An archive unpacked into a folder and checked.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnpackedFmu {
    /// Folder holding the unpacked archive.
    pub dir: PathBuf,
    /// FMI version from `modelDescription.xml`.
    pub version: FmiVersion,
    /// Co-simulation model identifier.
    pub model_identifier: String,
    /// The shared library for this platform.
    pub binary: PathBuf,
}

fn fmu_err(path: &Path, message: impl Into<String>) -> TestbedError {
    TestbedError::Fmu {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

/// The FMI platform folder of this machine for `version`, if the standard names one.
pub fn platform_folder(version: FmiVersion) -> Option<&'static str> {
    match (version, std::env::consts::OS, std::env::consts::ARCH) {
        (FmiVersion::Fmi2, "linux", "x86_64") => Some("linux64"),
        (FmiVersion::Fmi2, "windows", "x86_64") => Some("win64"),
        (FmiVersion::Fmi2, "macos", _) => Some("darwin64"),
        (FmiVersion::Fmi3, "linux", "x86_64") => Some("x86_64-linux"),
        (FmiVersion::Fmi3, "linux", "aarch64") => Some("aarch64-linux"),
        (FmiVersion::Fmi3, "windows", "x86_64") => Some("x86_64-windows"),
        (FmiVersion::Fmi3, "macos", "x86_64") => Some("x86_64-darwin"),
        (FmiVersion::Fmi3, "macos", "aarch64") => Some("aarch64-darwin"),
        _ => None,
    }
}

fn library_suffix() -> &'static str {
    match std::env::consts::OS {
        "windows" => "dll",
        "macos" => "dylib",
        _ => "so",
    }
}

/// The relative path an entry may be unpacked to, or why not.
fn safe_relative_path(name: &str) -> std::result::Result<PathBuf, &'static str> {
    if name.contains('\\') {
        return Err("contains a backslash");
    }
    if name.starts_with('/') {
        return Err("is an absolute path");
    }
    if name.len() >= 2 && name.as_bytes()[1] == b':' {
        return Err("starts with a drive letter");
    }
    let mut out = PathBuf::new();
    for c in Path::new(name).components() {
        match c {
            Component::Normal(p) => out.push(p),
            Component::CurDir => {}
            Component::ParentDir => return Err("escapes the target folder (`..`)"),
            Component::RootDir | Component::Prefix(_) => return Err("is an absolute path"),
        }
    }
    if out.as_os_str().is_empty() {
        return Err("has an empty name");
    }
    Ok(out)
}

/// Value of attribute `attr` in the first `<tag ...>` element of `xml`.
fn attribute(xml: &str, tag: &str, attr: &str) -> Option<String> {
    let start = xml.find(&format!("<{tag}"))?;
    let rest = &xml[start..];
    let end = rest.find('>')?;
    let element = &rest[..end];
    let key = format!("{attr}=");
    let at = element.find(&key)? + key.len();
    let quote = element[at..].chars().next()?;
    if quote != '"' && quote != '\'' {
        return None;
    }
    let value = &element[at + 1..];
    Some(value[..value.find(quote)?].to_string())
}

/// Unpacks `archive` into `target` (created if missing) and checks it.
pub fn unpack(archive: &Path, target: &Path) -> Result<UnpackedFmu> {
    if !archive.exists() {
        return Err(TestbedError::Fmu {
            path: archive.to_path_buf(),
            message: "no such archive: build the archives with scripts/build-fmu.sh (they land \
                      in build/fmu/; a scenario's archive path is relative to the scenario file)"
                .into(),
        });
    }
    let file = std::fs::File::open(archive).map_err(|source| TestbedError::Io {
        path: archive.to_path_buf(),
        source,
    })?;
    let mut zip = zip::ZipArchive::new(file)
        .map_err(|e| fmu_err(archive, format!("not a zip archive: {e}")))?;
    // check every entry before writing anything
    let mut total: u64 = 0;
    let mut entries = Vec::with_capacity(zip.len());
    for i in 0..zip.len() {
        let entry = zip
            .by_index_raw(i)
            .map_err(|e| fmu_err(archive, format!("entry {i}: {e}")))?;
        let name = entry.name().to_string();
        let rel = safe_relative_path(&name)
            .map_err(|why| fmu_err(archive, format!("entry `{name}` {why}")))?;
        if entry.is_symlink() {
            return Err(fmu_err(
                archive,
                format!("entry `{name}` is a symbolic link"),
            ));
        }
        total = total.saturating_add(entry.size());
        if total > MAX_UNPACKED_BYTES {
            return Err(fmu_err(
                archive,
                format!("unpacks to more than {MAX_UNPACKED_BYTES} bytes"),
            ));
        }
        entries.push((i, rel, entry.is_dir()));
    }
    std::fs::create_dir_all(target).map_err(|source| TestbedError::Io {
        path: target.to_path_buf(),
        source,
    })?;
    for (i, rel, is_dir) in entries {
        let out = target.join(&rel);
        let io = |source| TestbedError::Io {
            path: out.clone(),
            source,
        };
        if is_dir {
            std::fs::create_dir_all(&out).map_err(io)?;
            continue;
        }
        if let Some(parent) = out.parent() {
            std::fs::create_dir_all(parent).map_err(|source| TestbedError::Io {
                path: parent.to_path_buf(),
                source,
            })?;
        }
        let mut entry = zip
            .by_index(i)
            .map_err(|e| fmu_err(archive, format!("entry {}: {e}", rel.display())))?;
        let size = entry.size();
        let mut bytes = Vec::with_capacity(size as usize);
        // read at most the declared size + 1 so that a lying header cannot bomb us
        (&mut entry)
            .take(size + 1)
            .read_to_end(&mut bytes)
            .map_err(|e| fmu_err(archive, format!("entry {}: {e}", rel.display())))?;
        if bytes.len() as u64 != size {
            return Err(fmu_err(
                archive,
                format!("entry {} is larger than its header says", rel.display()),
            ));
        }
        std::fs::write(&out, &bytes).map_err(io)?;
    }
    check_unpacked(target).map_err(|e| match e {
        TestbedError::Fmu { message, .. } => fmu_err(archive, message),
        other => other,
    })
}

/// Checks an unpacked archive: model description, version, identifier, binary.
pub fn check_unpacked(dir: &Path) -> Result<UnpackedFmu> {
    let md = dir.join("modelDescription.xml");
    let xml = std::fs::read_to_string(&md)
        .map_err(|_| fmu_err(dir, "no modelDescription.xml at the archive root"))?;
    let version = match attribute(&xml, "fmiModelDescription", "fmiVersion").as_deref() {
        Some(v) if v.starts_with("2.") => FmiVersion::Fmi2,
        Some(v) if v.starts_with("3.") => FmiVersion::Fmi3,
        Some(v) => return Err(fmu_err(dir, format!("unsupported fmiVersion `{v}`"))),
        None => return Err(fmu_err(dir, "modelDescription.xml has no fmiVersion")),
    };
    let model_identifier = attribute(&xml, "CoSimulation", "modelIdentifier").ok_or_else(|| {
        fmu_err(
            dir,
            "modelDescription.xml declares no <CoSimulation modelIdentifier=...>",
        )
    })?;
    if safe_relative_path(&model_identifier)
        .map(|p| p.components().count() != 1)
        .unwrap_or(true)
    {
        return Err(fmu_err(
            dir,
            format!("model identifier `{model_identifier}` is not a plain file name"),
        ));
    }
    let present: Vec<String> = std::fs::read_dir(dir.join("binaries"))
        .map(|d| {
            d.filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    let platform = platform_folder(version).ok_or_else(|| {
        fmu_err(
            dir,
            format!(
                "no FMI platform name for {}-{}",
                std::env::consts::ARCH,
                std::env::consts::OS
            ),
        )
    })?;
    let binary = dir
        .join("binaries")
        .join(platform)
        .join(format!("{model_identifier}.{}", library_suffix()));
    if !binary.is_file() {
        return Err(fmu_err(
            dir,
            format!(
                "no binary for this platform: expected binaries/{platform}/{model_identifier}.{} (archive has: {})",
                library_suffix(),
                if present.is_empty() {
                    "no binaries".to_string()
                } else {
                    present.join(", ")
                }
            ),
        ));
    }
    Ok(UnpackedFmu {
        dir: dir.to_path_buf(),
        version,
        model_identifier,
        binary,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_paths_are_vetted() {
        assert_eq!(
            safe_relative_path("a/b.xml").unwrap(),
            PathBuf::from("a/b.xml")
        );
        assert_eq!(safe_relative_path("./a").unwrap(), PathBuf::from("a"));
        for bad in ["../x", "a/../../x", "/etc/passwd", "C:/x", "a\\..\\x", ""] {
            assert!(safe_relative_path(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn attributes_are_read() {
        let xml = "<?xml?><fmiModelDescription fmiVersion=\"3.0\" modelName='m'><CoSimulation modelIdentifier=\"HydraulicMuscleBundle\" x=\"1\"/>";
        assert_eq!(
            attribute(xml, "fmiModelDescription", "fmiVersion").as_deref(),
            Some("3.0")
        );
        assert_eq!(
            attribute(xml, "fmiModelDescription", "modelName").as_deref(),
            Some("m")
        );
        assert_eq!(
            attribute(xml, "CoSimulation", "modelIdentifier").as_deref(),
            Some("HydraulicMuscleBundle")
        );
        assert_eq!(attribute(xml, "ModelExchange", "modelIdentifier"), None);
    }
}
