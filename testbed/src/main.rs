//! `hydromuscle-testbed`: command line of the rapier rig.
//!
//! - `bench`: the cost of a step of the full rig (six fibers, constant tensions or the FMU,
//!   buckled shapes of the slack fibers) and of a whole scenario run, headless on one
//!   core (`hydromuscle_testbed::bench`);
//! - `run`: scenario files to run folders (timeseries.csv, summary.json, frames.csv), with
//!   `--video` rendered while they run;
//! - `render`: a run folder rendered afterwards from its frames.csv;
//! - `hold`: the equilibrium tension at each thesis load and angle against m g L / R.

use clap::{Parser, Subcommand};
use hydromuscle_testbed::fmu_archive::FmiVersion;
use hydromuscle_testbed::fmu_driver::{FmuDriver, FmuDriverOptions, ParamValue};
use hydromuscle_testbed::observer::Tee;
use hydromuscle_testbed::progress::Progress;
use hydromuscle_testbed::video::{VideoOptions, VideoRecorder};
use hydromuscle_testbed::*;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "hydromuscle-testbed",
    about = "rapier3d testbed of the thesis's robot-arm rig"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// How the frames of a video or PNG series are rendered (`run --video` and `render`).
/// Each option is `None` unless given, so that a run without a video can refuse them.
#[derive(clap::Args)]
struct FrameArgs {
    /// Video frames per second of simulated time (default 30; a run's frames.csv records
    /// 60: use 60 or a divisor for a replay at the live run's exact instants).
    #[arg(long)]
    fps: Option<f64>,
    /// Frame width, pixels (default 1280).
    #[arg(long)]
    width: Option<u32>,
    /// Frame height, pixels (default 720).
    #[arg(long)]
    height: Option<u32>,
    /// Anti-aliasing: fxaa (default: a GPU pass on a real GPU, a CPU pass on the read-back
    /// frame on a CPU renderer, several times cheaper than MSAA 4 there), msaa4
    /// (smoother, cheap on a real GPU) or none.
    #[arg(long, conflicts_with_all = ["msaa", "fxaa"])]
    aa: Option<String>,
    /// MSAA samples, 1 or 4 (the older flag: alone, `--msaa 4` is `--aa msaa4` and
    /// `--msaa 1` is `--aa none`; with --fxaa, MSAA and FXAA both).
    #[arg(long)]
    msaa: Option<u32>,
    /// FXAA pass (the older flag: alone, `--aa fxaa`).
    #[arg(long)]
    fxaa: bool,
    /// Camera: side (default: the whole rig with a bundle close-up inset), bundle or
    /// orbit.
    #[arg(long)]
    camera: Option<String>,
    /// Write PNG frames into this folder (every frame, or every --png-every s).
    #[arg(long)]
    frames_dir: Option<std::path::PathBuf>,
    /// Simulated time between PNG snapshots, s (default folder: the run folder's
    /// `frames/`).
    #[arg(long)]
    png_every: Option<f64>,
}

impl FrameArgs {
    /// Whether any frame output was asked for besides `video`.
    fn wants_frames(&self) -> bool {
        self.frames_dir.is_some() || self.png_every.is_some()
    }

    /// The rendering options given, by flag name (they need a video or PNG output).
    fn render_flags(&self) -> Vec<&'static str> {
        let mut v = Vec::new();
        for (given, flag) in [
            (self.fps.is_some(), "--fps"),
            (self.width.is_some(), "--width"),
            (self.height.is_some(), "--height"),
            (self.aa.is_some(), "--aa"),
            (self.msaa.is_some(), "--msaa"),
            (self.fxaa, "--fxaa"),
            (self.camera.is_some(), "--camera"),
        ] {
            if given {
                v.push(flag);
            }
        }
        v
    }

    /// The recorder's options, writing the MP4 to `video` if given.
    fn options(self, video: Option<std::path::PathBuf>) -> Result<VideoOptions> {
        let d = VideoOptions::default();
        let (msaa, fxaa) = match (self.aa, self.msaa, self.fxaa) {
            (Some(aa), _, _) => {
                let a: hydromuscle_render::Antialiasing = aa.parse().map_err(|_| {
                    TestbedError::invalid("--aa", &aa, "must be fxaa, msaa4 or none")
                })?;
                (a.msaa_samples(), a.fxaa())
            }
            (None, None, false) => (d.msaa, d.fxaa),
            (None, msaa, fxaa) => (msaa.unwrap_or(if fxaa { 1 } else { 4 }), fxaa),
        };
        Ok(VideoOptions {
            video,
            fps: self.fps.unwrap_or(d.fps),
            width: self.width.unwrap_or(d.width),
            height: self.height.unwrap_or(d.height),
            msaa,
            fxaa,
            // the command line overlaps rendering with the run (nothing reads the frames
            // between pushes)
            overlap: true,
            camera: match self.camera {
                Some(c) => c.parse()?,
                None => d.camera,
            },
            frames_dir: self.frames_dir,
            png_every: self.png_every,
        })
    }
}

