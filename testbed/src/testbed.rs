//! The co-simulation loop: the rig and a muscle driver stepped together.

use crate::driver::{DriverInputs, FiberOutput, MuscleDriver};
use crate::error::Result;
use crate::rig::{Chord, Rig};

/// A rig driven by a [`MuscleDriver`], stepped at the rig's dt.
pub struct Testbed<D: MuscleDriver> {
    rig: Rig,
    driver: D,
    time: f64,
    chords: Vec<Chord>,
    lengths: Vec<f64>,
    rates: Vec<f64>,
    tensions: Vec<f64>,
    outputs: Vec<FiberOutput>,
}

impl<D: MuscleDriver> Testbed<D> {
    /// Couples `rig` and `driver` (their fiber counts must agree).
    pub fn new(rig: Rig, driver: D) -> Result<Self> {
        let n = rig.fiber_count();
        if driver.fiber_count() != n {
            return Err(crate::error::TestbedError::invalid(
                "driver fiber count",
                driver.fiber_count(),
                format!("the rig has {n} fibers"),
            ));
        }
        let mut chords = Vec::with_capacity(n);
        rig.chords(&mut chords);
        Ok(Self {
            rig,
            driver,
            time: 0.0,
            chords,
            lengths: vec![0.0; n],
            rates: vec![0.0; n],
            tensions: vec![0.0; n],
            outputs: vec![FiberOutput::default(); n],
        })
    }

    /// One step: measure angle, rate and chords; step the driver; reset forces and torques;
    /// apply each fiber's tension at both attachment points; step the physics.
    pub fn step(&mut self) -> Result<()> {
        let dt = self.rig.dt();
        self.rig.chords(&mut self.chords);
        for (i, c) in self.chords.iter().enumerate() {
            self.lengths[i] = c.length;
            self.rates[i] = c.rate;
        }
        let inputs = DriverInputs {
            time: self.time,
            dt,
            joint_angle: self.rig.arm_angle(),
            joint_rate: self.rig.arm_rate(),
            chords: &self.lengths,
            chord_rates: &self.rates,
        };
        self.driver.step(&inputs, &mut self.outputs)?;
        for (t, o) in self.tensions.iter_mut().zip(&self.outputs) {
            *t = o.tension;
        }
        self.rig.reset_forces();
        self.rig.apply_tensions(&self.chords, &self.tensions)?;
        self.rig.step();
        self.time += dt;
        Ok(())
    }

    /// Runs `n` steps.
    pub fn run(&mut self, n: usize) -> Result<()> {
        for _ in 0..n {
            self.step()?;
        }
        Ok(())
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The rig.
    pub fn rig(&self) -> &Rig {
        &self.rig
    }

    /// The rig, mutable (to set the pose, the load, the clamp).
    pub fn rig_mut(&mut self) -> &mut Rig {
        &mut self.rig
    }

    /// The driver.
    pub fn driver(&self) -> &D {
        &self.driver
    }

    /// The driver, mutable.
    pub fn driver_mut(&mut self) -> &mut D {
        &mut self.driver
    }

    /// The chords measured at the start of the last step.
    pub fn chords(&self) -> &[Chord] {
        &self.chords
    }

    /// The driver's outputs of the last step.
    pub fn outputs(&self) -> &[FiberOutput] {
        &self.outputs
    }
}
