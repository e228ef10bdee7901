//! The running totals of a run, each kept once: the angle range, the tension sum, the
//! largest yoke and pivot residuals and the positive mechanical work (Eq 2.19) and fluid
//! energy (Eq 2.20) since t = 0, which every [`StepView`] shows; and, over the measured
//! window `measure_from .. duration`, the same work and energy, the tracking error, the
//! time in each recruitment level and the angle and reference for the sine and step
//! metrics ([`crate::run::measure`]). [`Measured`] is what the run's summary takes from
//! them.
//!
//! Each step's work and energy increments are computed once ([`Measurements::advance`],
//! before the step's view is made) and added to the window's sums by the observer
//! ([`RunObserver::after_step`]), so that a step that a watcher stopped is in neither
//! window sum.

use crate::driver::FiberOutput;
use crate::error::Result;
use crate::rig::Rig;
use crate::run::measure::{SineResponse, StepResponse, sine_response, step_response};
use crate::run::observer::{RunObserver, StepView};
use crate::run::timeseries::columns;

/// Where the driver's channels the measurements read are, if it reports them.
#[derive(Clone, Copy, Debug, Default)]
struct ChannelIndex {
    reference: Option<usize>,
    level: Option<usize>,
    supply_pressure: Option<usize>,
    supply_flow: Option<usize>,
}

impl ChannelIndex {
    fn find(channels: &[String]) -> Self {
        let find = |name: &str| channels.iter().position(|c| c == name);
        Self {
            reference: find(columns::REFERENCE_CHANNEL),
            level: find(columns::RECRUITMENT_LEVEL),
            supply_pressure: find(columns::SUPPLY_PRESSURE),
            supply_flow: find(columns::SUPPLY_FLOW),
        }
    }

    /// Supply power P_S Q_S of `values`, W, when the driver reports both.
    fn supply_power(&self, values: &[f64]) -> Option<f64> {
        match (self.supply_pressure, self.supply_flow) {
            (Some(p), Some(q)) => Some(values[p] * values[q]),
            _ => None,
        }
    }
}

/// The sums over the measured window.
#[derive(Clone, Debug, Default)]
struct Window {
    work: f64,
    fluid: f64,
    squared_error: f64,
    steps: usize,
    levels: Vec<usize>,
    /// Level changes in the window, and the level of its latest step.
    shifts: usize,
    last_level: Option<usize>,
    time: Vec<f64>,
    angle: Vec<f64>,
    reference: Vec<f64>,
}

/// The running totals of one run (see the module's doc).
#[derive(Clone, Debug)]
pub struct Measurements {
    index: ChannelIndex,
    lever_arm: f64,
    dt: f64,
    measure_from: f64,
    angle_range_deg: [f64; 2],
    tension_sum: f64,
    max_yoke_error: f64,
    max_pivot_error: f64,
    work: f64,
    fluid: f64,
    step_work: f64,
    step_fluid: Option<f64>,
    window: Window,
}

/// What a run measured, for its summary ([`crate::scenario::RunSummary`] says what each
/// figure means).
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    /// Smallest and largest elbow angle, deg.
    pub angle_range_deg: [f64; 2],
    /// Mean bundle tension, N.
    pub mean_tension: f64,
    /// Largest yoke residual, m.
    pub max_yoke_error: f64,
    /// Largest pivot drift, m.
    pub max_pivot_error: f64,
    /// Positive mechanical work over the window, J (`None`: no step in the window).
    pub positive_work: Option<f64>,
    /// Fluid energy over the window, J.
    pub fluid_energy: Option<f64>,
    /// Efficiency over the window.
    pub efficiency: Option<f64>,
    /// RMS tracking error over the window, deg.
    pub rms_tracking_error_deg: Option<f64>,
    /// Share of the window in each recruitment level, %.
    pub time_in_level_percent: Option<Vec<f64>>,
    /// Recruitment level changes over the window.
    pub shifts: Option<usize>,
    /// Shifts per cycle of a sine reference over the window.
    pub shifts_per_cycle: Option<f64>,
    /// Sine tracking over the window.
    pub sine_response: Option<SineResponse>,
    /// Step metrics over the window.
    pub step_response: Option<StepResponse>,
    /// Why each of the figures above that is `None` was not measured, by summary key.
    pub not_measured: std::collections::BTreeMap<String, String>,
}

