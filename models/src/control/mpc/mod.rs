//! Model-predictive control that plans the recruitment shifts (beyond the thesis; its
//! conclusion: "more advanced model-predictive ... techniques are suggested to better
//! the trajectory tracking during transitions between recruitment levels").
//!
//! Every MPC period ([`MpcParams::period`], 20 ms by default; the valve commands are
//! refreshed at the controller's 1 kHz by the inner loop below) the law solves a
//! finite-horizon problem on its own model ([`model::MpcModel`]):
//!
//! 1. *Enumerate the level sequences* over the horizon: stay at the current level,
//!    recruit the next unit at one of a few candidate steps, or release the top unit at
//!    one of them (no mixed-integer solver: `1 + 2 c` plans, `c` =
//!    [`MpcParams::shift_candidates`]). Recruiting at step `j` opens the new unit's valve
//!    fully there; it joins the pulling pool once its fill deficit is in (the buckled
//!    unit's fill lag of sec 2.6.1, with the spool's lag): recruiting before the active
//!    level runs out of pressure *is* the pre-fill, planned.
//! 2. *Solve each plan's convex subproblem* ([`qp::PlanQp`], Clarabel): the pooled taut
//!    units' spool trajectory minimising `sum dt e_theta^2 + lambda E_rail` subject to
//!    the valve range and the supply pressure (the flow gain into a unit vanishes where
//!    the level's holding pressure reaches `P_S`).
//! 3. *Commit the best plan's first move*: its shift if it shifts now, the valve command
//!    of its first step for the pooled units, `+u_max` for a unit that fills, the vent
//!    command for the inactive ones.
//!
//! Cost and its weight. `J = sum_k dt (theta_k - theta_d,k)^2 + lambda sum_k E_k +
//! w_s n_shifts` (rad^2 s): `E_k` the fluid energy the plan takes from the rail in step
//! `k` (Eq 2.20, J; a unit's fill deficit at `P_S` when it is recruited), `lambda` =
//! [`MpcParams::energy_weight`] in rad^2 s per J. With the default `1e-5`, one joule
//! weighs as much as a 1 deg error held for 33 ms: enough that a level with half the
//! fibers (half the oil per stroke) wins wherever it can still lift. The energy is
//! counted on each plan's tracking optimum, not traded inside its QP (module [`qp`]:
//! inside, a linear energy term is a dead band of about 0.4 deg). `w_s` =
//! [`MpcParams::shift_weight`] keeps the plan from shifting for a marginal gain: the
//! default `3e-4` weighs one shift as a 1 deg error held for 1 s (with `2e-5`, once the
//! energy left the QP, the plans chattered between levels: 5-8 shifts per cycle on the
//! 6.80 and 9.07 kg lifts against none with `3e-4`, measured 2026-12-17).
//!
//! Feedback. Every period the plan starts from the measured angle, unit pressures and
//! the spools the law estimates from its own commands (first-order lag); a stroke-rate
//! disturbance (offset-free MPC) absorbs what the model gets wrong, e.g. the load; at
//! 1 kHz the inner loop adds [`MpcParams::inner_gain`] times the angle's deviation from
//! the plan's predicted angle to the pooled command.
//!
//! Warm start and allocation. Clarabel is an interior-point solver (no primal warm
//! start); what is carried from period to period is the solvers themselves (their
//! factorisation structure and buffers, data overwritten in place) and the plan's
//! linearisation point. After the first period the law allocates nothing.

pub mod model;
pub mod qp;

use serde::{Deserialize, Serialize};

use crate::error::{self, Result};

use super::{ReferenceSample, VALVE_COMMAND_LIMIT};
use model::MpcModel;
use qp::{PlanData, PlanQp};

/// Valve command that vents an inactive unit, V (Table 2.1; the recruitment machine's).
pub const VENT: f64 = -5.0;

/// A unit whose measured pressure is above this fraction of `P_S` is taut.
pub const TAUT_PRESSURE_FRACTION: f64 = 0.05;

