//! The flat parameter set the bundle's FMI parameters write ([`FmuParams`], SI units,
//! defaults the chapter 2 rig) and how the nested `SystemParams` of
//! `hydromuscle_models::system` is built from it: bundle, arm, recruitment, controller
//! (with its gain source and gain set) and reference.

use hydromuscle_models::control::ControllerKind;
use hydromuscle_models::control::ControllerParams;
use hydromuscle_models::control::MpcParams;
use hydromuscle_models::control::cascade::CascadeParams;
use hydromuscle_models::control::feedforward::FeedforwardParams;
use hydromuscle_models::control::gain_table::GainTable;
use hydromuscle_models::control::pi::PiGains;
use hydromuscle_models::control::{AntiWindup, ControlOptions, FeedforwardEntry};
use hydromuscle_models::error::{self, Result};
use hydromuscle_models::physics::arm::ArmParams;
use hydromuscle_models::physics::bundle::BundleParams;
use hydromuscle_models::physics::fluid::FluidKind;
use hydromuscle_models::physics::force::{ForceCorrection, ForceLaw, StrainCorrection};
use hydromuscle_models::physics::supply::SupplyModel;
use hydromuscle_models::recruitment::{RecruitmentParams, RecruitmentThresholds};
use hydromuscle_models::reference::{ReferenceParams, SineReference, SmoothStepReference};
use hydromuscle_models::studies::mpc_recruitment::{self, MpcKnowledge};
use hydromuscle_models::studies::rig_gains::{self, GainSet};
use hydromuscle_models::system::{CommandSource, PlantMode, SystemParams};
use serde::{Deserialize, Serialize};

use crate::bundle::config::{MAX_FIBERS, MAX_UNITS};

/// `controller.mode` of an external controller: each unit's valve command is an input
/// (`unit[k].valve_command_input`, V, in +-10 V, -5 V vents, Table 2.1).
pub const EXTERNAL_CONTROLLER: i32 = 3;

/// Where the controller's gains come from (`controller.gain_source`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GainSource {
    /// The `controller.level[i].*` parameters.
    Parameters = 0,
    /// The rig's tuning for this configuration (the default): with PI
    /// (`controller.mode` 0) the rig preset's chapter 2 lift tuning for `arm.load_mass`
    /// (nearest tuned load) and the recruitment mode (the SEM's set, one set per level, or
    /// the fixed level's); with the feedforward controllers the chapter 3 tuning (the
    /// only one the rig has for them).
    Chapter2Lift = 1,
    /// The rig preset's chapter 3 tuning (SEM at 7.6 bar, 4.54 kg) for `controller.mode`,
    /// with the feedforward and inner gain derived from this bundle and arm.
    Chapter3 = 2,
}

