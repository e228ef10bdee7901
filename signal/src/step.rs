//! Step-response metrics of Table 3.2 (sec 3.5.3) and the classical ones by name.
//!
//! **The step.** A [`Step`] goes from `initial` to `target` (height
//! `h = target - initial`, either sign); the response `y` is measured by its fraction
//! of the step, `(y - initial) / h`, so that every metric below reads the same for a
//! step up and a step down. Two instants place the step in time:
//! - the **start** `t_s`: when the reference leaves `initial`, i.e. first reaches 1 %
//!   of the step ([`START_FRACTION`]): the 0 % instant of the rise time;
//! - the **step event** `t_e`: when the reference first reaches 50 % of the step, the
//!   midpoint of a smooth step (Eq 3.9: 5.4 s) and the instant of the ideal step it
//!   approximates.
//!
//! A smooth step has no single instant: the textbook's times (Ogata: delay time "to
//! reach half the final value the very first time", rise time 0 -> 100 %, settling
//! time), which the thesis's Table 3.2 names, all count from the instant the step is
//! applied, here its start `t_s` ([`StepClock::Start`], the default). Eq 3.9's own
//! 1 % -> 50 % time is 0.092 s, inside the thesis's delay times (0.13-0.26 s). The
//! alternative [`StepClock::Event`] counts the delay and settling times from the 50 %
//! crossing `t_e` (this crate's earlier choice). For an ideal step ([`Step::ideal`])
//! `t_s = t_e` and both are the textbook's.
//!
//! **Table 3.2's metrics** ([`StepMetrics::table_3_2`], [`StepMetrics::table_3_2_with`]
//! for the clock). Crossings are searched from the start `t_s` on (what the response
//! does before the command moves belongs to the previous state); `t_0` is the clock's
//! origin (`t_s` or `t_e`):
//! - **rise time (0 -> 100 %)**: first time the response reaches the target (fraction
//!   >= 1) minus `t_s`; `None` when it never does (an overdamped response);
//! - **delay time**: first time the response reaches 50 % of the step minus `t_0`;
//! - **settling time (5 %)**: last time at or after `t_e` that the response is outside
//!   `target +- 5 % |h|` (|fraction - 1| > 0.05), minus `t_0`; `t_e - t_0` when it
//!   is inside from `t_e` on; `None` when it is still outside at the last sample (not
//!   settled);
//! - **maximum overshoot**: `100 (max fraction - 1)` over the samples at or after
//!   `t_e`, %, and 0 when the response stays below the target.
//!
//! **Classical metrics, by name** (the testbed's `summary.json` used them):
//! [`rise_time_10_90`] (first 90 % crossing minus first 10 % crossing) and
//! [`settling_time`] with the 2 % band ([`CLASSICAL_SETTLING_BAND`]). The rest
//! ([`delay_time`], [`overshoot_percent`]) are the same as Table 3.2's:
//!
//! ```
//! use hydromuscle_signal::step::{self, CLASSICAL_SETTLING_BAND, Step};
//! use hydromuscle_signal::Trace;
//!
//! // A first-order response (tau = 0.1 s) to a unit step at t = 1 s.
//! let t: Vec<f64> = (0..5000).map(|k| k as f64 * 1e-3).collect();
//! let r: Vec<f64> = t.iter().map(|&t| if t >= 1.0 { 1.0 } else { 0.0 }).collect();
//! let y: Vec<f64> = t.iter().map(|&t| if t >= 1.0 { 1.0 - (-(t - 1.0) / 0.1).exp() } else { 0.0 }).collect();
//! let step = Step::from_reference(Trace::new("reference", &t, &r)?, 1e-9).unwrap();
//! let y = Trace::new("response", &t, &y)?;
//! let rise = step::rise_time_10_90(&step, y).unwrap();
//! let settle = step::settling_time(&step, y, CLASSICAL_SETTLING_BAND).unwrap();
//! assert!((rise - 0.1 * 9f64.ln()).abs() < 2e-3); // tau ln 9
//! assert!((settle - 0.1 * 50f64.ln()).abs() < 2e-3); // tau ln 50
//! # Ok::<(), hydromuscle_signal::SignalError>(())
//! ```

