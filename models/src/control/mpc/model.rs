//! The model the MPC owns: the reduced arm of Eq 3.2 with the bundle's force
//! law (Eq 2.13-2.15), the fibers' fill volumes (Eq 1.11, 2.7), the valve's orifice flow
//! (Eq 3.4-3.6) and the fill lag of a buckled unit (sec 2.6.1).
//!
//! It is the controller's, not the plant's: the plant (`crate::system`) integrates the
//! oil's and hoses' compliance, the spool, every fiber's buckling, the arm's inertia and
//! stops; this model keeps what decides a recruitment plan and nothing the controller
//! could not know from its datasheets and its load estimate:
//!
//! - *Taut units are flow-driven.* With stiff oil a taut unit's volume is `k V(eps)`, so
//!   the stroke rate is the pooled taut units' valve flow over their volume slope:
//!   `x' = Q / (n_f dV/dx)`, `dV/dx = (dV/d eps) / l0` (Eq 3.3, the feedforward's model).
//! - *Their pressure is what holds the load.* `P_req` solves `n_f T(P, eps) = F_req`
//!   with `F_req = (J theta'' + (m g L + tau_arm) cos theta) / (R cos theta)` (Eq 3.2 and
//!   the arm's torque balance); `T` is the bundle's force law at the strain rate of the
//!   motion (the contraction branch while shortening, the branches' mean at rest).
//! - *The valve meters that pressure.* Into a unit `Q = c_v s sqrt(P_S - P)`, out of it
//!   `Q = c_v s sqrt(P)` (Eq 3.4, orifice law of the critically centred spool `s`, V);
//!   the spool follows its command with the valve's first-order lag (10 Hz). Where
//!   `P_req >= P_S` the level cannot lift: its flow gain in is zero.
//! - *A recruited, buckled unit fills first.* Its fibers sit at full length (`V(0)`
//!   each) and pull only once it holds `k V(eps)`: the fill deficit `k (V(eps) - V(0))`
//!   enters at the rail's pressure drop with the spool opening from the vent command.
//!
//! Layer 2 (`control`): uses `physics` for the geometry and force law only.

use serde::{Deserialize, Serialize};

use crate::error::{self, Result};
use crate::physics::force::MuscleForceModel;
use crate::physics::geometry::MuscleGeometry;

/// Pressures above this multiple of the supply are not searched for `P_req` (the level
/// is then saturated).
const P_REQ_SEARCH_FACTOR: f64 = 4.0;

/// The MPC's own model of bundle, valve and arm (module docs). Every value is the
/// controller's knowledge or estimate; none is read from the plant at run time.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MpcModel {
    /// Geometry of every fiber (Eq 1.8-1.12).
    pub geometry: MuscleGeometry,
    /// Force law of every fiber (Eq 2.13-2.14, both branches).
    pub force: MuscleForceModel,
    /// Strain-rate scale of the branch blend, 1/s (the fibers' `rate_scale`).
    pub rate_scale: f64,
    /// Motor units `N` (one valve each).
    pub units: usize,
    /// Fibers per motor unit `k`.
    pub fibers_per_unit: usize,
    /// Valve orifice coefficient `c_v`, m^3/s / V / sqrt(Pa) (Eq 3.4).
    pub flow_coefficient: f64,
    /// Spool time constant `1 / (2 pi f_v)`, s (10 Hz valve: 15.9 ms).
    pub valve_time_constant: f64,
    /// Lever arm `R` of Eq 3.2, m.
    pub lever_arm: f64,
    /// Full-length angle `theta_0` of Eq 3.2, rad.
    pub theta0: f64,
    /// Estimated load mass `m`, kg (a 10 % error is one of the studies).
    pub load_mass: f64,
    /// Distance `L` of the load from the elbow, m.
    pub load_distance: f64,
    /// Estimated moment of inertia about the joint, kg m^2.
    pub inertia: f64,
    /// Estimated gravity torque of the arm itself at the horizontal, N m (0: unknown).
    pub arm_weight_torque: f64,
    /// Gravitational acceleration, m/s^2.
    pub gravity: f64,
}

impl MpcModel {
    /// Checks every entry; errors name it (`mpc.model.<entry>`).
    pub fn validate(&self) -> Result<()> {
        self.geometry.validate()?;
        error::positive("mpc.model.rate_scale", self.rate_scale)?;
        if self.units == 0 {
            return Err(error::out_of_range("mpc.model.units", 0.0, "must be >= 1"));
        }
        if self.fibers_per_unit == 0 {
            return Err(error::out_of_range(
                "mpc.model.fibers_per_unit",
                0.0,
                "must be >= 1",
            ));
        }
        error::positive("mpc.model.flow_coefficient", self.flow_coefficient)?;
        error::positive("mpc.model.valve_time_constant", self.valve_time_constant)?;
        error::positive("mpc.model.lever_arm", self.lever_arm)?;
        error::finite("mpc.model.theta0", self.theta0)?;
        error::positive("mpc.model.load_mass", self.load_mass)?;
        error::positive("mpc.model.load_distance", self.load_distance)?;
        error::non_negative("mpc.model.inertia", self.inertia)?;
        error::non_negative("mpc.model.arm_weight_torque", self.arm_weight_torque)?;
        error::positive("mpc.model.gravity", self.gravity)?;
        Ok(())
    }

