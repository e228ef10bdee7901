//! The closed-loop system the FMU wraps: bundle (valves, units, fibers, supply, energy
//! ledger) + recruitment state machine + angle controller + reference + optional
//! built-in reduced arm.
//!
//! Timing. The controller runs at its own sample instants `t_k = k T` (`T` =
//! [`SystemParams::control_period`], 1 ms on the rig, sec 3.2): it reads the measured
//! angle, the unit pressures and the supply pressure, updates the recruitment level,
//! and computes the valve commands, which are held (zero-order hold) until the next
//! instant. [`System::advance`] accepts any communication step `h >= 10 us` and steps the
//! plant between the sample instants that fall in it; a sample instant closer than
//! 10 us to the end of the communication step is taken at the start of the next one
//! (the bundle's smallest step), so no plant step is shorter than 10 us.
//!
//! Plant. With [`PlantMode::BuiltInArm`] the reduced arm ([`crate::physics::arm`]) closes the
//! loop: every fiber's chord is `l0 - x` with the stroke `x` of Eq 3.2 (all fibers share
//! the bundle's strain), and the bundle's total tension drives the arm. Each plant step
//! advances the arm with the tension at the start of the step, then the bundle with the
//! chords and chord rates at its end (staggered, symplectic-like coupling). With
//! [`PlantMode::External`] the measured angle and rate and each fiber's chord and chord
//! rate come from outside through [`System::set_inputs`] (a 3D plant, the testbed);
//! empty chord slices mean "derive the chords from the angle by Eq 3.2".
//!
//! Energy. Besides the bundle's [`EnergyLedger`], the system accumulates the two
//! integrals the thesis's efficiency uses: the positive mechanical work (Eq 2.19,
//! `F R cos(theta) theta_dot` where it is positive) and the fluid energy from the
//! supply rail (Eq 2.20, `P_S Q_S`).
//!
//! Layer 3 (above `physics` and `control`), with `reference` and `recruitment`: the
//! thesis's rig set-ups (`SystemParams::chapter2_lift`, `SystemParams::chapter3`) and
//! everything that runs a system for a figure are in `crate::studies`.
//!
//! ```
//! use hydromuscle_models::{ControllerKind, ReferenceParams, System, SystemParams};
//!
//! // The chapter 3 rig (six fibers on one valve, 7.6 bar, 4.54 kg) under PI, ramped
//! // from rest on the lower stop (-40 deg) towards 0 deg over the 4 s start-up ramp.
//! let reference = ReferenceParams::Constant { angle: 0.0 };
//! let mut system = System::new(SystemParams::chapter3(ControllerKind::Pi, reference)?)?;
//! let start = system.outputs().angle;
//! system.advance(1.0)?; // one communication step of 1 s; the controller samples at 1 kHz
//! let out = system.outputs();
//! assert!((out.time - 1.0).abs() < 1e-12);
//! assert_eq!(out.fiber_tension.len(), 6);
//! assert!(out.angle > start, "the bundle lifts the arm off its stop");
//! # Ok::<(), hydromuscle_models::ModelError>(())
//! ```

use serde::{Deserialize, Serialize};

use crate::control::mpc::MpcInputs;
use crate::control::{ControlInputs, ControlOutput, Controller, ControllerParams, ReferenceSample};
use crate::error::{self, ModelError, Result};
use crate::physics::arm::{Arm, ArmParams};
use crate::physics::bundle::{Bundle, BundleInputs, BundleParams};
use crate::physics::energy::EnergyLedger;
use crate::physics::supply::SupplyModel;
use crate::recruitment::{RecruitmentMachine, RecruitmentParams, ShiftEvent};
use crate::reference::ReferenceParams;

/// An active motor unit whose measured pressure is at least this fraction of the
/// measured supply pressure is saturated: its valve has (almost) no pressure drop left
/// to drive more flow (the orifice flow `~ sqrt(P_S - P)` is 20 % of the flow at
/// `P_S / 2` here), so the angle controller's integral stops winding up
/// ([`crate::control::ControlInputs::pressure_saturated`]). Without it the integral
/// grows while a newly recruited, buckled unit fills (the upshift lag of sec 2.6.1) and
/// throws the arm up when that unit pulls.
pub const PRESSURE_SATURATION_FRACTION: f64 = 0.98;