/// Parameters of the MPC (module docs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MpcParams {
    /// The controller's model of bundle, valve and arm.
    pub model: MpcModel,
    /// Prediction horizon, s (default 0.4).
    pub horizon: f64,
    /// Steps over the horizon `N` (default 8).
    pub steps: usize,
    /// Period of the re-plan, s (a multiple of the control period; default 20 ms: see
    /// [`MpcParams::with_model`]).
    pub period: f64,
    /// Energy weight `lambda`, rad^2 s per J of fluid energy from the rail.
    pub energy_weight: f64,
    /// Cost of one shift, rad^2 s.
    pub shift_weight: f64,
    /// Command smoothing `mu`, rad^2 s per V^2 of spool change per step.
    pub smooth_weight: f64,
    /// Shift instants enumerated per direction (steps `0, N/c, 2N/c, ...`).
    pub shift_candidates: usize,
    /// Gain of the stroke-rate disturbance estimate per period, in `[0, 1]`.
    pub disturbance_gain: f64,
    /// Inner 1 kHz loop on the angle's deviation from the plan, V/rad.
    pub inner_gain: f64,
}

impl MpcParams {
    /// Defaults of the module docs around `model`. Real time: the re-plan runs every
    /// 20 ms with two shift instants per direction (steps 0 and `N/2`: at most five
    /// QPs), the valve commands at the controller's 1 kHz through the inner loop. On
    /// the chapter 2 lift every 10 ms with four instants (nine QPs) took a median
    /// 1.0-1.6 ms and a worst 9-10 ms per period against 0.6-1.1 / 5-5.5 ms now at the
    /// same load, with the same levels chosen and the RMS error 0.06-0.42 deg against
    /// 0.22-0.37 (2026-12-17, 2-core machine at load average 6).
    pub fn with_model(model: MpcModel) -> Self {
        Self {
            model,
            horizon: 0.4,
            steps: 8,
            period: 0.02,
            energy_weight: 1e-5,
            shift_weight: 3e-4,
            smooth_weight: 1e-9,
            shift_candidates: 2,
            disturbance_gain: 0.2,
            inner_gain: 20.0,
        }
    }

    /// Checks every entry; errors name it (`mpc.<entry>`).
    pub fn validate(&self) -> Result<()> {
        self.model.validate()?;
        error::in_closed_range(
            "mpc.horizon",
            self.horizon,
            0.02,
            5.0,
            "must lie in [0.02, 5] s",
        )?;
        if !(2..=40).contains(&self.steps) {
            return Err(error::out_of_range(
                "mpc.steps",
                self.steps as f64,
                "must lie in 2..=40",
            ));
        }
        error::in_closed_range(
            "mpc.period",
            self.period,
            1e-4,
            0.1,
            "must lie in [0.1 ms, 100 ms]",
        )?;
        if self.period > self.horizon / self.steps as f64 + 1e-12 {
            return Err(error::out_of_range(
                "mpc.period",
                self.period,
                &format!(
                    "must not exceed one horizon step (mpc.horizon / mpc.steps = {} s)",
                    self.horizon / self.steps as f64
                ),
            ));
        }
        for (name, v) in [
            ("mpc.energy_weight", self.energy_weight),
            ("mpc.shift_weight", self.shift_weight),
            ("mpc.smooth_weight", self.smooth_weight),
            ("mpc.inner_gain", self.inner_gain),
        ] {
            error::non_negative(name, v)?;
        }
        if !(1..=self.steps).contains(&self.shift_candidates) {
            return Err(error::out_of_range(
                "mpc.shift_candidates",
                self.shift_candidates as f64,
                &format!("must lie in 1..=mpc.steps ({})", self.steps),
            ));
        }
        error::in_closed_range(
            "mpc.disturbance_gain",
            self.disturbance_gain,
            0.0,
            1.0,
            "must lie in [0, 1]",
        )?;
        Ok(())
    }

    /// Length of one horizon step, s.
    pub fn step(&self) -> f64 {
        self.horizon / self.steps as f64
    }
}

/// What the MPC measures at a control sample.
#[derive(Clone, Copy, Debug)]
pub struct MpcInputs<'a> {
    /// Time, s.
    pub time: f64,
    /// Measured arm angle, rad.
    pub angle: f64,
    /// Measured unit pressures, Pa (one per unit).
    pub unit_pressures: &'a [f64],
    /// Measured supply pressure, Pa.
    pub supply_pressure: f64,
    /// The reference at `t + k dt`, `k = 0..=N` (`dt` = [`MpcParams::step`]).
    pub preview: &'a [ReferenceSample],
    /// Levels the law may choose, `lo..=hi` (equal: no shifts).
    pub levels: (usize, usize),
}

