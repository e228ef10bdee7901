//! One calibration of the rig's unstated parameters, fitted by a stated rule
//! (sec 2.4.2, 2.6.1-2.7).
//!
//! **What is fitted.** The thesis states neither the arm's own unbalanced moment (the
//! bundle lifts "the robot arm and load", sec 2.6.2) nor the bundle fiber's force
//! constants of Eq 2.13-2.14 (Fig 2.9 shows the fit, not the numbers). Four numbers:
//! the arm's moment `M_a = m_a g l_a` (N m; `l_a` is the rig's estimated centre of mass,
//! preset `arm_rig`, so `m_a` carries the fit), and the contraction branch's `kappa_F`,
//! `a_kappa_eps`, `b_kappa_eps` (the extension branch keeps its preset ratios to them).
//!
//! **To what.** Least squares (Nelder-Mead on the sum of squares, [`crate::optimize`])
//! of residuals each measured in a stated scale, to numbers the thesis states and
//! nothing else:
//! - Table 2.2 ("Cycle time spent in each recruitment level for the five loading
//!   conditions", sec 2.6.2):
//!   the share of cycle time in each recruitment level at the five loads (15 cells, in
//!   units of 10 points of cycle time, the band half-width of the table's 100 % cells)
//!   from the closed-loop lifts of [`crate::studies::lift`] with the hardware gain set
//!   retuned on the candidate (below);
//! - sec 2.7, "doing the same calculation for the single equivalent muscle produces an
//!   average efficiency of 39%": the SEM's average lift
//!   efficiency at its value, in units of half a point ([`SEM_SCALE`]: "39%" is a whole
//!   percent, so 38.5-39.5 % all read 39 %), so that half a point off costs as much as a
//!   Table 2.2 cell 10 points off; the variable-recruitment average (57 %) stays a
//!   prediction;
//! - sec 2.6.1, "a fixed supply pressure of 827 kPa (120 psi) since this was able to
//!   lift the largest load to the maximum target angle": RL3's capacity at 827 kPa and +5 deg over the 9.07 kg case's tension, arm
//!   included, "just above" it (about 1, +-20 %).
//!
//! The free strain is not a target: the thesis says only that it "remains effectively
//! the same across all recruitment levels" (sec 2.3.1), which any per-fiber force law
//! gives (the inactive fibers buckle), and states no number for it.
//!
//! **Rule of choice, written before the predictions were looked at.** If Table 2.2's
//! 2.27 kg row (all RL1, which wants a weak arm moment or a strong RL1) and the 39 %
//! (which wants a heavy arm: the 0 kg lift does work only against the arm) pull apart,
//! the set chosen is the lowest cost of the residuals above among the sets whose SEM
//! average reads the thesis's 39 % (within [`SEM_TOLERANCE`], 0.5 point; a set outside
//! that is rejected whatever its Table 2.2 cost); the Table-2.2-only optimum
//! ([`Objective::TableOnly`]) is reported beside it (docs/architecture.md). A first
//! version of this rule admitted 1 point; its optimum sat on that edge (38.0 %), which is
//! a band edge again, so the tolerance was narrowed to the precision of "39%" (decided on
//! the SEM average alone, before the predictions were compared).
//!
//! Fig 2.10 (b)'s vertical lift (102 kg in sec 2.4.3, 80 kg in its caption) asks only
//! that the six fibers at 827 kPa lift 1000 N over the rig's strains, which the 9.07 kg
//! case (1150 N plus the arm) already demands: a check ([`CalibrationResiduals`]), not a
//! residual.
//!
//! **Each candidate is tuned as the rig is.** The gains change with the plant, so every
//! evaluation re-identifies the hardware set's ultimate gain on the candidate
//! ([`tune`]: Fig 3.11's -11 dB at 1 Hz) and runs the lifts
//! with the hardware gains that follow ([`HardwareReference::lift_table`]) and the
//! shipped scenarios' recruitment ([`rig_recruitment`]).
//!
//! **Bounds.** `kappa_F` in (0.6, 1): friction only lowers the force (sec 1.5.2 expects
//! it slightly below 1); `a_kappa_eps` in (0, 3), `b_kappa_eps` in (0.05, 1.5) 1/bar:
//! the elastic correction only shortens the free strain; `M_a` in (0, 15) N m.
//!
//! **Result, and the conflict** (measured 2026-12-17, `examples/fit_rig_calibration`,
//! 2-core machine shared with other builds, load ~10; 2 s per candidate). The presets
//! hold `M_a = 4.500 N m`, `kappa_F = 0.970`, `a = 1.055`, `b = 0.300 /bar`: cost 3.83,
//! SEM average 35.4 % (inside 39 % +-10 %), Table 2.2 within 8 points (2.27 kg:
//! 92/8/0 against 100/0/0; 6.80 kg 0/63/37 against 0/57/43), capacity ratio 1.17, free
//! strain 31.7 %. The unconstrained simplex from there (111 candidates, converged)
//! goes to `M_a = 3.41 N m`, `kappa_F = 0.931`, `a = 1.354`, `b = 0.335 /bar`: cost
//! 2.87, Table 2.2 closer (2.27 kg 100/0/0, 6.80 kg 0/61/39), but the SEM average
//! 33.8 %, outside its band. So Table 2.2's 2.27 kg row (all RL1, which wants a weak
//! arm moment or a strong RL1) and the SEM's 39 % (which wants a heavy arm: the 0 kg
//! lift does work only against the arm) conflict by about 1.6 points of SEM average.
//! Rule of choice: the set with the fitted average inside its band and the lowest cost
//! found; the presets' set is a local minimum of the cost along each of the four
//! numbers (`tests/studies_rig_calibration.rs`), not proven the constrained minimum.
//! Whatever the set, the VR average stays far short (41.7-43.3 % against 57 %) and VR
//! loses to the SEM at 6.80 and 9.07 kg (41 vs 50 %, 56 vs 64 %): no value of these four
//! numbers fixes that, so its cause lies elsewhere (README "Known limits").
//!
//! `examples/fit_rig_calibration.rs` runs [`fit`] and prints the preset entries;
//! `tests/studies_rig_calibration.rs` checks the presets against the residuals recorded
//! with them.

