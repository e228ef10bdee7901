//! The bundle's access keys: how each variable of its table reaches the model's data
//! (a parameter field of [`FmuParams`], a per-level gain, a held input, an output of the
//! `System`).

use crate::bundle::params::FmuParams;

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
}

/// How a variable is read and written: the bundle's access key in the variable table.
#[derive(Clone, Copy, Debug)]
pub enum Access {
    /// The independent variable.
    Time,
    /// A real parameter; `tunable` ones are applied to a running system.
    Real(fn(&FmuParams) -> f64, fn(&mut FmuParams, f64)),
    /// An integer parameter.
    Int(fn(&FmuParams) -> i32, fn(&mut FmuParams, i32)),
    /// A boolean parameter.
    Bool(fn(&FmuParams) -> bool, fn(&mut FmuParams, bool)),
    /// A per-level gain (level index 0-based).
    LevelGain(Gain, usize),
    /// An input.
    In(Input),
    /// An output.
    Out(Output),
}

impl Gain {
    /// The gain at recruitment level `i` (0-based).
    pub fn of(self, p: &FmuParams, i: usize) -> f64 {
        match self {
            Gain::PiKp => p.pi_kp[i],
            Gain::PiKi => p.pi_ki[i],
            Gain::OuterKp => p.outer_kp[i],
            Gain::OuterKi => p.outer_ki[i],
            Gain::Inner => p.inner[i],
        }
    }

    /// The gain at recruitment level `i` (0-based), to write.
    pub fn of_mut(self, p: &mut FmuParams, i: usize) -> &mut f64 {
        match self {
            Gain::PiKp => &mut p.pi_kp[i],
            Gain::PiKi => &mut p.pi_ki[i],
            Gain::OuterKp => &mut p.outer_kp[i],
            Gain::OuterKi => &mut p.outer_ki[i],
            Gain::Inner => &mut p.inner[i],
        }
    }
}
