//! The TOML layout of a bundle preset (`models/presets/silicone_bundle.toml`) and its
//! conversion to [`BundleParams`]. Fiber geometry and force constants come from the
//! muscle preset named in `force_model` ([`crate::physics::calibration`]).

use serde::{Deserialize, Serialize};

use crate::error::{ModelError, Result};
use crate::physics::bundle::BundleParams;
use crate::physics::calibration::load_muscle;
use crate::physics::fiber::FiberParams;
use crate::physics::fluid::{FluidKind, FluidParams, HoseParams};
use crate::physics::supply::{SupplyModel, SupplyParams};
use crate::physics::valve::ValveParams;
use crate::presets::{self, Quantity};
use crate::units::P_ATM;

/// Name of the default bundle preset.
pub const SILICONE_BUNDLE: &str = "silicone_bundle";

/// `[fiber]` table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FiberPreset {
    /// Activation pressure.
    pub activation_pressure: Quantity,
    /// Post-buckling force.
    pub post_buckling_force: Quantity,
    /// Post-buckling length.
    pub post_buckling_length: Quantity,
    /// Rate scale of the branch blend (unit `Hz` = 1/s).
    pub rate_scale: Quantity,
}

/// `[fluid]` table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FluidPreset {
    /// Which fluid.
    pub kind: FluidKind,
    /// Liquid bulk modulus.
    pub liquid_bulk_modulus: Quantity,
    /// Entrained air fraction at tank pressure.
    pub air_fraction: Quantity,
    /// Polytropic exponent of the gas phase.
    pub polytropic_exponent: Quantity,
}

/// `[hose]` table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HosePreset {
    /// Dead volume per unit.
    pub dead_volume: Quantity,
    /// Volumetric compliance.
    pub compliance: Quantity,
}

/// `[valve]` table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ValvePreset {
    /// Orifice coefficient.
    pub cv: Quantity,
    /// Spool bandwidth.
    pub bandwidth: Quantity,
    /// Command saturation.
    pub command_limit: Quantity,
    /// Orifice regularisation pressure.
    pub transition_pressure: Quantity,
    /// Laminar leakage coefficient.
    pub leakage: Quantity,
    /// Cracking pressure of the A line's relief valve (0: none).
    pub relief_pressure: Quantity,
    /// Override gain of the relief valve.
    pub relief_gain: Quantity,
}

/// `[supply]` table: `kind` = `ideal`, `droop`, `fixed_pump_relief` or `load_sensing`
/// with the fields that kind needs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SupplyPreset {
    /// Model kind.
    pub kind: String,
    /// Nominal / cracking / maximum supply pressure.
    pub pressure: Quantity,
    /// Tank pressure.
    pub tank_pressure: Quantity,
    /// Droop at rated flow (`droop`).
    pub droop: Option<Quantity>,
    /// Rated flow (`droop`).
    pub rated_flow: Option<Quantity>,
    /// Pump flow (`fixed_pump_relief`).
    pub pump_flow: Option<Quantity>,
    /// Relief override resistance (`fixed_pump_relief`), unit `m3/s/Pa` inverse: given as
    /// the pressure rise at full pump flow.
    pub relief_override: Option<Quantity>,
    /// Margin (`load_sensing`).
    pub margin: Option<Quantity>,
}

/// `[numerics]` table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct NumericsPreset {
    /// Longest internal step.
    pub max_internal_step: Quantity,
}

/// A bundle preset file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BundlePreset {
    /// Preset name (file stem).
    pub name: String,
    /// What it describes.
    pub description: String,
    /// Muscle preset with the fiber geometry and force model.
    pub force_model: String,
    /// Number of motor units.
    pub motor_units: usize,
    /// Fibers per motor unit.
    pub fibers_per_unit: usize,
    /// Fiber parameters.
    pub fiber: FiberPreset,
    /// Fluid.
    pub fluid: FluidPreset,
    /// Hoses.
    pub hose: HosePreset,
    /// Valve.
    pub valve: ValvePreset,
    /// Supply.
    pub supply: SupplyPreset,
    /// Numerics.
    pub numerics: NumericsPreset,
}

fn required<'a>(p: &str, q: &'a Option<Quantity>, name: &str, kind: &str) -> Result<&'a Quantity> {
    q.as_ref().ok_or_else(|| ModelError::Preset {
        preset: p.to_string(),
        message: format!("`{name}` is required for supply kind `{kind}`"),
    })
}

impl BundlePreset {
    /// Converts to SI and validates.
    pub fn to_params(&self) -> Result<BundleParams> {
        let p = self.name.as_str();
        let muscle = load_muscle(&self.force_model)?;
        let s = &self.supply;
        let model = self.supply_model()?;
        let params = BundleParams {
            geometry: muscle.geometry,
            force: muscle.force,
            fiber: self.fiber_params()?,
            units: self.motor_units,
            fibers_per_unit: self.fibers_per_unit,
            fluid: self.fluid_params()?,
            hose: HoseParams {
                dead_volume: self.hose.dead_volume.si(p, "hose.dead_volume", "m3")?,
                compliance: self.hose.compliance.si(p, "hose.compliance", "1/Pa")?,
            },
            valve: self.valve_params()?,
            supply: SupplyParams {
                pressure: s.pressure.si(p, "supply.pressure", "Pa")?,
                tank_pressure: s.tank_pressure.si(p, "supply.tank_pressure", "Pa")?,
                model,
            },
            max_internal_step: self.numerics.max_internal_step.si(
                p,
                "numerics.max_internal_step",
                "s",
            )?,
        };
        params.validate()?;
        Ok(params)
    }

