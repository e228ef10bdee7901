//! The muscle bundle (sec 2.2-2.4): `N` motor units of `k` fibers, each unit on its
//! own servovalve, all valves on one supply rail. The single equivalent muscle (SEM,
//! sec 2.5.2) is a bundle of one unit holding every fiber.
//!
//! Fibers are numbered unit by unit: fiber `i` belongs to unit `i / fibers_per_unit`.
//!
//! One [`Bundle::step`] of length `dt` (any positive length; the thesis's rig runs 1 ms):
//! 1. the inputs are checked (lengths, finite, chords inside the braid's range);
//! 2. the step is split into `n = ceil(dt / max_internal_step)` internal steps; over
//!    the step each chord moves as `c(t) = c + c_dot (t - t0)` (first-order hold of
//!    the chord inputs), the valve commands are held;
//! 3. per internal step: every spool moves exactly ([`crate::physics::valve`]); the rail pressure
//!    is fixed (ideal, load sensing) or solved together with the valve flows
//!    (droop, fixed pump; safeguarded Newton on `P_S`, [`crate::physics::supply`]); every unit's
//!    pressure comes from its backward Euler solve ([`crate::physics::motor_unit`]); fibers
//!    take their new own length, slack state and tension ([`crate::physics::fiber`]); the energy
//!    ledger is updated ([`crate::physics::energy`]).
//!
//! The hot path does not allocate.

use serde::{Deserialize, Serialize};

use crate::error::{self, ModelError, Result};
use crate::physics::energy::EnergyLedger;
use crate::physics::fiber::{
    FiberModel, FiberParams, FiberState, GeometryConstants, RateBlend, UnitTerms, min_chord_strain,
};
use crate::physics::fluid::{FluidParams, HoseParams};
use crate::physics::force::MuscleForceModel;
use crate::physics::geometry::MuscleGeometry;
use crate::physics::motor_unit::{MotorUnitModel, MotorUnitState, UnitSolution};
use crate::physics::supply::{SupplyParams, SupplyPoint};
use crate::physics::valve::{ValveFlows, ValveParams};

/// Parameters of a bundle.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BundleParams {
    /// Geometry of every fiber (identical fibers, sec 2.2.3).
    pub geometry: MuscleGeometry,
    /// Force model of every fiber (Eq 2.13-2.14, contraction and extension branches).
    pub force: MuscleForceModel,
    /// Activation, post-buckling and rate-blend parameters of every fiber.
    pub fiber: FiberParams,
    /// Number of motor units `N` (>= 1).
    pub units: usize,
    /// Fibers per motor unit `k` (>= 1).
    pub fibers_per_unit: usize,
    /// Working fluid.
    pub fluid: FluidParams,
    /// Hoses and manifold of each unit.
    pub hose: HoseParams,
    /// Servovalve of each unit.
    pub valve: ValveParams,
    /// Supply rail and tank.
    pub supply: SupplyParams,
    /// Longest internal step, s (outer steps are split; default 1 ms).
    pub max_internal_step: f64,
}

impl BundleParams {
    /// The same parameters with `units` motor units of `fibers_per_unit` fibers.
    pub fn with_layout(mut self, units: usize, fibers_per_unit: usize) -> Self {
        self.units = units;
        self.fibers_per_unit = fibers_per_unit;
        self
    }

    /// Total number of fibers.
    pub fn fiber_count(&self) -> usize {
        self.units * self.fibers_per_unit
    }

