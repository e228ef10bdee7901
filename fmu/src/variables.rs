//! The variable table, generic over the model: every FMI variable's name, value
//! reference, causality, variability, type (with its declared unit type), start value,
//! range and description, and the model's access key `A` through which the instance
//! reads and writes it.
//!
//! Rows are written with a small builder whose calls read like the FMI attributes:
//!
//! ```
//! use hydromuscle_fmu::variables::{param, output};
//! # #[derive(Clone, Copy, Debug)] enum Key { R0, Tension }
//! let r0 = param("bundle.r0", Key::R0)
//!     .fixed()
//!     .unit("m")
//!     .range(1e-4, 0.1)
//!     .description("Initial fiber radius r0 (sec 2.2.1: 6.35 mm)");
//! let tension = output("bundle.tension", Key::Tension).unit("N");
//! # let _ = (r0, tension);
//! ```
//!
//! `model_description.rs` generates both modelDescription.xml files and the
//! instantiation token from the table; `instance.rs` reads and writes through it.
//!
//! A row also says which value of `hydromuscle_models` it stands for, by the name the
//! models' errors give it (`.models("bundle.geometry.l0")` on `bundle.l0`): the table
//! renames an error's name into the variable the user set ([`VariableTable::fmi_name`]),
//! so that no hand-kept list repeats the variable names.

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

/// Type of a variable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum VarType {
    /// Real (FMI 2) / Float64 (FMI 3), with the name of its SI unit (one of the table's
    /// units).
    Real {
        /// Unit name.
        unit: &'static str,
    },
    /// Integer (FMI 2) / Int32 (FMI 3).
    Integer,
    /// Boolean.
    Boolean,
}

impl VarType {
    /// The type's name in error messages (both versions' spellings).
    pub fn describe(self) -> &'static str {
        match self {
            VarType::Real { .. } => "Real/Float64",
            VarType::Integer => "Integer/Int32",
            VarType::Boolean => "Boolean",
        }
    }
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

impl Value {
    /// Whether the value is of type `ty`.
    pub fn is_of(self, ty: VarType) -> bool {
        matches!(
            (self, ty),
            (Value::Real(_), VarType::Real { .. })
                | (Value::Integer(_), VarType::Integer)
                | (Value::Boolean(_), VarType::Boolean)
        )
    }
}

/// A parameter that is a field of a model's parameters `P`: its getter and setter by
/// type (a row's access key for it; `bundle::params` writes them with `real!(valve.cv)`).
pub enum Field<P> {
    /// A real field.
    Real(fn(&P) -> f64, fn(&mut P, f64)),
    /// An integer field.
    Int(fn(&P) -> i32, fn(&mut P, i32)),
    /// A boolean field.
    Bool(fn(&P) -> bool, fn(&mut P, bool)),
}

impl<P> Clone for Field<P> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<P> Copy for Field<P> {}

impl<P> std::fmt::Debug for Field<P> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Field::Real(..) => "Field::Real",
            Field::Int(..) => "Field::Int",
            Field::Bool(..) => "Field::Bool",
        })
    }
}

impl<P> Field<P> {
    /// The field's value in `p`.
    pub fn get(self, p: &P) -> Value {
        match self {
            Field::Real(g, _) => Value::Real(g(p)),
            Field::Int(g, _) => Value::Integer(g(p)),
            Field::Bool(g, _) => Value::Boolean(g(p)),
        }
    }

    /// Writes `v` into `p`; `false` (and nothing written) if `v` is of another type.
    pub fn set(self, p: &mut P, v: Value) -> bool {
        match (self, v) {
            (Field::Real(_, s), Value::Real(x)) => s(p, x),
            (Field::Int(_, s), Value::Integer(x)) => s(p, x),
            (Field::Bool(_, s), Value::Boolean(x)) => s(p, x),
            _ => return false,
        }
        true
    }
}