use crate::trace::Trace;

/// Fraction of the step at which the reference has left its initial value: the start
/// of the step (the 0 % instant of the rise time).
pub const START_FRACTION: f64 = 0.01;

/// Fraction of the step whose first crossing by the reference is the step event, and
/// by the response the end of the delay time.
pub const EVENT_FRACTION: f64 = 0.5;

/// Table 3.2's settling band: within 5 % of the step of the target.
pub const THESIS_SETTLING_BAND: f64 = 0.05;

/// The classical 2 % settling band (kept by name; not the thesis's).
pub const CLASSICAL_SETTLING_BAND: f64 = 0.02;

/// A step of a reference from `initial` to `target`, placed in time by its start and
/// its event (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    /// Value before the step.
    pub initial: f64,
    /// Value after the step.
    pub target: f64,
    /// Start `t_s`: the reference has left `initial` (1 % of the step), s.
    pub start: f64,
    /// Step event `t_e`: the reference's 50 % crossing, s.
    pub event: f64,
}

impl Step {
    /// The ideal step from `initial` to `target` at `time` s: start and event coincide.
    /// The models' studies measure a smooth step against the ideal step at its
    /// midpoint, so that their rise time also counts from the step event.
    pub fn ideal(time: f64, initial: f64, target: f64) -> Self {
        Self {
            initial,
            target,
            start: time,
            event: time,
        }
    }

    /// The step a sampled reference makes: from its first value to its last, starting
    /// at its first sample at or past 1 % of the step, its event at the first sample at
    /// or past 50 %. `None` when it moves by less than `min_height` (in its own unit)
    /// or its height is not finite.
    pub fn from_reference(reference: Trace<'_>, min_height: f64) -> Option<Self> {
        let ((_, initial), (_, target)) = (reference.first(), reference.last());
        let h = target - initial;
        if !h.is_finite() || h.abs() < min_height {
            return None;
        }
        let probe = Self {
            initial,
            target,
            start: f64::NAN,
            event: f64::NAN,
        };
        let first = |level: f64| {
            reference
                .samples()
                .find(|&(_, r)| probe.fraction(r) >= level)
                .map(|(t, _)| t)
        };
        Some(Self {
            start: first(START_FRACTION)?,
            event: first(EVENT_FRACTION)?,
            ..probe
        })
    }

    /// Height `target - initial`.
    pub fn height(&self) -> f64 {
        self.target - self.initial
    }

    /// Fraction of the step a value `y` has made: `(y - initial) / height`.
    pub fn fraction(&self, y: f64) -> f64 {
        (y - self.initial) / self.height()
    }

    /// First time at or after the start that `response` reaches `level` (a fraction of
    /// the step), s; `None` if it never does.
    pub fn first_crossing(&self, response: Trace<'_>, level: f64) -> Option<f64> {
        response
            .samples()
            .find(|&(t, y)| t >= self.start && self.fraction(y) >= level)
            .map(|(t, _)| t)
    }
}

/// Which instant Table 3.2's delay and settling times count from (module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum StepClock {
    /// The step's start `t_s` (the reference's 1 % point), like the rise time: the
    /// textbook's `t = 0` (the default).
    #[default]
    Start,
    /// The step event `t_e` (the reference's 50 % crossing).
    Event,
}

impl StepClock {
    /// The clock's origin for `step`, s.
    pub fn origin(self, step: &Step) -> f64 {
        match self {
            Self::Start => step.start,
            Self::Event => step.event,
        }
    }
}

/// Table 3.2's step metrics (module docs for each definition).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepMetrics {
    /// Rise time 0 -> 100 %: from the start to the response's first arrival at the
    /// target, s (`None`: never arrives).
    pub rise_time: Option<f64>,
    /// Delay time: from the step event to the response's first 50 % crossing, s
    /// (`None`: never crosses).
    pub delay_time: Option<f64>,
    /// Settling time (5 %): from the step event until the response stays within 5 % of
    /// the step of the target, s (`None`: not settled by the last sample).
    pub settling_time: Option<f64>,
    /// Maximum overshoot past the target after the step event, % of the step.
    pub overshoot_percent: f64,
}

