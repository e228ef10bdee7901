//! A motor unit (sec 2.2.3): `k` fibers on one servovalve, sharing one pressure, and its
//! implicit pressure dynamics.
//!
//! **State.** The unit's fluid content `m` (m^3 of fluid at tank pressure, i.e. its mass
//! over the reference density) and the valve's spool position. The pressure `P` follows
//! from the content and the chords: the fluid occupies
//! `V(P) = sum_i V_i(P, c_i) + V_dead (1 + C_h P)` (fiber volumes from
//! [`crate::physics::fiber`], slack fibers' volume rising with pressure; hose volume), so
//! `M(P) = V(P) / v(P) = m` with the fluid's specific volume `v(P)`
//! ([`crate::physics::fluid`]). `M` is strictly increasing in `P` (fiber and hose volumes do not
//! shrink with pressure, `v` decreases), so `P` is unique.
//!
//! **Dynamics.** `dm/dt = Q_valve(x_v, P, P_S, P_T)` (Eq 3.4). The flow's dependence on
//! `P` makes this stiff: with a nearly incompressible fluid the pressure time constant
//! `(dM/dP) / |dQ/dP|` is below a millisecond at large openings and collapses further
//! as fibers go taut. **Backward Euler** is used: per internal step `dt`,
//! `R(P) = M(P; c_new) - m_old - dt Q(x_v,new, P) = 0` is solved for `P` and the content
//! updated as `m_new = m_old + dt Q(x_v,new, P)`. Why this scheme:
//! - it is L-stable, so any step length (1e-5 s to 0.1 s outer steps, up to the
//!   internal step) gives a bounded, non-oscillating pressure, and a blocked unit
//!   settles at the exact statics (`Q = 0`: `P = P_S`);
//! - `R` is a scalar, strictly increasing function (`M` increasing, `Q` decreasing in
//!   `P`), so the root is unique and a safeguarded Newton iteration (bisection in the
//!   bracket Newton builds, pure bisection after 40 iterations) always finds it, through
//!   the kinks where fibers go taut or slack;
//! - the content update is exactly the integral of the valve flow used, so fluid volume
//!   is conserved to rounding;
//! - its numerical dissipation has a closed form (a Bregman divergence of the convex
//!   stored energy, [`crate::physics::energy`]), so the energy ledger can name it.
//!
//! It is first order; [`crate::physics::bundle::Bundle`] sub-steps outer steps longer than
//! `max_internal_step` (default 1 ms) so that results agree with finer steps.

use serde::{Deserialize, Serialize};

use crate::error::{ModelError, Result};
use crate::physics::fiber::FiberModel;
use crate::physics::fluid::{FluidParams, HoseParams};
use crate::physics::valve::{ValveFlows, ValveParams};

/// State of one motor unit.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize)]
pub struct MotorUnitState {
    /// Gauge pressure `P`, Pa.
    pub pressure: f64,
    /// Fluid content `m` (reference volume), m^3.
    pub content: f64,
    /// Geometric volume the fluid fills (fibers + hoses), m^3.
    pub volume: f64,
    /// Spool position `x_v`, V equivalent.
    pub spool: f64,
    /// Valve flows of the last internal step, m^3/s.
    pub flows: ValveFlows,
    /// Stored fluid compression energy `m u(P)`, J.
    pub fluid_energy: f64,
}

/// What the pressure solve of one unit returns.
#[derive(Clone, Copy, Debug, Default)]
pub struct UnitSolution {
    /// New pressure, Pa.
    pub pressure: f64,
    /// Valve flows at the new pressure, m^3/s.
    pub flows: ValveFlows,
    /// `d(from_supply)/dP_S` including the pressure's response, m^3/s/Pa.
    pub dsupply_flow_dps: f64,
    /// The fibers' free strain `eps_free(P)` at the new pressure
    /// ([`FiberModel::free_strain`]), dimensionless.
    pub free_strain: f64,
    /// `e^(-b P)` at the new pressure, shared by both force-law branches
    /// ([`FiberModel::free_strain_and_exp`]; NaN when the branches do not share it).
    pub shared_exp: f64,
    /// Residual evaluations the solve took (each one fiber volume per fiber, the fluid's
    /// specific volume and the valve flow), for the solver counters.
    pub evaluations: u32,
}

/// Everything the pressure solve of a unit needs (borrowed from the bundle parameters).
#[derive(Clone, Copy, Debug)]
pub struct MotorUnitModel<'a> {
    /// Fiber physics.
    pub fiber: FiberModel<'a>,
    /// Working fluid.
    pub fluid: &'a FluidParams,
    /// Hoses and manifold of the unit.
    pub hose: &'a HoseParams,
    /// Servovalve.
    pub valve: &'a ValveParams,
}

