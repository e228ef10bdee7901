//! Where a path a scenario file names (its FMU archive; any other file a scenario key
//! names) is found. The search rule, one for every such key:
//!
//! 1. an absolute path is taken as written;
//! 2. a relative path is looked up relative to the scenario file's folder first,
//! 3. then relative to the project root (the source tree this binary was built from,
//!    [`PROJECT_ROOT`]), so that a scenario copied anywhere still finds
//!    `build/fmu/HydraulicMuscleBundle-fmi3.fmu`.
//!
//! The first candidate that exists wins; when none does, the error states the rule and
//! every path tried.

use crate::error::{Result, TestbedError};
use std::path::{Path, PathBuf};

/// The project root: the workspace folder of the source tree this binary was built from.
pub const PROJECT_ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

/// The search rule of [`resolve_scenario_path`], as its error states it.
pub const SEARCH_RULE: &str = "a relative path is looked up in the scenario \
                               file's folder, then in the project root";

/// The places `path` (as a scenario written in `scenario_dir` gives it) is looked for, in
/// order: itself when absolute, else `scenario_dir/path` then `PROJECT_ROOT/path`.
pub fn candidates(path: &Path, scenario_dir: &Path) -> Vec<PathBuf> {
    if path.is_absolute() {
        return vec![path.to_path_buf()];
    }
    let root = Path::new(PROJECT_ROOT);
    let root = std::fs::canonicalize(root).unwrap_or_else(|_| root.to_path_buf());
    let near = scenario_dir.join(path);
    let mut v = vec![std::path::absolute(&near).unwrap_or(near)];
    let in_root = root.join(path);
    let same = |a: &Path, b: &Path| {
        std::fs::canonicalize(a)
            .ok()
            .is_some_and(|a| std::fs::canonicalize(b).ok() == Some(a))
    };
    if !same(&v[0], &in_root) {
        v.push(in_root);
    }
    v
}

/// The file `path` names in a scenario written in `scenario_dir` ([`candidates`], the
/// first that exists). `what` names the key for the error (e.g. `driver.archive`), and
/// `hint` says how to make the file.
pub fn resolve_scenario_path(
    path: &Path,
    scenario_dir: &Path,
    what: &str,
    hint: &str,
) -> Result<PathBuf> {
    let tried = candidates(path, scenario_dir);
    if let Some(found) = tried.iter().find(|p| p.exists()) {
        return Ok(found.clone());
    }
    let list: Vec<String> = tried.iter().map(|p| format!("  {}", p.display())).collect();
    Err(TestbedError::NotFound {
        key: what.to_string(),
        path: path.to_path_buf(),
        message: format!(
            "no such file ({SEARCH_RULE}); tried:\n{}\n{hint}",
            list.join("\n")
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_relative_path_is_found_next_to_the_scenario_then_in_the_project_root() {
        let dir = tempfile::tempdir().unwrap();
        // only in the project root
        let p = resolve_scenario_path(Path::new("scenarios/ch3_step_pi.toml"), dir.path(), "k", "")
            .unwrap();
        assert!(
            p.starts_with(std::fs::canonicalize(PROJECT_ROOT).unwrap()),
            "{p:?}"
        );
        // next to the scenario first
        std::fs::create_dir(dir.path().join("scenarios")).unwrap();
        std::fs::write(dir.path().join("scenarios/ch3_step_pi.toml"), "").unwrap();
        let p = resolve_scenario_path(Path::new("scenarios/ch3_step_pi.toml"), dir.path(), "k", "")
            .unwrap();
        assert!(p.starts_with(dir.path()), "{p:?}");
    }

    #[test]
    fn a_missing_file_s_error_states_the_rule_and_every_path_tried() {
        let dir = tempfile::tempdir().unwrap();
        let e = resolve_scenario_path(
            Path::new("no/such.fmu"),
            dir.path(),
            "driver.archive",
            "build it",
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("driver.archive") && e.contains(SEARCH_RULE),
            "{e}"
        );
        assert!(
            e.contains(&dir.path().join("no/such.fmu").display().to_string()),
            "{e}"
        );
        assert!(
            e.contains("no/such.fmu") && e.matches("such.fmu").count() >= 3,
            "{e}"
        );
        assert!(e.ends_with("build it"), "{e}");
    }
}
