//! Orderly recruitment state machine (sec 2.5.3-2.5.4, Fig 2.14, Table 2.1).
//!
//! Recruitment level `i` (RL`i`, 1-based) activates motor units `1..=i`; the others
//! vent to the reservoir (Table 2.1: commanded -5 V). The machine starts in RL1. The
//! *effective level pressure* is the mean of the active units' measured pressures. It
//! shifts up from RL`i` when that pressure reaches the upshift threshold (90 % of the
//! supply pressure `P_S` in the thesis), and down from RL`i` when it falls to the
//! downshift threshold, chosen so that the ideal pressure after the shift is 80 % of
//! `P_S`: with tension proportional to the number of active fibers times pressure, the
//! pressure in RL`i-1` after the shift is `P i/(i-1)`, so the threshold is
//! `0.8 (i-1)/i P_S` (40 % for RL2 -> RL1 and 53.3 % for RL3 -> RL2, as in the thesis).
//! The gap between the post-upshift pressure (`0.9 i/(i+1) P_S`) and the downshift
//! threshold of the new level is the hysteresis that prevents chatter.
//!
//! The single equivalent muscle (SEM, sec 2.5.2) has one level with every unit active.
//!
//! Fidelity and what the thresholds see (traced with `examples/shift_trace.rs`). The
//! machine is the thesis's, checked against sec 2.2.4, 2.5.3-2.5.4 and Table 2.1: the
//! effective pressure is the mean of the active units' measured pressures, a unit just
//! recruited counting at its (near zero) pressure (sec 2.2.4: "the effective average
//! recruitment level pressure changes from 100 % to 50 %"); the thresholds are fractions
//! of the measured supply pressure; a derecruited unit's valve is commanded -5 V (vent
//! to tank); the level's PI gains apply in the same sample; one level per sample. On the
//! lift the simulated plant crosses these thresholds with millisecond transients the
//! thesis's rig did not show, which is why the thesis's machine shifts tens of times per
//! cycle here instead of twice (Table 2.2, Fig 2.15b):
//! 1. *Post-upshift dip*: after RL1 -> RL2 the new unit is empty and its spool still
//!    travels from -5 V (10 Hz valve: ~50 ms to open), the RL2 gains are half the RL1
//!    gains, so unit 1, alone pulling the rising arm (21 deg/s), falls from 0.90 to
//!    0.80 `P_S` in 24 ms and the mean `(P_1 + 0)/2` meets the 40 % downshift threshold:
//!    after an upshift the thesis's band is only 45 % - 40 %.
//! 2. *Catch-up surge*: when the filled unit's fibers go taut, the valves wide open (the
//!    arm stalled at RL1's capacity during the fill), its pressure reaches the rail in
//!    ~3 ms (hose and oil compliance ~0.02 mL/bar per unit), the RL2 mean passes 90 %
//!    before the arm has accelerated, and RL3 is recruited at 4.54 kg.
//! 3. *Bounce*: with the valves near null the arm on the oil spring is barely damped;
//!    after an overshoot the units vent to ~0, the arm falls freely and is caught at
//!    1.3-3.6 `P_S` (units back-driven above the rail), crossing the upshift threshold
//!    on the way down. Fixed-level runs show it too wherever the level is at its
//!    capacity (fixed RL1 at 4.54 kg, RL2 at 6.80 kg, RL3 at 9.07 kg: `P_eff/P_S` from
//!    0.01 to 2.3-3.6), the SEM at 9.07 kg does not (0.49-1.01) until its hose volume is
//!    tripled (0.02-2.26): a property of the plant's compliance and damping and of the
//!    tuned gains, not of the state machine.
//!
//! Pre-filling (below) removes 1 and 2 (4.54 kg: 29/71/0 % against Table 2.2's
//! 27/73/0 %); 3 remains at 6.80 and 9.07 kg. Not the remedy either (tried): a 10-30 ms
//! pressure filter, one gain set for every level, more hose compliance (worse), arm
//! damping of 2-10 N m s/rad (4.54 kg near 27/71/2 %, 6.80/9.07 kg unchanged).
//!
//! Pre-filling (future direction 4: "pre-filling the next inactive motor unit just prior
//! to an upshift in recruitment level could mitigate the lag observed in Chapter 2"),
//! an option off by default: while the effective pressure of RL`i` is at or above
//! [`RecruitmentThresholds::prefill_threshold`] of `P_S`, the next unit (`i + 1`) is not
//! vented but filled to [`RecruitmentThresholds::prefill_pressure`] of `P_S` by a
//! proportional pressure loop on its valve ([`PREFILL_GAIN`]): a buckled unit takes oil
//! at low pressure until its fibers are taut, then its pressure rises to the pre-fill
//! pressure and the valve closes. Recruited, it pulls at once instead of filling first
//! (the upshift lag of sec 2.6.1). The pre-fill stops, and the unit vents again, when
//! the effective pressure falls [`PREFILL_RELEASE_BAND`] below the pre-fill threshold.
//! Its cost: the oil of a pre-filled unit that is not recruited is vented unused.

