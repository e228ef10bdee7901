//! The frame log of a run, `frames.csv` in its run folder: what the renderer needs to draw
//! the rig afterwards ([`crate::replay`]), sampled at [`RECORD_FPS`] frames per second of
//! simulated time at the instants a live video takes its frames (the first step that
//! reaches t = k / fps).
//!
//! Each row holds the time, the elbow angle theta and the carriage coordinate q (the two
//! free coordinates of the URDF tree: every body's pose follows from them), each fiber's
//! tension, own length and slack flag (the buckled shape of a slack fiber is recomputed
//! from them with [`crate::buckling`]), each motor unit's gauge pressure and the overlay's
//! figures: reference angle, recruitment level, supply power P_S Q_S and the efficiency so
//! far (Eq 2.16). Numbers are written in Rust's shortest round-trip form, so a row reads
//! back to the very values that were recorded; an empty cell is a value the driver does not
//! report. The leading `# key = value` lines carry the run's metadata (pandas:
//! `read_csv(path, comment="#")`), among them the motor-unit grouping and the yoke model
//! (`# yoke = analytic` or `joint`), so that [`RecordedRun::rig`] rebuilds the rig the run
//! used.

use crate::driver::FiberOutput;
use crate::error::{Result, TestbedError};
use crate::observer::{RunObserver, StepView};
use crate::rig::{Rig, RigOptions, YokeModel};
use crate::scene::FrameInfo;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// File name of the frame log inside a run folder.
pub const FRAMES_FILE: &str = "frames.csv";

/// Frames per second of simulated time the log records: a video renders afterwards at this
/// rate or any divisor of it (30, 20, 15, 12, 10, ...) from exactly the live frames' steps.
pub const RECORD_FPS: f64 = 60.0;

/// First line of the file: the format and its version.
const FORMAT_LINE: &str = "# hydromuscle-testbed frame log v1";

/// What a frame log says about its run.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameLogMeta {
    /// Scenario name (the overlay's title).
    pub name: String,
    /// Load at L, kg.
    pub load_mass: f64,
    /// Physics step, s.
    pub dt: f64,
    /// Initial elbow angle, rad.
    pub initial_angle: f64,
    /// Supply pressure P_S (top of the colour map), Pa.
    pub supply_pressure: f64,
    /// Frames per second of simulated time recorded.
    pub fps: f64,
    /// Fibers of the bundle.
    pub fibers: usize,
    /// Fibers per motor unit as the run plumbed them (the SEM: all on one valve); `None`
    /// in logs written before it was recorded (the sidecar's grouping is used).
    pub fibers_per_unit: Option<usize>,
    /// How the run's rig closed the Scotch yoke (`# yoke = analytic` or `joint`), so that a
    /// replay rebuilds that rig; `None` in logs written before it was recorded (the
    /// default rig, [`YokeModel::default`], is rebuilt).
    pub yoke: Option<YokeModel>,
}

/// One recorded frame.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameRecord {
    /// Elbow angle theta, rad.
    pub angle: f64,
    /// Carriage coordinate q, m.
    pub carriage: f64,
    /// Each fiber's tension (N), own length (m) and slack flag.
    pub outputs: Vec<FiberOutput>,
    /// The overlay's figures (its `time` is the frame's simulated time, s; its `title`
    /// the run's name).
    pub info: FrameInfo,
}

/// Writes `frames.csv` while a scenario runs (a [`RunObserver`]).
pub struct FrameLog {
    path: PathBuf,
    out: std::io::BufWriter<std::fs::File>,
    meta: FrameLogMeta,
    header_written: bool,
    frames: u64,
    row: String,
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> TestbedError + '_ {
    move |source| TestbedError::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn opt(row: &mut String, v: Option<f64>) {
    row.push(',');
    if let Some(v) = v {
        let _ = write!(row, "{v}");
    }
}

impl FrameLog {
    /// Creates `<run_dir>/frames.csv` for a run described by `meta`.
    pub fn create(run_dir: &Path, meta: FrameLogMeta) -> Result<Self> {
        crate::error::positive("frame log fps", meta.fps)?;
        let path = run_dir.join(FRAMES_FILE);
        let file = std::fs::File::create(&path).map_err(TestbedError::write(&path))?;
        Ok(Self {
            out: std::io::BufWriter::new(file),
            path,
            meta,
            header_written: false,
            frames: 0,
            row: String::new(),
        })
    }

