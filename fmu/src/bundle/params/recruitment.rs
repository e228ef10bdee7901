//! `recruitment.*`: the orderly recruitment state machine (sec 2.5.4, Table 2.1): the
//! mode, its thresholds, the rig's pressure filter, the pre-fill of the next unit
//! (future direction 4), and whether an external controller sets the level.

use hydromuscle_models::error::{self, Result};
use hydromuscle_models::recruitment::{
    DEFAULT_PREFILL_PRESSURE, RecruitmentParams, RecruitmentThresholds,
    SEED_POST_DOWNSHIFT_FRACTION, SEED_UPSHIFT_FRACTION,
};
use hydromuscle_models::rig::system_presets::RIG_PRESSURE_FILTER;
use serde::{Deserialize, Serialize};

use crate::bundle::config::MAX_UNITS;
use crate::bundle::params::{Access, FmuParams};
use crate::variables::{Variable, param};

/// The recruitment (SI).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Recruitment {
    /// Recruitment mode (0 SEM, 1 variable, 2 fixed).
    pub mode: i32,
    /// Fixed level (mode 2).
    pub fixed_level: i32,
    /// Upshift threshold fraction of P_S.
    pub upshift_fraction: f64,
    /// Post-downshift fraction of P_S.
    pub post_downshift_fraction: f64,
    /// Minimum dwell between shifts, s.
    pub min_dwell: f64,
    /// Time constant of the low-pass filter on the pressures the recruitment machine
    /// reads, s (0: unfiltered, the thesis's; default: the rig configuration's 20 ms).
    pub pressure_filter: f64,
    /// Pre-fill threshold, fraction of P_S (0: off; future direction 4).
    pub prefill_threshold: f64,
    /// Pressure the pre-filled next unit is held at, fraction of P_S.
    pub prefill_pressure: f64,
    /// With the external controller (`controller.mode` 3): the recruitment level is an
    /// input too (otherwise the bundle's own state machine observes the pressures and
    /// reports it).
    pub external_level: bool,
}

impl Default for Recruitment {
    /// Variable recruitment with the thesis's thresholds through the rig's filter.
    fn default() -> Self {
        Self {
            mode: 1,
            fixed_level: 1,
            upshift_fraction: SEED_UPSHIFT_FRACTION,
            post_downshift_fraction: SEED_POST_DOWNSHIFT_FRACTION,
            min_dwell: 0.0,
            pressure_filter: RIG_PRESSURE_FILTER,
            prefill_threshold: 0.0,
            prefill_pressure: DEFAULT_PREFILL_PRESSURE,
            external_level: false,
        }
    }
}

impl Recruitment {
    /// Whether every fiber is on one valve (the single equivalent muscle, mode 0).
    pub fn is_sem(&self) -> bool {
        self.mode == 0
    }
}

impl FmuParams {
    /// Number of recruitment levels of the configured bundle.
    pub fn levels(&self) -> usize {
        if self.recruitment.is_sem() {
            1
        } else {
            self.geometry.units.max(1) as usize
        }
    }

    /// The recruitment state machine's parameters.
    pub fn recruitment(&self) -> Result<RecruitmentParams> {
        let r = &self.recruitment;
        let units = self.geometry.units;
        Ok(match r.mode {
            0 => RecruitmentParams::Sem,
            1 => {
                let mut t = RecruitmentThresholds::orderly(
                    units as usize,
                    r.upshift_fraction,
                    r.post_downshift_fraction,
                );
                t.min_dwell = r.min_dwell;
                t.pressure_filter = r.pressure_filter;
                t.prefill_threshold = r.prefill_threshold;
                t.prefill_pressure = r.prefill_pressure;
                RecruitmentParams::Variable(t)
            }
            _ => {
                if r.fixed_level > units {
                    return Err(error::out_of_range(
                        "recruitment.fixed_level",
                        r.fixed_level as f64,
                        "must not exceed bundle.units",
                    ));
                }
                RecruitmentParams::Fixed {
                    level: r.fixed_level as usize,
                }
            }
        })
    }
}

/// `row` standing for the models' list of thresholds `path` too: `{path}[k]`, the
/// threshold between levels `k + 1` and `k + 2`.
fn thresholds(row: Variable<Access>, path: &str) -> Variable<Access> {
    let name = row.name.clone();
    (0..MAX_UNITS).fold(row.models(path), |row, k| {
        row.models_as(
            format!("{path}[{k}]"),
            format!("{name} (between levels {} and {})", k + 1, k + 2),
        )
    })
}

/// The rows of `recruitment.*` but the external level.
pub fn rows() -> Vec<Variable<Access>> {
    vec![
        param("recruitment.mode", int!(recruitment.mode)).shared()
            .fixed()
            .integer()
            .range(0.0, 2.0)
            .description("0 single equivalent muscle (sec 2.5.2), 1 variable recruitment (sec 2.5.4), 2 fixed level"),
        param("recruitment.fixed_level", int!(recruitment.fixed_level)).shared()
            .fixed()
            .integer()
            .range(1.0, MAX_UNITS as f64)
            .models("recruitment.level")
            .description("Recruitment level held in mode 2"),
        thresholds(
        param("recruitment.upshift_fraction", real!(recruitment.upshift_fraction)).shared()
            .fixed()
            .unit("1")
            .range(0.01, 1.0)
            .description("Upshift when the effective pressure reaches this fraction of P_S (sec 2.5.4: 90 %)"),
            "recruitment.upshift",
        ),
        thresholds(
        param("recruitment.post_downshift_fraction", real!(recruitment.post_downshift_fraction)).shared()
            .fixed()
            .unit("1")
            .range(0.01, 1.0)
            .description("Downshift from level i at this fraction x (i-1)/i of P_S (sec 2.5.4: 80 %)"),
            "recruitment.downshift",
        ),
        param("recruitment.min_dwell", real!(recruitment.min_dwell)).shared()
            .fixed()
            .unit("s")
            .min(0.0)
            .max(60.0)
            .models("recruitment.min_dwell")
            .description("Minimum time between shifts (the thesis uses none)"),
        param("recruitment.pressure_filter", real!(recruitment.pressure_filter))
            .fixed()
            .unit("s")
            .range(0.0, 1.0)
            .models("recruitment.pressure_filter")
            .description("Time constant of the low-pass filter on the unit pressures the recruitment machine reads (0: unfiltered, the thesis's; default 0.02 s, the rig configuration: the simulated oil column rings in milliseconds after a shift where the rig's measured pressures did not)"),
        param("recruitment.prefill_threshold", real!(recruitment.prefill_threshold)).shared()
            .fixed()
            .unit("1")
            .range(0.0, 1.0)
            .models("recruitment.prefill_threshold")
            .description("Pre-fill the next unit while the effective pressure is at or above this fraction of P_S (0: off; future direction 4)"),
        param("recruitment.prefill_pressure", real!(recruitment.prefill_pressure)).shared()
            .fixed()
            .unit("1")
            .range(0.0, 1.0)
            .models("recruitment.prefill_pressure")
            .description("Pressure the pre-filled next unit is held at, fraction of P_S"),
    ]
}

/// The row of `recruitment.external_level` (after the arm's in the table).
pub fn external_level_row() -> Variable<Access> {
    param("recruitment.external_level", flag!(recruitment.external_level))
        .fixed()
        .boolean()
        .description("External controller (controller.mode = 3): the recruitment level is the input recruitment.level_input; false: the bundle's own state machine observes the unit pressures and reports its level")
}