/// Smallest plant step, s (the bundle's lower limit).
pub const MIN_STEP: f64 = 1e-5;

/// Where the arm's motion comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlantMode {
    /// Angle, rate, chords and chord rates are inputs (a 3D plant outside).
    External,
    /// The reduced 1-DOF arm of [`crate::physics::arm`] is integrated inside.
    BuiltInArm,
}

/// Everything that defines a system.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SystemParams {
    /// The muscle bundle, its valves and supply.
    pub bundle: BundleParams,
    /// The reduced arm (integrated with [`PlantMode::BuiltInArm`]; with
    /// [`PlantMode::External`] only its geometry `R`, `theta_0` is used, to derive
    /// chords from the angle when none are given).
    pub arm: ArmParams,
    /// SEM, variable or fixed recruitment.
    pub recruitment: RecruitmentParams,
    /// Controller architecture and gains.
    pub controller: ControllerParams,
    /// Reference trajectory.
    pub reference: ReferenceParams,
    /// Built-in arm or external plant.
    pub plant: PlantMode,
    /// Controller sample period `T`, s (1 ms on the rig).
    pub control_period: f64,
}

impl SystemParams {
    /// Checks every part; errors name the parameter.
    pub fn validate(&self) -> Result<()> {
        self.bundle.validate()?;
        self.arm.validate()?;
        self.controller.validate()?;
        self.reference.validate()?;
        error::in_closed_range(
            "control_period",
            self.control_period,
            1e-4,
            0.1,
            "must lie in [0.1 ms, 100 ms]",
        )?;
        Ok(())
    }
}

/// Inputs from outside, held until the next call of [`System::set_inputs`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExternalInputs<'a> {
    /// Measured arm angle, rad (used with [`PlantMode::External`]).
    pub angle: f64,
    /// Measured angular rate, rad/s (used with [`PlantMode::External`]).
    pub angular_rate: f64,
    /// Chord of each fiber (distance between its attachment points), m; empty: derived
    /// from `angle` by Eq 3.2 (used with [`PlantMode::External`]).
    pub chords: &'a [f64],
    /// Chord rate of each fiber, m/s; empty: derived from `angle`, `angular_rate`.
    pub chord_rates: &'a [f64],
    /// Desired angle, rad (used with [`ReferenceParams::External`]).
    pub reference_angle: f64,
    /// Desired rate, rad/s (used with [`ReferenceParams::External`]).
    pub reference_rate: f64,
}

/// Everything the FMU exposes, at the current time.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SystemOutputs {
    /// Simulation time, s.
    pub time: f64,
    /// Desired angle at the latest controller sample, rad.
    pub reference_angle: f64,
    /// Desired rate at the latest controller sample, rad/s.
    pub reference_rate: f64,
    /// Arm angle (built-in arm) or measured angle (external), rad.
    pub angle: f64,
    /// Arm angular rate, rad/s.
    pub angular_rate: f64,
    /// Current recruitment level (number of active motor units).
    pub recruitment_level: usize,
    /// Number of recruitment shifts so far.
    pub shift_count: usize,
    /// Tension of each fiber, N.
    pub fiber_tension: Vec<f64>,
    /// Own (arc) length of each fiber, m.
    pub fiber_own_length: Vec<f64>,
    /// Chord of each fiber, m.
    pub fiber_chord: Vec<f64>,
    /// Whether each fiber is slack (buckled).
    pub fiber_slack: Vec<bool>,
    /// Gauge pressure of each motor unit, Pa.
    pub unit_pressure: Vec<f64>,
    /// Valve command of each unit (held since the latest sample), V.
    pub valve_command: Vec<f64>,
    /// Spool position of each valve, V equivalent.
    pub spool_position: Vec<f64>,
    /// Flow into each unit, m^3/s.
    pub unit_flow: Vec<f64>,
    /// Total tension of the bundle, N.
    pub total_tension: f64,
    /// Supply rail pressure, Pa.
    pub supply_pressure: f64,
    /// Flow from the supply rail, m^3/s.
    pub supply_flow: f64,
    /// Fluid power from the rail `P_S Q_S`, W.
    pub fluid_power: f64,
    /// Mechanical power of the bundle on its load `sum F_i (-chord_rate_i)`, W.
    pub mechanical_power: f64,
    /// Positive mechanical work since the start (Eq 2.19), J.
    pub positive_mechanical_work: f64,
    /// Fluid energy from the supply rail since the start (Eq 2.20), J.
    pub supply_energy: f64,
    /// Latest controller output.
    pub control: ControlOutput,
    /// The bundle's energy ledger.
    pub ledger: EnergyLedger,
}

