//! A frame log (`frames.csv`, [`crate::run::frames`]) read back: [`RecordedRun`], its
//! metadata and frames, every value as it was recorded; errors name the file and the line.

use crate::driver::FiberOutput;
use crate::error::{Result, TestbedError};
use crate::rig::{Rig, RigFiles, RigOptions, YokeModel};
use crate::run::frames::{FORMAT_LINE, FRAMES_FILE, FrameLogMeta, FrameRecord, io};
use crate::view::rig_scene::FrameInfo;
use std::path::{Path, PathBuf};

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
        check_format_line(path, lines.next())?;
        let (keys, (hn, header)) = read_metadata(path, &mut lines)?;
        let keys = Metadata { path, keys };
        let meta = keys.frame_log_meta()?;
        let columns: Vec<&str> = header.split(',').map(str::trim).collect();
        let cols = FrameColumns::find(path, hn, &columns, meta.fibers)?;
        let mut frames = Vec::new();
        let mut last_time = f64::NEG_INFINITY;
        for (n, line) in lines {
            if line.trim().is_empty() {
                continue;
            }
            let row = Row {
                path,
                n,
                columns: &columns,
                cells: line.split(',').collect(),
            };
            let record = row.record(&cols, &meta.name, last_time)?;
            last_time = record.info.time;
            frames.push(record);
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

    /// The rig the run used (its files, load, step and yoke model), to be posed frame by
    /// frame.
    pub fn rig(&self) -> Result<Rig> {
        let mut rig = Rig::open(
            self.meta.rig_files.as_ref(),
            RigOptions {
                yoke: self.meta.yoke.unwrap_or_default(),
                dt: self.meta.dt,
                load_mass: Some(self.meta.load_mass),
                initial_angle: Some(self.meta.initial_angle),
                ..RigOptions::default()
            },
        )?;
        if rig.fiber_count() != self.meta.fibers {
            return Err(bad(
                &self.path,
                None,
                format!(
                    "the log has {} fibers, the rig {}",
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

/// Checks the first line, numbered, is [`FORMAT_LINE`].
fn check_format_line(path: &Path, first: Option<(usize, &str)>) -> Result<()> {
    match first {
        Some((_, l)) if l.trim_end() == FORMAT_LINE => Ok(()),
        Some((n, l)) => Err(bad(
            path,
            Some(n),
            format!("expected `{FORMAT_LINE}`, found `{l}`"),
        )),
        None => Err(bad(path, None, "the file is empty")),
    }
}

/// The `# key = value` lines (line, key, value) and the column header after them.
type MetadataLines<'t> = (Vec<(usize, String, String)>, (usize, &'t str));

/// Reads the `# key = value` lines up to the column header.
fn read_metadata<'t>(
    path: &Path,
    lines: &mut impl Iterator<Item = (usize, &'t str)>,
) -> Result<MetadataLines<'t>> {
    let mut keys = Vec::new();
    loop {
        match lines.next() {
            Some((n, l)) if l.starts_with('#') => {
                let Some((k, v)) = l[1..].split_once('=') else {
                    return Err(bad(path, Some(n), format!("`{l}` is not `# key = value`")));
                };
                keys.push((n, k.trim().to_string(), v.trim().to_string()));
            }
            Some((n, l)) => return Ok((keys, (n, l))),
            None => return Err(bad(path, None, "no column header after the metadata")),
        }
    }
}

/// The metadata lines of a frame log, read key by key.
struct Metadata<'p> {
    path: &'p Path,
    keys: Vec<(usize, String, String)>,
}

impl Metadata<'_> {
    /// The line and value of `key`.
    fn get(&self, key: &str) -> Result<(usize, &str)> {
        self.keys
            .iter()
            .find(|(_, k, _)| k == key)
            .map(|(n, _, v)| (*n, v.as_str()))
            .ok_or_else(|| bad(self.path, None, format!("metadata `{key}` is missing")))
    }

    /// The finite number `key`.
    fn number(&self, key: &str) -> Result<f64> {
        let (n, v) = self.get(key)?;
        v.parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| {
                bad(
                    self.path,
                    Some(n),
                    format!("`{key}` = `{v}` is not a number"),
                )
            })
    }

    /// The count `key`, if given.
    fn count(&self, key: &str) -> Result<Option<usize>> {
        match self.get(key) {
            Ok((n, v)) => Some(v.parse::<usize>().map_err(|_| {
                bad(
                    self.path,
                    Some(n),
                    format!("`{key}` = `{v}` is not a count"),
                )
            }))
            .transpose(),
            Err(_) => Ok(None),
        }
    }

    /// The rig's files (`urdf` and `muscles`, JSON strings; both or neither).
    fn rig_files(&self) -> Result<Option<RigFiles>> {
        let path_of = |key: &str| -> Result<Option<PathBuf>> {
            let Ok((n, v)) = self.get(key) else {
                return Ok(None);
            };
            serde_json::from_str::<String>(v)
                .map(|p| Some(PathBuf::from(p)))
                .map_err(|e| bad(self.path, Some(n), format!("`{key}` = `{v}`: {e}")))
        };
        match (path_of("urdf")?, path_of("muscles")?) {
            (Some(urdf), Some(muscles)) => Ok(Some(RigFiles { urdf, muscles })),
            (None, None) => Ok(None),
            _ => Err(bad(
                self.path,
                None,
                "metadata `urdf` and `muscles` come together (the rig's two files)",
            )),
        }
    }

    /// What the log says about its run; the step, supply pressure and rate must be > 0.
    fn frame_log_meta(&self) -> Result<FrameLogMeta> {
        let path = self.path;
        let (n, name) = self.get("name")?;
        let name: String = serde_json::from_str(name)
            .map_err(|e| bad(path, Some(n), format!("`name` = `{name}`: {e}")))?;
        let (n, fibers) = self.get("fibers")?;
        let fibers: usize = fibers.parse().map_err(|_| {
            bad(
                path,
                Some(n),
                format!("`fibers` = `{fibers}` is not a count"),
            )
        })?;
        let fibers_per_unit = self.count("fibers_per_unit")?;
        let yoke = match self.get("yoke") {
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
            rig_files: self.rig_files()?,
            load_mass: self.number("load_mass_kg")?,
            dt: self.number("dt_s")?,
            initial_angle: self.number("initial_angle_rad")?,
            supply_pressure: self.number("supply_pressure_Pa")?,
            fps: self.number("record_fps")?,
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
                    self.get(key)?.0.into(),
                    format!("`{key}` must be > 0"),
                ));
            }
        }
        Ok(meta)
    }
}

