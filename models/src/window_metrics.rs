//! The metrics of a design study, integrated while a [`System`] runs: over a window
//! `(start, end]` of simulation time, from samples of the system taken after each step
//! (the FMU samples after every controller period, see fmu/README.md "Internal step").
//! Each is the definition a per-sample post-processing of the same samples would give
//! (docs/architecture.md, "Design studies"):
//!
//! - positive mechanical work (Eq 2.19) and fluid energy from the supply rail (Eq 2.20)
//!   over the window: the accumulators at the window's last sample minus their values
//!   at the last sample before it (the total efficiency Eq 2.16 is their ratio);
//! - the RMS tracking error `sqrt(sum e_k^2 dt_k / sum dt_k)`, `e = reference - angle`
//!   (rad), over the window's samples;
//! - the recruitment shifts (up and down) in the window;
//! - the peak gauge pressure of any motor unit at the window's samples (Pa);
//! - the upshift lag: for each upshift in the window (a level change between two of its
//!   samples), the time until every fiber of each newly recruited unit is taut (sec
//!   2.6.1: a unit "needs to fill up with oil before it begins contributing"); upshifts
//!   whose unit is derecruited first are unfinished;
//! - the settle time ([`WindowMetrics::settle_time`]), from the angle (and reference) of
//!   every sample up to the window's end.
//!
//! Layer 3, beside [`crate::system`], which it reads.

use serde::{Deserialize, Serialize};

use crate::reference::ReferenceParams;
use crate::system::System;

/// Settling band of the settle time, fraction (Table 3.2's 5 %).
pub const SETTLE_BAND: f64 = 0.05;

/// Tolerance of a sample time against the window's bounds, s (half the FMU's 1 ns
/// clock tick: a sample on a bound lies on its side of it).
const TIME_TOLERANCE: f64 = 0.5e-9;

/// Most samples the settle time keeps (the angle and the reference per sample): 1000 s
/// at the 1 ms controller period, 8 MB for the angle (and as much for a smooth step's
/// reference). Longer windows report no settle time.
pub const MAX_HISTORY: usize = 1_000_000;

/// The window the metrics integrate over, s: samples with `start < t <= end`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MetricWindow {
    /// Start (exclusive), s.
    pub start: f64,
    /// End (inclusive), s.
    pub end: f64,
}

/// An upshift whose unit is not yet taut: (time of the upshift, unit index).
type Pending = (f64, usize);

/// The integrals and extremes over the window (module docs).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct WindowMetrics {
    window: Option<MetricWindow>,
    /// Samples taken in the window.
    samples: u64,
    /// Accumulators at the last sample before the window: positive work, supply energy (J).
    work_before: f64,
    energy_before: f64,
    /// Accumulators at the window's last sample (J).
    work_last: f64,
    energy_last: f64,
    /// Shift count at the last sample before the window and at its last sample.
    shifts_before: usize,
    shifts_last: usize,
    /// `sum e_k^2 dt_k` (rad^2 s) and `sum dt_k` (s) over the window.
    squared_error: f64,
    duration: f64,
    /// Time of the previous sample (in or before the window), s.
    t_prev: f64,
    peak_pressure: f64,
    /// Level at the window's previous sample (`None` before its first).
    level_prev: Option<usize>,
    pending: Vec<Pending>,
    lag_sum: f64,
    lags: u64,
    unfinished: u64,
    /// Time of the first sample the history holds, s, and the sample interval, s.
    history_start: f64,
    history_step: f64,
    /// Arm angle at each sample up to the window's end (rad); the reference too (smooth
    /// step), empty otherwise; both emptied past [`MAX_HISTORY`].
    angle: Vec<f64>,
    reference: Vec<f64>,
    history_overflow: bool,
}

impl WindowMetrics {
    /// Metrics over `window`; `None`: no metrics (sampling costs nothing).
    pub fn new(window: Option<MetricWindow>) -> Self {
        Self {
            window,
            ..Self::default()
        }
    }

    /// Whether a window is set.
    pub fn is_on(&self) -> bool {
        self.window.is_some()
    }

