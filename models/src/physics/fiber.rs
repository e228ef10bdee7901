//! One muscle fiber (one McKibben muscle) of a motor unit: own length, slack / buckled
//! state and tension (sec 2.2-2.4, 2.6.1).
//!
//! A fiber hangs between two attachment points whose distance is its **chord** `c`
//! (an input: from the arm's angle through Eq 3.2, or from a 3D plant), giving the chord
//! strain `eps_c = (l0 - c) / l0`. At gauge pressure `P` the fiber, free of load, would
//! contract to its **free strain** `eps_free(P)` (zero tension, [`FiberModel::free_strain`]).
//! - If `eps_c <= eps_free(P)` the fiber is **taut**: its own length is the chord, its
//!   volume is `V(eps_c)` (Eq 2.7) and its tension is the force model's
//!   ([`MuscleForceModel::tension_at_rate`], Eq 2.13-2.14), the branch chosen by the chord
//!   strain rate.
//! - Else it is **slack**: its own length `l0 (1 - eps_free(P))` exceeds the chord, it
//!   buckles out of the way (Fig 2.6), pulls nothing, holds `V(eps_free(P))` and pushes
//!   its ends apart with a small post-buckling force
//!   `-F_pb tanh((l_own - c) / delta_pb)` (the Euler load of the bladder tube, smoothed
//!   over `delta_pb` so that the force is continuous when the fiber goes slack).
//!
//! A vented fiber (`P ~ 0`) therefore sits at its full length `l0` and holds `V(0)`; when
//! its motor unit is recruited, oil first fills it at low pressure while its own length
//! shrinks toward the chord, and only then does it pull. The oil this takes,
//! `V(eps_c) - V(0)`, grows with the chord strain: the upshift lag of sec 2.6.1 (MU3
//! recruited at a high arm angle "requires even more oil volume to be delivered before
//! it starts generating tension").
//!
//! **Free strain.** The force model's free strain `eps_max / kappa_eps(P)` (Eq 1.19, 2.14)
//! is positive even at `P = 0` for Eq 2.14 (`1/(1 + a)` of the ideal), which would make
//! an unpressurised fiber contract. Below the activation pressure `P_act` (the lower end
//! of the fitted range, where the elastomer still resists) the free strain is ramped
//! linearly to zero: `eps_free(P) = min(1, P/P_act) * min(eps_max, max(eps_free,c(P),
//! eps_free,e(P)))`, taking the larger of the contraction and extension branches so that
//! the tension of either branch is zero where the fiber goes slack. In the ramp the force
//! law is evaluated at the strain `eps_c / min(1, P/P_act)`, so that a taut fiber's
//! tension falls continuously to zero at the (ramped) free strain while its blocked force
//! (`eps_c = 0`) is the force model's. The free strain must not decrease with pressure
//! (checked by [`FiberModel::validate`]), so that a unit's fluid content grows with its
//! pressure and the implicit pressure solve has a unique root.

use serde::{Deserialize, Serialize};

use crate::error::{self, Result};
use crate::physics::force::{ForceLaw, MuscleForceModel, StrainCorrection};
use crate::physics::geometry::MuscleGeometry;

/// Fiber parameters beyond geometry and force model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FiberParams {
    /// Activation pressure `P_act`: below it the free strain ramps linearly to 0, Pa.
    pub activation_pressure: f64,
    /// Post-buckling force `F_pb` of a slack fiber, N (pushing).
    pub post_buckling_force: f64,
    /// Length `delta_pb` over which the post-buckling force builds up, m.
    pub post_buckling_length: f64,
    /// Strain-rate scale of the smooth branch blend (contraction / extension), 1/s.
    pub rate_scale: f64,
}

impl FiberParams {
    /// Silicone bladder of the chapter 2 bundle: `P_act` = 20 kPa, `F_pb` = 1.3 N
    /// (clamped-clamped Euler load `4 pi^2 E I / l0^2` of the 9.53 x 12.7 mm tube with
    /// E ~ 1.2 MPa for shore 35A), `delta_pb` = 1 mm, rate scale 0.01 1/s.
    pub fn silicone() -> Self {
        Self {
            activation_pressure: 2.0e4,
            post_buckling_force: 1.3,
            post_buckling_length: 1e-3,
            rate_scale: 0.01,
        }
    }

