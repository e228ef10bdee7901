//! A run folder that is complete or marked, never mixed: [`RunFolder`] claims
//! `<out>/<name>/` for one run.
//!
//! - **Lock.** Claiming takes an exclusive advisory lock on `<out>/.<name>.lock`
//!   (`flock`, released by the kernel when the process ends, even by `kill -9`), so a
//!   second run into the same folder, from this process or another, is refused with an
//!   error naming the folder and the lock file while the first one goes on.
//! - **Staging.** The run writes into the hidden sibling `<out>/.<name>.staging/`; only
//!   [`RunFolder::commit`] renames it to `<out>/<name>/` (replacing an earlier run's folder
//!   as a whole), so a reader never sees the summary of one run beside the time series of
//!   another. A run dropped without a commit (it failed before its first step) removes its
//!   staging folder and leaves nothing behind; a staging folder left by a killed run is
//!   removed by the next claim.
//! - **Status.** `summary.json` says `"status"`: `complete`, `interrupted` (Ctrl-C: the
//!   run so far) or `failed` (an error after the first step: the run up to it);
//!   [`folder_status`] reads it back for `render`'s warning.

use crate::error::{Result, TestbedError};
use std::fs::File;
use std::path::{Path, PathBuf};

/// How a run ended, as `summary.json`'s `status` says.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RunStatus {
    /// The whole duration ran.
    #[default]
    Complete,
    /// Stopped by SIGINT / SIGTERM: the folder holds the run up to `simulated_time`.
    Interrupted,
    /// Stopped by an error after the first step (the summary's `error` says which).
    Failed,
}

impl std::fmt::Display for RunStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Complete => "complete",
            Self::Interrupted => "interrupted",
            Self::Failed => "failed",
        })
    }
}

/// The claim of one run on `<out>/<name>/` (see the module docs).
#[derive(Debug)]
pub struct RunFolder {
    target: PathBuf,
    staging: PathBuf,
    lock_path: PathBuf,
    _lock: File,
    committed: bool,
    /// `out` did not exist before the claim (removed again if the run leaves nothing).
    made_out: bool,
}

fn lock_is_held(file: &File) -> std::io::Result<bool> {
    match file.try_lock() {
        Ok(()) => Ok(false),
        Err(std::fs::TryLockError::WouldBlock) => Ok(true),
        Err(std::fs::TryLockError::Error(e)) => Err(e),
    }
}

/// Whether `a` and `b` are the same file (inode), where the platform says.
fn same_file(a: &File, b: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        match (a.metadata(), std::fs::metadata(b)) {
            (Ok(x), Ok(y)) => x.ino() == y.ino() && x.dev() == y.dev(),
            _ => false,
        }
    }
    #[cfg(not(unix))]
    {
        let _ = (a, b);
        true
    }
}

impl RunFolder {
    /// Claims `<out>/<name>/` (creating `out`): the lock, then a fresh staging folder.
    ///
    /// Errors: another run holds the folder (the message names it and the lock file), or
    /// the folders cannot be made.
    pub fn claim(out: &Path, name: &str) -> Result<Self> {
        let made_out = !out.exists();
        std::fs::create_dir_all(out).map_err(TestbedError::write(out))?;
        let target = out.join(name);
        let lock_path = out.join(format!(".{name}.lock"));
        let staging = out.join(format!(".{name}.staging"));
        // open (or create) the lock file and lock it; the file may be removed by the run
        // that held it between our open and our lock: then lock the new one
        let lock = loop {
            let file = std::fs::OpenOptions::new()
                .create(true)
                .truncate(false)
                .write(true)
                .open(&lock_path)
                .map_err(TestbedError::write(&lock_path))?;
            if lock_is_held(&file).map_err(TestbedError::write(&lock_path))? {
                return Err(TestbedError::RunFolder {
                    path: target,
                    message: format!(
                        "another run is writing it (it holds {}); wait for it to finish, or \
                         give this scenario another `name` or --out folder",
                        lock_path.display()
                    ),
                });
            }
            if same_file(&file, &lock_path) {
                break file;
            }
        };
        // we hold the lock: a staging folder still there was left by a killed run
        if staging.exists() {
            std::fs::remove_dir_all(&staging).map_err(TestbedError::write(&staging))?;
        }
        std::fs::create_dir(&staging).map_err(TestbedError::write(&staging))?;
        Ok(Self {
            target,
            staging,
            lock_path,
            _lock: lock,
            committed: false,
            made_out,
        })
    }

    /// The folder the run writes into until the commit.
    pub fn staging(&self) -> &Path {
        &self.staging
    }

    /// The run folder `<out>/<name>/` the commit puts in place.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// `path` moved into the staging folder when it lies inside the run folder (e.g. a
    /// `--video <out>/<name>/video.mp4`), else `path` itself: what is written there
    /// travels with the commit.
    pub fn staged(&self, path: &Path) -> PathBuf {
        let abs = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
        match abs(path).strip_prefix(abs(&self.target)) {
            Ok(rel) => self.staging.join(rel),
            Err(_) => path.to_path_buf(),
        }
    }

