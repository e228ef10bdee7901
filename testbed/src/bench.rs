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
//!   the measurements, `timeseries.csv` and `frames.csv`; no plots), per step.

use crate::buckling::{BucklingParams, BundleShaper, polyline_length};
use crate::driver::{ConstantTension, MuscleDriver};
use crate::error::{Result, TestbedError};
use crate::rig::{ElbowJoint, Rig, RigOptions, THESIS_URDF, YokeModel};
use crate::scenario::Scenario;
use crate::testbed::Testbed;
use std::path::Path;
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
) -> Result<Testbed<ConstantTension>> {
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
    let f = crate::reduced_arm::ReducedArm::from_rig(&rig).holding_tension();
    let b = &rig.sidecar().bundle;
    let driver =
        ConstantTension::recruited(f, rig.fiber_count(), b.fibers_per_unit, 1, b.active_length)?;
    Testbed::new(rig, driver)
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