use serde::{Deserialize, Serialize};

use crate::control::{ControllerKind, ControllerParams};
use crate::error::{self, ModelError, Result};
use crate::optimize::{self, NelderMead};
use crate::physics::arm::ArmParams;
use crate::physics::calibration::silicone_bundle_force;
use crate::physics::force::{ForceBranch, ForceCorrection, MuscleForceModel, StrainCorrection};
use crate::recruitment::RecruitmentParams;
use crate::reference::ReferenceParams;
use crate::system::SystemParams;
use crate::units;

use super::hardware_ultimate::{self, HardwareTargets};
use super::lift::{LiftOptions, measure_lift};
use crate::rig::gains::HardwareReference;
use crate::rig::recruitment_statics::{RecruitmentLevelStatics, RigLever};
use crate::rig::system_presets::rig_recruitment;

/// The five loads of sec 2.6.1, kg.
pub const LOADS: [f64; 5] = [0.0, 2.27, 4.54, 6.80, 9.07];

/// Table 2.2: share of cycle time in RL1, RL2, RL3 per load of [`LOADS`], %.
pub const TABLE_2_2: [[f64; 3]; 5] = [
    [100.0, 0.0, 0.0],
    [100.0, 0.0, 0.0],
    [27.0, 73.0, 0.0],
    [0.0, 57.0, 43.0],
    [0.0, 34.0, 66.0],
];

/// The SEM's average lift efficiency over the five loads (sec 2.7), %.
pub const SEM_AVERAGE: f64 = 39.0;

/// The variable-recruitment average (sec 2.7), %: predicted, not fitted.
pub const VR_AVERAGE: f64 = 57.0;

/// Scale of the SEM average's residual, points of efficiency: half the precision of sec
/// 2.7's "39%" (a whole percent).
pub const SEM_SCALE: f64 = 0.5;

/// Scale of a Table 2.2 residual: 10 points of cycle time (the band half-width of the
/// table's 100 % cells).
pub const TABLE_SCALE: f64 = 10.0;

/// The four fitted numbers.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RigCalibration {
    /// The arm's own unbalanced moment `m_a g l_a` at the horizontal, N m.
    pub arm_moment: f64,
    /// Contraction branch force constant `kappa_F` (Eq 2.14).
    pub kappa_f: f64,
    /// Contraction branch `a_kappa_eps` (Eq 2.14).
    pub a_kappa_eps: f64,
    /// Contraction branch `b_kappa_eps`, 1/Pa (Eq 2.14).
    pub b_kappa_eps: f64,
}