    /// Fiber physics view.
    pub fn fiber_model(&self) -> FiberModel<'_> {
        FiberModel::new(&self.geometry, &self.force, &self.fiber)
    }

    /// Fiber physics view with precomputed geometry constants.
    fn fiber_model_with(&self, consts: GeometryConstants) -> FiberModel<'_> {
        FiberModel {
            geometry: &self.geometry,
            force: &self.force,
            params: &self.fiber,
            consts,
        }
    }

    /// Motor unit physics view.
    pub fn unit_model(&self) -> MotorUnitModel<'_> {
        self.unit_model_with(self.fiber_model())
    }

    fn unit_model_with<'a>(&'a self, fiber: FiberModel<'a>) -> MotorUnitModel<'a> {
        MotorUnitModel {
            fiber,
            fluid: &self.fluid,
            hose: &self.hose,
            valve: &self.valve,
        }
    }

    /// Shortest and longest chord a fiber may have, m: `(1e-3 l0, l0 / cos alpha0)`
    /// (the braid fully stretched bounds it above).
    pub fn chord_range(&self) -> (f64, f64) {
        let l0 = self.geometry.l0;
        (1e-3 * l0, l0 * (1.0 - min_chord_strain(&self.geometry)))
    }

    /// Checks every parameter; errors name it (`bundle.<field>...`).
    pub fn validate(&self) -> Result<()> {
        if self.units == 0 {
            return Err(error::out_of_range(
                "bundle.units",
                0.0,
                "a bundle needs at least one motor unit",
            ));
        }
        if self.fibers_per_unit == 0 {
            return Err(error::out_of_range(
                "bundle.fibers_per_unit",
                0.0,
                "a motor unit needs at least one fiber",
            ));
        }
        self.supply.validate("bundle.supply")?;
        self.fluid.validate("bundle.fluid")?;
        self.hose.validate("bundle.hose")?;
        self.valve.validate("bundle.valve")?;
        error::positive("bundle.max_internal_step", self.max_internal_step)?;
        let p_max = 2.0 * self.supply.pressure_ceiling().max(self.supply.pressure);
        self.fiber_model().validate("bundle", p_max)?;
        Ok(())
    }
}

/// Inputs of one step.
#[derive(Clone, Copy, Debug)]
pub struct BundleInputs<'a> {
    /// Valve command per unit, V (saturated at the valve's limit; -5 V vents).
    pub valve_commands: &'a [f64],
    /// Chord length per fiber at the start of the step, m.
    pub chords: &'a [f64],
    /// Chord rate per fiber, m/s (negative: the fiber's ends approach).
    pub chord_rates: &'a [f64],
}

/// What the bundle's implicit solves did since it was made (or since
/// [`Bundle::reset_solver_counters`]): for benchmarks and profiles. Not part of the
/// state (a bundle restored from a saved state starts counting from zero).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SolverCounters {
    /// Calls of [`Bundle::step`] that succeeded.
    pub steps: u64,
    /// Internal steps (each outer step is split into steps of at most `max_internal_step`).
    pub internal_steps: u64,
    /// Newton iterations on the rail pressure (droop and fixed-pump supplies; each solves
    /// every unit).
    pub rail_iterations: u64,
    /// Backward Euler pressure solves of a motor unit.
    pub unit_solves: u64,
    /// Residual evaluations of those solves (the fiber volumes, the fluid's specific
    /// volume and the valve flow at one pressure).
    pub unit_evaluations: u64,
}

/// Preallocated buffers of the step (not part of the state).
#[derive(Clone, Debug, Default)]
struct Scratch {
    chords: Vec<f64>,
    spools: Vec<f64>,
    solutions: Vec<UnitSolution>,
    backup_units: Vec<MotorUnitState>,
    backup_fibers: Vec<FiberState>,
    h: f64,
    /// The internal step the spool decay below was computed for, s (0: none yet).
    decay_h: f64,
    /// `e^(-h/tau)` of the valves' spool lag at `decay_h`.
    spool_decay: f64,
    /// Per unit: what the commit computes from the unit's pressure alone.
    at_pressure: Vec<PressureTerms>,
    /// `flow_energy` at the tank pressure and at the last supply pressure.
    tank_energy: PressureTerms,
    supply_energy: PressureTerms,
    counters: SolverCounters,
}

