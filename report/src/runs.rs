//! Running the testbed's scenarios for the report: the shipped `scenarios/*.toml`, their
//! archives taken from `--fmu-dir`, in parallel across cores (as the testbed CLI's
//! parallel run), each writing its run folder (timeseries.csv, summary.json, plots).

use crate::error::{ReportError, Result};
use hydromuscle_testbed::run::timeseries::TimeSeries;
use hydromuscle_testbed::scenario::{DriverSpec, RunSummary, Scenario};
use std::path::{Path, PathBuf};

/// A finished run: its scenario, summary and folder.
#[derive(Clone, Debug)]
pub struct Run {
    /// The scenario as run (durations possibly shortened for the reduced report).
    pub scenario: Scenario,
    /// What the testbed measured.
    pub summary: RunSummary,
    /// `<out>/runs/<name>`.
    pub dir: PathBuf,
}

impl Run {
    /// The run's time series.
    pub fn timeseries(&self) -> Result<TimeSeries> {
        Ok(TimeSeries::read(&self.dir.join("timeseries.csv"))?)
    }
}

/// Loads `dir/<name>.toml` and points its archive at `fmu_dir` (same file name).
pub fn load(dir: &Path, name: &str, fmu_dir: &Path) -> Result<Scenario> {
    let mut s = Scenario::from_file(&dir.join(format!("{name}.toml")))?;
    if let DriverSpec::Fmu { archive, .. } = &mut s.driver {
        let file = archive.file_name().ok_or_else(|| {
            ReportError::invalid(
                "archive",
                archive.display(),
                "scenario archive has no file name",
            )
        })?;
        let fmu = std::path::absolute(fmu_dir.join(file)).map_err(|source| ReportError::Io {
            path: fmu_dir.to_path_buf(),
            source,
        })?;
        if !fmu.is_file() {
            return Err(ReportError::invalid(
                "--fmu-dir",
                fmu_dir.display(),
                format!(
                    "{} is missing (scenario {name}): run scripts/build-fmu.sh",
                    fmu.display()
                ),
            ));
        }
        *archive = fmu;
    }
    Ok(s)
}

/// Runs `list` on `jobs` threads into `out`; every run must succeed.
pub fn run_all(list: Vec<Scenario>, out: &Path, jobs: usize, log: bool) -> Result<Vec<Run>> {
    let jobs = jobs.clamp(1, list.len().max(1));
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results: std::sync::Mutex<Vec<(usize, Result<RunSummary>)>> = Default::default();
    std::thread::scope(|scope| {
        for _ in 0..jobs {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                    let Some(s) = list.get(i) else { break };
                    let r = s.run(out).map_err(ReportError::from);
                    if log {
                        match &r {
                            Ok(r) => eprintln!(
                                "  run {:28} {:5.1} s simulated in {:5.2} s",
                                r.name, r.simulated_time, r.wall_time
                            ),
                            Err(e) => eprintln!("  run {:28} FAILED: {e}", s.name),
                        }
                    }
                    if let Ok(mut v) = results.lock() {
                        v.push((i, r));
                    }
                }
            });
        }
    });
    let mut results = results.into_inner().unwrap_or_default();
    results.sort_by_key(|(i, _)| *i);
    let mut runs = Vec::with_capacity(list.len());
    for ((_, r), s) in results.into_iter().zip(list) {
        let summary = r?;
        runs.push(Run {
            dir: out.join(&s.name),
            scenario: s,
            summary,
        });
    }
    Ok(runs)
}

/// The run named `name` in `runs`.
pub fn find<'a>(runs: &'a [Run], name: &str) -> Result<&'a Run> {
    runs.iter()
        .find(|r| r.scenario.name == name)
        .ok_or_else(|| ReportError::invalid("run", name, "was not run"))
}

/// Writes each run folder's Rerun recording (`<dir>/recording.rrd`, the testbed's
/// `view` writer) on `jobs` threads; `hydromuscle-testbed view <dir>` opens one.
pub fn record_all(runs: &[Run], jobs: usize) -> Result<()> {
    use hydromuscle_testbed::view::rerun_recording::{
        RECORDING_FILE, RecordingTarget, write_recording,
    };
    let next = std::sync::atomic::AtomicUsize::new(0);
    let failed: std::sync::Mutex<Option<ReportError>> = Default::default();
    std::thread::scope(|scope| {
        for _ in 0..jobs.clamp(1, runs.len().max(1)) {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                    let Some(r) = runs.get(i) else { break };
                    let target = RecordingTarget {
                        file: Some(r.dir.join(RECORDING_FILE)),
                        connect: None,
                        scenario: Some(r.scenario.file.clone()),
                    };
                    if let Err(e) = write_recording(&r.dir, &target)
                        && let Ok(mut f) = failed.lock()
                    {
                        f.get_or_insert(e.into());
                    }
                }
            });
        }
    });
    match failed.into_inner().ok().flatten() {
        Some(e) => Err(e),
        None => Ok(()),
    }
}
