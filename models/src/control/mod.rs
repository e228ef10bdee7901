//! Angle controllers of the arm (sec 2.5.2-2.5.3, 3.3), the laws only (layer 2, above
//! `physics`): PI, PI with model-based feedforward, cascaded PI-P with feedforward;
//! per-recruitment-level gain tables; the Tyreus-Luyben formulas and the ultimate-gain
//! search over a loop given as a closure ([`tuning`]).
//!
//! A [`Controller`] runs at a fixed sample period (1 kHz on the rig, sec 3.2); the
//! closed loop (`crate::system`) holds its output constant between samples
//! (zero-order hold). Every output is saturated to the valve's +-10 V input range.
//!
//! Rule: a file here imports only from `control`, `physics` and the base; nothing
//! here builds or runs the closed loop (that is `crate::studies`).

pub mod cascade;
pub mod feedforward;
pub mod gain_table;
pub mod mpc;
pub mod pi;
pub mod tuning;

use serde::{Deserialize, Serialize};

use crate::error::{self, Result};

pub use cascade::CascadeParams;
pub use feedforward::FeedforwardParams;
pub use gain_table::GainTable;
pub use mpc::{Mpc, MpcParams};
pub use pi::{AntiWindup, PiGains, PiState};

/// Valve input saturation, V (sec 3.4.2: the valve is driven from -10 to 10 V).
pub const VALVE_COMMAND_LIMIT: f64 = 10.0;

/// The three controllers of chapter 3.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ControllerKind {
    /// PI (sec 3.3.1).
    Pi,
    /// PI + model-based feedforward (sec 3.3.2).
    PiFeedforward,
    /// Cascaded PI-P + feedforward (sec 3.3.3).
    PiPFeedforward,
}

/// Where the feedforward voltage enters the cascade (sec 3.3.3, Fig 3.5).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FeedforwardEntry {
    /// Added to the valve command after the inner loop, `u = K_P (P_ref - P) + u_ff`:
    /// the thesis's reading (Fig 3.5 is Fig 3.4 with the outer PI's output turned into the
    /// pressure reference of an inner P loop, sec 3.3.3; the feedforward keeps its place
    /// at the valve).
    #[default]
    Valve,
    /// Added to the pressure reference as `u_ff / K_P` ahead of its limit (an option:
    /// with [`ControlOptions::limit_pressure_reference`] the feedforward is then capped
    /// with the outer loop's output).
    PressureReference,
}

impl FeedforwardEntry {
    /// The entry with integer code `code` (FMU parameter
    /// `controller.feedforward_entry`): 0 at the valve (the thesis's), 1 into the pressure
    /// reference.
    pub fn from_code(name: &str, code: i64) -> Result<Self> {
        match code {
            0 => Ok(Self::Valve),
            1 => Ok(Self::PressureReference),
            c => Err(error::out_of_range(
                name,
                c as f64,
                "0 (at the valve, the thesis's) or 1 (into the pressure reference)",
            )),
        }
    }

    /// Integer code (inverse of [`FeedforwardEntry::from_code`]).
    pub fn code(self) -> i64 {
        match self {
            Self::Valve => 0,
            Self::PressureReference => 1,
        }
    }
}

/// How a controller handles its limits. Every entry is a choice the thesis does not
/// state; the defaults are the thesis's reading, [`ControlOptions::limited`] the model's
/// earlier choices (reported beside them in `examples/closed_loop_report`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct ControlOptions {
    /// Anti-windup at the valve command's +-10 V (and the cascade's pressure-reference
    /// limit); the thesis's: none.
    #[serde(default)]
    pub anti_windup: AntiWindup,
    /// Hold the (outer) integral while an active unit sits at the measured supply
    /// pressure and the error asks for more force; the thesis's: no.
    #[serde(default)]
    pub hold_at_pressure_saturation: bool,
    /// Limit the cascade's pressure reference to `[0, P_S]`; the thesis's: no (the outer
    /// PI's output is the pressure reference, sec 3.3.3).
    #[serde(default)]
    pub limit_pressure_reference: bool,
    /// Where the feedforward enters the cascade; the thesis's: at the valve.
    #[serde(default)]
    pub feedforward_entry: FeedforwardEntry,
}

impl ControlOptions {
    /// The thesis's reading (the default): no anti-windup, no pressure-saturation hold, an
    /// unlimited pressure reference, the feedforward at the valve.
    pub fn thesis() -> Self {
        Self::default()
    }

    /// This model's earlier choices: conditional integration at the valve's and the
    /// pressure reference's limits, the integral held at pressure saturation, the
    /// pressure reference limited to `[0, P_S]`.
    pub fn limited() -> Self {
        Self {
            anti_windup: AntiWindup::ConditionalIntegration,
            hold_at_pressure_saturation: true,
            limit_pressure_reference: true,
            feedforward_entry: FeedforwardEntry::Valve,
        }
    }
}

