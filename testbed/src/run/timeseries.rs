//! A run folder's `timeseries.csv`: its column names ([`columns`], the one definition the
//! plots, the report and the sweep's rig cases read), its writer ([`TimeseriesWriter`], a
//! [`RunObserver`] of the run, as [`crate::run::frames::FrameLog`] is for `frames.csv`)
//! and its reader ([`TimeSeries`]).
//!
//! A row every `output_every` steps: the time, the elbow angle and rate, the bundle
//! tension, each fiber's tension, own length, chord and slack flag, then the driver's
//! channels ([`crate::driver::MuscleDriver::channels`]).

use crate::error::{Result, TestbedError};
use crate::run::observer::{RunObserver, StepView};
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// File name of the time series inside a run folder.
pub const TIMESERIES_FILE: &str = "timeseries.csv";

/// The column names of `timeseries.csv`, with units: the rig's, each fiber's (k = 1..),
/// and the driver's channels (an FMU reports those its model declares).
pub mod columns {
    /// Simulated time, s.
    pub const TIME: &str = "time_s";
    /// Elbow angle theta, deg.
    pub const ANGLE: &str = "angle_deg";
    /// Elbow rate, deg/s.
    pub const RATE: &str = "rate_deg_s";
    /// Bundle tension (sum of the fibers'), N.
    pub const BUNDLE_TENSION: &str = "bundle_tension_N";
    /// Reference angle, deg (the driver's [`REFERENCE_CHANNEL`] written in degrees, as
    /// the elbow angle is).
    pub const REFERENCE: &str = "reference_deg";
    /// The driver channel of the reference angle, rad (the FMU's `reference.angle`, SI);
    /// `timeseries.csv` writes it as [`REFERENCE`], in degrees.
    pub const REFERENCE_CHANNEL: &str = "reference_rad";
    /// Recruitment level (a driver channel).
    pub const RECRUITMENT_LEVEL: &str = "recruitment_level";
    /// Supply rail pressure P_S, Pa (a driver channel).
    pub const SUPPLY_PRESSURE: &str = "supply_pressure_Pa";
    /// Supply flow Q_S, m^3/s (a driver channel).
    pub const SUPPLY_FLOW: &str = "supply_flow_m3_s";
    /// Fluid power P_S Q_S, W (a driver channel; the integrand of Eq 2.20).
    pub const FLUID_POWER: &str = "fluid_power_W";
    /// Mechanical power, W (a driver channel; the integrand of Eq 2.19).
    pub const MECHANICAL_POWER: &str = "mechanical_power_W";

    /// Fiber `k`'s tension, N.
    pub fn fiber_tension(k: usize) -> String {
        format!("fiber{k}_tension_N")
    }

    /// Fiber `k`'s own (arc) length, m.
    pub fn fiber_own_length(k: usize) -> String {
        format!("fiber{k}_own_length_m")
    }

    /// Fiber `k`'s chord, m.
    pub fn fiber_chord(k: usize) -> String {
        format!("fiber{k}_chord_m")
    }

    /// Fiber `k`'s slack flag, 0 or 1.
    pub fn fiber_slack(k: usize) -> String {
        format!("fiber{k}_slack")
    }

    /// Motor unit `k`'s gauge pressure, Pa (a driver channel).
    pub fn unit_pressure(k: usize) -> String {
        format!("unit{k}_pressure_Pa")
    }

    /// Motor unit `k`'s valve command, V (a driver channel).
    pub fn unit_valve_command(k: usize) -> String {
        format!("unit{k}_valve_command_V")
    }

    /// The header of a run of `fibers` fibers whose driver reports `channels`.
    pub fn header(fibers: usize, channels: &[String]) -> Vec<String> {
        let mut h: Vec<String> = [TIME, ANGLE, RATE, BUNDLE_TENSION].map(String::from).into();
        for k in 1..=fibers {
            h.extend([
                fiber_tension(k),
                fiber_own_length(k),
                fiber_chord(k),
                fiber_slack(k),
            ]);
        }
        h.extend(channels.iter().map(|c| column_of_channel(c).0));
        h
    }

    /// The `timeseries.csv` column of driver channel `channel` and the factor its values
    /// are written with: the reference angle in degrees ([`REFERENCE`]), every other
    /// channel as the driver reports it.
    pub fn column_of_channel(channel: &str) -> (String, f64) {
        if channel == REFERENCE_CHANNEL {
            (REFERENCE.to_string(), 180.0 / std::f64::consts::PI)
        } else {
            (channel.to_string(), 1.0)
        }
    }
}

/// Writes `timeseries.csv` while a scenario runs (a [`RunObserver`]): the header at
/// [`TimeseriesWriter::create`], a row every `every` steps.
pub struct TimeseriesWriter {
    path: PathBuf,
    out: std::io::BufWriter<std::fs::File>,
    every: usize,
    steps: usize,
    row: String,
    /// Each channel's factor into its column ([`columns::column_of_channel`]).
    scales: Vec<f64>,
}

impl TimeseriesWriter {
    /// Creates `<run_dir>/timeseries.csv` with the header of `fibers` fibers and the
    /// driver's `channels`, for a row every `every` steps.
    pub fn create(
        run_dir: &Path,
        fibers: usize,
        channels: &[String],
        every: usize,
    ) -> Result<Self> {
        let path = run_dir.join(TIMESERIES_FILE);
        let file = std::fs::File::create(&path).map_err(TestbedError::write(&path))?;
        let mut out = std::io::BufWriter::new(file);
        writeln!(out, "{}", columns::header(fibers, channels).join(","))
            .map_err(TestbedError::write(&path))?;
        Ok(Self {
            path,
            out,
            every,
            steps: 0,
            row: String::new(),
            scales: channels
                .iter()
                .map(|c| columns::column_of_channel(c).1)
                .collect(),
        })
    }

