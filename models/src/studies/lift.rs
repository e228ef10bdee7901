//! The chapter 2 arm lift as one call (sec 2.6.1-2.6.2, Table 2.2, Fig 2.16): the
//! built-in arm tracks the 1/4 Hz sine from -25 deg to +5 deg at the rig's supply
//! pressure; after the start-up ramp and one settling cycle, five steady cycles are
//! measured, as in the thesis ("once steady cyclic tracking ... was attained (usually after
//! about one to two full cycles), five full cycles were then saved").
//!
//! Measured: the total efficiency (Eq 2.16 with Eq 2.19 and 2.20: positive mechanical
//! work over the fluid energy taken from the high-pressure rail), the share of cycle
//! time in each recruitment level (Table 2.2), the number of shifts, the RMS tracking
//! error, and the phase lag of the arm's fundamental behind the reference's (sec 2.6.1:
//! "a phase lag of about 59 deg" for the SEM with PI control).
//!
//! The options select the future-work variants of the conclusions: more motor units
//! (direction 2: a bundle of `units` motor units of `fibers_per_unit` fibers), and the
//! supply (direction 5: e.g. [`crate::physics::supply::SupplyModel::LoadSensing`]). Pre-filling
//! (direction 4) is an option of the recruitment parameters
//! ([`crate::recruitment::RecruitmentThresholds::prefill_threshold`]).

use serde::{Deserialize, Serialize};

use crate::control::{ControllerParams, GainTable, PiGains, ReferenceSample};
use crate::error::{self, Result};
use crate::physics::bundle::BundleParams;
use crate::physics::supply::SupplyParams;
use crate::recruitment::RecruitmentParams;
use crate::system::{System, SystemParams};

use crate::rig::gains::{GainSet, chapter2_pi_with};
use crate::rig::system_presets::STARTUP_RAMP;

/// Options of a lift run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LiftOptions {
    /// Motor units and fibers per unit; `None`: the rig's bundle (3 units of 2 fibers;
    /// the SEM puts every fiber on one valve).
    pub layout: Option<(usize, usize)>,
    /// Supply; `None`: the rig's pump (827 kPa with the 10 % droop at peak flow).
    pub supply: Option<SupplyParams>,
    /// Gains for bundles the preset has no table for (other layouts): `Some(m)` gives
    /// every valve, at every level, the rig's tuned SEM gains at load `m` kg (one valve
    /// on the six fibers) scaled by the number of fibers that valve feeds over six, i.e.
    /// the same flow gain per fiber as the tuned SEM. `None`: the preset's gains for the
    /// load (per level for variable recruitment).
    pub gains_from_sem_at: Option<f64>,
    /// Which tuned gains (simulated tuning by default, or the hardware ultimate gain's;
    /// [`GainSet`]); applies to `gains_from_sem_at` too.
    #[serde(default)]
    pub gain_set: GainSet,
    /// Settling time before the measured cycles, s (default: the start-up ramp plus one
    /// cycle of the 1/4 Hz sine, 8 s).
    pub settle: f64,
    /// Number of measured cycles (default 5, as in sec 2.6.1).
    pub cycles: usize,
}

impl Default for LiftOptions {
    fn default() -> Self {
        Self {
            layout: None,
            supply: None,
            gains_from_sem_at: None,
            gain_set: GainSet::SimulatedTuning,
            settle: STARTUP_RAMP + LIFT_PERIOD,
            cycles: 5,
        }
    }
}

/// Period of the chapter 2 lift, s (1/4 Hz).
pub const LIFT_PERIOD: f64 = 4.0;

