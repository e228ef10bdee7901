//! Least-squares identification of the statics' parameters from measured samples
//! (SI units, plain slices; reading files is the caller's business):
//!
//! - the effective initial braid angle from delivered volume versus strain (Eq 2.9,
//!   Fig 2.8; optionally with the slack volume `V_P` of Eq 1.12) or versus arm angle
//!   (Eq 3.8 with Eq 3.2, Fig 3.6);
//! - the valve coefficient `c_v` from flow gain versus supply pressure (Eq 3.5,
//!   `K_q0 = c_v sqrt(P_S/2)`, Fig 3.7 (b));
//! - the force constants `kappa_F`, `a_kappa_eps`, `b_kappa_eps` of Eq 2.13-2.14 from
//!   force-strain-pressure samples (Fig 2.9).
//!
//! The braid-angle problem is linear in `u = 1/sin^2(alpha0)` (since
//! `1/tan^2 = u - 1`): `dV = N V0 [u ((1-e) - (1-e)^3) + (1-e)^3 - 1] (+ V_P)`, and
//! `u <-> alpha0` is one-to-one on `(0, 90 deg)`, so the linear least-squares solution in
//! `u` is the exact least-squares estimate of `alpha0` (no iteration, no local minima).
//! The force constants are nonlinear: a coarse grid over `(a, b)` with the optimal
//! `kappa_F` for each, then Levenberg-Marquardt. Every result carries the RMS residual.

use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{self, ModelError, Result};
use crate::physics::force::{ForceCorrection, ForceLaw, StrainCorrection};
use crate::physics::geometry::{MuscleGeometry, NEUTRAL_BRAID_ANGLE};
use crate::rig::recruitment_statics::RigLever;

/// Estimated effective initial braid angle.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BraidAngleEstimate {
    /// Effective initial braid angle `alpha0`, rad.
    pub alpha0: f64,
    /// Slack volume `V_P`, m^3 (0 when not fitted).
    pub slack_volume: f64,
    /// RMS of the volume residuals, m^3.
    pub rms_residual: f64,
    /// Number of samples used.
    pub samples: usize,
}

/// Estimated valve orifice coefficient.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FlowCoefficientEstimate {
    /// `c_v`, m^3/s / V / sqrt(Pa).
    pub c_v: f64,
    /// RMS of the flow-gain residuals, m^3/s/V.
    pub rms_residual: f64,
    /// Number of samples used.
    pub samples: usize,
}

/// Estimated force constants of Eq 2.14.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ForceConstantsEstimate {
    /// `kappa_F`, dimensionless.
    pub kappa_f: f64,
    /// `a_kappa_eps`, dimensionless.
    pub a_kappa_eps: f64,
    /// `b_kappa_eps`, 1/Pa.
    pub b_kappa_eps: f64,
    /// RMS of the force residuals, N.
    pub rms_residual: f64,
    /// Levenberg-Marquardt iterations taken.
    pub iterations: usize,
}

impl ForceConstantsEstimate {
    /// The estimate as a [`ForceLaw`] (constant `kappa_F`, exponential `kappa_eps`).
    pub fn to_law(&self) -> ForceLaw {
        ForceLaw {
            kappa_f: ForceCorrection::Constant {
                kappa_f: self.kappa_f,
            },
            kappa_eps: StrainCorrection::Exponential {
                a: self.a_kappa_eps,
                b: self.b_kappa_eps,
            },
        }
    }
}

fn fail(name: &str, reason: impl Into<String>) -> ModelError {
    ModelError::Identification {
        name: name.to_string(),
        reason: reason.into(),
    }
}

fn check_pair(xname: &str, x: &[f64], yname: &str, y: &[f64], min: usize) -> Result<()> {
    error::finite_slice(xname, x, x.len())?;
    error::finite_slice(yname, y, x.len())?;
    if x.len() < min {
        return Err(fail(
            yname,
            format!("need at least {min} samples, got {}", x.len()),
        ));
    }
    Ok(())
}