    /// Checks every field; errors name the parameter (`prefix.field`).
    pub fn validate(&self, prefix: &str) -> Result<()> {
        error::positive(
            &format!("{prefix}.activation_pressure"),
            self.activation_pressure,
        )?;
        error::non_negative(
            &format!("{prefix}.post_buckling_force"),
            self.post_buckling_force,
        )?;
        error::positive(
            &format!("{prefix}.post_buckling_length"),
            self.post_buckling_length,
        )?;
        error::positive(&format!("{prefix}.rate_scale"), self.rate_scale)?;
        Ok(())
    }
}

/// State of one fiber after a step.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize)]
pub struct FiberState {
    /// Chord length `c` (distance between its attachment points), m.
    pub chord: f64,
    /// Chord rate `dc/dt`, m/s.
    pub chord_rate: f64,
    /// Own strain `eps = min(eps_c, eps_free(P))`, dimensionless.
    pub strain: f64,
    /// Own length `l0 (1 - eps)`, m.
    pub own_length: f64,
    /// Volume `V(eps)` (Eq 2.7), m^3.
    pub volume: f64,
    /// Tension (positive pulls the attachment points together), N.
    pub tension: f64,
    /// Whether the fiber is slack (own length longer than the chord, buckled).
    pub slack: bool,
}

/// Constants of a fiber's geometry, computed once (the trigonometry of `alpha0` is the
/// costliest part of a volume evaluation otherwise).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GeometryConstants {
    /// `a = 3 / tan^2(alpha0)` (Eq 2.12).
    pub a: f64,
    /// `b = 1 / sin^2(alpha0)` (Eq 2.12).
    pub b: f64,
    /// Initial volume `pi r0^2 l0`, m^3.
    pub v0: f64,
    /// Ideal maximum strain `1 - 1/(sqrt 3 cos alpha0)`.
    pub max_strain: f64,
    /// Initial length `l0`, m.
    pub l0: f64,
}

impl GeometryConstants {
    /// Constants of `g`.
    pub fn new(g: &MuscleGeometry) -> Self {
        Self {
            a: g.a(),
            b: g.b(),
            v0: g.initial_volume(),
            max_strain: g.max_strain(),
            l0: g.l0,
        }
    }

    /// Volume at strain `eps` (Eq 2.7), m^3; equals [`MuscleGeometry::volume`].
    pub fn volume(&self, eps: f64) -> f64 {
        let s = 1.0 - eps;
        self.v0 * (s * self.b - s * s * s * self.a / 3.0)
    }

    /// `dV/d(eps)`, m^3; equals [`MuscleGeometry::dvolume_dstrain`].
    pub fn dvolume_dstrain(&self, eps: f64) -> f64 {
        let s = 1.0 - eps;
        self.v0 * (self.a * s * s - self.b)
    }
}

/// Geometry, force model and fiber parameters: everything a fiber's physics needs
/// (a borrowed view into [`crate::physics::bundle::BundleParams`]).
#[derive(Clone, Copy, Debug)]
pub struct FiberModel<'a> {
    /// Initial geometry (`r0`, `l0`, `alpha0`).
    pub geometry: &'a MuscleGeometry,
    /// Force model (contraction and extension branches).
    pub force: &'a MuscleForceModel,
    /// Activation, post-buckling and rate-blend parameters.
    pub params: &'a FiberParams,
    /// Geometry constants of `geometry`.
    pub consts: GeometryConstants,
}