/// Desired angle and angular rate at one instant: what a control law tracks (the
/// reference trajectories of `crate::reference` produce it).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ReferenceSample {
    /// Desired arm angle `theta_d`, rad (w.r.t. the horizontal).
    pub angle: f64,
    /// Desired angular rate `theta_d_dot`, rad/s.
    pub rate: f64,
}

/// Controller architecture and gains.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ControllerParams {
    /// PI on the angle error, output the valve voltage (sec 3.3.1, 2.5.3).
    Pi {
        /// Gains per level: `kp` V/rad, `ki` V/(rad s).
        gains: GainTable<PiGains>,
    },
    /// PI plus the model-based feedforward `u_ff = Q_m / K_q0` (sec 3.3.2, Eq 3.7).
    PiFeedforward {
        /// Gains per level: `kp` V/rad, `ki` V/(rad s).
        gains: GainTable<PiGains>,
        /// Feedforward model.
        feedforward: FeedforwardParams,
    },
    /// Cascaded PI-P plus feedforward (sec 3.3.3).
    PiPFeedforward(CascadeParams),
    /// Model-predictive control that also plans the recruitment shifts ([`mpc`];
    /// beyond the thesis). The closed loop runs it through [`Controller::mpc_mut`].
    Mpc(Box<MpcParams>),
}

impl ControllerParams {
    /// Checks gains and models; errors name the entry.
    pub fn validate(&self) -> Result<()> {
        match self {
            Self::Pi { gains } => validate_pi_table(gains),
            Self::PiFeedforward { gains, feedforward } => {
                validate_pi_table(gains)?;
                feedforward.validate()
            }
            Self::PiPFeedforward(c) => c.validate(),
            Self::Mpc(m) => m.validate(),
        }
    }

    /// Short name: `pi`, `pi_ff`, `pi_p_ff` or `mpc`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Pi { .. } => "pi",
            Self::PiFeedforward { .. } => "pi_ff",
            Self::PiPFeedforward(_) => "pi_p_ff",
            Self::Mpc(_) => "mpc",
        }
    }
}

fn validate_pi_table(gains: &GainTable<PiGains>) -> Result<()> {
    gains.validate_len("controller.gains")?;
    for (i, g) in gains.levels.iter().enumerate() {
        g.validate(&format!("controller.gains[{i}]"))?;
    }
    Ok(())
}

/// What the controller measures at a sample.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControlInputs {
    /// Desired angle and rate.
    pub reference: ReferenceSample,
    /// Measured arm angle, rad.
    pub angle: f64,
    /// Measured effective level pressure (mean of the active units), Pa: used by the
    /// inner loop of the cascade.
    pub pressure: f64,
    /// Gain-table index (recruitment level - 1, or 0 for the SEM).
    pub gain_index: usize,
    /// Number of fibers in the active motor units (for the feedforward flow demand).
    pub active_fibers: usize,
    /// The actuator is saturated in pressure: an active motor unit sits at the measured
    /// supply pressure, so opening its valve further cannot raise its force. With
    /// [`ControlOptions::hold_at_pressure_saturation`] the integral then stops growing
    /// in the direction that asks for more force.
    pub pressure_saturated: bool,
}

/// What the controller commands at a sample.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ControlOutput {
    /// Valve voltage for the active units after saturation, V.
    pub command: f64,
    /// Feedforward part (Eq 3.7), V (0 without feedforward).
    pub feedforward: f64,
    /// Feedback part before saturation, V.
    pub feedback: f64,
    /// Pressure reference of the cascade's outer loop, Pa (0 for the other modes).
    pub pressure_reference: f64,
    /// Angle error `theta_d - theta`, rad.
    pub error: f64,
}

/// A discrete controller with its state.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Controller {
    params: ControllerParams,
    #[serde(default)]
    options: ControlOptions,
    period: f64,
    pi: PiState,
    last: ControlOutput,
    /// The MPC law's state (with [`ControllerParams::Mpc`]).
    #[serde(default)]
    mpc: Option<Box<Mpc>>,
}

impl Controller {
    /// A controller sampled every `period` s, with zero integral and the thesis's
    /// [`ControlOptions`].
    pub fn new(params: ControllerParams, period: f64) -> Result<Self> {
        Self::with_options(params, period, ControlOptions::thesis())
    }

    /// A controller sampled every `period` s with `options`, zero integral.
    pub fn with_options(
        params: ControllerParams,
        period: f64,
        options: ControlOptions,
    ) -> Result<Self> {
        params.validate()?;
        error::in_closed_range(
            "control_period",
            period,
            1e-5,
            0.1,
            "must lie in [10 us, 100 ms]",
        )?;
        let mpc = match &params {
            ControllerParams::Mpc(m) => Some(Box::new(Mpc::new((**m).clone(), period, 1)?)),
            _ => None,
        };
        Ok(Self {
            params,
            options,
            period,
            pi: PiState::default(),
            last: ControlOutput::default(),
            mpc,
        })
    }