/// The flat parameter set the FMI parameters write (SI units); [`FmuParams::system_params`]
/// builds the nested `SystemParams` from it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FmuParams {
    /// Motor units `N`.
    pub units: i32,
    /// Fibers per unit `k`.
    pub fibers_per_unit: i32,
    /// Fiber radius `r0`, m.
    pub r0: f64,
    /// Active length `l0`, m.
    pub l0: f64,
    /// Braid angle `alpha0`, rad.
    pub alpha0: f64,
    /// Contraction branch `kappa_F` (Eq 2.14).
    pub contraction_kappa_f: f64,
    /// Contraction branch `a_kappa_eps`.
    pub contraction_kappa_eps_a: f64,
    /// Contraction branch `b_kappa_eps`, 1/Pa.
    pub contraction_kappa_eps_b: f64,
    /// Extension branch `kappa_F`.
    pub extension_kappa_f: f64,
    /// Extension branch `a_kappa_eps`.
    pub extension_kappa_eps_a: f64,
    /// Extension branch `b_kappa_eps`, 1/Pa.
    pub extension_kappa_eps_b: f64,
    /// Activation pressure, Pa.
    pub activation_pressure: f64,
    /// Post-buckling force, N.
    pub post_buckling_force: f64,
    /// Fluid kind (0 oil, 1 water, 2 air).
    pub fluid_kind: i32,
    /// Liquid bulk modulus, Pa.
    pub bulk_modulus: f64,
    /// Entrained air fraction.
    pub air_fraction: f64,
    /// Supply model (0 ideal, 1 droop, 2 pump + relief, 3 load sensing).
    pub supply_model: i32,
    /// Supply pressure, Pa.
    pub supply_pressure: f64,
    /// Droop fraction at the rated flow.
    pub supply_droop: f64,
    /// Rated flow of the droop model, m^3/s.
    pub supply_rated_flow: f64,
    /// Pump flow, m^3/s.
    pub pump_flow: f64,
    /// Relief resistance, Pa/(m^3/s).
    pub relief_resistance: f64,
    /// Load-sensing margin, Pa.
    pub load_sensing_margin: f64,
    /// Valve orifice coefficient, m^3/s/V/sqrt(Pa).
    pub valve_cv: f64,
    /// Valve bandwidth, Hz.
    pub valve_bandwidth: f64,
    /// Valve laminar leakage, m^3/s/Pa.
    pub valve_leakage: f64,
    /// Cracking pressure of each unit line's relief valve, Pa (0: none).
    pub relief_pressure: f64,
    /// Override gain of the relief valves, m^3/s/Pa.
    pub relief_gain: f64,
    /// Recruitment mode (0 SEM, 1 variable, 2 fixed).
    pub recruitment_mode: i32,
    /// Fixed level (mode 2).
    pub fixed_level: i32,
    /// Upshift threshold fraction of P_S.
    pub upshift_fraction: f64,
    /// Post-downshift fraction of P_S.
    pub post_downshift_fraction: f64,
    /// Minimum dwell between shifts, s.
    pub min_dwell: f64,
    /// Time constant of the low-pass filter on the pressures the recruitment machine
    /// reads, s (0: unfiltered, the seed's; default: the rig configuration's 20 ms).
    pub pressure_filter: f64,
    /// Pre-fill threshold, fraction of P_S (0: off; future direction 4).
    pub prefill_threshold: f64,
    /// Pressure the pre-filled next unit is held at, fraction of P_S.
    pub prefill_pressure: f64,
    /// Controller mode (0 PI, 1 PI+FF, 2 PI-P+FF, 3 external: the per-unit valve
    /// commands are inputs, [`EXTERNAL_CONTROLLER`]; 4 MPC planning the recruitment).
    pub controller_mode: i32,
    /// With the external controller (mode 3): the recruitment level is an input too
    /// (otherwise the bundle's own state machine observes the pressures and reports it).
    pub external_level: bool,
    /// MPC (mode 4): energy weight, rad^2 s / J.
    pub mpc_energy_weight: f64,
    /// MPC: cost of one shift, rad^2 s.
    pub mpc_shift_weight: f64,
    /// MPC: prediction horizon, s.
    pub mpc_horizon: f64,
    /// MPC: steps over the horizon.
    pub mpc_steps: i32,
    /// MPC: re-plan period, s.
    pub mpc_period: f64,
    /// MPC: inner 1 kHz loop on the angle's deviation from the plan, V/rad.
    pub mpc_inner_gain: f64,
    /// MPC: the controller's load estimate over `arm.load_mass` (1: exact).
    pub mpc_load_factor: f64,
    /// MPC: whether the controller's model knows the arm's own weight (the arm
    /// parameters' `m_a g l_a`; off: 0 N m, the disturbance estimate absorbs it).
    pub mpc_arm_weight_known: bool,
    /// Where the gains come from: 0 the `controller.level[i].*` parameters, 1 the rig
    /// preset's chapter 2 lift tuning for this load and recruitment, 2 the rig preset's
    /// chapter 3 tuning for this controller mode ([`GainSource`]).
    pub gain_source: i32,
    /// Gain set (0 simulated tuning; 1 hardware ultimate gain: the PI and outer-loop
    /// gains of whichever source times the models' `r`, `studies::rig_gains`).
    pub gain_set: i32,
    /// Anti-windup (`controller.anti_windup`): 0 none (the seed's), 1 conditional
    /// integration.
    pub anti_windup: i32,
    /// Hold the integral while an active unit is at the supply pressure.
    pub pressure_saturation_hold: bool,
    /// Limit the cascade's pressure reference to `[0, P_S]`.
    pub limit_pressure_reference: bool,
    /// Where the feedforward enters the cascade (0 valve, 1 pressure reference).
    pub feedforward_entry: i32,
    /// Per-level PI kp, V/rad.
    pub pi_kp: [f64; MAX_UNITS],
    /// Per-level PI ki, V/(rad s).
    pub pi_ki: [f64; MAX_UNITS],
    /// Per-level outer kp, Pa/rad.
    pub outer_kp: [f64; MAX_UNITS],
    /// Per-level outer ki, Pa/(rad s).
    pub outer_ki: [f64; MAX_UNITS],
    /// Per-level inner gain, V/Pa.
    pub inner: [f64; MAX_UNITS],
    /// Controller period, s.
    pub control_period: f64,
    /// Reference mode (0 external, 1 sine, 2 smooth step, 3 constant).
    pub reference_mode: i32,
    /// Sine offset, rad.
    pub sine_offset: f64,
    /// Sine amplitude, rad.
    pub sine_amplitude: f64,
    /// Sine frequency, Hz.
    pub sine_frequency: f64,
    /// Sine phase, rad.
    pub sine_phase: f64,
    /// Step centre, rad.
    pub step_center: f64,
    /// Step height, rad.
    pub step_height: f64,
    /// Step time, s.
    pub step_time: f64,
    /// Step rise time, s.
    pub step_rise_time: f64,
    /// Constant reference, rad.
    pub constant_angle: f64,
    /// Start-up ramp from the initial arm angle to the reference, s (0: none).
    pub startup_ramp: f64,
    /// Plant mode (0 external, 1 built-in arm).
    pub plant_mode: i32,
    /// Whether chords come from the inputs (external plant).
    pub external_chords: bool,
    /// Load mass, kg.
    pub load_mass: f64,
    /// Load distance from the joint, m.
    pub load_distance: f64,
    /// Lever arm `R`, m.
    pub lever_arm: f64,
    /// Full-length angle `theta_0`, rad.
    pub theta0: f64,
    /// Mass of the arm itself (load excluded), kg.
    pub arm_mass: f64,
    /// Distance of the arm's centre of mass from the joint along the arm, m.
    pub arm_com_distance: f64,
    /// Arm inertia, kg m^2.
    pub arm_inertia: f64,
    /// Initial arm angle, rad.
    pub initial_angle: f64,
}