impl RigCalibration {
    /// What the presets hold (`arm_rig`, `silicone_bundle_force`).
    pub fn from_presets() -> Result<Self> {
        let arm = ArmParams::rig(0.0)?;
        let (_, force) = silicone_bundle_force()?;
        let (kappa_f, a, b) = contraction_constants(&force)?;
        Ok(Self {
            arm_moment: arm.arm_moment(),
            kappa_f,
            a_kappa_eps: a,
            b_kappa_eps: b,
        })
    }

    /// Checks the bounds of the module docs; errors name the value.
    pub fn validate(&self) -> Result<()> {
        let b = Bounds::default();
        for (name, v, (lo, hi)) in [
            ("calibration.arm_moment", self.arm_moment, b.arm_moment),
            ("calibration.kappa_f", self.kappa_f, b.kappa_f),
            ("calibration.a_kappa_eps", self.a_kappa_eps, b.a_kappa_eps),
            ("calibration.b_kappa_eps", self.b_kappa_eps, b.b_kappa_eps),
        ] {
            error::in_closed_range(name, v, lo, hi, &format!("must lie in [{lo}, {hi}]"))?;
        }
        Ok(())
    }

    /// The fiber's force model with these constants: the contraction branch replaced,
    /// the extension branch scaled by the preset's ratios between the branches.
    pub fn force_model(&self) -> Result<MuscleForceModel> {
        let (_, preset) = silicone_bundle_force()?;
        let (k0, a0, b0) = contraction_constants(&preset)?;
        let mut m = preset;
        set_constants(
            &mut m.contraction,
            self.kappa_f,
            self.a_kappa_eps,
            self.b_kappa_eps,
        );
        let (ke, ae, be) = branch_constants(&m.extension, "extension")?;
        set_constants(
            &mut m.extension,
            ke * self.kappa_f / k0,
            if a0 > 0.0 {
                ae * self.a_kappa_eps / a0
            } else {
                ae
            },
            if b0 > 0.0 {
                be * self.b_kappa_eps / b0
            } else {
                be
            },
        );
        Ok(m)
    }

    /// The rig's arm (preset `arm_rig`) with `load_mass` kg and this arm moment: the
    /// preset's centre of mass `l_a`, the mass `M_a / (g l_a)`.
    pub fn arm(&self, load_mass: f64) -> Result<ArmParams> {
        let mut a = ArmParams::rig(load_mass)?;
        self.set_arm_moment(&mut a)?;
        Ok(a)
    }

    /// Sets the arm's mass for this moment at the preset's centre of mass, and scales
    /// the preset's arm inertia with it (the arm's shape is the preset's, its mass the
    /// fit's).
    fn set_arm_moment(&self, a: &mut ArmParams) -> Result<()> {
        let preset = ArmParams::rig(0.0)?;
        let l = error::positive("arm.arm_com_distance", preset.arm_com_distance)?;
        let m0 = error::positive("arm.arm_mass", preset.arm_mass)?;
        a.arm_com_distance = l;
        a.arm_mass = self.arm_moment / (a.gravity * l);
        a.arm_inertia = preset.arm_inertia * a.arm_mass / m0;
        a.validate()
    }

    /// Applies the calibration to a rig set-up: the arm's mass (its load and centre of
    /// mass kept) and the bundle's force model.
    pub fn apply(&self, p: &mut SystemParams) -> Result<()> {
        self.validate()?;
        self.set_arm_moment(&mut p.arm)?;
        p.bundle.force = self.force_model()?;
        p.validate()
    }

    /// The rig's statics with this calibration: the lever with the arm moment and the
    /// levels of 2 fibers.
    pub fn statics(&self) -> Result<(RigLever, RecruitmentLevelStatics)> {
        let (g, _) = silicone_bundle_force()?;
        let lever = RigLever::from_arm(&self.arm(0.0)?);
        Ok((
            lever,
            RecruitmentLevelStatics::new(g, self.force_model()?, 2)?,
        ))
    }
}

fn branch_constants(
    law: &crate::physics::force::ForceLaw,
    branch: &str,
) -> Result<(f64, f64, f64)> {
    match (&law.kappa_f, &law.kappa_eps) {
        (ForceCorrection::Constant { kappa_f }, StrainCorrection::Exponential { a, b }) => {
            Ok((*kappa_f, *a, *b))
        }
        _ => Err(ModelError::Preset {
            preset: crate::physics::calibration::SILICONE_BUNDLE_FORCE.to_string(),
            message: format!(
                "the {branch} branch is not Eq 2.14's constant kappa_F with exponential kappa_eps"
            ),
        }),
    }
}

fn contraction_constants(m: &MuscleForceModel) -> Result<(f64, f64, f64)> {
    branch_constants(&m.contraction, "contraction")
}

