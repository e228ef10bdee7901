//! Statics of a recruitment level of identical fibers on the arm rig (Eq 2.15, 3.2).
//!
//! Recruitment level `i` of a bundle of motor units with `k` fibers each has `k i`
//! active fibers (the thesis: `k = 2`), all at the same pressure and strain, so
//! `F_RLi = k i F_fiber(P, eps)` (Eq 2.15); inactive fibers buckle out of the way and
//! carry nothing (sec 2.3.1). These helpers answer the questions sec 2.6.1 and 2.6.2
//! ask: what pressure holds a load at an angle, and which is the lowest level that
//! holds it below the upshift threshold.
//!
//! The rig lever is the quasi-static part of the arm only (the arm's dynamics belong to
//! `arm`): the bundle pulls along a vertical line at `R` from the elbow, so the stroke
//! is `x = R (sin th - sin th0)` (Eq 3.2) and the tension that balances a load `m` at
//! `L` and the arm's own moment `M_a` is `F = (m g L + M_a) / R` for every angle
//! (the rig's numbers, preset `arm_rig`; the load's part `m g L / R` is the thesis's 578 N
//! at 4.54 kg, sec 3.2).

use serde::{Deserialize, Serialize};

use crate::error::{self, ModelError, Result};
use crate::physics::arm::ArmParams;
use crate::physics::force::{ForceBranch, MuscleForceModel};
use crate::physics::geometry::MuscleGeometry;
use crate::units;

/// Quasi-static lever of the arm rig (Eq 3.2, 2.21).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RigLever {
    /// Lever arm `R` of the bundle's attachment from the elbow, m.
    pub lever_arm: f64,
    /// Arm angle `theta_0` at which the fibers are at full length, rad.
    pub theta0: f64,
    /// Distance `L` of the load from the elbow, m.
    pub load_arm: f64,
    /// The arm's own unbalanced moment `m_a g l_a` at the horizontal, N m (sec 2.6.2: the
    /// bundle lifts "the robot arm and load").
    #[serde(default)]
    pub arm_moment: f64,
}

impl RigLever {
    /// The thesis's rig from preset `arm_rig` ([`ArmParams::rig`]): `R` = 35.6 mm,
    /// `theta_0` = -40 deg, `L` = 0.46 m (derived from -25..+5 deg = 4.4..14.6 %
    /// strain, sec 2.6.1, and 578 N at 4.54 kg, sec 3.2) and the arm's own moment.
    pub fn thesis_arm() -> Result<Self> {
        Ok(Self::from_arm(&ArmParams::rig(0.0)?))
    }

    /// The lever of the reduced arm `arm` (its load mass is not used).
    pub fn from_arm(arm: &ArmParams) -> Self {
        Self {
            lever_arm: arm.lever_arm,
            theta0: arm.theta0,
            load_arm: arm.load_distance,
            arm_moment: arm.arm_moment(),
        }
    }

    /// The same lever with the arm's own moment `arm_moment` (N m).
    pub fn with_arm_moment(mut self, arm_moment: f64) -> Self {
        self.arm_moment = arm_moment;
        self
    }

    /// Checks `R > 0`, `L > 0`, finite `theta_0`, `M_a >= 0`.
    pub fn validate(&self) -> Result<()> {
        error::positive("lever.lever_arm", self.lever_arm)?;
        error::finite("lever.theta0", self.theta0)?;
        error::positive("lever.load_arm", self.load_arm)?;
        error::non_negative("lever.arm_moment", self.arm_moment)?;
        Ok(())
    }

    /// Stroke `x = R (sin theta - sin theta_0)`, m (Eq 3.2).
    pub fn stroke(&self, theta: f64) -> f64 {
        self.lever_arm * (theta.sin() - self.theta0.sin())
    }

    /// Strain of fibers of initial length `l0` at arm angle `theta`: `x / l0`.
    pub fn strain(&self, l0: f64, theta: f64) -> f64 {
        self.stroke(theta) / l0
    }

    /// Bundle tension that holds the arm with load mass `mass` (kg):
    /// `(m g L + M_a) / R`, N.
    pub fn tension_for_load(&self, mass: f64) -> f64 {
        self.load_tension(mass) + self.arm_moment / self.lever_arm
    }

    /// The load's part of the holding tension, `m g L / R`, N (578 N at 4.54 kg, sec 3.2;
    /// 1157 N at 9.07 kg, sec 2.6.1).
    pub fn load_tension(&self, mass: f64) -> f64 {
        mass * units::G * self.load_arm / self.lever_arm
    }

    /// Work done lifting against a constant tension `tension` from `theta1` to `theta2`:
    /// `F R (sin theta2 - sin theta1)`, J (Eq 2.21).
    pub fn work(&self, tension: f64, theta1: f64, theta2: f64) -> f64 {
        tension * self.lever_arm * (theta2.sin() - theta1.sin())
    }
}

