//! `metrics.*`: the window over which the FMU integrates a design study's metrics
//! (`hydromuscle_models::window_metrics`), sampled after every controller period.

use hydromuscle_models::error::{self, Result};
use hydromuscle_models::window_metrics::MetricWindow;
use serde::{Deserialize, Serialize};

use crate::bundle::params::Access;
use crate::model::MAX_TIME;
use crate::variables::{Variable, param};

/// The metrics' window, s.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// Start (exclusive), s.
    pub window_start: f64,
    /// End (inclusive), s; 0: no window.
    pub window_end: f64,
}

impl Metrics {
    /// The window, `None` without one (`metrics.window_end` = 0); an end not after the
    /// start is refused by name.
    pub fn window(&self) -> Result<Option<MetricWindow>> {
        if self.window_end == 0.0 {
            return Ok(None);
        }
        if self.window_end <= self.window_start {
            return Err(error::out_of_range(
                "metrics.window_end",
                self.window_end,
                "must be after metrics.window_start (or 0: no metrics)",
            ));
        }
        Ok(Some(MetricWindow {
            start: self.window_start,
            end: self.window_end,
        }))
    }
}

/// The group's rows (after the outputs in the table: the released archives' value
/// references do not move).
pub fn rows() -> Vec<Variable<Access>> {
    vec![
        param("metrics.window_start", real!(metrics.window_start))
            .fixed()
            .unit("s")
            .range(0.0, MAX_TIME)
            .models("metrics.window_start")
            .description("Start of the window the metrics.* outputs integrate over (exclusive): samples after every controller period with window_start < t <= window_end"),
        param("metrics.window_end", real!(metrics.window_end))
            .fixed()
            .unit("s")
            .range(0.0, MAX_TIME)
            .models("metrics.window_end")
            .description("End of the metrics' window (inclusive); 0: no metrics (the metrics.* outputs read 0 and the settle time -1)"),
    ]
}
