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
//! Commands. By default ([`CommandSource::Internal`]) the valve commands are the
//! recruitment controller's ([`crate::recruitment_controller`]: state machine, angle
//! controller, Table 2.1), sampled as above. With [`CommandSource::External`] a
//! controller outside sets each unit's command ([`System::set_valve_commands`]), held
//! from the call on; the state machine then only observes the pressures and reports its
//! level (or the level, too, is set from outside).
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

use crate::control::{ControlOutput, Controller, ControllerParams, ReferenceSample};
use crate::error::{self, ModelError, Result};
use crate::physics::arm::Arm;
use crate::physics::bundle::{Bundle, BundleInputs, BundleParams};
use crate::physics::energy::EnergyLedger;
use crate::physics::valve::VENT_COMMAND;
use crate::recruitment::{RecruitmentMachine, ShiftEvent};
use crate::recruitment_controller::{Measurements, RecruitmentController};
use crate::reference::ReferenceParams;

pub use crate::recruitment_controller::PRESSURE_SATURATION_FRACTION;
pub use crate::system_params::{CommandSource, PlantMode, SystemParams};

/// Smallest plant step, s (the bundle's lower limit).
pub const MIN_STEP: f64 = 1e-5;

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
    /// State machine, angle controller and reference, sampled every control period
    /// (with [`CommandSource::External`] only its state machine runs, as an observer).
    control: RecruitmentController,
    time: f64,
    /// Valve commands the plant holds, V.
    commands: Vec<f64>,
    /// Unit pressures read at the latest sample (buffer), Pa.
    pressures: Vec<f64>,
    external_reference: ReferenceSample,
    /// The recruitment level given from outside ([`CommandSource::External`] with
    /// `external_level`).
    external_level: Option<usize>,
    measured_angle: f64,
    measured_rate: f64,
    chords: Vec<f64>,
    chord_rates: Vec<f64>,
    external_chords: bool,
    positive_work: f64,
    supply_energy: f64,
    mechanical_power: f64,
}

impl System {
    /// A system at rest at `t = 0`: bundle unpressurised at full length, arm at its
    /// initial angle, controller integral zero, recruitment in its startup state.
    pub fn new(params: SystemParams) -> Result<Self> {
        params.validate()?;
        let bundle = Bundle::new(params.bundle.clone())?;
        let n_units = bundle.unit_count();
        let n_fibers = bundle.fiber_count();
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
        let external_reference = ReferenceSample { angle, rate: 0.0 };
        let control = RecruitmentController::new(
            params.recruitment_controller(),
            n_units,
            external_reference,
        )?;
        let (commands, external_level) = match params.commands {
            CommandSource::Internal => (control.commands().to_vec(), None),
            CommandSource::External { external_level } => (
                vec![VENT_COMMAND; n_units],
                external_level.then_some(control.recruitment().level()),
            ),
        };
        Ok(Self {
            bundle,
            control,
            time: 0.0,
            commands,
            pressures: vec![0.0; n_units],
            external_reference,
            external_level,
            measured_angle: angle,
            measured_rate: rate,
            chords: vec![l0 - x; n_fibers],
            chord_rates: vec![0.0; n_fibers],
            external_chords: false,
            positive_work: 0.0,
            supply_energy: 0.0,
            mechanical_power: 0.0,
            arm,
            params,
        })
    }