impl StepMetrics {
    /// Table 3.2's metrics of `response` to `step`, the times on the textbook's clock
    /// ([`StepClock::Start`]).
    pub fn table_3_2(step: &Step, response: Trace<'_>) -> Self {
        Self::table_3_2_with(step, response, StepClock::Start)
    }

    /// Table 3.2's metrics with the delay and settling times on `clock`.
    pub fn table_3_2_with(step: &Step, response: Trace<'_>, clock: StepClock) -> Self {
        let t0 = clock.origin(step);
        let shift = step.event - t0;
        Self {
            rise_time: rise_time_0_100(step, response),
            delay_time: delay_time(step, response).map(|d| d + shift),
            settling_time: settling_time(step, response, THESIS_SETTLING_BAND).map(|s| s + shift),
            overshoot_percent: overshoot_percent(step, response),
        }
    }
}

/// Rise time 0 -> 100 % (Table 3.2): first arrival at the target minus the start, s.
pub fn rise_time_0_100(step: &Step, response: Trace<'_>) -> Option<f64> {
    step.first_crossing(response, 1.0).map(|t| t - step.start)
}

/// Classical 10-90 % rise time (kept by name, not the thesis's): first 90 % crossing
/// minus first 10 % crossing, s.
pub fn rise_time_10_90(step: &Step, response: Trace<'_>) -> Option<f64> {
    let t10 = step.first_crossing(response, 0.1);
    let t90 = step.first_crossing(response, 0.9);
    t10.zip(t90).map(|(a, b)| b - a)
}

/// Delay time (Table 3.2): first 50 % crossing of the response minus the step event, s.
pub fn delay_time(step: &Step, response: Trace<'_>) -> Option<f64> {
    step.first_crossing(response, EVENT_FRACTION)
        .map(|t| t - step.event)
}

/// Settling time for the band `band` (a fraction of the step: 0.05 in Table 3.2):
/// the last time at or after the step event the response is outside
/// `target +- band |h|`, minus the event, s; 0 when it never leaves the band, `None`
/// when it is outside at the last sample.
pub fn settling_time(step: &Step, response: Trace<'_>, band: f64) -> Option<f64> {
    let last = response.len() - 1;
    let last_out = response
        .samples()
        .enumerate()
        .filter(|&(_, (t, y))| t >= step.event && (step.fraction(y) - 1.0).abs() > band)
        .map(|(k, (t, _))| (k, t))
        .next_back();
    match last_out {
        None => Some(0.0),
        Some((k, _)) if k == last => None,
        Some((_, t)) => Some(t - step.event),
    }
}