/// What the commit computes from one pressure alone (Pa), kept for the next internal
/// step: a unit whose solved pressure is the last one bit for bit (vented or held at
/// rest) and a supply at the same pressure take these values instead of computing them
/// again (bit-identical: each is a function of the pressure and the parameters only, and
/// the parameters of a bundle never change).
#[derive(Clone, Copy, Debug)]
struct PressureTerms {
    /// The pressure they belong to, Pa (NaN: none yet).
    pressure: f64,
    /// [`FluidParams::flow_energy`], J/m^3.
    flow_energy: f64,
    /// [`FluidParams::compression_energy`], J/m^3 (NaN: not computed yet).
    compression_energy: f64,
    /// [`FiberModel::unit_terms`] (None: not computed yet).
    unit_terms: Option<UnitTerms>,
}

impl Default for PressureTerms {
    fn default() -> Self {
        Self {
            pressure: f64::NAN,
            flow_energy: f64::NAN,
            compression_energy: f64::NAN,
            unit_terms: None,
        }
    }
}

impl PressureTerms {
    /// The terms at `p`: these if they belong to `p` (bit for bit), else fresh ones
    /// with the flow energy computed.
    fn at(&mut self, p: f64, fluid: &FluidParams) -> &mut Self {
        if self.pressure.to_bits() != p.to_bits() {
            *self = Self {
                pressure: p,
                flow_energy: fluid.flow_energy(p),
                ..Self::default()
            };
        }
        self
    }
}

/// A bundle's state: units, fibers, supply operating point and energy ledger.
///
/// ```
/// use hydromuscle_models::{Bundle, BundleInputs, BundleParams};
///
/// // The chapter 2 silicone bundle (3 motor units x 2 fibers), at rest at full length.
/// let params = BundleParams::silicone_bundle();
/// let l0 = params.geometry.l0;
/// let mut bundle = Bundle::new(params)?;
/// // Every fiber's ends held 5 % short of its rest length; unit 1's valve opened
/// // (2 V), units 2 and 3 vented (-5 V), for 0.5 s in 1 ms steps.
/// let chords = vec![0.95 * l0; bundle.fiber_count()];
/// let rates = vec![0.0; bundle.fiber_count()];
/// let inputs = BundleInputs {
///     valve_commands: &[2.0, -5.0, -5.0],
///     chords: &chords,
///     chord_rates: &rates,
/// };
/// for _ in 0..500 {
///     bundle.step(1e-3, &inputs)?;
/// }
/// // Unit 1 filled and pulls; the vented units' fibers are slack (buckled), fiber `i`
/// // belonging to unit `i / 2`.
/// assert!(bundle.unit_pressure(0) > 1e5); // Pa
/// assert!(bundle.fiber_tension(0) > 10.0 && !bundle.fiber_is_slack(1)); // N
/// assert!(bundle.fiber_is_slack(2) && bundle.fiber_is_slack(5));
/// assert!(bundle.ledger().relative_closure_error().abs() < 0.01);
/// # Ok::<(), hydromuscle_models::ModelError>(())
/// ```
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Bundle {
    params: BundleParams,
    units: Vec<MotorUnitState>,
    fibers: Vec<FiberState>,
    supply: SupplyPoint,
    ledger: EnergyLedger,
    time: f64,
    /// Geometry constants (derived from the parameters).
    consts: GeometryConstants,
    /// Chord range (derived from the parameters), m.
    chord_range: (f64, f64),
    #[serde(skip)]
    scratch: Scratch,
}

impl Bundle {
    /// A bundle at rest: every fiber at full length `l0`, every unit vented (`P = 0`),
    /// spools centred.
    pub fn new(params: BundleParams) -> Result<Self> {
        let chords = vec![params.geometry.l0; params.fiber_count()];
        Self::at_rest(params, &chords)
    }