impl Measurements {
    /// Totals of a run of `rig` whose driver reports `channels`, its window from
    /// `measure_from` s.
    pub fn new(rig: &Rig, channels: &[String], measure_from: f64) -> Self {
        Self {
            index: ChannelIndex::find(channels),
            lever_arm: rig.sidecar().arm.lever_arm,
            dt: rig.dt(),
            measure_from,
            angle_range_deg: [f64::MAX, f64::MIN],
            tension_sum: 0.0,
            max_yoke_error: 0.0,
            max_pivot_error: 0.0,
            work: 0.0,
            fluid: 0.0,
            step_work: 0.0,
            step_fluid: None,
            window: Window::default(),
        }
    }

    /// Adds a step of `rig` with the driver's `outputs` and channel `values` to the
    /// totals since t = 0: its positive work F R cos(theta) theta' dt where theta' > 0
    /// (Eq 2.19) and its fluid energy P_S Q_S dt (Eq 2.20).
    pub fn advance(&mut self, rig: &Rig, outputs: &[FiberOutput], values: &[f64]) {
        let (theta, rate) = (rig.arm_angle(), rig.arm_rate());
        let th = theta.to_degrees();
        let [lo, hi] = &mut self.angle_range_deg;
        *lo = lo.min(th);
        *hi = hi.max(th);
        let total: f64 = outputs.iter().map(|o| o.tension).sum();
        self.tension_sum += total;
        self.max_yoke_error = self.max_yoke_error.max(rig.yoke_error().abs());
        self.max_pivot_error = self.max_pivot_error.max(rig.pivot_error());
        self.step_work = if rate > 0.0 {
            total * self.lever_arm * theta.cos() * rate * self.dt
        } else {
            0.0
        };
        if rate > 0.0 {
            self.work += self.step_work;
        }
        self.step_fluid = self.index.supply_power(values).map(|p| p * self.dt);
        if let Some(e) = self.step_fluid {
            self.fluid += e;
        }
    }

    /// Positive mechanical work since t = 0, J.
    pub fn work_so_far(&self) -> f64 {
        self.work
    }

    /// Fluid energy since t = 0, J (0 when the driver reports no supply).
    pub fn fluid_energy_so_far(&self) -> f64 {
        self.fluid
    }

    /// The figures of a run of `steps` steps that ended at `end_time` s; the sine
    /// response at `sine_frequency` Hz when the reference is a sine. A figure the run
    /// could not measure is `None`, with its reason in [`Measured::not_measured`].
    pub fn measured(&self, steps: usize, end_time: f64, sine_frequency: Option<f64>) -> Measured {
        let w = &self.window;
        let in_window = w.steps > 0;
        let has_fluid = self.index.supply_pressure.is_some() && self.index.supply_flow.is_some();
        let per_step = |c: usize| 100.0 * c as f64 / w.steps.max(1) as f64;
        let window_s = w.steps as f64 * self.dt;
        let shifts = self.index.level.filter(|_| in_window).map(|_| w.shifts);
        let m = Measured {
            angle_range_deg: self.angle_range_deg,
            mean_tension: self.tension_sum / steps.max(1) as f64,
            max_yoke_error: self.max_yoke_error,
            max_pivot_error: self.max_pivot_error,
            positive_work: in_window.then_some(w.work),
            fluid_energy: (in_window && has_fluid).then_some(w.fluid),
            efficiency: (in_window && has_fluid && w.fluid > 0.0).then(|| w.work / w.fluid),
            rms_tracking_error_deg: self.index.reference.filter(|_| in_window).map(|_| {
                (w.squared_error / w.steps.max(1) as f64)
                    .sqrt()
                    .to_degrees()
            }),
            time_in_level_percent: self
                .index
                .level
                .filter(|_| in_window)
                .map(|_| w.levels.iter().map(|&c| per_step(c)).collect()),
            shifts,
            shifts_per_cycle: shifts
                .zip(sine_frequency)
                .filter(|(_, f)| *f > 0.0 && window_s > 0.0)
                .map(|(n, f)| n as f64 / (window_s * f)),
            sine_response: sine_frequency
                .and_then(|f| sine_response(&w.time, &w.angle, &w.reference, f)),
            step_response: step_response(&w.time, &w.angle, &w.reference),
            not_measured: Default::default(),
        };
        let reasons = self.reasons(&m, end_time, has_fluid, sine_frequency.is_some());
        Measured {
            not_measured: reasons,
            ..m
        }
    }