use serde::{Deserialize, Serialize};

use crate::error::{self, ModelError, Result};

/// Valve command that vents an inactive motor unit to the reservoir, V (Table 2.1).
pub const VENT_COMMAND: f64 = -5.0;

/// Upshift threshold of the thesis, fraction of `P_S` (sec 2.5.4).
pub const SEED_UPSHIFT_FRACTION: f64 = 0.9;

/// Ideal post-downshift pressure of the thesis, fraction of `P_S` (sec 2.5.4).
pub const SEED_POST_DOWNSHIFT_FRACTION: f64 = 0.8;

/// Proportional gain of the pre-fill pressure loop on the next unit's valve, V per unit
/// of pressure error relative to `P_S` (20 V: a buckled unit at 0 with a pre-fill
/// pressure of 15 % is filled at 3 V; the command is limited to the valve's +-10 V).
pub const PREFILL_GAIN: f64 = 20.0;

/// Hysteresis of the pre-fill: it stops when the effective pressure falls this fraction
/// of `P_S` below [`RecruitmentThresholds::prefill_threshold`].
pub const PREFILL_RELEASE_BAND: f64 = 0.1;

/// Pressure thresholds of an `n`-level orderly recruitment machine, as fractions of the
/// measured supply pressure.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RecruitmentThresholds {
    /// `upshift[k]`: shift RL`k+1` -> RL`k+2` when the effective pressure is `>=` this
    /// (length `n - 1`).
    pub upshift: Vec<f64>,
    /// `downshift[k]`: shift RL`k+2` -> RL`k+1` when the effective pressure is `<=` this
    /// (length `n - 1`).
    pub downshift: Vec<f64>,
    /// Minimum time between two shifts, s. The thesis uses none (0); a positive value is
    /// an optional extra guard against chatter.
    #[serde(default)]
    pub min_dwell: f64,
    /// Time constant of a first-order low-pass filter on the measured unit pressures the
    /// machine compares with the thresholds, s (0: unfiltered, as the thesis describes).
    /// Filtering keeps millisecond pressure spikes, e.g. a unit catching the falling arm,
    /// from triggering a shift.
    #[serde(default)]
    pub pressure_filter: f64,
    /// Pre-fill threshold, fraction of `P_S` (module docs; future direction 4): while
    /// the effective pressure is at or above it, the next unit is filled to
    /// [`Self::prefill_pressure`]. 0 (default): off, as in the thesis's experiments.
    #[serde(default)]
    pub prefill_threshold: f64,
    /// Pressure the pre-filled next unit is held at, fraction of `P_S` (used when
    /// [`Self::prefill_threshold`] > 0).
    #[serde(default = "default_prefill_pressure")]
    pub prefill_pressure: f64,
}

/// Default pre-fill pressure, fraction of `P_S`: enough to straighten a buckled unit's
/// fibers, small beside the load share it takes once recruited.
pub const DEFAULT_PREFILL_PRESSURE: f64 = 0.15;

fn default_prefill_pressure() -> f64 {
    DEFAULT_PREFILL_PRESSURE
}

impl RecruitmentThresholds {
    /// Thresholds by the thesis's rule for `n_levels` levels: upshift at
    /// `upshift_fraction` of `P_S`, downshift from RL`i` at
    /// `post_downshift_fraction (i-1)/i` of `P_S`.
    pub fn orderly(n_levels: usize, upshift_fraction: f64, post_downshift_fraction: f64) -> Self {
        let m = n_levels.saturating_sub(1);
        Self {
            upshift: vec![upshift_fraction; m],
            downshift: (2..=n_levels)
                .map(|i| post_downshift_fraction * (i - 1) as f64 / i as f64)
                .collect(),
            min_dwell: 0.0,
            pressure_filter: 0.0,
            prefill_threshold: 0.0,
            prefill_pressure: DEFAULT_PREFILL_PRESSURE,
        }
    }