/// Least-squares effective initial braid angle from delivered volume `volumes` (m^3)
/// versus strain `strains` of `n_fibers` identical fibers of initial radius `r0` and
/// length `l0` (m) (Eq 2.9 with `n_fibers = 2i`). With `fit_slack_volume` the slack
/// volume `V_P` of Eq 1.12 is estimated as well (volume measured from the
/// unpressurised state); otherwise it is taken as zero (Eq 2.8-2.9).
///
/// Errors: unequal or non-finite slices, too few samples, no strain away from zero
/// (the angle is then unobservable), or a fit outside `(0, 54.7 deg)`.
pub fn braid_angle_from_strain(
    r0: f64,
    l0: f64,
    n_fibers: usize,
    strains: &[f64],
    volumes: &[f64],
    fit_slack_volume: bool,
) -> Result<BraidAngleEstimate> {
    error::positive("r0", r0)?;
    error::positive("l0", l0)?;
    if n_fibers == 0 {
        return Err(error::out_of_range("n_fibers", 0.0, "must be >= 1"));
    }
    let min = if fit_slack_volume { 3 } else { 2 };
    check_pair("strains", strains, "volumes", volumes, min)?;
    if let Some(k) = strains.iter().position(|&e| !(-1.0..1.0).contains(&e)) {
        return Err(error::out_of_range(
            &format!("strains[{k}]"),
            strains[k],
            "strain must lie in (-1, 1)",
        ));
    }
    let scale = n_fibers as f64 * std::f64::consts::PI * r0 * r0 * l0;
    // y = u * x + c * 1, with y, x, c in units of the bundle's initial volume
    let rows: Vec<(f64, f64)> = strains
        .iter()
        .zip(volumes)
        .map(|(&e, &v)| {
            let s = 1.0 - e;
            (s - s * s * s, v / scale - (s * s * s - 1.0))
        })
        .collect();
    let sxx: f64 = rows.iter().map(|r| r.0 * r.0).sum();
    let spread = rows.iter().map(|r| r.0.abs()).fold(0.0, f64::max);
    if spread < 1e-9 {
        return Err(fail(
            "alpha0",
            "all strains are zero: the volume does not depend on the braid angle there",
        ));
    }
    let (u, c) = if fit_slack_volume {
        let n = rows.len() as f64;
        let sx: f64 = rows.iter().map(|r| r.0).sum();
        let sy: f64 = rows.iter().map(|r| r.1).sum();
        let sxy: f64 = rows.iter().map(|r| r.0 * r.1).sum();
        let m = Matrix2::new(sxx, sx, sx, n);
        let det = m.determinant();
        if det.abs() <= 1e-12 * sxx * n {
            return Err(fail(
                "alpha0",
                "strains do not vary: braid angle and slack volume cannot be separated",
            ));
        }
        let sol = m
            .try_inverse()
            .ok_or_else(|| fail("alpha0", "singular normal equations"))?
            * Vector2::new(sxy, sy);
        (sol[0], sol[1])
    } else {
        let sxy: f64 = rows.iter().map(|r| r.0 * r.1).sum();
        (sxy / sxx, 0.0)
    };
    if !u.is_finite() || u <= 1.0 {
        return Err(fail(
            "alpha0",
            format!(
                "fitted 1/sin^2(alpha0) = {u} has no braid angle (data not a McKibben volume curve)"
            ),
        ));
    }
    let alpha0 = (1.0 / u.sqrt()).asin();
    if alpha0 >= NEUTRAL_BRAID_ANGLE {
        return Err(fail(
            "alpha0",
            format!(
                "fitted angle {:.2} deg is not below the neutral 54.7 deg",
                alpha0.to_degrees()
            ),
        ));
    }
    let sse: f64 = rows
        .iter()
        .map(|r| {
            let d = (r.1 - u * r.0 - c) * scale;
            d * d
        })
        .sum();
    Ok(BraidAngleEstimate {
        alpha0,
        slack_volume: c * scale,
        rms_residual: (sse / rows.len() as f64).sqrt(),
        samples: rows.len(),
    })
}

/// Least-squares effective initial braid angle from delivered volume versus arm angle
/// `angles` (rad) on the rig `lever` (Eq 3.8 with `x = R (sin theta - sin theta_0)`,
/// Eq 3.2; the thesis fits 29.7 deg for 6 fibers, sec 3.4.1).
pub fn braid_angle_from_arm_angle(
    r0: f64,
    l0: f64,
    n_fibers: usize,
    lever: &RigLever,
    angles: &[f64],
    volumes: &[f64],
) -> Result<BraidAngleEstimate> {
    lever.validate()?;
    error::positive("l0", l0)?;
    error::finite_slice("angles", angles, angles.len())?;
    let strains: Vec<f64> = angles.iter().map(|&th| lever.strain(l0, th)).collect();
    braid_angle_from_strain(r0, l0, n_fibers, &strains, volumes, false)
}

