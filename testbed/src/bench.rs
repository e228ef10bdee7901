//! The testbed's benchmarks (`hydromuscle-testbed bench`, `scripts/bench.sh` prints them
//! beside MuJoCo's `mj_step`): figures, not tests. Each times a warm run on one thread and
//! reports wall time and the thread's own CPU time (`/proc/thread-self/schedstat`:
//! nanoseconds on a core, so the machine's other load inflates it far less than wall time).
//!
//! - [`rig_step`]: one 1 ms step of the rig and its driver (constant tensions, or the
//!   `HydraulicMuscleBundle` FMU through the `fmi` crate), then the buckled shapes of the
//!   slack fibers;
//! - [`held_rig`]: the constant-tension rig it times;
//! - [`run_loop`]: a whole scenario run as `hydromuscle-testbed run` does it (rig, FMU,
//!   the measurements, `timeseries.csv` and `frames.csv`; no plots), per step;
//! - [`print_rig_step`] and [`print_run_loop`]: what the command line prints of them.
//!
//! The rigs and drivers are opened as a scenario's are ([`DriverSpec::open`]), so the
//! bundle layout is the rig's sidecar's (or the FMU's plumbing of it).

use crate::driver::MuscleDriver;
use crate::error::{Result, TestbedError};
use crate::fmu::driver::ParamValue;
use crate::rig::buckling::{BucklingParams, BundleShaper, polyline_length};
use crate::rig::{ElbowJoint, Rig, RigOptions, THESIS_URDF, YokeModel};
use crate::scenario::{DriverContext, DriverSpec, RigDriver, Scenario};
use crate::testbed::Testbed;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// CPU seconds this thread has run so far: `/proc/thread-self/schedstat` (ns on a core),
/// else user + system time of the process from `/proc/self/stat` (10 ms ticks), else 0.
pub fn thread_cpu_seconds() -> f64 {
    if let Ok(s) = std::fs::read_to_string("/proc/thread-self/schedstat")
        && let Some(ns) = s
            .split_whitespace()
            .next()
            .and_then(|v| v.parse::<f64>().ok())
    {
        return ns * 1e-9;
    }
    process_cpu_seconds()
}

/// CPU seconds (user + system, all threads) this process has used so far, from
/// `/proc/self/stat` (10 ms ticks; Linux), else 0.
pub fn process_cpu_seconds() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else {
        return 0.0;
    };
    // after the ")" that ends the command name: utime and stime are fields 14 and 15
    let rest = stat.rsplit_once(')').map(|(_, r)| r).unwrap_or("");
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks: f64 = f.get(11).and_then(|s| s.parse().ok()).unwrap_or(0.0)
        + f.get(12).and_then(|s| s.parse().ok()).unwrap_or(0.0);
    ticks / 100.0
}

/// Wall and CPU time of one timed section, s.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Timing {
    /// Wall-clock seconds.
    pub wall: f64,
    /// This thread's CPU seconds.
    pub cpu: f64,
}

impl Timing {
    /// Times `f`.
    pub fn of<T>(f: impl FnOnce() -> T) -> (T, Self) {
        let (start, cpu0) = (Instant::now(), thread_cpu_seconds());
        let out = f();
        let t = Self {
            wall: start.elapsed().as_secs_f64(),
            cpu: thread_cpu_seconds() - cpu0,
        };
        (out, t)
    }

    /// Per one of `n` repetitions.
    pub fn per(self, n: usize) -> Self {
        let n = n.max(1) as f64;
        Self {
            wall: self.wall / n,
            cpu: self.cpu / n,
        }
    }
}

