//! `controller.mpc.*`: the model-predictive controller that plans the recruitment
//! shifts (`controller.mode` 4, beyond the thesis) on the rig's MPC model of this bundle
//! and arm ([`hydromuscle_models::rig::mpc_model`]).

use hydromuscle_models::ModelError;
use hydromuscle_models::control::{ControllerParams, MpcParams};
use hydromuscle_models::error::{self, Result};
use hydromuscle_models::physics::arm::ArmParams;
use hydromuscle_models::physics::bundle::BundleParams;
use hydromuscle_models::rig::mpc_model::{MpcKnowledge, rig_mpc_model};
use serde::{Deserialize, Serialize};

use crate::bundle::params::{Access, FmuParams};
use crate::variables::{Variable, param};

/// The MPC's weights, horizon and knowledge (SI).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mpc {
    /// Energy weight, rad^2 s / J.
    pub energy_weight: f64,
    /// Cost of one shift, rad^2 s.
    pub shift_weight: f64,
    /// Prediction horizon, s.
    pub horizon: f64,
    /// Steps over the horizon.
    pub steps: i32,
    /// Re-plan period, s.
    pub period: f64,
    /// Inner 1 kHz loop on the angle's deviation from the plan, V/rad.
    pub inner_gain: f64,
    /// The controller's load estimate over `arm.load_mass` (1: exact).
    pub load_factor: f64,
    /// Whether the controller's model knows the arm's own weight (the arm parameters'
    /// `m_a g l_a`; off: 0 N m, the disturbance estimate absorbs it).
    pub arm_weight_known: bool,
}

impl Default for Mpc {
    /// The models' MPC on the rig's model of the silicone bundle and the 4.54 kg arm,
    /// knowing the load and the arm's weight.
    fn default() -> Self {
        let b = BundleParams::silicone_bundle();
        let arm = ArmParams::rig(4.54).expect("compiled-in arm preset is valid (tested)");
        let m = MpcParams::with_model(
            rig_mpc_model(&b, &arm, &MpcKnowledge::default())
                .expect("compiled-in bundle and arm presets give a valid MPC model (tested)"),
        );
        Self {
            energy_weight: m.energy_weight,
            shift_weight: m.shift_weight,
            horizon: m.horizon,
            steps: m.steps as i32,
            period: m.period,
            inner_gain: m.inner_gain,
            load_factor: 1.0,
            arm_weight_known: true,
        }
    }
}

/// `e` naming the `controller.mpc.*` parameter (the models name it `mpc.*`).
fn named(e: ModelError) -> ModelError {
    match e {
        ModelError::OutOfRange {
            name,
            value,
            reason,
        } => ModelError::OutOfRange {
            name: format!("controller.{name}"),
            value,
            reason,
        },
        ModelError::NotFinite { name, value } => ModelError::NotFinite {
            name: format!("controller.{name}"),
            value,
        },
        e => e,
    }
}

impl FmuParams {
    /// The MPC (mode 4) on the controller's model of this bundle and arm
    /// (`rig::mpc_model::rig_mpc_model`, the load times `controller.mpc.load_factor`,
    /// the arm's weight where `controller.mpc.arm_weight_known`); errors name the
    /// `controller.mpc.*` parameter.
    pub(crate) fn mpc_controller(&self) -> Result<ControllerParams> {
        let p = &self.mpc;
        let model = rig_mpc_model(
            &self.bundle()?,
            &self.arm.build()?,
            &MpcKnowledge {
                load_factor: p.load_factor,
                arm_weight_known: p.arm_weight_known,
            },
        )
        .map_err(named)?;
        let mut m = MpcParams::with_model(model);
        m.energy_weight = p.energy_weight;
        m.shift_weight = p.shift_weight;
        m.horizon = p.horizon;
        if p.steps < 0 {
            return Err(error::out_of_range(
                "controller.mpc.steps",
                p.steps as f64,
                "must lie in 2..=40",
            ));
        }
        m.steps = p.steps as usize;
        m.shift_candidates = m.shift_candidates.min(m.steps.max(1));
        m.period = p.period;
        m.inner_gain = p.inner_gain;
        m.validate().map_err(named)?;
        Ok(ControllerParams::Mpc(Box::new(m)))
    }
}

/// The rows of `controller.mpc.*`.
pub fn rows() -> Vec<Variable<Access>> {
    vec![
        param("controller.mpc.energy_weight", real!(mpc.energy_weight))
            .fixed()
            .unit("rad2.s/J")
            .min(0.0)
            .max(1.0)
            .description("MPC: weight of the fluid energy from the rail against the squared angle error (1e-5: 1 J weighs as a 1 deg error held 33 ms)"),
        param("controller.mpc.shift_weight", real!(mpc.shift_weight))
            .fixed()
            .unit("rad2.s")
            .min(0.0)
            .max(1.0)
            .description("MPC: cost of one recruitment shift (3e-4: a 1 deg error held 1 s)"),
        param("controller.mpc.horizon", real!(mpc.horizon))
            .fixed()
            .unit("s")
            .range(0.02, 5.0)
            .description("MPC: prediction horizon"),
        param("controller.mpc.steps", int!(mpc.steps))
            .fixed()
            .integer()
            .range(2.0, 40.0)
            .description("MPC: steps over the horizon"),
        param("controller.mpc.period", real!(mpc.period))
            .fixed()
            .unit("s")
            .range(1e-4, 0.1)
            .description("MPC: re-plan period (at most one horizon step; the valve commands are refreshed every controller.period by the inner loop)"),
        param("controller.mpc.inner_gain", real!(mpc.inner_gain))
            .fixed()
            .unit("V/rad")
            .min(0.0)
            .max(1e4)
            .description("MPC: inner loop on the angle's deviation from the plan, every controller.period"),
        param("controller.mpc.load_factor", real!(mpc.load_factor))
            .fixed()
            .unit("1")
            .range(0.1, 10.0)
            .description("MPC: the controller's load estimate over arm.load_mass (1 exact; 1.1 a 10 % overestimate)"),
        param("controller.mpc.arm_weight_known", flag!(mpc.arm_weight_known))
            .fixed()
            .boolean()
            .description("MPC: the controller's model knows the arm's own unbalanced moment (arm.arm_mass g arm.arm_com_distance); off: it takes 0 N m and its disturbance estimate absorbs the weight"),
    ]
}