/// What the MPC commands at a control sample.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MpcOutput {
    /// Recruitment level to hold from this sample.
    pub level: usize,
    /// Command of the pooled (taut, active) units, V.
    pub command: f64,
    /// Level the chosen plan holds at the end of the horizon.
    pub planned_level: usize,
    /// The plan's predicted angle one horizon step ahead, rad.
    pub predicted_angle: f64,
    /// Cost of the chosen plan, rad^2 s.
    pub cost: f64,
    /// Whether this sample solved the plans (an MPC period) or ran the inner loop only.
    pub solved: bool,
    /// Wall-clock time of this sample's plan solves, s (0 for inner-loop samples).
    pub solve_time: f64,
}

/// The solvers, rebuilt on first use (not cloned or serialised: a clone or a restored
/// state re-creates them).
#[derive(Default)]
struct Solvers(Vec<PlanQp>);

impl Clone for Solvers {
    fn clone(&self) -> Self {
        Self::default()
    }
}

impl std::fmt::Debug for Solvers {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Solvers({})", self.0.len())
    }
}

/// A plan: shift direction (-1, 0, +1) and its step.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Plan {
    dir: i32,
    at: usize,
}

/// The MPC law with its state (module docs).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Mpc {
    params: MpcParams,
    control_period: f64,
    #[serde(skip)]
    solvers: Solvers,
    #[serde(skip)]
    data: PlanData,
    #[serde(skip)]
    spool_plan: Vec<f64>,
    /// Required pressure per pool size and step, Pa (`units x N`).
    #[serde(skip)]
    p_req: Vec<f64>,
    /// Reference stroke and angle per step.
    #[serde(skip)]
    r_x: Vec<f64>,
    #[serde(skip)]
    pool: Vec<usize>,
    /// Spool estimate of each unit, V.
    spool: Vec<f64>,
    /// Command of each unit at the latest sample, V.
    commands: Vec<f64>,
    /// Estimated oil each unit holds above `V(0)` per unit, m^3.
    fill: Vec<f64>,
    level: usize,
    disturbance: f64,
    last_time: Option<f64>,
    next_solve: f64,
    /// Plan made at the latest solve: time, angle then, predicted angle one step on,
    /// pooled command.
    plan_time: f64,
    plan_angle0: f64,
    plan_angle1: f64,
    plan_command: f64,
    last: MpcOutput,
}

impl Mpc {
    /// A law for `params` sampled every `control_period` s, starting at level `level`.
    pub fn new(params: MpcParams, control_period: f64, level: usize) -> Result<Self> {
        params.validate()?;
        error::positive("control_period", control_period)?;
        let u = params.model.units;
        Ok(Self {
            control_period,
            solvers: Solvers::default(),
            data: PlanData::default(),
            spool_plan: Vec::new(),
            p_req: Vec::new(),
            r_x: Vec::new(),
            pool: Vec::new(),
            spool: vec![VENT; u],
            commands: vec![VENT; u],
            fill: vec![0.0; u],
            level: level.clamp(1, u),
            disturbance: 0.0,
            last_time: None,
            next_solve: 0.0,
            plan_time: 0.0,
            plan_angle0: 0.0,
            plan_angle1: 0.0,
            plan_command: 0.0,
            last: MpcOutput::default(),
            params,
        })
    }

    /// Parameters.
    pub fn params(&self) -> &MpcParams {
        &self.params
    }

    /// Output of the latest sample.
    pub fn last_output(&self) -> MpcOutput {
        self.last
    }

    /// The stroke-rate disturbance estimate, m/s.
    pub fn disturbance(&self) -> f64 {
        self.disturbance
    }