    /// A bundle at rest (`P = 0`, spools centred) with the given chords (m, per fiber).
    pub fn at_rest(params: BundleParams, chords: &[f64]) -> Result<Self> {
        params.validate()?;
        let n = params.fiber_count();
        check_chords(n, params.chord_range(), chords, "chords")?;
        let fm = params.fiber_model();
        let um = params.unit_model();
        let (fs, _) = fm.free_strain(0.0);
        let fibers: Vec<FiberState> = chords.iter().map(|&c| fm.state(c, 0.0, 0.0, fs)).collect();
        let k = params.fibers_per_unit;
        let units = (0..params.units)
            .map(|u| {
                let (v, _) = um.volume(0.0, &chords[u * k..(u + 1) * k]);
                let content = v / params.fluid.specific_volume(0.0);
                MotorUnitState {
                    pressure: 0.0,
                    content,
                    volume: v,
                    spool: 0.0,
                    flows: ValveFlows::default(),
                    fluid_energy: content * params.fluid.compression_energy(0.0),
                }
            })
            .collect::<Vec<_>>();
        let stored: f64 = units.iter().map(|u| u.fluid_energy).sum();
        let supply = SupplyPoint {
            pressure: params
                .supply
                .fixed_pressure(0.0)
                .unwrap_or(params.supply.pressure),
            ..SupplyPoint::default()
        };
        debug_assert_eq!(fibers.len(), n);
        Ok(Self {
            scratch: Scratch {
                chords: vec![0.0; n],
                spools: vec![0.0; params.units],
                solutions: vec![UnitSolution::default(); params.units],
                backup_units: units.clone(),
                backup_fibers: fibers.clone(),
                h: 0.0,
                decay_h: 0.0,
                spool_decay: 0.0,
                at_pressure: vec![PressureTerms::default(); params.units],
                tank_energy: PressureTerms::default(),
                supply_energy: PressureTerms::default(),
                counters: SolverCounters::default(),
            },
            units,
            fibers,
            supply,
            ledger: EnergyLedger::new(stored),
            time: 0.0,
            consts: GeometryConstants::new(&params.geometry),
            chord_range: params.chord_range(),
            params,
        })
    }

    /// Advances the bundle by `dt` seconds (module docs). Errors name the offending
    /// input (`dt`, `valve_commands[u]`, `chords[i]`, `chord_rates[i]`); on error the
    /// state is unchanged.
    pub fn step(&mut self, dt: f64, inputs: &BundleInputs) -> Result<()> {
        error::positive("dt", dt)?;
        let n_f = self.params.fiber_count();
        let n_u = self.params.units;
        error::finite_slice("valve_commands", inputs.valve_commands, n_u)?;
        check_chords(n_f, self.chord_range, inputs.chords, "chords")?;
        error::finite_slice("chord_rates", inputs.chord_rates, n_f)?;
        if self.scratch.chords.len() != n_f {
            self.scratch.chords = vec![0.0; n_f];
        }
        if self.scratch.spools.len() != n_u {
            self.scratch.spools = vec![0.0; n_u];
            self.scratch.solutions = vec![UnitSolution::default(); n_u];
            self.scratch.at_pressure = vec![PressureTerms::default(); n_u];
        }
        let n_sub = (dt / self.params.max_internal_step - 1e-9).ceil().max(1.0);
        if n_sub > 1e9 {
            return Err(error::out_of_range(
                "dt",
                dt,
                "too many internal steps (more than 1e9): raise max_internal_step",
            ));
        }
        let n_sub = n_sub as usize;
        let h = dt / n_sub as f64;
        if n_sub == 1 {
            // One internal step changes the state only in its commit, after every solve
            // succeeded: an error leaves `self` as it was without a backup.
            self.internal_step(h, h, inputs)?;
        } else {
            // Keep a copy of the mutable state (in preallocated buffers) so that an error
            // leaves `self` unchanged.
            self.scratch.backup_units.clone_from(&self.units);
            self.scratch.backup_fibers.clone_from(&self.fibers);
            let (supply, ledger) = (self.supply, self.ledger.clone());
            for k in 1..=n_sub {
                if let Err(e) = self.internal_step(h, k as f64 * h, inputs) {
                    self.units.clone_from(&self.scratch.backup_units);
                    self.fibers.clone_from(&self.scratch.backup_fibers);
                    (self.supply, self.ledger) = (supply, ledger);
                    return Err(e);
                }
            }
        }
        self.time += dt;
        self.scratch.counters.steps += 1;
        Ok(())
    }

