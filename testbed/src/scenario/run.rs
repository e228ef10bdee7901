//! The run of a scenario: the rig and its driver stepped for the scenario's duration, each
//! step shown to the frame log and an optional [`RunObserver`], and the run folder
//! `<out>/<name>/` written: `timeseries.csv` (every `output_every` steps), `frames.csv`
//! ([`crate::frames`]), `summary.json` ([`RunSummary`], measured over `measure_from ..
//! duration` with [`crate::measure`]) and the PNG plots ([`crate::run_plots`]).
//!
//! The folder is claimed, written in a staging folder and put in place whole
//! ([`crate::run_folder::RunFolder`]). A run stops early on SIGINT / SIGTERM
//! ([`crate::interrupt`]: `"status": "interrupted"`) or on an error after its first step
//! (`"status": "failed"`, with the error): either way the folder holds the run up to there,
//! marked. An error before the first step (a bad archive, a refused parameter) leaves no
//! folder.

use super::schema::{DriverSpec, Scenario, param_value};
use crate::driver::{ConstantTension, MuscleDriver};
use crate::error::{Result, TestbedError};
use crate::fmu_archive::FmiVersion;
use crate::fmu_driver::{FmuDriver, FmuDriverOptions, ParamValue};
use crate::measure::{SineResponse, StepResponse, sine_response, step_response};
use crate::observer::{RunObserver, StepView};
use crate::reduced_arm::ReducedArm;
use crate::rig::{Rig, RigOptions, YokeModel};
use crate::run_folder::{RunFolder, RunStatus};
use crate::testbed::Testbed;
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::Path;