    fn ensure_buffers(&mut self) -> Result<()> {
        let n = self.params.steps;
        let n_plans = 1 + 2 * self.params.shift_candidates;
        if self.solvers.0.len() == n_plans {
            return Ok(());
        }
        let dt_over_tau = self.params.step() / self.params.model.valve_time_constant;
        self.solvers.0.clear();
        for _ in 0..n_plans {
            self.solvers.0.push(PlanQp::new(
                n,
                VALVE_COMMAND_LIMIT,
                dt_over_tau,
                self.params.smooth_weight,
            )?);
        }
        self.data = PlanData::new(n);
        self.spool_plan = vec![0.0; n];
        self.p_req = vec![0.0; self.params.model.units * n];
        self.r_x = vec![0.0; n];
        self.pool = vec![0; n];
        Ok(())
    }

    /// One control sample: updates the estimates, re-plans at the MPC instants, and
    /// writes every unit's valve command (V) into `commands`.
    pub fn sample(&mut self, inp: &MpcInputs, commands: &mut [f64]) -> Result<MpcOutput> {
        let m = &self.params.model;
        let u = m.units;
        error::finite_slice("unit_pressures", inp.unit_pressures, u)?;
        error::finite("supply_pressure", inp.supply_pressure)?;
        error::finite("angle", inp.angle)?;
        if commands.len() != u {
            return Err(crate::error::ModelError::WrongLength {
                name: "valve_commands".to_string(),
                expected: u,
                got: commands.len(),
            });
        }
        let n = self.params.steps;
        if inp.preview.len() != n + 1 {
            return Err(crate::error::ModelError::WrongLength {
                name: "mpc.preview".to_string(),
                expected: n + 1,
                got: inp.preview.len(),
            });
        }
        self.ensure_buffers()?;
        let (lo, hi) = (inp.levels.0.max(1), inp.levels.1.min(u).max(1));
        self.level = self.level.clamp(lo, hi);
        let p_s = inp.supply_pressure.max(1.0);
        let x = self.params.model.stroke(inp.angle);
        // estimates: spools from the held commands, fill volumes from the valve flows
        let dt_obs = self
            .last_time
            .map_or(0.0, |t0| (inp.time - t0).clamp(0.0, 0.1));
        for i in 0..u {
            let m = &self.params.model;
            let s = m.spool_after(self.spool[i], self.commands[i], dt_obs);
            let s_mid = 0.5 * (s + self.spool[i]);
            self.spool[i] = s;
            let p = inp.unit_pressures[i];
            let full = m.fill_deficit(x);
            if p >= TAUT_PRESSURE_FRACTION * p_s {
                self.fill[i] = full;
            } else {
                let q = if s_mid >= 0.0 {
                    m.gain_in(p, p_s) * s_mid
                } else {
                    m.gain_out(p.max(2.0e4)) * s_mid
                };
                self.fill[i] = (self.fill[i] + q * dt_obs).clamp(0.0, full.max(self.fill[i]));
            }
        }
        self.last_time = Some(inp.time);
        let solve = inp.time >= self.next_solve - 1e-9;
        let started = std::time::Instant::now();
        if solve {
            self.plan(inp, x, p_s, lo, hi)?;
            self.next_solve = inp.time + self.params.period;
        }
        // inner loop: the plan's angle, interpolated, against the measured one
        let dt = self.params.step();
        let frac = ((inp.time - self.plan_time) / dt).clamp(0.0, 1.0);
        let theta_plan = self.plan_angle0 + frac * (self.plan_angle1 - self.plan_angle0);
        let pooled = (self.plan_command + self.params.inner_gain * (theta_plan - inp.angle))
            .clamp(-VALVE_COMMAND_LIMIT, VALVE_COMMAND_LIMIT);
        let full = self.params.model.fill_deficit(x);
        for (i, c) in commands.iter_mut().enumerate() {
            *c = if i >= self.level {
                VENT
            } else if taut(self.fill[i], inp.unit_pressures[i], p_s, full) {
                pooled
            } else {
                VALVE_COMMAND_LIMIT
            };
        }
        self.commands.copy_from_slice(commands);
        self.last.level = self.level;
        self.last.command = pooled;
        self.last.solved = solve;
        self.last.solve_time = if solve {
            started.elapsed().as_secs_f64()
        } else {
            0.0
        };
        Ok(self.last)
    }

