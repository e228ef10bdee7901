//! The observer contract of a run: after every step the run ([`crate::scenario`]) shows a
//! [`StepView`] to each [`RunObserver`] of its [`Observers`], in order, and calls
//! [`RunObserver::end`] after the last step. The time series
//! ([`crate::run::timeseries`]), the frame log ([`crate::run::frames`]), the measurements
//! ([`crate::run::measurements`]), the video recorder ([`crate::view::recorder`]) and the
//! progress bar ([`crate::run::progress`]) implement it; [`Tee`] shows one run to two of
//! them.
//!
//! This file imports nothing from the run, so an observer depends on the contract only,
//! never on the orchestrator that calls it.

use crate::driver::FiberOutput;
use crate::error::{Result, TestbedError};
use crate::rig::{Chord, Rig};
use crate::view::rig_scene::FrameInfo;

/// What a run shows an observer after each step (e.g. the video recorder).
#[derive(Clone, Copy)]
pub struct StepView<'a> {
    /// Scenario name.
    pub name: &'a str,
    /// Simulated time at the end of the step, s.
    pub time: f64,
    /// The rig after the step.
    pub rig: &'a Rig,
    /// Chords measured at the start of the step.
    pub chords: &'a [Chord],
    /// The driver's outputs of the step.
    pub outputs: &'a [FiberOutput],
    /// Names of the driver's channels.
    pub channels: &'a [String],
    /// Their values after the step.
    pub values: &'a [f64],
    /// Positive mechanical work since t = 0 (Eq 2.19), J.
    pub work_so_far: f64,
    /// Supplied fluid energy since t = 0 (Eq 2.20), J (0 when the driver reports none).
    pub fluid_energy_so_far: f64,
}

impl StepView<'_> {
    /// The value of channel `name`, if the driver reports it.
    pub fn channel(&self, name: &str) -> Option<f64> {
        self.channels
            .iter()
            .position(|c| c == name)
            .and_then(|i| self.values.get(i).copied())
    }

    /// The overlay's figures of this step: the title, the time, the reference, the
    /// recruitment level, the gauge pressure of each motor unit of the rig's grouping
    /// (as far as the driver reports them), the supply power P_S Q_S (W, else the
    /// driver's `fluid_power_W`) and the efficiency so far (Eq 2.16). The frame log
    /// records exactly what the live video draws.
    pub fn frame_info(&self) -> FrameInfo {
        let bundle = &self.rig.sidecar().bundle;
        let units = self
            .rig
            .fiber_count()
            .div_ceil(bundle.fibers_per_unit.max(1));
        let unit_pressures: Vec<f64> = (1..=units)
            .map_while(|k| self.channel(&format!("unit{k}_pressure_Pa")))
            .collect();
        let supply_power = match (
            self.channel("supply_pressure_Pa"),
            self.channel("supply_flow_m3_s"),
        ) {
            (Some(p), Some(q)) => Some(p * q),
            _ => self.channel("fluid_power_W"),
        };
        FrameInfo {
            title: self.name.to_string(),
            time: self.time,
            reference: self.channel("reference_rad"),
            recruitment_level: self.channel("recruitment_level"),
            unit_pressures,
            supply_power,
            efficiency: (self.fluid_energy_so_far > 0.0)
                .then(|| self.work_so_far / self.fluid_energy_so_far),
        }
    }
}

/// Something that watches a run step by step.
pub trait RunObserver {
    /// Called after every step.
    fn after_step(&mut self, view: &StepView<'_>) -> Result<()>;

    /// Called once after the last step (e.g. to flush a file); nothing by default.
    fn end(&mut self) -> Result<()> {
        Ok(())
    }
}

/// What an observer's error does to the run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OnError {
    /// The run stops with the error and leaves no run folder: the run's own files
    /// (`timeseries.csv`, `frames.csv`), whose failed write leaves nothing worth keeping.
    Abort,
    /// The run stops, marked `failed`, and keeps its folder with the run up to there: a
    /// watcher of the run (the video recorder, a progress bar).
    MarkFailed,
}

/// The observers of one run, in the order they see each step: adding one is one
/// [`Observers::with`].
#[derive(Default)]
pub struct Observers<'a> {
    list: Vec<(&'a mut dyn RunObserver, OnError)>,
}

impl<'a> Observers<'a> {
    /// No observers.
    pub fn new() -> Self {
        Self::default()
    }

    /// `observer` after those already in, its error handled as `on_error` says.
    pub fn with(mut self, observer: &'a mut dyn RunObserver, on_error: OnError) -> Self {
        self.list.push((observer, on_error));
        self
    }

