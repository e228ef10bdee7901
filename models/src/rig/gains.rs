//! The rig's tuned controller gains, as the thesis tuned them: Tyreus-Luyben from an
//! ultimate-gain test, once per load for the SEM and once per load and recruitment
//! level for variable recruitment (sec 2.5.2-2.5.3), and for the chapter 3 controllers
//! at 4.54 kg (sec 3.3.1, 3.3.3; the inner pressure gain is the inverse of the valve's
//! pressure sensitivity). Two sets (preset `controller_gains` and preset
//! `hardware_gains`), selected by [`GainSet`]; the `_with` functions take it.
//!
//! **Simulated tuning** (preset `controller_gains`): the tests are simulated
//! ([`crate::studies::closed_loop_tuning::tune_closed_loop`]); `examples/tune_rig.rs`
//! reruns them and prints the preset, and `tests/studies_closed_loop_tuning.rs` checks
//! that rerunning reproduces it.
//!
//! **Hardware ultimate gain** (preset `hardware_gains`, identified by
//! [`crate::studies::hardware_ultimate`]). The simulated test oscillates at ~110 V/rad
//! for the chapter 3 SEM (a gravity-return bound, `studies::frequency_response`), ten
//! times the ultimate gain the rig's PI response implies; no plausible unstated plant
//! parameter closes that gap (`examples/plant_sensitivity`). The hardware set takes the
//! rig's ultimate-gain test of the chapter 3 PI (the reference loop): `K_u,hw`
//! identified from Fig 3.11's -11 dB at 1 Hz, at the simulated test's period `P_u,hw`
//! ([`crate::studies::hardware_ultimate`]), and derives every other loop from it:
//! - the chapter 3 PI (and PI+FF's feedback): Tyreus-Luyben (`K_c = K_u / 3.2`,
//!   `tau_I = 2.2 P_u`) from `K_u,hw`, `P_u,hw`;
//! - the cascade's outer loop: its simulated ultimate gain times
//!   `r = K_u,hw / K_u,sim` of the PI ([`GainSet::ratio`]), at its simulated period (the
//!   pressure-controlled arm is not the PI's integrator plant, so the PI's period does not
//!   carry over); the inner pressure gain stays the inverse valve pressure sensitivity
//!   (sec 3.3.3), which does not come from an ultimate-gain test;
//! - every chapter 2 loop (the SEM and each recruitment level at each load): the same
//!   unmodelled lag that limits the reference loop limits it, so it oscillates at
//!   `P_u,hw` and at the gain that brings its plant's integrator gain
//!   `K = K_q / (dV/dtheta)` (Eq 3.3-3.5 at its operating point,
//!   [`crate::rig::plant_gain::integrator_gain`]) to the reference loop's:
//!   `K_u = K_u,hw K_ref / K` ([`HardwareReference`]). (The simulated per-level tests are
//!   bounded by the arm's gravity return instead and give RL2 half RL1's gain, the reverse
//!   of the plant's; scaled alike they halved the gain at every RL1 -> RL2 upshift and the
//!   thesis's machine shifted back within 20 ms.)
//!
//! There is no per-figure or per-loop factor: everything else the set predicts (the
//! bandwidth, Table 3.2, the chapter 2 lifts) is a prediction, checked in
//! `tests/thesis_ch3_hardware_gains.rs`.

use serde::{Deserialize, Serialize};

use crate::control::cascade;
use crate::control::tuning::{UltimateGain, tyreus_luyben_pi};
use crate::control::{CascadeParams, ControllerKind, ControllerParams, FeedforwardParams};
use crate::control::{GainTable, PiGains};
use crate::error::{self, ModelError, Result};
use crate::physics::arm::ArmParams;
use crate::physics::bundle::BundleParams;
use crate::presets::{self, Quantity};
use crate::recruitment::RecruitmentParams;

use super::plant_gain::loop_integrator_gain;

/// Operating angle of the ultimate-gain test per loop, rad: within the part of the
/// -25..+5 deg lift where the loop is used (sec 2.6.1, Table 2.2: RL1 at low angles,
/// RL2 and RL3 higher): the SEM (`None`) at -10 deg, RL1 at -20, RL2 at -15, RL3 at -5.
pub fn tuning_angle(level: Option<usize>) -> f64 {
    crate::units::deg(match level {
        None => -10.0,
        Some(1) => -20.0,
        Some(2) => -15.0,
        Some(_) => -5.0,
    })
}

