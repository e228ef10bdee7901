//! What defines a closed-loop system ([`SystemParams`]): the bundle, the built-in arm,
//! the recruitment, the controller and its options, the reference, where the arm's
//! motion ([`PlantMode`]) and the valve commands ([`CommandSource`]) come from, and the
//! parameters of the recruitment controller it runs. [`crate::system::System`] runs it.
//!
//! Layer 3, with `system`, `reference` and `recruitment`.

use serde::{Deserialize, Serialize};

use crate::control::{ControlOptions, ControllerParams};
use crate::error::{self, Result};
use crate::physics::arm::ArmParams;
use crate::physics::bundle::BundleParams;
use crate::physics::supply::SupplyModel;
use crate::recruitment::RecruitmentParams;
use crate::recruitment_controller::{RecruitmentControllerParams, ThresholdPressure};
use crate::reference::ReferenceParams;

/// Where the arm's motion comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlantMode {
    /// Angle, rate, chords and chord rates are inputs (a 3D plant outside).
    External,
    /// The reduced 1-DOF arm of [`crate::physics::arm`] is integrated inside.
    BuiltInArm,
}

/// Where the valve commands come from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CommandSource {
    /// The recruitment controller ([`crate::recruitment_controller`]): state machine,
    /// angle controller and Table 2.1's valve commands.
    #[default]
    Internal,
    /// A controller outside (a user's MPC, another FMU): each unit's valve command is an
    /// input ([`System::set_valve_commands`](crate::system::System::set_valve_commands), V, in the valve's +-10 V; -5 V vents,
    /// Table 2.1), held from the call on. The recruitment state machine still runs on
    /// the measured pressures as an observer and reports its level, unless
    /// `external_level`: then the level is an input too
    /// ([`System::set_recruitment_level`](crate::system::System::set_recruitment_level)).
    External {
        /// The recruitment level is given from outside, not observed.
        external_level: bool,
    },
}

/// Everything that defines a system.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SystemParams {
    /// The muscle bundle, its valves and supply.
    pub bundle: BundleParams,
    /// The reduced arm (integrated with [`PlantMode::BuiltInArm`]; with
    /// [`PlantMode::External`] only its geometry `R`, `theta_0` is used, to derive
    /// chords from the angle when none are given).
    pub arm: ArmParams,
    /// SEM, variable or fixed recruitment.
    pub recruitment: RecruitmentParams,
    /// Controller architecture and gains.
    pub controller: ControllerParams,
    /// How the controller handles its limits (anti-windup, pressure-saturation hold, the
    /// cascade's pressure-reference limit and feedforward entry); the default is the
    /// thesis's reading ([`ControlOptions::thesis`]).
    #[serde(default)]
    pub control_options: ControlOptions,
    /// Reference trajectory.
    pub reference: ReferenceParams,
    /// Built-in arm or external plant.
    pub plant: PlantMode,
    /// Controller sample period `T`, s (1 ms on the rig).
    pub control_period: f64,
    /// Where the valve commands come from (internal recruitment controller, or outside).
    #[serde(default)]
    pub commands: CommandSource,
}

impl SystemParams {
    /// Checks every part; errors name the parameter.
    pub fn validate(&self) -> Result<()> {
        self.bundle.validate()?;
        self.arm.validate()?;
        self.controller.validate()?;
        self.reference.validate()?;
        error::in_closed_range(
            "control_period",
            self.control_period,
            1e-4,
            0.1,
            "must lie in [0.1 ms, 100 ms]",
        )?;
        if self.plant == PlantMode::BuiltInArm {
            self.check_arm_stroke()?;
        }
        Ok(())
    }

    /// With the built-in arm every fiber's chord is `l0 - x`, `x` the stroke of Eq 3.2:
    /// between the arm's stops the chord must stay inside the braid's range
    /// ([`BundleParams::chord_range`]), or the first step would fail. The error names
    /// `l0` and the arm parameters that set the stroke.
    fn check_arm_stroke(&self) -> Result<()> {
        let (a, l0) = (&self.arm, self.bundle.geometry.l0);
        let (lo, hi) = self.bundle.chord_range();
        for (stop, name) in [(a.upper_stop, "upper"), (a.lower_stop, "lower")] {
            let chord = l0 - a.stroke(stop);
            if !(lo..=hi).contains(&chord) {
                return Err(error::out_of_range(
                    "bundle.geometry.l0",
                    l0,
                    &format!(
                        "with the built-in arm the fibers' chord l0 - R (sin theta - sin theta0) at the arm's {name} stop ({:.1} deg) is {chord:.4} m, outside the braid's range [{lo:.4}, {hi:.4}] m: change bundle.l0, arm.lever_arm (R = {} m) or arm.theta0 ({:.1} deg)",
                        stop.to_degrees(),
                        a.lever_arm,
                        a.theta0.to_degrees()
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The parameters of the recruitment controller this system runs (and the
    /// controller FMU runs alone). The supply pressure the recruitment thresholds are
    /// fractions of is the measured rail pressure (sec 2.5.4), except with a
    /// load-sensing pump, whose rail follows the highest unit pressure plus a margin:
    /// there a unit saturates only when the rail reaches the pump's maximum pressure,
    /// which the thresholds then refer to ([`ThresholdPressure::Fixed`]).
    pub fn recruitment_controller(&self) -> RecruitmentControllerParams {
        let n_units = self.bundle.units.max(1);
        RecruitmentControllerParams {
            recruitment: self.recruitment.clone(),
            controller: self.controller.clone(),
            reference: self.reference.clone(),
            control_period: self.control_period,
            control_options: self.control_options,
            threshold_pressure: match self.bundle.supply.model {
                SupplyModel::LoadSensing { .. } => {
                    ThresholdPressure::Fixed(self.bundle.supply.pressure)
                }
                _ => ThresholdPressure::Measured,
            },
            fibers_per_unit: (self.bundle.units * self.bundle.fibers_per_unit) / n_units,
        }
    }
}
