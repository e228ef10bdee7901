//! `valve.*`: each unit's servovalve (Eq 3.4-3.6, sec 3.3.2) and the relief valve in
//! its line.

use hydromuscle_models::physics::bundle::BundleParams;
use serde::{Deserialize, Serialize};

use crate::bundle::params::Access;
use crate::variables::{Variable, param};

/// The valves (SI).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Valve {
    /// Valve orifice coefficient, m^3/s/V/sqrt(Pa).
    pub cv: f64,
    /// Valve bandwidth, Hz.
    pub bandwidth: f64,
    /// Valve laminar leakage, m^3/s/Pa.
    pub leakage: f64,
    /// Cracking pressure of each unit line's relief valve, Pa (0: none).
    pub relief_pressure: f64,
    /// Override gain of the relief valves, m^3/s/Pa.
    pub relief_gain: f64,
}

impl Default for Valve {
    /// The silicone bundle's valves.
    fn default() -> Self {
        let v = BundleParams::silicone_bundle().valve;
        Self {
            cv: v.cv,
            bandwidth: v.bandwidth,
            leakage: v.leakage,
            relief_pressure: v.relief_pressure,
            relief_gain: v.relief_gain,
        }
    }
}

impl Valve {
    /// Sets `b`'s valves.
    pub fn apply(&self, b: &mut BundleParams) {
        b.valve.cv = self.cv;
        b.valve.bandwidth = self.bandwidth;
        b.valve.leakage = self.leakage;
        b.valve.relief_pressure = self.relief_pressure;
        b.valve.relief_gain = self.relief_gain;
    }
}

/// The rows of `valve.*`.
pub fn rows() -> Vec<Variable<Access>> {
    vec![
        param("valve.cv", real!(valve.cv)).shared()
            .fixed()
            .unit("m3/(s.V.Pa0.5)")
            .min(1e-12)
            .max(1e-6)
            .models("bundle.valve.cv")
            .description("Valve orifice coefficient c_v (Eq 3.4; sec 3.4.2: 1.34 L/min/V/sqrt(bar))"),
        param("valve.bandwidth", real!(valve.bandwidth))
            .fixed()
            .unit("Hz")
            .range(0.1, 1e4)
            .models("bundle.valve.bandwidth")
            .description("Spool bandwidth (sec 3.3.2: 10 Hz at the pilot pressure)"),
        param("valve.leakage", real!(valve.leakage))
            .fixed()
            .unit("m3/(s.Pa)")
            .min(0.0)
            .max(1e-6)
            .models("bundle.valve.leakage")
            .description("Laminar leakage coefficient of each metering land"),
        param("valve.relief_pressure", real!(valve.relief_pressure))
            .fixed()
            .unit("Pa")
            .range(0.0, 1e8)
            .models("bundle.valve.relief_pressure")
            .description("Cracking pressure of the relief valve in each unit line, gauge; 0 (default): none, the thesis names none. 150 psi (1.034e6 Pa, 25 % above the 120 psi rail) is the estimate to model one: it bounds the pressure a falling load drives into a unit whose valve is closed (31 bar in the default experiment without it)"),
        param("valve.relief_gain", real!(valve.relief_gain))
            .fixed()
            .unit("m3/(s.Pa)")
            .range(1e-12, 1e-6)
            .models("bundle.valve.relief_gain")
            .description("Override gain of the relief valves: flow per pressure above cracking (estimated: 10 L/min per bar)"),
    ]
}
