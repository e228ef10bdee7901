//! The parts of the bundle's access keys that name no parameter: a per-level gain, a
//! held input, an output of the `System` (the key itself, [`crate::bundle::params::Access`],
//! is beside the parameters it reaches).

/// Per-level controller gains.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Gain {
    /// PI proportional gain, V/rad (modes 0, 1).
    PiKp,
    /// PI integral gain, V/(rad s) (modes 0, 1).
    PiKi,
    /// Outer PI proportional gain, Pa/rad (mode 2).
    OuterKp,
    /// Outer PI integral gain, Pa/(rad s) (mode 2).
    OuterKi,
    /// Inner proportional gain, V/Pa (mode 2).
    Inner,
}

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
    /// A metric over the `metrics.*` window.
    Metric(Metric),
}

/// A design study's metric over the `metrics.*` window
/// (`hydromuscle_models::window_metrics`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Metric {
    /// Samples in the window.
    Samples,
    /// Positive mechanical work over the window.
    PositiveWork,
    /// Fluid energy from the rail over the window.
    SupplyEnergy,
    /// RMS tracking error.
    RmsError,
    /// Recruitment shifts.
    Shifts,
    /// Peak unit pressure.
    PeakPressure,
    /// Mean upshift lag.
    UpshiftLag,
    /// Completed upshifts.
    Upshifts,
    /// Unfinished upshifts.
    UnfinishedUpshifts,
    /// Settle time.
    SettleTime,
}