/// Maximum overshoot (Table 3.2): `100 (max fraction - 1)` over the samples at or after
/// the step event, %, at least 0.
pub fn overshoot_percent(step: &Step, response: Trace<'_>) -> f64 {
    let peak = response
        .samples()
        .filter(|&(t, _)| t >= step.event)
        .map(|(_, y)| step.fraction(y))
        .fold(f64::MIN, f64::max);
    100.0 * (peak - 1.0).max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn times(n: usize, dt: f64) -> Vec<f64> {
        (0..n).map(|k| k as f64 * dt).collect()
    }

    fn trace<'a>(t: &'a [f64], y: &'a [f64]) -> Trace<'a> {
        Trace::new("test", t, y).unwrap()
    }

    /// y = 1 - e^(-z w tau) (cos(wd tau) + z w / wd sin(wd tau)), tau = t - 1 s,
    /// z = 0.5, w = 10 rad/s: overshoot e^(-pi z / sqrt(1 - z^2)) = 16.3 %, first
    /// arrival at 1 where wd tau = pi - atan(wd / (z w)).
    #[test]
    fn metrics_of_an_underdamped_second_order_step() {
        let (z, w) = (0.5f64, 10.0f64);
        let wd = w * (1.0 - z * z).sqrt();
        let t = times(5000, 1e-3);
        let y: Vec<f64> = t
            .iter()
            .map(|&t| {
                let tau = (t - 1.0).max(0.0);
                1.0 - (-z * w * tau).exp() * ((wd * tau).cos() + z * w / wd * (wd * tau).sin())
            })
            .collect();
        let m = StepMetrics::table_3_2(&Step::ideal(1.0, 0.0, 1.0), trace(&t, &y));
        let os = 100.0 * (-std::f64::consts::PI * z / (1.0 - z * z).sqrt()).exp();
        assert!((m.overshoot_percent - os).abs() < 0.01, "{m:?} {os}");
        let tr = (std::f64::consts::PI - (wd / (z * w)).atan()) / wd;
        assert!((m.rise_time.unwrap() - tr).abs() < 2e-3, "{m:?} {tr}");
        let d = m.delay_time.unwrap();
        assert!(d > 0.0 && d < tr, "{m:?}");
        // the 5 % envelope e^(-z w t) / sqrt(1 - z^2) < 0.05 by 0.63 s bounds it
        let s = m.settling_time.unwrap();
        assert!(s > 0.4 && s < 0.65, "{m:?}");
    }

    /// y = 1 - e^(-t / tau): never reaches the target (no 0 -> 100 % rise), delay
    /// tau ln 2, 5 % settling tau ln 20, classical 10-90 % rise tau ln 9 and 2 %
    /// settling tau ln 50, no overshoot.
    #[test]
    fn metrics_of_a_first_order_step() {
        let tau = 0.1;
        // 1 s after the step: over ~37 tau, 1 - e^(-t/tau) rounds to exactly 1
        let t = times(2000, 1e-3);
        let r: Vec<f64> = t
            .iter()
            .map(|&t| if t >= 1.0 { 1.0 } else { 0.0 })
            .collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&t| {
                if t >= 1.0 {
                    1.0 - (-(t - 1.0) / tau).exp()
                } else {
                    0.0
                }
            })
            .collect();
        let step = Step::from_reference(trace(&t, &r), 1e-9).unwrap();
        assert_eq!((step.start, step.event), (1.0, 1.0));
        let y = trace(&t, &y);
        let m = StepMetrics::table_3_2(&step, y);
        assert_eq!(m.rise_time, None);
        assert!(
            (m.delay_time.unwrap() - tau * 2f64.ln()).abs() < 2e-3,
            "{m:?}"
        );
        assert!(
            (m.settling_time.unwrap() - tau * 20f64.ln()).abs() < 2e-3,
            "{m:?}"
        );
        assert_eq!(m.overshoot_percent, 0.0);
        let rise = rise_time_10_90(&step, y).unwrap();
        assert!((rise - tau * 9f64.ln()).abs() < 2e-3, "{rise}");
        let settle = settling_time(&step, y, CLASSICAL_SETTLING_BAND).unwrap();
        assert!((settle - tau * 50f64.ln()).abs() < 2e-3, "{settle}");
    }

    /// A smooth tanh step `h/2 (1 + tanh((t - t_e) / tau))` starts where
    /// `tanh = 2 * 0.01 - 1` and has its event at `t_e`; a step down measures like a
    /// step up.
    #[test]
    fn a_smooth_steps_start_and_event_and_a_step_down() {
        let (te, tau) = (5.4, 0.04);
        let t = times(10000, 1e-3);
        let up: Vec<f64> = t
            .iter()
            .map(|&t| -5.0 + 5.0 * (1.0 + ((t - te) / tau).tanh()))
            .collect();
        let s = Step::from_reference(trace(&t, &up), 1e-9).unwrap();
        let ts = te + tau * (2.0 * START_FRACTION - 1.0f64).atanh();
        assert!((s.start - ts).abs() <= 1e-3 && s.start >= ts, "{s:?} {ts}");
        assert!(
            (s.event - te).abs() <= 1e-3 && s.event >= te - 1e-12,
            "{s:?}"
        );
        assert!((s.height() - 10.0).abs() < 1e-9);
        let down: Vec<f64> = up.iter().map(|v| -v).collect();
        let d = Step::from_reference(trace(&t, &down), 1e-9).unwrap();
        assert_eq!((d.start, d.event), (s.start, s.event));
        // the response lags the reference by 0.1 s
        let lagged =
            |r: &[f64]| -> Vec<f64> { (0..r.len()).map(|k| r[k.saturating_sub(100)]).collect() };
        let (yu, yd) = (lagged(&up), lagged(&down));
        let mu = StepMetrics::table_3_2_with(&s, trace(&t, &yu), StepClock::Event);
        let md = StepMetrics::table_3_2_with(&d, trace(&t, &yd), StepClock::Event);
        assert_eq!(mu, md);
        assert!((mu.delay_time.unwrap() - 0.1).abs() < 1e-9, "{mu:?}");
        // on the textbook's clock (the default) the delay counts from the start
        let m0 = StepMetrics::table_3_2(&s, trace(&t, &yu));
        let lead = s.event - s.start;
        assert!((m0.delay_time.unwrap() - 0.1 - lead).abs() < 1e-9, "{m0:?}");
        assert_eq!(m0.rise_time, mu.rise_time);
    }

    /// Reference 0 -> 10 at t = 1 s; the response ramps to 12 by t = 2 s, back to 10
    /// by 3 s: rise 10/12 s, delay 5/12 s, 20 % overshoot; it leaves the 5 % band
    /// (10.5) on the way up and re-enters it at 2.75 s.
    #[test]
    fn metrics_of_a_ramp_with_overshoot() {
        let t = times(5000, 1e-3);
        let r: Vec<f64> = t
            .iter()
            .map(|&t| if t >= 1.0 { 10.0 } else { 0.0 })
            .collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&t| {
                if t < 1.0 {
                    0.0
                } else if t < 2.0 {
                    12.0 * (t - 1.0)
                } else if t < 3.0 {
                    12.0 - 2.0 * (t - 2.0)
                } else {
                    10.0
                }
            })
            .collect();
        let step = Step::from_reference(trace(&t, &r), 1e-9).unwrap();
        let m = StepMetrics::table_3_2(&step, trace(&t, &y));
        assert!((m.rise_time.unwrap() - 10.0 / 12.0).abs() < 2e-3, "{m:?}");
        assert!((m.delay_time.unwrap() - 5.0 / 12.0).abs() < 2e-3, "{m:?}");
        assert!((m.settling_time.unwrap() - 1.75).abs() < 2e-3, "{m:?}");
        assert!((m.overshoot_percent - 20.0).abs() < 0.1, "{m:?}");
    }

    #[test]
    fn an_unsettled_response_has_no_settling_time_and_a_flat_reference_no_step() {
        let t = times(100, 1.0);
        let r: Vec<f64> = t
            .iter()
            .map(|&t| if t >= 10.0 { 1.0 } else { 0.0 })
            .collect();
        let y = vec![0.0; 100];
        let step = Step::from_reference(trace(&t, &r), 1e-9).unwrap();
        let m = StepMetrics::table_3_2(&step, trace(&t, &y));
        assert_eq!((m.rise_time, m.settling_time), (None, None));
        assert!(Step::from_reference(trace(&t, &y), 1e-9).is_none());
        // a step below `min_height` is no step
        assert!(Step::from_reference(trace(&t, &r), 2.0).is_none());
        // a response inside the band throughout settles at once
        let m = StepMetrics::table_3_2(&step, trace(&t, &r));
        assert_eq!(m.settling_time, Some(0.0));
    }

    /// Crossings count from the start: a response that is already past 50 % before
    /// the command moves (the previous state) does not end the delay there.
    #[test]
    fn crossings_before_the_start_do_not_count() {
        let t = times(300, 1e-2);
        let y: Vec<f64> = t
            .iter()
            .map(|&t| {
                if t < 0.5 {
                    0.8
                } else if t < 1.5 {
                    0.0
                } else {
                    1.0
                }
            })
            .collect();
        let step = Step::ideal(1.0, 0.0, 1.0);
        let m = StepMetrics::table_3_2(&step, trace(&t, &y));
        assert!((m.delay_time.unwrap() - 0.5).abs() < 1e-9, "{m:?}");
        assert!((m.rise_time.unwrap() - 0.5).abs() < 1e-9, "{m:?}");
    }
}
