//! Table 3.2's "disturbance rejection" (PI fair, PI+FF fair, PI-P+FF good; sec 3.3.3:
//! cascade control "has the added benefit of improved disturbance rejection", sec 3.6:
//! PI+FF "has the same disturbance rejection as the PI-only controller") as an
//! experiment the thesis describes but does not report: the closed loop holds a constant
//! angle and the load steps up, and the held angle's response is measured by
//! `hydromuscle_signal::disturbance` (peak deviation, recovery time into a band).
//!
//! Two disturbances. A **load step** (outside the cascade's inner loop) and a **supply
//! drop** (inside it). Sec 3.3.3 cites Marlin \[43\] for the cascade's "improved
//! disturbance rejection": a cascade rejects the disturbances that enter its secondary
//! loop before they reach the primary variable. The pump's pressure is one: it drops
//! "by about 10 % at peak flow" (sec 2.6.2), which lowers the valve's flow gain (Eq 3.4)
//! while the feedforward (Eq 3.7) keeps its nominal `P_S`. A load step, in contrast,
//! acts on the arm, where a pressure loop makes the actuator a force source and softer.
//!
//! The load step replaces the built-in arm at the step instant by the same arm carrying
//! `added_mass` kg more at the load distance (its angle and rate kept; its dissipation
//! counters restart), as a weight hung on the arm mid-run. The controller is told
//! nothing: the feedforward term depends on the reference only (zero during a hold), so
//! only feedback rejects the step.

use hydromuscle_signal::{DisturbanceMetrics, Trace, disturbance_response};

use crate::error::{self, Result};
use crate::physics::arm::{Arm, ArmParams};
use crate::reference::{ReferenceParams, SineReference};
use crate::system::{PlantMode, System, SystemParams};
use crate::units;

use super::frequency_response::tracking_point;
use crate::rig::system_presets::STARTUP_RAMP;

/// A load step during a hold.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoadStep {
    /// Angle held, rad.
    pub hold_angle: f64,
    /// Mass added to the load at [`LoadStep::time`], kg (negative: removed).
    pub added_mass: f64,
    /// Instant of the step, s (after the start-up ramp).
    pub time: f64,
    /// Time observed after the step, s.
    pub after: f64,
    /// Recovery band about the held angle, rad.
    pub band: f64,
}

impl LoadStep {
    /// The report's experiment on the chapter 3 rig: hold 0 deg; at 20 s (the 4 s
    /// start-up ramp, then 16 s of hold) add 2.27 kg, the thesis's load increment
    /// (sec 2.6.1), to the 4.54 kg; observe 6 s; recover into +-0.5 deg, Table 3.2's
    /// 5 % settling band of its 10 deg step.
    pub fn chapter3() -> Self {
        Self {
            hold_angle: 0.0,
            added_mass: 2.27,
            time: 20.0,
            after: 6.0,
            band: units::deg(0.5),
        }
    }
}

/// The measured response to a [`LoadStep`].
#[derive(Clone, Debug, PartialEq)]
pub struct LoadStepResponse {
    /// Peak deviation, recovery and final deviation of the arm angle, rad and s.
    pub metrics: DisturbanceMetrics,
    /// Sample times from 0.5 s before the step to its end, s.
    pub time: Vec<f64>,
    /// Arm angle at those times, rad.
    pub angle: Vec<f64>,
}

