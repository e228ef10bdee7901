//! The rows of the bundle's variable table, in value-reference order: the independent
//! `time`, the parameters (`params`: one file per group), the inputs and the outputs.
//! Start values are the fresh model's (see `VariableTable::new`).
//!
//! Array sizes are fixed by the table: up to [`MAX_UNITS`] motor units and
//! [`MAX_FIBERS`] fibers (`bundle.units` x `bundle.fibers_per_unit` <= 12, structural
//! parameters). Variables of fibers and units beyond the configured count read 0
//! (`slack` false) and their inputs are ignored. Indices in names are 1-based: fiber `k`
//! belongs to unit `(k - 1) / fibers_per_unit + 1`.

use crate::bundle::access::{Input, Output};
use crate::bundle::config::{MAX_FIBERS, MAX_UNITS};
use crate::bundle::params;
use crate::bundle::params::Access;
use crate::variables::{Variable, independent, input, output};
use hydromuscle_models::control::VALVE_COMMAND_LIMIT;

/// How a chord (or chord rate) the model derives from the arm angle is derived, for the
/// name an error gives it: by Eq 3.2 from the parameters that stand for the models'
/// `bundle.geometry.l0`, `arm.lever_arm` and `arm.theta0`.
fn derived() -> String {
    let rows = params::rows();
    let name = |path: &str| {
        rows.iter()
            .find(|r| r.models.iter().any(|m| m.path == path))
            .map(|r| r.name.clone())
            .unwrap_or_else(|| panic!("no parameter stands for the models' {path}"))
    };
    format!(
        " (from the arm angle by Eq 3.2 with {}, {}, {})",
        name("bundle.geometry.l0"),
        name("arm.lever_arm"),
        name("arm.theta0")
    )
}

/// The outputs the compact reference results show.
pub const REFERENCE_OUTPUTS: &[&str] = &[
    "arm.angle",
    "reference.angle",
    "recruitment.level",
    "bundle.tension",
    "unit[1].pressure",
    "unit[2].pressure",
    "unit[3].pressure",
    "supply.rail_pressure",
    "power.fluid",
    "energy.positive_work",
];

/// Every row of the table.
pub fn rows() -> Vec<Variable<Access>> {
    let mut v = vec![
        independent("time", Access::Time)
            .unit("s")
            .description("Simulation time"),
    ];
    v.extend(params::rows());
    v.extend(inputs());
    v.extend(outputs());
    v
}

/// The inputs: the external plant's, the external reference, the external controller's.
fn inputs() -> Vec<Variable<Access>> {
    let derived = derived();
    let mut v = Vec::new();
    v.extend([
        input("angle", Access::In(Input::Angle))
            .unit("rad")
            .range(-std::f64::consts::PI, std::f64::consts::PI)
            .description("Measured arm angle (external plant)"),
        input("angular_rate", Access::In(Input::Rate))
            .unit("rad/s")
            .range(-1e3, 1e3)
            .description("Measured arm angular rate (external plant)"),
        input("reference_angle", Access::In(Input::ReferenceAngle))
            .unit("rad")
            .range(-std::f64::consts::PI, std::f64::consts::PI)
            .description("Desired angle (reference.mode = 0)"),
        input("reference_rate", Access::In(Input::ReferenceRate))
            .unit("rad/s")
            .range(-1e3, 1e3)
            .description("Desired angular rate (reference.mode = 0)"),
    ]);
    for i in 0..MAX_FIBERS {
        let k = i + 1;
        v.push(
            input(format!("fiber[{k}].chord_input"), Access::In(Input::Chord(i)))
                .unit("m")
                .min(1e-6)
                .max(4.0)
                .models(format!("chords[{i}]"))
                .when_derived(format!("fiber[{k}].chord{derived}"))
                .description(format!("Chord of fiber {k}: distance between its attachment points (external plant with plant.external_chords)")),
        );
        v.push(
            input(
                format!("fiber[{k}].chord_rate_input"),
                Access::In(Input::ChordRate(i)),
            )
            .unit("m/s")
            .range(-100.0, 100.0)
            .models(format!("chord_rates[{i}]"))
            .when_derived(format!("fiber[{k}].chord_rate{derived}"))
            .description(format!("Rate of change of the chord of fiber {k}")),
        );
    }
    for u in 0..MAX_UNITS {
        let k = u + 1;
        v.push(
            input(format!("unit[{k}].valve_command_input"), Access::In(Input::ValveCommand(u)))
                .unit("V")
                .range(-VALVE_COMMAND_LIMIT, VALVE_COMMAND_LIMIT)
                .models(format!("valve_commands[{u}]"))
                .description(format!("Valve command of unit {k} from an external controller (controller.mode = 3), held over the step; -5 V vents (Table 2.1)")),
        );
    }
    v.push(
        input("recruitment.level_input", Access::In(Input::Level))
            .discrete()
            .integer()
            .range(1.0, MAX_UNITS as f64)
            .models("recruitment_level")
            .description("Recruitment level from an external controller (controller.mode = 3 with recruitment.external_level), reported as recruitment.level"),
    );
    v
}

fn out(name: impl Into<String>, o: Output) -> Variable<Access> {
    output(name, Access::Out(o))
}