/// Free strain of one force-law branch and its pressure derivative.
fn law_free_strain(law: &ForceLaw, e_max: f64, p: f64) -> (f64, f64) {
    match &law.kappa_eps {
        StrainCorrection::None => (e_max, 0.0),
        StrainCorrection::Constant { kappa } => {
            if *kappa > 0.0 {
                (e_max / kappa, 0.0)
            } else {
                (0.0, 0.0)
            }
        }
        StrainCorrection::Exponential { a, b } => {
            exponential_free_strain(*a, *b, (-b * p).exp(), e_max)
        }
        StrainCorrection::FreeStrainTrend { free_strain } => {
            let e = free_strain.eval(p);
            if e > 1e-6 {
                (e, free_strain.derivative(p))
            } else {
                (0.0, 0.0)
            }
        }
    }
}

/// Free strain `e_max / (1 + a e^(-b P))` of an exponential `kappa_eps` (Eq 2.14) and
/// its pressure derivative, given `ex = e^(-b P)`.
fn exponential_free_strain(a: f64, b: f64, ex: f64, e_max: f64) -> (f64, f64) {
    let k = 1.0 + a * ex;
    if k > 0.0 {
        (e_max / k, e_max * a * b * ex / (k * k))
    } else {
        (0.0, 0.0)
    }
}

/// Upper end of the strain range a chord may have: the braid fully stretched
/// (`alpha -> 0`, `l = l0 / cos(alpha0)`) bounds it below.
pub fn min_chord_strain(g: &MuscleGeometry) -> f64 {
    1.0 - 1.0 / g.alpha0.cos()
}

impl<'a> FiberModel<'a> {
    /// A view computing the geometry constants.
    pub fn new(
        geometry: &'a MuscleGeometry,
        force: &'a MuscleForceModel,
        params: &'a FiberParams,
    ) -> Self {
        Self {
            geometry,
            force,
            params,
            consts: GeometryConstants::new(geometry),
        }
    }

    /// Checks geometry, fiber parameters and that the free strain does not decrease
    /// with pressure over `[0, p_max]` (Pa); errors name the parameter under `prefix`.
    pub fn validate(&self, prefix: &str, p_max: f64) -> Result<()> {
        let g = self.geometry;
        error::positive(&format!("{prefix}.geometry.r0"), g.r0)?;
        error::positive(&format!("{prefix}.geometry.l0"), g.l0)?;
        error::in_open_range(
            &format!("{prefix}.geometry.alpha0"),
            g.alpha0,
            0.0,
            crate::physics::geometry::NEUTRAL_BRAID_ANGLE,
            "initial braid angle must lie in (0, 54.7 deg) for a contractile muscle",
        )?;
        self.params.validate(&format!("{prefix}.fiber"))?;
        check_law(
            &self.force.contraction,
            &format!("{prefix}.force.contraction"),
        )?;
        check_law(&self.force.extension, &format!("{prefix}.force.extension"))?;
        let n = 400;
        let mut last = 0.0;
        for k in 0..=n {
            let p = p_max * k as f64 / n as f64;
            for (branch, law) in [
                ("contraction", &self.force.contraction),
                ("extension", &self.force.extension),
            ] {
                if !law.kappa_f(g, p).is_finite() {
                    return Err(error::out_of_range(
                        &format!("{prefix}.force.{branch}.kappa_f"),
                        p,
                        "kappa_F is not finite at this pressure (Pa): check the force law's constants",
                    ));
                }
                if law.kappa_eps(g, p).is_nan() {
                    return Err(error::out_of_range(
                        &format!("{prefix}.force.{branch}.kappa_eps"),
                        p,
                        "kappa_eps is NaN at this pressure (Pa): check the force law's constants",
                    ));
                }
            }
            let (e, _) = self.free_strain(p);
            if !e.is_finite() || e < last - 1e-12 {
                return Err(error::out_of_range(
                    &format!("{prefix}.force.contraction.kappa_eps"),
                    p,
                    "the free strain must not decrease with pressure (at this pressure, Pa, it does)",
                ));
            }
            last = e;
        }
        Ok(())
    }

    /// Activation ramp `min(1, max(0, P / P_act))` and its derivative (1/Pa).
    fn activation(&self, p: f64) -> (f64, f64) {
        let pa = self.params.activation_pressure;
        if p <= 0.0 {
            (0.0, 0.0)
        } else if p < pa {
            (p / pa, 1.0 / pa)
        } else {
            (1.0, 0.0)
        }
    }

