//! Unpacking an FMU archive safely before the FMI importer loads it.
//!
//! An `.fmu` is a zip archive. Unpacking rejects, with an error naming the archive and the
//! entry: entries that would land outside the target folder (`../`, absolute paths, drive
//! letters, backslash separators), symbolic links, archives larger than a bound when
//! unpacked, two entries for one path (a second `modelDescription.xml` would otherwise
//! silently win), an entry that is a file where another needs a folder, a missing or
//! non-UTF-8 `modelDescription.xml`, and a missing co-simulation binary for this platform
//! (`binaries/linux64/<id>.so` for FMI 2.0, `binaries/x86_64-linux/<id>.so` for FMI 3.0),
//! listing the platforms the archive does carry. [`check_exports`] then reads the binary's
//! exported symbols without loading it and names the FMI functions it lacks (the `fmi`
//! crate would panic on the first call of a missing one).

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

/// The entry names of the zip's central directory, in order (`None` when it cannot be
/// read this simply: no end record in the last 64 KiB, or a zip64 archive; the zip
/// reader's own checks then apply).
fn central_directory_names(archive: &Path) -> Option<Vec<String>> {
    use std::io::{Seek, SeekFrom};
    let mut f = std::fs::File::open(archive).ok()?;
    let len = f.metadata().ok()?.len();
    let tail_len = len.min(65_557);
    f.seek(SeekFrom::Start(len - tail_len)).ok()?;
    let mut tail = vec![0u8; tail_len as usize];
    f.read_exact(&mut tail).ok()?;
    let eocd = (0..tail.len().saturating_sub(21))
        .rev()
        .find(|&i| tail[i..i + 4] == [0x50, 0x4b, 0x05, 0x06])?;
    let u16_at = |b: &[u8], i: usize| u16::from_le_bytes([b[i], b[i + 1]]) as usize;
    let u32_at = |b: &[u8], i: usize| u32::from_le_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
    let count = u16_at(&tail, eocd + 10);
    let size = u32_at(&tail, eocd + 12);
    let offset = u32_at(&tail, eocd + 16);
    if count == 0xffff || size == u32::MAX || offset == u32::MAX || size as u64 > len {
        return None;
    }
    f.seek(SeekFrom::Start(offset as u64)).ok()?;
    let mut cd = vec![0u8; size as usize];
    f.read_exact(&mut cd).ok()?;
    let mut names = Vec::with_capacity(count);
    let mut i = 0;
    while i + 46 <= cd.len() && cd[i..i + 4] == [0x50, 0x4b, 0x01, 0x02] {
        let (n, e, c) = (
            u16_at(&cd, i + 28),
            u16_at(&cd, i + 30),
            u16_at(&cd, i + 32),
        );
        let name = cd.get(i + 46..i + 46 + n)?;
        names.push(String::from_utf8_lossy(name).into_owned());
        i += 46 + n + e + c;
    }
    Some(names)
}

/// Unpacks `archive` into `target` (created if missing) and checks it.
pub fn unpack(archive: &Path, target: &Path) -> Result<UnpackedFmu> {
    if !archive.exists() {
        return Err(TestbedError::Fmu {
            path: archive.to_path_buf(),
            message: "no such archive: build the archives with scripts/build-fmu.sh (they land \
                      in build/fmu/; a relative archive path is looked up in the scenario file's folder, \
                      then in the project root)"
                .into(),
        });
    }
    let file = std::fs::File::open(archive).map_err(|source| TestbedError::Io {
        path: archive.to_path_buf(),
        source,
    })?;
    refuse_repeated_names(archive)?;
    let mut zip = zip::ZipArchive::new(file)
        .map_err(|e| fmu_err(archive, format!("not a zip archive: {e}")))?;
    // check every entry before writing anything
    let entries = checked_entries(archive, &mut zip)?;
    refuse_files_needed_as_folders(archive, &entries)?;
    std::fs::create_dir_all(target).map_err(TestbedError::write(target))?;
    for entry in entries {
        write_entry(archive, target, &mut zip, entry)?;
    }
    check_unpacked(target).map_err(|e| match e {
        TestbedError::Fmu { message, .. } => fmu_err(archive, message),
        other => other,
    })
}

/// An archive entry checked for unpacking: its index, its path in the target folder,
/// whether it is a folder, and its name.
type Entry = (usize, PathBuf, bool, String);

