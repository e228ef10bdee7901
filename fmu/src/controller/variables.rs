//! The controller's access keys and the rows of its variable table, in value-reference
//! order: `time`, the parameters it shares with the bundle archive (the bundle's rows,
//! with `controller.mode` limited to the three laws), the inputs (measured angle,
//! external reference, unit pressures, supply pressure) and the outputs.

use crate::bundle::Access;
use crate::bundle::config::MAX_UNITS;
use crate::bundle::variables as bundle_rows;
use crate::variables::{Causality, Variable, independent, input, output};

/// An input of the controller.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ControllerInput {
    /// Measured arm angle, rad.
    Angle,
    /// External reference angle, rad.
    ReferenceAngle,
    /// External reference rate, rad/s.
    ReferenceRate,
    /// Pressure of unit `u` (0-based), Pa.
    Pressure(usize),
    /// Supply rail pressure, Pa.
    SupplyPressure,
}

/// An output of the controller.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ControllerOutput {
    /// Valve command of unit `u` (0-based), V.
    Command(usize),
    /// Recruitment level.
    Level,
    /// Number of shifts.
    Shifts,
    /// Reference angle at the latest sample.
    ReferenceAngle,
    /// Reference rate at the latest sample.
    ReferenceRate,
    /// Controller output.
    ControlCommand,
    /// Feedforward part.
    Feedforward,
    /// Pressure reference of the cascade.
    PressureReference,
    /// Tracking error.
    Error,
}

/// How a variable of the controller is read and written.
#[derive(Clone, Copy, Debug)]
pub enum ControllerAccess {
    /// The independent variable.
    Time,
    /// A parameter shared with the bundle archive (its access key there).
    Param(Access),
    /// An input.
    In(ControllerInput),
    /// An output.
    Out(ControllerOutput),
}

/// Every row of the controller's table.
pub fn rows() -> Vec<Variable<ControllerAccess>> {
    let mut v = vec![
        independent("time", ControllerAccess::Time)
            .unit("s")
            .description("Simulation time"),
    ];
    for row in bundle_rows::rows() {
        if row.causality != Causality::Parameter || !row.shared {
            continue;
        }
        let mut row = row.map_access(ControllerAccess::Param);
        if row.name == "controller.mode" {
            row = row
                .range(0.0, 2.0)
                .description("0 PI (sec 3.3.1), 1 PI + feedforward (Eq 3.7), 2 cascaded PI-P + feedforward (sec 3.3.3)");
        }
        if row.name == "arm.load_mass" {
            row = row.description("Load mass the chapter 2 lift tuning is chosen for (controller.gain_source = 1) and the chapter 3 tuning is computed with (gain source 2)");
        }
        v.push(row);
    }
    v.extend([
        input("angle", ControllerAccess::In(ControllerInput::Angle))
            .unit("rad")
            .range(-std::f64::consts::PI, std::f64::consts::PI)
            .description("Measured arm angle (the MuscleArm output arm.angle)"),
        input(
            "reference_angle",
            ControllerAccess::In(ControllerInput::ReferenceAngle),
        )
        .unit("rad")
        .range(-std::f64::consts::PI, std::f64::consts::PI)
        .description("Desired angle (reference.mode = 0)"),
        input(
            "reference_rate",
            ControllerAccess::In(ControllerInput::ReferenceRate),
        )
        .unit("rad/s")
        .range(-1e3, 1e3)
        .description("Desired angular rate (reference.mode = 0)"),
    ]);
    for u in 0..MAX_UNITS {
        let k = u + 1;
        v.push(
            input(
                format!("unit[{k}].pressure"),
                ControllerAccess::In(ControllerInput::Pressure(u)),
            )
            .unit("Pa")
            .range(-1e6, 1e9)
            .models(format!("unit_pressures[{u}]"))
            .description(format!(
                "Measured gauge pressure of motor unit {k} (the bundle output of the same name)"
            )),
        );
    }
    v.push(
        input("supply.rail_pressure", ControllerAccess::In(ControllerInput::SupplyPressure))
            .unit("Pa")
            .min(0.0)
            .max(1e9)
            .models("supply_pressure")
            .description("Measured supply rail pressure; the recruitment thresholds are fractions of it (sec 2.5.4); while it is 0 the level is held"),
    );
    fn out(name: impl Into<String>, o: ControllerOutput) -> Variable<ControllerAccess> {
        output(name, ControllerAccess::Out(o))
    }
    for u in 0..MAX_UNITS {
        let k = u + 1;
        v.push(
            out(format!("unit[{k}].valve_command"), ControllerOutput::Command(u))
                .unit("V")
                .description(format!("Valve command of unit {k}, held until the next sample: the controller's voltage while active, -5 V (vent) while inactive (Table 2.1); 0 beyond bundle.units")),
        );
    }
    v.extend([
        out("recruitment.level", ControllerOutput::Level)
            .discrete()
            .integer()
            .description("Recruitment level: number of active motor units (sec 2.5.4)"),
        out("recruitment.shift_count", ControllerOutput::Shifts)
            .discrete()
            .integer()
            .description("Number of recruitment shifts so far"),
        out("reference.angle", ControllerOutput::ReferenceAngle)
            .unit("rad")
            .description("Desired angle at the latest sample"),
        out("reference.rate", ControllerOutput::ReferenceRate)
            .unit("rad/s")
            .description("Desired rate at the latest sample"),
        out("control.command", ControllerOutput::ControlCommand)
            .unit("V")
            .description("Controller output (saturated at +-10 V)"),
        out("control.feedforward", ControllerOutput::Feedforward)
            .unit("V")
            .description("Feedforward part u_ff = Q_m / K_q0 (Eq 3.7)"),
        out(
            "control.pressure_reference",
            ControllerOutput::PressureReference,
        )
        .unit("Pa")
        .description("Pressure reference of the cascade (mode 2)"),
        out("control.error", ControllerOutput::Error)
            .unit("rad")
            .description("Angle tracking error at the latest sample"),
    ]);
    v
}