    /// As [`Observers::with`], when there is one.
    pub fn with_some<'b: 'a>(
        self,
        observer: Option<&'a mut (dyn RunObserver + 'b)>,
        on_error: OnError,
    ) -> Self {
        match observer {
            Some(o) => self.with(o, on_error),
            None => self,
        }
    }

    /// Shows `view` to each observer in order. `Err`: an [`OnError::Abort`] observer
    /// failed; `Ok(Some(e))`: an [`OnError::MarkFailed`] one did. Either way the observers
    /// after it did not see the step.
    pub fn after_step(&mut self, view: &StepView<'_>) -> Result<Option<TestbedError>> {
        for (o, on_error) in &mut self.list {
            if let Err(e) = o.after_step(view) {
                return match on_error {
                    OnError::Abort => Err(e),
                    OnError::MarkFailed => Ok(Some(e)),
                };
            }
        }
        Ok(None)
    }

    /// Ends each observer, the last added first.
    pub fn end(&mut self) -> Result<()> {
        self.list.iter_mut().rev().try_for_each(|(o, _)| o.end())
    }
}

/// Two observers of one run, called in order (e.g. the video recorder and a bar).
pub struct Tee<'a> {
    /// Called first.
    pub first: &'a mut dyn RunObserver,
    /// Called second.
    pub second: &'a mut dyn RunObserver,
}

impl RunObserver for Tee<'_> {
    fn after_step(&mut self, view: &StepView<'_>) -> Result<()> {
        self.first.after_step(view)?;
        self.second.after_step(view)
    }

    fn end(&mut self) -> Result<()> {
        self.first.end()?;
        self.second.end()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rig::RigOptions;

    /// Writes its tag and the step's time into a shared log; fails at `fail_at` s.
    struct Tag<'a> {
        tag: &'static str,
        log: &'a std::cell::RefCell<Vec<(&'static str, f64)>>,
        fail_at: Option<f64>,
    }

    impl RunObserver for Tag<'_> {
        fn after_step(&mut self, view: &StepView<'_>) -> Result<()> {
            self.log.borrow_mut().push((self.tag, view.time));
            match self.fail_at {
                Some(t) if view.time >= t => {
                    Err(TestbedError::invalid("observer", self.tag, "stops here"))
                }
                _ => Ok(()),
            }
        }
    }

    fn view<'a>(
        rig: &'a Rig,
        time: f64,
        channels: &'a [String],
        values: &'a [f64],
    ) -> StepView<'a> {
        StepView {
            name: "tee",
            time,
            rig,
            chords: &[],
            outputs: &[],
            channels,
            values,
            work_so_far: 2.0,
            fluid_energy_so_far: 8.0,
        }
    }

    #[test]
    fn a_tee_calls_both_in_order_and_stops_at_the_first_error() {
        let rig = Rig::thesis(RigOptions::default()).unwrap();
        let log = std::cell::RefCell::new(Vec::new());
        let (mut a, mut b) = (
            Tag {
                tag: "a",
                log: &log,
                fail_at: Some(0.002),
            },
            Tag {
                tag: "b",
                log: &log,
                fail_at: None,
            },
        );
        let mut tee = Tee {
            first: &mut a,
            second: &mut b,
        };
        tee.after_step(&view(&rig, 0.001, &[], &[])).unwrap();
        let e = tee.after_step(&view(&rig, 0.002, &[], &[])).unwrap_err();
        assert!(e.to_string().contains("stops here"), "{e}");
        assert_eq!(*log.borrow(), [("a", 0.001), ("b", 0.001), ("a", 0.002)]);
    }

    #[test]
    fn frame_info_reads_the_channels_of_the_rig_s_motor_units() {
        let mut rig = Rig::thesis(RigOptions::default()).unwrap();
        let channels: Vec<String> = [
            "unit1_pressure_Pa",
            "unit2_pressure_Pa",
            "unit3_pressure_Pa",
            "supply_pressure_Pa",
            "supply_flow_m3_s",
            "reference_rad",
        ]
        .map(String::from)
        .into();
        let values = [1e5, 2e5, 3e5, 8e5, 1e-5, -0.1];
        let info = view(&rig, 0.5, &channels, &values).frame_info();
        assert_eq!(info.unit_pressures, [1e5, 2e5, 3e5]);
        assert_eq!(info.supply_power, Some(8.0));
        assert_eq!(info.reference, Some(-0.1));
        assert_eq!(info.recruitment_level, None);
        assert_eq!(info.efficiency, Some(0.25));
        assert_eq!((info.title.as_str(), info.time), ("tee", 0.5));
        // one valve for all six fibers (the SEM): one unit pressure
        rig.regroup_motor_units(6, "test").unwrap();
        let info = view(&rig, 0.5, &channels, &values).frame_info();
        assert_eq!(info.unit_pressures, [1e5]);
        // no supply channels: the driver's fluid power, if any
        let info = view(&rig, 0.5, &channels[..3], &values[..3]).frame_info();
        assert_eq!(info.supply_power, None);
    }
}
