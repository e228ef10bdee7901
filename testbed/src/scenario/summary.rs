//! A run's summary ([`RunSummary`], `summary.json` in its run folder): what it measured,
//! each figure rounded to its meaning when written ([`RunSummary::rounded`]), and the few
//! lines `run` prints of it ([`RunSummary::headline`]).

use crate::rig::YokeModel;
use crate::run::folder::RunStatus;
use crate::run::measure::{SineResponse, StepResponse};
use serde::{Deserialize, Serialize};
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
    /// theta' dt where theta' > 0 (Eq 2.19), J (`None` when the run ended before the
    /// window).
    pub positive_work: Option<f64>,
    /// Fluid energy from the supply rail over the window, integral of P_S Q_S dt
    /// (Eq 2.20), J (when the driver reports supply pressure and flow).
    pub fluid_energy: Option<f64>,
    /// Efficiency W_mech / E_fluid (Eq 2.16).
    pub efficiency: Option<f64>,
    /// RMS of reference minus angle over the window, deg (when the driver reports it).
    pub rms_tracking_error_deg: Option<f64>,
    /// Share of the window spent in each recruitment level, %, indexed by the level:
    /// the number of active motor units (index 0: none active; the thesis's RL1 is index
    /// 1).
    pub time_in_level_percent: Option<Vec<f64>>,
    /// Recruitment level changes (up- and downshifts) over the window.
    #[serde(default)]
    pub shifts: Option<usize>,
    /// Shifts per cycle of a sine reference over the window.
    #[serde(default)]
    pub shifts_per_cycle: Option<f64>,
    /// Sine tracking over the window (when the reference is a sine): amplitude ratio and
    /// phase lag of the angle against the reference at the reference frequency.
    pub sine_response: Option<SineResponse>,
    /// Step metrics over the window (when the reference steps by more than 1 deg).
    pub step_response: Option<StepResponse>,
    /// Why each measured key that is `null` was not measured, key by key (a value not
    /// measured is never written as 0).
    #[serde(default)]
    pub not_measured: std::collections::BTreeMap<String, String>,
    /// What the measured keys mean (rise, delay and settling time definitions, the
    /// window, the efficiency), key by key.
    #[serde(default)]
    pub definitions: std::collections::BTreeMap<String, String>,
}

/// `x` to `decimals` decimal places (the nearest double to the decimal, so that the JSON
/// prints it short: `28.0`, not `28.000000000011237`).
fn dp(x: f64, decimals: usize) -> f64 {
    if !x.is_finite() {
        return x;
    }
    format!("{x:.decimals$}").parse().unwrap_or(x)
}

/// `x` to `digits` significant digits.
fn sig(x: f64, digits: usize) -> f64 {
    if !x.is_finite() || x == 0.0 {
        return x;
    }
    format!("{x:.prec$e}", prec = digits.saturating_sub(1))
        .parse()
        .unwrap_or(x)
}

impl RunSummary {
    /// The summary as `summary.json` writes it: each figure rounded to what it means
    /// (times to the ns of the clock or the ms of the wall, angles to 1e-4 deg, tensions
    /// to 1e-3 N, work and energy to 1e-4 J, efficiency to 1e-5, percentages to 1e-3 %,
    /// residuals to three digits); the summary a run returns keeps full precision.
    pub fn rounded(&self) -> Self {
        let o = |v: Option<f64>, d: usize| v.map(|x| dp(x, d));
        Self {
            duration: dp(self.duration, 9),
            simulated_time: dp(self.simulated_time, 9),
            wall_time: dp(self.wall_time, 3),
            steps_per_second: dp(self.steps_per_second, 0),
            angle_range_deg: self.angle_range_deg.map(|x| dp(x, 4)),
            mean_tension: dp(self.mean_tension, 3),
            static_tension: dp(self.static_tension, 3),
            max_yoke_error: sig(self.max_yoke_error, 3),
            max_pivot_error: sig(self.max_pivot_error, 3),
            measure_from: dp(self.measure_from, 9),
            positive_work: o(self.positive_work, 4),
            fluid_energy: o(self.fluid_energy, 4),
            efficiency: o(self.efficiency, 5),
            rms_tracking_error_deg: o(self.rms_tracking_error_deg, 4),
            time_in_level_percent: self
                .time_in_level_percent
                .as_ref()
                .map(|v| v.iter().map(|x| dp(*x, 3)).collect()),
            shifts_per_cycle: o(self.shifts_per_cycle, 3),
            sine_response: self.sine_response.as_ref().map(|s| SineResponse {
                frequency: dp(s.frequency, 9),
                amplitude_ratio: dp(s.amplitude_ratio, 5),
                magnitude_db: dp(s.magnitude_db, 4),
                phase_lag_deg: dp(s.phase_lag_deg, 3),
            }),
            step_response: self.step_response.as_ref().map(|s| StepResponse {
                height_deg: dp(s.height_deg, 4),
                rise_time_0_100: o(s.rise_time_0_100, 4),
                delay_time_50: o(s.delay_time_50, 4),
                settling_time_5pct: o(s.settling_time_5pct, 4),
                overshoot_percent: dp(s.overshoot_percent, 3),
            }),
            ..self.clone()
        }
    }

    /// The lines `run` prints for a finished run whose folder is `dir`: the figures a
    /// user looks for first (efficiency, RMS tracking error, shifts per cycle, the angle
    /// reached) and where the rest is. A figure not measured says why.
    pub fn headline(&self, dir: &Path) -> String {
        let why = |key: &str| {
            format!(
                "not measured: {}",
                self.not_measured.get(key).map_or("-", String::as_str)
            )
        };
        let efficiency = self.efficiency.map_or_else(
            || why("efficiency"),
            |e| format!("{:.1} % (Eq 2.16)", 100.0 * e),
        );
        let rms = self.rms_tracking_error_deg.map_or_else(
            || why("rms_tracking_error_deg"),
            |e| format!("{e:.2} deg (reference - angle)"),
        );
        let mut lines = vec![
            format!(
                "{}: {} after {:.3} s simulated in {:.2} s ({:.0} steps/s)",
                self.name, self.status, self.simulated_time, self.wall_time, self.steps_per_second
            ),
            format!(
                "  window           t > {} s (measure_from)",
                dp(self.measure_from, 9)
            ),
            format!("  efficiency       {efficiency}"),
            format!("  RMS error        {rms}"),
        ];
        if self.shifts.is_some() || self.shifts_per_cycle.is_some() {
            let per_cycle = self
                .shifts_per_cycle
                .map_or_else(|| why("shifts_per_cycle"), |s| format!("{s:.2}"));
            lines.push(format!(
                "  shifts per cycle {per_cycle} ({} in the window)",
                self.shifts.map_or("-".into(), |n| n.to_string())
            ));
        }
        lines.push(format!(
            "  angle            {:.1} .. {:.1} deg",
            self.angle_range_deg[0], self.angle_range_deg[1]
        ));
        lines.push(format!(
            "  folder           {} (summary.json has the rest, timeseries.csv every row)",
            dir.display()
        ));
        lines.join("\n")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounding_keeps_the_meaning_and_drops_the_float_noise() {
        assert_eq!(dp(28.000000000011237, 9), 28.0);
        assert_eq!(dp(2.9999999999997806, 3), 3.0);
        assert_eq!(dp(0.45935404754593334, 5), 0.45935);
        assert_eq!(sig(8.38186352269954e-9, 3), 8.38e-9);
        assert_eq!(
            serde_json::to_string(&dp(0.45935404754593334, 5)).unwrap(),
            "0.45935"
        );
    }
}
