//! The run of a scenario: the rig and its driver stepped for the scenario's duration, each
//! step shown to the frame log and an optional [`RunObserver`], and the run folder
//! `<out>/<name>/` written: `timeseries.csv` (every `output_every` steps), `frames.csv`
//! ([`crate::run::frames`]), `summary.json` ([`RunSummary`], measured over `measure_from ..
//! duration` with [`crate::run::measure`]) and the PNG plots ([`crate::run::plots`]).
//!
//! The folder is claimed, written in a staging folder and put in place whole
//! ([`crate::run::folder::RunFolder`]). A run stops early on SIGINT / SIGTERM
//! ([`crate::run::interrupt`]: `"status": "interrupted"`) or on an error after its first step
//! (`"status": "failed"`, with the error): either way the folder holds the run up to there,
//! marked. An error before the first step (a bad archive, a refused parameter) leaves no
//! folder.

use super::driver::DriverContext;
use super::schema::{DriverSpec, Scenario};
use super::summary::RunSummary;
use super::toml_lines::at_key;
use crate::driver::MuscleDriver;
use crate::error::{Result, TestbedError};
use crate::fmu::driver::ParamValue;
use crate::rig::reduced_arm::ReducedArm;
use crate::rig::{Rig, RigOptions};
use crate::run::folder::{RunFolder, RunStatus};
use crate::run::frames::{FrameLog, FrameLogMeta, RECORD_FPS};
use crate::run::interrupt;
use crate::run::measurements::{Measured, Measurements};
use crate::run::observer::{Observers, OnError, RunObserver, StepView};
use crate::run::plots::write_run_plots;
use crate::run::timeseries::TimeseriesWriter;
use crate::suggest::did_you_mean;
use crate::testbed::Testbed;
use std::path::Path;

/// What a run gave: its summary (already in `summary.json`), and the error that stopped it
/// when it failed after its first step.
#[derive(Debug)]
pub struct RunOutcome {
    /// The summary written.
    pub summary: RunSummary,
    /// The error of a failed run (`summary.status` is then `failed`).
    pub error: Option<TestbedError>,
}

impl Scenario {
    /// Runs the scenario and writes its run folder `<out>/<name>/`: `timeseries.csv`,
    /// `frames.csv`, `summary.json` and (unless [`Scenario::no_plots`]) the PNG plots.
    pub fn run(&self, out: &Path) -> Result<RunSummary> {
        self.run_observed(out, None)
    }

    /// As [`Scenario::run`], showing every step to `observer`. An interrupted run returns
    /// its summary (`status` says so); a failed one its error, after putting the folder
    /// with the run up to the error in place.
    pub fn run_observed(
        &self,
        out: &Path,
        observer: Option<&mut dyn RunObserver>,
    ) -> Result<RunSummary> {
        let folder = RunFolder::claim(out, &self.name)?;
        let outcome = self.run_in(&folder, observer)?;
        folder.commit()?;
        match outcome.error {
            Some(e) => Err(e),
            None => Ok(outcome.summary),
        }
    }

    /// Runs the scenario into the staging folder of `folder` (the caller commits it, e.g.
    /// after finishing a video written there). `Err`: the run failed before its first step
    /// (commit nothing); `Ok` with an error: it failed later, the folder holds the run up
    /// to there.
    pub fn run_in(
        &self,
        folder: &RunFolder,
        observer: Option<&mut dyn RunObserver>,
    ) -> Result<RunOutcome> {
        let rig = self.open_rig()?;
        let static_tension = ReducedArm::from_rig(&rig).holding_tension();
        let tb = self
            .driver
            .open(rig, &self.driver_context(static_tension))
            .map_err(|e| self.driver_error(e))?;
        self.run_with(tb, folder.staging(), static_tension, observer)
    }

    /// The scenario's rig; an error names the scenario key that gave the rig the value it
    /// refuses.
    fn open_rig(&self) -> Result<Rig> {
        let options = RigOptions {
            dt: self.dt,
            load_mass: Some(self.load_mass),
            initial_angle: Some(self.initial_angle_deg.to_radians()),
            yoke: self.rig.yoke,
            ..RigOptions::default()
        };
        Rig::open(self.rig_files()?.as_ref(), options).map_err(|e| {
            let key = match &e {
                TestbedError::Invalid { name, .. } => match name.as_str() {
                    "theta" | "initial_angle" => {
                        Some(format!("initial_angle_deg = {}", self.initial_angle_deg))
                    }
                    "dt" => Some(format!("dt = {}", self.dt)),
                    "load_mass" => Some(format!("load_mass = {}", self.load_mass)),
                    _ => None,
                },
                _ => None,
            };
            match key {
                Some(k) => self.key_error(&k, e),
                None => e,
            }
        })
    }