/// Runs `base` (its bundle, controller and built-in arm; the reference is replaced by
/// the hold, ramped from the arm's initial angle over [`STARTUP_RAMP`]) through
/// `step`, sampling the angle at the controller rate.
pub fn load_step_response(base: &SystemParams, step: &LoadStep) -> Result<LoadStepResponse> {
    error::finite("load_step.hold_angle", step.hold_angle)?;
    error::finite("load_step.added_mass", step.added_mass)?;
    error::positive("load_step.after", step.after)?;
    error::positive("load_step.band", step.band)?;
    error::finite("load_step.time", step.time)?;
    if step.time < STARTUP_RAMP + 0.5 {
        return Err(error::out_of_range(
            "load_step.time",
            step.time,
            &format!("the step must come at least 0.5 s after the {STARTUP_RAMP} s start-up ramp"),
        ));
    }
    if base.plant != PlantMode::BuiltInArm {
        return Err(error::out_of_range(
            "load_step.plant",
            0.0,
            "a load step needs the built-in arm (PlantMode::BuiltInArm)",
        ));
    }
    let after_mass = base.arm.load_mass + step.added_mass;
    error::non_negative("load_step: load mass after the step", after_mass)?;
    let mut p = base.clone();
    p.reference = ReferenceParams::Constant {
        angle: step.hold_angle,
    }
    .ramped_from(p.arm.initial_angle, STARTUP_RAMP);
    let mut s = System::new(p)?;
    let dt = s.params().control_period;
    s.advance(step.time - 0.5)?;
    let n_before = (0.5 / dt).round() as usize;
    let n_after = (step.after / dt).round() as usize;
    let (mut t, mut angle) = (
        Vec::with_capacity(n_before + n_after),
        Vec::with_capacity(n_before + n_after),
    );
    for k in 0..n_before + n_after {
        if k == n_before {
            let heavier = ArmParams {
                load_mass: after_mass,
                ..s.arm().params().clone()
            };
            let (a, r) = (s.arm().angle(), s.arm().rate());
            let mut arm = Arm::new(heavier)?;
            arm.set_state(a, r)?;
            *s.arm_mut() = arm;
        }
        s.advance(dt)?;
        t.push(s.time());
        angle.push(s.arm().angle());
    }
    let trace = Trace::new("angle", &t, &angle).map_err(|e| {
        error::out_of_range("load_step", t.len() as f64, &format!("no angle trace: {e}"))
    })?;
    // the step acts from the first sample after it (the arm is swapped at its start)
    let metrics = disturbance_response(trace, step.hold_angle, t[n_before - 1], step.band)
        .ok_or_else(|| {
            error::out_of_range("load_step.after", step.after, "no sample after the step")
        })?;
    Ok(LoadStepResponse {
        metrics,
        time: t,
        angle,
    })
}

/// A supply pressure below the one the gains and the feedforward were set for, during
/// sine tracking (module docs): the same run at the nominal and at the dropped pressure.
#[derive(Clone, Debug, PartialEq)]
pub struct SupplyDrop {
    /// Fraction by which the pump's pressure is lowered, in `(0, 1)`.
    pub fraction: f64,
    /// The tracked sine.
    pub sine: SineReference,
    /// Time before the measured periods, s.
    pub settle: f64,
    /// Measured periods.
    pub periods: usize,
}

impl SupplyDrop {
    /// The report's experiment on the chapter 3 rig: the pump 10 % below its nominal
    /// pressure (sec 2.6.2: "the pump supply pressure would drop by about 10 % at peak
    /// flow"), the chapter 3 tracking sine (10 deg peak to peak about 0 deg) at 1/4 Hz,
    /// the frequency of the report's PI phase-lag row and of chapter 2's lift, well
    /// inside every loop's bandwidth, where a cascade's inner loop is "much faster than
    /// the outer loop" (sec 3.3.3); 12 s to settle, 2 periods measured.
    pub fn chapter3() -> Self {
        Self {
            fraction: 0.10,
            sine: SineReference::chapter3_tracking(0.0, 0.25),
            settle: 12.0,
            periods: 2,
        }
    }
}

/// What a [`SupplyDrop`] did to the tracking.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SupplyDropResponse {
    /// RMS tracking error at the nominal supply pressure, rad.
    pub nominal_rms: f64,
    /// RMS tracking error at the dropped supply pressure, rad.
    pub dropped_rms: f64,
}

impl SupplyDropResponse {
    /// Increase of the RMS tracking error the drop causes, rad (the disturbance's
    /// effect; negative if the drop happened to help).
    pub fn rms_increase(&self) -> f64 {
        self.dropped_rms - self.nominal_rms
    }
}

