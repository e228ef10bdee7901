//! The simulated Tyreus-Luyben test on the closed loop with the built-in arm
//! (sec 2.5.2, 2.5.3, 3.3.1), and the rig's runs of it that produce the preset
//! `controller_gains` ([`crate::rig::gains`]).
//!
//! The thesis tuned its PI gains in hardware: from the ultimate gain `K_u` and period
//! `P_u` of the P-only loop, `K_c = K_u / 3.2`, `tau_I = 2.2 P_u`
//! ([`crate::control::tuning`], which finds `K_u` over any simulated loop given as a
//! closure). [`tune_closed_loop`] supplies that closure for a [`System`]: it settles the
//! arm at an operating angle, then disturbs a copy of the settled state by a reference
//! step for each trial gain. `examples/tune_rig.rs` reruns every loop of the rig
//! ([`retune_chapter2`], [`retune_chapter3_pi`], [`retune_chapter3_cascade`]) and prints
//! the preset.

use serde::{Deserialize, Serialize};

use crate::control::tuning::{
    UltimateGainSearch, UltimateGainTest, find_ultimate_gain, p_only, tyreus_luyben_pi,
};
use crate::control::{CascadeParams, ControllerKind, ControllerParams, GainTable, PiGains};
use crate::error::{self, Result};
use crate::physics::force::ForceBranch;
use crate::recruitment::RecruitmentParams;
use crate::reference::ReferenceParams;
use crate::system::{PlantMode, System, SystemParams};
use crate::units;

use crate::rig::gains::{CHAPTER3_TUNING_ANGLE, rig_feedforward, rig_inner_gain, tuning_angle};

/// Settings of the simulated ultimate-gain test on the closed loop with the built-in
/// arm ([`tune_closed_loop`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClosedLoopTuning {
    /// Angle the arm is held at before the test, rad.
    pub operating_angle: f64,
    /// Reference step that disturbs the P-only loop, rad (small: the growth of a small
    /// oscillation decides stability, before valve saturation limits it).
    pub step: f64,
    /// Proportional gain the loop settles at the operating angle with (stable), in the
    /// trial controller's unit.
    pub settle_gain: f64,
    /// Time to settle at the operating angle, s.
    pub settle_time: f64,
    /// Duration of each trial after the step, s.
    pub test_time: f64,
    /// Bracket and tolerance of the search.
    pub search: UltimateGainSearch,
}

/// Result of [`tune_closed_loop`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClosedLoopTuningResult {
    /// The ultimate-gain test.
    pub test: UltimateGainTest,
    /// Tyreus-Luyben PI gains from it.
    pub gains: PiGains,
}

/// Tyreus-Luyben tuning of a loop of `base` (its bundle, arm, recruitment, supply) from
/// a simulated ultimate-gain test with the built-in arm: the system settles at
/// `setup.operating_angle` under `trial(setup.settle_gain)`, then for each trial gain
/// `k` a copy of that settled state runs `trial(k)` (a proportional-only controller:
/// `Pi` with `ki = 0`, or the cascade's outer loop with `ki = 0` around the fixed inner
/// P loop) after a reference step of `setup.step`; the angle error sampled at the
/// controller rate is what [`find_ultimate_gain`] analyses.
pub fn tune_closed_loop<F>(
    base: &SystemParams,
    trial: F,
    setup: &ClosedLoopTuning,
) -> Result<ClosedLoopTuningResult>
where
    F: Fn(f64) -> ControllerParams,
{
    let mut params = base.clone();
    params.plant = PlantMode::BuiltInArm;
    params.reference = ReferenceParams::Constant {
        angle: setup.operating_angle,
    };
    params.controller = trial(setup.settle_gain);
    let period = params.control_period;
    let mut settled = System::new(params)?;
    settled.advance(setup.settle_time)?;
    let target = setup.operating_angle + setup.step;
    let n = (setup.test_time / period).round() as usize;
    let simulate = |k: f64| -> Result<Vec<f64>> {
        let mut s = settled.clone();
        s.set_controller(trial(k), false)?;
        s.set_reference(ReferenceParams::Constant { angle: target })?;
        let mut e = Vec::with_capacity(n);
        for _ in 0..n {
            s.advance(period)?;
            e.push(target - s.arm().angle());
        }
        Ok(e)
    };
    let test = find_ultimate_gain(simulate, period, setup.search)?;
    Ok(ClosedLoopTuningResult {
        gains: tyreus_luyben_pi(test.ultimate),
        test,
    })
}

/// What a retuning run produced for one loop.
#[derive(Clone, Debug, PartialEq)]
pub struct Retuned {
    /// Tuning result (ultimate gain, period, Tyreus-Luyben gains).
    pub result: ClosedLoopTuningResult,
    /// Operating angle of the test, rad.
    pub operating_angle: f64,
}

