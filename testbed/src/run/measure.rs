//! Measurements of a run's measured window, written into its `summary.json`
//! ([`crate::scenario::RunSummary`]): sine tracking (amplitude ratio and phase lag from
//! least-squares sine fits, [`hydromuscle_signal::BodePoint::from_sine_fits`]) and step
//! metrics in Table 3.2's definitions ([`hydromuscle_signal::StepMetrics::table_3_2`]:
//! 0 -> 100 % rise from the reference's start, delay to the 50 % crossing from the
//! reference's, 5 % settling, overshoot), both against the reference the driver reports.
//!
//! The definitions live in the `hydromuscle-signal` crate, shared with the models and
//! the report; this file only names the summary's keys after them.

use hydromuscle_signal::step::{Step, StepMetrics};
use hydromuscle_signal::{BodePoint, Trace};
use serde::{Deserialize, Serialize};

/// Amplitude ratio and phase lag from least-squares fits of `a sin wt + b cos wt + c`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SineResponse {
    /// Reference frequency, Hz.
    pub frequency: f64,
    /// Angle amplitude over reference amplitude.
    pub amplitude_ratio: f64,
    /// The same in dB.
    pub magnitude_db: f64,
    /// Phase lag of the angle behind the reference, deg (positive: lagging).
    pub phase_lag_deg: f64,
}

/// Step response metrics in Table 3.2's definitions (sec 3.5.3), keys named after them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepResponse {
    /// Step height of the reference, deg.
    pub height_deg: f64,
    /// Rise time 0 -> 100 %: from the reference leaving its start (1 % of the step) to the
    /// angle's first arrival at the final reference, s (`None`: never arrives).
    pub rise_time_0_100: Option<f64>,
    /// Delay time: from the reference's 50 % crossing to the angle's, s.
    pub delay_time_50: Option<f64>,
    /// Settling time (5 %): from the reference's 50 % crossing until the angle stays
    /// within 5 % of the step of the final reference, s (`None`: not settled).
    pub settling_time_5pct: Option<f64>,
    /// Largest excursion beyond the final reference after the reference's 50 % crossing,
    /// % of the step height.
    pub overshoot_percent: f64,
}

/// Amplitude ratio, gain in dB and phase lag of `angle` behind `reference` at `frequency`
/// (Hz), from least-squares sine fits of both over the samples at times `t` (s); `None`
/// when a fit is singular, the samples are not a valid trace, or the reference has no
/// amplitude there.
pub fn sine_response(
    t: &[f64],
    angle: &[f64],
    reference: &[f64],
    frequency: f64,
) -> Option<SineResponse> {
    let y = Trace::new("angle", t, angle).ok()?;
    let r = Trace::new("reference", t, reference).ok()?;
    let p = BodePoint::from_sine_fits(y, r, frequency)?;
    Some(SineResponse {
        frequency,
        amplitude_ratio: p.amplitude_ratio,
        magnitude_db: p.magnitude_db(),
        phase_lag_deg: p.phase_lag_deg,
    })
}

/// Table 3.2's step metrics of `angle` against a `reference` that steps from its first to
/// its last sample (rad, at times `t` in s); `None` when the reference steps by less than
/// 1 deg or never crosses 50 %.
pub fn step_response(t: &[f64], angle: &[f64], reference: &[f64]) -> Option<StepResponse> {
    let r = Trace::new("reference", t, reference).ok()?;
    let y = Trace::new("angle", t, angle).ok()?;
    let step = Step::from_reference(r, 1f64.to_radians())?;
    let m = StepMetrics::table_3_2(&step, y);
    Some(StepResponse {
        height_deg: step.height().to_degrees(),
        rise_time_0_100: m.rise_time,
        delay_time_50: m.delay_time,
        settling_time_5pct: m.settling_time,
        overshoot_percent: m.overshoot_percent,
    })
}