/// A name the models' errors give the value a variable stands for.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelsName {
    /// The models' name (`bundle.geometry.l0`, `chords[3]`).
    pub path: String,
    /// What an error shows instead; `None`: the variable's name.
    pub shown: Option<String>,
}

/// One FMI variable; `A` is the model's key for it.
#[derive(Clone, Debug)]
pub struct Variable<A> {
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
    /// Description, with the thesis's equation or section where one applies.
    pub description: String,
    /// The names the models' errors give the value it stands for (not in the XML).
    pub models: Vec<ModelsName>,
    /// For an input the model can derive instead of reading (a chord from the arm
    /// angle): what an error names the value while it is derived (not in the XML).
    pub when_derived: Option<String>,
    /// Whether a model that serves part of this model's parameters (the recruitment
    /// controller on its own serves the bundle's) serves this one too (not in the XML).
    pub shared: bool,
    /// How the model reads and writes it.
    pub access: A,
}

/// The independent variable (`time`): a continuous real, read from the instance clock.
pub fn independent<A>(name: impl Into<String>, access: A) -> Variable<A> {
    Variable::new(
        name,
        Causality::Independent,
        Variability::Continuous,
        access,
    )
}

/// A parameter: fixed unless [`Variable::tunable`]; real of unit `1` unless told.
pub fn param<A>(name: impl Into<String>, access: A) -> Variable<A> {
    Variable::new(name, Causality::Parameter, Variability::Fixed, access)
}

/// An input: a continuous real of unit `1` unless told.
pub fn input<A>(name: impl Into<String>, access: A) -> Variable<A> {
    Variable::new(name, Causality::Input, Variability::Continuous, access)
}

/// An output: a continuous real of unit `1` unless told.
pub fn output<A>(name: impl Into<String>, access: A) -> Variable<A> {
    Variable::new(name, Causality::Output, Variability::Continuous, access)
}

impl<A> Variable<A> {
    fn new(
        name: impl Into<String>,
        causality: Causality,
        variability: Variability,
        access: A,
    ) -> Self {
        Self {
            name: name.into(),
            vr: 0,
            causality,
            variability,
            ty: VarType::Real { unit: "1" },
            start: None,
            min: None,
            max: None,
            description: String::new(),
            models: Vec::new(),
            when_derived: None,
            shared: false,
            access,
        }
    }

    /// `variability="fixed"`: set before initialisation only.
    pub fn fixed(mut self) -> Self {
        self.variability = Variability::Fixed;
        self
    }

    /// `variability="tunable"`: may be set between steps.
    pub fn tunable(mut self) -> Self {
        self.variability = Variability::Tunable;
        self
    }

    /// `variability="discrete"`: changes at communication points only.
    pub fn discrete(mut self) -> Self {
        self.variability = Variability::Discrete;
        self
    }

    /// A real with SI unit `unit` (one of the table's units).
    pub fn unit(mut self, unit: &'static str) -> Self {
        self.ty = VarType::Real { unit };
        self
    }

    /// An integer (FMI 2 Integer, FMI 3 Int32).
    pub fn integer(mut self) -> Self {
        self.ty = VarType::Integer;
        self
    }

    /// A boolean.
    pub fn boolean(mut self) -> Self {
        self.ty = VarType::Boolean;
        self
    }

    /// `min`: the smallest value a setter accepts.
    pub fn min(mut self, min: f64) -> Self {
        self.min = Some(min);
        self
    }

    /// `max`: the largest value a setter accepts.
    pub fn max(mut self, max: f64) -> Self {
        self.max = Some(max);
        self
    }

    /// `min` and `max`.
    pub fn range(self, min: f64, max: f64) -> Self {
        self.min(min).max(max)
    }

    /// `start`; parameters and inputs without one start at what a fresh model reads
    /// (see [`VariableTable::new`]).
    pub fn start(mut self, start: Value) -> Self {
        self.start = Some(start);
        self
    }