    /// Takes the sample of `s` at its current time; `interval` is the step since the
    /// previous sample (s).
    pub fn sample(&mut self, s: &System, interval: f64) {
        let Some(w) = self.window else { return };
        let t = s.time();
        if t > w.end + TIME_TOLERANCE {
            return;
        }
        let (work, energy) = (s.positive_mechanical_work(), s.supply_energy());
        let shifts = s.recruitment_controller().shift_count();
        let angle = s.angle();
        let reference = s.recruitment_controller().reference().angle;
        self.record_history(s, t, interval, angle, reference);
        if t <= w.start + TIME_TOLERANCE {
            self.work_before = work;
            self.energy_before = energy;
            self.shifts_before = shifts;
            self.t_prev = t;
            return;
        }
        self.samples += 1;
        self.work_last = work;
        self.energy_last = energy;
        self.shifts_last = shifts;
        let e = reference - angle;
        let dt = t - self.t_prev;
        self.squared_error += e * e * dt;
        self.duration += dt;
        self.t_prev = t;
        let b = s.bundle();
        for u in 0..b.unit_count() {
            let p = b.unit_pressure(u);
            if (self.samples == 1 && u == 0) || p > self.peak_pressure {
                self.peak_pressure = p;
            }
        }
        self.track_upshifts(s, t);
    }

    fn record_history(&mut self, s: &System, t: f64, interval: f64, angle: f64, reference: f64) {
        if self.history_overflow {
            return;
        }
        if self.angle.len() >= MAX_HISTORY {
            self.history_overflow = true;
            self.angle = Vec::new();
            self.reference = Vec::new();
            return;
        }
        if self.angle.is_empty() {
            self.history_start = t;
            self.history_step = interval;
        }
        self.angle.push(angle);
        if matches!(
            main_reference(&s.params().reference),
            ReferenceParams::SmoothStep(_)
        ) {
            self.reference.push(reference);
        }
    }

    /// The upshift lag's bookkeeping at a window sample (module docs).
    fn track_upshifts(&mut self, s: &System, t: f64) {
        let level = s.recruitment_level();
        if let Some(before) = self.level_prev {
            if level > before {
                self.pending.extend((before..level).map(|u| (t, u)));
            } else if level < before {
                let n = self.pending.len();
                self.pending.retain(|&(_, u)| u < level);
                self.unfinished += (n - self.pending.len()) as u64;
            }
        }
        self.level_prev = Some(level);
        let b = s.bundle();
        let k = b.fiber_count() / b.unit_count().max(1);
        let (mut sum, mut done) = (0.0, 0);
        self.pending.retain(|&(t0, u)| {
            let taut = (u * k..(u + 1) * k).all(|i| !b.fiber_is_slack(i));
            if taut {
                sum += t - t0;
                done += 1;
            }
            !taut
        });
        self.lag_sum += sum;
        self.lags += done;
    }

    /// Samples taken in the window so far.
    pub fn samples(&self) -> u64 {
        self.samples
    }

    /// Positive mechanical work over the window (Eq 2.19), J.
    pub fn positive_work(&self) -> f64 {
        self.work_last - self.work_before
    }

    /// Fluid energy from the supply rail over the window (Eq 2.20), J.
    pub fn supply_energy(&self) -> f64 {
        self.energy_last - self.energy_before
    }

    /// RMS tracking error over the window, rad (0 before its first sample).
    pub fn rms_error(&self) -> f64 {
        if self.duration > 0.0 {
            (self.squared_error / self.duration).sqrt()
        } else {
            0.0
        }
    }

    /// Recruitment shifts in the window.
    pub fn shifts(&self) -> usize {
        self.shifts_last.saturating_sub(self.shifts_before)
    }

    /// Peak unit gauge pressure in the window, Pa (0 before its first sample).
    pub fn peak_pressure(&self) -> f64 {
        self.peak_pressure
    }

    /// Mean upshift lag, s (0 while none completed), and the completed and unfinished
    /// upshifts.
    pub fn upshift_lag(&self) -> (f64, u64, u64) {
        let mean = if self.lags > 0 {
            self.lag_sum / self.lags as f64
        } else {
            0.0
        };
        (mean, self.lags, self.unfinished)
    }