    /// Stroke `x = R (sin theta - sin theta_0)`, m (Eq 3.2).
    pub fn stroke(&self, theta: f64) -> f64 {
        self.lever_arm * (theta.sin() - self.theta0.sin())
    }

    /// Stroke rate `R cos(theta) theta'`, m/s.
    pub fn stroke_rate(&self, theta: f64, theta_dot: f64) -> f64 {
        self.lever_arm * theta.cos() * theta_dot
    }

    /// Fiber strain at stroke `x`: `x / l0`.
    pub fn strain(&self, x: f64) -> f64 {
        x / self.geometry.l0
    }

    /// Tendon tension that balances the estimated load and arm at angle `theta` with
    /// angular acceleration `theta_ddot`, N (module docs).
    pub fn required_tension(&self, theta: f64, theta_ddot: f64) -> f64 {
        let c = theta.cos().max(1e-3);
        let gravity =
            (self.load_mass * self.gravity * self.load_distance + self.arm_weight_torque) * c;
        ((self.inertia * theta_ddot + gravity) / (self.lever_arm * c)).max(0.0)
    }

    /// Tension of `n_fibers` taut fibers at pressure `p` (Pa), stroke `x` (m) and stroke
    /// rate `x_dot` (m/s), N (Eq 2.15 with the force law's branch blend).
    pub fn tension(&self, n_fibers: usize, p: f64, x: f64, x_dot: f64) -> f64 {
        let l0 = self.geometry.l0;
        n_fibers as f64
            * self
                .force
                .tension_at_rate(&self.geometry, p, x / l0, x_dot / l0, self.rate_scale)
    }

    /// Pressure at which `n_fibers` taut fibers hold `tension` (N) at stroke `x` moving at
    /// `x_dot`, Pa; `f64::INFINITY` if no pressure up to 4 `p_s` does (the level is
    /// saturated). Bisection to 1e-6 of `p_s`.
    pub fn required_pressure(
        &self,
        n_fibers: usize,
        tension: f64,
        x: f64,
        x_dot: f64,
        p_s: f64,
    ) -> f64 {
        if tension <= 0.0 {
            return 0.0;
        }
        let hi_max = P_REQ_SEARCH_FACTOR * p_s.max(1.0);
        if self.tension(n_fibers, hi_max, x, x_dot) < tension {
            return f64::INFINITY;
        }
        let (mut lo, mut hi) = (0.0, hi_max);
        while hi - lo > 1e-6 * p_s.max(1.0) {
            let mid = 0.5 * (lo + hi);
            if self.tension(n_fibers, mid, x, x_dot) >= tension {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        hi
    }

    /// Volume slope of one fiber with stroke, `dV/dx = (dV/d eps) / l0`, m^2 (Eq 3.3).
    pub fn volume_slope(&self, x: f64) -> f64 {
        let g = &self.geometry;
        (g.dvolume_dstrain(self.strain(x)) / g.l0).max(1e-9)
    }

    /// Oil a buckled unit at full length needs before its fibers are taut at stroke
    /// `x`: `k (V(x / l0) - V(0))`, m^3 (Eq 1.11, 2.8).
    pub fn fill_deficit(&self, x: f64) -> f64 {
        let g = &self.geometry;
        self.fibers_per_unit as f64
            * (g.volume(self.strain(x).max(0.0)) - g.initial_volume()).max(0.0)
    }

    /// Flow gain into a unit at pressure `p` from a rail at `p_s`, `c_v sqrt(P_S - P)`,
    /// m^3/s/V (Eq 3.4); 0 where `p >= p_s`.
    pub fn gain_in(&self, p: f64, p_s: f64) -> f64 {
        self.flow_coefficient * (p_s - p).max(0.0).sqrt()
    }

    /// Flow gain out of a unit at pressure `p` to the tank, `c_v sqrt(P)`, m^3/s/V
    /// (Eq 3.4).
    pub fn gain_out(&self, p: f64) -> f64 {
        if p.is_finite() {
            self.flow_coefficient * p.max(0.0).sqrt()
        } else {
            0.0
        }
    }

    /// Spool after `dt` s under command `u` from `s0` (first-order lag), V.
    pub fn spool_after(&self, s0: f64, u: f64, dt: f64) -> f64 {
        u + (s0 - u) * (-dt / self.valve_time_constant).exp()
    }

    /// Time a unit whose spool is at `s0` (V) takes to take in `deficit` (m^3) with the
    /// command `u` (V) from a rail at `p_s` (Pa) at low pressure, s (integrated in 1 ms
    /// steps; `f64::INFINITY` beyond `t_max`).
    pub fn fill_time(&self, deficit: f64, s0: f64, u: f64, p_s: f64, t_max: f64) -> f64 {
        if deficit <= 0.0 {
            return 0.0;
        }
        let g = self.gain_in(0.0, p_s);
        let dt = 1e-3;
        let decay = (-dt / self.valve_time_constant).exp();
        let (mut s, mut v, mut t) = (s0, 0.0, 0.0);
        while t < t_max {
            s = u + (s - u) * decay;
            v += g * s.max(0.0) * dt;
            t += dt;
            if v >= deficit {
                return t;
            }
        }
        f64::INFINITY
    }
}
