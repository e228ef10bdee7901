//! The one variable table: every FMI variable's name, value reference, causality,
//! variability, type (with its declared unit type), start value, range and description,
//! and the [`Access`] through which the instance reads and writes it.
//!
//! `model_description.rs` generates both modelDescription.xml files and the
//! instantiation token from this table; `instance.rs` reads and writes through it. The
//! concrete rows live in `model.rs` next to the binding to `System`.

use crate::model::Access;

/// FMI causality.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    /// The independent variable `time`.
    Independent,
    /// A parameter set by the importer.
    Parameter,
    /// An input.
    Input,
    /// An output.
    Output,
}

impl Causality {
    /// The attribute value in modelDescription.xml.
    pub fn as_str(self) -> &'static str {
        match self {
            Causality::Independent => "independent",
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
        }
    }
}

/// FMI variability.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    /// Set before initialisation only (structural and model parameters).
    Fixed,
    /// May be changed between steps.
    Tunable,
    /// Changes only at communication points (integers, booleans).
    Discrete,
    /// Real-valued, may change continuously.
    Continuous,
}

impl Variability {
    /// The attribute value in modelDescription.xml.
    pub fn as_str(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// A unit with its SI base-unit exponents and display units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitDef {
    /// Unit name as written in the XML (`Pa`, `m3/s`, ...).
    pub name: &'static str,
    /// Name of the declared type that carries the unit (`Pressure`, ...).
    pub type_name: &'static str,
    /// Quantity attribute of the declared type.
    pub quantity: &'static str,
    /// Exponents of kg, m, s, A, rad.
    pub base: [i8; 5],
    /// Display units: name and factor (display = factor * SI value).
    pub display: &'static [(&'static str, f64)],
}

/// Every unit the table uses.
pub const UNITS: &[UnitDef] = &[
    UnitDef {
        name: "s",
        type_name: "Time",
        quantity: "Time",
        base: [0, 0, 1, 0, 0],
        display: &[("ms", 1e3)],
    },
    UnitDef {
        name: "m",
        type_name: "Length",
        quantity: "Length",
        base: [0, 1, 0, 0, 0],
        display: &[("mm", 1e3)],
    },
    UnitDef {
        name: "m/s",
        type_name: "Velocity",
        quantity: "Velocity",
        base: [0, 1, -1, 0, 0],
        display: &[("mm/s", 1e3)],
    },
    UnitDef {
        name: "rad",
        type_name: "Angle",
        quantity: "Angle",
        base: [0, 0, 0, 0, 1],
        display: &[("deg", 57.295_779_513_082_32)],
    },
    UnitDef {
        name: "rad/s",
        type_name: "AngularVelocity",
        quantity: "AngularVelocity",
        base: [0, 0, -1, 0, 1],
        display: &[("deg/s", 57.295_779_513_082_32)],
    },
    UnitDef {
        name: "Pa",
        type_name: "Pressure",
        quantity: "Pressure",
        base: [1, -1, -2, 0, 0],
        display: &[
            ("bar", 1e-5),
            ("psi", 1.0 / 6_894.757_293_168_361),
            ("kPa", 1e-3),
        ],
    },
    UnitDef {
        name: "N",
        type_name: "Force",
        quantity: "Force",
        base: [1, 1, -2, 0, 0],
        display: &[("lbf", 1.0 / 4.448_221_615_260_5)],
    },
    UnitDef {
        name: "V",
        type_name: "Voltage",
        quantity: "ElectricPotential",
        base: [1, 2, -3, -1, 0],
        display: &[],
    },
    UnitDef {
        name: "m3/s",
        type_name: "VolumeFlowRate",
        quantity: "VolumeFlowRate",
        base: [0, 3, -1, 0, 0],
        display: &[("L/min", 6e4)],
    },
    UnitDef {
        name: "m3",
        type_name: "Volume",
        quantity: "Volume",
        base: [0, 3, 0, 0, 0],
        display: &[("mL", 1e6)],
    },
    UnitDef {
        name: "W",
        type_name: "Power",
        quantity: "Power",
        base: [1, 2, -3, 0, 0],
        display: &[],
    },
    UnitDef {
        name: "J",
        type_name: "Energy",
        quantity: "Energy",
        base: [1, 2, -2, 0, 0],
        display: &[],
    },
    UnitDef {
        name: "kg",
        type_name: "Mass",
        quantity: "Mass",
        base: [1, 0, 0, 0, 0],
        display: &[("lb", 1.0 / 0.453_592_37)],
    },
    UnitDef {
        name: "Hz",
        type_name: "Frequency",
        quantity: "Frequency",
        base: [0, 0, -1, 0, 0],
        display: &[],
    },
    UnitDef {
        name: "1",
        type_name: "Dimensionless",
        quantity: "Dimensionless",
        base: [0, 0, 0, 0, 0],
        display: &[("%", 100.0)],
    },
    UnitDef {
        name: "kg.m2",
        type_name: "MomentOfInertia",
        quantity: "MomentOfInertia",
        base: [1, 2, 0, 0, 0],
        display: &[],
    },
    UnitDef {
        name: "N.m.s/rad",
        type_name: "RotationalDamping",
        quantity: "RotationalDamping",
        base: [1, 2, -1, 0, -1],
        display: &[],
    },
    UnitDef {
        name: "V/rad",
        type_name: "AngleGain",
        quantity: "AngleGain",
        base: [1, 2, -3, -1, -1],
        display: &[("V/deg", 1.0 / 57.295_779_513_082_32)],
    },
    UnitDef {
        name: "V/(rad.s)",
        type_name: "AngleIntegralGain",
        quantity: "AngleIntegralGain",
        base: [1, 2, -4, -1, -1],
        display: &[],
    },
    UnitDef {
        name: "Pa/rad",
        type_name: "PressurePerAngle",
        quantity: "PressurePerAngle",
        base: [1, -1, -2, 0, -1],
        display: &[("bar/deg", 1e-5 / 57.295_779_513_082_32)],
    },
    UnitDef {
        name: "Pa/(rad.s)",
        type_name: "PressurePerAngleTime",
        quantity: "PressurePerAngleTime",
        base: [1, -1, -3, 0, -1],
        display: &[],
    },
    UnitDef {
        name: "V/Pa",
        type_name: "VoltagePerPressure",
        quantity: "VoltagePerPressure",
        base: [0, 3, -1, -1, 0],
        display: &[("V/bar", 1e5)],
    },
    UnitDef {
        name: "m3/(s.V.Pa0.5)",
        type_name: "ValveFlowGain",
        quantity: "ValveFlowGain",
        base: [0, 0, 0, 0, 0],
        display: &[("L/(min.V.bar0.5)", 6e4 * 316.227_766_016_837_94)],
    },
    UnitDef {
        name: "1/Pa",
        type_name: "PerPressure",
        quantity: "PerPressure",
        base: [-1, 1, 2, 0, 0],
        display: &[("1/bar", 1e5)],
    },
    UnitDef {
        name: "Pa/(m3/s)",
        type_name: "FlowResistance",
        quantity: "FlowResistance",
        base: [1, -4, -1, 0, 0],
        display: &[],
    },
    UnitDef {
        name: "m3/(s.Pa)",
        type_name: "LeakageCoefficient",
        quantity: "LeakageCoefficient",
        base: [-1, 4, 1, 0, 0],
        display: &[],
    },
];