fn law_constants(law: &ForceLaw) -> (f64, f64, f64) {
    let kf = match law.kappa_f {
        ForceCorrection::Constant { kappa_f } => kappa_f,
        _ => 1.0,
    };
    let (a, b) = match law.kappa_eps {
        StrainCorrection::Exponential { a, b } => (a, b),
        _ => (0.0, 0.0),
    };
    (kf, a, b)
}

impl Default for FmuParams {
    /// The chapter 2 rig: silicone bundle (3 units x 2 fibers), 827 kPa, 4.54 kg on the
    /// built-in arm, variable recruitment, PI-P+FF, the 1/4 Hz lift of sec 2.6.1.
    fn default() -> Self {
        let b = BundleParams::silicone_bundle();
        let arm = ArmParams::rig(4.54).expect("compiled-in arm preset is valid (tested)");
        let (ckf, ca, cb) = law_constants(&b.force.contraction);
        let (ekf, ea, eb) = law_constants(&b.force.extension);
        let mpc_default = MpcParams::with_model(
            mpc_recruitment::rig_mpc_model(&b, &arm, &MpcKnowledge::default())
                .expect("compiled-in bundle and arm presets give a valid MPC model (tested)"),
        );
        let sine = SineReference::chapter2_lift();
        let (mut droop, mut rated, mut pump, mut relief, mut margin) =
            (0.1, 1.0e-4, 1.0e-4, 1.0e9, 1.0e5);
        match b.supply.model {
            SupplyModel::Droop {
                droop: d,
                rated_flow,
            } => (droop, rated) = (d, rated_flow),
            SupplyModel::FixedPumpRelief {
                pump_flow,
                relief_resistance,
            } => (pump, relief) = (pump_flow, relief_resistance),
            SupplyModel::LoadSensing { margin: m } => margin = m,
            SupplyModel::Ideal => {}
        }
        // Gains: the rig's tuned preset (models `studies::rig_gains`): chapter 2 PI per
        // recruitment level at 4.54 kg (Tyreus-Luyben from simulated ultimate-gain tests),
        // chapter 3 cascade outer loop, inner gain from the valve's pressure sensitivity.
        let pi = rig_gains::chapter2_pi_with(
            4.54,
            &RecruitmentParams::seed_variable(b.units),
            GainSet::HardwareUltimateGain,
        )
        .expect("compiled-in gains presets are valid (tested)");
        let outer = match rig_gains::chapter3_controller_with(
            ControllerKind::PiPFeedforward,
            &b,
            &arm,
            GainSet::HardwareUltimateGain,
        )
        .expect("compiled-in gains presets are valid (tested)")
        {
            ControllerParams::PiPFeedforward(c) => *c.outer.lookup(0),
            _ => unreachable!("chapter3_controller_with(PiPFeedforward) is a cascade"),
        };
        let inner = rig_gains::rig_inner_gain(&b);
        let level = |i: usize| pi.levels[i.min(pi.levels.len() - 1)];
        Self {
            units: b.units as i32,
            fibers_per_unit: b.fibers_per_unit as i32,
            r0: b.geometry.r0,
            l0: b.geometry.l0,
            alpha0: b.geometry.alpha0,
            contraction_kappa_f: ckf,
            contraction_kappa_eps_a: ca,
            contraction_kappa_eps_b: cb,
            extension_kappa_f: ekf,
            extension_kappa_eps_a: ea,
            extension_kappa_eps_b: eb,
            activation_pressure: b.fiber.activation_pressure,
            post_buckling_force: b.fiber.post_buckling_force,
            fluid_kind: match b.fluid.kind {
                FluidKind::HydraulicOil => 0,
                FluidKind::Water => 1,
                FluidKind::Air => 2,
            },
            bulk_modulus: b.fluid.liquid_bulk_modulus,
            air_fraction: b.fluid.air_fraction,
            supply_model: match b.supply.model {
                SupplyModel::Ideal => 0,
                SupplyModel::Droop { .. } => 1,
                SupplyModel::FixedPumpRelief { .. } => 2,
                SupplyModel::LoadSensing { .. } => 3,
            },
            supply_pressure: b.supply.pressure,
            supply_droop: droop,
            supply_rated_flow: rated,
            pump_flow: pump,
            relief_resistance: relief,
            load_sensing_margin: margin,
            valve_cv: b.valve.cv,
            valve_bandwidth: b.valve.bandwidth,
            valve_leakage: b.valve.leakage,
            relief_pressure: b.valve.relief_pressure,
            relief_gain: b.valve.relief_gain,
            recruitment_mode: 1,
            fixed_level: 1,
            upshift_fraction: hydromuscle_models::recruitment::SEED_UPSHIFT_FRACTION,
            post_downshift_fraction: hydromuscle_models::recruitment::SEED_POST_DOWNSHIFT_FRACTION,
            min_dwell: 0.0,
            pressure_filter: hydromuscle_models::studies::system_presets::RIG_PRESSURE_FILTER,
            prefill_threshold: 0.0,
            prefill_pressure: hydromuscle_models::recruitment::DEFAULT_PREFILL_PRESSURE,
            controller_mode: 0,
            external_level: false,
            gain_source: GainSource::Chapter2Lift as i32,
            gain_set: GainSet::HardwareUltimateGain.code() as i32,
            anti_windup: AntiWindup::None.code() as i32,
            pressure_saturation_hold: false,
            limit_pressure_reference: false,
            feedforward_entry: FeedforwardEntry::Valve.code() as i32,
            mpc_energy_weight: mpc_default.energy_weight,
            mpc_shift_weight: mpc_default.shift_weight,
            mpc_horizon: mpc_default.horizon,
            mpc_steps: mpc_default.steps as i32,
            mpc_period: mpc_default.period,
            mpc_inner_gain: mpc_default.inner_gain,
            mpc_load_factor: 1.0,
            mpc_arm_weight_known: true,
            pi_kp: std::array::from_fn(|i| level(i).kp),
            pi_ki: std::array::from_fn(|i| level(i).ki),
            outer_kp: [outer.kp; MAX_UNITS],
            outer_ki: [outer.ki; MAX_UNITS],
            inner: [inner; MAX_UNITS],
            control_period: 1e-3,
            reference_mode: 1,
            sine_offset: sine.offset,
            sine_amplitude: sine.amplitude,
            sine_frequency: sine.frequency,
            sine_phase: sine.phase,
            step_center: (-10.0f64).to_radians(),
            step_height: 10.0f64.to_radians(),
            step_time: 2.0,
            step_rise_time: 0.25,
            constant_angle: (-10.0f64).to_radians(),
            startup_ramp: hydromuscle_models::studies::system_presets::STARTUP_RAMP,
            plant_mode: 1,
            external_chords: false,
            load_mass: arm.load_mass,
            load_distance: arm.load_distance,
            lever_arm: arm.lever_arm,
            theta0: arm.theta0,
            arm_mass: arm.arm_mass,
            arm_com_distance: arm.arm_com_distance,
            arm_inertia: arm.arm_inertia,
            initial_angle: arm.initial_angle,
        }
    }
}

