//! `hydromuscle-testbed`: command line of the rapier rig.
//!
//! - `bench`: the cost of a step of the full rig (six fibers, constant tensions or the FMU,
//!   buckled shapes of the slack fibers) and of a whole scenario run, headless on one
//!   core (`hydromuscle_testbed::bench`);
//! - `run`: scenario files to run folders (timeseries.csv, summary.json, frames.csv), with
//!   `--video` rendered while they run;
//! - `render`: a run folder rendered afterwards from its frames.csv;
//! - `view`: a run folder's Rerun recording (recording.rrd), opened in the viewer;
//! - `hold`: the equilibrium tension at each thesis load and angle against m g L / R.
//!
//! This file is the command line only: what each subcommand does is
//! `hydromuscle_testbed::commands` and `hydromuscle_testbed::bench`.

use clap::{Parser, Subcommand};
use hydromuscle_testbed::bench::{self, BenchArgs};
use hydromuscle_testbed::commands::{self, Ended};
use hydromuscle_testbed::run::interrupt;
use hydromuscle_testbed::view::recorder::VideoOptions;
use hydromuscle_testbed::{ElbowJoint, Result, TestbedError, YokeModel};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "hydromuscle-testbed",
    version,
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
    frames_dir: Option<PathBuf>,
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
    fn options(self, video: Option<PathBuf>) -> Result<VideoOptions> {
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
        fmu: Option<PathBuf>,
        /// FMI version of `--fmu` (2 or 3).
        #[arg(long, default_value_t = 3)]
        fmi: u8,
        /// Instead, time the whole run of this scenario file (rig, FMU, measurements,
        /// timeseries.csv and frames.csv; no plots) into a temporary folder.
        #[arg(long)]
        scenario: Option<PathBuf>,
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
        sidecar: Option<PathBuf>,
    },
    /// Run scenarios; results go to `<out>/<name>/` (timeseries.csv, summary.json, ...).
    /// Ctrl-C stops them, keeping the run so far (summary.json says "interrupted").
    Run {
        /// Scenario files (TOML), or scenario names as `list` prints them; several run in
        /// parallel.
        #[arg(required = true)]
        scenarios: Vec<PathBuf>,
        /// Folder for run folders.
        #[arg(long, default_value = "runs")]
        out: PathBuf,
        /// Parallel runs (default: the available cores).
        #[arg(long)]
        jobs: Option<usize>,
        /// Do not write the run folders' PNG plots.
        #[arg(long)]
        no_plots: bool,
        /// Render the run to this H.264 MP4 (one scenario only).
        #[arg(long)]
        video: Option<PathBuf>,
        #[command(flatten)]
        frames: FrameArgs,
        /// When each run has finished, write its Rerun recording (default
        /// `<out>/<name>/recording.rrd`; `view` opens it).
        #[arg(long, num_args = 0..=1, value_name = "FILE.rrd")]
        rerun: Option<Option<PathBuf>>,
        /// No progress bars (they are drawn on stderr only when it is a terminal).
        #[arg(long, short)]
        quiet: bool,
    },
    /// Write a finished run's Rerun recording from its run folder (frames.csv,
    /// timeseries.csv, summary.json; no physics) and open it: the native viewer where a
    /// display exists, else `--web`.
    View {
        /// The run folder (`<out>/<scenario name>`).
        run: PathBuf,
        /// Write the recording here (default `<run>/recording.rrd`).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Serve the web viewer on 127.0.0.1 (prints the address; no network needed).
        #[arg(long)]
        web: bool,
        /// HTTP port of the web viewer (its gRPC server takes the next one).
        #[arg(long, default_value_t = 9090)]
        port: u16,
        /// Send the recording to a viewer that is already open, at this gRPC URL.
        #[arg(long, num_args = 0..=1, default_missing_value = "rerun+http://127.0.0.1:9876/proxy")]
        connect: Option<String>,
        /// Only write the recording.
        #[arg(long)]
        no_open: bool,
    },
    /// Render a finished run afterwards from its run folder (its frames.csv).
    Render {
        /// The run folder (`<out>/<scenario name>`).
        run: PathBuf,
        /// Write an H.264 MP4 here (default, without --png-every or --frames-dir:
        /// `<run>/video.mp4`).
        #[arg(long)]
        video: Option<PathBuf>,
        #[command(flatten)]
        frames: FrameArgs,
        /// No progress bar (it is drawn on stderr only when it is a terminal).
        #[arg(long, short)]
        quiet: bool,
    },
    /// List the scenarios (name, file, description) in a folder.
    List {
        /// Folder of scenario files (default: ./scenarios, else the shipped folder).
        dir: Option<PathBuf>,
    },
    /// Find the equilibrium bundle tension at each load and angle (bisection) and compare it
    /// with m g L / R.
    Hold,
}

/// Refuses rendering flags on a run that renders nothing (they would be ignored).
fn check_render_flags(frames: &FrameArgs, video: &Option<PathBuf>) -> Result<()> {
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
    // `println!`. The only other pipe it writes to is the Rerun recording writer's standard
    // input: the writer is checked to import first, and drains its input before it does
    // anything else (testbed/src/view/rerun_recording.rs).
    // SAFETY: first thing in main, before any thread exists; SIG_DFL is a valid handler.
    #[cfg(unix)]
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    if matches!(
        cli.command,
        Command::Run { .. } | Command::Render { .. } | Command::View { .. }
    ) && let Err(e) = interrupt::install()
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
            Some(path) => bench::print_run_loop(&path),
            None => bench::print_rig_step(&BenchArgs {
                steps,
                dt,
                fmu,
                fmi,
                yoke,
                elbow,
                sidecar,
            }),
        }
        .map(|()| Ended::Done),
        Command::Hold => commands::hold().map(|()| Ended::Done),
        Command::Run {
            scenarios,
            out,
            jobs,
            no_plots,
            video,
            frames,
            rerun,
            quiet,
        } => check_render_flags(&frames, &video)
            .and_then(|()| {
                if video.is_some() || frames.wants_frames() {
                    frames.options(video).and_then(|options| {
                        commands::run_video(&scenarios, &out, options, no_plots, quiet)
                    })
                } else {
                    commands::run_set(&scenarios, &out, jobs, no_plots, quiet)
                }
            })
            .and_then(|ended| match rerun {
                Some(file) => {
                    commands::record_runs(&scenarios, &out, file.as_deref()).map(|()| ended)
                }
                None => Ok(ended),
            }),
        Command::View {
            run,
            out,
            web,
            port,
            connect,
            no_open,
        } => commands::view(
            &run,
            &commands::ViewOptions {
                out,
                web,
                web_port: port,
                connect,
                no_open,
            },
        ),
        Command::Render {
            run,
            video,
            frames,
            quiet,
        } => frames
            .options(video)
            .and_then(|options| commands::render(&run, options, quiet)),
        Command::List { dir } => commands::list(dir).map(|()| Ended::Done),
    };
    match result {
        Ok(Ended::Done) => ExitCode::SUCCESS,
        Ok(Ended::Interrupted) => ExitCode::from(interrupt::EXIT_INTERRUPTED),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