/// Looks up a unit by name.
pub fn unit(name: &str) -> Option<&'static UnitDef> {
    UNITS.iter().find(|u| u.name == name)
}

/// Type of a variable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum VarType {
    /// Real (FMI 2) / Float64 (FMI 3), with the name of its SI unit (see [`UNITS`]).
    Real {
        /// Unit name.
        unit: &'static str,
    },
    /// Integer (FMI 2) / Int32 (FMI 3).
    Integer,
    /// Boolean.
    Boolean,
}

/// A value of any of the table's types.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    /// Real value, SI units.
    Real(f64),
    /// Integer value.
    Integer(i32),
    /// Boolean value.
    Boolean(bool),
}

/// One FMI variable.
#[derive(Clone, Debug)]
pub struct Variable {
    /// Name (`fiber[3].tension`, `controller.kp`, ...).
    pub name: String,
    /// Value reference (its index in the table).
    pub vr: u32,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// Type.
    pub ty: VarType,
    /// Start value (parameters and inputs).
    pub start: Option<Value>,
    /// Smallest allowed value (reals and integers), checked on every set.
    pub min: Option<f64>,
    /// Largest allowed value, checked on every set.
    pub max: Option<f64>,
    /// Description, with the seed equation or section where one applies.
    pub description: String,
    /// How the instance reads and writes it.
    pub access: Access,
}

impl Variable {
    /// Whether the importer may set it at all.
    pub fn settable(&self) -> bool {
        matches!(self.causality, Causality::Parameter | Causality::Input)
    }
}

/// The table, indexed by value reference.
#[derive(Clone, Debug)]
pub struct VariableTable {
    vars: Vec<Variable>,
}

impl VariableTable {
    /// Builds a table; value references are the row indices (the rows' `vr` fields are
    /// overwritten so they cannot disagree).
    pub fn new(mut vars: Vec<Variable>) -> Self {
        for (i, v) in vars.iter_mut().enumerate() {
            v.vr = i as u32;
        }
        Self { vars }
    }

    /// All variables in value-reference order.
    pub fn variables(&self) -> &[Variable] {
        &self.vars
    }

    /// The variable with value reference `vr`.
    pub fn get(&self, vr: u32) -> Option<&Variable> {
        self.vars.get(vr as usize)
    }

    /// The variable called `name`.
    pub fn by_name(&self, name: &str) -> Option<&Variable> {
        self.vars.iter().find(|v| v.name == name)
    }

    /// The distinct units the table's reals use, in [`UNITS`] order.
    pub fn used_units(&self) -> Vec<&'static UnitDef> {
        UNITS
            .iter()
            .filter(|u| {
                self.vars
                    .iter()
                    .any(|v| matches!(v.ty, VarType::Real { unit } if unit == u.name))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_real_has_a_known_unit_and_names_are_unique() {
        let t = crate::model::HmbModel::table();
        let mut names = std::collections::HashSet::new();
        for v in t.variables() {
            if let VarType::Real { unit: u } = v.ty {
                assert!(unit(u).is_some(), "{}: unit {u} not in UNITS", v.name);
            }
            assert!(names.insert(v.name.clone()), "duplicate name {}", v.name);
            if v.settable() {
                assert!(v.start.is_some(), "{} needs a start value", v.name);
            }
        }
        let types: std::collections::HashSet<_> = UNITS.iter().map(|u| u.type_name).collect();
        assert_eq!(types.len(), UNITS.len(), "declared type names are unique");
    }
}
