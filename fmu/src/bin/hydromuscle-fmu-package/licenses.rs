//! `documentation/licenses/license.txt`: the licence texts of this project and of every
//! crate the shared library links statically, in one file, generated from `cargo metadata` (the locked
//! dependency graph of `Cargo.lock`, resolved offline), not written by hand.
//!
//! The crates are the normal (not dev, not build) dependencies of `hydromuscle-fmu`
//! for this platform, transitively; procedural macros run at compile time and are not
//! linked, so they and what only they use are left out. Each crate's licence files
//! (`LICENSE*`, `LICENCE*`, `COPYING*`, `NOTICE*`, `UNLICENSE*`, and the manifest's
//! `license-file`) are taken in full as shipped in its package; a crate without any is an
//! error, so no archive is written without its texts. The workspace's own crates carry
//! the project's files (`LICENSE-MIT`, `LICENSE-APACHE` at the workspace root).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use serde_json::Value;

/// One crate in the licence list.
#[derive(Clone, Debug)]
pub struct Crate {
    /// Package name.
    pub name: String,
    /// Version.
    pub version: String,
    /// SPDX licence expression from its manifest.
    pub license: String,
    /// Licence files: (file name, text).
    pub files: Vec<(String, Vec<u8>)>,
}

fn is_license_file(name: &str) -> bool {
    let n = name.to_ascii_lowercase();
    ["license", "licence", "copying", "notice", "unlicense"]
        .iter()
        .any(|p| n.starts_with(p))
}

fn read_license_files(
    dir: &Path,
    license_file: Option<&str>,
) -> Result<Vec<(String, Vec<u8>)>, String> {
    let mut names = BTreeSet::new();
    let entries = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if e.path().is_file() && is_license_file(&name) {
            names.insert(name);
        }
    }
    if let Some(f) = license_file {
        names.insert(f.to_string());
    }
    names
        .into_iter()
        .map(|n| {
            let p = dir.join(&n);
            std::fs::read(&p)
                .map(|t| {
                    (
                        Path::new(&n)
                            .file_name()
                            .unwrap_or_default()
                            .to_string_lossy()
                            .into_owned(),
                        t,
                    )
                })
                .map_err(|e| format!("{}: {e}", p.display()))
        })
        .collect()
}

/// The crates `root` links, from `cargo metadata --format-version 1` output.
pub fn linked_crates(metadata: &str, root: &str) -> Result<Vec<Crate>, String> {
    let m: Value = serde_json::from_str(metadata).map_err(|e| format!("cargo metadata: {e}"))?;
    let workspace_root = PathBuf::from(
        m["workspace_root"]
            .as_str()
            .ok_or("cargo metadata: no workspace_root")?,
    );
    let packages: BTreeMap<&str, &Value> = m["packages"]
        .as_array()
        .ok_or("cargo metadata: no packages")?
        .iter()
        .filter_map(|p| Some((p["id"].as_str()?, p)))
        .collect();
    let nodes: BTreeMap<&str, &Value> = m["resolve"]["nodes"]
        .as_array()
        .ok_or("cargo metadata: no resolve graph (run it without --no-deps)")?
        .iter()
        .filter_map(|n| Some((n["id"].as_str()?, n)))
        .collect();
    let root_id = packages
        .iter()
        .find(|(_, p)| p["name"] == root)
        .map(|(id, _)| *id)
        .ok_or_else(|| format!("cargo metadata: no package {root}"))?;
    let is_proc_macro = |p: &Value| {
        p["targets"].as_array().is_some_and(|ts| {
            ts.iter().any(|t| {
                t["kind"]
                    .as_array()
                    .is_some_and(|k| k.iter().any(|k| k == "proc-macro"))
            })
        })
    };
    let mut seen = BTreeSet::new();
    let mut stack = vec![root_id];
    while let Some(id) = stack.pop() {
        if !seen.insert(id) {
            continue;
        }
        let node = nodes
            .get(id)
            .ok_or_else(|| format!("cargo metadata: {id} not in the resolve graph"))?;
        for d in node["deps"].as_array().into_iter().flatten() {
            let normal = d["dep_kinds"]
                .as_array()
                .is_some_and(|ks| ks.iter().any(|k| k["kind"].is_null()));
            let Some(pkg) = d["pkg"].as_str() else {
                continue;
            };
            if normal && packages.get(pkg).is_some_and(|p| !is_proc_macro(p)) {
                stack.push(pkg);
            }
        }
    }
    let mut crates = Vec::new();
    for id in seen {
        let p = packages[id];
        let name = p["name"].as_str().unwrap_or("?").to_string();
        let version = p["version"].as_str().unwrap_or("?").to_string();
        let manifest = PathBuf::from(
            p["manifest_path"]
                .as_str()
                .ok_or("cargo metadata: no manifest_path")?,
        );
        let dir = manifest.parent().unwrap_or(Path::new(".")).to_path_buf();
        let in_workspace = p["source"].is_null() && dir.starts_with(&workspace_root);
        let files = if in_workspace {
            read_license_files(&workspace_root, None)?
                .into_iter()
                .filter(|(n, _)| n.starts_with("LICENSE"))
                .collect()
        } else {
            read_license_files(&dir, p["license_file"].as_str())?
        };
        if files.is_empty() {
            return Err(format!(
                "{name} {version} ({}) ships no licence file: the archive would lack its licence text",
                dir.display()
            ));
        }
        crates.push(Crate {
            name,
            version,
            license: p["license"]
                .as_str()
                .unwrap_or("(none declared)")
                .to_string(),
            files,
        });
    }
    crates.sort_by(|a, b| (&a.name, &a.version).cmp(&(&b.name, &b.version)));
    Ok(crates)
}

