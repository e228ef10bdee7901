//! Chapter 1's stated numbers of the latex, Viton and LDPE bladder muscles, computed
//! once (sec 1.3.2-1.6, Fig 1.3, 1.5, 1.8, 1.9, 1.10, 1.15): the pressures for 20 %
//! free strain, the blocked-force ratios, the maximum hysteresis and the cycle
//! efficiencies at 5.2 bar, Eq 1.20 at 6.9 bar. The `chapter1` example prints them,
//! the thesis acceptance tests check them, the report compares them with the thesis.

use crate::Result;
use crate::physics::calibration::Bladder;
use crate::studies::quasi_static::QuasiStaticMuscle;
use crate::units::{P_ATM, bar, psi, to_bar};

/// The three calibrated muscles (Eq 1.17-1.19 presets), in [`Bladder::ALL`]'s order.
pub fn bladder_muscles() -> Result<Vec<(Bladder, QuasiStaticMuscle)>> {
    Bladder::ALL
        .iter()
        .map(|&b| Ok((b, QuasiStaticMuscle::from_calibrated(&b.muscle()?)?)))
        .collect()
}

/// The muscle of `b` in `muscles` (as [`bladder_muscles`] returns them), `None` when
/// it holds none.
pub fn muscle_of(
    muscles: &[(Bladder, QuasiStaticMuscle)],
    b: Bladder,
) -> Option<&QuasiStaticMuscle> {
    muscles.iter().find(|(x, _)| *x == b).map(|x| &x.1)
}

/// Lowest pressure at which the free strain (Eq 1.19) reaches `target`, Pa, by 100
/// bisection steps over 1 Pa .. 20 bar; 20 bar when it is never reached.
pub fn pressure_for_free_strain(m: &QuasiStaticMuscle, target: f64) -> f64 {
    let (mut lo, mut hi) = (1.0, bar(20.0));
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if m.free_strain(mid) >= target {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

/// Pressures of the blocked-force comparison: 0.34-6.9 bar in 5 psi steps (the range
/// of the thesis's fits, Fig 1.8, 1.13; the exact test pressures are not stated).
pub fn blocked_force_pressures() -> Vec<f64> {
    (1..=20).map(|k| psi(5.0 * f64::from(k))).collect()
}

/// Mean over [`blocked_force_pressures`] of `m`'s blocked force (Eq 1.18) over
/// `latex`'s (sec 1.4.2, Fig 1.8 (b)).
pub fn mean_blocked_force_ratio(m: &QuasiStaticMuscle, latex: &QuasiStaticMuscle) -> f64 {
    let tested = blocked_force_pressures();
    tested
        .iter()
        .map(|&p| {
            m.force.contraction.blocked_force(&m.geometry, p)
                / latex.force.contraction.blocked_force(&latex.geometry, p)
        })
        .sum::<f64>()
        / tested.len() as f64
}

/// The numbers chapter 1 states (fractions, bar).
#[derive(Clone, Debug, PartialEq)]
pub struct BladderNumbers {
    /// Ideal maximum strain (Eq 1.14) at latex's braid angle, fraction.
    pub max_strain: f64,
    /// Pressure for 20 % free strain: latex, Viton, LDPE, bar.
    pub p20: [f64; 3],
    /// Mean blocked force over latex's minus 1: LDPE, Viton.
    pub blocked_vs_latex: [f64; 2],
    /// Maximum hysteresis at 5.2 bar, fraction of full-scale output: latex, Viton, LDPE.
    pub hysteresis: [f64; 3],
    /// Latex at 5.2 bar: hydraulic, pneumatic cycle efficiency.
    pub latex_cycle: (f64, f64),
    /// Latex at 5.2 bar: best hydraulic efficiency over a stroke from full length.
    pub latex_limited_stroke: f64,
    /// LDPE, Eq 1.20 at 6.9 bar.
    pub ldpe_model_6_9: f64,
    /// LDPE hydraulic cycle efficiency at 5.2 bar.
    pub ldpe_cycle: f64,
}

impl BladderNumbers {
    /// Computes every number from the three calibrated muscles (as [`bladder_muscles`]
    /// builds them).
    pub fn compute(
        latex: &QuasiStaticMuscle,
        viton: &QuasiStaticMuscle,
        ldpe: &QuasiStaticMuscle,
    ) -> Result<Self> {
        let p52 = bar(5.2);
        let cl = latex.cycle(p52, P_ATM, None)?;
        let cd = ldpe.cycle(p52, P_ATM, None)?;
        let p20 = |m: &QuasiStaticMuscle| to_bar(pressure_for_free_strain(m, 0.20));
        Ok(Self {
            max_strain: latex.geometry.max_strain(),
            p20: [p20(latex), p20(viton), p20(ldpe)],
            blocked_vs_latex: [
                mean_blocked_force_ratio(ldpe, latex) - 1.0,
                mean_blocked_force_ratio(viton, latex) - 1.0,
            ],
            hysteresis: [
                latex.max_hysteresis(p52)?.fraction_fso,
                viton.max_hysteresis(p52)?.fraction_fso,
                ldpe.max_hysteresis(p52)?.fraction_fso,
            ],
            latex_cycle: (cl.hydraulic_efficiency, cl.pneumatic_efficiency),
            latex_limited_stroke: limited_stroke_efficiency(latex, p52)?,
            ldpe_model_6_9: ldpe.model_efficiency(bar(6.9))?,
            ldpe_cycle: cd.hydraulic_efficiency,
        })
    }
}

/// The best hydraulic efficiency over a stroke from full length at `p_max` (sec 1.6:
/// "if the stroke range was limited"), over 400 strokes up to the free strain.
pub fn limited_stroke_efficiency(m: &QuasiStaticMuscle, p_max: f64) -> Result<f64> {
    let top = m.free_strain(p_max);
    let strokes: Vec<f64> = (1..=400).map(|i| top * i as f64 / 400.0).collect();
    Ok(m.cycle_vs_contraction(p_max, P_ATM, &strokes)?
        .iter()
        .map(|x| x.hydraulic_efficiency)
        .fold(f64::NAN, f64::max))
}