impl FmuParams {
    /// Number of recruitment levels of the configured bundle.
    pub fn levels(&self) -> usize {
        if self.recruitment_mode == 0 {
            1
        } else {
            self.units.max(1) as usize
        }
    }

    fn bundle(&self) -> Result<BundleParams> {
        let units = self.units as usize;
        let fpu = self.fibers_per_unit as usize;
        if units * fpu > MAX_FIBERS {
            return Err(error::out_of_range(
                "bundle.fibers_per_unit",
                fpu as f64,
                &format!(
                    "bundle.units x bundle.fibers_per_unit = {} exceeds the {MAX_FIBERS} fibers the FMU has variables for",
                    units * fpu
                ),
            ));
        }
        let mut b = BundleParams::silicone_bundle();
        b = if self.recruitment_mode == 0 {
            b.with_layout(1, units * fpu)
        } else {
            b.with_layout(units, fpu)
        };
        b.geometry.r0 = self.r0;
        b.geometry.l0 = self.l0;
        b.geometry.alpha0 = self.alpha0;
        b.force.contraction = ForceLaw {
            kappa_f: ForceCorrection::Constant {
                kappa_f: self.contraction_kappa_f,
            },
            kappa_eps: StrainCorrection::Exponential {
                a: self.contraction_kappa_eps_a,
                b: self.contraction_kappa_eps_b,
            },
        };
        b.force.extension = ForceLaw {
            kappa_f: ForceCorrection::Constant {
                kappa_f: self.extension_kappa_f,
            },
            kappa_eps: StrainCorrection::Exponential {
                a: self.extension_kappa_eps_a,
                b: self.extension_kappa_eps_b,
            },
        };
        b.fiber.activation_pressure = self.activation_pressure;
        b.fiber.post_buckling_force = self.post_buckling_force;
        b.fluid.kind = match self.fluid_kind {
            0 => FluidKind::HydraulicOil,
            1 => FluidKind::Water,
            _ => FluidKind::Air,
        };
        b.fluid.liquid_bulk_modulus = self.bulk_modulus;
        b.fluid.air_fraction = self.air_fraction;
        b.supply.pressure = self.supply_pressure;
        b.supply.model = match self.supply_model {
            0 => SupplyModel::Ideal,
            1 => SupplyModel::Droop {
                droop: self.supply_droop,
                rated_flow: self.supply_rated_flow,
            },
            2 => SupplyModel::FixedPumpRelief {
                pump_flow: self.pump_flow,
                relief_resistance: self.relief_resistance,
            },
            _ => SupplyModel::LoadSensing {
                margin: self.load_sensing_margin,
            },
        };
        b.valve.cv = self.valve_cv;
        b.valve.bandwidth = self.valve_bandwidth;
        b.valve.leakage = self.valve_leakage;
        b.valve.relief_pressure = self.relief_pressure;
        b.valve.relief_gain = self.relief_gain;
        Ok(b)
    }