/// The ultimate-gain test setup used for the rig's PI loops: settle under a stable P
/// gain, then a 3 deg reference step. The loop is strongly amplitude dependent (valve
/// saturation, fibers that go slack when a unit vents, branch-switching hysteresis): a
/// 0.1 deg step gives an ultimate gain about twice as high (197 vs 105 V/rad for the
/// chapter 3 SEM), whose Tyreus-Luyben gains then throw the arm into a ballistic limit
/// cycle on the Eq 3.9 step. On the rig the oscillation has to be seen on a 2500
/// count/rev encoder (0.144 deg, sec 2.5.1) while tracking +-5 deg (sec 3.5), so the test
/// amplitude is taken at the scale of the tasks: the ultimate gain is the describing-
/// function ultimate gain at a few degrees. At that amplitude the 4 Hz oscillation is
/// bounded by the arm's gravity return (the muscles only pull; the arm falls at most at
/// `m g L / I`), not by a linear lag: the plant is an integrator with the 10 Hz spool lag
/// up to ~20 Hz (`studies::frequency_response`). The rig's PI implies an ultimate gain
/// near 10 V/rad, ten times lower; no plausible value of the unstated plant parameters
/// gets the simulated test there (`examples/plant_sensitivity`).
pub fn pi_tuning_setup(operating_angle: f64) -> ClosedLoopTuning {
    ClosedLoopTuning {
        operating_angle,
        step: units::deg(3.0),
        settle_gain: 20.0,
        settle_time: 4.0,
        test_time: 3.0,
        search: UltimateGainSearch {
            lower: 20.0,
            upper: 100.0,
            rel_tol: 0.01,
            cycles: 6,
            max_expansions: 8,
        },
    }
}

/// Reruns the chapter 2 tuning at `load_mass` kg for the SEM (`level = None`) or one
/// recruitment level. Errors when the level cannot hold the load at its operating
/// angle.
pub fn retune_chapter2(load_mass: f64, level: Option<usize>) -> Result<Retuned> {
    retune_lift_loop(
        &SystemParams::chapter2_lift(load_mass, lift_recruitment(level))?,
        level,
    )
}

/// The recruitment a chapter 2 loop is tuned with: the SEM (`None`) or one fixed level.
pub fn lift_recruitment(level: Option<usize>) -> RecruitmentParams {
    match level {
        None => RecruitmentParams::Sem,
        Some(level) => RecruitmentParams::Fixed { level },
    }
}

/// The chapter 2 tuning of one loop on the lift `base` (its bundle, arm and supply; its
/// recruitment [`lift_recruitment`]`(level)`, its controller is replaced by the trial
/// P loops): the test at [`tuning_angle`]`(level)`. Errors when the level cannot hold
/// the load there.
pub fn retune_lift_loop(base: &SystemParams, level: Option<usize>) -> Result<Retuned> {
    let angle = tuning_angle(level);
    check_holds(base, angle)?;
    let result = tune_closed_loop(base, p_only, &pi_tuning_setup(angle))?;
    Ok(Retuned {
        result,
        operating_angle: angle,
    })
}

/// One recruitment level's gains of a chapter 2 load: its own test, or the test of the
/// level they were taken from and why.
#[derive(Clone, Debug, PartialEq)]
pub struct LevelTuning {
    /// The test whose gains the level uses.
    pub retuned: Retuned,
    /// `Some((level, reason))`: the gains are RL`level`'s, because this level's own test
    /// could not be run (`reason`); `None`: the level's own test.
    pub reused_from: Option<(usize, String)>,
}

/// The tuning of every loop of one chapter 2 load (sec 2.5.2-2.5.3): the SEM and each
/// recruitment level.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadTuning {
    /// The SEM's test (all fibers on one valve).
    pub sem: Retuned,
    /// RL1 first.
    pub levels: Vec<LevelTuning>,
}

impl LoadTuning {
    /// The SEM's Tyreus-Luyben gains.
    pub fn sem_gains(&self) -> PiGains {
        self.sem.result.gains
    }

    /// Each level's Tyreus-Luyben gains, RL1 first.
    pub fn level_gains(&self) -> Vec<PiGains> {
        self.levels.iter().map(|l| l.retuned.result.gains).collect()
    }
}

