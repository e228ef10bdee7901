//! The arm's access keys and the rows of its variable table, in value-reference order:
//! `time`, the parameters (the bundle archive's `arm.*` rows themselves, plus friction,
//! the upper stop and the fiber count), the inputs (bundle
//! tension, per-fiber tensions) and the outputs.

use crate::arm::params::ArmFmuParams;
use crate::bundle::config::MAX_FIBERS;
use crate::bundle::params::arm;
use crate::variables::{Field, Variable, independent, input, output, param};

/// An input of the arm.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArmInput {
    /// The bundle's total tension, N.
    Tension,
    /// Tension of fiber `i` (0-based), N.
    FiberTension(usize),
}

/// An output of the arm.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArmOutput {
    /// Arm angle, rad.
    Angle,
    /// Angular rate, rad/s.
    Rate,
    /// Bundle stroke `x` (Eq 3.2), m.
    Stroke,
    /// Stroke rate, m/s.
    StrokeRate,
    /// Chord of fiber `i`, m.
    Chord(usize),
    /// Chord rate of fiber `i`, m/s.
    ChordRate(usize),
    /// The tension acting on the arm, N.
    Tension,
    /// Tendon torque about the elbow, N m.
    TendonTorque,
    /// Gravity torque of the load, N m.
    GravityTorque,
    /// Holding tension `m g L / R`, N.
    HoldingTension,
    /// Mechanical power of the bundle on the arm over the latest step, W.
    MechanicalPower,
    /// Positive mechanical work (Eq 2.19), J.
    PositiveWork,
    /// Work of the tendon on the arm, J.
    TendonWork,
    /// Energy dissipated in friction and stop dampers, J.
    Dissipated,
    /// Kinetic + potential + stop spring energy, J.
    MechanicalEnergy,
}

/// How a variable of the arm is read and written.
#[derive(Clone, Copy, Debug)]
pub enum ArmAccess {
    /// The independent variable.
    Time,
    /// A parameter field.
    Param(Field<ArmFmuParams>),
    /// An input.
    In(ArmInput),
    /// An output.
    Out(ArmOutput),
}

macro_rules! rp {
    ($field:ident) => {
        ArmAccess::Param(Field::Real(|p| p.$field, |p, x| p.$field = x))
    };
}

/// Every row of the arm's table.
pub fn rows() -> Vec<Variable<ArmAccess>> {
    let mut v = vec![
        independent("time", ArmAccess::Time)
            .unit("s")
            .description("Simulation time"),
    ];
    // The arm parameters the bundle archive has (its built-in arm): the same rows.
    v.extend(
        arm::rows::<ArmFmuParams>()
            .into_iter()
            .map(|r| r.map_access(ArmAccess::Param)),
    );
    v.extend([
        param("arm.viscous_damping", rp!(viscous_damping))
            .fixed()
            .unit("N.m.s/rad")
            .min(0.0)
            .max(100.0)
            .description("Viscous joint damping (estimated: ball-bearing elbow)"),
        param("arm.coulomb_friction", rp!(coulomb_friction))
            .fixed()
            .unit("N.m")
            .min(0.0)
            .max(1e3)
            .description("Coulomb joint friction torque (estimated: bearing and encoder)"),
        param("arm.upper_stop", rp!(upper_stop))
            .fixed()
            .unit("rad")
            .range(-1.57, 1.57)
            .description("Upper hard stop (estimated: 30 deg, above the +5 deg operating limit of sec 2.6.1)"),
        param("bundle.l0", rp!(l0))
            .fixed()
            .unit("m")
            .range(1e-3, 2.0)
            .description("Full (active) fiber length l0: each chord is l0 - x (sec 2.2.1: 17.78 cm)"),
        param("bundle.fibers", ArmAccess::Param(Field::Int(|p| p.fibers, |p, x| p.fibers = x)))
            .fixed()
            .integer()
            .range(1.0, MAX_FIBERS as f64)
            .description("Number of fibers whose chords are output (and whose tensions are summed with tension.per_fiber)"),
        param("tension.per_fiber", ArmAccess::Param(Field::Bool(|p| p.per_fiber, |p, x| p.per_fiber = x)))
            .fixed()
            .boolean()
            .description("true: the arm is pulled by the sum of the fiber[k].tension inputs; false: by the bundle.tension input"),
        input("bundle.tension", ArmAccess::In(ArmInput::Tension))
            .unit("N")
            .range(-1e7, 1e7)
            .description("Total tension of the bundle, held over the step (the HydraulicMuscleBundle output bundle.tension)"),
    ]);
    for i in 0..MAX_FIBERS {
        let k = i + 1;
        v.push(
            input(
                format!("fiber[{k}].tension"),
                ArmAccess::In(ArmInput::FiberTension(i)),
            )
            .unit("N")
            .range(-1e7, 1e7)
            .description(format!(
                "Tension of fiber {k} (used with tension.per_fiber)"
            )),
        );
    }
    v.extend(outputs());
    v
}