    /// Checks a system that came from outside (a deserialized FMU state): the checks of
    /// [`System::new`] on its parameters, every part built from them (the bundle's, the
    /// arm's and the recruitment controller's parameters equal the system's), one
    /// command, pressure, chord and chord rate per unit and fiber, an external level in
    /// `1..=n`, and each part's own invariants ([`Bundle::validate_state`],
    /// [`RecruitmentController::validate_state`]: its next sample due within two periods
    /// of the time). A state that
    /// passes cannot make [`System::advance`] index out of range or loop without end.
    /// (That every number is finite is the caller's check.)
    pub fn validate_state(&self) -> Result<()> {
        let p = &self.params;
        p.validate()?;
        p.recruitment.validate(p.bundle.units)?;
        let same = |ok: bool, part: &str| {
            error::state_check(ok, part, || {
                format!("the parameters of `{part}` differ from the system's")
            })
        };
        same(self.bundle.params() == &p.bundle, "bundle")?;
        same(self.arm.params() == &p.arm, "arm")?;
        same(
            self.control.params() == &p.recruitment_controller(),
            "recruitment controller",
        )?;
        self.bundle.validate_state()?;
        let (n_units, n_fibers) = (self.bundle.unit_count(), self.bundle.fiber_count());
        self.control.validate_state(n_units, self.time)?;
        for (name, len, n) in [
            ("commands", self.commands.len(), n_units),
            ("pressures", self.pressures.len(), n_units),
            ("chords", self.chords.len(), n_fibers),
            ("chord_rates", self.chord_rates.len(), n_fibers),
        ] {
            if len != n {
                return Err(ModelError::WrongLength {
                    name: format!("state.{name}"),
                    expected: n,
                    got: len,
                });
            }
        }
        if let Some(level) = self.external_level {
            error::state_check((1..=n_units).contains(&level), "external_level", || {
                format!("level {level} must lie in 1..={n_units}")
            })?;
        }
        Ok(())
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

    /// What the bundle's implicit solves did so far
    /// ([`crate::physics::bundle::SolverCounters`]; not part of the state).
    pub fn solver_counters(&self) -> crate::physics::bundle::SolverCounters {
        self.bundle.solver_counters()
    }

    /// Starts the bundle's solver counters from zero.
    pub fn reset_solver_counters(&mut self) {
        self.bundle.reset_solver_counters();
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
        self.control.controller()
    }

    /// Mutable access to the controller (e.g. to preset its integral).
    pub fn controller_mut(&mut self) -> &mut Controller {
        self.control.controller_mut()
    }

    /// The recruitment state machine.
    pub fn recruitment(&self) -> &RecruitmentMachine {
        self.control.recruitment()
    }

    /// The recruitment controller (state machine, angle controller, reference).
    pub fn recruitment_controller(&self) -> &RecruitmentController {
        &self.control
    }

    /// Replaces the controller (new architecture or gains), keeping the error
    /// integral when the new one is compatible; used by the tuning tests, which switch a
    /// settled loop to P-only.
    pub fn set_controller(&mut self, params: ControllerParams, keep_integral: bool) -> Result<()> {
        self.control.set_controller(params.clone(), keep_integral)?;
        self.params.controller = params;
        Ok(())
    }

    /// Replaces the reference trajectory (takes effect at the next sample).
    pub fn set_reference(&mut self, reference: ReferenceParams) -> Result<()> {
        self.control.set_reference(reference.clone())?;
        self.params.reference = reference;
        Ok(())
    }

    /// Current time, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Sets each unit's valve command (V) with [`CommandSource::External`], held from
    /// now on. A command outside the valve's input range (`+-` the valve's command
    /// limit, 10 V) or not finite is an error naming `valve_commands[u]`; so is the wrong
    /// count, or calling it with the internal controller.
    pub fn set_valve_commands(&mut self, commands: &[f64]) -> Result<()> {
        if self.params.commands == CommandSource::Internal {
            return Err(error::out_of_range(
                "valve_commands",
                commands.first().copied().unwrap_or(0.0),
                "the system's own recruitment controller sets the valve commands (CommandSource::Internal)",
            ));
        }
        let n = self.bundle.unit_count();
        if commands.len() != n {
            return Err(ModelError::WrongLength {
                name: "valve_commands".to_string(),
                expected: n,
                got: commands.len(),
            });
        }
        let lim = self.params.bundle.valve.command_limit;
        for (u, &c) in commands.iter().enumerate() {
            let name = format!("valve_commands[{u}]");
            error::finite(&name, c)?;
            error::in_closed_range(
                &name,
                c,
                -lim,
                lim,
                &format!(
                    "must lie in the valve's input range [-{lim}, {lim}] V (-5 V vents, Table 2.1)"
                ),
            )?;
        }
        self.commands.copy_from_slice(commands);
        Ok(())
    }

    /// Sets the recruitment level reported with [`CommandSource::External`] and
    /// `external_level` (`1..=` the number of units); an error names
    /// `recruitment_level` otherwise.
    pub fn set_recruitment_level(&mut self, level: usize) -> Result<()> {
        if self.external_level.is_none() {
            return Err(error::out_of_range(
                "recruitment_level",
                level as f64,
                "the level is the system's own state machine's (not CommandSource::External with external_level)",
            ));
        }
        let n = self.bundle.unit_count();
        if !(1..=n).contains(&level) {
            return Err(error::out_of_range(
                "recruitment_level",
                level as f64,
                &format!("must lie in 1..={n} (the bundle's motor units)"),
            ));
        }
        self.external_level = Some(level);
        Ok(())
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
        let xd = self.params.arm.stroke_rate(angle, rate);
        self.chords_at_stroke(x, xd);
    }

    /// Chords `l0 - x` and chord rates at the stroke `x = stroke(angle)` (m). With the
    /// built-in arm the chord is kept inside the braid's range: the arm's stops are stiff
    /// contacts that yield by a fraction of a milliradian under load, which must not pull
    /// the fibers past their full stretch (the braid takes the load there; regression
    /// test `built_in_arm_on_its_stop_does_not_overstretch_a_tight_braid` in
    /// fmu/tests/error_names_what_the_user_set.rs).
    fn chords_at_stroke(&mut self, x: f64, xd: f64) {
        let l0 = Self::rest_length(&self.params.bundle);
        let mut chord = l0 - x;
        if self.params.plant == PlantMode::BuiltInArm {
            let (lo, hi) = self.bundle.chord_range();
            chord = chord.clamp(lo, hi);
        }
        self.chords.fill(chord);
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
        while t_end - self.time > 1e-12 {
            let t_sample = self.control.next_sample_time();
            if self.time >= t_sample - MIN_STEP * 0.999 {
                self.control_sample()?;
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

    /// One sample of the recruitment controller at its next sample instant, with the
    /// pressures and angle measured now: with [`CommandSource::Internal`] it sets the
    /// valve commands; with an external controller only its state machine observes
    /// (nothing at all when the level too is external).
    fn control_sample(&mut self) -> Result<()> {
        let n_units = self.bundle.unit_count();
        let mut p = std::mem::take(&mut self.pressures);
        p.clear();
        p.extend((0..n_units).map(|u| self.bundle.unit_pressure(u)));
        let angle = match self.params.plant {
            PlantMode::BuiltInArm => self.arm.angle(),
            PlantMode::External => self.measured_angle,
        };
        let m = Measurements {
            angle,
            unit_pressures: &p,
            supply_pressure: self.bundle.supply_pressure(),
            external_reference: self.external_reference,
        };
        let r = match self.params.commands {
            CommandSource::Internal => self.control.sample(&m).map(|()| {
                self.commands.copy_from_slice(self.control.commands());
            }),
            CommandSource::External {
                external_level: false,
            } => self.control.sample_level(&m),
            CommandSource::External {
                external_level: true,
            } => self.control.skip_sample(),
        };
        self.pressures = p;
        r
    }

    /// One plant step of `dt` with the held valve commands.
    fn plant_step(&mut self, dt: f64) -> Result<()> {
        let ps_before = self.bundle.supply_pressure();
        match self.params.plant {
            PlantMode::BuiltInArm => {
                let f = self.bundle.total_tension();
                // the arm's stroke (Eq 3.2) at its old and new angle and its rate, from
                // the sines and cosine the integrator took (the same values and
                // operations as `ArmParams::stroke` and `stroke_rate`), evaluated once for
                // the chords and the work
                let ends = self.arm.step_with_ends(dt, f)?;
                let (angle, rate) = (self.arm.angle(), self.arm.rate());
                let ap = self.arm.params();
                let (sin_theta0, r) = (ap.theta0.sin(), ap.lever_arm);
                let x0 = r * (ends.sin_start - sin_theta0);
                let x = r * (ends.sin_end - sin_theta0);
                self.chords_at_stroke(x, r * ends.cos_end * rate);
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

    /// Arm angle (built-in arm) or the measured angle (external plant), rad.
    pub fn angle(&self) -> f64 {
        self.measured_angle
    }

    /// Current recruitment level (the external one where the level is set from outside).
    pub fn recruitment_level(&self) -> usize {
        self.external_level
            .unwrap_or_else(|| self.control.recruitment().level())
    }

    /// Recruitment shifts since the last call (the FMU logs them).
    pub fn take_shift_events(&mut self) -> Vec<ShiftEvent> {
        self.control.take_shift_events()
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
        let reference = self.control.reference();
        o.reference_angle = reference.angle;
        o.reference_rate = reference.rate;
        o.angle = self.measured_angle;
        o.angular_rate = self.measured_rate;
        o.recruitment_level = self
            .external_level
            .unwrap_or_else(|| self.control.recruitment().level());
        o.shift_count = self.control.shift_count();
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
        o.control = match self.params.commands {
            CommandSource::Internal => self.control.last_output(),
            CommandSource::External { .. } => ControlOutput::default(),
        };
        o.ledger = b.ledger().clone();
    }
}
