//! `supply.*`: the supply rail (sec 2.6.2, future direction 5): an ideal source, droop
//! at peak flow, a fixed pump with relief, or a load-sensing pump.

use hydromuscle_models::physics::bundle::BundleParams;
use hydromuscle_models::physics::supply::SupplyModel;
use serde::{Deserialize, Serialize};

use crate::bundle::params::Access;
use crate::variables::{Variable, param};

/// The supply (SI); each model's constants are kept while another model is chosen.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Supply {
    /// Supply model (0 ideal, 1 droop, 2 pump + relief, 3 load sensing).
    pub model: i32,
    /// Supply pressure, Pa.
    pub pressure: f64,
    /// Droop fraction at the rated flow.
    pub droop: f64,
    /// Rated flow of the droop model, m^3/s.
    pub rated_flow: f64,
    /// Pump flow, m^3/s.
    pub pump_flow: f64,
    /// Relief resistance, Pa/(m^3/s).
    pub relief_resistance: f64,
    /// Load-sensing margin, Pa.
    pub load_sensing_margin: f64,
}

impl Default for Supply {
    /// The silicone bundle's supply; the other models' constants at 10 % droop at
    /// 0.1 L/s, a 0.1 L/s pump with 1e9 Pa/(m^3/s) relief, a 1 bar margin.
    fn default() -> Self {
        let b = BundleParams::silicone_bundle();
        let mut s = Self {
            model: match b.supply.model {
                SupplyModel::Ideal => 0,
                SupplyModel::Droop { .. } => 1,
                SupplyModel::FixedPumpRelief { .. } => 2,
                SupplyModel::LoadSensing { .. } => 3,
            },
            pressure: b.supply.pressure,
            droop: 0.1,
            rated_flow: 1.0e-4,
            pump_flow: 1.0e-4,
            relief_resistance: 1.0e9,
            load_sensing_margin: 1.0e5,
        };
        match b.supply.model {
            SupplyModel::Droop { droop, rated_flow } => {
                (s.droop, s.rated_flow) = (droop, rated_flow)
            }
            SupplyModel::FixedPumpRelief {
                pump_flow,
                relief_resistance,
            } => (s.pump_flow, s.relief_resistance) = (pump_flow, relief_resistance),
            SupplyModel::LoadSensing { margin } => s.load_sensing_margin = margin,
            SupplyModel::Ideal => {}
        }
        s
    }
}

impl Supply {
    /// Sets `b`'s supply.
    pub fn apply(&self, b: &mut BundleParams) {
        b.supply.pressure = self.pressure;
        b.supply.model = match self.model {
            0 => SupplyModel::Ideal,
            1 => SupplyModel::Droop {
                droop: self.droop,
                rated_flow: self.rated_flow,
            },
            2 => SupplyModel::FixedPumpRelief {
                pump_flow: self.pump_flow,
                relief_resistance: self.relief_resistance,
            },
            _ => SupplyModel::LoadSensing {
                margin: self.load_sensing_margin,
            },
        };
    }
}

/// The rows of `supply.*`.
pub fn rows() -> Vec<Variable<Access>> {
    vec![
        param("supply.model", int!(supply.model)).shared()
            .fixed()
            .integer()
            .range(0.0, 3.0)
            .description("Supply: 0 ideal source, 1 droop at peak flow, 2 fixed pump + relief, 3 load-sensing pump"),
        param("supply.pressure", real!(supply.pressure)).shared()
            .fixed()
            .unit("Pa")
            .range(1e4, 5e7)
            .models("bundle.supply.pressure")
            .description("Supply pressure P_S (sec 2.6: 827 kPa; chapter 3: 7.6 bar)"),
        param("supply.droop", real!(supply.droop))
            .fixed()
            .unit("1")
            .range(1e-3, 0.99)
            .models("bundle.supply.model.droop")
            .description("Relative pressure drop at the rated flow (model 1; sec 2.6.2: about 10 %), in (0, 1)"),
        param("supply.rated_flow", real!(supply.rated_flow))
            .fixed()
            .unit("m3/s")
            .min(1e-9)
            .max(1e-2)
            .models("bundle.supply.model.rated_flow")
            .description("Flow at which the droop is reached (model 1)"),
        param("supply.pump_flow", real!(supply.pump_flow))
            .fixed()
            .unit("m3/s")
            .min(1e-9)
            .max(1e-2)
            .models("bundle.supply.model.pump_flow")
            .description("Pump delivery (model 2)"),
        param("supply.relief_resistance", real!(supply.relief_resistance))
            .fixed()
            .unit("Pa/(m3/s)")
            .min(0.0)
            .max(1e14)
            .models("bundle.supply.model.relief_resistance")
            .description("Relief override resistance (model 2)"),
        param("supply.load_sensing_margin", real!(supply.load_sensing_margin))
            .fixed()
            .unit("Pa")
            .min(0.0)
            .max(5e7)
            .models("bundle.supply.model.margin")
            .description("Margin above the highest unit pressure (model 3)"),
    ]
}