impl MotorUnitModel<'_> {
    /// Geometric volume `V(P)` (m^3) and `dV/dP` (m^3/Pa) of a unit whose fibers have
    /// the chords `chords` (m).
    pub fn volume(&self, p: f64, chords: &[f64]) -> (f64, f64) {
        self.volume_at(p, chords, self.fiber.free_strain(p))
    }

    /// [`volume`](Self::volume) given the free strain and its slope `fs` at `p`.
    fn volume_at(&self, p: f64, chords: &[f64], fs: (f64, f64)) -> (f64, f64) {
        let (mut v, mut dv) = (self.hose.volume(p), self.hose.dvolume_dp());
        for &c in chords {
            let (vi, dvi) = self.fiber.volume_and_slope(c, fs);
            v += vi;
            dv += dvi;
        }
        (v, dv)
    }

    /// Fluid content `M(P) = V(P)/v(P)` (m^3) and `dM/dP` (m^3/Pa, > 0).
    pub fn content(&self, p: f64, chords: &[f64]) -> (f64, f64) {
        self.content_at(p, chords, self.fiber.free_strain(p))
    }

    /// [`content`](Self::content) given the free strain and its slope `fs` at `p`.
    fn content_at(&self, p: f64, chords: &[f64], fs: (f64, f64)) -> (f64, f64) {
        let (v, dv) = self.volume_at(p, chords, fs);
        let (s, ds) = self.fluid.specific_volume_and_slope(p);
        (v / s, dv / s - v * ds / (s * s))
    }

    /// Backward Euler pressure solve over one internal step (module docs): the pressure
    /// `P` with `M(P; chords) = content_old + dt Q(spool, P, p_s, p_t)`, starting the
    /// iteration at `guess`.
    #[allow(clippy::too_many_arguments)]
    pub fn solve(
        &self,
        chords: &[f64],
        content_old: f64,
        spool: f64,
        p_s: f64,
        p_t: f64,
        dt: f64,
        guess: f64,
    ) -> Result<UnitSolution> {
        let scale = (p_s - p_t).abs().max(1e5);
        // residual, its slope and the free strain at `p` with its shared exponential
        // (kept for the fibers' update)
        let residual = |p: f64| {
            let (fs, ex) = self.fiber.free_strain_and_exp(p);
            let (m, dm) = self.content_at(p, chords, fs);
            let (q, dq) = self.valve.flow_and_slope(spool, p, p_s, p_t);
            (m - content_old - dt * q, dm - dt * dq, (fs.0, ex))
        };
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        let mut p = guess;
        let mut found = None;
        let mut evaluations = 0;
        // until the root is bracketed, steps may grow geometrically (a unit squeezed
        // shut or emptied by extreme chords can sit far from the supply range)
        let mut reach = 4.0 * scale;
        for it in 0..200 {
            let (r, dr, fs) = residual(p);
            evaluations += 1;
            if r == 0.0 {
                found = Some((p, dr, fs));
                break;
            }
            if r > 0.0 {
                hi = p;
            } else {
                lo = p;
            }
            let bracketed = lo.is_finite() && hi.is_finite();
            let mut next = if it < 40 && dr > 0.0 {
                p - r / dr
            } else {
                f64::NAN
            };
            if bracketed {
                if !(next > lo && next < hi) {
                    next = 0.5 * (lo + hi);
                }
            } else {
                if !next.is_finite() {
                    next = if r > 0.0 { p - reach } else { p + reach };
                } else {
                    next = next.clamp(p - reach, p + reach);
                }
                reach *= 2.0;
            }
            let tol = 1e-13 * (p.abs() + scale);
            if (next - p).abs() <= tol || (bracketed && hi - lo <= tol) {
                // `p` lies within `tol` of the root (of `next`, or of the bracket's
                // ends); it is taken with the slope just evaluated there, which saves
                // a further evaluation of `M` (the fiber volumes and the fluid's
                // specific volume) per solve. The content update uses the flow at
                // this same `p`, so fluid volume stays conserved to rounding.
                found = Some((p, dr, fs));
                break;
            }
            p = next;
        }
        let (p, dr, (free_strain, shared_exp)) = found.ok_or_else(|| ModelError::Convergence {
            solver: "motor unit pressure (backward Euler)".into(),
            reason: format!("no root after 200 iterations near {p} Pa"),
        })?;
        let flows = self.valve.flows(spool, p, p_s, p_t);
        // implicit response of the supply flow to the rail pressure
        let a = if spool > 0.0 {
            self.valve.cv * spool * self.valve.orifice_slope(p_s - p)
        } else {
            0.0
        } + self.valve.leakage;
        let dp_dps = if dr > 0.0 { dt * a / dr } else { 0.0 };
        Ok(UnitSolution {
            pressure: p,
            flows,
            dsupply_flow_dps: a * (1.0 - dp_dps),
            free_strain,
            shared_exp,
            evaluations,
        })
    }
}
