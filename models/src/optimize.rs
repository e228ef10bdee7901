//! Derivative-free minimisation (Nelder-Mead simplex) for least-squares fits whose
//! residuals come from simulations: closed-loop runs give residuals that move in small
//! steps (a recruitment shift a millisecond earlier), so finite-difference Jacobians are
//! unreliable and a simplex search on the sum of squares is the robust choice
//! (Lagarias et al., SIAM J. Optim. 9 (1998): reflection 1, expansion 2, contraction
//! 1/2, shrink 1/2).
//!
//! Bounds are the caller's: fit in unbounded coordinates (e.g. a logistic map onto the
//! admissible interval).

use serde::{Deserialize, Serialize};

use crate::error::{self, ModelError, Result};

/// Settings of [`nelder_mead`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct NelderMead {
    /// Edge of the initial simplex along each coordinate (in the fitted coordinates).
    pub initial_step: f64,
    /// Stop when the spread of the simplex's values is below this...
    pub value_tolerance: f64,
    /// ... and every vertex lies within this of the best one (max norm).
    pub point_tolerance: f64,
    /// Most objective evaluations.
    pub max_evaluations: usize,
}

impl Default for NelderMead {
    fn default() -> Self {
        Self {
            initial_step: 0.25,
            value_tolerance: 1e-6,
            point_tolerance: 1e-4,
            max_evaluations: 400,
        }
    }
}

/// Result of [`nelder_mead`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Minimum {
    /// Best point found.
    pub point: Vec<f64>,
    /// Objective there.
    pub value: f64,
    /// Objective evaluations used.
    pub evaluations: usize,
    /// Whether the tolerances were met (false: stopped at `max_evaluations`).
    pub converged: bool,
}

/// Minimises `f` from `start` by the Nelder-Mead simplex method. `f` may fail (the
/// error is returned) or return a non-finite value (treated as +infinity, so the
/// search backs away from it). Errors when `start` is empty or not finite.
pub fn nelder_mead<F>(mut f: F, start: &[f64], settings: &NelderMead) -> Result<Minimum>
where
    F: FnMut(&[f64]) -> Result<f64>,
{
    let n = start.len();
    if n == 0 {
        return Err(error::out_of_range(
            "start",
            0.0,
            "needs at least one coordinate",
        ));
    }
    error::finite_slice("start", start, n)?;
    error::positive("nelder_mead.initial_step", settings.initial_step)?;
    let mut evaluations = 0usize;
    let mut eval = |x: &[f64], evaluations: &mut usize| -> Result<f64> {
        *evaluations += 1;
        let v = f(x)?;
        Ok(if v.is_finite() { v } else { f64::INFINITY })
    };
    let mut simplex: Vec<(Vec<f64>, f64)> = Vec::with_capacity(n + 1);
    let v0 = eval(start, &mut evaluations)?;
    simplex.push((start.to_vec(), v0));
    for i in 0..n {
        let mut x = start.to_vec();
        x[i] += settings.initial_step;
        let v = eval(&x, &mut evaluations)?;
        simplex.push((x, v));
    }
    let mut converged = false;
    while evaluations < settings.max_evaluations {
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        let (best, worst) = (simplex[0].1, simplex[n].1);
        let spread = simplex[1..]
            .iter()
            .flat_map(|(x, _)| x.iter().zip(&simplex[0].0).map(|(a, b)| (a - b).abs()))
            .fold(0.0, f64::max);
        if (worst - best).abs() <= settings.value_tolerance && spread <= settings.point_tolerance {
            converged = true;
            break;
        }
        let centroid: Vec<f64> = (0..n)
            .map(|j| simplex[..n].iter().map(|(x, _)| x[j]).sum::<f64>() / n as f64)
            .collect();
        let along = |t: f64| -> Vec<f64> {
            centroid
                .iter()
                .zip(&simplex[n].0)
                .map(|(c, w)| c + t * (c - w))
                .collect()
        };
        let xr = along(1.0);
        let vr = eval(&xr, &mut evaluations)?;
        if vr < simplex[0].1 {
            let xe = along(2.0);
            let ve = eval(&xe, &mut evaluations)?;
            simplex[n] = if ve < vr { (xe, ve) } else { (xr, vr) };
        } else if vr < simplex[n - 1].1 {
            simplex[n] = (xr, vr);
        } else {
            let (xc, vc) = if vr < worst {
                let xc = along(0.5);
                let vc = eval(&xc, &mut evaluations)?;
                (xc, vc)
            } else {
                let xc = along(-0.5);
                let vc = eval(&xc, &mut evaluations)?;
                (xc, vc)
            };
            if vc < vr.min(worst) {
                simplex[n] = (xc, vc);
            } else {
                let x0 = simplex[0].0.clone();
                for (x, v) in simplex.iter_mut().skip(1) {
                    for (xi, bi) in x.iter_mut().zip(&x0) {
                        *xi = bi + 0.5 * (*xi - bi);
                    }
                    *v = eval(x, &mut evaluations)?;
                }
            }
        }
    }
    simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
    let (point, value) = simplex.swap_remove(0);
    if !value.is_finite() {
        return Err(ModelError::Convergence {
            solver: "nelder_mead".to_string(),
            reason: "the objective is not finite anywhere the simplex went".to_string(),
        });
    }
    Ok(Minimum {
        point,
        value,
        evaluations,
        converged,
    })
}

/// Maps an unbounded coordinate `u` onto `(lo, hi)` (logistic), for bounded fits.
pub fn to_interval(u: f64, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) / (1.0 + (-u).exp())
}

/// Inverse of [`to_interval`]: the coordinate of `x` in `(lo, hi)` (clamped 1e-9 inside).
pub fn from_interval(x: f64, lo: f64, hi: f64) -> f64 {
    let t = ((x - lo) / (hi - lo)).clamp(1e-9, 1.0 - 1e-9);
    (t / (1.0 - t)).ln()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rosenbrock's valley: the minimum (1, 1) from the classic start (-1.2, 1).
    #[test]
    fn finds_the_rosenbrock_minimum() {
        let f = |x: &[f64]| Ok(100.0 * (x[1] - x[0] * x[0]).powi(2) + (1.0 - x[0]).powi(2));
        let s = NelderMead {
            value_tolerance: 1e-12,
            point_tolerance: 1e-8,
            max_evaluations: 2000,
            ..NelderMead::default()
        };
        let m = nelder_mead(f, &[-1.2, 1.0], &s).unwrap();
        assert!(m.converged, "{m:?}");
        assert!(
            (m.point[0] - 1.0).abs() < 1e-4 && (m.point[1] - 1.0).abs() < 1e-4,
            "{m:?}"
        );
    }

    #[test]
    fn a_failing_objective_and_a_bad_start_are_errors() {
        let bad = |_: &[f64]| Err(error::out_of_range("x", 0.0, "always"));
        assert!(nelder_mead(bad, &[0.0], &NelderMead::default()).is_err());
        let ok = |x: &[f64]| Ok(x[0] * x[0]);
        assert!(nelder_mead(ok, &[], &NelderMead::default()).is_err());
        assert!(nelder_mead(ok, &[f64::NAN], &NelderMead::default()).is_err());
    }

    #[test]
    fn the_interval_map_round_trips() {
        for x in [0.51, 0.7, 0.99] {
            assert!((to_interval(from_interval(x, 0.5, 1.0), 0.5, 1.0) - x).abs() < 1e-12);
        }
    }
}