fn out(name: impl Into<String>, o: ArmOutput) -> Variable<ArmAccess> {
    output(name, ArmAccess::Out(o))
}

/// The outputs: the motion, each fiber's chord, the tension, torques and energies.
fn outputs() -> Vec<Variable<ArmAccess>> {
    let mut v = Vec::new();
    v.extend([
        out("arm.angle", ArmOutput::Angle)
            .unit("rad")
            .description("Arm angle w.r.t. the horizontal"),
        out("arm.angular_rate", ArmOutput::Rate)
            .unit("rad/s")
            .description("Arm angular rate"),
        out("yoke.stroke", ArmOutput::Stroke)
            .unit("m")
            .description("Bundle stroke x = R (sin theta - sin theta_0) (Eq 3.2)"),
        out("yoke.stroke_rate", ArmOutput::StrokeRate)
            .unit("m/s")
            .description("Stroke rate R cos(theta) theta'"),
    ]);
    for i in 0..MAX_FIBERS {
        let k = i + 1;
        v.push(
            out(format!("fiber[{k}].chord"), ArmOutput::Chord(i))
                .unit("m")
                .description(format!(
                    "Chord of fiber {k}: l0 - x (0 beyond bundle.fibers)"
                )),
        );
        v.push(
            out(format!("fiber[{k}].chord_rate"), ArmOutput::ChordRate(i))
                .unit("m/s")
                .description(format!("Rate of the chord of fiber {k}")),
        );
    }
    v.extend([
        out("arm.tension", ArmOutput::Tension)
            .unit("N")
            .description("Tension acting on the arm (bundle.tension, or the sum of the fiber tensions)"),
        out("arm.tendon_torque", ArmOutput::TendonTorque)
            .unit("N.m")
            .description("Tendon torque about the elbow F R cos theta"),
        out("arm.gravity_torque", ArmOutput::GravityTorque)
            .unit("N.m")
            .description("Gravity torque of the load m g L cos theta (lowers the arm)"),
        out("arm.holding_tension", ArmOutput::HoldingTension)
            .unit("N")
            .description("Tension that holds the load at any angle, m g L / R (578 N at 4.54 kg, sec 3.2)"),
        out("power.mechanical", ArmOutput::MechanicalPower)
            .unit("W")
            .description("Mechanical power of the bundle on the arm over the latest step"),
        out("energy.positive_work", ArmOutput::PositiveWork)
            .unit("J")
            .description("Positive mechanical work since the start (Eq 2.19)"),
        out("energy.tendon_work", ArmOutput::TendonWork)
            .unit("J")
            .description("Work of the tendon on the arm since the start"),
        out("energy.dissipated", ArmOutput::Dissipated)
            .unit("J")
            .description("Energy dissipated in joint friction and the stops' dampers since the start"),
        out("energy.mechanical", ArmOutput::MechanicalEnergy)
            .unit("J")
            .description("Kinetic energy, load potential energy (zero at the horizontal) and stop spring energy"),
    ]);
    v
}