/// The constant-tension rig `hydromuscle-testbed bench` times: 2.27 kg held at +5 deg by
/// the first motor unit alone (the others slack and buckled), with the thesis's sidecar or
/// the one at `sidecar` (read from disk; e.g. `bench/muscles_12.toml`), step `dt` s.
pub fn held_rig(
    dt: f64,
    yoke: YokeModel,
    elbow: ElbowJoint,
    sidecar: Option<&Path>,
) -> Result<Testbed<RigDriver>> {
    let options = RigOptions {
        dt,
        load_mass: Some(2.27),
        initial_angle: Some(5f64.to_radians()),
        yoke,
        elbow,
        ..RigOptions::default()
    };
    let rig = match sidecar {
        None => Rig::thesis(options)?,
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|source| TestbedError::Io {
                path: path.to_path_buf(),
                source,
            })?;
            Rig::from_strs(
                THESIS_URDF,
                Path::new("urdf/arm.urdf"),
                &text,
                path,
                options,
            )?
        }
    };
    let context = DriverContext {
        base_dir: PathBuf::new(),
        static_tension: crate::rig::reduced_arm::ReducedArm::from_rig(&rig).holding_tension(),
        instance_name: BENCH_INSTANCE.into(),
        rig_parameters: Vec::new(),
    };
    let held = DriverSpec::Constant {
        tension_fraction: 1.0,
        active_units: 1,
    };
    held.open(rig, &context)
}

/// The FMU instance name of the benchmarks.
const BENCH_INSTANCE: &str = "hydromuscle-testbed";

/// The load the FMU benchmark lifts, kg (the chapter 2 lift's).
const FMU_BENCH_LOAD: f64 = 4.54;

/// The FMU rig `hydromuscle-testbed bench --fmu` times: `archive` (FMI `fmi`, its default
/// experiment, external plant) driving the thesis rig with 4.54 kg, step `dt` s.
pub fn fmu_rig(
    archive: &Path,
    fmi: u8,
    dt: f64,
    yoke: YokeModel,
    elbow: ElbowJoint,
) -> Result<Testbed<RigDriver>> {
    if !matches!(fmi, 2 | 3) {
        return Err(TestbedError::invalid("fmi", fmi, "must be 2 or 3"));
    }
    let rig = Rig::thesis(RigOptions {
        dt,
        load_mass: Some(FMU_BENCH_LOAD),
        yoke,
        elbow,
        ..RigOptions::default()
    })?;
    let context = DriverContext {
        base_dir: PathBuf::new(),
        static_tension: crate::rig::reduced_arm::ReducedArm::from_rig(&rig).holding_tension(),
        instance_name: BENCH_INSTANCE.into(),
        rig_parameters: vec![("arm.load_mass".into(), ParamValue::Real(FMU_BENCH_LOAD))],
    };
    let spec = DriverSpec::Fmu {
        archive: archive.to_path_buf(),
        fmi_version: fmi,
        parameters: Default::default(),
    };
    spec.open(rig, &context)
}

/// What [`rig_step`] measured.
#[derive(Clone, Debug, PartialEq)]
pub struct RigStepFigures {
    /// Physics step, s.
    pub dt: f64,
    /// One step of driver + physics (per step).
    pub step: Timing,
    /// One evaluation of every fiber's buckled shape (per evaluation).
    pub shapes: Timing,
    /// Slack fibers at the end.
    pub slack: usize,
    /// Largest relative arc-length error of a buckled shape.
    pub arc_error: f64,
    /// Simulated time at the end, s.
    pub time: f64,
    /// Elbow angle at the end, rad.
    pub angle: f64,
}

/// Times `steps` steps of `tb` after as many warm-up steps, then the buckled shapes of the
/// fibers at the final pose (`steps / 10` evaluations, at least 100).
pub fn rig_step<D: MuscleDriver>(tb: &mut Testbed<D>, steps: usize) -> Result<RigStepFigures> {
    let shaper = BundleShaper::new(tb.rig(), BucklingParams::default())?;
    tb.run(steps)?;
    let (r, step) = Timing::of(|| tb.run(steps));
    r?;
    let calls = (steps / 10).max(100);
    let mut arc_error: f64 = 0.0;
    let mut slack = 0;
    let (r, shapes) = Timing::of(|| -> Result<()> {
        for _ in 0..calls {
            let shapes = shaper.shapes(tb.rig(), tb.chords(), tb.outputs())?;
            for s in shapes.iter().filter(|s| s.slack) {
                arc_error = arc_error.max((polyline_length(&s.points) / s.own_length - 1.0).abs());
            }
            slack = shapes.iter().filter(|s| s.slack).count();
        }
        Ok(())
    });
    r?;
    Ok(RigStepFigures {
        dt: tb.rig().dt(),
        step: step.per(steps),
        shapes: shapes.per(calls),
        slack,
        arc_error,
        time: tb.time(),
        angle: tb.rig().arm_angle(),
    })
}