    /// The log's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Frames written so far.
    pub fn frames(&self) -> u64 {
        self.frames
    }

    fn write_header(&mut self, units: usize) -> Result<()> {
        let m = &self.meta;
        let name = serde_json::to_string(&m.name).unwrap_or_else(|_| "\"\"".into());
        let mut h = format!(
            "{FORMAT_LINE}\n# name = {name}\n# load_mass_kg = {}\n# dt_s = {}\n\
             # initial_angle_rad = {}\n# supply_pressure_Pa = {}\n# record_fps = {}\n\
             # fibers = {}\n{}{}time_s,angle_rad,carriage_m",
            m.load_mass,
            m.dt,
            m.initial_angle,
            m.supply_pressure,
            m.fps,
            m.fibers,
            m.fibers_per_unit
                .map(|n| format!("# fibers_per_unit = {n}\n"))
                .unwrap_or_default(),
            m.yoke
                .map(|y| format!("# yoke = {y}\n"))
                .unwrap_or_default()
        );
        for k in 1..=m.fibers {
            let _ = write!(
                h,
                ",fiber{k}_tension_N,fiber{k}_own_length_m,fiber{k}_slack"
            );
        }
        for k in 1..=units {
            let _ = write!(h, ",unit{k}_pressure_Pa");
        }
        h.push_str(",reference_rad,recruitment_level,supply_power_W,efficiency\n");
        self.out
            .write_all(h.as_bytes())
            .map_err(TestbedError::write(&self.path))?;
        self.header_written = true;
        Ok(())
    }

    /// Appends one frame.
    pub fn write(&mut self, record: &FrameRecord) -> Result<()> {
        if record.outputs.len() != self.meta.fibers {
            return Err(TestbedError::invalid(
                "frame record fibers",
                record.outputs.len(),
                format!("the log has {} fibers", self.meta.fibers),
            ));
        }
        if !self.header_written {
            self.write_header(record.info.unit_pressures.len())?;
        }
        let mut row = std::mem::take(&mut self.row);
        row.clear();
        let _ = write!(
            row,
            "{},{},{}",
            record.info.time, record.angle, record.carriage
        );
        for o in &record.outputs {
            let _ = write!(row, ",{},{},{}", o.tension, o.own_length, o.slack as u8);
        }
        for p in &record.info.unit_pressures {
            let _ = write!(row, ",{p}");
        }
        let i = &record.info;
        for v in [
            i.reference,
            i.recruitment_level,
            i.supply_power,
            i.efficiency,
        ] {
            opt(&mut row, v);
        }
        row.push('\n');
        let result = self
            .out
            .write_all(row.as_bytes())
            .map_err(TestbedError::write(&self.path));
        self.row = row;
        result?;
        self.frames += 1;
        Ok(())
    }

    /// Flushes the file (a run without a single frame still gets its header).
    pub fn finish(mut self) -> Result<PathBuf> {
        if !self.header_written {
            self.write_header(0)?;
        }
        self.out.flush().map_err(TestbedError::write(&self.path))?;
        Ok(self.path)
    }
}

impl RunObserver for FrameLog {
    fn after_step(&mut self, view: &StepView<'_>) -> Result<()> {
        let half_step = 0.5 * view.rig.dt();
        let next = self.frames as f64 / self.meta.fps;
        if view.time + half_step < next {
            return Ok(());
        }
        let record = FrameRecord {
            angle: view.rig.arm_angle(),
            carriage: view.rig.carriage_position(),
            outputs: view.outputs.to_vec(),
            info: view.frame_info(),
        };
        self.write(&record)
    }
}

/// A frame log read back.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordedRun {
    /// The `frames.csv` file.
    pub path: PathBuf,
    /// Its metadata.
    pub meta: FrameLogMeta,
    /// Its frames in time order.
    pub frames: Vec<FrameRecord>,
}