    fn arm(&self) -> Result<ArmParams> {
        let mut a = ArmParams::rig(self.load_mass)?;
        a.load_distance = self.load_distance;
        a.lever_arm = self.lever_arm;
        a.theta0 = self.theta0;
        a.arm_mass = self.arm_mass;
        a.arm_com_distance = self.arm_com_distance;
        a.arm_inertia = self.arm_inertia;
        a.initial_angle = self.initial_angle;
        a.lower_stop = self.theta0;
        Ok(a)
    }

    /// How the controller handles its limits (the `controller.*` options; the defaults are
    /// the seed's, [`ControlOptions::seed`]).
    pub fn control_options(&self) -> Result<ControlOptions> {
        Ok(ControlOptions {
            anti_windup: AntiWindup::from_code("controller.anti_windup", self.anti_windup as i64)?,
            hold_at_pressure_saturation: self.pressure_saturation_hold,
            limit_pressure_reference: self.limit_pressure_reference,
            feedforward_entry: FeedforwardEntry::from_code(
                "controller.feedforward_entry",
                self.feedforward_entry as i64,
            )?,
        })
    }

    /// The controller from the mode, the gain source (`controller.gain_source`: the
    /// per-level gain parameters, or the rig preset's tuning for this configuration) and
    /// the gain set (`controller.gain_set`): the hardware ultimate gain scales the PI and
    /// outer-loop gains of the source by the models' `r = K_u,hw / K_u,sim`
    /// (Tyreus-Luyben redone from `r K_u` with the same `P_u`); the inner pressure gain
    /// is kept.
    pub fn controller(&self, recruitment: &RecruitmentParams) -> Result<ControllerParams> {
        match self.controller_mode {
            4 => return self.mpc_controller(),
            m if !(0..=3).contains(&m) => {
                return Err(error::out_of_range(
                    "controller.mode",
                    m as f64,
                    "must be 0 (PI), 1 (PI+FF), 2 (PI-P+FF), 3 (external) or 4 (MPC)",
                ));
            }
            _ => {}
        }
        let set = GainSet::from_code("controller.gain_set", self.gain_set as i64)?;
        if self.controller_mode == EXTERNAL_CONTROLLER {
            // Not run: the commands come from outside (the system holds a valid law).
            return Ok(self.controller_from_parameters());
        }
        match self.gain_source {
            0 => Ok(self.controller_from_parameters()),
            1 if self.controller_mode == 0 => Ok(ControllerParams::Pi {
                gains: rig_gains::chapter2_pi_with(self.load_mass, recruitment, set)?,
            }),
            1 | 2 => {
                let kind = match self.controller_mode {
                    0 => ControllerKind::Pi,
                    1 => ControllerKind::PiFeedforward,
                    _ => ControllerKind::PiPFeedforward,
                };
                rig_gains::chapter3_controller_with(kind, &self.bundle()?, &self.arm()?, set)
            }
            g => Err(error::out_of_range(
                "controller.gain_source",
                g as f64,
                "must be 0 (parameters), 1 (chapter 2 lift tuning) or 2 (chapter 3 tuning)",
            )),
        }
    }