/// `documentation/licenses/license.txt`, the one licence file (the entry point FMI 3
/// names): what the binary is built from, one line per crate with its SPDX licence and
/// the sections holding its texts, then every crate's licence files in full, each in a
/// section headed `=== <crate>-<version>/<file> ===` (a text identical to an earlier
/// section's, byte for byte, says which one instead of repeating it). One file rather than
/// one per text: importers that unzip the archive on every load (fmpy's `simulate_fmu`)
/// write one file instead of over a hundred.
pub fn license_files(crates: &[Crate], binary: &str) -> Vec<(String, Vec<u8>)> {
    let mut index = format!(
        "Licences of {binary}\n\n\
         The shared library is built from the hydromuscle workspace (its own crates are\n\
         {}) and links the crates below statically. The list and the texts are generated\n\
         at packaging time from `cargo metadata` (the dependency graph locked in Cargo.lock):\n\
         every normal dependency of hydromuscle-fmu for this platform, transitively;\n\
         procedural macros run at build time and are not linked. Each crate's licence files\n\
         follow the list in full, as shipped in its package, each in the section named in\n\
         brackets.\n\n",
        env!("CARGO_PKG_LICENSE")
    );
    let w = crates
        .iter()
        .map(|c| c.name.len() + c.version.len() + 1)
        .max()
        .unwrap_or(10);
    let mut texts: Vec<u8> = Vec::new();
    let mut seen: Vec<(&[u8], String)> = Vec::new();
    for c in crates {
        let dir = format!("{}-{}", c.name, c.version);
        let sections: Vec<String> = c.files.iter().map(|(n, _)| format!("{dir}/{n}")).collect();
        index.push_str(&format!(
            "{:<w$}  {}  [{}]\n",
            format!("{} {}", c.name, c.version),
            c.license,
            sections.join(", ")
        ));
        for ((_, t), section) in c.files.iter().zip(sections) {
            texts.extend_from_slice(format!("\n=== {section} ===\n\n").as_bytes());
            if let Some((_, first)) = seen.iter().find(|(s, _)| *s == t.as_slice()) {
                texts.extend_from_slice(
                    format!("(the same text as {first}, byte for byte)\n").as_bytes(),
                );
            } else {
                texts.extend_from_slice(t);
                if !t.ends_with(b"\n") {
                    texts.push(b'\n');
                }
                seen.push((t.as_slice(), section));
            }
        }
    }
    let mut out = index.into_bytes();
    out.extend_from_slice(&texts);
    vec![("documentation/licenses/license.txt".to_string(), out)]
}

#[cfg(test)]
mod tests {
    use super::is_license_file;

    #[test]
    fn licence_files_are_recognised_by_their_usual_names() {
        for n in [
            "LICENSE",
            "LICENSE-MIT",
            "license.txt",
            "LICENCE",
            "COPYING",
            "NOTICE",
            "UNLICENSE",
            "LICENSE-APACHE.md",
        ] {
            assert!(is_license_file(n), "{n}");
        }
        for n in ["Cargo.toml", "README.md", "src"] {
            assert!(!is_license_file(n), "{n}");
        }
    }
}