fn set_constants(law: &mut crate::physics::force::ForceLaw, kappa_f: f64, a: f64, b: f64) {
    law.kappa_f = ForceCorrection::Constant { kappa_f };
    law.kappa_eps = StrainCorrection::Exponential { a, b };
}

/// The admissible intervals of the four numbers (module docs), SI.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// N m.
    pub arm_moment: (f64, f64),
    /// 1.
    pub kappa_f: (f64, f64),
    /// 1.
    pub a_kappa_eps: (f64, f64),
    /// 1/Pa.
    pub b_kappa_eps: (f64, f64),
}

impl Default for Bounds {
    fn default() -> Self {
        Self {
            arm_moment: (0.0, 15.0),
            kappa_f: (0.6, 1.0),
            a_kappa_eps: (0.0, 3.0),
            b_kappa_eps: (0.05e-5, 1.5e-5),
        }
    }
}

impl Bounds {
    fn unbounded(&self, c: &RigCalibration) -> Vec<f64> {
        vec![
            optimize::from_interval(c.arm_moment, self.arm_moment.0, self.arm_moment.1),
            optimize::from_interval(c.kappa_f, self.kappa_f.0, self.kappa_f.1),
            optimize::from_interval(c.a_kappa_eps, self.a_kappa_eps.0, self.a_kappa_eps.1),
            optimize::from_interval(c.b_kappa_eps, self.b_kappa_eps.0, self.b_kappa_eps.1),
        ]
    }

    fn bounded(&self, u: &[f64]) -> RigCalibration {
        RigCalibration {
            arm_moment: optimize::to_interval(u[0], self.arm_moment.0, self.arm_moment.1),
            kappa_f: optimize::to_interval(u[1], self.kappa_f.0, self.kappa_f.1),
            a_kappa_eps: optimize::to_interval(u[2], self.a_kappa_eps.0, self.a_kappa_eps.1),
            b_kappa_eps: optimize::to_interval(u[3], self.b_kappa_eps.0, self.b_kappa_eps.1),
        }
    }
}

/// The rig measured with one calibration: every fitted quantity, the predictions that
/// come with it, and the hardware gain set's `r` it was tuned with.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CalibrationResiduals {
    /// The calibration.
    pub calibration: RigCalibration,
    /// The hardware set's reference loop on this plant (every lift loop follows from it).
    pub hardware: HardwareReference,
    /// Share of the measured cycles in RL1..RL3 per load of [`LOADS`], %.
    pub time_in_level: Vec<[f64; 3]>,
    /// SEM lift efficiency per load, %.
    pub sem_efficiency: Vec<f64>,
    /// Variable-recruitment lift efficiency per load, % (predicted).
    pub vr_efficiency: Vec<f64>,
    /// Variable-recruitment shifts per measured cycle per load (predicted).
    pub vr_shifts_per_cycle: Vec<f64>,
    /// RL3's tension at 827 kPa and +5 deg over the 9.07 kg case's holding tension.
    pub capacity_ratio: f64,
    /// Free strain at 965 kPa (reported, not fitted: the thesis states no number).
    pub free_strain_965_kpa: f64,
    /// The six fibers' tension at 827 kPa and 14.6 % strain over 102 kg g (Fig 2.10 b,
    /// check: must be >= 1).
    pub vertical_lift_ratio: f64,
}

impl CalibrationResiduals {
    /// Average SEM efficiency over the five loads, %.
    pub fn sem_average(&self) -> f64 {
        self.sem_efficiency.iter().sum::<f64>() / self.sem_efficiency.len().max(1) as f64
    }

    /// Average VR efficiency over the five loads, %.
    pub fn vr_average(&self) -> f64 {
        self.vr_efficiency.iter().sum::<f64>() / self.vr_efficiency.len().max(1) as f64
    }

    /// The residuals the fit minimises, each in band half-widths, with their names.
    pub fn residuals(&self) -> Vec<(String, f64)> {
        let mut r = Vec::new();
        for ((load, got), want) in LOADS.iter().zip(&self.time_in_level).zip(&TABLE_2_2) {
            for (level, (g, w)) in got.iter().zip(want).enumerate() {
                r.push((
                    format!("Table 2.2 RL{} at {load:.2} kg", level + 1),
                    (g - w) / TABLE_SCALE,
                ));
            }
        }
        r.push((
            "SEM average efficiency (sec 2.7)".to_string(),
            (self.sem_average() - SEM_AVERAGE) / SEM_SCALE,
        ));
        r.push((
            "RL3 capacity at 827 kPa, +5 deg / 9.07 kg case (sec 2.6.1)".to_string(),
            (self.capacity_ratio - 1.0) / 0.2,
        ));
        r
    }

