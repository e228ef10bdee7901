//! Cylindrical McKibben muscle geometry: volume, delivered volume and flow demand.
//!
//! The braided mesh follows the pantograph opening principle with inextensible fibres
//! (Eq 1.9): `l/l0 = cos(alpha)/cos(alpha0)`, `r/r0 = sin(alpha)/sin(alpha0)`, and the
//! muscle stays a cylinder (Eq 1.8), which the thesis validates for slenderness
//! `l0/r0 >= 23` (sec 1.5.1). Strain is contraction: `eps = (l0 - l)/l0` (Eq 1.1).

use serde::{Deserialize, Serialize};

use crate::error::{self, Result};

/// Neutral braid angle `atan(sqrt 2)` (54.7 deg): above it a McKibben muscle extends.
pub const NEUTRAL_BRAID_ANGLE: f64 = 0.955_316_618_124_509_2;

/// Initial (longest, unpressurised) geometry of one McKibben muscle fibre.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MuscleGeometry {
    /// Initial radius `r0`, m.
    pub r0: f64,
    /// Initial (active) length `l0`, m.
    pub l0: f64,
    /// Initial braid angle `alpha0` w.r.t. the muscle axis, rad.
    pub alpha0: f64,
}

impl MuscleGeometry {
    /// Validated geometry: `r0 > 0`, `l0 > 0`, `alpha0` in `(0, 54.7 deg)`.
    pub fn new(r0: f64, l0: f64, alpha0: f64) -> Result<Self> {
        let g = Self { r0, l0, alpha0 };
        g.validate()?;
        Ok(g)
    }

    /// Checks the invariants of [`MuscleGeometry::new`] (for values built by hand or
    /// read from a preset).
    pub fn validate(&self) -> Result<()> {
        error::positive("geometry.r0", self.r0)?;
        error::positive("geometry.l0", self.l0)?;
        error::in_open_range(
            "geometry.alpha0",
            self.alpha0,
            0.0,
            NEUTRAL_BRAID_ANGLE,
            "initial braid angle must lie in (0, 54.7 deg) for a contractile muscle",
        )?;
        Ok(())
    }

    /// Geometric constant `a = 3 / tan^2(alpha0)` (Eq 1.14, 2.12).
    pub fn a(&self) -> f64 {
        3.0 / self.alpha0.tan().powi(2)
    }

    /// Geometric constant `b = 1 / sin^2(alpha0)` (Eq 1.14, 2.12).
    pub fn b(&self) -> f64 {
        1.0 / self.alpha0.sin().powi(2)
    }

    /// Initial cross-section `pi r0^2`, m^2.
    pub fn area0(&self) -> f64 {
        std::f64::consts::PI * self.r0 * self.r0
    }

    /// Initial volume `pi r0^2 l0`, m^3.
    pub fn initial_volume(&self) -> f64 {
        self.area0() * self.l0
    }

    /// Ideal maximum (free) strain where the ideal force (Eq 1.14) vanishes and the
    /// volume (Eq 1.11) peaks: `1 - 1/(sqrt(3) cos alpha0)` (numerator of Eq 1.19).
    pub fn max_strain(&self) -> f64 {
        1.0 - 1.0 / (3.0_f64.sqrt() * self.alpha0.cos())
    }

    /// Braid angle at strain `eps`, rad (Eq 1.9): `cos(alpha) = (1 - eps) cos(alpha0)`.
    pub fn braid_angle(&self, eps: f64) -> f64 {
        ((1.0 - eps) * self.alpha0.cos()).clamp(-1.0, 1.0).acos()
    }

    /// Radius at strain `eps`, m (Eq 1.10).
    pub fn radius(&self, eps: f64) -> f64 {
        let c = (1.0 - eps) * self.alpha0.cos();
        self.r0 / self.alpha0.sin() * (1.0 - c * c).max(0.0).sqrt()
    }

    /// Length at strain `eps`, m: `l = l0 (1 - eps)`.
    pub fn length(&self, eps: f64) -> f64 {
        self.l0 * (1.0 - eps)
    }

    /// Strain at length `l`, dimensionless: `(l0 - l)/l0`.
    pub fn strain(&self, l: f64) -> f64 {
        (self.l0 - l) / self.l0
    }

