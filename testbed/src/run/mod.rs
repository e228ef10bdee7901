//! What a scenario run writes and who watches it step by step:
//!
//! - `observer.rs`: the contract ([`observer::RunObserver`], [`observer::StepView`],
//!   [`observer::Tee`]);
//! - `timeseries.rs`: `timeseries.csv`, its column names, its writer (an observer) and its
//!   reader;
//! - `frames.rs`: `frames.csv`, the frame log a render afterwards reads (an observer);
//!   `recorded.rs`: the frame log read back ([`recorded::RecordedRun`]);
//! - `measurements.rs`: the running totals of a run (an observer) and the summary's
//!   figures made from them; `measure.rs`: the sine and step metrics of the window;
//! - `plots.rs`: the PNG plots of a run folder;
//! - `folder.rs`: the run folder, claimed, staged and put in place whole;
//! - `progress.rs`: progress bars (an observer); `interrupt.rs`: Ctrl-C and `kill`.

pub mod folder;
pub mod frames;
pub mod interrupt;
pub mod measure;
pub mod measurements;
pub mod observer;
pub mod plots;
pub mod progress;
pub mod recorded;
pub mod timeseries;