/// Operating angle of the chapter 3 tuning (the middle of the -5..+5 deg tests), rad.
pub const CHAPTER3_TUNING_ANGLE: f64 = 0.0;

/// Name of the compiled-in gains preset.
pub const GAINS_PRESET: &str = "controller_gains";

/// One tuned PI loop as stored in the preset.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct TunedLoop {
    /// Proportional gain.
    pub kp: Quantity,
    /// Integral gain.
    pub ki: Quantity,
    /// Ultimate gain of the simulated test.
    pub ku: Quantity,
    /// Ultimate period of the simulated test.
    pub pu: Quantity,
    /// Angle the test was run at.
    pub operating_angle: Quantity,
}

/// Tuned gains of the chapter 2 lift at one load.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct Chapter2Entry {
    /// Load on the arm.
    pub load_mass: Quantity,
    /// Single equivalent muscle (all six fibers on one valve).
    pub sem: TunedLoop,
    /// Variable recruitment, RL1 first.
    pub levels: Vec<TunedLoop>,
}

/// Tuned gains of the chapter 3 controllers (SEM at 7.6 bar, 4.54 kg).
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct Chapter3Entry {
    /// PI (also the feedback part of PI + feedforward), V/rad and V/(rad s).
    pub pi: TunedLoop,
    /// Outer loop of the cascade, Pa/rad and Pa/(rad s).
    pub cascade_outer: TunedLoop,
    /// Inner proportional pressure gain, V/Pa.
    pub cascade_inner: Quantity,
}

/// The whole preset.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct RigGains {
    /// Chapter 2, one entry per load.
    pub chapter2: Vec<Chapter2Entry>,
    /// Chapter 3.
    pub chapter3: Chapter3Entry,
}

impl TunedLoop {
    /// The simulated ultimate point in SI (`gain_unit` the SI unit of `ku`).
    pub fn ultimate(&self, preset: &str, gain_unit: &str) -> Result<UltimateGain> {
        Ok(UltimateGain {
            gain: self.ku.si(preset, "ku", gain_unit)?,
            period: self.pu.si(preset, "pu", "s")?,
        })
    }

    /// The PI gains in SI (`kp_unit`, `ki_unit` are the SI units expected).
    pub fn gains(&self, kp_unit: &str, ki_unit: &str) -> Result<PiGains> {
        Ok(PiGains {
            kp: self.kp.si(GAINS_PRESET, "kp", kp_unit)?,
            ki: self.ki.si(GAINS_PRESET, "ki", ki_unit)?,
        })
    }
}

/// Parses the compiled-in preset.
pub fn rig_gains() -> Result<RigGains> {
    static CACHE: std::sync::OnceLock<RigGains> = std::sync::OnceLock::new();
    presets::load_cached(&CACHE, GAINS_PRESET)
}

/// The chapter 2 entry whose load is nearest to `load_mass` (kg).
pub fn chapter2_entry(load_mass: f64) -> Result<Chapter2Entry> {
    let g = rig_gains()?;
    let mut best: Option<(f64, Chapter2Entry)> = None;
    for e in g.chapter2 {
        let m = e.load_mass.si(GAINS_PRESET, "chapter2.load_mass", "kg")?;
        let d = (m - load_mass).abs();
        if best.as_ref().is_none_or(|(bd, _)| d < *bd) {
            best = Some((d, e));
        }
    }
    best.map(|(_, e)| e).ok_or_else(|| ModelError::Preset {
        preset: GAINS_PRESET.to_string(),
        message: "no chapter2 entries".to_string(),
    })
}

/// PI gain table for the chapter 2 lift with `load_mass` kg (nearest tuned load) and
/// `recruitment`: one set for the SEM, one per level for variable recruitment, the
/// level's own set for a fixed level.
pub fn chapter2_pi(load_mass: f64, recruitment: &RecruitmentParams) -> Result<GainTable<PiGains>> {
    chapter2_pi_with(load_mass, recruitment, GainSet::SimulatedTuning)
}