    /// Cylinder volume at strain `eps`, m^3 (Eq 1.11, 2.7):
    /// `pi r0^2 l0 [(1-eps)/sin^2 alpha0 - (1-eps)^3/tan^2 alpha0]`.
    pub fn volume(&self, eps: f64) -> f64 {
        let s = 1.0 - eps;
        self.initial_volume() * (s * self.b() - s * s * s * self.a() / 3.0)
    }

    /// `dV/d(eps)`, m^3: `pi r0^2 l0 [a (1-eps)^2 - b]`; positive below
    /// [`max_strain`](Self::max_strain). By virtual work (Eq 1.13) the ideal tension is
    /// `P dV/d(eps) / l0`.
    pub fn dvolume_dstrain(&self, eps: f64) -> f64 {
        let s = 1.0 - eps;
        self.initial_volume() * (self.a() * s * s - self.b())
    }

    /// `d^2V/d(eps)^2`, m^3.
    pub fn d2volume_dstrain2(&self, eps: f64) -> f64 {
        -2.0 * self.initial_volume() * self.a() * (1.0 - eps)
    }

    /// Volume delivered from the initial state, m^3 (Eq 1.12 with slack volume `v_p`,
    /// Eq 2.8 with `v_p = 0`).
    pub fn delivered_volume(&self, eps: f64, v_p: f64) -> f64 {
        self.volume(eps) - self.initial_volume() + v_p
    }

    /// Strain at which the cylinder holds `volume` on the contraction branch
    /// `[0, max_strain]` (inverse of Eq 1.11). Volumes below the initial volume give
    /// 0, volumes above the peak give `max_strain`.
    pub fn strain_at_volume(&self, volume: f64) -> f64 {
        let eps_max = self.max_strain();
        if volume <= self.initial_volume() {
            return 0.0;
        }
        if volume >= self.volume(eps_max) {
            return eps_max;
        }
        // V is increasing and concave on [0, eps_max]: bisection bracket with Newton.
        let (mut lo, mut hi) = (0.0, eps_max);
        let mut eps = 0.5 * eps_max;
        for _ in 0..80 {
            let f = self.volume(eps) - volume;
            if f > 0.0 {
                hi = eps;
            } else {
                lo = eps;
            }
            let d = self.dvolume_dstrain(eps);
            let mut next = if d > 0.0 {
                eps - f / d
            } else {
                0.5 * (lo + hi)
            };
            if !(next > lo && next < hi) {
                next = 0.5 * (lo + hi);
            }
            if (next - eps).abs() < 1e-15 {
                return next;
            }
            eps = next;
        }
        eps
    }
}

/// Volume delivered to recruitment level `level` of a bundle whose motor units hold
/// `fibers_per_unit` identical fibres with effective initial braid angle in `geometry`,
/// m^3 (Eq 2.9, with `fibers_per_unit = 2`: `2 i pi r0^2 l0 [...]`).
pub fn recruitment_level_delivered_volume(
    geometry: &MuscleGeometry,
    fibers_per_unit: usize,
    level: usize,
    eps: f64,
) -> f64 {
    (fibers_per_unit * level) as f64 * geometry.delivered_volume(eps, 0.0)
}

/// Volume of `n_fibers` parallel identical muscles at stroke `x` (m), m^3 (Eq 3.1).
pub fn bundle_volume(geometry: &MuscleGeometry, n_fibers: usize, x: f64) -> f64 {
    n_fibers as f64 * geometry.volume(x / geometry.l0)
}

/// Volume delivered to `n_fibers` parallel muscles at stroke `x` (m), m^3 (Eq 3.8).
pub fn bundle_delivered_volume(geometry: &MuscleGeometry, n_fibers: usize, x: f64) -> f64 {
    n_fibers as f64 * geometry.delivered_volume(x / geometry.l0, 0.0)
}