/// Runs `base` (its controller and gains unchanged) tracking `drop.sine` at its supply
/// pressure and at `1 - drop.fraction` of it.
pub fn supply_drop_response(base: &SystemParams, drop: &SupplyDrop) -> Result<SupplyDropResponse> {
    error::in_closed_range(
        "supply_drop.fraction",
        drop.fraction,
        1e-6,
        1.0 - 1e-6,
        "must lie in (0, 1)",
    )?;
    if drop.periods == 0 {
        return Err(error::out_of_range(
            "supply_drop.periods",
            0.0,
            "at least one measured period",
        ));
    }
    let nominal = tracking_point(base, drop.sine.clone(), drop.settle, drop.periods)?;
    let mut p = base.clone();
    p.bundle.supply.pressure *= 1.0 - drop.fraction;
    let dropped = tracking_point(&p, drop.sine.clone(), drop.settle, drop.periods)?;
    Ok(SupplyDropResponse {
        nominal_rms: nominal.rms_error,
        dropped_rms: dropped.rms_error,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::ControllerKind;
    use crate::rig::gains::GainSet;

    fn pi() -> SystemParams {
        SystemParams::chapter3_with_gains(
            ControllerKind::Pi,
            ReferenceParams::External,
            GainSet::HardwareUltimateGain,
        )
        .unwrap()
    }

    fn short(added_mass: f64) -> LoadStep {
        LoadStep {
            added_mass,
            after: 2.0,
            ..LoadStep::chapter3()
        }
    }

    /// Without a step nothing happens; a heavier load pulls the arm down (a negative
    /// peak), twice the mass further than the single one, and the integral brings it back.
    #[test]
    fn a_heavier_load_pulls_the_held_arm_down_further() {
        let none = load_step_response(&pi(), &short(0.0)).unwrap().metrics;
        let one = load_step_response(&pi(), &short(1.0)).unwrap().metrics;
        let two = load_step_response(&pi(), &short(2.0)).unwrap().metrics;
        assert!(
            none.peak_deviation.abs() < 0.01 * one.peak_deviation.abs(),
            "{none:?}"
        );
        assert!(
            one.peak_deviation < 0.0 && two.peak_deviation < 0.0,
            "{one:?} {two:?}"
        );
        assert!(
            two.peak_deviation < 1.5 * one.peak_deviation,
            "{one:?} {two:?}"
        );
        assert!(
            two.final_deviation.abs() < 0.5 * two.peak_deviation.abs(),
            "{two:?}"
        );
        assert!(
            two.integral_absolute_error > one.integral_absolute_error,
            "{one:?} {two:?}"
        );
    }

    #[test]
    fn a_step_within_the_start_up_ramp_or_without_the_built_in_arm_is_an_error() {
        let mut st = short(1.0);
        st.time = 3.0;
        let e = load_step_response(&pi(), &st).unwrap_err().to_string();
        assert!(e.contains("load_step.time"), "{e}");
        let mut ext = pi();
        ext.plant = PlantMode::External;
        let e = load_step_response(&ext, &short(1.0))
            .unwrap_err()
            .to_string();
        assert!(e.contains("built-in arm"), "{e}");
        let e = load_step_response(&pi(), &short(-10.0))
            .unwrap_err()
            .to_string();
        assert!(e.contains("load mass after the step"), "{e}");
    }

    /// A lower supply pressure lowers the valve's flow gain: tracking gets worse, more
    /// for a larger drop; bad fractions are refused with their name.
    #[test]
    fn a_lower_supply_pressure_degrades_tracking_more_the_larger_the_drop() {
        let base = SystemParams::chapter3_with_gains(
            ControllerKind::PiFeedforward,
            ReferenceParams::External,
            GainSet::HardwareUltimateGain,
        )
        .unwrap();
        let drop = |fraction| {
            supply_drop_response(
                &base,
                &SupplyDrop {
                    fraction,
                    ..SupplyDrop::chapter3()
                },
            )
            .unwrap()
        };
        let (small, large) = (drop(0.05), drop(0.2));
        assert!(small.rms_increase() > 0.0, "{small:?}");
        assert!(
            large.rms_increase() > small.rms_increase(),
            "{small:?} {large:?}"
        );
        assert_eq!(small.nominal_rms, large.nominal_rms);
        for bad in [0.0, 1.0, f64::NAN] {
            let e = supply_drop_response(
                &base,
                &SupplyDrop {
                    fraction: bad,
                    ..SupplyDrop::chapter3()
                },
            )
            .unwrap_err()
            .to_string();
            assert!(e.contains("supply_drop.fraction"), "{e}");
        }
    }
}
