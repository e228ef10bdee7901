//! The PNG plots every scenario run writes beside `timeseries.csv` and `summary.json`,
//! in the thesis's style (Fig 2.15, 3.8-3.13): arm angle and reference with the
//! recruitment level, bundle and motor-unit tensions, unit pressures against the supply,
//! valve commands, and mechanical and fluid power. Only the motor units the run's bundle
//! has are drawn, each in its [`crate::palette`] colour in every plot.

use crate::error::Result;
use crate::palette;
use crate::plot::{Figure, Panel, Series};
use crate::timeseries::TimeSeries;
use std::path::{Path, PathBuf};

/// File names of the run plots, in the order written.
pub const RUN_PLOTS: [&str; 5] = [
    "tracking.png",
    "tensions.png",
    "pressures.png",
    "valves.png",
    "power.png",
];

/// Motor units `k` = 1..=`units` with a `unit<k>_<suffix>` column.
fn unit_columns(ts: &TimeSeries, suffix: &str, units: usize) -> Vec<(usize, String)> {
    (1..=units)
        .map(|k| (k, format!("unit{k}_{suffix}")))
        .filter(|(_, c)| ts.column(c).is_some())
        .collect()
}

/// Writes the run plots of `<dir>/timeseries.csv` into `dir`; returns the files written
/// (a plot whose channels the driver does not report is skipped).
///
/// `fibers_per_unit` groups fiber tensions into motor-unit tensions (fiber i is in unit
/// i / fibers_per_unit, sec 2.2.2).
pub fn write_run_plots(dir: &Path, title: &str, fibers_per_unit: usize) -> Result<Vec<PathBuf>> {
    let ts = TimeSeries::read(&dir.join("timeseries.csv"))?;
    let mut written = Vec::new();
    if ts.is_empty() {
        return Ok(written);
    }
    let t = ts.require("time_s")?;
    let mut save = |name: &str, fig: Figure| -> Result<()> {
        let p = dir.join(name);
        fig.save_png(&p)?;
        written.push(p);
        Ok(())
    };

    // 1. angle and reference, recruitment level
    let mut angle = Panel::new("arm angle (deg)").series(
        Series::line(
            "measured",
            ts.pairs("time_s", "angle_deg", 1.0).unwrap_or_default(),
        )
        .rgb(palette::MEASURED),
    );
    if let Some(r) = ts.pairs("time_s", "reference_rad", 180.0 / std::f64::consts::PI) {
        angle = angle.series(Series::dashed("reference", r).rgb(palette::REFERENCE));
    }
    let mut fig = Figure::new(format!("{title}: tracking"), "time (s)").panel(angle);
    if let Some(l) = ts.pairs("time_s", "recruitment_level", 1.0) {
        let top = l.iter().map(|p| p.1).fold(1.0, f64::max);
        fig = fig.panel(
            Panel::new("recruitment level")
                .series(Series::step("RL", l).rgb(palette::BUNDLE))
                .y_range(0.5, top + 0.5),
        );
    }
    save(RUN_PLOTS[0], fig)?;

    // 2. bundle and motor-unit tensions
    let fibers: Vec<&[f64]> = (1..)
        .map_while(|k| ts.column(&format!("fiber{k}_tension_N")))
        .collect();
    let mut tension = Panel::new("tension (N)").series(
        Series::line(
            "bundle",
            ts.pairs("time_s", "bundle_tension_N", 1.0)
                .unwrap_or_default(),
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
    save(
        RUN_PLOTS[1],
        Figure::new(
            format!("{title}: bundle and motor-unit tensions"),
            "time (s)",
        )
        .panel(tension),
    )?;

    // 3. unit pressures against the supply
    let pressures = unit_columns(&ts, "pressure_Pa", units);
    if !pressures.is_empty() {
        let mut p = Panel::new("pressure (kPa)");
        if let Some(s) = ts.pairs("time_s", "supply_pressure_Pa", 1e-3) {
            p = p.series(Series::dashed("supply P_S", s).rgb(palette::SUPPLY));
        }
        for (k, c) in &pressures {
            p = p.series(
                Series::line(
                    format!("MU{k}"),
                    ts.pairs("time_s", c, 1e-3).unwrap_or_default(),
                )
                .rgb(palette::motor_unit(*k)),
            );
        }
        save(
            RUN_PLOTS[2],
            Figure::new(format!("{title}: unit pressures vs supply"), "time (s)").panel(p),
        )?;
    }

    // 4. valve commands
    let valves = unit_columns(&ts, "valve_command_V", units);
    if !valves.is_empty() {
        let mut p = Panel::new("valve command (V)");
        for (k, c) in &valves {
            p = p.series(
                Series::line(
                    format!("MU{k}"),
                    ts.pairs("time_s", c, 1.0).unwrap_or_default(),
                )
                .rgb(palette::motor_unit(*k)),
            );
        }
        save(
            RUN_PLOTS[3],
            Figure::new(format!("{title}: valve commands"), "time (s)").panel(p),
        )?;
    }

    // 5. mechanical and fluid power (Eq 2.19, 2.20 integrands)
    let (mech, fluid) = (
        ts.pairs("time_s", "mechanical_power_W", 1.0),
        ts.pairs("time_s", "fluid_power_W", 1.0),
    );
    if mech.is_some() || fluid.is_some() {
        let mut p = Panel::new("power (W)");
        if let Some(m) = mech {
            p = p.series(Series::line("mechanical", m).rgb(palette::MECHANICAL));
        }
        if let Some(f) = fluid {
            p = p.series(Series::line("fluid (P_S Q_S)", f).rgb(palette::FLUID));
        }
        save(
            RUN_PLOTS[4],
            Figure::new(format!("{title}: mechanical and fluid power"), "time (s)").panel(p),
        )?;
    }
    Ok(written)
}