/// What one lift measured over its steady cycles.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LiftMetrics {
    /// Total efficiency `W_mech,out / E_fluid,in,S` (Eq 2.16, 2.19, 2.20), dimensionless.
    pub efficiency: f64,
    /// Positive mechanical work over the measured cycles (Eq 2.19), J.
    pub positive_work: f64,
    /// Fluid energy taken from the rail over the measured cycles (Eq 2.20), J.
    pub supply_energy: f64,
    /// Fraction of the measured time spent in each recruitment level (index `i - 1` for
    /// RL`i`; Table 2.2 in percent), one entry per motor unit.
    pub time_in_level: Vec<f64>,
    /// Recruitment shifts (up and down) during the measured cycles.
    pub shifts: usize,
    /// Upshifts during the measured cycles.
    pub upshifts: usize,
    /// RMS of reference minus measured angle, rad.
    pub rms_error: f64,
    /// Phase lag of the angle's fundamental behind the reference's, rad (positive: the
    /// arm lags).
    pub phase_lag: f64,
    /// Upshift lag (sec 2.6.1: the recruited unit "needs to fill up with oil before it
    /// begins contributing"): mean time from an upshift until every fiber of the
    /// recruited unit is taut, s; 0 when no upshift completed.
    pub upshift_lag: f64,
    /// Upshifts whose unit was derecruited again before its fibers were taut.
    pub unfinished_upshifts: usize,
    /// RMS tracking error over the [`POST_UPSHIFT_WINDOW`] after each upshift, rad (0
    /// without upshifts; overlapping windows count once).
    #[serde(default)]
    pub post_upshift_rms: f64,
    /// Median wall-clock time of the MPC's plan solves per MPC period, s (0 for the
    /// other controllers).
    #[serde(default)]
    pub solve_time_median: f64,
    /// Longest MPC plan solve, s (0 for the other controllers).
    #[serde(default)]
    pub solve_time_max: f64,
}

/// Window after an upshift over which [`LiftMetrics::post_upshift_rms`] is taken, s
/// (the MPC comparison's "the 0.5 s after each upshift").
pub const POST_UPSHIFT_WINDOW: f64 = 0.5;

impl LiftMetrics {
    /// Shifts per measured cycle.
    pub fn shifts_per_cycle(&self, cycles: usize) -> f64 {
        self.shifts as f64 / cycles.max(1) as f64
    }
}

/// Builds the lift's system parameters for `load_mass` (kg) with `recruitment` and the
/// options' layout and supply.
pub fn lift_params(
    load_mass: f64,
    recruitment: RecruitmentParams,
    options: &LiftOptions,
) -> Result<SystemParams> {
    let mut p = SystemParams::chapter2_lift_with_gains(load_mass, recruitment, options.gain_set)?;
    if let Some((units, k)) = options.layout {
        error::positive("lift.layout.units", units as f64)?;
        error::positive("lift.layout.fibers_per_unit", k as f64)?;
        p.bundle = match p.recruitment {
            RecruitmentParams::Sem => p.bundle.with_layout(1, units * k),
            _ => p.bundle.with_layout(units, k),
        };
    }
    if let Some(m) = options.gains_from_sem_at {
        let sem = chapter2_pi_with(m, &RecruitmentParams::Sem, options.gain_set)?;
        let g = *sem.lookup(0);
        let rig_fibers = BundleParams::try_silicone_bundle()?.fiber_count() as f64;
        let scale = p.bundle.fibers_per_unit as f64 / rig_fibers;
        p.controller = ControllerParams::Pi {
            gains: GainTable::uniform(PiGains {
                kp: g.kp * scale,
                ki: g.ki * scale,
            }),
        };
    }
    if let Some(s) = &options.supply {
        s.validate("lift.supply")?;
        p.bundle.supply = s.clone();
    }
    p.validate()?;
    Ok(p)
}

/// Runs one lift (module docs) and measures it.
pub fn run_lift(
    load_mass: f64,
    recruitment: RecruitmentParams,
    options: &LiftOptions,
) -> Result<LiftMetrics> {
    let p = lift_params(load_mass, recruitment, options)?;
    measure_lift(p, options)
}