/// The zip reader keeps one entry per name (the last): refuses repeated names in the
/// central directory itself.
fn refuse_repeated_names(archive: &Path) -> Result<()> {
    if let Some(names) = central_directory_names(archive) {
        let mut seen = std::collections::HashSet::new();
        for n in &names {
            if !seen.insert(n.as_str()) && !n.ends_with('/') {
                return Err(fmu_err(
                    archive,
                    format!(
                        "holds two entries named `{n}`: refused rather than letting one \
                         silently win"
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Every entry of `zip`, each refused if its path escapes, it is a symbolic link, the
/// archive unpacks too large, or another entry unpacks to the same path.
fn checked_entries(archive: &Path, zip: &mut zip::ZipArchive<std::fs::File>) -> Result<Vec<Entry>> {
    let mut total: u64 = 0;
    let mut entries = Vec::with_capacity(zip.len());
    let mut seen: std::collections::HashMap<PathBuf, String> = std::collections::HashMap::new();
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
        if let Some(first) = seen.insert(rel.clone(), name.clone())
            && !(entry.is_dir() && first.ends_with('/'))
        {
            return Err(fmu_err(
                archive,
                format!(
                    "entries `{first}` and `{name}` both unpack to `{}`: refused rather \
                     than letting one silently win",
                    rel.display()
                ),
            ));
        }
        entries.push((i, rel, entry.is_dir(), name));
    }
    Ok(entries)
}

/// Refuses a file entry that another entry needs as a folder.
fn refuse_files_needed_as_folders(archive: &Path, entries: &[Entry]) -> Result<()> {
    for (_, rel, is_dir, name) in entries {
        if *is_dir {
            continue;
        }
        if let Some((_, _, _, other)) = entries
            .iter()
            .find(|(_, r, _, _)| r != rel && r.starts_with(rel))
        {
            return Err(fmu_err(
                archive,
                format!("entry `{name}` is a file, but entry `{other}` needs it as a folder"),
            ));
        }
    }
    Ok(())
}

/// Writes one checked entry into `target`, reading at most its declared size.
fn write_entry(
    archive: &Path,
    target: &Path,
    zip: &mut zip::ZipArchive<std::fs::File>,
    (i, rel, is_dir, name): Entry,
) -> Result<()> {
    let out = target.join(&rel);
    let write = |e: std::io::Error| {
        fmu_err(
            archive,
            format!(
                "entry `{name}`: cannot write it into the unpack folder {}: {e}",
                target.display()
            ),
        )
    };
    if is_dir {
        return std::fs::create_dir_all(&out).map_err(write);
    }
    if let Some(parent) = out.parent() {
        std::fs::create_dir_all(parent).map_err(write)?;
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
    std::fs::write(&out, &bytes).map_err(write)
}

/// Checks an unpacked archive: model description, version, identifier, binary.
pub fn check_unpacked(dir: &Path) -> Result<UnpackedFmu> {
    let md = dir.join("modelDescription.xml");
    let bytes = match std::fs::read(&md) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(fmu_err(dir, "no modelDescription.xml at the archive root"));
        }
        Err(e) => {
            return Err(fmu_err(
                dir,
                format!("modelDescription.xml cannot be read: {e}"),
            ));
        }
    };
    let xml = String::from_utf8(bytes).map_err(|e| {
        fmu_err(
            dir,
            format!(
                "modelDescription.xml is not UTF-8 (invalid byte at offset {}): FMI requires \
                 UTF-8",
                e.utf8_error().valid_up_to()
            ),
        )
    })?;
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

/// The FMI 2.0 functions this importer calls (through the `fmi` crate).
pub const FMI2_FUNCTIONS: [&str; 14] = [
    "fmi2GetVersion",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2DoStep",
    "fmi2FreeFMUstate",
];

/// The FMI 3.0 functions this importer calls (through the `fmi` crate).
pub const FMI3_FUNCTIONS: [&str; 12] = [
    "fmi3GetVersion",
    "fmi3InstantiateCoSimulation",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3SetFloat64",
    "fmi3SetInt32",
    "fmi3SetBoolean",
    "fmi3GetFloat64",
    "fmi3GetInt32",
    "fmi3GetBoolean",
    "fmi3DoStep",
];

/// Reads the exported symbols of the archive's binary without loading it (no code of it
/// runs) and checks that it exports every FMI function this importer calls
/// ([`FMI2_FUNCTIONS`], [`FMI3_FUNCTIONS`]); the error names the missing ones.
pub fn check_exports(fmu: &UnpackedFmu) -> Result<()> {
    let rel = fmu
        .binary
        .strip_prefix(&fmu.dir)
        .unwrap_or(&fmu.binary)
        .display()
        .to_string();
    let bytes = std::fs::read(&fmu.binary).map_err(|source| TestbedError::Io {
        path: fmu.binary.clone(),
        source,
    })?;
    let file = object::File::parse(&*bytes).map_err(|e| {
        fmu_err(
            &fmu.dir,
            format!("{rel} is not a shared library this importer can read: {e}"),
        )
    })?;
    use object::Object as _;
    let exports: std::collections::HashSet<String> = file
        .exports()
        .map_err(|e| fmu_err(&fmu.dir, format!("{rel}: its export table: {e}")))?
        .iter()
        .map(|e| {
            let n = String::from_utf8_lossy(e.name());
            // Mach-O prefixes C symbols with an underscore
            n.strip_prefix('_').unwrap_or(&n).to_string()
        })
        .collect();
    let (wanted, version): (&[&str], &str) = match fmu.version {
        FmiVersion::Fmi2 => (&FMI2_FUNCTIONS, "FMI 2.0"),
        FmiVersion::Fmi3 => (&FMI3_FUNCTIONS, "FMI 3.0"),
    };
    let missing: Vec<&str> = wanted
        .iter()
        .copied()
        .filter(|f| !exports.contains(*f))
        .collect();
    if missing.is_empty() {
        return Ok(());
    }
    Err(fmu_err(
        &fmu.dir,
        format!(
            "{rel} does not export the {version} functions {} (of the {} this importer \
             calls{}): not loaded",
            missing.join(", "),
            wanted.len(),
            if missing.len() == wanted.len() {
                "; it exports none of them: is it an FMI library of this version?"
            } else {
                ""
            }
        ),
    ))
}

/// Prefix of the folders FMU archives are unpacked into (in the system temp folder).
pub const UNPACK_PREFIX: &str = "hydromuscle-fmu";

/// A folder for unpacking an archive, with a lock beside it (`<folder>.lock`) held while
/// the import lives, so that [`clean_stale_unpacked`] knows which folders a killed run
/// left behind. Dropping it removes the lock file; the folder goes with the import.
#[derive(Debug)]
pub struct UnpackLock {
    path: PathBuf,
    _file: std::fs::File,
}

impl Drop for UnpackLock {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

/// A fresh unpack folder in the system temp folder and its lock; stale folders of killed
/// runs are removed first ([`clean_stale_unpacked`]).
pub fn unpack_folder() -> Result<(tempfile::TempDir, UnpackLock)> {
    let tmp = std::env::temp_dir();
    clean_stale_unpacked(&tmp);
    let dir = tempfile::Builder::new()
        .prefix(UNPACK_PREFIX)
        .tempdir_in(&tmp)
        .map_err(TestbedError::write(&tmp))?;
    let path = lock_path_of(dir.path());
    let file = std::fs::File::create(&path).map_err(TestbedError::write(&path))?;
    file.lock().map_err(TestbedError::write(&path))?;
    Ok((dir, UnpackLock { path, _file: file }))
}

fn lock_path_of(dir: &Path) -> PathBuf {
    let mut name = dir.file_name().unwrap_or_default().to_os_string();
    name.push(".lock");
    dir.with_file_name(name)
}

/// Removes unpack folders in `tmp` whose lock no process holds (their run was killed), and
/// lock-less ones older than ten minutes (a kill between making the folder and locking
/// it); returns how many were removed. Errors are ignored: this is housekeeping.
pub fn clean_stale_unpacked(tmp: &Path) -> usize {
    let Ok(rd) = std::fs::read_dir(tmp) else {
        return 0;
    };
    let mut removed = 0;
    for e in rd.flatten() {
        let name = e.file_name();
        let name = name.to_string_lossy();
        let path = e.path();
        if !name.starts_with(UNPACK_PREFIX) || name.ends_with(".lock") || !path.is_dir() {
            continue;
        }
        let lock = lock_path_of(&path);
        let stale = match std::fs::OpenOptions::new().write(true).open(&lock) {
            Ok(f) => f.try_lock().is_ok(),
            Err(_) => e
                .metadata()
                .and_then(|m| m.modified())
                .ok()
                .and_then(|t| t.elapsed().ok())
                .is_some_and(|age| age.as_secs() > 600),
        };
        if stale && std::fs::remove_dir_all(&path).is_ok() {
            let _ = std::fs::remove_file(&lock);
            removed += 1;
        }
    }
    removed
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