/// Volumetric flow demand of `n_fibers` parallel muscles at stroke `x` (m) and stroke
/// rate `x_dot` (m/s), m^3/s (Eq 3.3):
/// `Q_m = n pi r0^2 x_dot [3 (l0-x)^2 / (l0^2 tan^2 alpha0) - 1/sin^2 alpha0]`.
pub fn bundle_flow_demand(geometry: &MuscleGeometry, n_fibers: usize, x: f64, x_dot: f64) -> f64 {
    let s = 1.0 - x / geometry.l0;
    n_fibers as f64 * geometry.area0() * x_dot * (geometry.a() * s * s - geometry.b())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::deg;

    fn latex() -> MuscleGeometry {
        MuscleGeometry::new(6.35e-3, 0.173, deg(28.7)).unwrap()
    }

    #[test]
    fn ideal_max_strain_is_34_percent_at_28_7_deg() {
        // sec 1.5.1: "the 34% predicted by the model"
        let eps = latex().max_strain();
        assert!((eps - 0.342).abs() < 0.002, "{eps}");
    }

    #[test]
    fn volume_starts_at_cylinder_and_peaks_at_max_strain() {
        let g = latex();
        assert!((g.volume(0.0) - g.initial_volume()).abs() < 1e-18);
        assert!(g.dvolume_dstrain(g.max_strain()).abs() < 1e-12);
        assert!(g.dvolume_dstrain(0.1) > 0.0);
        assert!(g.dvolume_dstrain(0.4) < 0.0);
    }

    #[test]
    fn derivative_matches_finite_difference() {
        let g = latex();
        for &e in &[0.0, 0.05, 0.2, 0.3] {
            let h = 1e-6;
            let fd = (g.volume(e + h) - g.volume(e - h)) / (2.0 * h);
            assert!((fd - g.dvolume_dstrain(e)).abs() < 1e-9 * g.initial_volume());
            let fd2 = (g.dvolume_dstrain(e + h) - g.dvolume_dstrain(e - h)) / (2.0 * h);
            assert!((fd2 - g.d2volume_dstrain2(e)).abs() < 1e-6 * g.initial_volume());
        }
    }

    #[test]
    fn pantograph_volume_equals_cylinder_of_radius_and_length() {
        let g = latex();
        for &e in &[0.0, 0.1, 0.25, 0.34] {
            let r = g.radius(e);
            let v = std::f64::consts::PI * r * r * g.length(e);
            assert!(
                (v - g.volume(e)).abs() < 1e-12 * g.initial_volume(),
                "eps {e}"
            );
            // Eq 1.9 with the braid angle
            assert!((r / g.r0 - g.braid_angle(e).sin() / g.alpha0.sin()).abs() < 1e-12);
        }
    }

    #[test]
    fn strain_at_volume_inverts_volume() {
        let g = latex();
        for &e in &[0.0, 0.01, 0.1, 0.2, 0.33] {
            let back = g.strain_at_volume(g.volume(e));
            assert!((back - e).abs() < 1e-9, "{e} -> {back}");
        }
        assert_eq!(g.strain_at_volume(0.0), 0.0);
        assert_eq!(g.strain_at_volume(1.0), g.max_strain());
    }

    #[test]
    fn flow_demand_is_time_derivative_of_bundle_volume() {
        let g = MuscleGeometry::new(6.35e-3, 0.1778, deg(29.7)).unwrap();
        let (x, xd, h) = (0.01, 0.02, 1e-4);
        let fd = (bundle_volume(&g, 6, x + xd * h) - bundle_volume(&g, 6, x - xd * h)) / (2.0 * h);
        assert!((fd - bundle_flow_demand(&g, 6, x, xd)).abs() < 1e-7 * fd.abs());
        let dv = bundle_delivered_volume(&g, 6, x);
        assert!((dv - (bundle_volume(&g, 6, x) - bundle_volume(&g, 6, 0.0))).abs() < 1e-15);
        let rl = recruitment_level_delivered_volume(&g, 2, 3, x / g.l0);
        assert!((rl - dv).abs() < 1e-15);
    }

    #[test]
    fn invalid_geometry_names_the_parameter() {
        let e = MuscleGeometry::new(6e-3, 0.17, deg(60.0)).unwrap_err();
        assert!(e.to_string().contains("alpha0"), "{e}");
        let e = MuscleGeometry::new(0.0, 0.17, deg(28.0)).unwrap_err();
        assert!(e.to_string().contains("r0"), "{e}");
        let e = MuscleGeometry::new(6e-3, f64::NAN, deg(28.0)).unwrap_err();
        assert!(e.to_string().contains("l0"), "{e}");
    }
}