#[derive(Subcommand)]
enum Command {
    /// Print the cost of one step of the full rig (constant tensions, or `--fmu`), of the
    /// buckled shapes, and (with `--scenario`) of a whole scenario run per step.
    Bench {
        /// Timed steps (after as many warm-up steps).
        #[arg(long, default_value_t = 20_000)]
        steps: usize,
        /// Physics step, s.
        #[arg(long, default_value_t = 1e-3)]
        dt: f64,
        /// Drive the rig with this FMU archive (the default experiment in external-plant
        /// mode) instead of constant tensions.
        #[arg(long)]
        fmu: Option<std::path::PathBuf>,
        /// FMI version of `--fmu` (2 or 3).
        #[arg(long, default_value_t = 3)]
        fmi: u8,
        /// Instead, time the whole run of this scenario file (rig, FMU, measurements,
        /// timeseries.csv and frames.csv; no plots) into a temporary folder.
        #[arg(long)]
        scenario: Option<std::path::PathBuf>,
        /// How the rig closes the Scotch yoke: `joint` (the loop-closing joint) or
        /// `analytic` (the carriage placed at q = R sin theta, mapped to the elbow; the
        /// default, as in a scenario without `[rig] yoke`).
        #[arg(long, default_value_t = YokeModel::default())]
        yoke: YokeModel,
        /// How the rig models the elbow: `multibody` (a joint of rapier's multibody, the
        /// default) or `impulse` (an impulse revolute joint on the free arm; with the
        /// analytic yoke; rig/elbow.rs says what it keeps and what not).
        #[arg(long, default_value_t = ElbowJoint::default())]
        elbow: ElbowJoint,
        /// With constant tensions: the rig's muscle sidecar instead of the thesis's six
        /// fibers (e.g. `bench/muscles_12.toml`, twelve fibers for the scale table).
        #[arg(long)]
        sidecar: Option<std::path::PathBuf>,
    },
    /// Run scenarios; results go to `<out>/<name>/` (timeseries.csv, summary.json, ...).
    /// Ctrl-C stops them, keeping the run so far (summary.json says "interrupted").
    Run {
        /// Scenario files (TOML), or scenario names as `list` prints them; several run in
        /// parallel.
        #[arg(required = true)]
        scenarios: Vec<std::path::PathBuf>,
        /// Folder for run folders.
        #[arg(long, default_value = "runs")]
        out: std::path::PathBuf,
        /// Parallel runs (default: the available cores).
        #[arg(long)]
        jobs: Option<usize>,
        /// Do not write the run folders' PNG plots.
        #[arg(long)]
        no_plots: bool,
        /// Render the run to this H.264 MP4 (one scenario only).
        #[arg(long)]
        video: Option<std::path::PathBuf>,
        #[command(flatten)]
        frames: FrameArgs,
        /// No progress bars (they are drawn on stderr only when it is a terminal).
        #[arg(long, short)]
        quiet: bool,
    },
    /// Render a finished run afterwards from its run folder (its frames.csv).
    Render {
        /// The run folder (`<out>/<scenario name>`).
        run: std::path::PathBuf,
        /// Write an H.264 MP4 here (default, without --png-every or --frames-dir:
        /// `<run>/video.mp4`).
        #[arg(long)]
        video: Option<std::path::PathBuf>,
        #[command(flatten)]
        frames: FrameArgs,
        /// No progress bar (it is drawn on stderr only when it is a terminal).
        #[arg(long, short)]
        quiet: bool,
    },
    /// List the scenarios (name, file, description) in a folder.
    List {
        /// Folder of scenario files (default: ./scenarios, else the shipped folder).
        dir: Option<std::path::PathBuf>,
    },
    /// Find the equilibrium bundle tension at each load and angle (bisection) and compare it
    /// with m g L / R.
    Hold,
}

