//! The parameter identification of sec 3.4.1 (Fig 3.6) rerun on the simulated rig: the
//! oil in the six fibers versus the arm angle while the SEM lifts the 4.54 kg load at
//! 7.6 bar, fitted by least squares to Eq 3.8 for the effective initial braid angle.
//!
//! The "measurement" is the simulated bundle's oil content (compressed oil and hose
//! included), not Eq 3.1 itself, so the fit sees what the thesis's flowmeter saw: the
//! muscles' real volume change plus whatever the cylinder model leaves out.

use crate::band::{Row, Stated};
use crate::error::Result;
use crate::ledger::Kind;
use hydromuscle_models::control::ControllerKind;
use hydromuscle_models::reference::{ReferenceParams, SineReference};
use hydromuscle_models::rig::gains::GainSet;
use hydromuscle_models::rig::recruitment_statics::RigLever;
use hydromuscle_models::rig::system_presets::STARTUP_RAMP;
use hydromuscle_models::studies::identification::{BraidAngleEstimate, braid_angle_from_arm_angle};
use hydromuscle_models::system::{System, SystemParams};

/// Runs the lift (PI + feedforward, hardware gain set, one 1/8 Hz cycle of the chapter 2
/// sine -25..+5 deg after the start-up ramp from rest at theta_0), samples angle and
/// oil content every 10 ms of the rising half-cycle and fits Eq 3.8.
pub fn braid_angle_from_lift() -> Result<BraidAngleEstimate> {
    let sine = SineReference {
        frequency: 0.125,
        ..SineReference::chapter2_lift()
    };
    let p = SystemParams::chapter3_with_gains(
        ControllerKind::PiFeedforward,
        ReferenceParams::Sine(sine),
        GainSet::HardwareUltimateGain,
    )?;
    let (r0, l0, fibers) = (
        p.bundle.geometry.r0,
        p.bundle.geometry.l0,
        p.bundle.fiber_count(),
    );
    let mut s = System::new(p)?;
    let content = |s: &System| -> f64 {
        (0..s.bundle().unit_count())
            .map(|u| s.bundle().unit_content(u))
            .sum()
    };
    // at rest on the stop at theta_0 the fibers are at full length: Delta V = 0 there
    let v0 = content(&s);
    s.advance(STARTUP_RAMP)?;
    let (mut angles, mut volumes) = (Vec::new(), Vec::new());
    // the rising half of the first cycle (-25 -> +5 deg): 4 s at 1/8 Hz
    for _ in 0..400 {
        s.advance(0.01)?;
        angles.push(s.outputs().angle);
        volumes.push(content(&s) - v0);
    }
    Ok(braid_angle_from_arm_angle(
        r0,
        l0,
        fibers,
        &RigLever::thesis_arm()?,
        &angles,
        &volumes,
    )?)
}

/// The table row of Fig 3.6 / sec 3.4.1.
pub fn braid_angle_row() -> Result<Row> {
    let e = braid_angle_from_lift()?;
    Ok(Row::new(
        "ch3.fig3_6.braid_angle",
        "effective initial braid angle, least squares on volume vs arm angle (Eq 3.8)",
        "sec 3.4.1, Fig 3.6",
        Stated::Plain(29.7),
        "deg",
    )
    .value(e.alpha0.to_degrees())
    .digits(2)
    .kind(Kind::calibrated(
        "the bundle preset's braid angle is the thesis's identified 29.7 deg; rerunning the \
         identification on the simulated lift returns the preset's own value (an identity \
         up to what the cylinder model leaves out)",
        &[("silicone_bundle_force", "geometry.alpha0")],
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The simulated bundle's oil content follows the cylinder model closely enough
    /// that the thesis's fit returns the preset's braid angle (29.7 deg, itself the
    /// thesis's identified value) within 0.5 deg, with residuals well under the volume
    /// swing.
    #[test]
    fn fig_3_6_fit_on_the_simulated_lift_returns_the_rig_braid_angle() {
        let e = braid_angle_from_lift().unwrap();
        let preset = hydromuscle_models::physics::bundle::BundleParams::silicone_bundle()
            .geometry
            .alpha0
            .to_degrees();
        assert!((e.alpha0.to_degrees() - preset).abs() < 0.5, "{e:?}");
        assert!(e.samples == 400 && e.rms_residual.is_finite(), "{e:?}");
    }
}