    /// The same thresholds with pre-filling of the next unit from `threshold` of `P_S`
    /// (module docs).
    pub fn with_prefill(mut self, threshold: f64) -> Self {
        self.prefill_threshold = threshold;
        self
    }

    /// The thesis's thresholds (90 % up, 80 % post-downshift) for `n_levels` levels.
    pub fn thesis(n_levels: usize) -> Self {
        Self::orderly(
            n_levels,
            SEED_UPSHIFT_FRACTION,
            SEED_POST_DOWNSHIFT_FRACTION,
        )
    }

    /// Number of recruitment levels these thresholds serve.
    pub fn level_count(&self) -> usize {
        self.upshift.len() + 1
    }

    /// Checks lengths and ranges: every threshold in `(0, 1]`, and in each level the
    /// downshift threshold lies below the upshift threshold.
    pub fn validate(&self, n_levels: usize) -> Result<()> {
        let m = n_levels.saturating_sub(1);
        for (name, v) in [
            ("recruitment.upshift", &self.upshift),
            ("recruitment.downshift", &self.downshift),
        ] {
            error::finite_slice(name, v, m)?;
            for (k, &x) in v.iter().enumerate() {
                error::in_closed_range(
                    &format!("{name}[{k}]"),
                    x,
                    f64::MIN_POSITIVE,
                    1.0,
                    "must lie in (0, 1] (fraction of the supply pressure)",
                )?;
            }
        }
        // Level i (0-based k = i - 1) can shift down at downshift[k-1] and up at
        // upshift[k]: the interval must be open.
        for k in 1..m {
            if self.downshift[k - 1] >= self.upshift[k] {
                return Err(error::out_of_range(
                    &format!("recruitment.downshift[{}]", k - 1),
                    self.downshift[k - 1],
                    &format!(
                        "must lie below recruitment.upshift[{k}] = {} (no hysteresis band)",
                        self.upshift[k]
                    ),
                ));
            }
        }
        error::non_negative("recruitment.min_dwell", self.min_dwell)?;
        error::non_negative("recruitment.pressure_filter", self.pressure_filter)?;
        error::in_closed_range(
            "recruitment.prefill_threshold",
            self.prefill_threshold,
            0.0,
            1.0,
            "must lie in [0, 1] (fraction of the supply pressure; 0: no pre-fill)",
        )?;
        error::in_closed_range(
            "recruitment.prefill_pressure",
            self.prefill_pressure,
            0.0,
            1.0,
            "must lie in [0, 1] (fraction of the supply pressure)",
        )?;
        Ok(())
    }
}

/// How motor units are recruited.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "mode", rename_all = "snake_case")]
pub enum RecruitmentParams {
    /// Single equivalent muscle: one level, every motor unit always active (sec 2.5.2).
    Sem,
    /// Online orderly recruitment with hysteretic pressure thresholds (sec 2.5.4).
    Variable(RecruitmentThresholds),
    /// A fixed recruitment level (1-based): used to tune the gains of each level
    /// (sec 2.5.3) and to hold a level in experiments.
    Fixed {
        /// The level, `1..=n`.
        level: usize,
    },
}

impl RecruitmentParams {
    /// The thesis's variable recruitment for `n_levels` levels.
    pub fn thesis_variable(n_levels: usize) -> Self {
        Self::Variable(RecruitmentThresholds::thesis(n_levels))
    }

    /// Checks the parameters for a bundle of `n_units` motor units.
    pub fn validate(&self, n_units: usize) -> Result<()> {
        if n_units == 0 {
            return Err(error::out_of_range(
                "bundle.units",
                0.0,
                "needs at least one motor unit",
            ));
        }
        match self {
            Self::Sem => Ok(()),
            Self::Variable(t) => t.validate(n_units),
            Self::Fixed { level } => {
                if (1..=n_units).contains(level) {
                    Ok(())
                } else {
                    Err(error::out_of_range(
                        "recruitment.level",
                        *level as f64,
                        &format!("must lie in 1..={n_units}"),
                    ))
                }
            }
        }
    }
}

/// A change of recruitment level.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShiftEvent {
    /// Time of the controller sample that shifted, s.
    pub time: f64,
    /// Level before.
    pub from: usize,
    /// Level after.
    pub to: usize,
    /// Effective level pressure that triggered the shift, Pa.
    pub effective_pressure: f64,
    /// Supply pressure at the shift, Pa.
    pub supply_pressure: f64,
}