    /// One row: time, angle and rate (deg), bundle tension, each fiber's figures, the
    /// channels (`{:e}` with 8 digits; the reference in degrees).
    fn format_row(&mut self, view: &StepView<'_>) {
        let r = &mut self.row;
        r.clear();
        let total: f64 = view.outputs.iter().map(|o| o.tension).sum();
        let _ = write!(
            r,
            "{:.6},{:.6},{:.6},{:.4}",
            view.time,
            view.rig.arm_angle().to_degrees(),
            view.rig.arm_rate().to_degrees(),
            total
        );
        for (o, c) in view.outputs.iter().zip(view.chords) {
            let _ = write!(
                r,
                ",{:.4},{:.7},{:.7},{}",
                o.tension, o.own_length, c.length, o.slack as u8
            );
        }
        for (v, k) in view.values.iter().zip(&self.scales) {
            let _ = if *k == 1.0 {
                write!(r, ",{v:.8e}")
            } else {
                write!(r, ",{:.8e}", v * k)
            };
        }
    }
}

impl RunObserver for TimeseriesWriter {
    fn after_step(&mut self, view: &StepView<'_>) -> Result<()> {
        self.steps += 1;
        if !self.steps.is_multiple_of(self.every) {
            return Ok(());
        }
        self.format_row(view);
        writeln!(self.out, "{}", self.row).map_err(TestbedError::write(&self.path))
    }

    fn end(&mut self) -> Result<()> {
        self.out.flush().map_err(TestbedError::write(&self.path))
    }
}

/// A run's time series: named columns of equal length.
#[derive(Clone, Debug, PartialEq)]
pub struct TimeSeries {
    /// The file it came from.
    pub path: PathBuf,
    /// Column names, in file order (`time_s`, `angle_deg`, ...).
    pub names: Vec<String>,
    /// Columns, in the same order.
    pub columns: Vec<Vec<f64>>,
}

impl TimeSeries {
    /// Reads `path` (a header line, then comma-separated numbers).
    ///
    /// Errors name the file and the line of a malformed row.
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|source| TestbedError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text, path)
    }

    /// Parses CSV text (`path` only names the source in errors).
    pub fn parse(text: &str, path: &Path) -> Result<Self> {
        let bad = |line: usize, message: String| TestbedError::TimeSeries {
            path: path.to_path_buf(),
            message: format!("line {line}: {message}"),
        };
        let mut lines = text.lines();
        let header = lines
            .next()
            .filter(|h| !h.trim().is_empty())
            .ok_or_else(|| bad(1, "no header line".into()))?;
        let names: Vec<String> = header.split(',').map(|s| s.trim().to_string()).collect();
        let mut columns = vec![Vec::new(); names.len()];
        for (i, line) in lines.enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            let fields: Vec<&str> = line.split(',').collect();
            if fields.len() != names.len() {
                return Err(bad(
                    i + 2,
                    format!("{} fields, the header has {}", fields.len(), names.len()),
                ));
            }
            for (k, f) in fields.iter().enumerate() {
                let v: f64 = f.trim().parse().map_err(|_| {
                    bad(
                        i + 2,
                        format!("column '{}': '{}' is not a number", names[k], f),
                    )
                })?;
                columns[k].push(v);
            }
        }
        Ok(Self {
            path: path.to_path_buf(),
            names,
            columns,
        })
    }

    /// Rows.
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// Whether there are no rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The column `name`, if present.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.columns[i].as_slice())
    }

    /// The column `name`, or an error naming it and the file.
    pub fn require(&self, name: &str) -> Result<&[f64]> {
        self.column(name).ok_or_else(|| TestbedError::TimeSeries {
            path: self.path.clone(),
            message: format!("no column '{name}'"),
        })
    }

    /// `(x, y)` pairs of two columns, `y` scaled by `scale` (e.g. Pa -> kPa).
    pub fn pairs(&self, x: &str, y: &str, scale: f64) -> Option<Vec<(f64, f64)>> {
        let (x, y) = (self.column(x)?, self.column(y)?);
        Some(x.iter().zip(y).map(|(a, b)| (*a, b * scale)).collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_columns_and_names_a_malformed_line() {
        let p = Path::new("runs/x/timeseries.csv");
        let ts = TimeSeries::parse("time_s,angle_deg\n0.01,-25\n0.02,-24.5\n", p).unwrap();
        assert_eq!(ts.len(), 2);
        assert_eq!(ts.column("angle_deg"), Some(&[-25.0, -24.5][..]));
        assert!(ts.column("nope").is_none());
        let e = ts.require("nope").unwrap_err().to_string();
        assert!(e.contains("timeseries.csv") && e.contains("nope"), "{e}");
        let e = TimeSeries::parse("a,b\n1,2\n3\n", p)
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 3"), "{e}");
        // a malformed time series was once reported as a "muscle sidecar"
        assert!(
            e.starts_with("time series ") && !e.contains("sidecar"),
            "{e}"
        );
        let e = TimeSeries::parse("a,b\n1,x\n", p).unwrap_err().to_string();
        assert!(e.contains("line 2") && e.contains("'b'"), "{e}");
        assert!(TimeSeries::parse("", p).is_err());
    }
}