/// Tunes the SEM and every level of a chapter 2 load, with `base(recruitment)` the lift
/// for that recruitment (e.g. `|r| SystemParams::chapter2_lift(m, r)`). A level whose
/// test cannot run takes the gains of the next lower level that could (its test failed:
/// the ultimate-gain search found no oscillation), or of the next higher one (it cannot
/// hold the load at its operating angle: the lift never uses it there). Errors when the
/// SEM's test or every level's test fails.
pub fn tune_lift_load<B>(base: B, units: usize) -> Result<LoadTuning>
where
    B: Fn(RecruitmentParams) -> Result<SystemParams>,
{
    let sem = retune_lift_loop(&base(lift_recruitment(None))?, None)?;
    let mut own: Vec<std::result::Result<Retuned, String>> = Vec::with_capacity(units);
    for level in 1..=units {
        own.push(
            base(lift_recruitment(Some(level)))
                .and_then(|b| retune_lift_loop(&b, Some(level)))
                .map_err(|e| e.to_string().replace('"', "'")),
        );
    }
    let mut levels = Vec::with_capacity(units);
    for (i, r) in own.iter().enumerate() {
        let t = match r {
            Ok(r) => LevelTuning {
                retuned: r.clone(),
                reused_from: None,
            },
            Err(why) => {
                let lower = (0..i).rev().find(|&k| own[k].is_ok());
                let higher = (i + 1..units).find(|&k| own[k].is_ok());
                let from = lower.or(higher);
                let Some(Ok(retuned)) = from.map(|k| &own[k]) else {
                    return Err(error::out_of_range(
                        "recruitment.level",
                        (i + 1) as f64,
                        &format!("no level of the load could be tuned: {why}"),
                    ));
                };
                LevelTuning {
                    retuned: retuned.clone(),
                    reused_from: from.map(|k| {
                        (
                            k + 1,
                            format!("RL{}'s own test could not run: {why}", i + 1),
                        )
                    }),
                }
            }
        };
        levels.push(t);
    }
    Ok(LoadTuning { sem, levels })
}

/// Reruns the chapter 3 PI tuning (SEM, 7.6 bar, 4.54 kg).
pub fn retune_chapter3_pi() -> Result<Retuned> {
    retune_chapter3_pi_on(&SystemParams::chapter3(
        ControllerKind::Pi,
        ReferenceParams::External,
    )?)
}

/// The chapter 3 PI tuning on `base` (a chapter 3 set-up; its controller is replaced by
/// the trial P loops).
pub fn retune_chapter3_pi_on(base: &SystemParams) -> Result<Retuned> {
    let angle = CHAPTER3_TUNING_ANGLE;
    let result = tune_closed_loop(base, p_only, &pi_tuning_setup(angle))?;
    Ok(Retuned {
        result,
        operating_angle: angle,
    })
}

/// Reruns the chapter 3 cascade tuning (sec 3.3.3): the inner gain is fixed first
/// ([`rig_inner_gain`]), then the outer loop is tuned P-only (Pa/rad) around it.
/// Returns the outer tuning and the inner gain (V/Pa).
pub fn retune_chapter3_cascade() -> Result<(Retuned, f64)> {
    let base = SystemParams::chapter3(ControllerKind::PiPFeedforward, ReferenceParams::External)?;
    let k_in = rig_inner_gain(&base.bundle);
    let ff = rig_feedforward(&base.bundle, &base.arm);
    let pmax = base.bundle.supply.pressure;
    let trial = move |k: f64| {
        ControllerParams::PiPFeedforward(CascadeParams {
            outer: GainTable::uniform(PiGains { kp: k, ki: 0.0 }),
            inner: GainTable::uniform(k_in),
            feedforward: ff.clone(),
            max_pressure_reference: pmax,
        })
    };
    // The same loop in pressure units: a V/rad gain k corresponds to k / k_in Pa/rad.
    let mut setup = pi_tuning_setup(CHAPTER3_TUNING_ANGLE);
    // With a few-degree step the outer loop's pressure reference saturates at 0 and P_S,
    // which bounds the oscillation: no gain makes it grow. The inner pressure loop keeps
    // the units from venting slack, so the small-signal test (0.1 deg) is the one
    // that finds the outer loop's ultimate gain.
    setup.step = units::deg(0.1);
    setup.settle_gain /= k_in;
    setup.search.lower /= k_in;
    setup.search.upper /= k_in;
    let result = tune_closed_loop(&base, trial, &setup)?;
    Ok((
        Retuned {
            result,
            operating_angle: CHAPTER3_TUNING_ANGLE,
        },
        k_in,
    ))
}

/// Errors unless the loop of `base` can hold its load at `angle` below 90 % of the
/// supply pressure (static check with the recruitment-level statics of the bundle).
fn check_holds(base: &SystemParams, angle: f64) -> Result<()> {
    let b = &base.bundle;
    let level = match base.recruitment {
        RecruitmentParams::Fixed { level } => level,
        _ => b.units,
    };
    let n = level * b.fibers_per_unit;
    let eps = base.arm.stroke(angle) / b.geometry.l0;
    let p_lim = 0.9 * b.supply.pressure;
    let f_max = n as f64
        * b.force
            .law(ForceBranch::Contraction)
            .tension(&b.geometry, p_lim, eps);
    let need = base.arm.holding_tension();
    if f_max < need {
        return Err(error::out_of_range(
            "recruitment.level",
            level as f64,
            &format!(
                "RL{level} holds at most {f_max:.0} N at {:.1} deg and 90 % P_S, the load needs {need:.0} N",
                angle.to_degrees()
            ),
        ));
    }
    Ok(())
}
