//! Quasi-static efficiency of variable recruitment versus a single equivalent muscle
//! (SEM): the model study of sec 2.4.3 (Fig 2.10, Eq 2.16-2.18) and the simple model of
//! sec 2.6.2 (Eq 2.21 with Eq 2.18 and 2.9, Fig 2.16).
//!
//! Efficiency is mechanical work over fluid energy drawn from the high-pressure rail at
//! the supply pressure, `eta = W / (P_S dV_RL,max)` (Eq 2.16, 2.18): the valves throttle
//! the rail down to the muscle pressure, so every unit of volume delivered costs `P_S`.
//! The recruitment level used is the lowest one that holds the load over the whole lift
//! below the upshift threshold (the top level may use the full supply); the SEM always
//! uses every fiber (`i = n`).
//!
//! Volume basis: Eq 2.18 takes the volume delivered from full length (`eps = 0`) to the
//! target strain; for a lift that starts at `eps_start > 0` (the arm's -25 deg), the
//! volume counted here is the one delivered over the lift, `dV(eps_end) - dV(eps_start)`,
//! which is what a cyclic lift between the two angles draws from the rail. For lifts
//! from full length both are the same.

use serde::{Deserialize, Serialize};

use crate::error::{self, Result};
use crate::units;

use crate::rig::recruitment_statics::{RecruitmentLevelStatics, RigLever};

/// How the bundle is actuated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Actuation {
    /// Orderly recruitment: the lowest level that holds the load.
    VariableRecruitment,
    /// Single equivalent muscle: every fiber active, throttling only.
    SingleEquivalentMuscle,
}

/// Result of one quasi-static lift.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LiftEfficiency {
    /// Recruitment level used (number of active motor units).
    pub level: usize,
    /// Gauge pressure that holds the load at the end of the lift, Pa.
    pub pressure: f64,
    /// Mechanical work output, J (Eq 2.17 or 2.21).
    pub work: f64,
    /// Fluid energy from the rail, J (Eq 2.18).
    pub fluid_energy: f64,
    /// `work / fluid_energy`, dimensionless (Eq 2.16 without the factor 100).
    pub efficiency: f64,
}

/// The quasi-static recruitment study of one bundle.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RecruitmentStudy {
    /// Statics of each recruitment level.
    pub statics: RecruitmentLevelStatics,
    /// Number of recruitment levels `n` (motor units).
    pub levels: usize,
    /// Supply pressure `P_S`, Pa.
    pub p_supply: f64,
    /// Upshift threshold as a fraction of `P_S`: 1.0 in the model study of Fig 2.10
    /// ("thresholds occur when the pressure ... reaches this pressure"), 0.9 in sec 2.6.2.
    pub threshold_fraction: f64,
}

impl RecruitmentStudy {
    /// Builds and validates (`levels >= 1`, `P_S > 0`, threshold in `(0, 1]`).
    pub fn new(
        statics: RecruitmentLevelStatics,
        levels: usize,
        p_supply: f64,
        threshold_fraction: f64,
    ) -> Result<Self> {
        if levels == 0 {
            return Err(error::out_of_range("levels", 0.0, "must be >= 1"));
        }
        error::positive("p_supply", p_supply)?;
        error::in_closed_range(
            "threshold_fraction",
            threshold_fraction,
            f64::MIN_POSITIVE,
            1.0,
            "must lie in (0, 1]",
        )?;
        Ok(Self {
            statics,
            levels,
            p_supply,
            threshold_fraction,
        })
    }

    /// Upshift threshold pressure, Pa.
    pub fn threshold(&self) -> f64 {
        self.threshold_fraction * self.p_supply
    }

    /// Volume delivered to `level` over a lift from `eps_start` to `eps_end`, m^3
    /// (Eq 2.9 differenced).
    pub fn delivered_volume(&self, level: usize, eps_start: f64, eps_end: f64) -> f64 {
        let n = self.statics.active_fibers(level) as f64;
        let g = &self.statics.geometry;
        n * (g.volume(eps_end) - g.volume(eps_start))
    }