    /// What the driver opens with: the archive's folder, the holding tension, the
    /// scenario's name and its rig's load and pose, one source of truth for the FMU's
    /// `arm.load_mass` and `arm.initial_angle` (validate refuses a disagreeing
    /// `driver.parameters` entry).
    fn driver_context(&self, static_tension: f64) -> DriverContext {
        DriverContext {
            base_dir: self.base_dir.clone(),
            static_tension,
            instance_name: self.name.clone(),
            rig_parameters: self
                .rig_parameters()
                .iter()
                .map(|(k, v, _)| (k.to_string(), ParamValue::Real(*v)))
                .collect(),
        }
    }

    /// A driver's refusal named by the scenario key behind it: the constant driver's
    /// layout (`driver`), a start value the FMU refused (`driver.parameters`); an archive
    /// not found or a variable it lacks at the key's line, with a caret under it.
    fn driver_error(&self, e: TestbedError) -> TestbedError {
        let text = std::fs::read_to_string(&self.file).unwrap_or_default();
        match (&self.driver, &e) {
            (DriverSpec::Constant { .. }, _) => self.key_error("driver", e),
            (DriverSpec::Fmu { .. }, TestbedError::NotFound { .. }) if !text.is_empty() => {
                at_key(&self.file, &text, "driver", "archive", &e.to_string())
            }
            (
                DriverSpec::Fmu { parameters, .. },
                TestbedError::UnknownVariable {
                    archive,
                    name,
                    close,
                },
            ) if !text.is_empty() && parameters.contains_key(name) => {
                let file = archive.file_name().unwrap_or_default().to_string_lossy();
                let message = format!(
                    "driver.parameters.\"{name}\": {file} has no variable `{name}`{}",
                    did_you_mean(close)
                );
                at_key(&self.file, &text, "driver.parameters", name, &message)
            }
            (DriverSpec::Fmu { .. }, TestbedError::Fmu { message, .. })
                if message.starts_with("setting") =>
            {
                self.key_error("driver.parameters", e)
            }
            _ => e,
        }
    }

    /// Build, tee the observers, step, view, after-step, finish. The measurements take
    /// each step before its view (which shows their totals since t = 0) and their window
    /// after the observers (a step a watcher stopped is not measured).
    fn run_with<D: MuscleDriver>(
        &self,
        mut tb: Testbed<D>,
        dir: &Path,
        static_tension: f64,
        observer: Option<&mut dyn RunObserver>,
    ) -> Result<RunOutcome> {
        let channels = tb.driver().channels();
        let mut values = vec![0.0; channels.len()];
        let mut measurements = Measurements::new(tb.rig(), &channels, self.measure_from);
        let fibers = tb.rig().fiber_count();
        let mut timeseries = TimeseriesWriter::create(dir, fibers, &channels, self.output_every)?;
        let mut frames = FrameLog::create(dir, self.frame_log_meta(tb.rig())?)?;
        let mut observers = Observers::new()
            .with(&mut frames, OnError::Abort)
            .with_some(observer, OnError::MarkFailed)
            .with(&mut timeseries, OnError::Abort);
        let start = std::time::Instant::now();
        let mut end = RunEnd::default();
        for k in 0..(self.duration / tb.rig().dt()).round() as usize {
            if !step(&mut tb, k, &mut values, &mut end)? {
                break;
            }
            measurements.advance(tb.rig(), tb.outputs(), &values);
            let view = self.view(&tb, &channels, &values, &measurements);
            if let Some(e) = observers.after_step(&view)? {
                end.stop(Stop::Failed(e));
                break;
            }
            measurements.after_step(&view)?;
        }
        observers.end()?;
        let wall = start.elapsed().as_secs_f64();
        let measured = measurements.measured(end.steps, tb.time(), self.sine_frequency());
        let summary = self.summary(&tb, &end, measured, static_tension, wall);
        self.write_outputs(dir, &summary, tb.rig())?;
        Ok(RunOutcome {
            summary,
            error: end.failure,
        })
    }

    /// What `frames.csv` says about this run of `rig`.
    fn frame_log_meta(&self, rig: &Rig) -> Result<FrameLogMeta> {
        Ok(FrameLogMeta {
            name: self.name.clone(),
            load_mass: self.load_mass,
            dt: rig.dt(),
            initial_angle: self.initial_angle_deg.to_radians(),
            supply_pressure: self.supply_pressure(),
            fps: RECORD_FPS,
            fibers: rig.fiber_count(),
            fibers_per_unit: Some(rig.sidecar().bundle.fibers_per_unit),
            yoke: Some(rig.yoke_model()),
            rig_files: self.rig_files()?,
        })
    }