    /// Free (zero-tension) strain `eps_free(P)` with the activation ramp (module docs)
    /// and its derivative with respect to pressure, (1, 1/Pa).
    pub fn free_strain(&self, p: f64) -> (f64, f64) {
        self.free_strain_and_exp(p).0
    }

    /// [`free_strain`](Self::free_strain) and the exponential `e^(-b P)` both branches'
    /// `kappa_eps` share when they decay with the same `b` (the presets' case; NaN
    /// otherwise), which [`FiberModel::unit_terms`] reuses at the same pressure.
    pub fn free_strain_and_exp(&self, p: f64) -> ((f64, f64), f64) {
        let e_max = self.consts.max_strain;
        let mut shared = f64::NAN;
        let ((ec, dc), (ee, de)) = match (
            &self.force.contraction.kappa_eps,
            &self.force.extension.kappa_eps,
        ) {
            // Both branches with the same decay pressure (the presets' case): one
            // exponential serves both (the same value `law_free_strain` computes).
            (
                StrainCorrection::Exponential { a: ac, b: bc },
                StrainCorrection::Exponential { a: ae, b: be },
            ) if bc.to_bits() == be.to_bits() => {
                let ex = (-bc * p).exp();
                shared = ex;
                (
                    exponential_free_strain(*ac, *bc, ex, e_max),
                    exponential_free_strain(*ae, *be, ex, e_max),
                )
            }
            _ => (
                law_free_strain(&self.force.contraction, e_max, p),
                law_free_strain(&self.force.extension, e_max, p),
            ),
        };
        let (mut e, mut d) = if ee > ec { (ee, de) } else { (ec, dc) };
        if e >= e_max {
            e = e_max;
            d = 0.0;
        }
        let (r, dr) = self.activation(p);
        ((r * e, dr * e + r * d), shared)
    }

    /// What every fiber of a motor unit shares at the unit's pressure `p` (Pa): the
    /// activation ramp and, per force-law branch, `kappa_eps(P)`, the branch's free strain
    /// and `kappa_F(P) A0 P` (Eq 2.13), computed once per unit instead of once per fiber.
    /// `shared_exp` is `e^(-b P)` from [`free_strain_and_exp`](Self::free_strain_and_exp)
    /// at the same `p` (NaN: computed here).
    pub fn unit_terms(&self, p: f64, shared_exp: f64) -> UnitTerms {
        let (g, f) = (self.geometry, self.force);
        let (activation, _) = self.activation(p);
        let (kc, ke) = match (&f.contraction.kappa_eps, &f.extension.kappa_eps) {
            (
                StrainCorrection::Exponential { a: ac, b: bc },
                StrainCorrection::Exponential { a: ae, b: be },
            ) if bc.to_bits() == be.to_bits() => {
                let ex = if shared_exp.is_nan() {
                    (-bc * p).exp()
                } else {
                    shared_exp
                };
                (1.0 + ac * ex, 1.0 + ae * ex)
            }
            _ => (f.contraction.kappa_eps(g, p), f.extension.kappa_eps(g, p)),
        };
        UnitTerms {
            activation,
            contraction: LawTerms::new(&f.contraction, g, &self.consts, p, kc),
            extension: LawTerms::new(&f.extension, g, &self.consts, p, ke),
        }
    }

    /// The fiber at chord `chord` (m), chord rate `chord_rate` (m/s) and pressure `p`
    /// (Pa), given the free strain `eps_free(p)` from [`free_strain`](Self::free_strain).
    pub fn state(&self, chord: f64, chord_rate: f64, p: f64, free_strain: f64) -> FiberState {
        let g = self.geometry;
        let ec = (g.l0 - chord) / g.l0;
        if ec <= free_strain {
            self.state_with(
                chord,
                chord_rate,
                p,
                free_strain,
                &self.unit_terms(p, f64::NAN),
                &mut RateBlend::default(),
            )
        } else {
            self.state_with(
                chord,
                chord_rate,
                p,
                free_strain,
                &UnitTerms::default(),
                &mut RateBlend::default(),
            )
        }
    }

