//! The PNG plots every scenario run writes beside `timeseries.csv` and `summary.json`,
//! in the thesis's style (Fig 2.15, 3.8-3.13): arm angle and reference with the
//! recruitment level, bundle and motor-unit tensions, unit pressures against the supply,
//! valve commands, and mechanical and fluid power. Only the motor units the run's bundle
//! has are drawn, each in its [`crate::view::palette`] colour in every plot.

use crate::error::Result;
use crate::run::timeseries::columns::{
    self, ANGLE, BUNDLE_TENSION, FLUID_POWER, MECHANICAL_POWER, RECRUITMENT_LEVEL, REFERENCE,
    SUPPLY_PRESSURE, TIME,
};
use crate::run::timeseries::{TIMESERIES_FILE, TimeSeries};
use crate::view::palette;
use crate::view::plot::{Figure, Panel, Series};
use std::path::{Path, PathBuf};

/// File names of the run plots, in the order written.
pub const RUN_PLOTS: [&str; 5] = [
    "tracking.png",
    "tensions.png",
    "pressures.png",
    "valves.png",
    "power.png",
];

/// Motor units `k` = 1..=`units` with a `column(k)` column.
fn unit_columns(
    ts: &TimeSeries,
    column: fn(usize) -> String,
    units: usize,
) -> Vec<(usize, String)> {
    (1..=units)
        .map(|k| (k, column(k)))
        .filter(|(_, c)| ts.column(c).is_some())
        .collect()
}

/// Writes the run plots of `<dir>/timeseries.csv` into `dir`; returns the files written
/// (a plot whose channels the driver does not report is skipped).
///
/// `fibers_per_unit` groups fiber tensions into motor-unit tensions (fiber i is in unit
/// i / fibers_per_unit, sec 2.2.2).
pub fn write_run_plots(dir: &Path, title: &str, fibers_per_unit: usize) -> Result<Vec<PathBuf>> {
    let ts = TimeSeries::read(&dir.join(TIMESERIES_FILE))?;
    let mut written = Vec::new();
    if ts.is_empty() {
        return Ok(written);
    }
    let (tensions, units) = tensions(&ts, title, fibers_per_unit)?;
    let figures = [
        Some(tracking(&ts, title)),
        Some(tensions),
        pressures(&ts, title, units),
        valves(&ts, title, units),
        power(&ts, title),
    ];
    for (name, fig) in RUN_PLOTS.iter().zip(figures) {
        if let Some(fig) = fig {
            let p = dir.join(name);
            fig.save_png(&p)?;
            written.push(p);
        }
    }
    Ok(written)
}

/// 1. The angle and the reference, with the recruitment level.
fn tracking(ts: &TimeSeries, title: &str) -> Figure {
    let mut angle = Panel::new("arm angle (deg)").series(
        Series::line("measured", ts.pairs(TIME, ANGLE, 1.0).unwrap_or_default())
            .rgb(palette::MEASURED),
    );
    if let Some(r) = ts.pairs(TIME, REFERENCE, 1.0) {
        angle = angle.series(Series::dashed("reference", r).rgb(palette::REFERENCE));
    }
    let mut fig = Figure::new(format!("{title}: tracking"), "time (s)").panel(angle);
    if let Some(l) = ts.pairs(TIME, RECRUITMENT_LEVEL, 1.0) {
        let top = l.iter().map(|p| p.1).fold(1.0, f64::max);
        fig = fig.panel(
            Panel::new("recruitment level")
                .series(Series::step("RL", l).rgb(palette::BUNDLE))
                .y_range(0.5, top + 0.5)
                .integer_ticks(),
        );
    }
    fig
}

/// 2. The bundle's and each motor unit's tension; with the number of motor units.
fn tensions(ts: &TimeSeries, title: &str, fibers_per_unit: usize) -> Result<(Figure, usize)> {
    let t = ts.require(TIME)?;
    let fibers: Vec<&[f64]> = (1..)
        .map_while(|k| ts.column(&columns::fiber_tension(k)))
        .collect();
    let mut tension = Panel::new("tension (N)").series(
        Series::line(
            "bundle",
            ts.pairs(TIME, BUNDLE_TENSION, 1.0).unwrap_or_default(),
        )
        .rgb(palette::BUNDLE),
    );
    let per = fibers_per_unit.max(1);
    let units = fibers.len().div_ceil(per).max(1);
    for (u, group) in fibers.chunks(per).enumerate() {
        let pts = t
            .iter()
            .enumerate()
            .map(|(i, &ti)| (ti, group.iter().map(|f| f[i]).sum::<f64>()));
        tension = tension
            .series(Series::line(format!("MU{}", u + 1), pts).rgb(palette::motor_unit(u + 1)));
    }
    let taut = taut_peaks(ts, t, per);
    if !taut.is_empty() {
        tension = tension.series(Series::points("unit turns taut", taut).rgb(palette::REFERENCE));
    }
    let fig = Figure::new(
        format!("{title}: bundle and motor-unit tensions (peaks: a recruited unit turns taut)"),
        "time (s)",
    )
    .panel(tension);
    Ok((fig, units))
}