/// Least-squares valve coefficient from flow gains `flow_gains` (m^3/s/V) measured at
/// supply pressures `supply_pressures` (Pa): `K_q0 = c_v sqrt(P_S / 2)` (Eq 3.5), a
/// line through the origin in `sqrt(P_S/2)`.
pub fn flow_coefficient(
    supply_pressures: &[f64],
    flow_gains: &[f64],
) -> Result<FlowCoefficientEstimate> {
    check_pair(
        "supply_pressures",
        supply_pressures,
        "flow_gains",
        flow_gains,
        1,
    )?;
    if let Some(k) = supply_pressures.iter().position(|&p| p < 0.0) {
        return Err(error::out_of_range(
            &format!("supply_pressures[{k}]"),
            supply_pressures[k],
            "supply pressure must be >= 0",
        ));
    }
    let xs: Vec<f64> = supply_pressures.iter().map(|&p| (0.5 * p).sqrt()).collect();
    let sxx: f64 = xs.iter().map(|x| x * x).sum();
    if sxx <= 0.0 {
        return Err(fail("c_v", "all supply pressures are zero"));
    }
    let sxy: f64 = xs.iter().zip(flow_gains).map(|(x, y)| x * y).sum();
    let c_v = sxy / sxx;
    let sse: f64 = xs
        .iter()
        .zip(flow_gains)
        .map(|(x, y)| (y - c_v * x).powi(2))
        .sum();
    Ok(FlowCoefficientEstimate {
        c_v,
        rms_residual: (sse / xs.len() as f64).sqrt(),
        samples: xs.len(),
    })
}

/// Force samples of a recruitment level for [`force_constants`].
#[derive(Clone, Copy, Debug)]
pub struct ForceSamples<'a> {
    /// Strains (contraction branch).
    pub strains: &'a [f64],
    /// Gauge pressures, Pa.
    pub pressures: &'a [f64],
    /// Measured tensions, N.
    pub forces: &'a [f64],
}

struct ForceProblem<'a> {
    g: MuscleGeometry,
    n: f64,
    s: ForceSamples<'a>,
    p_scale: f64,
}

impl ForceProblem<'_> {
    /// Model tension and its gradient in `(kappa_F, a, beta)` with `b = beta / p_scale`.
    fn eval(&self, k: usize, th: &Vector3<f64>) -> (f64, Vector3<f64>) {
        let (kf, a, beta) = (th[0], th[1], th[2]);
        let (e, p) = (self.s.strains[k], self.s.pressures[k]);
        let ex = (-beta * p / self.p_scale).exp();
        let ke = 1.0 + a * ex;
        let s = 1.0 - ke * e;
        let bracket = self.g.a() * s * s - self.g.b();
        let c = self.n * self.g.area0() * p;
        // beyond the free strain (s below 1/(sqrt 3 cos alpha0)) or p <= 0: no tension
        let s_free = (self.g.b() / self.g.a()).sqrt();
        if p <= 0.0 || bracket <= 0.0 || (e > 0.0 && s <= s_free) {
            return (0.0, Vector3::zeros());
        }
        let df_dke = kf * c * self.g.a() * 2.0 * s * (-e);
        (
            kf * c * bracket,
            Vector3::new(
                c * bracket,
                df_dke * ex,
                df_dke * (-a * p / self.p_scale * ex),
            ),
        )
    }

    fn sse(&self, th: &Vector3<f64>) -> f64 {
        (0..self.s.forces.len())
            .map(|k| (self.s.forces[k] - self.eval(k, th).0).powi(2))
            .sum()
    }

    /// Optimal kappa_F for given (a, beta): linear least squares.
    fn best_kappa_f(&self, a: f64, beta: f64) -> f64 {
        let th = Vector3::new(1.0, a, beta);
        let (mut num, mut den) = (0.0, 0.0);
        for k in 0..self.s.forces.len() {
            let h = self.eval(k, &th).0;
            num += h * self.s.forces[k];
            den += h * h;
        }
        if den > 0.0 { num / den } else { 0.0 }
    }
}

/// Least-squares force constants of Eq 2.13-2.14 (`kappa_F` constant,
/// `kappa_eps = 1 + a e^(-b P)`) for a recruitment level of `n_fibers` fibers of
/// geometry `geometry` (with its effective initial braid angle) from contraction-branch
/// samples (Fig 2.9). Needs samples at two or more pressures and some away from full
/// length; errors name what is missing.
pub fn force_constants(
    geometry: &MuscleGeometry,
    n_fibers: usize,
    samples: ForceSamples<'_>,
) -> Result<ForceConstantsEstimate> {
    let p_max = check_force_samples(geometry, n_fibers, &samples)?;
    let len = samples.forces.len();
    let prob = ForceProblem {
        g: *geometry,
        n: n_fibers as f64,
        s: samples,
        p_scale: p_max,
    };
    let (sse, th, iterations) = prob.levenberg_marquardt(prob.grid_start());
    // Identifiability at the solution: J^T J must be well conditioned.
    if !prob.identifiable(&th) {
        return Err(fail(
            "a_kappa_eps, b_kappa_eps",
            "the samples do not determine all three constants (singular Jacobian)",
        ));
    }
    if !th[0].is_finite() || th[0] <= 0.0 {
        return Err(fail(
            "kappa_F",
            format!("fitted kappa_F = {} is not positive", th[0]),
        ));
    }
    Ok(ForceConstantsEstimate {
        kappa_f: th[0],
        a_kappa_eps: th[1],
        b_kappa_eps: th[2] / p_max,
        rms_residual: (sse / len as f64).sqrt(),
        iterations,
    })
}