    /// Level used for `tension` (N) held up to `eps_end` by `actuation`, or `None` if
    /// even the full bundle cannot hold it at `P_S`.
    pub fn level_for(
        &self,
        tension: f64,
        eps_end: f64,
        actuation: Actuation,
    ) -> Result<Option<usize>> {
        match actuation {
            Actuation::VariableRecruitment => self.statics.minimum_level(
                self.levels,
                tension,
                eps_end,
                self.threshold(),
                self.p_supply,
            ),
            Actuation::SingleEquivalentMuscle => Ok(self
                .statics
                .holds(self.levels, tension, eps_end, self.p_supply)?
                .then_some(self.levels)),
        }
    }

    /// Efficiency of lifting against `tension` (N) from `eps_start` to `eps_end` with
    /// mechanical output `work` (J) at a fixed recruitment level `level` (the dotted
    /// lines of Fig 2.10), or `None` if that level cannot hold the load below
    /// `P_S` (the top level) or the threshold (lower levels).
    pub fn lift_at_level(
        &self,
        level: usize,
        tension: f64,
        eps_start: f64,
        eps_end: f64,
        work: f64,
    ) -> Result<Option<LiftEfficiency>> {
        self.check_lift(eps_start, eps_end)?;
        if level == 0 || level > self.levels {
            return Err(error::out_of_range(
                "level",
                level as f64,
                &format!("must lie in 1..={}", self.levels),
            ));
        }
        let Some(pressure) = self.statics.pressure_to_hold(level, tension, eps_end)? else {
            return Ok(None);
        };
        if pressure > self.p_supply {
            return Ok(None);
        }
        let fluid_energy = self.p_supply * self.delivered_volume(level, eps_start, eps_end);
        Ok(Some(LiftEfficiency {
            level,
            pressure,
            work,
            fluid_energy,
            efficiency: work / fluid_energy,
        }))
    }

    fn check_lift(&self, eps_start: f64, eps_end: f64) -> Result<()> {
        error::non_negative("eps_start", eps_start)?;
        error::finite("eps_end", eps_end)?;
        if eps_end <= eps_start {
            return Err(error::out_of_range(
                "eps_end",
                eps_end,
                "must exceed eps_start (a lift contracts the bundle)",
            ));
        }
        if eps_end >= self.statics.geometry.max_strain() {
            return Err(error::out_of_range(
                "eps_end",
                eps_end,
                "must be below the ideal maximum strain",
            ));
        }
        Ok(())
    }

    /// Lift with the level chosen by `actuation`; `None` if the bundle cannot.
    pub fn lift(
        &self,
        tension: f64,
        eps_start: f64,
        eps_end: f64,
        work: f64,
        actuation: Actuation,
    ) -> Result<Option<LiftEfficiency>> {
        self.check_lift(eps_start, eps_end)?;
        match self.level_for(tension, eps_end, actuation)? {
            Some(level) => self.lift_at_level(level, tension, eps_start, eps_end, work),
            None => Ok(None),
        }
    }

    /// Bundle hanging vertically lifting mass `mass` (kg) from `eps_start` to `eps_end`:
    /// `F = m g`, `W = F l0 (eps_end - eps_start)` (Eq 2.17; Fig 2.10).
    pub fn vertical_lift(
        &self,
        mass: f64,
        eps_start: f64,
        eps_end: f64,
        actuation: Actuation,
    ) -> Result<Option<LiftEfficiency>> {
        error::non_negative("mass", mass)?;
        let f = mass * units::G;
        let w = f * self.statics.geometry.l0 * (eps_end - eps_start);
        self.lift(f, eps_start, eps_end, w, actuation)
    }