    /// Sum of squared residuals.
    pub fn cost(&self) -> f64 {
        self.residuals().iter().map(|(_, v)| v * v).sum()
    }

    /// Sum of squared residuals without the SEM average (Table 2.2 and the capacity):
    /// the cost of [`Objective::TableOnly`].
    pub fn table_cost(&self) -> f64 {
        self.residuals()
            .iter()
            .filter(|(n, _)| !n.starts_with("SEM average"))
            .map(|(_, v)| v * v)
            .sum()
    }

    /// Whether the rule of choice admits this set: the SEM average within
    /// [`SEM_TOLERANCE`] of 39 % (module docs).
    pub fn admissible(&self) -> bool {
        (self.sem_average() - SEM_AVERAGE).abs() <= SEM_TOLERANCE
    }
}

/// The rule of choice's tolerance on the SEM average, points: what still reads "39%"
/// (module docs).
pub const SEM_TOLERANCE: f64 = 0.5;

/// What a fit minimises.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Objective {
    /// The rule: every residual, the best set kept only among admissible ones
    /// ([`CalibrationResiduals::admissible`]).
    Rule,
    /// Table 2.2 and the capacity only, every set kept (the other optimum the rule is
    /// compared with).
    TableOnly,
}

impl Objective {
    fn cost(self, r: &CalibrationResiduals) -> f64 {
        match self {
            Objective::Rule => r.cost(),
            Objective::TableOnly => r.table_cost(),
        }
    }

    fn keeps(self, r: &CalibrationResiduals) -> bool {
        match self {
            Objective::Rule => r.admissible(),
            Objective::TableOnly => true,
        }
    }
}

/// Tunes the rig on the plant `cal` as the hardware set is tuned: the chapter 3 PI's
/// hardware ultimate gain identified from Fig 3.11's -11 dB at 1 Hz at the hardware
/// period ([`hardware_ultimate::identify_gain_on`], to 0.5 %), the reference loop every
/// lift loop follows from ([`HardwareReference`]).
pub fn tune(cal: &RigCalibration) -> Result<HardwareReference> {
    let mut c3 = SystemParams::chapter3(ControllerKind::Pi, ReferenceParams::External)?;
    cal.apply(&mut c3)?;
    let u = hardware_ultimate::identify_gain_on(
        &c3,
        &HardwareTargets::thesis(),
        hardware_ultimate::HARDWARE_PERIOD,
        5e-3,
    )?;
    HardwareReference::on(&c3.bundle, &c3.arm, u)
}

/// The chapter 2 lift at `load` kg with `recruitment` on the calibrated plant, with the
/// hardware gains of `hw` for it.
fn lift(
    cal: &RigCalibration,
    hw: &HardwareReference,
    load: f64,
    rec: RecruitmentParams,
) -> Result<SystemParams> {
    let mut p = SystemParams::chapter2_lift(load, rec)?;
    cal.apply(&mut p)?;
    p.controller = ControllerParams::Pi {
        gains: hw.lift_table(&p.bundle, &p.arm, &p.recruitment)?,
    };
    Ok(p)
}

/// Runs `f` on every element of `items` on up to two threads (the 2-core machines the
/// project targets), in order.
fn parallel<T, F>(items: &[f64], f: F) -> Result<Vec<T>>
where
    T: Send,
    F: Fn(f64) -> Result<T> + Sync,
{
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .clamp(1, 2);
    let chunk = items.len().div_ceil(threads);
    let results: Vec<Result<Vec<T>>> = std::thread::scope(|s| {
        let handles: Vec<_> = items
            .chunks(chunk.max(1))
            .map(|c| s.spawn(|| c.iter().map(|&x| f(x)).collect::<Result<Vec<T>>>()))
            .collect();
        handles
            .into_iter()
            .map(|h| {
                h.join().unwrap_or_else(|_| {
                    Err(ModelError::Convergence {
                        solver: "rig_calibration".to_string(),
                        reason: "a worker thread panicked".to_string(),
                    })
                })
            })
            .collect()
    });
    let mut out = Vec::with_capacity(items.len());
    for r in results {
        out.extend(r?);
    }
    Ok(out)
}