    /// Shortest and longest chord a fiber may have, m ([`BundleParams::chord_range`]).
    pub fn chord_range(&self) -> (f64, f64) {
        self.chord_range
    }

    /// Checks a bundle that came from outside (a saved state): its parameters are valid,
    /// it has one state per unit and per fiber, its derived constants are those of its
    /// parameters, and every chord lies in the braid's range. Errors name the part.
    pub fn validate_state(&self) -> Result<()> {
        let p = &self.params;
        p.validate()?;
        let n_units = p.units;
        error::state_check(self.units.len() == n_units, "bundle.units", || {
            format!("{} unit states for {n_units} motor units", self.units.len())
        })?;
        let n = p.fiber_count();
        error::state_check(self.fibers.len() == n, "bundle.fibers", || {
            format!("{} fiber states for {n} fibers", self.fibers.len())
        })?;
        error::state_check(
            self.consts == GeometryConstants::new(&p.geometry)
                && self.chord_range == p.chord_range(),
            "bundle.consts",
            || "geometry constants are not those of bundle.geometry".to_string(),
        )?;
        let (lo, hi) = self.chord_range;
        for (i, f) in self.fibers.iter().enumerate() {
            error::state_check(
                f.chord >= lo && f.chord <= hi,
                &format!("bundle.fibers[{i}].chord"),
                || {
                    format!(
                        "{} m lies outside the braid's range [{lo}, {hi}] m",
                        f.chord
                    )
                },
            )?;
        }
        for (u, s) in self.units.iter().enumerate() {
            error::state_check(
                s.content > 0.0 && s.volume > 0.0,
                &format!("bundle.units[{u}]"),
                || {
                    format!(
                        "fluid content {} m^3 and volume {} m^3 must be > 0",
                        s.content, s.volume
                    )
                },
            )?;
        }
        Ok(())
    }

    /// What the implicit solves did so far ([`SolverCounters`]).
    pub fn solver_counters(&self) -> SolverCounters {
        self.scratch.counters
    }

    /// Starts the [`SolverCounters`] from zero.
    pub fn reset_solver_counters(&mut self) {
        self.scratch.counters = SolverCounters::default();
    }

    fn solve_units(&mut self, p_s: f64) -> Result<(f64, f64)> {
        let p = &self.params;
        let um = p.unit_model_with(p.fiber_model_with(self.consts));
        let k = p.fibers_per_unit;
        let (mut q, mut dq) = (0.0, 0.0);
        for u in 0..p.units {
            let s = um.solve(
                &self.scratch.chords[u * k..(u + 1) * k],
                self.units[u].content,
                self.scratch.spools[u],
                p_s,
                p.supply.tank_pressure,
                self.scratch.h,
                self.scratch.solutions[u].pressure,
            )?;
            q += s.flows.from_supply;
            dq += s.dsupply_flow_dps;
            self.scratch.counters.unit_solves += 1;
            self.scratch.counters.unit_evaluations += u64::from(s.evaluations);
            self.scratch.solutions[u] = s;
        }
        Ok((q, dq))
    }