    /// Puts the staging folder in place as `<out>/<name>/` (an earlier run's folder there
    /// is replaced as a whole) and releases the claim; returns the run folder.
    pub fn commit(mut self) -> Result<PathBuf> {
        if self.target.exists() {
            let old = self
                .target
                .with_file_name(format!(".{}.replaced", self.name()));
            if old.exists() {
                std::fs::remove_dir_all(&old).map_err(TestbedError::write(&old))?;
            }
            std::fs::rename(&self.target, &old).map_err(TestbedError::write(&self.target))?;
            std::fs::rename(&self.staging, &self.target)
                .map_err(TestbedError::write(&self.target))?;
            std::fs::remove_dir_all(&old).map_err(TestbedError::write(&old))?;
        } else {
            std::fs::rename(&self.staging, &self.target)
                .map_err(TestbedError::write(&self.target))?;
        }
        self.committed = true;
        Ok(self.target.clone())
    }

    fn name(&self) -> String {
        self.target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default()
    }
}

impl Drop for RunFolder {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
        // removing the file while we still hold its lock: a run that opened it meanwhile
        // sees (same_file) that it is gone and makes a new one
        let _ = std::fs::remove_file(&self.lock_path);
        if !self.committed && self.made_out {
            // only if empty: a failed run leaves no empty folder behind
            if let Some(out) = self.target.parent() {
                let _ = std::fs::remove_dir(out);
            }
        }
    }
}

/// What a run folder's `summary.json` says about how its run ended.
#[derive(Clone, Debug, PartialEq)]
pub struct FolderStatus {
    /// The status (`None`: no `summary.json`, or one without a status).
    pub status: Option<RunStatus>,
    /// Simulated time reached, s.
    pub simulated_time: Option<f64>,
    /// The scenario's duration, s.
    pub duration: Option<f64>,
    /// The error that stopped a failed run.
    pub error: Option<String>,
}

impl FolderStatus {
    /// A warning for a folder whose run did not complete (`None` when it did).
    pub fn warning(&self, dir: &Path) -> Option<String> {
        let reached = match (self.simulated_time, self.duration) {
            (Some(t), Some(d)) => format!(" at t = {t:.3} s of {d} s"),
            (Some(t), None) => format!(" at t = {t:.3} s"),
            _ => String::new(),
        };
        match self.status {
            Some(RunStatus::Complete) => None,
            Some(RunStatus::Interrupted) => Some(format!(
                "{} holds an interrupted run (stopped{reached}): what follows shows it up to there",
                dir.display()
            )),
            Some(RunStatus::Failed) => Some(format!(
                "{} holds a failed run (stopped{reached}{}): what follows shows it up to there",
                dir.display(),
                self.error
                    .as_deref()
                    .map(|e| format!(": {e}"))
                    .unwrap_or_default()
            )),
            None => Some(format!(
                "{} has no summary.json with a status (its run did not finish, or was written \
                 before run folders carried one): it may be incomplete",
                dir.display()
            )),
        }
    }
}

/// Reads `<dir>/summary.json` for its status (a missing or unreadable file gives no
/// status, which [`FolderStatus::warning`] reports).
pub fn folder_status(dir: &Path) -> FolderStatus {
    let v: Option<serde_json::Value> = std::fs::read_to_string(dir.join("summary.json"))
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok());
    let get = |k: &str| v.as_ref().and_then(|v| v.get(k));
    FolderStatus {
        status: get("status").and_then(|s| serde_json::from_value(s.clone()).ok()),
        simulated_time: get("simulated_time").and_then(serde_json::Value::as_f64),
        duration: get("duration").and_then(serde_json::Value::as_f64),
        error: get("error").and_then(|e| e.as_str().map(String::from)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_claim_is_refused_until_the_first_is_released() {
        let out = tempfile::tempdir().unwrap();
        let a = RunFolder::claim(out.path(), "x").unwrap();
        let e = RunFolder::claim(out.path(), "x").unwrap_err().to_string();
        assert!(e.contains("another run") && e.contains(".x.lock"), "{e}");
        std::fs::write(a.staging().join("f"), "1").unwrap();
        assert!(
            !out.path().join("x").exists(),
            "nothing in place before the commit"
        );
        let dir = a.commit().unwrap();
        assert_eq!(std::fs::read_to_string(dir.join("f")).unwrap(), "1");
        // released: a new claim works and its commit replaces the folder as a whole
        let b = RunFolder::claim(out.path(), "x").unwrap();
        std::fs::write(b.staging().join("g"), "2").unwrap();
        let dir = b.commit().unwrap();
        assert!(!dir.join("f").exists() && dir.join("g").is_file());
        let names: Vec<_> = std::fs::read_dir(out.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, ["x"], "no lock, staging or replaced folder left");
    }

    #[test]
    fn a_claim_dropped_without_a_commit_leaves_nothing() {
        let out = tempfile::tempdir().unwrap();
        let a = RunFolder::claim(out.path(), "y").unwrap();
        std::fs::write(a.staging().join("partial.csv"), "t\n").unwrap();
        drop(a);
        assert_eq!(std::fs::read_dir(out.path()).unwrap().count(), 0);
    }

    #[test]
    fn paths_inside_the_run_folder_are_staged() {
        let out = tempfile::tempdir().unwrap();
        let a = RunFolder::claim(out.path(), "z").unwrap();
        assert_eq!(
            a.staged(&out.path().join("z/video.mp4")),
            a.staging().join("video.mp4")
        );
        let elsewhere = out.path().join("v.mp4");
        assert_eq!(a.staged(&elsewhere), elsewhere);
    }
}