/// Where a frame's figures are among the header's columns.
struct FrameColumns {
    time: usize,
    angle: usize,
    carriage: usize,
    /// Per fiber: tension, own length, slack.
    fibers: Vec<[usize; 3]>,
    units: Vec<usize>,
    /// Reference, recruitment level, supply power, efficiency.
    optional: [usize; 4],
    /// Positive work and fluid energy so far (absent in logs written before them).
    energies: Option<[usize; 2]>,
}

impl FrameColumns {
    /// The columns of `fibers` fibers in the header `columns` (line `hn`).
    fn find(path: &Path, hn: usize, columns: &[&str], fibers: usize) -> Result<Self> {
        let col = |name: &str| {
            columns
                .iter()
                .position(|c| *c == name)
                .ok_or_else(|| bad(path, Some(hn), format!("the header has no column `{name}`")))
        };
        let (time, angle, carriage) = (col("time_s")?, col("angle_rad")?, col("carriage_m")?);
        let fibers = (1..=fibers)
            .map(|k| {
                Ok([
                    col(&format!("fiber{k}_tension_N"))?,
                    col(&format!("fiber{k}_own_length_m"))?,
                    col(&format!("fiber{k}_slack"))?,
                ])
            })
            .collect::<Result<Vec<_>>>()?;
        let units: Vec<usize> = (1..)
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
        let energies = match (col("positive_work_J"), col("fluid_energy_J")) {
            (Ok(w), Ok(e)) => Some([w, e]),
            _ => None,
        };
        Ok(Self {
            time,
            angle,
            carriage,
            fibers,
            units,
            optional,
            energies,
        })
    }
}

/// One frame's line `n`, split into cells.
struct Row<'a> {
    path: &'a Path,
    n: usize,
    columns: &'a [&'a str],
    cells: Vec<&'a str>,
}

impl Row<'_> {
    fn bad(&self, message: String) -> TestbedError {
        bad(self.path, Some(self.n), message)
    }

    /// The finite number in cell `c`.
    fn cell(&self, c: usize) -> Result<f64> {
        self.cells[c]
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| {
                self.bad(format!(
                    "`{}` = `{}` is not a finite number",
                    self.columns[c], self.cells[c]
                ))
            })
    }

    /// The number in cell `c`, `None` when it is empty.
    fn maybe(&self, c: usize) -> Result<Option<f64>> {
        if self.cells[c].trim().is_empty() {
            Ok(None)
        } else {
            self.cell(c).map(Some)
        }
    }

    /// A fiber's output from its tension, own length and slack cells.
    fn fiber(&self, [t, l, s]: [usize; 3]) -> Result<FiberOutput> {
        let slack = match self.cells[s].trim() {
            "0" => false,
            "1" => true,
            other => {
                return Err(self.bad(format!("`{}` = `{other}` must be 0 or 1", self.columns[s])));
            }
        };
        let own_length = self.cell(l)?;
        if own_length <= 0.0 {
            return Err(self.bad(format!("`{}` = {own_length} must be > 0", self.columns[l])));
        }
        Ok(FiberOutput {
            tension: self.cell(t)?,
            own_length,
            slack,
        })
    }

    /// The frame of this row of a run named `title`, later than `last_time` s.
    fn record(&self, cols: &FrameColumns, title: &str, last_time: f64) -> Result<FrameRecord> {
        if self.cells.len() != self.columns.len() {
            return Err(self.bad(format!(
                "{} cells, the header has {}",
                self.cells.len(),
                self.columns.len()
            )));
        }
        let time = self.cell(cols.time)?;
        if time < last_time {
            return Err(self.bad(format!(
                "time {time} s runs backwards (previous frame {last_time} s)"
            )));
        }
        let outputs = cols
            .fibers
            .iter()
            .map(|&f| self.fiber(f))
            .collect::<Result<Vec<_>>>()?;
        let info = FrameInfo {
            title: title.to_string(),
            time,
            reference: self.maybe(cols.optional[0])?,
            recruitment_level: self.maybe(cols.optional[1])?,
            unit_pressures: cols
                .units
                .iter()
                .map(|&c| self.cell(c))
                .collect::<Result<_>>()?,
            supply_power: self.maybe(cols.optional[2])?,
            efficiency: self.maybe(cols.optional[3])?,
        };
        Ok(FrameRecord {
            angle: self.cell(cols.angle)?,
            carriage: self.cell(cols.carriage)?,
            outputs,
            info,
            energies: match cols.energies {
                Some([w, e]) => match (self.maybe(w)?, self.maybe(e)?) {
                    (Some(w), Some(e)) => Some([w, e]),
                    _ => None,
                },
                None => None,
            },
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::run::frames::{FrameLog, RECORD_FPS};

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
            rig_files: None,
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
            energies: Some([1.0 / 3.0, 2.5 + time]),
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
                rig_files: None,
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