    fn internal_step(&mut self, h: f64, tau: f64, inputs: &BundleInputs) -> Result<()> {
        let (c_lo, c_hi) = self.chord_range;
        for (i, c) in self.scratch.chords.iter_mut().enumerate() {
            *c = (inputs.chords[i] + inputs.chord_rates[i] * tau).clamp(c_lo, c_hi);
        }
        if self.scratch.decay_h != h {
            self.scratch.spool_decay = self.params.valve.spool_decay(h);
            self.scratch.decay_h = h;
        }
        for u in 0..self.params.units {
            self.scratch.spools[u] = self.params.valve.spool_step_with_decay(
                self.units[u].spool,
                inputs.valve_commands[u],
                self.scratch.spool_decay,
            );
            self.scratch.solutions[u].pressure = self.units[u].pressure;
        }
        self.scratch.h = h;
        self.scratch.counters.internal_steps += 1;
        let p_max_unit = self
            .units
            .iter()
            .map(|u| u.pressure)
            .fold(f64::NEG_INFINITY, f64::max);
        let p_s = match self.params.supply.fixed_pressure(p_max_unit) {
            Some(ps) => {
                self.solve_units(ps)?;
                ps
            }
            None => self.solve_rail()?,
        };
        self.commit(h, p_s, inputs);
        Ok(())
    }

    /// Safeguarded Newton on the rail pressure of a characteristic supply model.
    fn solve_rail(&mut self) -> Result<f64> {
        let supply = self.params.supply.clone();
        let scale = (supply.pressure - supply.tank_pressure).abs();
        let mut ps = self.supply.pressure;
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        for it in 0..200 {
            self.scratch.counters.rail_iterations += 1;
            let (q, dq) = self.solve_units(ps)?;
            let (g, dg) = supply.characteristic_residual(ps, q, dq);
            if g == 0.0 {
                return Ok(ps);
            }
            if g > 0.0 {
                hi = ps;
            } else {
                lo = ps;
            }
            let bracketed = lo.is_finite() && hi.is_finite();
            let mut next = if it < 40 && dg > 0.0 {
                ps - g / dg
            } else {
                f64::NAN
            };
            if bracketed {
                if !(next > lo && next < hi) {
                    next = 0.5 * (lo + hi);
                }
            } else if !next.is_finite() {
                next = if g > 0.0 {
                    ps - 0.5 * scale
                } else {
                    ps + 0.5 * scale
                };
            } else {
                next = next.clamp(ps - scale, ps + scale);
            }
            let tol = 1e-12 * (ps.abs() + scale);
            if (next - ps).abs() <= tol || (bracketed && hi - lo <= tol) {
                // `ps` lies within `tol` of the root and every unit has just been
                // solved at it: take it rather than solving all units again at `next`.
                return Ok(ps);
            }
            ps = next;
        }
        Err(ModelError::Convergence {
            solver: "supply rail pressure".into(),
            reason: format!("no root after 200 iterations near {ps} Pa"),
        })
    }

