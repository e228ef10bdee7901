//! `bundle.*`: the layout (motor units `N`, fibers per unit `k`, sec 2.2.3) and the
//! fibers' geometry (sec 2.2.1), and the models' bundle they lay out.

use hydromuscle_models::error::{self, Result};
use hydromuscle_models::physics::bundle::BundleParams;
use hydromuscle_models::physics::geometry::MuscleGeometry;
use serde::{Deserialize, Serialize};

use crate::bundle::config::{MAX_FIBERS, MAX_UNITS};
use crate::bundle::params::Access;
use crate::variables::{Variable, param};

/// The layout and the fiber geometry (SI).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Geometry {
    /// Motor units `N`.
    pub units: i32,
    /// Fibers per unit `k`.
    pub fibers_per_unit: i32,
    /// Fiber radius `r0`, m.
    pub r0: f64,
    /// Active length `l0`, m.
    pub l0: f64,
    /// Braid angle `alpha0`, rad.
    pub alpha0: f64,
}

impl Default for Geometry {
    /// The silicone bundle (3 units x 2 fibers).
    fn default() -> Self {
        let b = BundleParams::silicone_bundle();
        Self {
            units: b.units as i32,
            fibers_per_unit: b.fibers_per_unit as i32,
            r0: b.geometry.r0,
            l0: b.geometry.l0,
            alpha0: b.geometry.alpha0,
        }
    }
}

impl Geometry {
    /// The fibers' geometry.
    pub fn muscle(&self) -> MuscleGeometry {
        MuscleGeometry {
            r0: self.r0,
            l0: self.l0,
            alpha0: self.alpha0,
        }
    }

    /// `b` with this layout (`sem`: every fiber on one valve) and geometry; an error if
    /// the bundle has more fibers than the table has variables for.
    pub fn lay_out(&self, b: BundleParams, sem: bool) -> Result<BundleParams> {
        let units = self.units as usize;
        let fpu = self.fibers_per_unit as usize;
        if units * fpu > MAX_FIBERS {
            return Err(error::out_of_range(
                "bundle.fibers_per_unit",
                fpu as f64,
                &format!(
                    "bundle.units x bundle.fibers_per_unit = {} exceeds the {MAX_FIBERS} fibers the FMU has variables for",
                    units * fpu
                ),
            ));
        }
        let mut b = if sem {
            b.with_layout(1, units * fpu)
        } else {
            b.with_layout(units, fpu)
        };
        b.geometry = self.muscle();
        Ok(b)
    }
}

/// The rows of `bundle.*`.
pub fn rows() -> Vec<Variable<Access>> {
    vec![
        param("bundle.units", int!(geometry.units))
            .shared()
            .fixed()
            .integer()
            .range(1.0, MAX_UNITS as f64)
            .models("bundle.units")
            .description(
                "Number of motor units N (structural; units x fibers_per_unit <= 12), sec 2.2.3",
            ),
        param("bundle.fibers_per_unit", int!(geometry.fibers_per_unit))
            .shared()
            .fixed()
            .integer()
            .range(1.0, MAX_FIBERS as f64)
            .models("bundle.fibers_per_unit")
            .description("Fibers per motor unit k (structural), sec 2.2.3"),
        param("bundle.r0", real!(geometry.r0))
            .shared()
            .fixed()
            .unit("m")
            .range(1e-4, 0.1)
            .models("bundle.geometry.r0")
            .description("Initial fiber radius r0 (sec 2.2.1: 6.35 mm)"),
        param("bundle.l0", real!(geometry.l0))
            .shared()
            .fixed()
            .unit("m")
            .range(1e-3, 2.0)
            .models("bundle.geometry.l0")
            .description("Initial active fiber length l0 (sec 2.2.1: 17.78 cm)"),
        param("bundle.alpha0", real!(geometry.alpha0))
            .shared()
            .fixed()
            .unit("rad")
            .range(1e-3, 0.954)
            .models("bundle.geometry.alpha0")
            .description(
                "Initial braid angle alpha0 (sec 3.4.1: effective 29.7 deg), below 54.7 deg",
            ),
    ]
}