/// The closed-loop system.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct System {
    params: SystemParams,
    bundle: Bundle,
    arm: Arm,
    recruitment: RecruitmentMachine,
    controller: Controller,
    time: f64,
    /// Index of the next controller sample (`t = k T`).
    next_sample: u64,
    commands: Vec<f64>,
    /// Unit pressures read at the latest sample (buffer), Pa.
    pressures: Vec<f64>,
    reference: ReferenceSample,
    external_reference: ReferenceSample,
    measured_angle: f64,
    measured_rate: f64,
    chords: Vec<f64>,
    chord_rates: Vec<f64>,
    external_chords: bool,
    shift_events: Vec<ShiftEvent>,
    shift_count: usize,
    positive_work: f64,
    supply_energy: f64,
    mechanical_power: f64,
    /// The reference over the MPC's horizon (buffer).
    #[serde(skip)]
    preview: Vec<ReferenceSample>,
}

impl System {
    /// A system at rest at `t = 0`: bundle unpressurised at full length, arm at its
    /// initial angle, controller integral zero, recruitment in its startup state.
    pub fn new(params: SystemParams) -> Result<Self> {
        params.validate()?;
        let bundle = Bundle::new(params.bundle.clone())?;
        let n_units = bundle.unit_count();
        let n_fibers = bundle.fiber_count();
        let recruitment = RecruitmentMachine::new(params.recruitment.clone(), n_units)?;
        let controller = Controller::new(params.controller.clone(), params.control_period)?;
        let arm = Arm::new(params.arm.clone())?;
        if let ControllerParams::Mpc(m) = &params.controller
            && m.model.units != n_units
        {
            return Err(error::out_of_range(
                "controller.mpc.model.units",
                m.model.units as f64,
                &format!("must equal the bundle's motor units ({n_units})"),
            ));
        }
        let l0 = Self::rest_length(&params.bundle);
        let (angle, rate) = (arm.angle(), arm.rate());
        let x = params.arm.stroke(angle);
        let mut s = Self {
            bundle,
            recruitment,
            controller,
            time: 0.0,
            next_sample: 0,
            commands: vec![0.0; n_units],
            pressures: vec![0.0; n_units],
            reference: ReferenceSample::default(),
            external_reference: ReferenceSample { angle, rate: 0.0 },
            measured_angle: angle,
            measured_rate: rate,
            chords: vec![l0 - x; n_fibers],
            chord_rates: vec![0.0; n_fibers],
            external_chords: false,
            shift_events: Vec::new(),
            shift_count: 0,
            positive_work: 0.0,
            supply_energy: 0.0,
            mechanical_power: 0.0,
            preview: Vec::new(),
            arm,
            params,
        };
        s.reference = s.params.reference.sample(0.0, s.external_reference);
        s.recruitment.valve_commands(0.0, &mut s.commands)?;
        Ok(s)
    }

    /// Rest (full) length `l0` of every fiber, m.
    fn rest_length(bundle: &BundleParams) -> f64 {
        bundle.geometry.l0
    }

    /// Parameters.
    pub fn params(&self) -> &SystemParams {
        &self.params
    }

    /// The bundle.
    pub fn bundle(&self) -> &Bundle {
        &self.bundle
    }

    /// The built-in arm (its state is meaningful with [`PlantMode::BuiltInArm`]).
    pub fn arm(&self) -> &Arm {
        &self.arm
    }

    /// Mutable access to the built-in arm (e.g. to start at an operating point).
    pub fn arm_mut(&mut self) -> &mut Arm {
        &mut self.arm
    }

    /// The controller.
    pub fn controller(&self) -> &Controller {
        &self.controller
    }

    /// Mutable access to the controller (e.g. to preset its integral).
    pub fn controller_mut(&mut self) -> &mut Controller {
        &mut self.controller
    }

    /// The recruitment state machine.
    pub fn recruitment(&self) -> &RecruitmentMachine {
        &self.recruitment
    }