    /// The MPC (mode 4) on the controller's model of this bundle and arm
    /// (`studies::mpc_recruitment::rig_mpc_model`, the load times
    /// `controller.mpc.load_factor`, the arm's weight where
    /// `controller.mpc.arm_weight_known`); errors name the `controller.mpc.*` parameter.
    fn mpc_controller(&self) -> Result<ControllerParams> {
        let named = |e: hydromuscle_models::ModelError| match e {
            hydromuscle_models::ModelError::OutOfRange {
                name,
                value,
                reason,
            } => hydromuscle_models::ModelError::OutOfRange {
                name: format!("controller.{name}"),
                value,
                reason,
            },
            hydromuscle_models::ModelError::NotFinite { name, value } => {
                hydromuscle_models::ModelError::NotFinite {
                    name: format!("controller.{name}"),
                    value,
                }
            }
            e => e,
        };
        let model = mpc_recruitment::rig_mpc_model(
            &self.bundle()?,
            &self.arm()?,
            &MpcKnowledge {
                load_factor: self.mpc_load_factor,
                arm_weight_known: self.mpc_arm_weight_known,
            },
        )
        .map_err(named)?;
        let mut m = MpcParams::with_model(model);
        m.energy_weight = self.mpc_energy_weight;
        m.shift_weight = self.mpc_shift_weight;
        m.horizon = self.mpc_horizon;
        if self.mpc_steps < 0 {
            return Err(error::out_of_range(
                "controller.mpc.steps",
                self.mpc_steps as f64,
                "must lie in 2..=40",
            ));
        }
        m.steps = self.mpc_steps as usize;
        m.shift_candidates = m.shift_candidates.min(m.steps.max(1));
        m.period = self.mpc_period;
        m.inner_gain = self.mpc_inner_gain;
        m.validate().map_err(named)?;
        Ok(ControllerParams::Mpc(Box::new(m)))
    }