/// What each measured key of `summary.json` means, key by key (written into its
/// `definitions`): the window, the energy figures and the step metrics' definitions, so
/// that a reader of the file needs no source code.
pub fn definitions(measure_from: f64) -> std::collections::BTreeMap<String, String> {
    [
        (
            "window",
            format!(
                "work, energy, efficiency, tracking error, level times, sine and step \
                 responses cover t > measure_from = {measure_from} s up to simulated_time"
            ),
        ),
        (
            "positive_work",
            "Eq 2.19: integral of F R cos(theta) theta' dt over the window where theta' > 0, J"
                .into(),
        ),
        (
            "fluid_energy",
            "Eq 2.20: integral of P_S Q_S dt over the window (oil taken from the rail), J".into(),
        ),
        (
            "efficiency",
            "Eq 2.16: positive_work / fluid_energy over the window".into(),
        ),
        (
            "time_in_level_percent",
            "share of the window at each recruitment level, %, indexed by the level: the \
             number of active motor units (index 0: none active; index 1 is the thesis's \
             RL1, one unit)"
                .into(),
        ),
        (
            "shifts",
            "recruitment level changes (up- and downshifts) in the window; shifts_per_cycle: \
             over the window's cycles of a sine reference"
                .into(),
        ),
        (
            "not_measured",
            "why each null figure was not measured (a figure not measured is null, never 0)".into(),
        ),
        (
            "sine_response",
            "least-squares fits a sin wt + b cos wt + c of angle and reference at the \
             reference frequency; phase_lag_deg > 0: the angle lags"
                .into(),
        ),
        (
            "step_response.rise_time_0_100",
            "Table 3.2: from the reference leaving its start (1 % of the step) to the angle's \
             first arrival at the final reference (0 -> 100 %), s"
                .into(),
        ),
        (
            "step_response.delay_time_50",
            "Table 3.2: from the reference's 50 % crossing to the angle's, s".into(),
        ),
        (
            "step_response.settling_time_5pct",
            "Table 3.2: from the reference's 50 % crossing until the angle stays within 5 % \
             of the step height of the final reference, s"
                .into(),
        ),
        (
            "step_response.overshoot_percent",
            "largest excursion beyond the final reference after the reference's 50 % \
             crossing, % of the step height"
                .into(),
        ),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sine_fit_recovers_ratio_and_lag() {
        let f = 0.5;
        let w = 2.0 * std::f64::consts::PI * f;
        let t: Vec<f64> = (0..4000).map(|k| k as f64 * 1e-3).collect();
        let r: Vec<f64> = t.iter().map(|t| 0.1 * (w * t).sin() - 0.2).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|t| 0.07 * (w * t - 30f64.to_radians()).sin() - 0.2)
            .collect();
        let s = sine_response(&t, &y, &r, f).unwrap();
        assert!(
            (s.amplitude_ratio - 0.7).abs() < 1e-9 && (s.phase_lag_deg - 30.0).abs() < 1e-6,
            "{s:?}"
        );
    }

    #[test]
    fn step_metrics_of_a_second_order_response_in_table_3_2_definitions() {
        // reference steps 0 -> 1 at t = 1 s; y: underdamped second order after it
        // (zeta = 0.3, wn = 10 rad/s): overshoot exp(-pi zeta / sqrt(1 - zeta^2)) = 37.2 %,
        // first arrival at 1 (0 -> 100 % rise) at (pi - acos zeta) / wd.
        let (zeta, wn) = (0.3f64, 10.0f64);
        let wd = wn * (1.0 - zeta * zeta).sqrt();
        let phi = zeta.acos();
        let t: Vec<f64> = (0..8000).map(|k| k as f64 * 1e-3).collect();
        let r: Vec<f64> = t
            .iter()
            .map(|&t| if t >= 1.0 { 1.0 } else { 0.0 })
            .collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&t| {
                let s = t - 1.0;
                if s >= 0.0 {
                    1.0 - (-zeta * wn * s).exp() * (wd * s + phi).sin() / phi.sin()
                } else {
                    0.0
                }
            })
            .collect();
        let s = step_response(&t, &y, &r).unwrap();
        let rise = (std::f64::consts::PI - phi) / wd;
        assert!((s.rise_time_0_100.unwrap() - rise).abs() < 2e-3, "{s:?}");
        let os = 100.0 * (-std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp();
        assert!((s.overshoot_percent - os).abs() < 0.1, "{s:?}");
        // 5 % envelope bound: exp(-zeta wn ts) / sin(phi) = 0.05
        let ts_bound = -(0.05 * phi.sin()).ln() / (zeta * wn);
        let ts = s.settling_time_5pct.unwrap();
        assert!(
            ts > 0.5 * ts_bound && ts <= ts_bound + 1e-3,
            "{ts} vs {ts_bound}"
        );
        assert_eq!(s.height_deg, 1f64.to_degrees());
    }
}