    /// Replaces the controller (new architecture or gains), keeping the error
    /// integral when the new one is compatible; used by the tuning tests, which switch a
    /// settled loop to P-only.
    pub fn set_controller(&mut self, params: ControllerParams, keep_integral: bool) -> Result<()> {
        let integral = self.controller.integral();
        let mut c = Controller::new(params.clone(), self.params.control_period)?;
        if keep_integral {
            c.set_integral(integral)?;
        }
        self.controller = c;
        self.params.controller = params;
        Ok(())
    }

    /// Replaces the reference trajectory (takes effect at the next sample).
    pub fn set_reference(&mut self, reference: ReferenceParams) -> Result<()> {
        reference.validate()?;
        self.params.reference = reference;
        Ok(())
    }

    /// Current time, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Sets the external inputs; checks every value (NaN and wrong lengths are errors
    /// naming the input).
    pub fn set_inputs(&mut self, inputs: &ExternalInputs) -> Result<()> {
        error::finite("angle", inputs.angle)?;
        error::finite("angular_rate", inputs.angular_rate)?;
        error::finite("reference_angle", inputs.reference_angle)?;
        error::finite("reference_rate", inputs.reference_rate)?;
        let n = self.bundle.fiber_count();
        match (inputs.chords.len(), inputs.chord_rates.len()) {
            (0, 0) => {}
            (c, r) if c == n && r == n => {
                error::finite_slice("chords", inputs.chords, n)?;
                error::finite_slice("chord_rates", inputs.chord_rates, n)?;
                for (i, &c) in inputs.chords.iter().enumerate() {
                    if c <= 0.0 {
                        return Err(error::out_of_range(
                            &format!("chords[{i}]"),
                            c,
                            "must be > 0",
                        ));
                    }
                }
            }
            (c, r) => {
                let (name, got) = if c != n {
                    ("chords", c)
                } else {
                    ("chord_rates", r)
                };
                return Err(ModelError::WrongLength {
                    name: name.to_string(),
                    expected: n,
                    got,
                });
            }
        }
        self.external_reference = ReferenceSample {
            angle: inputs.reference_angle,
            rate: inputs.reference_rate,
        };
        if self.params.plant == PlantMode::External {
            self.measured_angle = inputs.angle;
            self.measured_rate = inputs.angular_rate;
            if inputs.chords.is_empty() {
                self.external_chords = false;
                self.chords_from_angle(inputs.angle, inputs.angular_rate);
            } else {
                self.external_chords = true;
                self.chords.copy_from_slice(inputs.chords);
                self.chord_rates.copy_from_slice(inputs.chord_rates);
            }
        }
        Ok(())
    }

    fn chords_from_angle(&mut self, angle: f64, rate: f64) {
        let x = self.params.arm.stroke(angle);
        self.chords_at_stroke(x, angle, rate);
    }

    /// Chords `l0 - x` and chord rates at the stroke `x = stroke(angle)` (m).
    fn chords_at_stroke(&mut self, x: f64, angle: f64, rate: f64) {
        let l0 = Self::rest_length(&self.params.bundle);
        let xd = self.params.arm.stroke_rate(angle, rate);
        self.chords.fill(l0 - x);
        self.chord_rates.fill(-xd);
    }

    /// Advances by the communication step `h` (s, `>= 10 us`): controller at its sample
    /// instants (zero-order hold), plant in between.
    pub fn advance(&mut self, h: f64) -> Result<()> {
        error::finite("h", h)?;
        if h < MIN_STEP {
            return Err(error::out_of_range(
                "h",
                h,
                "communication step must be >= 1e-5 s",
            ));
        }
        let t_end = self.time + h;
        let period = self.params.control_period;
        while t_end - self.time > 1e-12 {
            let t_sample = self.next_sample as f64 * period;
            if self.time >= t_sample - MIN_STEP * 0.999 {
                self.control_sample(t_sample)?;
                self.next_sample += 1;
                continue;
            }
            let mut seg_end = t_sample.min(t_end);
            if t_end - seg_end < MIN_STEP {
                seg_end = t_end;
            }
            let dt = seg_end - self.time;
            self.plant_step(dt)?;
            self.time = if seg_end == t_end { t_end } else { seg_end };
        }
        Ok(())
    }

