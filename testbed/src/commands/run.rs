//! `hydromuscle-testbed run`: scenario files to run folders, several in parallel with a
//! line per finished run, or one rendered while it runs (`--video`, `--png-every`,
//! `--frames-dir`).

use super::{Ended, print_video, say_interrupted};
use crate::error::{Result, TestbedError};
use crate::run::folder::{RunFolder, RunStatus};
use crate::run::interrupt;
use crate::run::observer::Tee;
use crate::run::progress::Progress;
use crate::scenario::{self, RunSummary, Scenario};
use crate::view::recorder::{VideoOptions, VideoRecorder};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Parses every scenario file first (a malformed one stops before any run), with the
/// run-folder plots switched off when `no_plots`.
/// Names are resolved to files ([`scenario::resolve`]); two scenarios with one name (the
/// same file twice, or two files with one `name`) are refused: their run folders would
/// be one.
pub fn load_scenarios(files: &[PathBuf], no_plots: bool) -> Result<Vec<Scenario>> {
    let list: Vec<Scenario> = files
        .iter()
        .map(|f| {
            let f = scenario::resolve(f)?;
            Scenario::from_file(&f).map(|mut s| {
                s.no_plots = no_plots;
                s
            })
        })
        .collect::<Result<_>>()?;
    for (i, a) in list.iter().enumerate() {
        if let Some(b) = list[..i].iter().find(|b| b.name == a.name) {
            return Err(TestbedError::invalid(
                "scenarios",
                format!("{} and {}", b.file.display(), a.file.display()),
                format!(
                    "both are named `{}`: their runs would write one run folder; run them \
                     one after the other, or give one another `name`",
                    a.name
                ),
            ));
        }
    }
    Ok(list)
}

/// Runs scenario files on `jobs` threads (each makes its own driver: FMU instances are not
/// `Send`), printing one line per finished run; a single run prints its summary.
pub fn run_set(
    files: &[PathBuf],
    out: &Path,
    jobs: Option<usize>,
    no_plots: bool,
    quiet: bool,
) -> Result<Ended> {
    // parse everything first: a malformed file stops the set before any run
    let list = load_scenarios(files, no_plots)?;
    let progress = Progress::new(quiet, list.len());
    if list.len() == 1 {
        return run_one(&list[0], out, &progress);
    }
    let jobs = jobs
        .unwrap_or_else(|| {
            std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(1)
        })
        .clamp(1, list.len());
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let failures = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        for _ in 0..jobs {
            scope.spawn(|| {
                while !interrupt::requested() {
                    let i = next.fetch_add(1, Ordering::SeqCst);
                    let Some(s) = list.get(i) else { break };
                    let mut bar = progress.run(&s.name, s.duration);
                    let result = s.run_observed(out, Some(&mut bar));
                    progress.finished(bar);
                    let k = done.fetch_add(1, Ordering::SeqCst) + 1;
                    let line = format!("[{k}/{}] {}", list.len(), finished_line(s, &result));
                    progress.println(&line);
                    if result.is_err() {
                        failures.lock().map(|mut f| f.push(s.name.clone())).ok();
                    }
                }
            });
        }
    });
    progress.finish();
    let failures = failures.into_inner().unwrap_or_default();
    if interrupt::requested() {
        let started = next.into_inner().min(list.len());
        eprintln!(
            "interrupted: {} of {} runs were not started; the interrupted ones keep their run \
             so far in {} (summary.json: \"status\": \"interrupted\")",
            list.len() - started,
            list.len(),
            out.display()
        );
        return Ok(Ended::Interrupted);
    }
    if failures.is_empty() {
        Ok(Ended::Done)
    } else {
        Err(TestbedError::Driver(format!(
            "{} of {} runs failed: {}",
            failures.len(),
            list.len(),
            failures.join(", ")
        )))
    }
}

/// One scenario run with its bar; prints its headline figures ([`RunSummary::headline`]).
fn run_one(s: &Scenario, out: &Path, progress: &Progress) -> Result<Ended> {
    let mut bar = progress.run(&s.name, s.duration);
    let summary = s.run_observed(out, Some(&mut bar));
    progress.finished(bar);
    let summary = summary?;
    println!("{}", summary.headline(&out.join(&summary.name)));
    if summary.status == RunStatus::Interrupted {
        say_interrupted(&summary, out);
        return Ok(Ended::Interrupted);
    }
    Ok(Ended::Done)
}

