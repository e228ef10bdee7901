//! The rows of the bundle's variable table, in value-reference order: the independent
//! `time`, the parameters (`params`: one file per group), the inputs and the outputs.
//! Start values are the fresh model's (see `VariableTable::new`).
//!
//! Array sizes are fixed by the table: up to [`MAX_UNITS`] motor units and
//! [`MAX_FIBERS`] fibers (`bundle.units` x `bundle.fibers_per_unit` <= 12, structural
//! parameters). Variables of fibers and units beyond the configured count read 0
//! (`slack` false) and their inputs are ignored. Indices in names are 1-based: fiber `k`
//! belongs to unit `(k - 1) / fibers_per_unit + 1`.

use crate::bundle::access::{Input, Metric, Output};
use crate::bundle::config::{MAX_FIBERS, MAX_UNITS};
use crate::bundle::params;
use crate::bundle::params::Access;
use crate::model::MAX_TIME;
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
    v.extend(params::metrics::rows());
    v.extend(metric_outputs());
    v
}

/// Largest count an integer output holds.
const MAX_COUNT: f64 = i32::MAX as f64;
/// Bound of the energies over a window, J (far above any run's: about 1 kJ per 28 s lift).
const MAX_ENERGY: f64 = 1e12;

/// The metrics over the `metrics.*` window (0 without a window), for design studies
/// that read a few values at the end of a run instead of sampling every step.
fn metric_outputs() -> Vec<Variable<Access>> {
    let m = |name: &str, x: Metric| out(format!("metrics.{name}"), Output::Metric(x));
    let count = |name: &str, x: Metric| m(name, x).discrete().integer().range(0.0, MAX_COUNT);
    vec![
        count("samples", Metric::Samples)
            .description("Samples in the metrics' window so far (one after every controller period)"),
        m("positive_work", Metric::PositiveWork)
            .unit("J")
            .range(0.0, MAX_ENERGY)
            .description("Positive mechanical work over the window (Eq 2.19): energy.positive_work at its last sample minus at the last sample before it"),
        m("supply_energy", Metric::SupplyEnergy)
            .unit("J")
            .range(0.0, MAX_ENERGY)
            .description("Fluid energy from the supply rail over the window (Eq 2.20); total efficiency Eq 2.16 / 100 = metrics.positive_work / metrics.supply_energy"),
        m("rms_error", Metric::RmsError)
            .unit("rad")
            .range(0.0, 1e3)
            .description("RMS of reference.angle - arm.angle over the window's samples, sqrt(sum e^2 dt / sum dt)"),
        count("shifts", Metric::Shifts)
            .description("Recruitment shifts (up and down) in the window"),
        m("peak_unit_pressure", Metric::PeakPressure)
            .unit("Pa")
            .range(-1.01325e5, 1e9)
            .description("Highest gauge pressure of any motor unit at the window's samples"),
        m("upshift_lag", Metric::UpshiftLag)
            .unit("s")
            .range(0.0, MAX_TIME)
            .description("Mean time from an upshift in the window until every fiber of each newly recruited unit is taut (sec 2.6.1: a unit needs to fill up with oil before it contributes); 0 while metrics.upshifts is 0"),
        count("upshifts", Metric::Upshifts)
            .description("Upshifted units of the window that became taut (the count metrics.upshift_lag averages over)"),
        count("unfinished_upshifts", Metric::UnfinishedUpshifts)
            .description("Upshifted units of the window derecruited before they became taut"),
        m("settle_time", Metric::SettleTime)
            .unit("s")
            .range(-1.0, MAX_TIME)
            .description("Sine reference: time after the start-up ramp until the angle stays within 5 % of the sine's peak-to-peak of its last cycle's path; smooth step: Table 3.2's 5 % settling time from the 50 % crossing of the reference; from every sample up to now (the run's end, at most the window's); -1 where not defined (other references, a sine shorter than two cycles after the ramp, a step not settled)"),
    ]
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