/// Checks [`force_constants`]' inputs; returns the highest sample pressure, Pa.
fn check_force_samples(
    geometry: &MuscleGeometry,
    n_fibers: usize,
    samples: &ForceSamples<'_>,
) -> Result<f64> {
    geometry.validate()?;
    if n_fibers == 0 {
        return Err(error::out_of_range("n_fibers", 0.0, "must be >= 1"));
    }
    let len = samples.forces.len();
    error::finite_slice("strains", samples.strains, len)?;
    error::finite_slice("pressures", samples.pressures, len)?;
    error::finite_slice("forces", samples.forces, len)?;
    if len < 4 {
        return Err(fail(
            "kappa_F, a_kappa_eps, b_kappa_eps",
            format!("need at least 4 samples, got {len}"),
        ));
    }
    let p_max = samples
        .pressures
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    let p_min = samples
        .pressures
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    if p_max <= 0.0 || p_min < 0.0 {
        return Err(fail("pressures", "need positive gauge pressures"));
    }
    if p_max - p_min < 1e-6 * p_max {
        return Err(fail(
            "a_kappa_eps, b_kappa_eps",
            "all samples at one pressure: kappa_eps(P) is then a single number, a and b cannot be separated",
        ));
    }
    if samples.strains.iter().all(|&e| e.abs() < 1e-9) {
        return Err(fail(
            "a_kappa_eps, b_kappa_eps",
            "all samples at full length (blocked force): the strain correction is unobservable",
        ));
    }
    Ok(p_max)
}

impl ForceProblem<'_> {
    /// Coarse grid start: beta = b * p_max in [0.05, 20] (log), a in [0, 4], each with
    /// its best kappa_F; returns (SSE, parameters).
    fn grid_start(&self) -> (f64, Vector3<f64>) {
        let mut best = (f64::INFINITY, Vector3::new(1.0, 0.0, 1.0));
        for ib in 0..25 {
            let beta = 0.05 * (400.0_f64).powf(ib as f64 / 24.0);
            for ia in 0..=40 {
                let a = 0.1 * ia as f64;
                let kf = self.best_kappa_f(a, beta);
                let th = Vector3::new(kf, a, beta);
                let sse = self.sse(&th);
                if sse < best.0 {
                    best = (sse, th);
                }
            }
        }
        best
    }

    /// Levenberg-Marquardt from `best` (at most 500 iterations); returns (SSE,
    /// parameters, iterations).
    fn levenberg_marquardt(&self, best: (f64, Vector3<f64>)) -> (f64, Vector3<f64>, usize) {
        let (mut sse, mut th) = best;
        let mut lambda = 1e-3;
        let mut iterations = 0;
        for it in 0..500 {
            iterations = it + 1;
            let mut jtj = Matrix3::zeros();
            let mut jtr = Vector3::zeros();
            for k in 0..self.s.forces.len() {
                let (f, grad) = self.eval(k, &th);
                let r = self.s.forces[k] - f;
                jtj += grad * grad.transpose();
                jtr += grad * r;
            }
            let mut improved = false;
            for _ in 0..30 {
                let mut m = jtj;
                for d in 0..3 {
                    m[(d, d)] += lambda * jtj[(d, d)].max(1e-12);
                }
                let Some(step) = m.cholesky().map(|c| c.solve(&jtr)) else {
                    lambda *= 10.0;
                    continue;
                };
                let mut cand = th + step;
                cand[2] = cand[2].max(1e-6);
                let cand_sse = self.sse(&cand);
                if cand_sse < sse {
                    let rel = (sse - cand_sse) / sse.max(f64::MIN_POSITIVE);
                    th = cand;
                    sse = cand_sse;
                    lambda = (lambda * 0.3).max(1e-12);
                    improved = rel > 1e-14;
                    break;
                }
                lambda *= 10.0;
            }
            if !improved {
                break;
            }
        }
        (sse, th, iterations)
    }

    /// Whether the scaled `J^T J` at `th` is well conditioned (all three constants
    /// determined).
    fn identifiable(&self, th: &Vector3<f64>) -> bool {
        let mut jtj = Matrix3::zeros();
        for k in 0..self.s.forces.len() {
            let (_, grad) = self.eval(k, th);
            jtj += grad * grad.transpose();
        }
        let d = Matrix3::from_diagonal(
            &jtj.diagonal()
                .map(|x| 1.0 / x.max(f64::MIN_POSITIVE).sqrt()),
        );
        let scaled = d * jtj * d;
        let eig = scaled.symmetric_eigenvalues();
        let (emin, emax) = (eig.min(), eig.max());
        emin.is_finite() && emax.is_finite() && emin > 1e-12 * emax
    }
}