    /// The plans of one MPC instant; commits the best one.
    fn plan(&mut self, inp: &MpcInputs, x0: f64, p_s: f64, lo: usize, hi: usize) -> Result<()> {
        let n = self.params.steps;
        self.update_disturbance(inp);
        self.reference_strokes(inp, x0, p_s);
        // units now: taut active, filling active (with their deficits)
        let full_now = self.params.model.fill_deficit(x0);
        let n_plans = self.solvers.0.len();
        let c = self.params.shift_candidates;
        let mut best: Option<(f64, Plan, usize)> = None;
        let mut best_spool1 = 0.0;
        let mut best_x1 = x0;
        for slot in 0..n_plans {
            let plan = match slot {
                0 => Plan { dir: 0, at: 0 },
                s if s <= c => Plan {
                    dir: 1,
                    at: (s - 1) * n / c,
                },
                s => Plan {
                    dir: -1,
                    at: (s - 1 - c) * n / c,
                },
            };
            let level_after = self.level as i32 + plan.dir;
            if level_after < lo as i32 || level_after > hi as i32 {
                continue;
            }
            let extra_energy = self.pool_units(inp, plan, p_s, full_now);
            self.pool_gains(p_s);
            self.data.spool0 = self.spool[0];
            let Some(cost) = self.solvers.0[slot].solve(&self.data, &mut self.spool_plan) else {
                continue;
            };
            let total = cost
                + self.params.energy_weight * extra_energy
                + self.params.shift_weight * plan.dir.unsigned_abs() as f64;
            if best.is_none_or(|(b, _, _)| total < b) {
                best = Some((total, plan, slot));
                best_spool1 = self.spool_plan[0];
                best_x1 =
                    self.r_x[0] + self.solvers.0[slot].first_step_error(&self.data, best_spool1);
            }
        }
        let Some((cost, plan, _)) = best else {
            return Err(crate::error::ModelError::Identification {
                name: "mpc".to_string(),
                reason: format!("no plan converged at t = {} s", inp.time),
            });
        };
        self.commit(inp, cost, plan, best_spool1, best_x1);
        Ok(())
    }

    /// The stroke disturbance estimate: what the last plan's first step predicted for
    /// now against the measured angle.
    fn update_disturbance(&mut self, inp: &MpcInputs) {
        let dt = self.params.step();
        let m = &self.params.model;
        if self.last.solved || self.plan_time > 0.0 {
            let el = (inp.time - self.plan_time).max(1e-9);
            let frac = (el / dt).min(1.0);
            let theta_pred = self.plan_angle0 + frac * (self.plan_angle1 - self.plan_angle0);
            let innov = m.stroke(inp.angle) - m.stroke(theta_pred);
            self.disturbance += self.params.disturbance_gain * innov / el;
            self.disturbance = self.disturbance.clamp(-0.05, 0.05);
        }
    }

    /// Reference strokes, tracking weights, offsets and holding pressures per pool size
    /// over the horizon.
    fn reference_strokes(&mut self, inp: &MpcInputs, x0: f64, p_s: f64) {
        let n = self.params.steps;
        let dt = self.params.step();
        let m = &self.params.model;
        let u = m.units;
        let k_f = m.fibers_per_unit;
        for k in 0..n {
            let r0 = inp.preview[k + 1];
            let ra = (inp.preview[k + 1].rate - inp.preview[k].rate) / dt;
            let xr = m.stroke(r0.angle);
            let xr_dot = m.stroke_rate(r0.angle, r0.rate);
            self.r_x[k] = xr;
            let c = (m.lever_arm * r0.angle.cos()).max(1e-6);
            self.data.weight[k] = dt / (c * c);
            self.data.offset[k] = x0 + (k + 1) as f64 * dt * self.disturbance - xr;
            let f = m.required_tension(r0.angle, ra);
            for units in 1..=u {
                self.p_req[(units - 1) * n + k] =
                    m.required_pressure(units * k_f, f, xr, xr_dot, p_s);
            }
        }
    }