    /// The supply model of `supply.kind` with the quantities that kind needs.
    fn supply_model(&self) -> Result<SupplyModel> {
        let p = self.name.as_str();
        let s = &self.supply;
        Ok(match s.kind.as_str() {
            "ideal" => SupplyModel::Ideal,
            "droop" => SupplyModel::Droop {
                droop: required(p, &s.droop, "supply.droop", "droop")?.si(
                    p,
                    "supply.droop",
                    "1",
                )?,
                rated_flow: required(p, &s.rated_flow, "supply.rated_flow", "droop")?.si(
                    p,
                    "supply.rated_flow",
                    "m3/s",
                )?,
            },
            "fixed_pump_relief" => {
                let q = required(p, &s.pump_flow, "supply.pump_flow", &s.kind)?.si(
                    p,
                    "supply.pump_flow",
                    "m3/s",
                )?;
                let dp = required(p, &s.relief_override, "supply.relief_override", &s.kind)?.si(
                    p,
                    "supply.relief_override",
                    "Pa",
                )?;
                SupplyModel::FixedPumpRelief {
                    pump_flow: q,
                    relief_resistance: if q > 0.0 { dp / q } else { dp },
                }
            }
            "load_sensing" => SupplyModel::LoadSensing {
                margin: required(p, &s.margin, "supply.margin", &s.kind)?.si(
                    p,
                    "supply.margin",
                    "Pa",
                )?,
            },
            other => {
                return Err(ModelError::Preset {
                    preset: p.to_string(),
                    message: format!(
                        "`supply.kind` = `{other}`: expected ideal, droop, fixed_pump_relief or load_sensing"
                    ),
                });
            }
        })
    }

    /// The fibers' buckling and rate constants, SI.
    fn fiber_params(&self) -> Result<FiberParams> {
        let p = self.name.as_str();
        Ok(FiberParams {
            activation_pressure: self.fiber.activation_pressure.si(
                p,
                "fiber.activation_pressure",
                "Pa",
            )?,
            post_buckling_force: self.fiber.post_buckling_force.si(
                p,
                "fiber.post_buckling_force",
                "N",
            )?,
            post_buckling_length: self.fiber.post_buckling_length.si(
                p,
                "fiber.post_buckling_length",
                "m",
            )?,
            rate_scale: self.fiber.rate_scale.si(p, "fiber.rate_scale", "Hz")?,
        })
    }

    /// The working fluid, SI.
    fn fluid_params(&self) -> Result<FluidParams> {
        let p = self.name.as_str();
        Ok(FluidParams {
            kind: self.fluid.kind,
            liquid_bulk_modulus: self.fluid.liquid_bulk_modulus.si(
                p,
                "fluid.liquid_bulk_modulus",
                "Pa",
            )?,
            air_fraction: self.fluid.air_fraction.si(p, "fluid.air_fraction", "1")?,
            polytropic_exponent: self.fluid.polytropic_exponent.si(
                p,
                "fluid.polytropic_exponent",
                "1",
            )?,
            atmospheric_pressure: P_ATM,
        })
    }

    /// The servo valve, SI.
    fn valve_params(&self) -> Result<ValveParams> {
        let p = self.name.as_str();
        Ok(ValveParams {
            cv: self.valve.cv.si(p, "valve.cv", "m3/s/V/sqrt(Pa)")?,
            bandwidth: self.valve.bandwidth.si(p, "valve.bandwidth", "Hz")?,
            command_limit: self.valve.command_limit.si(p, "valve.command_limit", "V")?,
            transition_pressure: self.valve.transition_pressure.si(
                p,
                "valve.transition_pressure",
                "Pa",
            )?,
            leakage: self.valve.leakage.si(p, "valve.leakage", "m3/s/Pa")?,
            relief_pressure: self
                .valve
                .relief_pressure
                .si(p, "valve.relief_pressure", "Pa")?,
            relief_gain: self
                .valve
                .relief_gain
                .si(p, "valve.relief_gain", "m3/s/Pa")?,
        })
    }
}

/// Loads a compiled-in bundle preset by name and converts it.
pub fn load_bundle(name: &str) -> Result<BundleParams> {
    let preset: BundlePreset = presets::load(name)?;
    if preset.name != name {
        return Err(ModelError::Preset {
            preset: name.to_string(),
            message: format!("`name` = `{}` differs from the file stem", preset.name),
        });
    }
    preset.to_params()
}

/// The default silicone bundle (preset `silicone_bundle`).
pub fn silicone_bundle() -> Result<BundleParams> {
    load_bundle(SILICONE_BUNDLE)
}

/// The compiled-in presets as constructors of [`BundleParams`] (here, beside the
/// preset reader, so that `bundle.rs` does not import its own preset).
impl BundleParams {
    /// The chapter 2 / 3 silicone bundle (preset `silicone_bundle`): 3 motor units of 2
    /// fibers, force constants from preset `silicone_bundle_force`.
    pub fn silicone_bundle() -> Self {
        // The compiled-in presets are checked by the test suite; an error here is a
        // build defect, not user input.
        silicone_bundle().expect("compiled-in preset `silicone_bundle` is valid (tested)")
    }

    /// Like [`silicone_bundle`](Self::silicone_bundle), returning preset errors.
    pub fn try_silicone_bundle() -> Result<Self> {
        silicone_bundle()
    }

    /// The single equivalent muscle (sec 2.5.2): the same six fibers all on one valve.
    pub fn single_equivalent_muscle() -> Self {
        let p = Self::silicone_bundle();
        let n = p.units * p.fibers_per_unit;
        p.with_layout(1, n)
    }
}
