//! The integrator gain of one of the rig's loops (Eq 3.1-3.5): valve voltage -> arm
//! angle rate at an operating point, `K = K_q / (dV/dtheta)`. Below ~16 Hz the
//! simulated plant is this integrator (`studies::frequency_response`); the hardware gain
//! set scales each loop's ultimate gain by it ([`crate::rig::gains`]).

use crate::error::Result;
use crate::physics::arm::ArmParams;
use crate::physics::bundle::BundleParams;
use crate::physics::geometry::MuscleGeometry;

use super::recruitment_statics::RecruitmentLevelStatics;

/// Integrator gain of a loop's plant, rad/s per V: the valve's flow gain at the
/// operating pressure `p_op`, `K_q = c_v sqrt(P_S - P_op)` (Eq 3.4 per volt), over the
/// flow the `fibers` active fibers take per radian, `n dV/d(eps) R cos(theta) / l0`
/// (Eq 3.1-3.3), at arm angle `theta`. The pressure drop is kept at least 5 % of `P_S`
/// (a level at its capacity).
pub fn integrator_gain(
    geometry: &MuscleGeometry,
    fibers: usize,
    arm: &ArmParams,
    theta: f64,
    cv: f64,
    p_s: f64,
    p_op: f64,
) -> f64 {
    let eps = arm.stroke(theta) / geometry.l0;
    let dv_dtheta =
        fibers as f64 * geometry.dvolume_dstrain(eps) * arm.lever_arm * theta.cos() / geometry.l0;
    let dp = (p_s - p_op).max(0.05 * p_s);
    cv * dp.sqrt() / dv_dtheta
}

/// The integrator gain of `fibers` active fibers of `bundle` holding `arm` (its load and
/// its own weight) at `theta`: the holding pressure from the contraction branch's
/// statics (at most `P_S`), `bundle`'s valve and supply.
pub fn loop_integrator_gain(
    bundle: &BundleParams,
    arm: &ArmParams,
    fibers: usize,
    theta: f64,
) -> Result<f64> {
    let statics = RecruitmentLevelStatics::new(bundle.geometry, bundle.force.clone(), 1)?;
    let eps = arm.stroke(theta) / bundle.geometry.l0;
    let p_s = bundle.supply.pressure;
    let p_op = statics
        .pressure_to_hold(fibers, arm.holding_tension(), eps)?
        .map_or(p_s, |p| p.min(p_s));
    Ok(integrator_gain(
        &bundle.geometry,
        fibers,
        arm,
        theta,
        bundle.valve.cv,
        p_s,
        p_op,
    ))
}