fn bench(
    steps: usize,
    dt: f64,
    fmu: Option<std::path::PathBuf>,
    fmi: u8,
    yoke: YokeModel,
    elbow: ElbowJoint,
    sidecar: Option<std::path::PathBuf>,
) -> Result<()> {
    let what = format!(", {yoke} yoke, {elbow} elbow");
    match (fmu, sidecar) {
        (Some(_), Some(s)) => Err(TestbedError::invalid(
            "--sidecar",
            s.display(),
            "times constant tensions only (the FMU drives the thesis's six fibers)",
        )),
        (None, sidecar) => bench_with(
            bench::held_rig(dt, yoke, elbow, sidecar.as_deref())?,
            steps,
            &format!("constant tensions{what}"),
        ),
        (Some(path), None) => {
            let version = match fmi {
                2 => FmiVersion::Fmi2,
                3 => FmiVersion::Fmi3,
                v => return Err(TestbedError::invalid("fmi", v, "must be 2 or 3")),
            };
            let load = 4.54;
            let rig = Rig::thesis(RigOptions {
                dt,
                load_mass: Some(load),
                yoke,
                elbow,
                ..RigOptions::default()
            })?;
            let options = FmuDriverOptions {
                version,
                parameters: vec![("arm.load_mass".into(), ParamValue::Real(load))],
                ..FmuDriverOptions::default()
            };
            let driver = FmuDriver::open(&path, rig.fiber_count(), &options)?;
            bench_with(
                Testbed::new(rig, driver)?,
                steps,
                &format!(
                    "{} (FMI {fmi}, its default experiment){what}",
                    path.display()
                ),
            )
        }
    }
}

fn bench_with<D: MuscleDriver>(mut tb: Testbed<D>, steps: usize, what: &str) -> Result<()> {
    let f = bench::rig_step(&mut tb, steps)?;
    let (dt, physics, shape) = (f.dt, f.step.wall, f.shapes.wall);
    let both = physics + shape;
    let n = tb.rig().fiber_count();
    println!(
        "rig: {n} fibers ({} slack at the end), dt = {:.3} ms, driver: {what}, one core",
        f.slack,
        dt * 1e3
    );
    println!(
        "driver + physics step:    {:8.2} us  ({:9.0} steps/s, {:6.1}x real time), {:.2} us CPU",
        physics * 1e6,
        1.0 / physics,
        dt / physics,
        f.step.cpu * 1e6
    );
    println!(
        "{:<26}{:8.2} us per evaluation, {:.2} us CPU (max arc-length error {:.2e})",
        format!("buckled shapes (all {n}):"),
        shape * 1e6,
        f.shapes.cpu * 1e6,
        f.arc_error
    );
    println!(
        "+ shapes every step:        {:6.2} us  ({:9.0} steps/s, {:6.1}x real time)",
        both * 1e6,
        1.0 / both,
        dt / both
    );
    // shapes are data the renderer draws: a run evaluates them once per video frame
    let video = physics + shape * dt * 30.0;
    println!(
        "+ shapes per 30 fps frame:  {:6.2} us  ({:9.0} steps/s, {:6.1}x real time)",
        video * 1e6,
        1.0 / video,
        dt / video
    );
    println!(
        "angle after {:.1} s: {:.4} deg",
        f.time,
        f.angle.to_degrees()
    );
    Ok(())
}

fn bench_run_loop(scenario: &std::path::Path) -> Result<()> {
    let out = std::env::temp_dir();
    let f = bench::run_loop(scenario, &out)?;
    println!(
        "whole run loop: scenario {} ({} steps of {:.3} ms: rig, FMU, measurements, timeseries.csv, frames.csv; no plots), one core",
        f.name,
        f.steps,
        f.dt * 1e3
    );
    println!(
        "run per step:             {:8.2} us  ({:9.0} steps/s, {:6.1}x real time), {:.2} us CPU (step loop alone {:.2} us wall)",
        f.per_step.wall * 1e6,
        1.0 / f.per_step.wall,
        f.dt / f.per_step.wall,
        f.per_step.cpu * 1e6,
        f.loop_wall_per_step * 1e6
    );
    Ok(())
}

fn drift(load: f64, theta: f64, tension: f64) -> Result<f64> {
    let rig = Rig::thesis(RigOptions {
        load_mass: Some(load),
        initial_angle: Some(theta),
        ..RigOptions::frictionless()
    })?;
    let mut tb = Testbed::new(rig, ConstantTension::recruited(tension, 6, 2, 3, 0.1778)?)?;
    tb.run(200)?;
    Ok(tb.rig().arm_angle() - theta)
}