/// The peaks of the bundle tension at each instant a motor unit of `per` fibers turns
/// taut (its fibers' slack flags fall to 0): (time, largest bundle tension in the 50 ms
/// after). They are the model's, not noise: a recruited unit fills while buckled (slack)
/// with its valve open; once its fibers reach their chord the nearly incompressible oil
/// raises its pressure to the rail's within about 10 ms, while the unit recruited before
/// it still holds the pressure that carried the load alone, so for some 20 ms both pull
/// (docs/scenarios.md, "Run plots").
fn taut_peaks(ts: &TimeSeries, t: &[f64], per: usize) -> Vec<(f64, f64)> {
    let slack: Vec<&[f64]> = (1..)
        .map_while(|k| ts.column(&columns::fiber_slack(k)))
        .collect();
    let Some(bundle) = ts.column(BUNDLE_TENSION) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for group in slack.chunks(per.max(1)) {
        let slack_at = |i: usize| group.iter().any(|f| f[i] > 0.5);
        for i in 1..t.len() {
            if slack_at(i - 1) && !slack_at(i) {
                let end = t.partition_point(|x| *x <= t[i] + 0.05);
                let peak = bundle[i..end.max(i + 1)]
                    .iter()
                    .copied()
                    .fold(f64::MIN, f64::max);
                out.push((t[i], peak));
            }
        }
    }
    out
}

/// `panel` with a line per motor unit of `columns`, scaled by `scale`.
fn unit_lines(ts: &TimeSeries, mut panel: Panel, columns: &[(usize, String)], scale: f64) -> Panel {
    for (k, c) in columns {
        panel = panel.series(
            Series::line(
                format!("MU{k}"),
                ts.pairs(TIME, c, scale).unwrap_or_default(),
            )
            .rgb(palette::motor_unit(*k)),
        );
    }
    panel
}

/// 3. The unit pressures against the supply.
fn pressures(ts: &TimeSeries, title: &str, units: usize) -> Option<Figure> {
    let pressures = unit_columns(ts, columns::unit_pressure, units);
    if pressures.is_empty() {
        return None;
    }
    let mut p = Panel::new("pressure (kPa)");
    if let Some(s) = ts.pairs(TIME, SUPPLY_PRESSURE, 1e-3) {
        p = p.series(Series::dashed("supply P_S", s).rgb(palette::SUPPLY));
    }
    let p = unit_lines(ts, p, &pressures, 1e-3);
    Some(Figure::new(format!("{title}: unit pressures vs supply"), "time (s)").panel(p))
}

/// 4. The valve commands.
fn valves(ts: &TimeSeries, title: &str, units: usize) -> Option<Figure> {
    let valves = unit_columns(ts, columns::unit_valve_command, units);
    if valves.is_empty() {
        return None;
    }
    let p = unit_lines(ts, Panel::new("valve command (V)"), &valves, 1.0);
    Some(Figure::new(format!("{title}: valve commands"), "time (s)").panel(p))
}

/// 5. The mechanical and fluid power (the integrands of Eq 2.19, 2.20).
fn power(ts: &TimeSeries, title: &str) -> Option<Figure> {
    let (mech, fluid) = (
        ts.pairs(TIME, MECHANICAL_POWER, 1.0),
        ts.pairs(TIME, FLUID_POWER, 1.0),
    );
    if mech.is_none() && fluid.is_none() {
        return None;
    }
    let mut p = Panel::new("power (W)");
    if let Some(m) = mech {
        p = p.series(Series::line("mechanical", m).rgb(palette::MECHANICAL));
    }
    if let Some(f) = fluid {
        p = p.series(Series::line("fluid (P_S Q_S)", f).rgb(palette::FLUID));
    }
    Some(Figure::new(format!("{title}: mechanical and fluid power"), "time (s)").panel(p))
}