    /// One controller sample at instant `t`.
    fn control_sample(&mut self, t: f64) -> Result<()> {
        if self.controller.mpc().is_some() {
            return self.mpc_sample(t);
        }
        self.reference = self.params.reference.sample(t, self.external_reference);
        let n_units = self.bundle.unit_count();
        let mut p = std::mem::take(&mut self.pressures);
        p.clear();
        p.extend((0..n_units).map(|u| self.bundle.unit_pressure(u)));
        let ps = self.bundle.supply_pressure();
        let ps_rec = self.recruitment_reference_pressure(ps);
        let shift = self.recruitment.update(t, &p, ps_rec);
        self.pressures = p;
        let p = &self.pressures;
        if let Some(ev) = shift? {
            self.shift_count += 1;
            self.shift_events.push(ev);
        }
        let level = self.recruitment.level();
        let fibers_per_unit = self.bundle.fiber_count() / n_units;
        let (angle, _rate) = match self.params.plant {
            PlantMode::BuiltInArm => (self.arm.angle(), self.arm.rate()),
            PlantMode::External => (self.measured_angle, self.measured_rate),
        };
        let inputs = ControlInputs {
            reference: self.reference,
            angle,
            pressure: self.recruitment.effective_pressure(p),
            gain_index: self.recruitment.gain_index(),
            active_fibers: level * fibers_per_unit,
            pressure_saturated: p[..level]
                .iter()
                .any(|&pu| pu >= PRESSURE_SATURATION_FRACTION * ps),
        };
        let out = self.controller.sample(&inputs);
        self.recruitment.valve_commands_with_prefill(
            out.command,
            &self.pressures,
            ps_rec,
            crate::control::VALVE_COMMAND_LIMIT,
            &mut self.commands,
        )?;
        Ok(())
    }

    /// One sample of the MPC (`crate::control::mpc`): it reads every unit's pressure and
    /// the reference over its horizon, chooses the level and writes every valve command.
    fn mpc_sample(&mut self, t: f64) -> Result<()> {
        self.reference = self.params.reference.sample(t, self.external_reference);
        let n_units = self.bundle.unit_count();
        self.pressures.clear();
        self.pressures
            .extend((0..n_units).map(|u| self.bundle.unit_pressure(u)));
        let ps = self.bundle.supply_pressure();
        let levels = self.recruitment.level_range();
        let angle = match self.params.plant {
            PlantMode::BuiltInArm => self.arm.angle(),
            PlantMode::External => self.measured_angle,
        };
        let Some(mpc) = self.controller.mpc_mut() else {
            return Ok(());
        };
        let (steps, dt) = (mpc.params().steps, mpc.params().step());
        self.preview.clear();
        for k in 0..=steps {
            self.preview.push(
                self.params
                    .reference
                    .sample(t + k as f64 * dt, self.external_reference),
            );
        }
        let out = mpc.sample(
            &MpcInputs {
                time: t,
                angle,
                unit_pressures: &self.pressures,
                supply_pressure: ps,
                preview: &self.preview,
                levels,
            },
            &mut self.commands,
        )?;
        let p_eff = self.recruitment.effective_pressure(&self.pressures);
        if let Some(ev) = self.recruitment.command_level(t, out.level, p_eff, ps)? {
            self.shift_count += 1;
            self.shift_events.push(ev);
        }
        self.controller.set_last_output(ControlOutput {
            command: out.command,
            feedforward: 0.0,
            feedback: out.command,
            pressure_reference: 0.0,
            error: self.reference.angle - angle,
        });
        Ok(())
    }

    /// The supply pressure the recruitment thresholds are fractions of: the measured
    /// rail pressure `ps` (sec 2.5.4), except with a load-sensing pump, whose rail
    /// follows the highest unit pressure plus a margin, so that every active unit sits
    /// near the measured rail whatever the load: there a unit saturates only when the
    /// rail reaches the pump's maximum pressure, which the thresholds then refer to.
    /// (Against the measured rail the machine climbed to the top level at 2.27 kg;
    /// regression test `load_sensing_supply_raises_lift_efficiency` in tests/thesis_ch2_lift.rs.)
    fn recruitment_reference_pressure(&self, ps: f64) -> f64 {
        match self.params.bundle.supply.model {
            SupplyModel::LoadSensing { .. } => self.params.bundle.supply.pressure,
            _ => ps,
        }
    }