/// A recruitment level of identical fibers: `fibers_per_unit * level` active fibers.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RecruitmentLevelStatics {
    /// Geometry of each fiber (effective initial braid angle).
    pub geometry: MuscleGeometry,
    /// Force model of each fiber.
    pub force: MuscleForceModel,
    /// Fibers per motor unit (2 in the thesis).
    pub fibers_per_unit: usize,
}

/// Pressures above this (Pa, 1000 bar) are never searched.
const P_SEARCH_MAX: f64 = 1.0e8;

impl RecruitmentLevelStatics {
    /// Builds and validates (`fibers_per_unit >= 1`, geometry valid).
    pub fn new(
        geometry: MuscleGeometry,
        force: MuscleForceModel,
        fibers_per_unit: usize,
    ) -> Result<Self> {
        geometry.validate()?;
        if fibers_per_unit == 0 {
            return Err(error::out_of_range("fibers_per_unit", 0.0, "must be >= 1"));
        }
        Ok(Self {
            geometry,
            force,
            fibers_per_unit,
        })
    }

    /// Number of active fibers at recruitment level `level`.
    pub fn active_fibers(&self, level: usize) -> usize {
        self.fibers_per_unit * level
    }

    /// Tension of recruitment level `level` at gauge pressure `p` (Pa) and strain `eps`
    /// on `branch`, N (Eq 2.15).
    pub fn tension(&self, level: usize, p: f64, eps: f64, branch: ForceBranch) -> f64 {
        self.active_fibers(level) as f64 * self.force.tension(&self.geometry, p, eps, branch)
    }

    /// Free strain of the level at pressure `p` on the contraction branch. It does not
    /// depend on the level: every active fiber reaches zero tension at the same strain
    /// (Fig 2.5, 2.6).
    pub fn free_strain(&self, p: f64) -> f64 {
        self.force.contraction.free_strain(&self.geometry, p)
    }

    /// Lowest gauge pressure (Pa) at which level `level` holds `tension` (N) at strain
    /// `eps` on the contraction branch (the branch on which the bundle lifts), or `None`
    /// if no pressure up to 1000 bar does (strain beyond the fiber's reach).
    pub fn pressure_to_hold(&self, level: usize, tension: f64, eps: f64) -> Result<Option<f64>> {
        error::non_negative("tension", tension)?;
        error::finite("eps", eps)?;
        if level == 0 {
            return Err(error::out_of_range("level", 0.0, "must be >= 1"));
        }
        let f = |p: f64| self.tension(level, p, eps, ForceBranch::Contraction) - tension;
        if tension == 0.0 {
            return Ok(Some(0.0));
        }
        // Bracket by doubling from 1 kPa; the tension grows with pressure for every
        // law in `force` (kappa_eps falls or stays, P multiplies).
        let mut hi = 1.0e3;
        while f(hi) < 0.0 {
            hi *= 2.0;
            if hi > P_SEARCH_MAX {
                return Ok(None);
            }
        }
        let mut lo = 0.0;
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if f(mid) >= 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
            if hi - lo < 1e-9 * hi {
                break;
            }
        }
        Ok(Some(hi))
    }

    /// Whether level `level` holds `tension` at strain `eps` at a pressure not above
    /// `p_limit` (e.g. the 90 % upshift threshold).
    pub fn holds(&self, level: usize, tension: f64, eps: f64, p_limit: f64) -> Result<bool> {
        error::non_negative("p_limit", p_limit)?;
        Ok(self
            .pressure_to_hold(level, tension, eps)?
            .is_some_and(|p| p <= p_limit))
    }

    /// Lowest recruitment level in `1..=max_level` that holds `tension` at strain `eps`
    /// below `p_threshold` (Eq 2.15 with the upshift threshold, sec 2.6.2); the top level
    /// may use up to `p_supply`. `None` if even the top level cannot.
    pub fn minimum_level(
        &self,
        max_level: usize,
        tension: f64,
        eps: f64,
        p_threshold: f64,
        p_supply: f64,
    ) -> Result<Option<usize>> {
        if max_level == 0 {
            return Err(error::out_of_range("max_level", 0.0, "must be >= 1"));
        }
        error::positive("p_supply", p_supply)?;
        if p_threshold > p_supply {
            return Err(ModelError::OutOfRange {
                name: "p_threshold".into(),
                value: p_threshold,
                reason: format!("must not exceed the supply pressure {p_supply} Pa"),
            });
        }
        for level in 1..=max_level {
            let limit = if level == max_level {
                p_supply
            } else {
                p_threshold
            };
            if self.holds(level, tension, eps, limit)? {
                return Ok(Some(level));
            }
        }
        Ok(None)
    }
}