/// The line a set prints for the finished run of `s` (after its `[k/n] `).
fn finished_line(s: &Scenario, result: &Result<RunSummary>) -> String {
    match result {
        Ok(r) if r.status == RunStatus::Interrupted => format!(
            "{}: interrupted at t = {:.3} s of {} s (the run so far is kept)",
            r.name, r.simulated_time, r.duration
        ),
        Ok(r) => format!(
            "{}: {:.1} s in {:.2} s, angle {:.1} .. {:.1} deg, efficiency {}",
            r.name,
            r.simulated_time,
            r.wall_time,
            r.angle_range_deg[0],
            r.angle_range_deg[1],
            r.efficiency
                .map(|e| format!("{:.1} %", 100.0 * e))
                .unwrap_or_else(|| "-".into())
        ),
        Err(e) => format!("{}: FAILED: {e}", s.name),
    }
}

/// One scenario rendered while it runs; prints the run summary and the render figures.
/// The video and the PNGs inside the run folder are written into its staging folder and
/// put in place with it; an interrupted run finishes its MP4 first.
pub fn run_video(
    files: &[PathBuf],
    out: &Path,
    mut options: VideoOptions,
    no_plots: bool,
    quiet: bool,
) -> Result<Ended> {
    if files.len() != 1 {
        return Err(TestbedError::invalid(
            "scenarios",
            files.len(),
            "--video / --frames-dir / --png-every render one scenario at a time",
        ));
    }
    let s = load_scenarios(files, no_plots)?.remove(0);
    let folder = RunFolder::claim(out, &s.name)?;
    options.video = options.video.map(|v| folder.staged(&v));
    options.frames_dir = match options.frames_dir {
        Some(d) => Some(folder.staged(&d)),
        None if options.png_every.is_some() => Some(folder.staging().join("frames")),
        None => None,
    };
    let unstage = |p: &Path| -> PathBuf {
        p.strip_prefix(folder.staging())
            .map(|rel| folder.target().join(rel))
            .unwrap_or_else(|_| p.to_path_buf())
    };
    let mut rec = VideoRecorder::new(options, s.supply_pressure())?;
    eprintln!("rendering {} on {}", s.name, rec.adapter());
    let progress = Progress::new(quiet, 1);
    let mut bar = progress.run(&s.name, s.duration);
    let outcome = s.run_in(
        &folder,
        Some(&mut Tee {
            first: &mut rec,
            second: &mut bar,
        }),
    );
    progress.finished(bar);
    let outcome = outcome?;
    // the MP4 is finished (it decodes) before the folder is put in place, also when the
    // run was interrupted or failed
    let mut v = rec.finish()?;
    v.video = v.video.map(|p| unstage(&p));
    v.pngs = v.pngs.iter().map(|p| unstage(p)).collect();
    folder.commit()?;
    if let Some(e) = outcome.error {
        return Err(e);
    }
    let summary = outcome.summary;
    println!("{}", summary.headline(&out.join(&summary.name)));
    print_video(
        &v,
        " for the whole pipeline (physics + FMU + render + encode)",
    );
    if summary.status == RunStatus::Interrupted {
        say_interrupted(&summary, out);
        return Ok(Ended::Interrupted);
    }
    Ok(Ended::Done)
}

/// `run --rerun [FILE]`: each finished run folder of `files` gets its Rerun recording
/// (`<out>/<name>/recording.rrd`, or `file` for a single scenario), written from the folder
/// the run left, so that the recording holds exactly what the folder holds.
pub fn record_runs(files: &[PathBuf], out: &Path, file: Option<&Path>) -> Result<()> {
    let list = load_scenarios(files, true)?;
    if file.is_some() && list.len() != 1 {
        return Err(TestbedError::invalid(
            "--rerun FILE",
            list.len(),
            "one file holds one run: give --rerun without a file for several scenarios (each \
             run folder gets its recording.rrd)",
        ));
    }
    for s in &list {
        super::view::record_run(&out.join(&s.name), file, &s.file)?;
    }
    Ok(())
}