    /// One plant step of `dt` with the held valve commands.
    fn plant_step(&mut self, dt: f64) -> Result<()> {
        let ps_before = self.bundle.supply_pressure();
        match self.params.plant {
            PlantMode::BuiltInArm => {
                let f = self.bundle.total_tension();
                let x0 = self.arm.stroke();
                self.arm.step(dt, f)?;
                let (angle, rate) = (self.arm.angle(), self.arm.rate());
                // the arm's stroke at its new angle (Eq 3.2), evaluated once for the
                // chords and the work
                let x = self.arm.stroke();
                self.chords_at_stroke(x, angle, rate);
                self.measured_angle = angle;
                self.measured_rate = rate;
                let work = f * (x - x0);
                self.mechanical_power = work / dt;
                if work > 0.0 {
                    self.positive_work += work;
                }
                self.bundle.step(
                    dt,
                    &BundleInputs {
                        valve_commands: &self.commands,
                        chords: &self.chords,
                        chord_rates: &self.chord_rates,
                    },
                )?;
            }
            PlantMode::External => {
                self.bundle.step(
                    dt,
                    &BundleInputs {
                        valve_commands: &self.commands,
                        chords: &self.chords,
                        chord_rates: &self.chord_rates,
                    },
                )?;
                let n = self.bundle.fiber_count();
                let mut p = 0.0;
                for i in 0..n {
                    p -= self.bundle.fiber_tension(i) * self.chord_rates[i];
                }
                self.mechanical_power = p;
                if p > 0.0 {
                    self.positive_work += p * dt;
                }
            }
        }
        let ps = 0.5 * (ps_before + self.bundle.supply_pressure());
        // Eq 2.20 with the pump's check valve: only flow taken from the rail counts
        // (crate::physics::energy)
        self.supply_energy += ps * self.bundle.supply_flow().max(0.0) * dt;
        Ok(())
    }

    /// Recruitment shifts since the last call (the FMU logs them).
    pub fn take_shift_events(&mut self) -> Vec<ShiftEvent> {
        std::mem::take(&mut self.shift_events)
    }

    /// Positive mechanical work since the start (Eq 2.19), J.
    pub fn positive_mechanical_work(&self) -> f64 {
        self.positive_work
    }

    /// Fluid energy drawn from the supply rail since the start (Eq 2.20), J.
    pub fn supply_energy(&self) -> f64 {
        self.supply_energy
    }

    /// Current outputs (allocates the per-fiber and per-unit vectors; see
    /// [`System::outputs_into`] to reuse them).
    pub fn outputs(&self) -> SystemOutputs {
        let mut o = SystemOutputs::default();
        self.outputs_into(&mut o);
        o
    }

    /// Writes the current outputs into `o`, reusing its vectors.
    pub fn outputs_into(&self, o: &mut SystemOutputs) {
        let b = &self.bundle;
        let (nf, nu) = (b.fiber_count(), b.unit_count());
        o.time = self.time;
        o.reference_angle = self.reference.angle;
        o.reference_rate = self.reference.rate;
        o.angle = self.measured_angle;
        o.angular_rate = self.measured_rate;
        o.recruitment_level = self.recruitment.level();
        o.shift_count = self.shift_count;
        o.fiber_tension.clear();
        o.fiber_tension.extend((0..nf).map(|i| b.fiber_tension(i)));
        o.fiber_own_length.clear();
        o.fiber_own_length
            .extend((0..nf).map(|i| b.fiber_own_length(i)));
        o.fiber_chord.clear();
        o.fiber_chord.extend_from_slice(&self.chords);
        o.fiber_slack.clear();
        o.fiber_slack.extend((0..nf).map(|i| b.fiber_is_slack(i)));
        o.unit_pressure.clear();
        o.unit_pressure.extend((0..nu).map(|u| b.unit_pressure(u)));
        o.valve_command.clear();
        o.valve_command.extend_from_slice(&self.commands);
        o.spool_position.clear();
        o.spool_position
            .extend((0..nu).map(|u| b.spool_position(u)));
        o.unit_flow.clear();
        o.unit_flow.extend((0..nu).map(|u| b.unit_flow(u)));
        o.total_tension = b.total_tension();
        o.supply_pressure = b.supply_pressure();
        o.supply_flow = b.supply_flow();
        o.fluid_power = o.supply_pressure * o.supply_flow;
        o.mechanical_power = self.mechanical_power;
        o.positive_mechanical_work = self.positive_work;
        o.supply_energy = self.supply_energy;
        o.control = self.controller.last_output();
        o.ledger = b.ledger().clone();
    }
}