    /// The controller from the per-level gain parameters, as they are (the gain set
    /// applies to the rig's tunings, not to gains given by hand).
    fn controller_from_parameters(&self) -> ControllerParams {
        let n = self.levels();
        let pi = GainTable::per_level(
            (0..n)
                .map(|i| PiGains {
                    kp: self.pi_kp[i],
                    ki: self.pi_ki[i],
                })
                .collect(),
        );
        let ff = FeedforwardParams {
            geometry: hydromuscle_models::physics::geometry::MuscleGeometry {
                r0: self.r0,
                l0: self.l0,
                alpha0: self.alpha0,
            },
            lever_arm: self.lever_arm,
            theta0: self.theta0,
            flow_coefficient: self.valve_cv,
            supply_pressure: self.supply_pressure,
        };
        match self.controller_mode {
            0 => ControllerParams::Pi { gains: pi },
            1 => ControllerParams::PiFeedforward {
                gains: pi,
                feedforward: ff,
            },
            _ => ControllerParams::PiPFeedforward(CascadeParams {
                outer: GainTable::per_level(
                    (0..n)
                        .map(|i| PiGains {
                            kp: self.outer_kp[i],
                            ki: self.outer_ki[i],
                        })
                        .collect(),
                ),
                inner: GainTable::per_level(self.inner[..n].to_vec()),
                feedforward: ff,
                max_pressure_reference: self.supply_pressure,
            }),
        }
    }

    /// The reference from the mode, after the start-up ramp (not for an external one).
    pub fn reference(&self) -> ReferenceParams {
        let main = self.main_reference();
        if self.startup_ramp > 0.0 && self.reference_mode != 0 {
            main.ramped_from(self.initial_angle, self.startup_ramp)
        } else {
            main
        }
    }

    fn main_reference(&self) -> ReferenceParams {
        match self.reference_mode {
            0 => ReferenceParams::External,
            1 => ReferenceParams::Sine(SineReference {
                offset: self.sine_offset,
                amplitude: self.sine_amplitude,
                frequency: self.sine_frequency,
                phase: self.sine_phase,
            }),
            2 => ReferenceParams::SmoothStep(SmoothStepReference {
                center: self.step_center,
                step: self.step_height,
                time: self.step_time,
                rise_time: self.step_rise_time,
            }),
            _ => ReferenceParams::Constant {
                angle: self.constant_angle,
            },
        }
    }

    /// The recruitment state machine's parameters.
    pub fn recruitment(&self) -> Result<RecruitmentParams> {
        Ok(match self.recruitment_mode {
            0 => RecruitmentParams::Sem,
            1 => {
                let mut t = RecruitmentThresholds::orderly(
                    self.units as usize,
                    self.upshift_fraction,
                    self.post_downshift_fraction,
                );
                t.min_dwell = self.min_dwell;
                t.pressure_filter = self.pressure_filter;
                t.prefill_threshold = self.prefill_threshold;
                t.prefill_pressure = self.prefill_pressure;
                RecruitmentParams::Variable(t)
            }
            _ => {
                if self.fixed_level > self.units {
                    return Err(error::out_of_range(
                        "recruitment.fixed_level",
                        self.fixed_level as f64,
                        "must not exceed bundle.units",
                    ));
                }
                RecruitmentParams::Fixed {
                    level: self.fixed_level as usize,
                }
            }
        })
    }

    /// The recruitment, controller and reference modes by name ("recruitment variable,
    /// controller PI-P+FF, reference sine"), for the configuration line each model logs
    /// at initialisation.
    pub fn describe_modes(&self) -> String {
        let s = |m: i32, names: &[&'static str]| names.get(m as usize).copied().unwrap_or("?");
        format!(
            "recruitment {}, controller {}, reference {}",
            s(self.recruitment_mode, &["SEM", "variable", "fixed"]),
            s(
                self.controller_mode,
                &["PI", "PI+FF", "PI-P+FF", "external", "MPC"]
            ),
            s(
                self.reference_mode,
                &["external", "sine", "smooth step", "constant"]
            ),
        )
    }

    /// Where the valve commands come from: the recruitment controller, or the inputs
    /// with `controller.mode` = [`EXTERNAL_CONTROLLER`].
    pub fn command_source(&self) -> CommandSource {
        if self.controller_mode == EXTERNAL_CONTROLLER {
            CommandSource::External {
                external_level: self.external_level,
            }
        } else {
            CommandSource::Internal
        }
    }

    /// The nested `SystemParams` (validated by `System::new`, whose errors name the
    /// parameter).
    pub fn system_params(&self) -> Result<SystemParams> {
        let recruitment = self.recruitment()?;
        let controller = self.controller(&recruitment)?;
        Ok(SystemParams {
            bundle: self.bundle()?,
            arm: self.arm()?,
            recruitment,
            controller,
            reference: self.reference(),
            plant: if self.plant_mode == 0 {
                PlantMode::External
            } else {
                PlantMode::BuiltInArm
            },
            control_period: self.control_period,
            control_options: self.control_options()?,
            commands: self.command_source(),
        })
    }
}
