//! The models' names in the FMU's: an error from `hydromuscle_models` names the value by
//! its path in the models' parameter structs (`bundle.geometry.l0`,
//! `bundle.supply.model.droop`, `chords[3]`); the importer set FMI variables. [`fmu_error`]
//! rewrites the name of an error into the variable the user set, so that a message names
//! what to change. The renames are the variable table's: each row names the models'
//! value it stands for (`.models("bundle.geometry.l0")`, `bundle/params/`), so there is
//! no list of names to keep here.

use hydromuscle_models::error::ModelError;

use crate::bundle::HydraulicMuscleBundle;
use crate::model::FmuModel;

/// The FMI variable for a name in a models error (the name itself where no row stands
/// for it); `chords_are_inputs`: whether the fibers' chords are the inputs (external
/// plant with external chords) or derived from the arm angle by Eq 3.2.
pub fn fmu_name(name: &str, chords_are_inputs: bool) -> String {
    HydraulicMuscleBundle::table()
        .fmi_name(name, !chords_are_inputs)
        .map_or_else(|| name.to_string(), |(_, shown)| shown)
}

/// `e` with its name in the FMU's words (see [`fmu_name`]).
pub fn fmu_error(e: ModelError, chords_are_inputs: bool) -> ModelError {
    renamed(e, |name| fmu_name(&name, chords_are_inputs))
}

/// `e` with the name of the value it is about rewritten by `map`.
pub fn renamed(e: ModelError, map: impl Fn(String) -> String) -> ModelError {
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

    /// The renames the hand-kept table had, now made from the rows.
    #[test]
    fn the_rows_give_every_rename_the_hand_kept_table_had() {
        for (from, to) in [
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
        ] {
            assert_eq!(fmu_name(from, true), to, "{from}");
        }
        for (from, to) in [
            (
                "bundle.force.contraction.kappa_eps.a",
                "force.contraction.kappa_eps_a",
            ),
            ("bundle.force.extension.kappa_f", "force.extension.kappa_f"),
            (
                "recruitment.downshift[0]",
                "recruitment.post_downshift_fraction (between levels 1 and 2)",
            ),
            (
                "recruitment.downshift",
                "recruitment.post_downshift_fraction",
            ),
            ("controller.gains[0]", "controller.level[1].pi"),
            ("controller.inner[5]", "controller.level[6].inner.kp"),
            ("chord_rates[11]", "fiber[12].chord_rate_input"),
            ("not.a.models.name", "not.a.models.name"),
        ] {
            assert_eq!(fmu_name(from, true), to, "{from}");
        }
        assert_eq!(
            fmu_name("chord_rates[1]", false),
            "fiber[2].chord_rate (from the arm angle by Eq 3.2 with bundle.l0, arm.lever_arm, arm.theta0)"
        );
    }
}