    /// Whether a fiber at chord `chord` (m) with free strain `free_strain` is taut (its
    /// chord strain at most the free strain; else it is slack and buckles).
    pub fn is_taut(&self, chord: f64, free_strain: f64) -> bool {
        let g = self.geometry;
        (g.l0 - chord) / g.l0 <= free_strain
    }

    /// [`state`](Self::state) with the unit's shared terms `terms` =
    /// [`unit_terms`](Self::unit_terms)`(p, ..)` (the same arithmetic; a slack fiber
    /// does not read them), taking the rate blend weight from `blend` (the same value;
    /// computed there only when the chord rate differs from its last one).
    pub fn state_with(
        &self,
        chord: f64,
        chord_rate: f64,
        p: f64,
        free_strain: f64,
        terms: &UnitTerms,
        blend: &mut RateBlend,
    ) -> FiberState {
        let g = self.geometry;
        let ec = (g.l0 - chord) / g.l0;
        if ec <= free_strain {
            let r = terms.activation;
            let e_law = if ec > 0.0 && r < 1.0 {
                if r > 0.0 { ec / r } else { f64::INFINITY }
            } else {
                ec
            };
            let tension = if e_law.is_finite() {
                let w = blend.weight(chord_rate, || self.rate_weight(-chord_rate / g.l0));
                self.tension_with_weight(p, e_law, w, terms)
            } else {
                0.0
            };
            FiberState {
                chord,
                chord_rate,
                strain: ec,
                own_length: chord,
                volume: self.consts.volume(ec),
                tension,
                slack: false,
            }
        } else {
            let own = g.l0 * (1.0 - free_strain);
            let push = self.params.post_buckling_force
                * ((own - chord) / self.params.post_buckling_length).tanh();
            FiberState {
                chord,
                chord_rate,
                strain: free_strain,
                own_length: own,
                volume: self.consts.volume(free_strain),
                tension: -push,
                slack: true,
            }
        }
    }

    /// The blend weight `w = (1 - tanh(eps_dot / rate_scale)) / 2` of the extension
    /// branch in [`MuscleForceModel::tension_at_rate`] at strain rate `eps_dot` (1/s).
    fn rate_weight(&self, eps_dot: f64) -> f64 {
        0.5 * (1.0 - (eps_dot / self.params.rate_scale).tanh())
    }

    /// [`MuscleForceModel::tension_at_rate`] at pressure `p` (Pa) and law strain `eps`
    /// with the blend weight `w` ([`rate_weight`](Self::rate_weight)), N: the same
    /// arithmetic, with the geometry's trigonometry taken from [`GeometryConstants`] and
    /// the pressure's part of each branch (`kappa_eps(P)`, `kappa_F(P) A0 P`) from the
    /// unit's `terms`.
    fn tension_with_weight(&self, p: f64, eps: f64, w: f64, terms: &UnitTerms) -> f64 {
        let fc = terms.contraction.tension(&self.consts, p, eps);
        let fe = terms.extension.tension(&self.consts, p, eps);
        fc + w * (fe - fc)
    }

    /// Volume of the fiber (m^3) and its derivative with respect to pressure at fixed
    /// chord (m^3/Pa): zero when taut, `V'(eps_free) d eps_free/dP` when slack.
    pub fn volume_and_slope(&self, chord: f64, free_strain: (f64, f64)) -> (f64, f64) {
        let k = &self.consts;
        let ec = (k.l0 - chord) / k.l0;
        if ec <= free_strain.0 {
            (k.volume(ec), 0.0)
        } else {
            (
                k.volume(free_strain.0),
                k.dvolume_dstrain(free_strain.0) * free_strain.1,
            )
        }
    }
}

/// The rate blend weight of [`MuscleForceModel::tension_at_rate`] for the last chord rate
/// it was asked for: the fibers of a bundle on one arm share their chord rate, so one
/// `tanh` serves all of them (bit-identical: the weight is a function of the rate alone).
#[derive(Clone, Copy, Debug)]
pub struct RateBlend {
    /// Chord rate the weight belongs to, m/s (NaN: none yet).
    rate: f64,
    /// The weight, dimensionless.
    weight: f64,
}