/// What a run measured.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// Scenario name.
    pub name: String,
    /// How the run ended: `complete`, `interrupted` (SIGINT / SIGTERM) or `failed`.
    #[serde(default)]
    pub status: RunStatus,
    /// The error that stopped a failed run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// The scenario's duration, s (`simulated_time` is less when the run stopped early).
    #[serde(default)]
    pub duration: f64,
    /// Steps taken.
    pub steps: usize,
    /// Simulated time reached, s.
    pub simulated_time: f64,
    /// Wall-clock time, s.
    pub wall_time: f64,
    /// Steps per wall-clock second.
    pub steps_per_second: f64,
    /// Smallest and largest elbow angle, deg.
    pub angle_range_deg: [f64; 2],
    /// Mean bundle tension, N.
    pub mean_tension: f64,
    /// Static tension that holds arm and load (the load's m g L / R plus the arm's own
    /// moment over R; `ReducedArm::holding_tension`), N.
    pub static_tension: f64,
    /// How the rig closed the Scotch yoke (the scenario's `[rig] yoke`).
    #[serde(default)]
    pub yoke: YokeModel,
    /// Largest yoke residual |q - R sin theta|, m.
    pub max_yoke_error: f64,
    /// Largest pivot drift, m.
    pub max_pivot_error: f64,
    /// Start of the measured window, s.
    pub measure_from: f64,
    /// Positive mechanical work over the window, W_mech = integral of F R cos(theta)
    /// theta' dt where theta' > 0 (Eq 2.19), J.
    pub positive_work: f64,
    /// Fluid energy from the supply rail over the window, integral of P_S Q_S dt
    /// (Eq 2.20), J (when the driver reports supply pressure and flow).
    pub fluid_energy: Option<f64>,
    /// Efficiency W_mech / E_fluid (Eq 2.16).
    pub efficiency: Option<f64>,
    /// RMS of reference minus angle over the window, deg (when the driver reports it).
    pub rms_tracking_error_deg: Option<f64>,
    /// Share of the window spent in each recruitment level, % (index = level).
    pub time_in_level_percent: Option<Vec<f64>>,
    /// Sine tracking over the window (when the reference is a sine): amplitude ratio and
    /// phase lag of the angle against the reference at the reference frequency.
    pub sine_response: Option<SineResponse>,
    /// Step metrics over the window (when the reference steps by more than 1 deg).
    pub step_response: Option<StepResponse>,
    /// What the measured keys mean (rise, delay and settling time definitions, the
    /// window, the efficiency), key by key.
    #[serde(default)]
    pub definitions: std::collections::BTreeMap<String, String>,
}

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
        let mut rig = Rig::thesis(RigOptions {
            dt: self.dt,
            load_mass: Some(self.load_mass),
            initial_angle: Some(self.initial_angle_deg.to_radians()),
            yoke: self.rig.yoke,
            ..RigOptions::default()
        })
        .map_err(|e| {
            // name the scenario key that gave the rig the value it refuses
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
        })?;
        let static_tension = ReducedArm::from_rig(&rig).holding_tension();
        let dir = folder.staging();
        match &self.driver {
            DriverSpec::Constant {
                tension_fraction,
                active_units,
            } => {
                let s = rig.sidecar();
                let driver = ConstantTension::recruited(
                    tension_fraction * static_tension,
                    s.fiber_count(),
                    s.bundle.fibers_per_unit,
                    *active_units,
                    s.bundle.active_length,
                )
                .map_err(|e| self.key_error("driver", e))?;
                self.run_with(Testbed::new(rig, driver)?, dir, static_tension, observer)
            }
            DriverSpec::Fmu {
                archive,
                fmi_version,
                parameters,
            } => {
                let version = if *fmi_version == 2 {
                    FmiVersion::Fmi2
                } else {
                    FmiVersion::Fmi3
                };
                let parameters = parameters
                    .iter()
                    .filter(|(k, _)| !super::schema::RIG_PARAMETERS.contains(&k.as_str()))
                    .map(|(k, v)| param_value(k, v).map(|p| (k.clone(), p)))
                    .collect::<Result<Vec<_>>>()?;
                let options = FmuDriverOptions {
                    version,
                    parameters,
                    // one source of truth: the rig's load and pose (validate refuses a
                    // disagreeing driver.parameters entry)
                    rig_parameters: self
                        .rig_parameters()
                        .iter()
                        .map(|(k, v, _)| (k.to_string(), ParamValue::Real(*v)))
                        .collect(),
                    instance_name: self.name.clone(),
                    external_plant: true,
                };
                let mut driver =
                    FmuDriver::open(&self.base_dir.join(archive), rig.fiber_count(), &options)
                        .map_err(|e| match &e {
                            TestbedError::Fmu { message, .. } if message.starts_with("setting") => {
                                self.key_error("driver.parameters", e)
                            }
                            _ => e,
                        })?;
                // The FMU's plumbing of the fibers into motor units (the SEM is one unit
                // of six) is the rig's too: the scene colours and the plots follow it.
                let per_unit = driver.fibers_per_unit()?;
                rig.regroup_motor_units(per_unit, "the FMU's bundle layout")?;
                self.run_with(Testbed::new(rig, driver)?, dir, static_tension, observer)
            }
        }
    }

    fn run_with<D: MuscleDriver>(
        &self,
        mut tb: Testbed<D>,
        dir: &Path,
        static_tension: f64,
        mut observer: Option<&mut dyn RunObserver>,
    ) -> Result<RunOutcome> {
        let n = tb.rig().fiber_count();
        let csv_path = dir.join("timeseries.csv");
        let io = TestbedError::write(&csv_path);
        let mut csv = std::io::BufWriter::new(
            std::fs::File::create(&csv_path).map_err(TestbedError::write(&csv_path))?,
        );
        let mut header = String::from("time_s,angle_deg,rate_deg_s,bundle_tension_N");
        for k in 1..=n {
            header.push_str(&format!(
                ",fiber{k}_tension_N,fiber{k}_own_length_m,fiber{k}_chord_m,fiber{k}_slack"
            ));
        }
        let channels = tb.driver().channels();
        for c in &channels {
            header.push(',');
            header.push_str(c);
        }
        writeln!(csv, "{header}").map_err(TestbedError::write(&csv_path))?;
        let find = |name: &str| channels.iter().position(|c| c == name);
        let (i_ref, i_level, i_ps, i_qs) = (
            find("reference_rad"),
            find("recruitment_level"),
            find("supply_pressure_Pa"),
            find("supply_flow_m3_s"),
        );
        let mut values = vec![0.0; channels.len()];
        let lever = tb.rig().sidecar().arm.lever_arm;
        let dt = tb.rig().dt();
        let steps = (self.duration / dt).round() as usize;
        let (mut lo, mut hi, mut sum_f, mut yoke, mut pivot) =
            (f64::MAX, f64::MIN, 0.0, 0.0f64, 0.0f64);
        let (mut work, mut fluid, mut err2, mut measured) = (0.0, 0.0, 0.0, 0usize);
        let (mut work_all, mut fluid_all) = (0.0, 0.0);
        let mut levels: Vec<usize> = Vec::new();
        let (mut win_t, mut win_angle, mut win_ref) = (Vec::new(), Vec::new(), Vec::new());
        // frames.csv: what a render of this run afterwards needs (crate::replay)
        let mut frame_log = crate::frames::FrameLog::create(
            dir,
            crate::frames::FrameLogMeta {
                name: self.name.clone(),
                load_mass: self.load_mass,
                dt,
                initial_angle: self.initial_angle_deg.to_radians(),
                supply_pressure: self.supply_pressure(),
                fps: crate::frames::RECORD_FPS,
                fibers: n,
                fibers_per_unit: Some(tb.rig().sidecar().bundle.fibers_per_unit),
                yoke: Some(tb.rig().yoke_model()),
            },
        )?;
        let start = std::time::Instant::now();
        let (mut status, mut failure, mut done) = (RunStatus::Complete, None, 0usize);
        for k in 0..steps {
            if crate::interrupt::requested() {
                status = RunStatus::Interrupted;
                break;
            }
            if let Err(e) = tb.step() {
                if k == 0 {
                    return Err(e);
                }
                status = RunStatus::Failed;
                failure = Some(e);
                break;
            }
            done = k + 1;
            if !channels.is_empty()
                && let Err(e) = tb.driver_mut().read_channels(&mut values)
            {
                status = RunStatus::Failed;
                failure = Some(e);
                break;
            }
            let r = tb.rig();
            let (theta, rate) = (r.arm_angle(), r.arm_rate());
            let th = theta.to_degrees();
            lo = lo.min(th);
            hi = hi.max(th);
            let total: f64 = tb.outputs().iter().map(|o| o.tension).sum();
            sum_f += total;
            yoke = yoke.max(r.yoke_error().abs());
            pivot = pivot.max(r.pivot_error());
            if rate > 0.0 {
                work_all += total * lever * theta.cos() * rate * dt;
            }
            if let (Some(p), Some(q)) = (i_ps, i_qs) {
                fluid_all += values[p] * values[q] * dt;
            }
            let view = StepView {
                name: &self.name,
                time: tb.time(),
                rig: r,
                chords: tb.chords(),
                outputs: tb.outputs(),
                channels: &channels,
                values: &values,
                work_so_far: work_all,
                fluid_energy_so_far: fluid_all,
            };
            frame_log.after_step(&view)?;
            if let Some(obs) = observer.as_deref_mut()
                && let Err(e) = obs.after_step(&view)
            {
                status = RunStatus::Failed;
                failure = Some(e);
                break;
            }
            if tb.time() > self.measure_from + 0.5 * dt {
                measured += 1;
                if rate > 0.0 {
                    work += total * lever * theta.cos() * rate * dt;
                }
                if let (Some(p), Some(q)) = (i_ps, i_qs) {
                    fluid += values[p] * values[q] * dt;
                }
                if let Some(i) = i_ref {
                    err2 += (values[i] - theta).powi(2);
                    win_t.push(tb.time());
                    win_angle.push(theta);
                    win_ref.push(values[i]);
                }
                if let Some(i) = i_level {
                    let l = values[i].max(0.0).round() as usize;
                    if levels.len() <= l {
                        levels.resize(l + 1, 0);
                    }
                    levels[l] += 1;
                }
            }
            if (k + 1) % self.output_every == 0 {
                let mut row = format!(
                    "{:.6},{:.6},{:.6},{:.4}",
                    tb.time(),
                    th,
                    rate.to_degrees(),
                    total
                );
                for (o, c) in tb.outputs().iter().zip(tb.chords()) {
                    row.push_str(&format!(
                        ",{:.4},{:.7},{:.7},{}",
                        o.tension, o.own_length, c.length, o.slack as u8
                    ));
                }
                for v in &values {
                    row.push_str(&format!(",{v:.8e}"));
                }
                writeln!(csv, "{row}").map_err(TestbedError::write(&csv_path))?;
            }
        }
        csv.flush().map_err(io)?;
        let steps = done;
        frame_log.finish()?;
        let wall = start.elapsed().as_secs_f64();
        let has_fluid = i_ps.is_some() && i_qs.is_some();
        let summary = RunSummary {
            name: self.name.clone(),
            status,
            error: failure.as_ref().map(ToString::to_string),
            duration: self.duration,
            steps,
            simulated_time: tb.time(),
            wall_time: wall,
            steps_per_second: steps as f64 / wall.max(1e-12),
            angle_range_deg: [lo, hi],
            mean_tension: sum_f / steps.max(1) as f64,
            static_tension,
            yoke: self.rig.yoke,
            max_yoke_error: yoke,
            max_pivot_error: pivot,
            measure_from: self.measure_from,
            positive_work: work,
            fluid_energy: has_fluid.then_some(fluid),
            efficiency: (has_fluid && fluid > 0.0).then(|| work / fluid),
            rms_tracking_error_deg: i_ref
                .map(|_| (err2 / measured.max(1) as f64).sqrt().to_degrees()),
            time_in_level_percent: i_level.map(|_| {
                levels
                    .iter()
                    .map(|&c| 100.0 * c as f64 / measured.max(1) as f64)
                    .collect()
            }),
            sine_response: self
                .sine_frequency()
                .and_then(|f| sine_response(&win_t, &win_angle, &win_ref, f)),
            step_response: step_response(&win_t, &win_angle, &win_ref),
            definitions: crate::measure::definitions(self.measure_from),
        };
        let json_path = dir.join("summary.json");
        let json = serde_json::to_string_pretty(&summary)
            .map_err(|e| TestbedError::invalid("summary", e, "cannot serialise"))?;
        std::fs::write(&json_path, json).map_err(TestbedError::write(&json_path))?;
        if !self.no_plots {
            let per_unit = tb.rig().sidecar().bundle.fibers_per_unit;
            crate::run_plots::write_run_plots(dir, &self.name, per_unit)?;
        }
        Ok(RunOutcome {
            summary,
            error: failure,
        })
    }
}