    /// Arm rig lifting mass `mass` (kg) from `theta1` to `theta2` (rad): `F = m g L / R`,
    /// `W = F R (sin theta2 - sin theta1)` (Eq 2.21, sec 2.6.2).
    pub fn arm_lift(
        &self,
        lever: &RigLever,
        mass: f64,
        theta1: f64,
        theta2: f64,
        actuation: Actuation,
    ) -> Result<Option<LiftEfficiency>> {
        lever.validate()?;
        error::non_negative("mass", mass)?;
        let l0 = self.statics.geometry.l0;
        let f = lever.tension_for_load(mass);
        let w = lever.work(f, theta1, theta2);
        self.lift(
            f,
            lever.strain(l0, theta1),
            lever.strain(l0, theta2),
            w,
            actuation,
        )
    }

    /// Volume a cyclic variable-recruitment lift against `tension` (N) between
    /// `eps_start` and `eps_end` spends each cycle refilling the motor units it releases,
    /// m^3: the units active at the top of the stroke (the level of [`Self::lift`]) but
    /// not needed at the bottom (the lowest level that holds the tension at `eps_start`
    /// below the threshold) are vented on the way down and refilled from their vented
    /// (slack, full-length) volume every cycle, `(i_top - i_bottom) n_unit (V(eps_start) -
    /// V(0))` (Eq 2.9). Eq 2.18 counts only the top level's volume change over the
    /// stroke, so the thesis's simple model leaves this out; 0 where the lift keeps one
    /// level over the whole stroke (and for a lift no level can make).
    pub fn cycle_refill_volume(&self, tension: f64, eps_start: f64, eps_end: f64) -> Result<f64> {
        self.check_lift(eps_start, eps_end)?;
        let Some(top) = self.level_for(tension, eps_end, Actuation::VariableRecruitment)? else {
            return Ok(0.0);
        };
        let bottom = self
            .statics
            .minimum_level(top, tension, eps_start, self.threshold(), self.p_supply)?
            .unwrap_or(top);
        let g = &self.statics.geometry;
        let per_unit = self.statics.active_fibers(1) as f64;
        Ok((top - bottom) as f64 * per_unit * (g.volume(eps_start) - g.volume(0.0)))
    }

    /// The thesis's simple model of a cyclic arm lift (Eq 2.21, 2.18, 2.9, as
    /// [`Self::arm_lift`] with variable recruitment) with the refill of the released
    /// units added to the fluid energy: `eta = W / (P_S (dV_RL,max + V_refill))`
    /// ([`Self::cycle_refill_volume`]). `None` if the bundle cannot lift the load.
    pub fn arm_cycle_with_refill(
        &self,
        lever: &RigLever,
        mass: f64,
        theta1: f64,
        theta2: f64,
    ) -> Result<Option<LiftEfficiency>> {
        let Some(mut lift) =
            self.arm_lift(lever, mass, theta1, theta2, Actuation::VariableRecruitment)?
        else {
            return Ok(None);
        };
        let l0 = self.statics.geometry.l0;
        let refill = self.cycle_refill_volume(
            lever.tension_for_load(mass),
            lever.strain(l0, theta1),
            lever.strain(l0, theta2),
        )?;
        lift.fluid_energy += self.p_supply * refill;
        lift.efficiency = lift.work / lift.fluid_energy;
        Ok(Some(lift))
    }

    /// Fig 2.10 (a): efficiency versus load `masses` (kg) lifted from 0 to `eps_end`.
    pub fn efficiency_vs_load(
        &self,
        masses: &[f64],
        eps_end: f64,
        actuation: Actuation,
    ) -> Result<Vec<Option<LiftEfficiency>>> {
        error::finite_slice("masses", masses, masses.len())?;
        masses
            .iter()
            .map(|&m| self.vertical_lift(m, 0.0, eps_end, actuation))
            .collect()
    }

    /// Fig 2.10 (b): efficiency versus target strain `strains` lifting mass `mass` (kg)
    /// from full length.
    pub fn efficiency_vs_strain(
        &self,
        mass: f64,
        strains: &[f64],
        actuation: Actuation,
    ) -> Result<Vec<Option<LiftEfficiency>>> {
        error::finite_slice("strains", strains, strains.len())?;
        strains
            .iter()
            .map(|&e| self.vertical_lift(mass, 0.0, e, actuation))
            .collect()
    }
}