    /// The settle time, s, from the samples up to now (`None` where it is not defined).
    /// Sine reference: time after the start-up ramp until the angle stays within
    /// [`SETTLE_BAND`] of the sine's peak-to-peak of its last cycle's periodic path
    /// (`|theta(t) - theta(t + m T)|` with `t + m T` in the last cycle; sec 2.6.1: "usually
    /// after about one to two full cycles"); smooth step (Eq 3.9): Table 3.2's 5 %
    /// settling time from the reference's 50 % crossing. Not defined for other
    /// references, for a sine shorter than two cycles after the ramp or whose period is
    /// not a whole number of samples, for a step that never settles, and past
    /// [`MAX_HISTORY`] samples.
    pub fn settle_time(&self, reference: &ReferenceParams) -> Option<f64> {
        if self.history_overflow || self.angle.is_empty() {
            return None;
        }
        let ramp = match reference {
            ReferenceParams::Ramped { duration, .. } => *duration,
            _ => 0.0,
        };
        match main_reference(reference) {
            ReferenceParams::Sine(sine) => {
                self.sine_settle_time(sine.frequency, sine.amplitude, ramp)
            }
            ReferenceParams::SmoothStep(_) => self.step_settle_time(),
            _ => None,
        }
    }

    fn time_of(&self, k: usize) -> f64 {
        self.history_start + k as f64 * self.history_step
    }

    fn sine_settle_time(&self, frequency: f64, amplitude: f64, ramp: f64) -> Option<f64> {
        let h = self.history_step;
        if frequency <= 0.0 || h <= 0.0 {
            return None;
        }
        let period = 1.0 / frequency;
        let n_period = period / h;
        let stop = self.time_of(self.angle.len() - 1);
        if (n_period - n_period.round()).abs() > 1e-6 || stop - ramp < 2.0 * period - 1e-9 {
            return None;
        }
        let n_period = n_period.round() as usize;
        let n = self.angle.len();
        let last = n.checked_sub(n_period)?;
        let first = (0..n).find(|&k| self.time_of(k) >= ramp - 1e-12)?;
        if last < first + n_period {
            return None;
        }
        let band = SETTLE_BAND * 2.0 * amplitude.abs();
        let out = (first..last).rev().find(|&k| {
            // the sample of the last cycle at the same phase: last + ((k - last) mod n)
            let j = last + (n_period - (last - k) % n_period) % n_period;
            (self.angle[k] - self.angle[j]).abs() > band
        });
        Some(out.map_or(0.0, |k| self.time_of(k) - ramp + h))
    }

    fn step_settle_time(&self) -> Option<f64> {
        let r = &self.reference;
        let (r0, r1) = (*r.first()?, *r.last()?);
        let height = r1 - r0;
        if height.abs() < 1e-12 {
            return None;
        }
        let half = r0 + 0.5 * height;
        let event = r
            .iter()
            .position(|&x| (x - half) * height.signum() >= 0.0)?;
        let out = (event..r.len())
            .rev()
            .find(|&k| (self.angle[k] - r1).abs() > SETTLE_BAND * height.abs());
        match out {
            None => Some(0.0),
            Some(k) if k == r.len() - 1 => None,
            Some(k) => Some(self.time_of(k + 1) - self.time_of(event)),
        }
    }

    /// Checks a state that came from outside against a system of `units` motor units.
    pub fn validate(&self, units: usize) -> Result<(), String> {
        if let Some(&(_, u)) = self.pending.iter().find(|&&(_, u)| u >= units) {
            return Err(format!(
                "metrics: a pending upshift names unit {u} of {units}"
            ));
        }
        if !self.reference.is_empty() && self.reference.len() != self.angle.len() {
            return Err("metrics: the angle and reference histories differ in length".into());
        }
        if self.angle.len() > MAX_HISTORY {
            return Err(format!(
                "metrics: the history holds more than {MAX_HISTORY} samples"
            ));
        }
        Ok(())
    }
}

/// The reference after its start-up ramp.
fn main_reference(r: &ReferenceParams) -> &ReferenceParams {
    match r {
        ReferenceParams::Ramped { main, .. } => main_reference(main),
        other => other,
    }
}
