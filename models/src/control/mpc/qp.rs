//! The convex subproblem of one recruitment plan: given the level sequence
//! over the horizon, the valve spool trajectory of the pooled taut units that minimises
//! tracking error, as a quadratic programme solved by Clarabel (interior point, pure
//! Rust); the plan's cost adds the fluid energy of that trajectory.
//!
//! Variables `z = [p_1..p_N, n_1..n_N]`, the spool position at the end of each horizon
//! step split into its opening to the rail `p_k >= 0` and to the tank `n_k >= 0`
//! (`s_k = p_k - n_k`, V). With the orifice gains of the plan's pressures (Eq 3.4) the
//! stroke is linear in `z` (module `model`):
//! `x_k = x_0 + sum_{i<=k} (b+_i p_i - b-_i n_i) + c_k`, so the cost
//!
//! `J_q = sum_k w_k (x_k - r_k)^2 + mu sum_k (s_k - s_{k-1})^2 + rho |z|^2`
//!
//! is quadratic: `w_k` turns stroke error into angle error (`dt / (R cos theta_k)^2`,
//! rad^2 s per m^2), `mu` smooths the commands and `rho` (tiny) makes `p_k n_k = 0` at
//! the optimum, with a tiny linear cost on `p_k + n_k` (`OPENING_WEIGHT`). The plan's cost is `J = J_q + sum_k e_k p_k` at that optimum: `e_k` is
//! the energy weight times the fluid energy a volt of opening takes from the rail in
//! step `k` (`lambda P_S c_v sqrt(P_S - P_k) dt`, Eq 2.20).
//!
//! Why the energy is not in the QP's objective: within one plan the oil a trajectory
//! takes is its stroke times the pooled fibers' volume slope, fixed by the reference;
//! the only way the QP can save it is by not following. A linear energy term there is
//! a dead band: the marginal tracking cost `2 w e b+` must exceed `e_k` before a volt
//! opens, i.e. errors up to `e_k / (2 w b+)` (about 0.4 deg on the 4.54 kg lift with
//! the default weight) were left standing, most visibly at the sine's reversals. The
//! energy is what tells plans (levels) apart, so it is counted where they are compared.
//! Constraints: `0 <= p_k, n_k <= u_max` and the valve command that moves the spool
//! (first-order lag, `c_k = s_{k-1} + (s_k - s_{k-1}) / alpha`) within `+-u_max`.
//!
//! The sparsity is fixed at construction: each period only the values of `P`, `q` and
//! `b` are overwritten (Clarabel's data updating, presolve off), so nothing is
//! allocated per period by this file.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

use crate::error::{ModelError, Result};

/// Data of one plan's QP (stroke in m, spool in V).
#[derive(Clone, Debug, Default)]
pub struct PlanData {
    /// Stroke per volt of opening to the rail in each step, m/V.
    pub b_in: Vec<f64>,
    /// Stroke per volt of opening to the tank in each step, m/V.
    pub b_out: Vec<f64>,
    /// Stroke error without any valve flow, `x_0 + c_k - r_k`, m.
    pub offset: Vec<f64>,
    /// Tracking weight of each step, rad^2 s / m^2.
    pub weight: Vec<f64>,
    /// Energy weight of a volt of opening to the rail in each step, rad^2 s / V.
    pub energy: Vec<f64>,
    /// Spool now, V.
    pub spool0: f64,
}

impl PlanData {
    /// Data for `n` steps, zeroed.
    pub fn new(n: usize) -> Self {
        Self {
            b_in: vec![0.0; n],
            b_out: vec![0.0; n],
            offset: vec![0.0; n],
            weight: vec![0.0; n],
            energy: vec![0.0; n],
            spool0: 0.0,
        }
    }
}

/// A reusable QP for plans of `n` steps (module docs).
pub struct PlanQp {
    n: usize,
    u_max: f64,
    alpha: f64,
    smooth: f64,
    solver: DefaultSolver<f64>,
    p_vals: Vec<f64>,
    q: Vec<f64>,
    b: Vec<f64>,
    /// `M^T W` workspace: `m[i][k]` for variable `i`, step `k`.
    m: Vec<f64>,
    /// `M` workspace: `mk[k][j]` for step `k`, variable `j`.
    mk: Vec<f64>,
    beta: f64,
}

impl std::fmt::Debug for PlanQp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PlanQp")
            .field("steps", &self.n)
            .finish_non_exhaustive()
    }
}

/// Linear cost of the spool's total opening `p_k + n_k`, rad^2 s / V. It picks, of the
/// splits `s = p - n` that give one flow, the one with `p n = 0` (the QP's tracking term
/// sees only the flow `b+ p - b- n`, so without it the split, and with it the spool, is
/// undetermined). Its dead band, `OPENING_WEIGHT / (2 w b+)`, is 0.0002 deg on the
/// 4.54 kg lift.
const OPENING_WEIGHT: f64 = 1e-8;

