//! The robot a scenario names: `[rig] urdf = "PATH"` and `muscles = "PATH"` (the muscle
//! sidecar), found by the rule of every path a scenario names ([`super::paths`]: the
//! scenario file's folder first, then the project root), so that
//! `urdf = "urdf/arm.urdf"` works from any shipped scenario and `urdf = "my_arm.urdf"`
//! next to one's own scenario. Without either key the rig is the thesis's arm, compiled
//! in; with one of them the other is the thesis's file of the project root.

use super::paths::{PROJECT_ROOT, SEARCH_RULE, candidates};
use super::schema::Scenario;
use crate::error::{Result, TestbedError};
use crate::rig::RigFiles;
use std::path::{Path, PathBuf};

/// The thesis's URDF and sidecar, relative to [`PROJECT_ROOT`].
pub const THESIS_RIG_FILES: [&str; 2] = ["urdf/arm.urdf", "urdf/muscles.toml"];

impl Scenario {
    /// The files `[rig] urdf` and `muscles` name, found by the rule of the module docs;
    /// `None` for the compiled-in thesis arm (neither key given). The error prints the
    /// rule and every path tried.
    pub fn rig_files(&self) -> Result<Option<RigFiles>> {
        let (urdf, muscles) = (&self.rig.urdf, &self.rig.muscles);
        if urdf.is_none() && muscles.is_none() {
            return Ok(None);
        }
        let find = |key: &str, given: &Option<PathBuf>, thesis: &str| match given {
            Some(p) => self.locate(key, p),
            None => Ok(project_root().join(thesis)),
        };
        Ok(Some(RigFiles {
            urdf: find("urdf", urdf, THESIS_RIG_FILES[0])?,
            muscles: find("muscles", muscles, THESIS_RIG_FILES[1])?,
        }))
    }

    /// `given` for key `[rig] <key>`: itself if absolute, else the first existing file of
    /// the scenario's folder, then the project root.
    fn locate(&self, key: &str, given: &Path) -> Result<PathBuf> {
        let tried = candidates(given, &self.base_dir);
        if let Some(found) = tried.iter().find(|p| p.is_file()) {
            // absolute, so that a replay of the run finds it from any folder
            return Ok(std::fs::canonicalize(found).unwrap_or_else(|_| found.clone()));
        }
        let list = tried
            .iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>()
            .join(", ");
        let message = format!(
            "[rig] {key} = \"{}\": no such file ({SEARCH_RULE} {}); tried {list}",
            given.display(),
            project_root().display()
        );
        Err(if self.file.as_os_str().is_empty() {
            TestbedError::invalid(format!("rig.{key}"), given.display(), message)
        } else {
            TestbedError::Scenario {
                path: self.file.clone(),
                message,
            }
        })
    }
}

/// [`PROJECT_ROOT`] without its `..`.
fn project_root() -> PathBuf {
    std::fs::canonicalize(PROJECT_ROOT).unwrap_or_else(|_| PathBuf::from(PROJECT_ROOT))
}
