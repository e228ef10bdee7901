//! Adaptive Simpson quadrature for the energy integrals of the quasi-static cycle
//! (Eq 1.1, 1.2, 1.20).

use crate::error::{self, ModelError, Result};

/// Integral of `f` over `[a, b]` by adaptive Simpson with Richardson correction,
/// to absolute tolerance `tol` (plus a relative `1e-13` of the running estimate to
/// stop at round-off). Errors if the integrand is not finite somewhere it is sampled
/// or if the recursion depth (50) is exhausted before the tolerance is met.
pub fn adaptive_simpson<F: Fn(f64) -> f64>(f: F, a: f64, b: f64, tol: f64) -> Result<f64> {
    error::finite("quadrature.a", a)?;
    error::finite("quadrature.b", b)?;
    error::positive("quadrature.tol", tol)?;
    if a == b {
        return Ok(0.0);
    }
    let eval = |x: f64| -> Result<f64> {
        let y = f(x);
        if y.is_finite() {
            Ok(y)
        } else {
            Err(ModelError::NotFinite {
                name: format!("integrand at {x}"),
                value: y,
            })
        }
    };
    let (fa, fb) = (eval(a)?, eval(b)?);
    let m = 0.5 * (a + b);
    let fm = eval(m)?;
    let whole = (b - a) / 6.0 * (fa + 4.0 * fm + fb);
    recurse(&eval, a, b, fa, fm, fb, whole, tol, 50)
}

#[allow(clippy::too_many_arguments)]
fn recurse<E: Fn(f64) -> Result<f64>>(
    eval: &E,
    a: f64,
    b: f64,
    fa: f64,
    fm: f64,
    fb: f64,
    whole: f64,
    tol: f64,
    depth: u32,
) -> Result<f64> {
    let m = 0.5 * (a + b);
    let (lm, rm) = (0.5 * (a + m), 0.5 * (m + b));
    let (flm, frm) = (eval(lm)?, eval(rm)?);
    let left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
    let right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
    let delta = left + right - whole;
    if delta.abs() <= 15.0 * tol || delta.abs() <= 1e-13 * (left + right).abs() {
        return Ok(left + right + delta / 15.0);
    }
    if depth == 0 {
        return Err(ModelError::Convergence {
            solver: "adaptive Simpson quadrature".into(),
            reason: format!("tolerance {tol} not met on [{a}, {b}]"),
        });
    }
    Ok(
        recurse(eval, a, m, fa, flm, fm, left, 0.5 * tol, depth - 1)?
            + recurse(eval, m, b, fm, frm, fb, right, 0.5 * tol, depth - 1)?,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrates_known_functions_to_tolerance() {
        let v = adaptive_simpson(|x| x.sin(), 0.0, std::f64::consts::PI, 1e-12).unwrap();
        assert!((v - 2.0).abs() < 1e-11);
        let v = adaptive_simpson(|x| (-x).exp(), 0.0, 30.0, 1e-12).unwrap();
        assert!((v - (1.0 - (-30.0_f64).exp())).abs() < 1e-11);
        // a kink, as the tension has at the free strain
        let v = adaptive_simpson(|x: f64| (0.3 - x).max(0.0), 0.0, 1.0, 1e-10).unwrap();
        assert!((v - 0.045).abs() < 1e-9);
        assert_eq!(adaptive_simpson(|x| x, 1.0, 1.0, 1e-9).unwrap(), 0.0);
        let back = adaptive_simpson(|x| x, 1.0, 0.0, 1e-12).unwrap();
        assert!((back + 0.5).abs() < 1e-12);
    }

    #[test]
    fn bad_integrand_or_tolerance_is_an_error() {
        assert!(adaptive_simpson(|x| 1.0 / x, 0.0, 1.0, 1e-9).is_err());
        assert!(adaptive_simpson(|x| x, 0.0, 1.0, 0.0).is_err());
        assert!(adaptive_simpson(|x| x, f64::NAN, 1.0, 1e-9).is_err());
    }
}