impl Default for RateBlend {
    fn default() -> Self {
        Self {
            rate: f64::NAN,
            weight: f64::NAN,
        }
    }
}

impl RateBlend {
    /// The weight at chord rate `rate` (m/s): the remembered one if `rate` is the last
    /// rate (bit for bit), else `compute()`, remembered.
    fn weight(&mut self, rate: f64, compute: impl FnOnce() -> f64) -> f64 {
        if rate.to_bits() != self.rate.to_bits() {
            self.rate = rate;
            self.weight = compute();
        }
        self.weight
    }
}

/// What the fibers of one motor unit share at the unit's pressure (Pa): the activation
/// ramp and the pressure's part of each force-law branch ([`FiberModel::unit_terms`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct UnitTerms {
    /// Activation ramp `min(1, max(0, P / P_act))`.
    pub activation: f64,
    /// Contraction branch.
    pub contraction: LawTerms,
    /// Extension branch.
    pub extension: LawTerms,
}

/// The pressure's part of one force-law branch at one pressure `P`.
#[derive(Clone, Copy, Debug, Default)]
pub struct LawTerms {
    /// `kappa_eps(P)` (may be infinite: the branch cannot contract).
    pub kappa: f64,
    /// The branch's free strain `eps_max / kappa_eps(P)` (0 where it cannot contract).
    pub free_strain: f64,
    /// `kappa_F(P) A0 P`, N.
    pub force_scale: f64,
}

impl LawTerms {
    /// The terms of `law` at pressure `p` with `kappa = law.kappa_eps(g, p)`.
    fn new(law: &ForceLaw, g: &MuscleGeometry, k: &GeometryConstants, p: f64, kappa: f64) -> Self {
        if p <= 0.0 {
            return Self {
                kappa,
                free_strain: 0.0,
                force_scale: 0.0,
            };
        }
        let free_strain = if kappa.is_finite() && kappa > 0.0 {
            k.max_strain / kappa
        } else {
            0.0
        };
        Self {
            kappa,
            free_strain,
            force_scale: law.kappa_f(g, p) * g.area0() * p,
        }
    }

    /// [`ForceLaw::tension`] (Eq 1.17 / 2.13) at pressure `p` (Pa) and law strain `eps`
    /// given these terms and the geometry constants `k`, N: the same operations in the
    /// same order.
    fn tension(&self, k: &GeometryConstants, p: f64, eps: f64) -> f64 {
        if p <= 0.0 {
            return 0.0;
        }
        if eps > 0.0 && eps >= self.free_strain {
            return 0.0;
        }
        let s = if self.kappa.is_finite() {
            1.0 - self.kappa * eps
        } else {
            1.0
        };
        let f = self.force_scale * (k.a * s * s - k.b);
        f.max(0.0)
    }
}