/// [`chapter2_pi`] for the gain set `set` (the hardware set: every loop from the
/// reference loop's hardware ultimate point, [`HardwareReference::lift_table`], on the
/// rig's bundle and arm with `load_mass` kg).
pub fn chapter2_pi_with(
    load_mass: f64,
    recruitment: &RecruitmentParams,
    set: GainSet,
) -> Result<GainTable<PiGains>> {
    if set == GainSet::HardwareUltimateGain {
        let mut bundle = BundleParams::try_silicone_bundle()?;
        if *recruitment == RecruitmentParams::Sem {
            let n = bundle.fiber_count();
            bundle = bundle.with_layout(1, n);
        }
        let arm = ArmParams::rig(load_mass)?;
        return HardwareReference::from_presets()?.lift_table(&bundle, &arm, recruitment);
    }
    let e = chapter2_entry(load_mass)?;
    let per_level = || -> Result<Vec<PiGains>> {
        e.levels
            .iter()
            .map(|l| l.gains("V/rad", "V/rad/s"))
            .collect()
    };
    Ok(match recruitment {
        RecruitmentParams::Sem => GainTable::uniform(e.sem.gains("V/rad", "V/rad/s")?),
        RecruitmentParams::Variable(_) => GainTable::per_level(per_level()?),
        RecruitmentParams::Fixed { level } => {
            let l = per_level()?;
            GainTable::uniform(l[(*level - 1).min(l.len() - 1)])
        }
    })
}

/// The hardware set's reference loop (the chapter 3 PI): its identified hardware
/// ultimate point and its plant's integrator gain `K_ref` (the chapter 3 SEM holding its
/// 4.54 kg at the tuning angle, 0 deg). Every chapter 2 loop's
/// hardware test follows from it (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HardwareReference {
    /// The reference loop's hardware ultimate gain (V/rad) and period (s).
    pub ultimate: UltimateGain,
    /// The reference loop's integrator gain `K_ref`, rad/s per V.
    pub integrator_gain: f64,
}

impl HardwareReference {
    /// From the presets: the identified ultimate point (preset `hardware_gains`), `K_ref`
    /// on the chapter 3 rig (SEM, 7.6 bar, 4.54 kg, presets `silicone_bundle`,
    /// `arm_rig`).
    pub fn from_presets() -> Result<Self> {
        static CACHE: std::sync::OnceLock<HardwareReference> = std::sync::OnceLock::new();
        if let Some(h) = CACHE.get() {
            return Ok(*h);
        }
        let mut bundle = BundleParams::try_silicone_bundle()?;
        let n = bundle.fiber_count();
        bundle = bundle.with_layout(1, n);
        bundle.supply = crate::physics::supply::SupplyParams::ideal(crate::units::bar(7.6));
        let arm = ArmParams::rig(4.54)?;
        let h = Self::on(&bundle, &arm, hardware_gains()?.ultimate()?)?;
        Ok(*CACHE.get_or_init(|| h))
    }

    /// On a chapter 3 plant (`bundle` all on one valve, `arm` with its load) whose PI's
    /// hardware ultimate point is `ultimate`.
    pub fn on(bundle: &BundleParams, arm: &ArmParams, ultimate: UltimateGain) -> Result<Self> {
        let k = loop_integrator_gain(bundle, arm, bundle.fiber_count(), CHAPTER3_TUNING_ANGLE)?;
        Ok(Self {
            ultimate,
            integrator_gain: k,
        })
    }

    /// The hardware ultimate point of a loop whose plant has integrator gain `k`.
    pub fn ultimate_for(&self, k: f64) -> Result<UltimateGain> {
        error::positive("integrator_gain", k)?;
        Ok(UltimateGain {
            gain: self.ultimate.gain * self.integrator_gain / k,
            period: self.ultimate.period,
        })
    }

    /// Tyreus-Luyben gains of the loop of `fibers` active fibers of `bundle` holding `arm`
    /// (its load) at `theta`.
    pub fn loop_gains(
        &self,
        bundle: &BundleParams,
        arm: &ArmParams,
        fibers: usize,
        theta: f64,
    ) -> Result<PiGains> {
        let k = loop_integrator_gain(bundle, arm, fibers, theta)?;
        Ok(tyreus_luyben_pi(self.ultimate_for(k)?))
    }