fn hold() -> Result<()> {
    println!("load kg  angle deg   m g L / R N   equilibrium N   error %");
    let mut worst: f64 = 0.0;
    for load in [2.27, 4.54, 6.80, 9.07] {
        for deg in [-25.0, -10.0, 5.0] {
            let theta = f64::to_radians(deg);
            let f0 = load * 9.81 * 0.46 / 0.0356;
            let (mut lo, mut hi) = (0.95 * f0, 1.05 * f0);
            for _ in 0..30 {
                let mid = 0.5 * (lo + hi);
                if drift(load, theta, mid)? > 0.0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            let eq = 0.5 * (lo + hi);
            let err = (eq / f0 - 1.0) * 100.0;
            worst = worst.max(err.abs());
            println!("{load:7.2}  {deg:9.1}   {f0:11.2}   {eq:13.3}   {err:+8.4}");
        }
    }
    println!("largest error: {worst:.4} % (must be < 1 %)");
    Ok(())
}

/// Runs scenario files on `jobs` threads (each makes its own driver: FMU instances are not
/// `Send`), printing one line per finished run; a single run prints its summary.
/// Parses every scenario file first (a malformed one stops before any run), with the
/// run-folder plots switched off when `no_plots`.
/// Names are resolved to files ([`scenario::resolve`]); two scenarios with one name (the
/// same file twice, or two files with one `name`) are refused: their run folders would
/// be one.
fn load_scenarios(files: &[std::path::PathBuf], no_plots: bool) -> Result<Vec<scenario::Scenario>> {
    let list: Vec<scenario::Scenario> = files
        .iter()
        .map(|f| {
            let f = scenario::resolve(f)?;
            scenario::Scenario::from_file(&f).map(|mut s| {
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

/// What a finished `run` or `render` tells the shell: success, or stopped by a signal.
#[derive(PartialEq)]
enum Ended {
    Done,
    Interrupted,
}

/// Prints the stderr notice of an interrupted run.
fn say_interrupted(s: &scenario::RunSummary, out: &std::path::Path) {
    eprintln!(
        "interrupted: {} stopped at t = {:.3} s of {} s; {} holds the run so far \
         (summary.json: \"status\": \"interrupted\")",
        s.name,
        s.simulated_time,
        s.duration,
        out.join(&s.name).display()
    );
}

fn run_set(
    files: &[std::path::PathBuf],
    out: &std::path::Path,
    jobs: Option<usize>,
    no_plots: bool,
    quiet: bool,
) -> Result<Ended> {
    // parse everything first: a malformed file stops the set before any run
    let list = load_scenarios(files, no_plots)?;
    let progress = Progress::new(quiet, list.len());
    if list.len() == 1 {
        let mut bar = progress.run(&list[0].name, list[0].duration);
        let summary = list[0].run_observed(out, Some(&mut bar));
        progress.finished(bar);
        let summary = summary?;
        println!(
            "{}",
            serde_json::to_string_pretty(&summary).unwrap_or_default()
        );
        if summary.status == hydromuscle_testbed::run_folder::RunStatus::Interrupted {
            say_interrupted(&summary, out);
            return Ok(Ended::Interrupted);
        }
        return Ok(Ended::Done);
    }
    let jobs = jobs
        .unwrap_or_else(|| {
            std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(1)
        })
        .clamp(1, list.len());
    let next = std::sync::atomic::AtomicUsize::new(0);
    let done = std::sync::atomic::AtomicUsize::new(0);
    let failures = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        for _ in 0..jobs {
            scope.spawn(|| {
                loop {
                    if hydromuscle_testbed::interrupt::requested() {
                        break;
                    }
                    let i = next.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                    let Some(s) = list.get(i) else { break };
                    let mut bar = progress.run(&s.name, s.duration);
                    let result = s.run_observed(out, Some(&mut bar));
                    progress.finished(bar);
                    let k = done.fetch_add(1, std::sync::atomic::Ordering::SeqCst) + 1;
                    match result {
                        Ok(r) if r.status == hydromuscle_testbed::run_folder::RunStatus::Interrupted => {
                            progress.println(&format!(
                                "[{k}/{}] {}: interrupted at t = {:.3} s of {} s (the run so far is kept)",
                                list.len(), r.name, r.simulated_time, r.duration
                            ));
                        }
                        Ok(r) => progress.println(&format!(
                            "[{k}/{}] {}: {:.1} s in {:.2} s, angle {:.1} .. {:.1} deg, efficiency {}",
                            list.len(),
                            r.name,
                            r.simulated_time,
                            r.wall_time,
                            r.angle_range_deg[0],
                            r.angle_range_deg[1],
                            r.efficiency.map(|e| format!("{:.1} %", 100.0 * e)).unwrap_or_else(|| "-".into())
                        )),
                        Err(e) => {
                            progress.println(&format!("[{k}/{}] {}: FAILED: {e}", list.len(), s.name));
                            failures.lock().map(|mut f| f.push(s.name.clone())).ok();
                        }
                    }
                }
            });
        }
    });
    progress.finish();
    let failures = failures.into_inner().unwrap_or_default();
    if hydromuscle_testbed::interrupt::requested() {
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

/// One scenario rendered while it runs; prints the run summary and the render figures.
/// The video and the PNGs inside the run folder are written into its staging folder and
/// put in place with it; an interrupted run finishes its MP4 first.
fn run_video(
    files: &[std::path::PathBuf],
    out: &std::path::Path,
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
    let folder = hydromuscle_testbed::run_folder::RunFolder::claim(out, &s.name)?;
    options.video = options.video.map(|v| folder.staged(&v));
    options.frames_dir = match options.frames_dir {
        Some(d) => Some(folder.staged(&d)),
        None if options.png_every.is_some() => Some(folder.staging().join("frames")),
        None => None,
    };
    let unstage = |p: &std::path::Path| -> std::path::PathBuf {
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
    println!(
        "{}",
        serde_json::to_string_pretty(&summary).unwrap_or_default()
    );
    println!(
        "video: {} frames {}x{} {} on {}: {:.1} s wall, {:.1} frames/s for the whole \
         pipeline (physics + FMU + render + encode), render {:.1} ms/frame, encoder hand-off \
         and PNGs {:.1} ms/frame",
        v.frames,
        v.width,
        v.height,
        v.antialiasing(),
        v.adapter,
        v.wall_s,
        v.pipeline_fps,
        1e3 * v.render_s / v.frames.max(1) as f64,
        1e3 * v.output_s / v.frames.max(1) as f64,
    );
    if let Some(p) = &v.video {
        println!(
            "  {}: {} frames, {:.2} s, {:.1} MB",
            p.display(),
            v.video_frames,
            v.video_duration_s,
            v.video_bytes as f64 / 1e6
        );
    }
    if let Some(first) = v.pngs.first() {
        println!("  {} PNG frames, first {}", v.pngs.len(), first.display());
    }
    if summary.status == hydromuscle_testbed::run_folder::RunStatus::Interrupted {
        say_interrupted(&summary, out);
        return Ok(Ended::Interrupted);
    }
    Ok(Ended::Done)
}

/// Renders a run folder afterwards and prints the render figures.
fn render(run: &std::path::Path, mut options: VideoOptions, quiet: bool) -> Result<Ended> {
    if options.video.is_none() && options.frames_dir.is_none() && options.png_every.is_none() {
        options.video = Some(run.join("video.mp4"));
    }
    if run.join(hydromuscle_testbed::frames::FRAMES_FILE).is_file()
        && let Some(w) = hydromuscle_testbed::run_folder::folder_status(run).warning(run)
    {
        eprintln!("warning: {w}");
    }
    let progress = Progress::new(quiet, 1);
    let name = run.file_name().map(|n| n.to_string_lossy().into_owned());
    let mut bar = None;
    let v = hydromuscle_testbed::replay::render_run_with(run, options, &mut |done, total| {
        bar.get_or_insert_with(|| progress.frames(name.as_deref().unwrap_or("render"), total))
            .set_position(done as u64);
    });
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let v = v?;
    print_video(&v);
    if hydromuscle_testbed::interrupt::requested() {
        eprintln!(
            "interrupted: the render stopped after {} frames; the MP4 holds them",
            v.frames
        );
        return Ok(Ended::Interrupted);
    }
    Ok(Ended::Done)
}

fn print_video(v: &hydromuscle_testbed::video::VideoSummary) {
    println!(
        "video: {} frames {}x{} {} on {}: {:.1} s wall, {:.1} frames/s, render {:.1} \
         ms/frame, encoder hand-off and PNGs {:.1} ms/frame",
        v.frames,
        v.width,
        v.height,
        v.antialiasing(),
        v.adapter,
        v.wall_s,
        v.pipeline_fps,
        1e3 * v.render_s / v.frames.max(1) as f64,
        1e3 * v.output_s / v.frames.max(1) as f64,
    );
    if let Some(p) = &v.video {
        println!(
            "  {}: {} frames, {:.2} s, {:.1} MB",
            p.display(),
            v.video_frames,
            v.video_duration_s,
            v.video_bytes as f64 / 1e6
        );
    }
    if let Some(first) = v.pngs.first() {
        println!("  {} PNG frames, first {}", v.pngs.len(), first.display());
    }
}

/// Refuses rendering flags on a run that renders nothing (they would be ignored).
fn check_render_flags(frames: &FrameArgs, video: &Option<std::path::PathBuf>) -> Result<()> {
    let flags = frames.render_flags();
    if video.is_none() && !frames.wants_frames() && !flags.is_empty() {
        return Err(TestbedError::invalid(
            flags.join(" "),
            "given",
            "applies to a rendered run only: add --video FILE, --png-every S or --frames-dir \
             DIR (or render the run folder afterwards with `render`)",
        ));
    }
    Ok(())
}

fn main() -> ExitCode {
    // SAFETY: first thing in main, before any thread exists
    unsafe { hydromuscle_render::prepare_runtime_dir() };
    // A closed stdout pipe (`hydromuscle-testbed bench | head`) ends the process quietly,
    // as it ends `cat` or `grep`, instead of a "failed printing to stdout" panic from
    // `println!`. The binary writes to no other pipe (files only; no child processes).
    // SAFETY: first thing in main, before any thread exists; SIG_DFL is a valid handler.
    #[cfg(unix)]
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    if matches!(cli.command, Command::Run { .. } | Command::Render { .. })
        && let Err(e) = hydromuscle_testbed::interrupt::install()
    {
        eprintln!("warning: {e}: Ctrl-C will stop runs without writing their summary");
    }
    let result = match cli.command {
        Command::Bench {
            steps,
            dt,
            fmu,
            fmi,
            scenario,
            yoke,
            elbow,
            sidecar,
        } => match scenario {
            Some(path) => bench_run_loop(&path),
            None => bench(steps, dt, fmu, fmi, yoke, elbow, sidecar),
        }
        .map(|()| Ended::Done),
        Command::Hold => hold().map(|()| Ended::Done),
        Command::Run {
            scenarios,
            out,
            jobs,
            no_plots,
            video,
            frames,
            quiet,
        } => check_render_flags(&frames, &video).and_then(|()| {
            if video.is_some() || frames.wants_frames() {
                frames
                    .options(video)
                    .and_then(|options| run_video(&scenarios, &out, options, no_plots, quiet))
            } else {
                run_set(&scenarios, &out, jobs, no_plots, quiet)
            }
        }),
        Command::Render {
            run,
            video,
            frames,
            quiet,
        } => frames
            .options(video)
            .and_then(|options| render(&run, options, quiet)),
        Command::List { dir } => list(dir).map(|()| Ended::Done),
    };
    match result {
        Ok(Ended::Done) => ExitCode::SUCCESS,
        Ok(Ended::Interrupted) => ExitCode::from(hydromuscle_testbed::interrupt::EXIT_INTERRUPTED),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Prints the scenarios of `dir` (default: [`scenario::scenario_dirs`]): name, file,
/// description; `run` takes either the name or the file.
fn list(dir: Option<std::path::PathBuf>) -> Result<()> {
    let dirs = match dir {
        Some(d) => vec![d],
        None => {
            let d = scenario::scenario_dirs();
            if d.is_empty() {
                return Err(TestbedError::Io {
                    path: "scenarios".into(),
                    source: std::io::Error::new(
                        std::io::ErrorKind::NotFound,
                        format!(
                            "no scenarios folder here, and the shipped one ({}) is gone: \
                             give the folder",
                            scenario::SHIPPED_SCENARIOS
                        ),
                    ),
                });
            }
            d.into_iter().take(1).collect()
        }
    };
    use std::io::Write as _;
    let mut out = std::io::stdout().lock();
    for d in dirs {
        let mut text = format!("# {} (`run NAME` or `run FILE`)\n", d.display());
        for f in scenario::list(&d)? {
            match scenario::Scenario::from_file(&f) {
                Ok(s) => text.push_str(&format!("{:28} {}\n", s.name, s.description)),
                Err(e) => text.push_str(&format!("{:28} INVALID: {e}\n", f.display())),
            }
        }
        // a closed pipe (`list | head`) is not an error
        if let Err(e) = out.write_all(text.as_bytes())
            && e.kind() != std::io::ErrorKind::BrokenPipe
        {
            return Err(TestbedError::write(std::path::Path::new("stdout"))(e));
        }
    }
    Ok(())
}