    /// `description`.
    pub fn description(mut self, description: impl Into<String>) -> Self {
        self.description = description.into();
        self
    }

    /// The models' name of the value it stands for (`bundle.geometry.l0`): an error
    /// naming it names this variable.
    pub fn models(self, path: impl Into<String>) -> Self {
        self.push_models(path.into(), None)
    }

    /// A models' name whose errors show `shown` (a part of this variable, e.g. the pair
    /// of gains at one level, or one of a list of thresholds).
    pub fn models_as(self, path: impl Into<String>, shown: impl Into<String>) -> Self {
        self.push_models(path.into(), Some(shown.into()))
    }

    fn push_models(mut self, path: String, shown: Option<String>) -> Self {
        self.models.push(ModelsName { path, shown });
        self
    }

    /// What an error names the value while the model derives it instead of reading
    /// this input.
    pub fn when_derived(mut self, shown: impl Into<String>) -> Self {
        self.when_derived = Some(shown.into());
        self
    }

    /// Served also by the models that share this model's parameters ([`Variable::shared`]).
    pub fn shared(mut self) -> Self {
        self.shared = true;
        self
    }

    /// The same row with another model's access key (a model that serves some of
    /// another model's variables with the same meaning).
    pub fn map_access<B>(self, f: impl FnOnce(A) -> B) -> Variable<B> {
        Variable {
            name: self.name,
            vr: self.vr,
            causality: self.causality,
            variability: self.variability,
            ty: self.ty,
            start: self.start,
            min: self.min,
            max: self.max,
            description: self.description,
            models: self.models,
            when_derived: self.when_derived,
            shared: self.shared,
            access: f(self.access),
        }
    }

    /// Whether the importer may set it at all.
    pub fn settable(&self) -> bool {
        matches!(self.causality, Causality::Parameter | Causality::Input)
    }

    /// Whether it is a real parameter or input without both a finite `min` and `max`.
    /// Every value inside the declared range must run (or be refused where it is set,
    /// naming it), so every real the importer may set is bounded by what a rig can be:
    /// there is no exception.
    pub fn lacks_range(&self) -> bool {
        let finite = |b: Option<f64>| b.is_some_and(f64::is_finite);
        self.settable()
            && matches!(self.ty, VarType::Real { .. })
            && !(finite(self.min) && finite(self.max))
    }
}

/// The table, indexed by value reference, with the units its reals may use.
#[derive(Clone, Debug)]
pub struct VariableTable<A> {
    units: &'static [UnitDef],
    vars: Vec<Variable<A>>,
}

impl<A: Copy> VariableTable<A> {
    /// Builds a table from `units` (in the order the XML lists them) and `rows`. Value
    /// references are the row indices (the rows' `vr` fields are overwritten so they
    /// cannot disagree); every parameter and input without a start value gets
    /// `start_of(access)`, the value a fresh model reads, so the XML's start values are
    /// the model's.
    pub fn new(
        units: &'static [UnitDef],
        mut rows: Vec<Variable<A>>,
        start_of: impl Fn(A) -> Value,
    ) -> Self {
        for (i, v) in rows.iter_mut().enumerate() {
            v.vr = i as u32;
            if v.settable() && v.start.is_none() {
                v.start = Some(start_of(v.access));
            }
        }
        Self { units, vars: rows }
    }
}

impl<A> VariableTable<A> {
    /// All variables in value-reference order.
    pub fn variables(&self) -> &[Variable<A>] {
        &self.vars
    }

    /// The variable with value reference `vr`.
    pub fn get(&self, vr: u32) -> Option<&Variable<A>> {
        self.vars.get(vr as usize)
    }

    /// The variable called `name`.
    pub fn by_name(&self, name: &str) -> Option<&Variable<A>> {
        self.vars.iter().find(|v| v.name == name)
    }