    /// The view of the step `tb` just took.
    fn view<'a, D: MuscleDriver>(
        &'a self,
        tb: &'a Testbed<D>,
        channels: &'a [String],
        values: &'a [f64],
        measurements: &Measurements,
    ) -> StepView<'a> {
        StepView {
            name: &self.name,
            time: tb.time(),
            rig: tb.rig(),
            chords: tb.chords(),
            outputs: tb.outputs(),
            channels,
            values,
            work_so_far: measurements.work_so_far(),
            fluid_energy_so_far: measurements.fluid_energy_so_far(),
        }
    }

    /// The summary of a run that ended as `end` after `wall` s.
    fn summary<D: MuscleDriver>(
        &self,
        tb: &Testbed<D>,
        end: &RunEnd,
        m: Measured,
        static_tension: f64,
        wall: f64,
    ) -> RunSummary {
        RunSummary {
            name: self.name.clone(),
            status: end.status,
            error: end.failure.as_ref().map(ToString::to_string),
            duration: self.duration,
            steps: end.steps,
            simulated_time: tb.time(),
            wall_time: wall,
            steps_per_second: end.steps as f64 / wall.max(1e-12),
            angle_range_deg: m.angle_range_deg,
            mean_tension: m.mean_tension,
            static_tension,
            yoke: self.rig.yoke,
            max_yoke_error: m.max_yoke_error,
            max_pivot_error: m.max_pivot_error,
            measure_from: self.measure_from,
            positive_work: m.positive_work,
            fluid_energy: m.fluid_energy,
            efficiency: m.efficiency,
            rms_tracking_error_deg: m.rms_tracking_error_deg,
            time_in_level_percent: m.time_in_level_percent,
            shifts: m.shifts,
            shifts_per_cycle: m.shifts_per_cycle,
            sine_response: m.sine_response,
            step_response: m.step_response,
            not_measured: m.not_measured,
            definitions: crate::run::measure::definitions(self.measure_from),
        }
    }

    /// `summary.json` (each figure rounded to its meaning: [`RunSummary::rounded`]) and
    /// (unless [`Scenario::no_plots`]) the plots of the run of `rig`.
    fn write_outputs(&self, dir: &Path, summary: &RunSummary, rig: &Rig) -> Result<()> {
        let json_path = dir.join("summary.json");
        let json = serde_json::to_string_pretty(&summary.rounded())
            .map_err(|e| TestbedError::invalid("summary", e, "cannot serialise"))?;
        std::fs::write(&json_path, json).map_err(TestbedError::write(&json_path))?;
        if !self.no_plots {
            write_run_plots(dir, &self.name, rig.sidecar().bundle.fibers_per_unit)?;
        }
        Ok(())
    }
}

/// Why a run stopped before its duration.
enum Stop {
    /// SIGINT / SIGTERM.
    Interrupted,
    /// An error after the first step.
    Failed(TestbedError),
}

/// How a run ended: its status, the error of a failed one and the steps it took.
#[derive(Default)]
struct RunEnd {
    status: RunStatus,
    failure: Option<TestbedError>,
    steps: usize,
}

impl RunEnd {
    fn stop(&mut self, stop: Stop) {
        (self.status, self.failure) = match stop {
            Stop::Interrupted => (RunStatus::Interrupted, None),
            Stop::Failed(e) => (RunStatus::Failed, Some(e)),
        };
    }
}

/// Step `k` of `tb`, then the driver's channels into `values`, counted in `end`. `Err`:
/// the first step failed (the run leaves no folder); `false`: the run stops here (a
/// signal came, or a later step or the channels failed; `end` says which).
fn step<D: MuscleDriver>(
    tb: &mut Testbed<D>,
    k: usize,
    values: &mut [f64],
    end: &mut RunEnd,
) -> Result<bool> {
    if interrupt::requested() {
        end.stop(Stop::Interrupted);
        return Ok(false);
    }
    match tb.step() {
        Err(e) if k == 0 => return Err(e),
        Err(e) => {
            end.stop(Stop::Failed(e));
            return Ok(false);
        }
        Ok(()) => end.steps = k + 1,
    }
    if !values.is_empty()
        && let Err(e) = tb.driver_mut().read_channels(values)
    {
        end.stop(Stop::Failed(e));
        return Ok(false);
    }
    Ok(true)
}