    /// Takes the solved pressures: contents, fibers, supply point and ledger.
    fn commit(&mut self, h: f64, p_s: f64, inputs: &BundleInputs) {
        let p = &self.params;
        let fluid = &p.fluid;
        let fm = p.fiber_model_with(self.consts);
        let k = p.fibers_per_unit;
        let p_t = p.supply.tank_pressure;
        let hs = self.scratch.supply_energy.at(p_s, fluid).flow_energy;
        let ht = self.scratch.tank_energy.at(p_t, fluid).flow_energy;
        let led = &mut self.ledger;
        let mut step_work = 0.0;
        let mut q_supply = 0.0;
        let mut stored = 0.0;
        let mut blend = RateBlend::default();
        for u in 0..p.units {
            let sol = self.scratch.solutions[u];
            let unit = &mut self.units[u];
            let pu = sol.pressure;
            let q = sol.flows;
            let dm = h * q.net();
            let m_new = unit.content + dm;
            let memo = self.scratch.at_pressure[u].at(pu, fluid);
            let hp = memo.flow_energy;
            led.tank_energy += ht * q.to_tank * h;
            led.throttling_loss += ((hs - hp) * q.from_supply + (hp - ht) * q.to_tank) * h;
            led.supplied_volume += q.from_supply * h;
            led.returned_volume += q.to_tank * h;
            led.unit_relief_volume += q.relief * h;
            led.unit_relief_loss += (hp - ht) * q.relief * h;
            q_supply += q.from_supply;
            // the free strain at `pu`, from the pressure solve's last evaluation, and
            // what the unit's fibers share at `pu` (computed once for all of them)
            let fs = sol.free_strain;
            let chords = &self.scratch.chords[u * k..(u + 1) * k];
            let terms = if chords.iter().any(|&c| fm.is_taut(c, fs)) {
                *memo
                    .unit_terms
                    .get_or_insert_with(|| fm.unit_terms(pu, sol.shared_exp))
            } else {
                UnitTerms::default()
            };
            let mut v_fibers = 0.0;
            for i in u * k..(u + 1) * k {
                let old = &self.fibers[i];
                let (c, c_dot) = (self.scratch.chords[i], inputs.chord_rates[i]);
                // A fiber's state is a function of its chord and chord rate and of what
                // its unit shares: a fiber at the same chord and rate as the unit's
                // previous one (fibers on one arm) takes that fiber's state, bit for bit.
                let new = if i > u * k
                    && self.fibers[i - 1].chord.to_bits() == c.to_bits()
                    && self.fibers[i - 1].chord_rate.to_bits() == c_dot.to_bits()
                {
                    self.fibers[i - 1]
                } else {
                    fm.state_with(c, c_dot, pu, fs, &terms, &mut blend)
                };
                let w = new.tension * (old.chord - new.chord);
                step_work += w;
                led.mechanical_work += w;
                led.transduction_loss += pu * (new.volume - old.volume) - w;
                v_fibers += new.volume;
                self.fibers[i] = new;
            }
            let v_new = v_fibers + p.hose.volume(pu);
            if memo.compression_energy.is_nan() {
                memo.compression_energy = fluid.compression_energy(pu);
            }
            let e_new = m_new * memo.compression_energy;
            let d_fluid = unit.fluid_energy - e_new + hp * dm - pu * (v_new - unit.volume);
            let dp = pu - unit.pressure;
            let d_hose = 0.5 * p.hose.dead_volume * p.hose.compliance * dp * dp;
            led.numerical_dissipation += d_fluid + d_hose;
            unit.pressure = pu;
            unit.content = m_new;
            unit.volume = v_new;
            unit.spool = self.scratch.spools[u];
            unit.flows = q;
            unit.fluid_energy = e_new;
            stored += e_new + p.hose.stored_energy(pu);
        }
        led.stored_energy = stored;
        led.positive_work += step_work.max(0.0);
        // Check valve at the pump outlet (crate::physics::supply): the rail's net flow to the
        // valves counts in Eq 2.20 only when positive; flow the valves push back into the
        // rail leaves over the relief valve, its energy is not given back to the pump.
        led.supply_energy += hs * q_supply.max(0.0) * h;
        led.returned_to_rail_energy += hs * (-q_supply).max(0.0) * h;
        let op = p.supply.operating_point(p_s, q_supply);
        led.pump_energy += hs * op.pump_flow * h;
        led.relief_loss += (hs - ht) * op.relief_flow * h;
        led.relief_tank_energy += ht * op.relief_flow * h;
        self.supply = op;
    }