/// Runs a lift with any system parameters (e.g. [`lift_params`] with other gains) and
/// measures it over the options' settle time and cycles (the layout and supply options
/// are not applied here).
pub fn measure_lift(p: SystemParams, options: &LiftOptions) -> Result<LiftMetrics> {
    error::non_negative("lift.settle", options.settle)?;
    if options.cycles == 0 {
        return Err(error::out_of_range(
            "lift.cycles",
            0.0,
            "at least one measured cycle",
        ));
    }
    let omega = 2.0 * std::f64::consts::PI / LIFT_PERIOD;
    let mut s = System::new(p)?;
    if options.settle > 0.0 {
        s.advance(options.settle)?;
    }
    let _ = s.take_shift_events();
    let (w0, e0) = (s.positive_mechanical_work(), s.supply_energy());
    let n_units = s.bundle().unit_count();
    let mut time_in_level = vec![0.0; n_units];
    let h = 1e-3;
    let n = (options.cycles as f64 * LIFT_PERIOD / h).round() as usize;
    let (mut se, mut shifts, mut upshifts) = (0.0, 0, 0);
    let k = s.bundle().params().fibers_per_unit;
    // upshifts waiting for their unit to pull: (time, unit index)
    let mut pending: Vec<(f64, usize)> = Vec::new();
    let (mut lag_sum, mut lag_n, mut unfinished) = (0.0, 0usize, 0usize);
    // fundamental Fourier coefficients of reference and angle
    let (mut rc, mut rs, mut ac, mut as_) = (0.0, 0.0, 0.0, 0.0);
    // end of the latest post-upshift window; its squared errors and samples
    let (mut window_end, mut se_up, mut n_up) = (f64::NEG_INFINITY, 0.0, 0usize);
    let mut solve_times = Vec::new();
    for _ in 0..n {
        s.advance(h)?;
        if let Some(o) = s.controller().mpc().map(|m| m.last_output())
            && o.solved
        {
            solve_times.push(o.solve_time);
        }
        for e in s.take_shift_events() {
            shifts += 1;
            if e.to > e.from {
                upshifts += 1;
                window_end = e.time + POST_UPSHIFT_WINDOW;
                pending.push((e.time, e.to - 1));
            } else {
                let before = pending.len();
                pending.retain(|&(_, u)| u < e.to);
                unfinished += before - pending.len();
            }
        }
        let t = s.time();
        pending.retain(|&(t_up, u)| {
            let taut = (u * k..(u + 1) * k).all(|i| !s.bundle().fiber_is_slack(i));
            if taut {
                lag_sum += t - t_up;
                lag_n += 1;
            }
            !taut
        });
        let r = s
            .params()
            .reference
            .sample(t, ReferenceSample::default())
            .angle;
        let a = s.arm().angle();
        time_in_level[s.recruitment().level() - 1] += 1.0 / n as f64;
        se += (r - a).powi(2);
        if t <= window_end {
            se_up += (r - a).powi(2);
            n_up += 1;
        }
        let (c, sn) = ((omega * t).cos(), (omega * t).sin());
        rc += r * c;
        rs += r * sn;
        ac += a * c;
        as_ += a * sn;
    }
    let (w, e) = (s.positive_mechanical_work() - w0, s.supply_energy() - e0);
    // x = A sin(w t + phi): sum x cos ~ sin(phi), sum x sin ~ cos(phi)
    let pi = std::f64::consts::PI;
    let lag = rc.atan2(rs) - ac.atan2(as_);
    let lag = (lag + pi).rem_euclid(2.0 * pi) - pi;
    Ok(LiftMetrics {
        efficiency: if e > 0.0 { w / e } else { 0.0 },
        positive_work: w,
        supply_energy: e,
        time_in_level,
        shifts,
        upshifts,
        rms_error: (se / n as f64).sqrt(),
        phase_lag: lag,
        upshift_lag: if lag_n > 0 {
            lag_sum / lag_n as f64
        } else {
            0.0
        },
        unfinished_upshifts: unfinished,
        post_upshift_rms: if n_up > 0 {
            (se_up / n_up as f64).sqrt()
        } else {
            0.0
        },
        solve_time_median: median(&mut solve_times),
        solve_time_max: solve_times.iter().copied().fold(0.0, f64::max),
    })
}

/// Median of `v` (sorted in place), 0 when empty.
fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    if v.len() % 2 == 1 {
        v[m]
    } else {
        0.5 * (v[m - 1] + v[m])
    }
}