/// Measures the rig with calibration `cal`: tunes it ([`tune`]), runs the SEM and VR
/// lifts at every load (five steady cycles after the ramp and one settling cycle,
/// [`LiftOptions::default`]) and evaluates the statics.
pub fn evaluate(cal: &RigCalibration) -> Result<CalibrationResiduals> {
    cal.validate()?;
    let hw = tune(cal)?;
    let options = LiftOptions::default();
    let runs = parallel(&LOADS, |load| {
        let sem = lift(cal, &hw, load, RecruitmentParams::Sem)?;
        let vr = lift(cal, &hw, load, rig_recruitment(3))?;
        Ok((measure_lift(sem, &options)?, measure_lift(vr, &options)?))
    })?;
    let (lever, st) = cal.statics()?;
    let l0 = st.geometry.l0;
    let eps_top = lever.strain(l0, units::deg(5.0));
    let p_s = units::psi(120.0);
    let capacity =
        st.tension(3, p_s, eps_top, ForceBranch::Contraction) / lever.tension_for_load(9.07);
    let vertical = st.tension(3, p_s, eps_top, ForceBranch::Contraction) / (102.0 * units::G);
    let pct = |x: f64| 100.0 * x;
    Ok(CalibrationResiduals {
        calibration: *cal,
        hardware: hw,
        time_in_level: runs
            .iter()
            .map(|(_, vr)| {
                let t = &vr.time_in_level;
                [pct(t[0]), pct(t[1]), pct(t[2])]
            })
            .collect(),
        sem_efficiency: runs.iter().map(|(s, _)| pct(s.efficiency)).collect(),
        vr_efficiency: runs.iter().map(|(_, v)| pct(v.efficiency)).collect(),
        vr_shifts_per_cycle: runs
            .iter()
            .map(|(_, v)| v.shifts_per_cycle(options.cycles))
            .collect(),
        capacity_ratio: capacity,
        free_strain_965_kpa: st.free_strain(units::psi(140.0)),
        vertical_lift_ratio: vertical,
    })
}

/// The simplex settings of the fit the presets record (in the logistic coordinates of
/// [`Bounds`]): a first simplex edge of 1 (a broad first look: the residuals jump where a
/// recruitment shift appears or goes), tolerances of 0.02, at most 120 candidates.
pub const FIT_SETTINGS: NelderMead = NelderMead {
    initial_step: 1.0,
    value_tolerance: 0.02,
    point_tolerance: 0.02,
    max_evaluations: 120,
};

/// Result of [`fit`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CalibrationFit {
    /// The best calibration and what it measures.
    pub best: CalibrationResiduals,
    /// Objective evaluations (each a full retuning and ten lifts).
    pub evaluations: usize,
    /// Whether the simplex met its tolerances.
    pub converged: bool,
}

/// Fits the calibration from `start` (module docs for the rule) with the simplex
/// `settings` (in the logistic coordinates of the bounds). A candidate whose tuning or
/// lifts fail (a level that cannot lift its load, a loop that will not oscillate) costs
/// +infinity, so the simplex backs away from it.
pub fn fit(start: &RigCalibration, settings: &NelderMead) -> Result<CalibrationFit> {
    fit_observed(start, settings, Objective::Rule, |_, _| {})
}

/// [`fit`] with `objective`, calling `observe(evaluation, residuals)` after every
/// candidate that could be measured (for progress reports).
pub fn fit_observed<O>(
    start: &RigCalibration,
    settings: &NelderMead,
    objective: Objective,
    mut observe: O,
) -> Result<CalibrationFit>
where
    O: FnMut(usize, &CalibrationResiduals),
{
    start.validate()?;
    let bounds = Bounds::default();
    let mut best: Option<CalibrationResiduals> = None;
    let mut n = 0usize;
    let m = optimize::nelder_mead(
        |u| {
            let cal = bounds.bounded(u);
            n += 1;
            Ok(match evaluate(&cal) {
                Ok(r) => {
                    observe(n, &r);
                    let c = objective.cost(&r);
                    if objective.keeps(&r) && best.as_ref().is_none_or(|b| c < objective.cost(b)) {
                        best = Some(r);
                    }
                    c
                }
                Err(_) => f64::INFINITY,
            })
        },
        &bounds.unbounded(start),
        settings,
    )?;
    let best = best.ok_or_else(|| ModelError::Convergence {
        solver: "rig_calibration::fit".to_string(),
        reason: "no candidate could be tuned and lifted with an admissible SEM average".to_string(),
    })?;
    Ok(CalibrationFit {
        best,
        evaluations: m.evaluations,
        converged: m.converged,
    })
}