/// Tiny ridge on every variable (V^-2 rad^2 s): the split `p n = 0`.
const RIDGE: f64 = 1e-12;

fn settings() -> DefaultSettings<f64> {
    DefaultSettingsBuilder::default()
        .verbose(false)
        .presolve_enable(false)
        .input_sparse_dropzeros(false)
        .max_iter(60)
        .tol_gap_abs(1e-10)
        .tol_gap_rel(1e-7)
        .tol_feas(1e-7)
        .build()
        .expect("constant settings are valid")
}

impl PlanQp {
    /// A QP of `n` steps; spool limit `u_max` (V); one step over the spool's time
    /// constant `dt / tau`; command smoothing `smooth` (rad^2 s / V^2).
    pub fn new(n: usize, u_max: f64, dt_over_tau: f64, smooth: f64) -> Result<Self> {
        let alpha = 1.0 - (-dt_over_tau).exp();
        let nv = 2 * n;
        // P: dense upper triangle, column by column
        let mut colptr = Vec::with_capacity(nv + 1);
        let mut rowval = Vec::with_capacity(nv * (nv + 1) / 2);
        colptr.push(0);
        for j in 0..nv {
            for i in 0..=j {
                rowval.push(i);
            }
            colptr.push(rowval.len());
        }
        let p_vals = vec![1.0; rowval.len()];
        let p = CscMatrix::new(nv, nv, colptr, rowval, p_vals.clone());
        // A: rows 0..nv: -z <= 0; nv..2nv: z <= u_max; then 2 rows per step for the
        // command range. Built dense then compressed (the pattern never changes).
        let rows = 2 * nv + 2 * n;
        let mut dense = vec![vec![0.0; nv]; rows];
        for i in 0..nv {
            dense[i][i] = -1.0;
            dense[nv + i][i] = 1.0;
        }
        let (a1, a0) = (1.0 / alpha, 1.0 - 1.0 / alpha);
        for k in 0..n {
            let r = 2 * nv + 2 * k;
            dense[r][k] = a1;
            dense[r][n + k] = -a1;
            if k > 0 {
                dense[r][k - 1] = a0;
                dense[r][n + k - 1] = -a0;
            }
            let negated: Vec<f64> = dense[r].iter().map(|v| -v).collect();
            dense[r + 1] = negated;
        }
        let a = dense_to_csc(&dense, nv);
        let b = vec![0.0; rows];
        let q = vec![0.0; nv];
        let cones = [SupportedConeT::NonnegativeConeT(rows)];
        let solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings()).map_err(|e| {
            ModelError::Identification {
                name: "mpc.qp".to_string(),
                reason: format!("Clarabel set-up failed: {e:?}"),
            }
        })?;
        Ok(Self {
            n,
            u_max,
            alpha,
            smooth,
            solver,
            p_vals,
            q,
            b,
            m: vec![0.0; nv * n],
            mk: vec![0.0; n * nv],
            beta: mean_spool_weight(alpha, dt_over_tau),
        })
    }

    /// Steps of the plan.
    pub fn steps(&self) -> usize {
        self.n
    }

    /// Solves the plan; writes the spool trajectory `s_1..s_N` (V) into `spool` and
    /// returns the cost `J` (rad^2 s), or `None` where Clarabel did not converge.
    pub fn solve(&mut self, d: &PlanData, spool: &mut [f64]) -> Option<f64> {
        let (n, nv) = (self.n, 2 * self.n);
        // M[k][j]: the stroke of step k per unit of variable j; the flow of step i is
        // its mean spool `beta s_i + (1 - beta) s_{i-1}` times the step's gain
        let beta = self.beta;
        let mean_gain = |g: &[f64], i: usize, k: usize| -> f64 {
            let mut v = 0.0;
            if i <= k {
                v += beta * g[i];
            }
            if i < k {
                v += (1.0 - beta) * g[i + 1];
            }
            v
        };
        for k in 0..n {
            for i in 0..n {
                self.mk[k * nv + i] = mean_gain(&d.b_in, i, k);
                self.mk[k * nv + n + i] = -mean_gain(&d.b_out, i, k);
            }
        }
        for i in 0..nv {
            for k in 0..n {
                self.m[i * n + k] = self.mk[k * nv + i] * d.weight[k];
            }
        }
        let mk = &self.mk;
        let col = |j: usize, k: usize| -> f64 { mk[k * nv + j] };
        // the spool now feeds the first step's mean
        let off0 = self.first_step_offset(d);
        // P = 2 (M^T W M + mu D^T D + rho I), upper triangle column-major
        let mu = self.smooth;
        let mut idx = 0;
        for j in 0..nv {
            for i in 0..=j {
                let mut v = 0.0;
                for k in 0..n {
                    v += self.m[i * n + k] * col(j, k);
                }
                v += mu * dtd(i, j, n) + if i == j { RIDGE } else { 0.0 };
                self.p_vals[idx] = 2.0 * v;
                idx += 1;
            }
        }
        // q = 2 M^T W f + e (on p) - 2 mu D^T d0 (d0 = s_0 on the first difference)
        for i in 0..nv {
            let mut v = 0.0;
            for k in 0..n {
                v += self.m[i * n + k] * (d.offset[k] + off0);
            }
            let sign = if i < n { 1.0 } else { -1.0 };
            let first = if i % n == 0 { sign * d.spool0 } else { 0.0 };
            self.q[i] = 2.0 * v - 2.0 * mu * first + OPENING_WEIGHT;
        }
        // b: bounds; the first command rows carry s_0
        let a0 = 1.0 - 1.0 / self.alpha;
        for i in 0..nv {
            self.b[i] = 0.0;
            self.b[nv + i] = self.u_max;
        }
        for k in 0..n {
            let r = 2 * nv + 2 * k;
            let s0 = if k == 0 { a0 * d.spool0 } else { 0.0 };
            self.b[r] = self.u_max - s0;
            self.b[r + 1] = self.u_max + s0;
        }
        self.solver.update_P(&self.p_vals).ok()?;
        self.solver.update_q(&self.q).ok()?;
        self.solver.update_b(&self.b).ok()?;
        self.solver.solve();
        match self.solver.solution.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {}
            _ => return None,
        }
        let x = &self.solver.solution.x;
        for k in 0..n {
            spool[k] = x[k] - x[n + k];
        }
        let c: f64 = (0..n)
            .map(|k| d.weight[k] * (d.offset[k] + off0).powi(2))
            .sum::<f64>()
            + mu * d.spool0 * d.spool0;
        let energy: f64 = (0..n).map(|k| d.energy[k] * x[k]).sum();
        Some(self.solver.solution.obj_val + c + energy)
    }
}