/// What [`run_loop`] measured.
#[derive(Clone, Debug, PartialEq)]
pub struct RunLoopFigures {
    /// Scenario name.
    pub name: String,
    /// Steps the run took.
    pub steps: usize,
    /// Physics step, s.
    pub dt: f64,
    /// The whole [`Scenario::run`] (FMU unpacked and instantiated, every step, the
    /// measurements, `timeseries.csv`, `frames.csv`, `summary.json`; no plots), per step.
    pub per_step: Timing,
    /// The step loop alone as the run's summary times it (wall), per step, s.
    pub loop_wall_per_step: f64,
}

/// Runs the scenario file `scenario` without plots into a temporary folder under `out`
/// and times it.
pub fn run_loop(scenario: &Path, out: &Path) -> Result<RunLoopFigures> {
    let mut s = Scenario::from_file(scenario)?;
    s.no_plots = true;
    std::fs::create_dir_all(out).map_err(|source| TestbedError::Io {
        path: out.to_path_buf(),
        source,
    })?;
    let dir = tempfile::Builder::new()
        .prefix("hydromuscle-bench")
        .tempdir_in(out)
        .map_err(|source| TestbedError::Io {
            path: out.to_path_buf(),
            source,
        })?;
    let (summary, t) = Timing::of(|| s.run(dir.path()));
    let summary = summary?;
    Ok(RunLoopFigures {
        name: summary.name.clone(),
        steps: summary.steps,
        dt: s.dt,
        per_step: t.per(summary.steps),
        loop_wall_per_step: summary.wall_time / summary.steps.max(1) as f64,
    })
}

/// What `hydromuscle-testbed bench` asked for.
#[derive(Clone, Debug)]
pub struct BenchArgs {
    /// Timed steps (after as many warm-up steps).
    pub steps: usize,
    /// Physics step, s.
    pub dt: f64,
    /// The FMU archive to drive the rig with, instead of constant tensions.
    pub fmu: Option<PathBuf>,
    /// Its FMI version, 2 or 3.
    pub fmi: u8,
    /// How the rig closes the Scotch yoke.
    pub yoke: YokeModel,
    /// How the rig models the elbow.
    pub elbow: ElbowJoint,
    /// With constant tensions: the rig's muscle sidecar instead of the thesis's.
    pub sidecar: Option<PathBuf>,
}

/// Times and prints a step of the rig `args` names ([`rig_step`]).
pub fn print_rig_step(args: &BenchArgs) -> Result<()> {
    let what = format!(", {} yoke, {} elbow", args.yoke, args.elbow);
    let (mut tb, what) = match (&args.fmu, &args.sidecar) {
        (Some(_), Some(s)) => {
            return Err(TestbedError::invalid(
                "--sidecar",
                s.display(),
                "times constant tensions only (the FMU drives the thesis's six fibers)",
            ));
        }
        (None, sidecar) => (
            held_rig(args.dt, args.yoke, args.elbow, sidecar.as_deref())?,
            format!("constant tensions{what}"),
        ),
        (Some(path), None) => (
            fmu_rig(path, args.fmi, args.dt, args.yoke, args.elbow)?,
            format!(
                "{} (FMI {}, its default experiment){what}",
                path.display(),
                args.fmi
            ),
        ),
    };
    let f = rig_step(&mut tb, args.steps)?;
    print_rig_step_figures(&f, tb.rig().fiber_count(), &what);
    Ok(())
}

/// Prints what [`rig_step`] measured of a rig of `n` fibers driven by `what`.
fn print_rig_step_figures(f: &RigStepFigures, n: usize, what: &str) {
    let (dt, physics, shape) = (f.dt, f.step.wall, f.shapes.wall);
    let both = physics + shape;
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
}

/// Times and prints a whole run of the scenario file `scenario` ([`run_loop`]).
pub fn print_run_loop(scenario: &Path) -> Result<()> {
    let out = std::env::temp_dir();
    let f = run_loop(scenario, &out)?;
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
