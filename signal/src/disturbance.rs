//! Disturbance rejection (Table 3.2's "disturbance rejection" row, sec 3.3.3, 3.6): how
//! far a held output is pushed off its setpoint by a disturbance at a known instant, and
//! how long it takes to come back.
//!
//! The deviation is `y - setpoint`; only samples at or after the disturbance instant
//! `t_d` count:
//! - **peak deviation**: the deviation of largest magnitude (its sign kept), and the
//!   time from `t_d` to it;
//! - **recovery time**: the last time at or after `t_d` that `|deviation| > band`, minus
//!   `t_d`, s; 0 when it never leaves the band; `None` when it is still outside at the
//!   last sample (not recovered), as Table 3.2's settling time;
//! - **integral absolute error** (IAE): `int |deviation| dt` from `t_d` to the last
//!   sample (trapezoidal), the output's unit times s: magnitude and duration in one
//!   number, the usual figure of merit of a regulator's disturbance response;
//! - **final deviation**: the deviation at the last sample.
//!
//! ```
//! use hydromuscle_signal::Trace;
//! use hydromuscle_signal::disturbance::disturbance_response;
//!
//! // A held output knocked down by 2 at t = 1 s and pulled back with tau = 0.2 s.
//! let t: Vec<f64> = (0..3000).map(|k| k as f64 * 1e-3).collect();
//! let y: Vec<f64> = t.iter().map(|&t| if t < 1.0 { 0.0 } else { -2.0 * (-(t - 1.0) / 0.2).exp() }).collect();
//! let m = disturbance_response(Trace::new("angle", &t, &y)?, 0.0, 1.0, 0.1).unwrap();
//! assert_eq!(m.peak_deviation, -2.0);
//! assert!((m.recovery_time.unwrap() - 0.2 * 20f64.ln()).abs() < 2e-3); // tau ln(2 / 0.1)
//! assert!((m.integral_absolute_error - 2.0 * 0.2).abs() < 2e-3); // 2 tau (1 - e^-10)
//! # Ok::<(), hydromuscle_signal::SignalError>(())
//! ```

use crate::trace::Trace;

/// The response of a held output to a disturbance (module docs for each definition).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DisturbanceMetrics {
    /// Deviation of largest magnitude after the disturbance, sign kept (the output's
    /// unit).
    pub peak_deviation: f64,
    /// From the disturbance to the peak, s.
    pub peak_time: f64,
    /// From the disturbance until the output stays within the band, s (`None`: still
    /// outside at the last sample).
    pub recovery_time: Option<f64>,
    /// Integral of `|deviation|` from the disturbance to the last sample, unit x s.
    pub integral_absolute_error: f64,
    /// Deviation at the last sample.
    pub final_deviation: f64,
}

/// The metrics of `response`, held at `setpoint`, disturbed at `time` s, recovering into
/// `setpoint +- band`; `None` when no sample lies at or after `time`, or `band` is not
/// a positive number.
pub fn disturbance_response(
    response: Trace<'_>,
    setpoint: f64,
    time: f64,
    band: f64,
) -> Option<DisturbanceMetrics> {
    if band.is_nan() || band <= 0.0 || band.is_infinite() {
        return None;
    }
    let after: Vec<(usize, f64, f64)> = response
        .samples()
        .enumerate()
        .filter(|&(_, (t, _))| t >= time)
        .map(|(k, (t, y))| (k, t, y - setpoint))
        .collect();
    let &(_, _, final_deviation) = after.last()?;
    let (_, peak_t, peak) = after.iter().copied().fold((0, time, 0.0f64), |best, x| {
        if x.2.abs() > best.2.abs() { x } else { best }
    });
    let last = response.len() - 1;
    let recovery_time = match after.iter().rev().find(|x| x.2.abs() > band) {
        None => Some(0.0),
        Some(&(k, t, _)) if k < last => Some(t - time),
        Some(_) => None,
    };
    let integral_absolute_error = after
        .windows(2)
        .map(|w| 0.5 * (w[0].2.abs() + w[1].2.abs()) * (w[1].1 - w[0].1))
        .sum();
    Some(DisturbanceMetrics {
        peak_deviation: peak,
        peak_time: peak_t - time,
        recovery_time,
        integral_absolute_error,
        final_deviation,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(y: &[f64]) -> Option<DisturbanceMetrics> {
        let t: Vec<f64> = (0..y.len()).map(|k| k as f64).collect();
        disturbance_response(Trace::new("y", &t, y).unwrap(), 1.0, 2.0, 0.5)
    }

    #[test]
    fn only_samples_after_the_disturbance_count_and_the_sign_is_kept() {
        // a larger excursion before t = 2 is the previous state's
        let m = run(&[9.0, 1.0, 1.0, 2.2, 1.8, 1.3, 1.2, 1.0]).unwrap();
        assert_eq!(m.peak_deviation, 1.2000000000000002);
        assert_eq!(m.peak_time, 1.0);
        assert_eq!(m.recovery_time, Some(2.0)); // last outside at t = 4
        assert_eq!(m.final_deviation, 0.0);
        // trapezoids of |y - 1| from t = 2: 0, 1.2, 0.8, 0.3, 0.2, 0
        assert!((m.integral_absolute_error - 2.5).abs() < 1e-12, "{m:?}");
        let down = run(&[1.0, 1.0, 1.0, -1.0, 1.0]).unwrap();
        assert_eq!((down.peak_deviation, down.recovery_time), (-2.0, Some(1.0)));
    }

    #[test]
    fn never_leaving_the_band_recovers_at_once_and_ending_outside_never() {
        assert_eq!(
            run(&[1.0, 1.0, 1.0, 1.2, 1.0]).unwrap().recovery_time,
            Some(0.0)
        );
        assert_eq!(run(&[1.0, 1.0, 1.0, 3.0, 3.0]).unwrap().recovery_time, None);
        assert!(run(&[1.0, 1.0]).is_none(), "nothing after the disturbance");
        let t = [0.0, 1.0];
        let tr = Trace::new("y", &t, &t).unwrap();
        assert!(disturbance_response(tr, 0.0, 0.0, 0.0).is_none());
        assert!(disturbance_response(tr, 0.0, 0.0, f64::NAN).is_none());
    }
}