    /// Parameters.
    pub fn params(&self) -> &BundleParams {
        &self.params
    }
    /// Number of motor units.
    pub fn unit_count(&self) -> usize {
        self.params.units
    }
    /// Number of fibers.
    pub fn fiber_count(&self) -> usize {
        self.fibers.len()
    }
    /// Simulated time since [`Bundle::new`], s.
    pub fn time(&self) -> f64 {
        self.time
    }
    /// Gauge pressure of unit `u`, Pa (NaN for an index out of range).
    pub fn unit_pressure(&self, u: usize) -> f64 {
        self.units.get(u).map_or(f64::NAN, |s| s.pressure)
    }
    /// Spool position of unit `u`'s valve, V equivalent (NaN out of range).
    pub fn spool_position(&self, u: usize) -> f64 {
        self.units.get(u).map_or(f64::NAN, |s| s.spool)
    }
    /// Net flow into unit `u` over the last internal step, m^3/s (NaN out of range).
    pub fn unit_flow(&self, u: usize) -> f64 {
        self.units.get(u).map_or(f64::NAN, |s| s.flows.net())
    }
    /// Fluid content of unit `u` (reference volume), m^3 (NaN out of range).
    pub fn unit_content(&self, u: usize) -> f64 {
        self.units.get(u).map_or(f64::NAN, |s| s.content)
    }
    /// State of unit `u`.
    pub fn unit(&self, u: usize) -> Option<&MotorUnitState> {
        self.units.get(u)
    }
    /// Tension of fiber `i`, N (negative: a slack fiber's post-buckling push; NaN out of range).
    pub fn fiber_tension(&self, i: usize) -> f64 {
        self.fibers.get(i).map_or(f64::NAN, |f| f.tension)
    }
    /// Own length of fiber `i`, m (NaN out of range).
    pub fn fiber_own_length(&self, i: usize) -> f64 {
        self.fibers.get(i).map_or(f64::NAN, |f| f.own_length)
    }
    /// Whether fiber `i` is slack (buckled); false out of range.
    pub fn fiber_is_slack(&self, i: usize) -> bool {
        self.fibers.get(i).is_some_and(|f| f.slack)
    }
    /// State of fiber `i`.
    pub fn fiber(&self, i: usize) -> Option<&FiberState> {
        self.fibers.get(i)
    }
    /// Sum of the fiber tensions, N.
    pub fn total_tension(&self) -> f64 {
        self.fibers.iter().map(|f| f.tension).sum()
    }
    /// Rail pressure of the last internal step, Pa.
    pub fn supply_pressure(&self) -> f64 {
        self.supply.pressure
    }
    /// Flow the valves took from the rail over the last internal step, m^3/s.
    pub fn supply_flow(&self) -> f64 {
        self.supply.valve_flow
    }
    /// Supply operating point of the last internal step.
    pub fn supply_point(&self) -> &SupplyPoint {
        &self.supply
    }
    /// Energy ledger.
    pub fn ledger(&self) -> &EnergyLedger {
        &self.ledger
    }
    /// Fluid power from the rail of the last internal step, `h(P_S) Q_S`, W.
    pub fn fluid_power(&self) -> f64 {
        self.params.fluid.flow_energy(self.supply.pressure) * self.supply.valve_flow
    }
    /// Mechanical power of the fibers, `sum_i F_i (-dc_i/dt)`, W (from the chord rates
    /// of the last step).
    pub fn mechanical_power(&self) -> f64 {
        self.fibers.iter().map(|f| -f.tension * f.chord_rate).sum()
    }
}

fn check_chords(n: usize, (lo, hi): (f64, f64), chords: &[f64], name: &str) -> Result<()> {
    // the common case in one pass (NaN fails both comparisons; `lo > 0`); the errors
    // below name the first bad chord
    if chords.len() == n && chords.iter().all(|&c| c >= lo && c <= hi) {
        return Ok(());
    }
    error::finite_slice(name, chords, n)?;
    for (i, &c) in chords.iter().enumerate() {
        if c <= 0.0 {
            return Err(error::out_of_range(
                &format!("{name}[{i}]"),
                c,
                "a chord length must be > 0",
            ));
        }
        if c < lo || c > hi {
            return Err(error::out_of_range(
                &format!("{name}[{i}]"),
                c,
                &format!(
                    "must lie in [{lo}, {hi}] m (the braid is fully stretched at l0/cos(alpha0))"
                ),
            ));
        }
    }
    Ok(())
}