    /// The variable the models' name `path` stands for, and what an error shows for it:
    /// its name, the part its row gives ([`Variable::models_as`]) or, where `derived`
    /// and the row has one, the name of the derived value ([`Variable::when_derived`]).
    /// `None`: no row names `path`.
    pub fn fmi_name(&self, path: &str, derived: bool) -> Option<(&Variable<A>, String)> {
        self.vars.iter().find_map(|v| {
            let m = v.models.iter().find(|m| m.path == path)?;
            let shown = match (&v.when_derived, &m.shown) {
                (Some(d), _) if derived => d.clone(),
                (_, Some(s)) => s.clone(),
                _ => v.name.clone(),
            };
            Some((v, shown))
        })
    }

    /// The unit called `name`.
    pub fn unit(&self, name: &str) -> Option<&'static UnitDef> {
        self.units.iter().find(|u| u.name == name)
    }

    /// The distinct units the table's reals use, in the units' order.
    pub fn used_units(&self) -> Vec<&'static UnitDef> {
        self.units
            .iter()
            .filter(|u| {
                self.vars
                    .iter()
                    .any(|v| matches!(v.ty, VarType::Real { unit } if unit == u.name))
            })
            .collect()
    }

    /// What is wrong with the table, one line each (empty when it is sound): reals of
    /// units the table does not have, repeated names, models' names or declared type
    /// names, settable variables without a start value, start values of another type
    /// than the variable, real parameters and inputs without a declared `min` and `max`
    /// ([`Variable::lacks_range`]). The archives are not written while there is one.
    pub fn problems(&self) -> Vec<String> {
        let mut out = Vec::new();
        let mut names = std::collections::HashSet::new();
        let mut paths = std::collections::HashSet::new();
        for v in &self.vars {
            if v.lacks_range() {
                out.push(format!(
                    "{}: a real {} needs a declared min and max (got min {:?}, max {:?})",
                    v.name,
                    v.causality.as_str(),
                    v.min,
                    v.max
                ));
            }
            for m in &v.models {
                if !paths.insert(m.path.as_str()) {
                    out.push(format!(
                        "{}: the models' name `{}` is repeated",
                        v.name, m.path
                    ));
                }
            }
            if let VarType::Real { unit } = v.ty
                && self.unit(unit).is_none()
            {
                out.push(format!(
                    "{}: unit `{unit}` is not one of the table's",
                    v.name
                ));
            }
            if !names.insert(v.name.as_str()) {
                out.push(format!("{}: the name is repeated", v.name));
            }
            match v.start {
                None if v.settable() => out.push(format!("{} needs a start value", v.name)),
                Some(s) if !s.is_of(v.ty) => out.push(format!(
                    "{}: start value {s:?} is not {}",
                    v.name,
                    v.ty.describe()
                )),
                _ => {}
            }
        }
        let mut types = std::collections::HashSet::new();
        for u in self.units {
            if !types.insert(u.type_name) {
                out.push(format!("declared type `{}` is repeated", u.type_name));
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const UNITS: &[UnitDef] = &[
        UnitDef {
            name: "s",
            type_name: "Time",
            quantity: "Time",
            base: [0, 0, 1, 0, 0],
            display: &[],
        },
        UnitDef {
            name: "m",
            type_name: "Time",
            quantity: "Length",
            base: [0, 1, 0, 0, 0],
            display: &[],
        },
    ];

    #[test]
    fn value_references_are_row_indices_and_starts_come_from_the_model() {
        let rows = vec![
            independent("time", 0).unit("s"),
            param("tau", 1).unit("s").range(1e-3, 10.0),
            input("u", 2),
            output("y", 3).unit("m"),
            param("n", 4).integer().start(Value::Integer(7)),
        ];
        let t = VariableTable::new(UNITS, rows, |a| Value::Real(a as f64));
        let vrs: Vec<u32> = t.variables().iter().map(|v| v.vr).collect();
        assert_eq!(vrs, [0, 1, 2, 3, 4]);
        assert_eq!(t.by_name("tau").unwrap().start, Some(Value::Real(1.0)));
        assert_eq!(t.by_name("u").unwrap().start, Some(Value::Real(2.0)));
        assert_eq!(t.by_name("y").unwrap().start, None, "outputs have none");
        assert_eq!(t.by_name("time").unwrap().start, None);
        assert_eq!(t.by_name("n").unwrap().start, Some(Value::Integer(7)));
        let tau = t.get(1).unwrap();
        assert_eq!(
            (tau.min, tau.max, tau.variability),
            (Some(1e-3), Some(10.0), Variability::Fixed)
        );
        assert_eq!(t.used_units().len(), 2);
    }

    #[test]
    fn problems_name_unknown_units_repeated_names_and_wrong_start_types() {
        let rows = vec![
            param("a", 0).unit("kg"),
            param("a", 1).boolean(),
            param("b", 2).integer().start(Value::Real(1.0)),
        ];
        let t = VariableTable::new(UNITS, rows, |_| Value::Boolean(true));
        let p = t.problems().join("\n");
        assert!(p.contains("a: unit `kg`"), "{p}");
        assert!(p.contains("a: the name is repeated"), "{p}");
        assert!(
            p.contains("a: start value Boolean(true) is not Real/Float64"),
            "{p}"
        );
        assert!(
            p.contains("b: start value Real(1.0) is not Integer/Int32"),
            "{p}"
        );
        assert!(p.contains("declared type `Time` is repeated"), "{p}");
    }

    #[test]
    fn a_real_parameter_or_input_without_min_and_max_is_a_problem() {
        let rows = vec![
            param("tau", 0).unit("s").range(1e-3, 10.0),
            param("open", 1).unit("s").min(0.0),
            input("u", 2),
            input("w", 3).range(0.0, f64::INFINITY),
            output("y", 4),
            param("n", 5).integer().start(Value::Integer(1)),
            param("b", 6).boolean().start(Value::Boolean(true)),
        ];
        let t = VariableTable::new(UNITS, rows, |a| Value::Real(a as f64));
        let p: Vec<String> = t
            .problems()
            .into_iter()
            .filter(|p| p.contains("min and max"))
            .collect();
        assert_eq!(p.len(), 3, "{p:?}");
        assert_eq!(
            p[0],
            "open: a real parameter needs a declared min and max (got min Some(0.0), max None)"
        );
        assert!(p[1].starts_with("u: a real input needs"), "{p:?}");
        assert!(p[2].starts_with("w: a real input needs"), "{p:?}");
    }

    #[test]
    fn models_names_find_their_variable_and_repeats_are_problems() {
        let rows = vec![
            param("bundle.l0", 0).unit("m").models("bundle.geometry.l0"),
            param("gain", 1).models_as("gains[0]", "level[1].gain"),
            input("chord_input", 2)
                .unit("m")
                .models("chords[0]")
                .when_derived("chord (derived)"),
        ];
        let t = VariableTable::new(UNITS, rows, |a| Value::Real(a as f64));
        let shown = |path: &str, derived: bool| t.fmi_name(path, derived).map(|(_, s)| s);
        assert_eq!(
            shown("bundle.geometry.l0", true).as_deref(),
            Some("bundle.l0")
        );
        assert_eq!(shown("gains[0]", false).as_deref(), Some("level[1].gain"));
        assert_eq!(shown("chords[0]", false).as_deref(), Some("chord_input"));
        assert_eq!(shown("chords[0]", true).as_deref(), Some("chord (derived)"));
        assert_eq!(shown("elsewhere", false), None);
        assert_eq!(t.fmi_name("chords[0]", false).unwrap().0.vr, 2);
        let twice = vec![param("a", 0).models("x"), param("b", 1).models("x")];
        let t = VariableTable::new(UNITS, twice, |_| Value::Real(0.0));
        assert!(
            t.problems()
                .iter()
                .any(|p| p == "b: the models' name `x` is repeated"),
            "{:?}",
            t.problems()
        );
    }
}
