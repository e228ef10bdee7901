//! `fluid.*`: the working fluid (sec 2.2.2, Eq 1.4-1.7).

use hydromuscle_models::physics::bundle::BundleParams;
use hydromuscle_models::physics::fluid::FluidKind;
use serde::{Deserialize, Serialize};

use crate::bundle::params::Access;
use crate::variables::{Variable, param};

/// The working fluid (SI).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Fluid {
    /// Fluid kind (0 oil, 1 water, 2 air).
    pub kind: i32,
    /// Liquid bulk modulus, Pa.
    pub bulk_modulus: f64,
    /// Entrained air fraction.
    pub air_fraction: f64,
}

impl Default for Fluid {
    /// The silicone bundle's hydraulic oil.
    fn default() -> Self {
        let b = BundleParams::silicone_bundle();
        Self {
            kind: match b.fluid.kind {
                FluidKind::HydraulicOil => 0,
                FluidKind::Water => 1,
                FluidKind::Air => 2,
            },
            bulk_modulus: b.fluid.liquid_bulk_modulus,
            air_fraction: b.fluid.air_fraction,
        }
    }
}

impl Fluid {
    /// Sets `b`'s fluid.
    pub fn apply(&self, b: &mut BundleParams) {
        b.fluid.kind = match self.kind {
            0 => FluidKind::HydraulicOil,
            1 => FluidKind::Water,
            _ => FluidKind::Air,
        };
        b.fluid.liquid_bulk_modulus = self.bulk_modulus;
        b.fluid.air_fraction = self.air_fraction;
    }
}

/// The rows of `fluid.*`.
pub fn rows() -> Vec<Variable<Access>> {
    vec![
        param("fluid.kind", int!(fluid.kind))
            .fixed()
            .integer()
            .range(0.0, 2.0)
            .description("Working fluid: 0 hydraulic oil, 1 water, 2 air (sec 2.2.2, Eq 1.4-1.7)"),
        param("fluid.bulk_modulus", real!(fluid.bulk_modulus))
            .fixed()
            .unit("Pa")
            .min(1e5)
            .max(1e10)
            .models("bundle.fluid.liquid_bulk_modulus")
            .description("Bulk modulus of the pure liquid"),
        param("fluid.air_fraction", real!(fluid.air_fraction))
            .fixed()
            .unit("1")
            .range(0.0, 1.0)
            .models("bundle.fluid.air_fraction")
            .description(
                "Entrained air volume fraction at tank pressure (1 %: -75 % bulk modulus)",
            ),
    ]
}