    /// The number of taut units in the pool at each step of `plan` (`self.pool`);
    /// returns the fluid energy the plan spends filling slack units, J.
    fn pool_units(&mut self, inp: &MpcInputs, plan: Plan, p_s: f64, full_now: f64) -> f64 {
        let n = self.params.steps;
        let dt = self.params.step();
        let m = &self.params.model;
        let u = m.units;
        // join step of each active or recruited unit (usize::MAX: never in the horizon)
        let mut extra_energy = 0.0;
        for k in 0..n {
            self.pool[k] = 0;
        }
        for i in 0..u {
            let active_from = if i < self.level {
                if plan.dir < 0 && i == self.level - 1 {
                    // released at plan.at: counts until then if taut
                    if taut(self.fill[i], inp.unit_pressures[i], p_s, full_now) {
                        for k in 0..plan.at.min(n) {
                            self.pool[k] += 1;
                        }
                    }
                    continue;
                }
                0
            } else if plan.dir > 0 && i == self.level {
                plan.at
            } else {
                continue;
            };
            let join = if taut(self.fill[i], inp.unit_pressures[i], p_s, full_now) {
                active_from
            } else {
                let x_join = self.r_x[(active_from + 1).min(n - 1)];
                let deficit = (m.fill_deficit(x_join) - self.fill[i]).max(0.0);
                extra_energy += p_s * deficit;
                let s0 = m.spool_after(self.spool[i], VENT, active_from as f64 * dt);
                let t = m.fill_time(
                    deficit,
                    s0,
                    VALVE_COMMAND_LIMIT,
                    p_s,
                    2.0 * self.params.horizon,
                );
                if t.is_finite() {
                    active_from + (t / dt).ceil() as usize
                } else {
                    usize::MAX
                }
            };
            for k in join.min(n)..n {
                self.pool[k] += 1;
            }
        }
        extra_energy
    }

    /// The pooled valve gains and energy weights per step for the pool of `self.pool`.
    fn pool_gains(&mut self, p_s: f64) {
        let n = self.params.steps;
        let dt = self.params.step();
        let m = &self.params.model;
        let k_f = m.fibers_per_unit;
        for k in 0..n {
            let units = self.pool[k];
            if units == 0 {
                self.data.b_in[k] = 0.0;
                self.data.b_out[k] = 0.0;
                self.data.energy[k] = 0.0;
                continue;
            }
            let p = self.p_req[(units - 1) * n + k];
            let p_out = if p.is_finite() { p } else { p_s };
            let q_in = units as f64 * m.gain_in(p, p_s);
            let q_out = units as f64 * m.gain_out(p_out);
            let area = (units * k_f) as f64 * m.volume_slope(self.r_x[k]);
            self.data.b_in[k] = dt * q_in / area;
            self.data.b_out[k] = dt * q_out / area;
            self.data.energy[k] = self.params.energy_weight * p_s * q_in * dt;
        }
    }

    /// Commits the best plan: a shift at its first step, the first command, the
    /// predicted angle.
    fn commit(&mut self, inp: &MpcInputs, cost: f64, plan: Plan, best_spool1: f64, best_x1: f64) {
        let dt = self.params.step();
        let m = &self.params.model;
        if plan.at == 0 && plan.dir != 0 {
            self.level = (self.level as i32 + plan.dir) as usize;
        }
        let alpha = 1.0 - (-dt / m.valve_time_constant).exp();
        let s0 = self.spool[0];
        self.plan_command =
            (s0 + (best_spool1 - s0) / alpha).clamp(-VALVE_COMMAND_LIMIT, VALVE_COMMAND_LIMIT);
        self.plan_time = inp.time;
        self.plan_angle0 = inp.angle;
        self.plan_angle1 = angle_at_stroke(m, best_x1);
        self.last.planned_level =
            (self.level as i32 + if plan.at > 0 { plan.dir } else { 0 }) as usize;
        self.last.predicted_angle = self.plan_angle1;
        self.last.cost = cost;
    }
}

/// A unit is taut when its pressure shows it or its estimated fill covers the volume
/// its fibers hold at the current stroke (`full`, m^3).
fn taut(fill: f64, p: f64, p_s: f64, full: f64) -> bool {
    p >= TAUT_PRESSURE_FRACTION * p_s || fill >= full * 0.98
}

fn angle_at_stroke(m: &MpcModel, x: f64) -> f64 {
    (x / m.lever_arm + m.theta0.sin()).clamp(-1.0, 1.0).asin()
}