    /// The MPC law, with [`ControllerParams::Mpc`] (the closed loop samples it instead
    /// of [`Controller::sample`], since it also chooses the level).
    pub fn mpc_mut(&mut self) -> Option<&mut Mpc> {
        self.mpc.as_deref_mut()
    }

    /// The MPC law, with [`ControllerParams::Mpc`].
    pub fn mpc(&self) -> Option<&Mpc> {
        self.mpc.as_deref()
    }

    /// Records the output of a sample computed outside [`Controller::sample`] (the MPC's).
    pub fn set_last_output(&mut self, out: ControlOutput) {
        self.last = out;
    }

    /// Parameters.
    pub fn params(&self) -> &ControllerParams {
        &self.params
    }

    /// How it handles its limits.
    pub fn options(&self) -> ControlOptions {
        self.options
    }

    /// Sample period, s.
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The error integral of the (outer) PI loop, rad s.
    pub fn integral(&self) -> f64 {
        self.pi.integral
    }

    /// Sets the error integral (to start from a steady operating point).
    pub fn set_integral(&mut self, integral: f64) -> Result<()> {
        self.pi.integral = error::finite("controller.integral", integral)?;
        Ok(())
    }

    /// Output of the latest sample.
    pub fn last_output(&self) -> ControlOutput {
        self.last
    }

    /// One sample: computes and returns the saturated valve voltage. With
    /// [`ControllerParams::Mpc`] it returns the latest output unchanged: the MPC needs
    /// every unit's pressure and the reference ahead ([`Mpc::sample`]).
    pub fn sample(&mut self, inp: &ControlInputs) -> ControlOutput {
        let e = inp.reference.angle - inp.angle;
        let lim = VALVE_COMMAND_LIMIT;
        let o = self.options;
        let conditional = o.anti_windup == AntiWindup::ConditionalIntegration;
        // the integral holds where an enabled anti-windup condition pushes against a limit
        let pressure_hold = o.hold_at_pressure_saturation && inp.pressure_saturated && e >= 0.0;
        let hold = |dir: f64| pressure_hold || (conditional && pi::pushes_into_saturation(dir, e));
        let out = match &self.params {
            ControllerParams::Pi { gains } => {
                let g = gains.lookup(inp.gain_index);
                let (fb, i) = self.pi.propose(g, e, self.period);
                self.pi.commit(i, hold(sat_dir(fb, -lim, lim)));
                ControlOutput {
                    command: fb.clamp(-lim, lim),
                    feedforward: 0.0,
                    feedback: fb,
                    pressure_reference: 0.0,
                    error: e,
                }
            }
            ControllerParams::PiFeedforward { gains, feedforward } => {
                let g = gains.lookup(inp.gain_index);
                let ff = feedforward.voltage(inp.reference, inp.active_fibers);
                let (fb, i) = self.pi.propose(g, e, self.period);
                let raw = fb + ff;
                self.pi.commit(i, hold(sat_dir(raw, -lim, lim)));
                ControlOutput {
                    command: raw.clamp(-lim, lim),
                    feedforward: ff,
                    feedback: fb,
                    pressure_reference: 0.0,
                    error: e,
                }
            }
            ControllerParams::PiPFeedforward(c) => {
                let g = c.outer.lookup(inp.gain_index);
                let k_in = *c.inner.lookup(inp.gain_index);
                let ff = c.feedforward.voltage(inp.reference, inp.active_fibers);
                let (p_outer, i) = self.pi.propose(g, e, self.period);
                let (p_raw, ff_valve) = match o.feedforward_entry {
                    FeedforwardEntry::Valve => (p_outer, ff),
                    FeedforwardEntry::PressureReference if k_in > 0.0 => (p_outer + ff / k_in, 0.0),
                    FeedforwardEntry::PressureReference => (p_outer, ff),
                };
                let (p_ref, p_dir) = if o.limit_pressure_reference {
                    (
                        p_raw.clamp(0.0, c.max_pressure_reference),
                        sat_dir(p_raw, 0.0, c.max_pressure_reference),
                    )
                } else {
                    (p_raw, 0.0)
                };
                let fb = k_in * (p_ref - inp.pressure);
                let raw = fb + ff_valve;
                let dir = if p_dir != 0.0 {
                    p_dir
                } else {
                    sat_dir(raw, -lim, lim)
                };
                self.pi.commit(i, hold(dir));
                ControlOutput {
                    command: raw.clamp(-lim, lim),
                    feedforward: ff,
                    feedback: fb,
                    pressure_reference: p_ref,
                    error: e,
                }
            }
            ControllerParams::Mpc(_) => return self.last,
        };
        self.last = out;
        out
    }
}

/// +1 above `hi`, -1 below `lo`, 0 inside.
fn sat_dir(v: f64, lo: f64, hi: f64) -> f64 {
    if v > hi {
        1.0
    } else if v < lo {
        -1.0
    } else {
        0.0
    }
}