    /// The chapter 2 lift's gain table on `bundle` and `arm` for `recruitment`: the SEM's
    /// loop (every fiber) at [`tuning_angle`]`(None)`; RL`i` (`i` units) at
    /// [`tuning_angle`]`(Some(i))`, one set per level (variable) or the level's (fixed).
    pub fn lift_table(
        &self,
        bundle: &BundleParams,
        arm: &ArmParams,
        recruitment: &RecruitmentParams,
    ) -> Result<GainTable<PiGains>> {
        let k = bundle.fibers_per_unit;
        let level = |i: usize| self.loop_gains(bundle, arm, i * k, tuning_angle(Some(i)));
        Ok(match recruitment {
            RecruitmentParams::Sem => GainTable::uniform(self.loop_gains(
                bundle,
                arm,
                bundle.fiber_count(),
                tuning_angle(None),
            )?),
            RecruitmentParams::Variable(_) => {
                GainTable::per_level((1..=bundle.units).map(level).collect::<Result<_>>()?)
            }
            RecruitmentParams::Fixed { level: l } => GainTable::uniform(level(*l)?),
        })
    }
}

/// The feedforward model of the rig: the bundle's fiber geometry (effective braid angle
/// 29.7 deg, sec 3.4.1), the arm's `R` and `theta_0` (Eq 3.2), the valve's `c_v`, and the
/// nominal supply pressure for `K_q0` (Eq 3.5).
pub fn rig_feedforward(bundle: &BundleParams, arm: &ArmParams) -> FeedforwardParams {
    FeedforwardParams {
        geometry: bundle.geometry,
        lever_arm: arm.lever_arm,
        theta0: arm.theta0,
        flow_coefficient: bundle.valve.cv,
        supply_pressure: bundle.supply.pressure,
    }
}

/// Inner pressure gain of the cascade for `bundle`'s valve: the inverse of the valve's
/// pressure sensitivity at the supply pressure (sec 3.3.3), derived from the valve's
/// flow law ([`cascade::pressure_sensitivity`]) when the valve model leaks at
/// null; for an ideal critically centred valve (no leakage: infinite sensitivity) the
/// Moog G761 datasheet value, 30 % of `P_S` per 1 % of the rated 10 V input, is used.
pub fn rig_inner_gain(bundle: &BundleParams) -> f64 {
    let ps = bundle.supply.pressure;
    let pt = bundle.supply.tank_pressure;
    let v = &bundle.valve;
    let kp = cascade::pressure_sensitivity(|u, p| v.flow(u, p, ps, pt), ps)
        .unwrap_or_else(|_| cascade::datasheet_pressure_sensitivity(ps, 0.3, 1.0, v.command_limit));
    cascade::inner_gain(kp)
}

/// The chapter 3 controller `kind` with the preset's gains for `bundle` and `arm`.
pub fn chapter3_controller(
    kind: ControllerKind,
    bundle: &BundleParams,
    arm: &ArmParams,
) -> Result<ControllerParams> {
    chapter3_controller_with(kind, bundle, arm, GainSet::SimulatedTuning)
}

/// [`chapter3_controller`] for the gain set `set`: the hardware set's PI from its
/// identified ultimate point, the cascade's outer loop from `r` times its simulated
/// ultimate gain at its simulated period (module docs); the inner pressure gain kept.
pub fn chapter3_controller_with(
    kind: ControllerKind,
    bundle: &BundleParams,
    arm: &ArmParams,
    set: GainSet,
) -> Result<ControllerParams> {
    let g = rig_gains()?.chapter3;
    let (pi, outer) = match set {
        GainSet::SimulatedTuning => (
            g.pi.gains("V/rad", "V/rad/s")?,
            g.cascade_outer.gains("Pa/rad", "Pa/rad/s")?,
        ),
        GainSet::HardwareUltimateGain => {
            let hw = hardware_gains()?.ultimate()?;
            let outer_sim = g.cascade_outer.ultimate(GAINS_PRESET, "Pa/rad")?;
            (
                tyreus_luyben_pi(hw),
                tyreus_luyben_pi(UltimateGain {
                    gain: set.ratio()? * outer_sim.gain,
                    period: outer_sim.period,
                }),
            )
        }
    };
    let pi = GainTable::uniform(pi);
    let ff = rig_feedforward(bundle, arm);
    Ok(match kind {
        ControllerKind::Pi => ControllerParams::Pi { gains: pi },
        ControllerKind::PiFeedforward => ControllerParams::PiFeedforward {
            gains: pi,
            feedforward: ff,
        },
        ControllerKind::PiPFeedforward => ControllerParams::PiPFeedforward(CascadeParams {
            outer: GainTable::uniform(outer),
            inner: GainTable::uniform(g.cascade_inner.si(
                GAINS_PRESET,
                "chapter3.cascade_inner",
                "V/Pa",
            )?),
            feedforward: ff,
            max_pressure_reference: bundle.supply.pressure,
        }),
    })
}