    /// Why each `None` figure of `m` (a run that ended at `end_time` s) is not measured.
    fn reasons(
        &self,
        m: &Measured,
        end_time: f64,
        has_fluid: bool,
        sine: bool,
    ) -> std::collections::BTreeMap<String, String> {
        let before = (self.window.steps == 0).then(|| {
            format!(
                "the run ended at t = {end_time:.3} s, before its measured window \
                 (t > measure_from = {} s)",
                self.measure_from
            )
        });
        let why = |own: &str| before.clone().unwrap_or_else(|| own.to_string());
        let mut r = std::collections::BTreeMap::new();
        let mut add = |key: &str, missing: bool, own: &str| {
            if missing {
                r.insert(key.to_string(), why(own));
            }
        };
        add("positive_work", m.positive_work.is_none(), "");
        let no_supply = "the driver reports no supply pressure and flow";
        add("fluid_energy", m.fluid_energy.is_none(), no_supply);
        let no_energy = if has_fluid {
            "no fluid energy was drawn from the supply in the window"
        } else {
            no_supply
        };
        add("efficiency", m.efficiency.is_none(), no_energy);
        let no_reference = "the driver reports no reference angle";
        add(
            "rms_tracking_error_deg",
            m.rms_tracking_error_deg.is_none(),
            no_reference,
        );
        let no_level = "the driver reports no recruitment level";
        add(
            "time_in_level_percent",
            m.time_in_level_percent.is_none(),
            no_level,
        );
        add("shifts", m.shifts.is_none(), no_level);
        let not_sine = if sine {
            "no recruitment level or an empty window"
        } else {
            "the reference is not a sine"
        };
        add("shifts_per_cycle", m.shifts_per_cycle.is_none(), not_sine);
        let no_fit = if sine {
            "the sine fit failed (too short a window, or a flat reference)"
        } else {
            "the reference is not a sine"
        };
        add("sine_response", m.sine_response.is_none(), no_fit);
        let no_step = "the reference does not step by more than 1 deg in the window";
        add("step_response", m.step_response.is_none(), no_step);
        r
    }
}

impl RunObserver for Measurements {
    /// Adds the step [`Measurements::advance`] took to the window's sums when it ends
    /// after `measure_from`.
    fn after_step(&mut self, view: &StepView<'_>) -> Result<()> {
        if view.time <= self.measure_from + 0.5 * self.dt {
            return Ok(());
        }
        let (w, theta, values) = (&mut self.window, view.rig.arm_angle(), view.values);
        w.steps += 1;
        if view.rig.arm_rate() > 0.0 {
            w.work += self.step_work;
        }
        if let Some(e) = self.step_fluid {
            w.fluid += e;
        }
        if let Some(i) = self.index.reference {
            w.squared_error += (values[i] - theta).powi(2);
            w.time.push(view.time);
            w.angle.push(theta);
            w.reference.push(values[i]);
        }
        if let Some(i) = self.index.level {
            let l = values[i].max(0.0).round() as usize;
            if w.levels.len() <= l {
                w.levels.resize(l + 1, 0);
            }
            w.levels[l] += 1;
            if w.last_level.is_some_and(|p| p != l) {
                w.shifts += 1;
            }
            w.last_level = Some(l);
        }
        Ok(())
    }
}
