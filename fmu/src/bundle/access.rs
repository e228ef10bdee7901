//! The bundle's access keys: how each variable of its table reaches the model's data
//! (a parameter field of [`FmuParams`], a per-level gain, a held input, an output of the
//! `System`).

use crate::bundle::params::FmuParams;
pub use crate::bundle::params::level_gains::Gain;
use crate::variables::Field;

/// An input.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Input {
    /// Measured angle.
    Angle,
    /// Measured angular rate.
    Rate,
    /// External reference angle.
    ReferenceAngle,
    /// External reference rate.
    ReferenceRate,
    /// Chord of fiber `i` (0-based).
    Chord(usize),
    /// Chord rate of fiber `i`.
    ChordRate(usize),
    /// Valve command of unit `u` (0-based) from an external controller.
    ValveCommand(usize),
    /// Recruitment level from an external controller (an integer).
    Level,
}

/// An output.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Output {
    /// Arm angle.
    Angle,
    /// Arm rate.
    Rate,
    /// Reference angle.
    ReferenceAngle,
    /// Reference rate.
    ReferenceRate,
    /// Recruitment level.
    Level,
    /// Number of shifts.
    Shifts,
    /// Fiber tension.
    Tension(usize),
    /// Fiber own length.
    OwnLength(usize),
    /// Fiber chord.
    Chord(usize),
    /// Fiber slack flag.
    Slack(usize),
    /// Unit pressure.
    Pressure(usize),
    /// Unit valve command.
    Command(usize),
    /// Unit spool position.
    Spool(usize),
    /// Unit flow.
    UnitFlow(usize),
    /// Total tension.
    TotalTension,
    /// Supply pressure.
    SupplyPressure,
    /// Supply flow.
    SupplyFlow,
    /// Fluid power.
    FluidPower,
    /// Mechanical power.
    MechanicalPower,
    /// Positive work.
    PositiveWork,
    /// Supply energy.
    SupplyEnergy,
    /// Total efficiency since the start (Eq 2.16).
    Efficiency,
    /// Throttling loss.
    ThrottlingLoss,
    /// The part of the throttling loss over the unit lines' relief valves.
    UnitReliefLoss,
    /// Transduction loss.
    TransductionLoss,
    /// Stored energy.
    StoredEnergy,
    /// Controller command.
    ControlCommand,
    /// Feedforward part.
    ControlFeedforward,
    /// Pressure reference.
    PressureReference,
    /// Tracking error.
    ControlError,
}

/// How a variable is read and written: the bundle's access key in the variable table.
#[derive(Clone, Copy, Debug)]
pub enum Access {
    /// The independent variable.
    Time,
    /// A parameter field; `tunable` ones are applied to a running system.
    Param(Field<FmuParams>),
    /// A per-level gain (level index 0-based).
    LevelGain(Gain, usize),
    /// An input.
    In(Input),
    /// An output.
    Out(Output),
}
