//! The rig set-ups of the thesis's chapters as [`SystemParams`] presets (an `impl`
//! block of `SystemParams` kept here, in the rig layer, so that `system.rs` does not
//! depend on the tuned-gain presets): the chapter 2 lift (sec 2.6.1) and the chapter 3
//! rig (sec 3.2), each from rest on the lower stop with a [`STARTUP_RAMP`].

use crate::control::{ControlOptions, ControllerKind, ControllerParams};
use crate::error::Result;
use crate::physics::arm::ArmParams;
use crate::physics::bundle::BundleParams;
use crate::physics::supply::SupplyParams;
use crate::recruitment::{RecruitmentParams, RecruitmentThresholds};
use crate::reference::{ReferenceParams, SineReference};
use crate::system::{CommandSource, PlantMode, SystemParams};
use crate::units;

use super::gains::{GainSet, chapter2_pi_with, chapter3_controller_with};

/// Time constant of the low-pass filter on the unit pressures the recruitment state
/// machine reads in the rig's configuration (the shipped scenarios and the FMU's
/// default), s. A departure from the thesis, whose machine reads the measured pressures
/// as they are: the simulated oil column (no air, stiff hoses) rings in milliseconds
/// after a shift (the post-downshift bounce, the catch-up surge of a unit that goes taut:
/// `recruitment` module docs) where the rig's measured pressures did not, and the thesis's
/// unfiltered machine then shifts 6 times per cycle at 4.54 kg instead of twice
/// (Fig 2.15 b). 20 ms (8 Hz) is slower than those transients and fast beside the
/// 1/4 Hz task; `RecruitmentThresholds::seed` keeps the unfiltered machine.
pub const RIG_PRESSURE_FILTER: f64 = 0.02;

/// The rig's recruitment for `n_levels` levels: the thesis's orderly thresholds (90 % up,
/// 80 % post-downshift) read through [`RIG_PRESSURE_FILTER`].
pub fn rig_recruitment(n_levels: usize) -> RecruitmentParams {
    let mut t = RecruitmentThresholds::thesis(n_levels);
    t.pressure_filter = RIG_PRESSURE_FILTER;
    RecruitmentParams::Variable(t)
}

/// Duration of the start-up ramp of the rig scenarios, s: one period of the 1/4 Hz
/// tests, so that sines starting at the bottom continue smoothly.
pub const STARTUP_RAMP: f64 = 4.0;

impl SystemParams {
    /// The chapter 2 lift (sec 2.6.1), starting from rest on the lower stop with a
    /// [`STARTUP_RAMP`] to the bottom of the lift: silicone bundle of 3 motor units x 2 fibers on
    /// the 827 kPa rig pump (SEM: the same six fibers on one valve), the arm with
    /// `load_mass` kg, the 1/4 Hz sine from -25 to +5 deg, PI with the preset's
    /// Tyreus-Luyben gains for this load and recruitment ([`crate::rig::gains`]).
    pub fn chapter2_lift(load_mass: f64, recruitment: RecruitmentParams) -> Result<Self> {
        Self::chapter2_lift_with_gains(load_mass, recruitment, GainSet::SimulatedTuning)
    }

    /// [`SystemParams::chapter2_lift`] with the gain set `gains`
    /// ([`GainSet`]).
    pub fn chapter2_lift_with_gains(
        load_mass: f64,
        recruitment: RecruitmentParams,
        gains: GainSet,
    ) -> Result<Self> {
        let set = gains;
        let bundle = match recruitment {
            RecruitmentParams::Sem => BundleParams::try_silicone_bundle().map(|p| {
                let n = p.fiber_count();
                p.with_layout(1, n)
            })?,
            _ => BundleParams::try_silicone_bundle()?,
        };
        let gains = chapter2_pi_with(load_mass, &recruitment, set)?;
        let arm = ArmParams::rig(load_mass)?;
        let start = arm.initial_angle;
        Ok(Self {
            bundle,
            arm,
            recruitment,
            controller: ControllerParams::Pi { gains },
            reference: ReferenceParams::Sine(SineReference::chapter2_lift())
                .ramped_from(start, STARTUP_RAMP),
            plant: PlantMode::BuiltInArm,
            control_period: 1e-3,
            control_options: ControlOptions::thesis(),
            commands: CommandSource::Internal,
        })
    }

    /// The chapter 3 rig (sec 3.2): the six fibers on one valve (SEM), an ideal 7.6 bar
    /// supply (sec 3.3.2: "averaged 7.6 bar"), 4.54 kg, the controller `kind` with the
    /// preset's tuned gains ([`crate::rig::gains`]), tracking `reference` after a
    /// [`STARTUP_RAMP`] from rest on the lower stop (an external reference is not ramped).
    pub fn chapter3(kind: ControllerKind, reference: ReferenceParams) -> Result<Self> {
        Self::chapter3_with_gains(kind, reference, GainSet::SimulatedTuning)
    }

    /// [`SystemParams::chapter3`] with the gain set `gains`
    /// ([`GainSet`]).
    pub fn chapter3_with_gains(
        kind: ControllerKind,
        reference: ReferenceParams,
        gains: GainSet,
    ) -> Result<Self> {
        let mut bundle = BundleParams::try_silicone_bundle()?;
        let n = bundle.fiber_count();
        bundle = bundle.with_layout(1, n);
        bundle.supply = SupplyParams::ideal(units::bar(7.6));
        let arm = ArmParams::rig(4.54)?;
        let controller = chapter3_controller_with(kind, &bundle, &arm, gains)?;
        let reference = match reference {
            ReferenceParams::External => reference,
            r => r.ramped_from(arm.initial_angle, STARTUP_RAMP),
        };
        Ok(Self {
            bundle,
            arm,
            recruitment: RecruitmentParams::Sem,
            controller,
            reference,
            plant: PlantMode::BuiltInArm,
            control_period: 1e-3,
            control_options: ControlOptions::thesis(),
            commands: CommandSource::Internal,
        })
    }
}
