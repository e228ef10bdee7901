//! The models' names in the FMU's: an error from `hydromuscle_models` names the value by
//! its path in the models' parameter structs (`bundle.geometry.l0`,
//! `bundle.supply.model.droop`, `chords[3]`); the importer set FMI variables
//! (`bundle.l0`, `supply.droop`, `fiber[4].chord_input`). [`fmu_error`] rewrites the
//! name of an error into the variable the user set, so that a message names what to
//! change.

use hydromuscle_models::error::ModelError;

/// Exact renames: models' path, FMI variable.
const EXACT: &[(&str, &str)] = &[
    ("bundle.geometry.r0", "bundle.r0"),
    ("bundle.geometry.l0", "bundle.l0"),
    ("bundle.geometry.alpha0", "bundle.alpha0"),
    (
        "bundle.fiber.activation_pressure",
        "fiber.activation_pressure",
    ),
    (
        "bundle.fiber.post_buckling_force",
        "fiber.post_buckling_force",
    ),
    ("bundle.fluid.liquid_bulk_modulus", "fluid.bulk_modulus"),
    ("bundle.fluid.air_fraction", "fluid.air_fraction"),
    ("bundle.supply.pressure", "supply.pressure"),
    ("bundle.supply.model.droop", "supply.droop"),
    ("bundle.supply.model.rated_flow", "supply.rated_flow"),
    ("bundle.supply.model.pump_flow", "supply.pump_flow"),
    (
        "bundle.supply.model.relief_resistance",
        "supply.relief_resistance",
    ),
    ("bundle.supply.model.margin", "supply.load_sensing_margin"),
    ("bundle.valve.cv", "valve.cv"),
    ("bundle.valve.bandwidth", "valve.bandwidth"),
    ("bundle.valve.leakage", "valve.leakage"),
    ("bundle.valve.relief_pressure", "valve.relief_pressure"),
    ("arm.lower_stop", "arm.theta0"),
    ("control_period", "controller.period"),
    ("reference.offset", "reference.sine.offset"),
    ("reference.amplitude", "reference.sine.amplitude"),
    ("reference.frequency", "reference.sine.frequency"),
    ("reference.phase", "reference.sine.phase"),
    ("reference.center", "reference.step.center"),
    ("reference.step", "reference.step.height"),
    ("reference.time", "reference.step.time"),
    ("reference.rise_time", "reference.step.rise_time"),
    ("reference.angle", "reference.constant"),
    ("reference.from", "arm.initial_angle"),
    ("reference.duration", "reference.startup_ramp"),
    ("recruitment.level", "recruitment.fixed_level"),
    ("recruitment_level", "recruitment.level_input"),
];

/// The FMI variable for a name in a models error; `chords_are_inputs`: whether the
/// fibers' chords are the `fiber[k].chord_input` inputs (external plant with external
/// chords) or derived from the arm angle by Eq 3.2.
pub fn fmu_name(name: &str, chords_are_inputs: bool) -> String {
    if let Some((_, to)) = EXACT.iter().find(|(from, _)| *from == name) {
        return to.to_string();
    }
    // force.<branch>.kappa_f and kappa_eps.{a, b}
    if let Some(rest) = name.strip_prefix("bundle.force.") {
        return format!("force.{}", rest.replace("kappa_eps.", "kappa_eps_"));
    }
    if let Some(rest) = name.strip_prefix("recruitment.upshift") {
        return format!("recruitment.upshift_fraction{}", level_suffix(rest));
    }
    if let Some(rest) = name.strip_prefix("recruitment.downshift") {
        return format!("recruitment.post_downshift_fraction{}", level_suffix(rest));
    }
    for (from, to) in [
        ("controller.gains", "pi"),
        ("controller.outer", "outer"),
        ("controller.inner", "inner.kp"),
    ] {
        if let Some(i) = name.strip_prefix(from).and_then(index) {
            return format!("controller.level[{}].{to}", i + 1);
        }
    }
    if let Some(u) = name.strip_prefix("valve_commands").and_then(index) {
        return format!("unit[{}].valve_command_input", u + 1);
    }
    for (from, input, derived) in [
        ("chords", "chord_input", "chord"),
        ("chord_rates", "chord_rate_input", "chord_rate"),
    ] {
        if let Some(i) = name.strip_prefix(from).and_then(index) {
            return if chords_are_inputs {
                format!("fiber[{}].{input}", i + 1)
            } else {
                format!(
                    "fiber[{}].{derived} (from the arm angle by Eq 3.2 with bundle.l0, arm.lever_arm, arm.theta0)",
                    i + 1
                )
            };
        }
    }
    name.to_string()
}

/// `[k]` of a 0-based index into a 0-based index.
fn index(rest: &str) -> Option<usize> {
    rest.strip_prefix('[')?.strip_suffix(']')?.parse().ok()
}

/// The threshold between levels `k+1` and `k+2` for `[k]`, nothing otherwise.
fn level_suffix(rest: &str) -> String {
    match index(rest) {
        Some(k) => format!(" (between levels {} and {})", k + 1, k + 2),
        None => String::new(),
    }
}

/// `e` with its name in the FMU's words (see [`fmu_name`]).
pub fn fmu_error(e: ModelError, chords_are_inputs: bool) -> ModelError {
    let map = |name: String| fmu_name(&name, chords_are_inputs);
    match e {
        ModelError::NotFinite { name, value } => ModelError::NotFinite {
            name: map(name),
            value,
        },
        ModelError::OutOfRange {
            name,
            value,
            reason,
        } => ModelError::OutOfRange {
            name: map(name),
            value,
            reason,
        },
        ModelError::WrongLength {
            name,
            expected,
            got,
        } => ModelError::WrongLength {
            name: map(name),
            expected,
            got,
        },
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn models_paths_become_the_variables_the_user_set() {
        for (from, to) in [
            ("bundle.geometry.l0", "bundle.l0"),
            ("bundle.supply.model.droop", "supply.droop"),
            (
                "bundle.force.extension.kappa_eps.b",
                "force.extension.kappa_eps_b",
            ),
            (
                "bundle.force.contraction.kappa_f",
                "force.contraction.kappa_f",
            ),
            ("controller.outer[2]", "controller.level[3].outer"),
            ("recruitment.level", "recruitment.fixed_level"),
            ("arm.load_mass", "arm.load_mass"),
        ] {
            assert_eq!(fmu_name(from, true), to);
        }
        assert_eq!(fmu_name("chords[0]", true), "fiber[1].chord_input");
        assert_eq!(
            fmu_name("valve_commands[2]", false),
            "unit[3].valve_command_input"
        );
        assert_eq!(
            fmu_name("recruitment_level", false),
            "recruitment.level_input"
        );
        assert!(fmu_name("chords[0]", false).starts_with("fiber[1].chord (from the arm angle"));
        assert_eq!(
            fmu_name("recruitment.upshift[1]", true),
            "recruitment.upshift_fraction (between levels 2 and 3)"
        );
    }
}