/// Name of the compiled-in preset of the hardware gain set.
pub const HARDWARE_GAINS_PRESET: &str = "hardware_gains";

/// Which tuned gains the rig's controllers use.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum GainSet {
    /// Tyreus-Luyben from the simulated ultimate-gain tests (preset `controller_gains`).
    #[default]
    SimulatedTuning,
    /// Tyreus-Luyben from the hardware's ultimate gain, `r K_u,sim` with the simulated
    /// `P_u` (preset `hardware_gains`, `r` identified from Fig 3.11).
    HardwareUltimateGain,
}

impl GainSet {
    /// The set with integer code `code` (FMU parameter `controller.gain_set`):
    /// 0 simulated tuning, 1 hardware ultimate gain; `name` names the parameter in the
    /// error.
    pub fn from_code(name: &str, code: i64) -> Result<Self> {
        match code {
            0 => Ok(Self::SimulatedTuning),
            1 => Ok(Self::HardwareUltimateGain),
            c => Err(error::out_of_range(
                name,
                c as f64,
                "0 (simulated tuning) or 1 (hardware ultimate gain)",
            )),
        }
    }

    /// Integer code of the set (inverse of [`GainSet::from_code`]).
    pub fn code(self) -> i64 {
        match self {
            Self::SimulatedTuning => 0,
            Self::HardwareUltimateGain => 1,
        }
    }

    /// `r = K_u,hw / K_u,sim` of the chapter 3 PI: 1 for the simulated tuning; for the
    /// hardware set the identified ultimate gain over the simulated one (preset
    /// `controller_gains`). The cascade's outer loop takes `r` times its simulated
    /// ultimate gain.
    pub fn ratio(self) -> Result<f64> {
        match self {
            Self::SimulatedTuning => Ok(1.0),
            Self::HardwareUltimateGain => {
                let sim = rig_gains()?.chapter3.pi.ultimate(GAINS_PRESET, "V/rad")?;
                Ok(hardware_gains()?.ultimate()?.gain / sim.gain)
            }
        }
    }
}

/// The preset `hardware_gains`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct HardwareGains {
    /// `K_u,hw` of the chapter 3 PI loop, V/rad, with how it was identified.
    pub ultimate_gain: Quantity,
    /// `P_u,hw`, s.
    pub ultimate_period: Quantity,
    /// The point `K_u,hw` is identified from: the PI's amplitude ratio at
    /// [`HardwareGains::fitted_frequency`], dB (Fig 3.11: -11 dB).
    pub fitted_amplitude: Quantity,
    /// Frequency of the magnitude point (Fig 3.11: 1 Hz).
    pub fitted_frequency: Quantity,
    /// Resulting chapter 3 PI loop, recorded for the reader; the model computes it from
    /// the ultimate point.
    pub chapter3_pi: TunedLoop,
    /// Resulting outer loop of the cascade (`r` times the simulated ultimate gain, at the
    /// simulated period), recorded for the reader.
    pub chapter3_cascade_outer: TunedLoop,
}

impl HardwareGains {
    /// The identified ultimate point, checked positive and finite.
    pub fn ultimate(&self) -> Result<UltimateGain> {
        let gain = self
            .ultimate_gain
            .si(HARDWARE_GAINS_PRESET, "ultimate_gain", "V/rad")?;
        let period = self
            .ultimate_period
            .si(HARDWARE_GAINS_PRESET, "ultimate_period", "s")?;
        for (name, v) in [("ultimate_gain", gain), ("ultimate_period", period)] {
            if v <= 0.0 {
                return Err(ModelError::Preset {
                    preset: HARDWARE_GAINS_PRESET.to_string(),
                    message: format!("`{name}` must be positive, got {v}"),
                });
            }
        }
        Ok(UltimateGain { gain, period })
    }
}

/// Parses the compiled-in preset `hardware_gains`.
pub fn hardware_gains() -> Result<HardwareGains> {
    static CACHE: std::sync::OnceLock<HardwareGains> = std::sync::OnceLock::new();
    presets::load_cached(&CACHE, HARDWARE_GAINS_PRESET)
}
