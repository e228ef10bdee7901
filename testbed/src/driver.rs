//! What drives the fibers: a [`MuscleDriver`] turns the plant's measurements (elbow angle
//! and rate, each fiber's chord length and rate) into each fiber's tension, own length and
//! slack flag, once per step. The FMU importer implements it for the
//! `HydraulicMuscleBundle` archive; [`ConstantTension`] implements it for physics checks.

use crate::error::{Result, TestbedError};

/// Measurements handed to a driver each step.
#[derive(Clone, Copy, Debug)]
pub struct DriverInputs<'a> {
    /// Time at the start of the step, s.
    pub time: f64,
    /// Step, s.
    pub dt: f64,
    /// Elbow angle, rad.
    pub joint_angle: f64,
    /// Elbow rate, rad/s.
    pub joint_rate: f64,
    /// Chord length of each fiber, m.
    pub chords: &'a [f64],
    /// Chord rate of each fiber, m/s.
    pub chord_rates: &'a [f64],
}

/// One fiber's driver output.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FiberOutput {
    /// Tension, N (negative: the slack fiber pushes, post-buckling).
    pub tension: f64,
    /// Own (arc) length of the fiber, m: equal to the chord when taut, longer when slack.
    pub own_length: f64,
    /// The fiber is slack (own length exceeds its chord): it buckles and pulls nothing.
    pub slack: bool,
}

/// A source of fiber tensions, stepped with the physics.
pub trait MuscleDriver {
    /// Number of fibers this driver drives.
    fn fiber_count(&self) -> usize;
    /// Advances the driver over `inputs.dt` and writes each fiber's output into `out`
    /// (`out.len() == fiber_count()`).
    fn step(&mut self, inputs: &DriverInputs<'_>, out: &mut [FiberOutput]) -> Result<()>;
    /// Names (with units) of extra signals the driver can report (reference, recruitment
    /// level, supply pressure and flow, ...); none by default.
    fn channels(&self) -> Vec<String> {
        Vec::new()
    }
    /// Current values of [`MuscleDriver::channels`], in that order.
    fn read_channels(&mut self, _out: &mut [f64]) -> Result<()> {
        Ok(())
    }
}

/// Constant per-fiber tensions: a fiber with a positive tension is taut (its own length is
/// its chord); a fiber with zero tension is an unpressurised fiber at its rest length l0,
/// slack wherever its chord is shorter than l0.
#[derive(Clone, Debug, PartialEq)]
pub struct ConstantTension {
    tensions: Vec<f64>,
    rest_length: f64,
}

impl ConstantTension {
    /// Per-fiber tensions (N, finite, >= 0) and the fibers' rest length l0 (m).
    pub fn new(tensions: Vec<f64>, rest_length: f64) -> Result<Self> {
        for (i, &t) in tensions.iter().enumerate() {
            if !(t.is_finite() && t >= 0.0) {
                return Err(TestbedError::invalid(
                    format!("tension[{i}]"),
                    t,
                    "must be finite and >= 0 N",
                ));
            }
        }
        crate::error::positive("rest_length", rest_length)?;
        Ok(Self {
            tensions,
            rest_length,
        })
    }

    /// A bundle tension `total` N shared equally by the fibers of the first `active_units`
    /// motor units (`fibers_per_unit` fibers each) out of `fiber_count`; the others are slack.
    pub fn recruited(
        total: f64,
        fiber_count: usize,
        fibers_per_unit: usize,
        active_units: usize,
        rest_length: f64,
    ) -> Result<Self> {
        let active = (active_units * fibers_per_unit).min(fiber_count);
        if active == 0 && total > 0.0 {
            return Err(TestbedError::invalid(
                "active_units",
                active_units,
                "a positive tension needs at least one active unit",
            ));
        }
        let each = if active > 0 {
            total / active as f64
        } else {
            0.0
        };
        Self::new(
            (0..fiber_count)
                .map(|i| if i < active { each } else { 0.0 })
                .collect(),
            rest_length,
        )
    }

    /// Sum of the tensions, N.
    pub fn total(&self) -> f64 {
        self.tensions.iter().sum()
    }
}

impl MuscleDriver for ConstantTension {
    fn fiber_count(&self) -> usize {
        self.tensions.len()
    }

    fn step(&mut self, inputs: &DriverInputs<'_>, out: &mut [FiberOutput]) -> Result<()> {
        if inputs.chords.len() != self.tensions.len() || out.len() != self.tensions.len() {
            return Err(TestbedError::invalid(
                "chords",
                inputs.chords.len(),
                format!("need {} fibers", self.tensions.len()),
            ));
        }
        for ((o, &t), &c) in out.iter_mut().zip(&self.tensions).zip(inputs.chords) {
            *o = if t > 0.0 {
                FiberOutput {
                    tension: t,
                    own_length: c,
                    slack: false,
                }
            } else {
                FiberOutput {
                    tension: 0.0,
                    own_length: self.rest_length,
                    slack: self.rest_length > c,
                }
            };
        }
        Ok(())
    }
}