fn check_law(law: &ForceLaw, prefix: &str) -> Result<()> {
    use crate::physics::force::ForceCorrection;
    match &law.kappa_f {
        ForceCorrection::Constant { kappa_f } => {
            error::positive(&format!("{prefix}.kappa_f"), *kappa_f)?;
        }
        ForceCorrection::None => {}
        _ => {}
    }
    match &law.kappa_eps {
        StrainCorrection::Constant { kappa } => {
            error::positive(&format!("{prefix}.kappa_eps.kappa"), *kappa)?;
        }
        StrainCorrection::Exponential { a, b } => {
            error::non_negative(&format!("{prefix}.kappa_eps.a"), *a)?;
            error::non_negative(&format!("{prefix}.kappa_eps.b"), *b)?;
        }
        _ => {}
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::{bar, deg};

    struct Owned {
        geometry: MuscleGeometry,
        force: MuscleForceModel,
        params: FiberParams,
    }

    impl Owned {
        fn view(&self) -> FiberModel<'_> {
            FiberModel::new(&self.geometry, &self.force, &self.params)
        }
    }

    fn owned() -> Owned {
        Owned {
            geometry: MuscleGeometry::new(6.35e-3, 0.1778, deg(29.7)).unwrap(),
            force: MuscleForceModel::without_hysteresis(ForceLaw::ideal()),
            params: FiberParams::silicone(),
        }
    }

    #[test]
    fn vented_fiber_is_full_length_and_slack_when_the_chord_is_shorter() {
        let o = owned();
        let m = o.view();
        let (e, _) = m.free_strain(0.0);
        assert_eq!(e, 0.0);
        let s = m.state(0.17, 0.0, 0.0, e);
        assert!(s.slack);
        assert_eq!(s.own_length, m.geometry.l0);
        assert!(s.tension < 0.0 && s.tension > -1.3);
    }

    #[test]
    fn taut_fiber_pulls_with_the_force_law() {
        let o = owned();
        let m = o.view();
        let p = bar(5.0);
        let (e, _) = m.free_strain(p);
        let chord = m.geometry.l0 * (1.0 - 0.1);
        let s = m.state(chord, 0.0, p, e);
        assert!(!s.slack);
        let f = ForceLaw::ideal().tension(m.geometry, p, 0.1);
        assert!((s.tension - f).abs() < 1e-9 * f);
    }

    #[test]
    fn tension_is_continuous_at_the_slack_transition_in_the_ramp() {
        let o = owned();
        let m = o.view();
        let p = 0.5 * m.params.activation_pressure;
        let (e, _) = m.free_strain(p);
        let just_taut = m.state(m.geometry.l0 * (1.0 - e * 0.9999), 0.0, p, e);
        assert!(!just_taut.slack);
        assert!(just_taut.tension.abs() < 0.01, "{}", just_taut.tension);
    }

    #[test]
    fn cached_constants_match_the_geometry() {
        let o = owned();
        let m = o.view();
        for &e in &[-0.1, 0.0, 0.146, 0.3] {
            assert!((m.consts.volume(e) - o.geometry.volume(e)).abs() < 1e-15);
            assert!((m.consts.dvolume_dstrain(e) - o.geometry.dvolume_dstrain(e)).abs() < 1e-15);
        }
    }

    #[test]
    fn free_strain_slope_matches_finite_difference() {
        let mut o = owned();
        o.force = MuscleForceModel::without_hysteresis(ForceLaw {
            kappa_f: crate::physics::force::ForceCorrection::Constant { kappa_f: 0.9 },
            kappa_eps: StrainCorrection::Exponential { a: 1.5, b: 0.25e-5 },
        });
        let m = o.view();
        for &p in &[1e4, 5e4, bar(3.0)] {
            let h = 1.0;
            let fd = (m.free_strain(p + h).0 - m.free_strain(p - h).0) / (2.0 * h);
            assert!((fd - m.free_strain(p).1).abs() < 1e-6 * fd.abs(), "{p}");
        }
        m.validate("bundle", bar(20.0)).unwrap();
    }

    #[test]
    fn nan_in_a_force_trend_is_rejected() {
        use crate::physics::force::{ForceCorrection, PressureTrend};
        let mut o = owned();
        o.force.extension.kappa_f = ForceCorrection::Effectiveness {
            eff: PressureTrend::Polynomial {
                c: vec![0.9, f64::NAN],
                p_ref: 1e5,
            },
        };
        let e = o
            .view()
            .validate("bundle", bar(10.0))
            .unwrap_err()
            .to_string();
        assert!(e.contains("bundle.force.extension.kappa_f"), "{e}");
    }

    #[test]
    fn decreasing_free_strain_is_rejected() {
        let mut o = owned();
        o.force = MuscleForceModel::without_hysteresis(ForceLaw {
            kappa_f: crate::physics::force::ForceCorrection::None,
            kappa_eps: StrainCorrection::Exponential { a: -0.5, b: 1e-5 },
        });
        let m = o.view();
        let e = m.validate("bundle", bar(10.0)).unwrap_err().to_string();
        assert!(e.contains("kappa_eps"), "{e}");
    }
}
