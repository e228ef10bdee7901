//! `force.*` and `fiber.*`: the constants of the bundle's force law on its contraction
//! and extension branches (Eq 2.14, hysteresis sec 1.5.2) and the bladder's activation
//! and post-buckling behaviour of each fiber.

use hydromuscle_models::physics::bundle::BundleParams;
use hydromuscle_models::physics::force::{ForceCorrection, ForceLaw, StrainCorrection};
use serde::{Deserialize, Serialize};

use crate::bundle::params::Access;
use crate::variables::{Variable, param};

/// The constants of one branch: `kappa_F` and `kappa_eps = 1 + a exp(-b P)` (Eq 2.14).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Branch {
    /// `kappa_F`.
    pub kappa_f: f64,
    /// `a_kappa_eps`.
    pub kappa_eps_a: f64,
    /// `b_kappa_eps`, 1/Pa.
    pub kappa_eps_b: f64,
}

impl Branch {
    /// The branch's constants of `law` (1 and 0 where the law has another form).
    fn of(law: &ForceLaw) -> Self {
        let kappa_f = match law.kappa_f {
            ForceCorrection::Constant { kappa_f } => kappa_f,
            _ => 1.0,
        };
        let (kappa_eps_a, kappa_eps_b) = match law.kappa_eps {
            StrainCorrection::Exponential { a, b } => (a, b),
            _ => (0.0, 0.0),
        };
        Self {
            kappa_f,
            kappa_eps_a,
            kappa_eps_b,
        }
    }

    /// The law with these constants.
    fn law(&self) -> ForceLaw {
        ForceLaw {
            kappa_f: ForceCorrection::Constant {
                kappa_f: self.kappa_f,
            },
            kappa_eps: StrainCorrection::Exponential {
                a: self.kappa_eps_a,
                b: self.kappa_eps_b,
            },
        }
    }
}

/// The force law's constants and the fiber's bladder (SI).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Force {
    /// Contraction branch.
    pub contraction: Branch,
    /// Extension branch.
    pub extension: Branch,
    /// Activation pressure, Pa.
    pub activation_pressure: f64,
    /// Post-buckling force, N.
    pub post_buckling_force: f64,
}

impl Default for Force {
    /// The silicone bundle's.
    fn default() -> Self {
        let b = BundleParams::silicone_bundle();
        Self {
            contraction: Branch::of(&b.force.contraction),
            extension: Branch::of(&b.force.extension),
            activation_pressure: b.fiber.activation_pressure,
            post_buckling_force: b.fiber.post_buckling_force,
        }
    }
}

impl Force {
    /// Sets `b`'s force laws and fiber.
    pub fn apply(&self, b: &mut BundleParams) {
        b.force.contraction = self.contraction.law();
        b.force.extension = self.extension.law();
        b.fiber.activation_pressure = self.activation_pressure;
        b.fiber.post_buckling_force = self.post_buckling_force;
    }
}

/// The rows of `force.*` and `fiber.*`.
pub fn rows() -> Vec<Variable<Access>> {
    vec![
        param(
            "force.contraction.kappa_f",
            real!(force.contraction.kappa_f),
        )
        .fixed()
        .unit("1")
        .range(1e-3, 2.0)
        .models("bundle.force.contraction.kappa_f")
        .description("Force constant kappa_F of the contraction branch (Eq 2.14)"),
        param(
            "force.contraction.kappa_eps_a",
            real!(force.contraction.kappa_eps_a),
        )
        .fixed()
        .unit("1")
        .min(0.0)
        .max(10.0)
        .models("bundle.force.contraction.kappa_eps.a")
        .description("a of kappa_eps = 1 + a exp(-b P), contraction branch (Eq 2.14)"),
        param(
            "force.contraction.kappa_eps_b",
            real!(force.contraction.kappa_eps_b),
        )
        .fixed()
        .unit("1/Pa")
        .min(0.0)
        .max(1e-3)
        .models("bundle.force.contraction.kappa_eps.b")
        .description("b of kappa_eps = 1 + a exp(-b P), contraction branch (Eq 2.14)"),
        param("force.extension.kappa_f", real!(force.extension.kappa_f))
            .fixed()
            .unit("1")
            .range(1e-3, 2.0)
            .models("bundle.force.extension.kappa_f")
            .description("Force constant kappa_F of the extension branch (hysteresis, sec 1.5.2)"),
        param(
            "force.extension.kappa_eps_a",
            real!(force.extension.kappa_eps_a),
        )
        .fixed()
        .unit("1")
        .min(0.0)
        .max(10.0)
        .models("bundle.force.extension.kappa_eps.a")
        .description("a of kappa_eps, extension branch"),
        param(
            "force.extension.kappa_eps_b",
            real!(force.extension.kappa_eps_b),
        )
        .fixed()
        .unit("1/Pa")
        .min(0.0)
        .max(1e-3)
        .models("bundle.force.extension.kappa_eps.b")
        .description("b of kappa_eps, extension branch"),
        param(
            "fiber.activation_pressure",
            real!(force.activation_pressure),
        )
        .fixed()
        .unit("Pa")
        .min(1.0)
        .max(5e7)
        .models("bundle.fiber.activation_pressure")
        .description("Activation pressure of the bladder: below it the free strain ramps to 0"),
        param(
            "fiber.post_buckling_force",
            real!(force.post_buckling_force),
        )
        .fixed()
        .unit("N")
        .min(0.0)
        .max(1e3)
        .models("bundle.fiber.post_buckling_force")
        .description("Pushing force of a slack (buckled) fiber"),
    ]
}
