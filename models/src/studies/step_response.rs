//! Table 3.2's step response of the closed loop (sec 3.5.3): the smooth step of
//! Eq 3.9 run on a [`System`], measured by `hydromuscle_signal`'s Table 3.2 metrics
//! (rise time 0 -> 100 %, delay time, settling time 5 %, maximum overshoot; each
//! defined in `hydromuscle_signal::step`).
//!
//! The trace is measured against the analytic reference: from its initial to its final
//! angle, starting when it has made 1 % of the step (0.092 s before the midpoint for
//! Eq 3.9), its event at the midpoint ([`SmoothStepReference::time`]); the times count
//! on the textbook's clock from the start (`hydromuscle_signal::StepClock::Start`), as
//! the report measures the testbed's sampled reference (`Step::from_reference`).
//!
//! **The arm rests before the step.** Eq 3.9 holds the initial angle for 5.4 s before its
//! midpoint: on the rig the arm sits still at -5 deg when the step comes. The rig
//! set-ups here start from rest on the lower stop with a 4 s start-up ramp, so the step
//! that keeps Eq 3.9's rest is [`rested_eq_3_9`] (midpoint at 9.4 s: the ramp, then the
//! thesis's 5.4 s at -5 deg). Measured at 5.4 s instead, the arm is still settling from
//! the ramp (falling at 2 deg/s for PI at the step's start), which shortens the
//! settling and lengthens the delay.

use hydromuscle_signal::{Step, StepClock, StepMetrics, Trace};

use crate::error::{self, Result};
use crate::reference::{ReferenceParams, SmoothStepReference};
use crate::system::{System, SystemParams};

use crate::rig::system_presets::STARTUP_RAMP;

/// Eq 3.9 after the rig's start-up ramp: the thesis's step with its 5.4 s of rest at the
/// initial angle kept (midpoint at [`STARTUP_RAMP`] + 5.4 s; module docs).
pub fn rested_eq_3_9() -> SmoothStepReference {
    let mut s = SmoothStepReference::eq_3_9();
    s.time += STARTUP_RAMP;
    s
}

/// The step the analytic reference `step` makes: start at its 1 % point, event at the
/// midpoint (the instants `Step::from_reference` finds on the sampled reference).
pub fn reference_step(step: &SmoothStepReference) -> Step {
    let start_fraction = hydromuscle_signal::step::START_FRACTION;
    // fraction (1 + tanh((t - t_mid) / tau)) / 2 = 1 %
    let lead = step.tau() * (1.0 - 2.0 * start_fraction).atanh();
    Step {
        initial: step.initial_angle(),
        target: step.final_angle(),
        start: step.time - lead,
        event: step.time,
    }
}

/// Table 3.2's metrics of the arm angle `angle` (rad) at times `t` (s) for the smooth
/// step `step`, the times on `clock` (module docs).
pub fn step_metrics_with(
    step: &SmoothStepReference,
    t: &[f64],
    angle: &[f64],
    clock: StepClock,
) -> Result<StepMetrics> {
    let trace = Trace::new("angle", t, angle).map_err(|e| {
        error::out_of_range("angle", angle.len() as f64, &format!("no step trace: {e}"))
    })?;
    Ok(StepMetrics::table_3_2_with(
        &reference_step(step),
        trace,
        clock,
    ))
}

/// [`step_metrics_with`] on the textbook's clock ([`StepClock::Start`]).
pub fn step_metrics(step: &SmoothStepReference, t: &[f64], angle: &[f64]) -> Result<StepMetrics> {
    step_metrics_with(step, t, angle, StepClock::Start)
}

/// Runs `base` (its controller) on the smooth step `step` after a
/// [`STARTUP_RAMP`] off the stop, from 1 s before the step event until `after` s past
/// it, and returns Table 3.2's metrics of the arm angle, sampled at the controller
/// rate, on the textbook's clock.
pub fn smooth_step_response(
    base: &SystemParams,
    step: SmoothStepReference,
    after: f64,
) -> Result<StepMetrics> {
    smooth_step_response_with(base, step, after, StepClock::Start)
}

/// [`smooth_step_response`] with the delay and settling times on `clock`.
pub fn smooth_step_response_with(
    base: &SystemParams,
    step: SmoothStepReference,
    after: f64,
    clock: StepClock,
) -> Result<StepMetrics> {
    error::positive("after", after)?;
    let mut p = base.clone();
    p.reference =
        ReferenceParams::SmoothStep(step.clone()).ramped_from(p.arm.initial_angle, STARTUP_RAMP);
    let mut s = System::new(p)?;
    let dt = s.params().control_period;
    let start = (step.time - 1.0).max(STARTUP_RAMP);
    if step.time + after <= start {
        return Err(error::out_of_range(
            "step.time",
            step.time,
            &format!(
                "the step and `after` = {after} s end within the {STARTUP_RAMP} s start-up ramp"
            ),
        ));
    }
    s.advance(start)?;
    let n = ((step.time + after - start) / dt).round() as usize;
    let (mut t, mut angle) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for _ in 0..n {
        s.advance(dt)?;
        t.push(s.time());
        angle.push(s.arm().angle());
    }
    step_metrics_with(&step, &t, &angle, clock)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A response that follows the reference 0.1 s late reaches 50 % 0.1 s after the
    /// midpoint: its delay is 0.1 s on the event's clock and 0.1 s plus the reference's
    /// own 1 % -> 50 % time (0.092 s for Eq 3.9) on the textbook's; no overshoot; an
    /// empty trace is an error.
    #[test]
    fn delay_counts_from_the_start_or_the_midpoint() {
        let st = SmoothStepReference::eq_3_9();
        let t: Vec<f64> = (0..4000).map(|k| 4.0 + k as f64 * 1e-3).collect();
        let angle: Vec<f64> = t
            .iter()
            .map(|&t| {
                let r = ReferenceParams::SmoothStep(st.clone());
                r.sample(t - 0.1, Default::default()).angle
            })
            .collect();
        let m = step_metrics_with(&st, &t, &angle, StepClock::Event).unwrap();
        assert!((m.delay_time.unwrap() - 0.1).abs() < 1.5e-3, "{m:?}");
        assert_eq!(m.overshoot_percent, 0.0);
        let lead = st.time - reference_step(&st).start;
        assert!((lead - 0.0919).abs() < 1e-3, "{lead}");
        let m = step_metrics(&st, &t, &angle).unwrap();
        assert!((m.delay_time.unwrap() - 0.1 - lead).abs() < 1.5e-3, "{m:?}");
        assert!(step_metrics(&st, &[], &[]).is_err());
    }

    #[test]
    fn a_run_that_ends_in_the_start_up_ramp_is_an_error_naming_the_step_time() {
        let mut st = SmoothStepReference::eq_3_9();
        st.time = 1.0;
        let base = SystemParams::chapter3(
            crate::control::ControllerKind::Pi,
            ReferenceParams::External,
        )
        .unwrap();
        let e = smooth_step_response(&base, st, 0.5).unwrap_err();
        assert!(e.to_string().contains("step.time"), "{e}");
    }
}