impl PlanQp {
    /// Stroke the spool now (`s_0`, V) adds to every step through the first step's mean
    /// spool, m.
    fn first_step_offset(&self, d: &PlanData) -> f64 {
        let s0 = d.spool0;
        (1.0 - self.beta) * (d.b_in[0] * s0.max(0.0) - d.b_out[0] * (-s0).max(0.0))
    }

    /// Predicted stroke error at the end of the first step (m) with the spool `s1` (V)
    /// there: `x_1 - r_1`.
    pub fn first_step_error(&self, d: &PlanData, s1: f64) -> f64 {
        d.offset[0]
            + self.first_step_offset(d)
            + self.beta * (d.b_in[0] * s1.max(0.0) - d.b_out[0] * (-s1).max(0.0))
    }
}

/// Weight `beta` of the step's end spool in its mean: under a command held over the
/// step, the first-order spool moves from `s_{k-1}` to `s_k = s_{k-1} + alpha (c -
/// s_{k-1})` and its mean over the step is `s_{k-1} + beta (s_k - s_{k-1})`, `beta =
/// 1 / alpha - tau / dt` (`alpha = 1 - exp(-dt / tau)`). With the 50 ms step and the
/// 10 Hz valve `beta` = 0.73: taking the end spool for the whole step (`beta` = 1)
/// over-predicts every change of flow by a quarter of a step.
pub fn mean_spool_weight(alpha: f64, dt_over_tau: f64) -> f64 {
    (1.0 / alpha - 1.0 / dt_over_tau).clamp(0.0, 1.0)
}

/// Entry `(i, j)` of `D^T D` for the first differences of `s = p - n` (D's first row
/// is `s_1`, the `s_0` part goes to `q`).
fn dtd(i: usize, j: usize, n: usize) -> f64 {
    let (si, ki) = if i < n { (1.0, i) } else { (-1.0, i - n) };
    let (sj, kj) = if j < n { (1.0, j) } else { (-1.0, j - n) };
    // (D^T D)_{kk'} for the n x n first-difference matrix: 2 on the diagonal (1 on the
    // last), -1 off the diagonal
    let v = if ki == kj {
        if ki == n - 1 { 1.0 } else { 2.0 }
    } else if ki.abs_diff(kj) == 1 {
        -1.0
    } else {
        0.0
    };
    si * sj * v
}

fn dense_to_csc(dense: &[Vec<f64>], ncols: usize) -> CscMatrix<f64> {
    let mut colptr = vec![0];
    let (mut rowval, mut nzval) = (Vec::new(), Vec::new());
    for j in 0..ncols {
        for (i, row) in dense.iter().enumerate() {
            if row[j] != 0.0 {
                rowval.push(i);
                nzval.push(row[j]);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(dense.len(), ncols, colptr, rowval, nzval)
}