fn bad(path: &Path, line: Option<usize>, message: impl Into<String>) -> TestbedError {
    TestbedError::Recording {
        path: path.to_path_buf(),
        line,
        message: message.into(),
    }
}

impl RecordedRun {
    /// Reads `<run_dir>/frames.csv` (errors name the file and the line).
    pub fn read(run_dir: &Path) -> Result<Self> {
        if !run_dir.is_dir() {
            return Err(bad(
                run_dir,
                None,
                "no such run folder (give the folder `hydromuscle-testbed run` wrote, \
                 e.g. runs/<scenario name>)",
            ));
        }
        let path = run_dir.join(FRAMES_FILE);
        if !path.is_file() {
            return Err(bad(
                run_dir,
                None,
                format!(
                    "the run folder has no {FRAMES_FILE} (it was written before frame logs \
                     existed, or the run did not get to its first step): run the scenario \
                     again with `hydromuscle-testbed run`"
                ),
            ));
        }
        let text = std::fs::read_to_string(&path).map_err(io(&path))?;
        Self::parse(&path, &text)
    }

    /// Parses the text of a frame log read from `path`.
    pub fn parse(path: &Path, text: &str) -> Result<Self> {
        let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l));
        match lines.next() {
            Some((_, l)) if l.trim_end() == FORMAT_LINE => {}
            Some((n, l)) => {
                return Err(bad(
                    path,
                    Some(n),
                    format!("expected `{FORMAT_LINE}`, found `{l}`"),
                ));
            }
            None => return Err(bad(path, None, "the file is empty")),
        }
        let mut keys: Vec<(usize, String, String)> = Vec::new();
        let header = loop {
            match lines.next() {
                Some((n, l)) if l.starts_with('#') => {
                    let Some((k, v)) = l[1..].split_once('=') else {
                        return Err(bad(path, Some(n), format!("`{l}` is not `# key = value`")));
                    };
                    keys.push((n, k.trim().to_string(), v.trim().to_string()));
                }
                Some((n, l)) => break (n, l),
                None => return Err(bad(path, None, "no column header after the metadata")),
            }
        };
        let get = |key: &str| {
            keys.iter()
                .find(|(_, k, _)| k == key)
                .map(|(n, _, v)| (*n, v.as_str()))
                .ok_or_else(|| bad(path, None, format!("metadata `{key}` is missing")))
        };
        let number = |key: &str| -> Result<f64> {
            let (n, v) = get(key)?;
            v.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| bad(path, Some(n), format!("`{key}` = `{v}` is not a number")))
        };
        let (n, name) = get("name")?;
        let name: String = serde_json::from_str(name)
            .map_err(|e| bad(path, Some(n), format!("`name` = `{name}`: {e}")))?;
        let (n, fibers) = get("fibers")?;
        let fibers: usize = fibers.parse().map_err(|_| {
            bad(
                path,
                Some(n),
                format!("`fibers` = `{fibers}` is not a count"),
            )
        })?;
        let fibers_per_unit = match get("fibers_per_unit") {
            Ok((n, v)) => Some(v.parse::<usize>().map_err(|_| {
                bad(
                    path,
                    Some(n),
                    format!("`fibers_per_unit` = `{v}` is not a count"),
                )
            })?),
            Err(_) => None,
        };
        let yoke = match get("yoke") {
            Ok((n, v)) => Some(
                v.parse::<YokeModel>()
                    .map_err(|e| bad(path, Some(n), format!("`yoke` = `{v}`: {e}")))?,
            ),
            Err(_) => None,
        };
        let meta = FrameLogMeta {
            name,
            fibers_per_unit,
            yoke,
            load_mass: number("load_mass_kg")?,
            dt: number("dt_s")?,
            initial_angle: number("initial_angle_rad")?,
            supply_pressure: number("supply_pressure_Pa")?,
            fps: number("record_fps")?,
            fibers,
        };
        for (key, v) in [
            ("dt_s", meta.dt),
            ("supply_pressure_Pa", meta.supply_pressure),
            ("record_fps", meta.fps),
        ] {
            if v <= 0.0 {
                return Err(bad(
                    path,
                    get(key)?.0.into(),
                    format!("`{key}` must be > 0"),
                ));
            }
        }
        let (hn, header) = header;
        let columns: Vec<&str> = header.split(',').map(str::trim).collect();
        let col = |name: &str| {
            columns
                .iter()
                .position(|c| *c == name)
                .ok_or_else(|| bad(path, Some(hn), format!("the header has no column `{name}`")))
        };
        let (c_time, c_angle, c_carriage) = (col("time_s")?, col("angle_rad")?, col("carriage_m")?);
        let fiber_cols = (1..=fibers)
            .map(|k| {
                Ok([
                    col(&format!("fiber{k}_tension_N"))?,
                    col(&format!("fiber{k}_own_length_m"))?,
                    col(&format!("fiber{k}_slack"))?,
                ])
            })
            .collect::<Result<Vec<_>>>()?;
        let unit_cols: Vec<usize> = (1..)
            .map_while(|k| {
                columns
                    .iter()
                    .position(|c| *c == format!("unit{k}_pressure_Pa"))
            })
            .collect();
        let optional = [
            col("reference_rad")?,
            col("recruitment_level")?,
            col("supply_power_W")?,
            col("efficiency")?,
        ];
        let mut frames = Vec::new();
        let mut last_time = f64::NEG_INFINITY;
        for (n, line) in lines {
            if line.trim().is_empty() {
                continue;
            }
            let cells: Vec<&str> = line.split(',').collect();
            if cells.len() != columns.len() {
                return Err(bad(
                    path,
                    Some(n),
                    format!("{} cells, the header has {}", cells.len(), columns.len()),
                ));
            }
            let cell = |c: usize| -> Result<f64> {
                cells[c]
                    .trim()
                    .parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| {
                        bad(
                            path,
                            Some(n),
                            format!("`{}` = `{}` is not a finite number", columns[c], cells[c]),
                        )
                    })
            };
            let maybe = |c: usize| -> Result<Option<f64>> {
                if cells[c].trim().is_empty() {
                    Ok(None)
                } else {
                    cell(c).map(Some)
                }
            };
            let time = cell(c_time)?;
            if time < last_time {
                return Err(bad(
                    path,
                    Some(n),
                    format!("time {time} s runs backwards (previous frame {last_time} s)"),
                ));
            }
            last_time = time;
            let outputs = fiber_cols
                .iter()
                .map(|&[t, l, s]| {
                    let slack = match cells[s].trim() {
                        "0" => false,
                        "1" => true,
                        other => {
                            return Err(bad(
                                path,
                                Some(n),
                                format!("`{}` = `{other}` must be 0 or 1", columns[s]),
                            ));
                        }
                    };
                    let own_length = cell(l)?;
                    if own_length <= 0.0 {
                        return Err(bad(
                            path,
                            Some(n),
                            format!("`{}` = {own_length} must be > 0", columns[l]),
                        ));
                    }
                    Ok(FiberOutput {
                        tension: cell(t)?,
                        own_length,
                        slack,
                    })
                })
                .collect::<Result<Vec<_>>>()?;
            let info = FrameInfo {
                title: meta.name.clone(),
                time,
                reference: maybe(optional[0])?,
                recruitment_level: maybe(optional[1])?,
                unit_pressures: unit_cols.iter().map(|&c| cell(c)).collect::<Result<_>>()?,
                supply_power: maybe(optional[2])?,
                efficiency: maybe(optional[3])?,
            };
            frames.push(FrameRecord {
                angle: cell(c_angle)?,
                carriage: cell(c_carriage)?,
                outputs,
                info,
            });
        }
        if frames.is_empty() {
            return Err(bad(path, None, "the log holds no frames"));
        }
        Ok(Self {
            path: path.to_path_buf(),
            meta,
            frames,
        })
    }

    /// The thesis rig the run used (its load, step and yoke model), to be posed frame by
    /// frame.
    pub fn rig(&self) -> Result<Rig> {
        let mut rig = Rig::thesis(RigOptions {
            yoke: self.meta.yoke.unwrap_or_default(),
            dt: self.meta.dt,
            load_mass: Some(self.meta.load_mass),
            initial_angle: Some(self.meta.initial_angle),
            ..RigOptions::default()
        })?;
        if rig.fiber_count() != self.meta.fibers {
            return Err(bad(
                &self.path,
                None,
                format!(
                    "the log has {} fibers, the thesis rig {}",
                    self.meta.fibers,
                    rig.fiber_count()
                ),
            ));
        }
        if let Some(n) = self.meta.fibers_per_unit {
            let source = format!("{} metadata fibers_per_unit", self.path.display());
            rig.regroup_motor_units(n, &source)?;
        }
        Ok(rig)
    }

    /// Indices of the frames a video at `fps` shows: frame k is the first recorded frame
    /// at or after t = k / fps (within half a step), as a live video picks the step; with
    /// `fps` a divisor of the recorded rate these are exactly the live video's instants.
    pub fn frames_for(&self, fps: f64) -> Result<Vec<usize>> {
        crate::error::positive("fps", fps)?;
        if fps > self.meta.fps * (1.0 + 1e-9) {
            return Err(TestbedError::invalid(
                "fps",
                fps,
                format!(
                    "the run recorded {} frames per second ({}); render at that rate or less",
                    self.meta.fps,
                    self.path.display()
                ),
            ));
        }
        let half_step = 0.5 * self.meta.dt;
        let mut out = Vec::new();
        let mut i = 0;
        for k in 0u64.. {
            let t = k as f64 / fps;
            while i < self.frames.len() && self.frames[i].info.time + half_step < t {
                i += 1;
            }
            if i == self.frames.len() {
                break;
            }
            out.push(i);
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn meta() -> FrameLogMeta {
        FrameLogMeta {
            name: "a \"quoted\", name".into(),
            load_mass: 4.54,
            dt: 1e-3,
            initial_angle: -0.4363323129985824,
            supply_pressure: 827_370.0,
            fps: RECORD_FPS,
            fibers: 2,
            fibers_per_unit: Some(2),
            yoke: Some(YokeModel::Joint),
        }
    }

    fn record(time: f64, pressures: Vec<f64>) -> FrameRecord {
        FrameRecord {
            angle: 0.1 + time,
            carriage: 0.0035 * time,
            outputs: vec![
                FiberOutput {
                    tension: 289.123456789,
                    own_length: 0.15185,
                    slack: false,
                },
                FiberOutput {
                    tension: 0.0,
                    own_length: 0.1778,
                    slack: true,
                },
            ],
            info: FrameInfo {
                title: meta().name,
                time,
                reference: Some(-0.1 / 3.0),
                recruitment_level: None,
                unit_pressures: pressures,
                supply_power: Some(123.456),
                efficiency: None,
            },
        }
    }

    #[test]
    fn a_written_log_reads_back_bit_for_bit() {
        let dir = tempfile::tempdir().unwrap();
        let mut log = FrameLog::create(dir.path(), meta()).unwrap();
        let recs: Vec<_> = (0..5)
            .map(|k| record(k as f64 / 60.0 + 1e-3, vec![6.1e5 + k as f64, 0.0]))
            .collect();
        for r in &recs {
            log.write(r).unwrap();
        }
        log.finish().unwrap();
        let run = RecordedRun::read(dir.path()).unwrap();
        assert_eq!(run.meta, meta());
        assert_eq!(run.frames, recs);
    }

    #[test]
    fn frames_for_a_divisor_rate_are_every_other_frame() {
        let dir = tempfile::tempdir().unwrap();
        let mut log = FrameLog::create(dir.path(), meta()).unwrap();
        // the steps a 60 fps clock picks at dt = 1 ms: first step at or after k / 60
        for k in 0..13 {
            let t = ((k as f64 / 60.0 - 0.5e-3) / 1e-3).ceil().max(1.0) * 1e-3;
            log.write(&record(t, vec![])).unwrap();
        }
        log.finish().unwrap();
        let run = RecordedRun::read(dir.path()).unwrap();
        assert_eq!(run.frames_for(30.0).unwrap(), vec![0, 2, 4, 6, 8, 10, 12]);
        assert_eq!(run.frames_for(60.0).unwrap(), (0..13).collect::<Vec<_>>());
        let e = run.frames_for(120.0).unwrap_err().to_string();
        assert!(e.contains("fps") && e.contains("recorded 60"), "{e}");
    }

    #[test]
    fn malformed_logs_name_the_file_and_the_line() {
        let dir = tempfile::tempdir().unwrap();
        let e = RecordedRun::read(dir.path()).unwrap_err().to_string();
        assert!(e.contains("has no frames.csv") && e.contains("run"), "{e}");
        let e = RecordedRun::read(&dir.path().join("nope"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("nope") && e.contains("no such run folder"),
            "{e}"
        );
        let mut log = FrameLog::create(dir.path(), meta()).unwrap();
        log.write(&record(0.001, vec![1.0])).unwrap();
        log.write(&record(0.018, vec![2.0])).unwrap();
        let path = log.finish().unwrap();
        let good = std::fs::read_to_string(&path).unwrap();
        let lines: Vec<&str> = good.lines().collect();
        let header_line = lines.iter().position(|l| !l.starts_with('#')).unwrap() + 1;
        let cases = [
            (
                good.replacen(",0.15185,", ",abc,", 1),
                header_line + 1,
                "abc",
            ),
            (
                good.replacen(",0.15185,0,", ",0.15185,2,", 2),
                header_line + 1,
                "must be 0 or 1",
            ),
            (
                format!("{good}0.5,1,2\n"),
                lines.len() + 1,
                "cells, the header has",
            ),
            (
                good.replace("# dt_s = 0.001", "# dt_s = fast"),
                4,
                "`dt_s` = `fast`",
            ),
            (
                good.replace("# yoke = joint", "# yoke = hinge"),
                10,
                "`yoke` = `hinge`",
            ),
            (
                good.replace("carriage_m", "q"),
                header_line,
                "no column `carriage_m`",
            ),
            (
                good.replace("0.018,", "0.0005,"),
                header_line + 2,
                "backwards",
            ),
        ];
        for (text, line, what) in cases {
            let e = RecordedRun::parse(&path, &text).unwrap_err().to_string();
            assert!(
                e.contains("frames.csv")
                    && e.contains(&format!("line {line}:"))
                    && e.contains(what),
                "expected line {line} and `{what}` in: {e}"
            );
        }
        let e = RecordedRun::parse(&path, "time_s\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 1") && e.contains("frame log v1"), "{e}");
        let header_only: String = lines[..header_line]
            .iter()
            .map(|l| format!("{l}\n"))
            .collect();
        let e = RecordedRun::parse(&path, &header_only)
            .unwrap_err()
            .to_string();
        assert!(e.contains("no frames"), "{e}");
    }

    #[test]
    fn a_replay_rebuilds_the_rig_with_the_yoke_model_the_run_used() {
        let dir = tempfile::tempdir().unwrap();
        for yoke in [YokeModel::Joint, YokeModel::Analytic] {
            let meta = FrameLogMeta {
                fibers: 6,
                fibers_per_unit: Some(2),
                yoke: Some(yoke),
                ..meta()
            };
            let mut log = FrameLog::create(dir.path(), meta).unwrap();
            let mut r = record(0.001, vec![1.0, 2.0, 3.0]);
            r.outputs = vec![r.outputs[0]; 6];
            log.write(&r).unwrap();
            let path = log.finish().unwrap();
            let text = std::fs::read_to_string(&path).unwrap();
            assert!(text.contains(&format!("# yoke = {yoke}\n")), "{text}");
            let run = RecordedRun::read(dir.path()).unwrap();
            assert_eq!(run.meta.yoke, Some(yoke));
            assert_eq!(run.rig().unwrap().yoke_model(), yoke);
            // a log written before the yoke was recorded rebuilds the default rig
            let old = text.replace(&format!("# yoke = {yoke}\n"), "");
            let run = RecordedRun::parse(&path, &old).unwrap();
            assert_eq!(run.meta.yoke, None);
            assert_eq!(run.rig().unwrap().yoke_model(), YokeModel::default());
        }
    }
}