/// The state machine of Fig 2.14(a).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RecruitmentMachine {
    params: RecruitmentParams,
    n_units: usize,
    level: usize,
    /// Time of the latest shift (`None` before the first).
    last_shift: Option<f64>,
    /// Filtered unit pressures and the time of the latest update.
    filtered: Vec<f64>,
    last_update: Option<f64>,
    /// The next unit is being pre-filled.
    #[serde(default)]
    prefilling: bool,
}

impl RecruitmentMachine {
    /// A machine for `n_units` motor units in its startup state (RL1 for variable
    /// recruitment; all units for SEM).
    pub fn new(params: RecruitmentParams, n_units: usize) -> Result<Self> {
        params.validate(n_units)?;
        let level = match &params {
            RecruitmentParams::Sem => n_units,
            RecruitmentParams::Variable(_) => 1,
            RecruitmentParams::Fixed { level } => *level,
        };
        Ok(Self {
            params,
            n_units,
            level,
            last_shift: None,
            filtered: vec![0.0; n_units],
            last_update: None,
            prefilling: false,
        })
    }

    /// Parameters.
    pub fn params(&self) -> &RecruitmentParams {
        &self.params
    }

    /// Current recruitment level (number of active motor units), `1..=n`.
    pub fn level(&self) -> usize {
        self.level
    }

    /// Number of motor units served.
    pub fn unit_count(&self) -> usize {
        self.n_units
    }

    /// Checks a machine that came from outside (a saved state) against its parameters
    /// for `n_units` motor units: the level lies in `1..=n` (SEM: `n`; fixed: that level)
    /// and there is one filtered pressure per unit. Errors name the part.
    pub fn validate_state(&self, n_units: usize) -> Result<()> {
        self.params.validate(n_units)?;
        error::state_check(self.n_units == n_units, "recruitment.n_units", || {
            format!("{} units, the bundle has {n_units}", self.n_units)
        })?;
        let expected = match &self.params {
            RecruitmentParams::Sem => Some(n_units),
            RecruitmentParams::Fixed { level } => Some(*level),
            RecruitmentParams::Variable(_) => None,
        };
        error::state_check(
            (1..=n_units).contains(&self.level) && expected.is_none_or(|l| l == self.level),
            "recruitment.level",
            || match expected {
                Some(l) => format!("level {} must be {l} in this recruitment mode", self.level),
                None => format!("level {} must lie in 1..={n_units}", self.level),
            },
        )?;
        error::state_check(
            self.filtered.len() == n_units,
            "recruitment.filtered",
            || {
                format!(
                    "{} filtered pressures for {n_units} units",
                    self.filtered.len()
                )
            },
        )
    }

    /// Index of the gain set in a per-level gain table: `level - 1` for variable and
    /// fixed recruitment; 0 for SEM (one gain set).
    pub fn gain_index(&self) -> usize {
        match self.params {
            RecruitmentParams::Sem => 0,
            _ => self.level - 1,
        }
    }

    /// Effective level pressure: mean of the active units' pressures, Pa.
    pub fn effective_pressure(&self, unit_pressures: &[f64]) -> f64 {
        let n = self.level.min(unit_pressures.len()).max(1);
        unit_pressures[..n].iter().sum::<f64>() / n as f64
    }