/// The outputs: the motion and recruitment, each fiber's, each unit's, and the totals.
fn outputs() -> Vec<Variable<Access>> {
    let mut v = Vec::new();
    v.extend([
        out("arm.angle", Output::Angle)
            .unit("rad")
            .description("Arm angle (built-in arm) or the measured angle input"),
        out("arm.angular_rate", Output::Rate)
            .unit("rad/s")
            .description("Arm angular rate"),
        out("reference.angle", Output::ReferenceAngle)
            .unit("rad")
            .description("Desired angle at the latest controller sample"),
        out("reference.rate", Output::ReferenceRate)
            .unit("rad/s")
            .description("Desired rate at the latest controller sample"),
        out("recruitment.level", Output::Level)
            .discrete()
            .integer()
            .description("Recruitment level: number of active motor units (sec 2.5.4)"),
        out("recruitment.shift_count", Output::Shifts)
            .discrete()
            .integer()
            .description("Number of recruitment shifts so far"),
    ]);
    v.extend(fiber_and_unit_outputs());
    v.extend(totals());
    v
}

/// Each fiber's and each unit's outputs.
fn fiber_and_unit_outputs() -> Vec<Variable<Access>> {
    let mut v = Vec::new();
    for i in 0..MAX_FIBERS {
        let k = i + 1;
        v.extend([
            out(format!("fiber[{k}].tension"), Output::Tension(i))
                .unit("N")
                .description(format!(
                    "Tension of fiber {k} (Eq 2.13-2.14); while slack (buckled) the post-buckling pushing force, <= 0 (-fiber.post_buckling_force)"
                )),
            out(format!("fiber[{k}].own_length"), Output::OwnLength(i))
                .unit("m")
                .description(format!(
                    "Own (arc) length of fiber {k}: longer than its chord while slack"
                )),
            out(format!("fiber[{k}].chord"), Output::Chord(i))
                .unit("m")
                .description(format!("Chord of fiber {k} used by the model")),
            out(format!("fiber[{k}].slack"), Output::Slack(i))
                .discrete()
                .boolean()
                .description(format!("Fiber {k} is slack (buckled, no tension)")),
        ]);
    }
    for u in 0..MAX_UNITS {
        let k = u + 1;
        v.extend([
            out(format!("unit[{k}].pressure"), Output::Pressure(u))
                .unit("Pa")
                .description(format!("Gauge pressure of motor unit {k}")),
            out(format!("unit[{k}].valve_command"), Output::Command(u))
                .unit("V")
                .description(format!(
                    "Valve command of unit {k} (held since the latest sample; -5 V vents)"
                )),
            out(format!("unit[{k}].spool_position"), Output::Spool(u))
                .unit("V")
                .description(format!(
                    "Spool position of the valve of unit {k}, V equivalent"
                )),
            out(format!("unit[{k}].flow"), Output::UnitFlow(u))
                .unit("m3/s")
                .description(format!("Flow into unit {k}")),
        ]);
    }
    v
}

/// The bundle's totals: tension, supply, powers, energies, the controller's signals.
fn totals() -> Vec<Variable<Access>> {
    let mut v = Vec::new();
    v.extend([
        out("bundle.tension", Output::TotalTension)
            .unit("N")
            .description("Total tension of the bundle"),
        out("supply.rail_pressure", Output::SupplyPressure)
            .unit("Pa")
            .description("Supply rail pressure"),
        out("supply.flow", Output::SupplyFlow)
            .unit("m3/s")
            .description("Flow from the supply rail"),
        out("power.fluid", Output::FluidPower)
            .unit("W")
            .description("Fluid power from the rail P_S Q_S"),
        out("power.mechanical", Output::MechanicalPower)
            .unit("W")
            .description("Mechanical power of the bundle on its load"),
        out("energy.positive_work", Output::PositiveWork)
            .unit("J")
            .description("Positive mechanical work since the start (Eq 2.19)"),
        out("energy.supply", Output::SupplyEnergy)
            .unit("J")
            .description("Fluid energy from the supply rail since the start (Eq 2.20)"),
        out("efficiency.total", Output::Efficiency)
            .unit("1")
            .description("Total efficiency since the start, Eq 2.16 without the factor 100: energy.positive_work / energy.supply (0 before any supply energy); for a window (e.g. whole lift cycles after the start-up ramp) divide the two accumulators' increments over it"),
        out("energy.throttling_loss", Output::ThrottlingLoss)
            .unit("J")
            .description("Throttling loss in the valve orifices since the start"),
        out("energy.unit_relief_loss", Output::UnitReliefLoss)
            .unit("J")
            .description("Part of energy.throttling_loss over the unit lines' relief valves since the start (0 while no unit reached valve.relief_pressure, and with no relief valves)"),
        out("energy.transduction_loss", Output::TransductionLoss)
            .unit("J")
            .description("Muscle transduction loss (friction, bladder) since the start"),
        out("energy.stored", Output::StoredEnergy)
            .unit("J")
            .description("Energy stored now in fluid compression and hose walls"),
        out("control.command", Output::ControlCommand)
            .unit("V")
            .description("Controller output (saturated at +-10 V)"),
        out("control.feedforward", Output::ControlFeedforward)
            .unit("V")
            .description("Feedforward part u_ff = Q_m / K_q0 (Eq 3.7)"),
        out("control.pressure_reference", Output::PressureReference)
            .unit("Pa")
            .description("Pressure reference of the cascade (mode 2)"),
        out("control.error", Output::ControlError)
            .unit("rad")
            .description("Angle tracking error at the latest sample"),
    ]);
    v
}