    /// One controller sample at time `t`: updates the level from the measured unit
    /// pressures and supply pressure (Pa); returns the shift, if any (at most one level
    /// per sample).
    pub fn update(
        &mut self,
        t: f64,
        unit_pressures: &[f64],
        supply_pressure: f64,
    ) -> Result<Option<ShiftEvent>> {
        error::finite_slice("unit_pressures", unit_pressures, self.n_units)?;
        error::finite("supply_pressure", supply_pressure)?;
        let RecruitmentParams::Variable(th) = &self.params else {
            return Ok(None);
        };
        let a = match self.last_update {
            Some(t0) if th.pressure_filter > 0.0 => {
                1.0 - (-(t - t0).max(0.0) / th.pressure_filter).exp()
            }
            _ => 1.0,
        };
        for (f, &p) in self.filtered.iter_mut().zip(unit_pressures) {
            *f += a * (p - *f);
        }
        self.last_update = Some(t);
        let n = self.level;
        let p = self.filtered[..n].iter().sum::<f64>() / n as f64;
        if th.prefill_threshold > 0.0 && self.level < self.n_units {
            let on = th.prefill_threshold * supply_pressure;
            let off = (th.prefill_threshold - PREFILL_RELEASE_BAND) * supply_pressure;
            self.prefilling = p >= on || (self.prefilling && p > off);
        } else {
            self.prefilling = false;
        }
        if self.last_shift.is_some_and(|ls| t - ls < th.min_dwell) {
            return Ok(None);
        }
        let k = self.level - 1;
        let to = if self.level < self.n_units && p >= th.upshift[k] * supply_pressure {
            self.level + 1
        } else if self.level > 1 && p <= th.downshift[k - 1] * supply_pressure {
            self.level - 1
        } else {
            return Ok(None);
        };
        let ev = ShiftEvent {
            time: t,
            from: self.level,
            to,
            effective_pressure: p,
            supply_pressure,
        };
        self.level = to;
        self.last_shift = Some(t);
        // a new level starts without pre-fill until its own pressure asks for it
        self.prefilling = false;
        Ok(Some(ev))
    }

    /// Sets the level from a controller that plans the shifts itself (the MPC of
    /// `crate::control::mpc`): returns the shift, if the level changes. Errors name the
    /// level when it lies outside `1..=n`, or when the parameters fix the level (SEM,
    /// fixed recruitment) and it differs.
    pub fn command_level(
        &mut self,
        t: f64,
        level: usize,
        effective_pressure: f64,
        supply_pressure: f64,
    ) -> Result<Option<ShiftEvent>> {
        if !(1..=self.n_units).contains(&level) {
            return Err(error::out_of_range(
                "recruitment.level",
                level as f64,
                &format!("must lie in 1..={}", self.n_units),
            ));
        }
        if level == self.level {
            return Ok(None);
        }
        if !matches!(self.params, RecruitmentParams::Variable(_)) {
            return Err(error::out_of_range(
                "recruitment.level",
                level as f64,
                &format!("the recruitment holds level {} (not variable)", self.level),
            ));
        }
        let ev = ShiftEvent {
            time: t,
            from: self.level,
            to: level,
            effective_pressure,
            supply_pressure,
        };
        self.level = level;
        self.last_shift = Some(t);
        self.prefilling = false;
        Ok(Some(ev))
    }

    /// Levels a planning controller may choose: `1..=n` for variable recruitment, the
    /// held level otherwise.
    pub fn level_range(&self) -> (usize, usize) {
        match self.params {
            RecruitmentParams::Variable(_) => (1, self.n_units),
            _ => (self.level, self.level),
        }
    }

    /// Whether the next unit is being pre-filled (module docs).
    pub fn prefilling(&self) -> bool {
        self.prefilling
    }

    /// Valve commands of Table 2.1: the active units get the controller's voltage `u`,
    /// the inactive ones [`VENT_COMMAND`].
    pub fn valve_commands(&self, u: f64, out: &mut [f64]) -> Result<()> {
        if out.len() != self.n_units {
            return Err(ModelError::WrongLength {
                name: "valve_commands".to_string(),
                expected: self.n_units,
                got: out.len(),
            });
        }
        for (i, c) in out.iter_mut().enumerate() {
            *c = if i < self.level { u } else { VENT_COMMAND };
        }
        Ok(())
    }

    /// Valve commands with pre-filling: as [`Self::valve_commands`], except that while
    /// pre-filling the next unit's valve gets the pre-fill pressure loop
    /// `PREFILL_GAIN (p_prefill - P_next / P_S)`, limited to `[VENT_COMMAND, limit]`
    /// (`limit`: the valve's input range, V). Pressures in Pa.
    pub fn valve_commands_with_prefill(
        &self,
        u: f64,
        unit_pressures: &[f64],
        supply_pressure: f64,
        limit: f64,
        out: &mut [f64],
    ) -> Result<()> {
        self.valve_commands(u, out)?;
        if let (true, RecruitmentParams::Variable(th)) = (self.prefilling, &self.params) {
            error::finite_slice("unit_pressures", unit_pressures, self.n_units)?;
            let next = self.level;
            let rel = unit_pressures[next] / supply_pressure.max(f64::MIN_POSITIVE);
            out[next] = (PREFILL_GAIN * (th.prefill_pressure - rel)).clamp(VENT_COMMAND, limit);
        }
        Ok(())
    }
}
