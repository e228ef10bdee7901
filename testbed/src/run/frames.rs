//! The frame log of a run, `frames.csv` in its run folder: what the renderer needs to draw
//! the rig afterwards ([`crate::view::replay`]), sampled at [`RECORD_FPS`] frames per second of
//! simulated time at the instants a live video takes its frames (the first step that
//! reaches t = k / fps).
//!
//! Each row holds the time, the elbow angle theta and the carriage coordinate q (the two
//! free coordinates of the URDF tree: every body's pose follows from them), each fiber's
//! tension, own length and slack flag (the buckled shape of a slack fiber is recomputed
//! from them with [`crate::rig::buckling`]), each motor unit's gauge pressure and the overlay's
//! figures: reference angle, recruitment level, supply power P_S Q_S and the efficiency so
//! far (Eq 2.16), then the positive mechanical work (Eq 2.19) and the supplied fluid energy
//! (Eq 2.20) so far (appended after the others, so that every earlier column keeps its
//! place). Numbers are written in Rust's shortest round-trip form, so a row reads
//! back to the very values that were recorded; an empty cell is a value the driver does not
//! report. The leading `# key = value` lines carry the run's metadata (pandas:
//! `read_csv(path, comment="#")`), among them the motor-unit grouping and the yoke model
//! (`# yoke = analytic` or `joint`), so that a replay (`RecordedRun::rig`,
//! `recorded.rs`) rebuilds the rig the run used.

use crate::driver::FiberOutput;
use crate::error::{Result, TestbedError};
use crate::rig::{RigFiles, YokeModel};
use crate::run::observer::{RunObserver, StepView};
use crate::view::rig_scene::FrameInfo;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// File name of the frame log inside a run folder.
pub const FRAMES_FILE: &str = "frames.csv";

/// Frames per second of simulated time the log records: a video renders afterwards at this
/// rate or any divisor of it (30, 20, 15, 12, 10, ...) from exactly the live frames' steps.
pub const RECORD_FPS: f64 = 60.0;

/// First line of the file: the format and its version.
pub(crate) const FORMAT_LINE: &str = "# hydromuscle-testbed frame log v1";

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
    /// The URDF and sidecar the run's rig was built from (`# urdf = "..."`,
    /// `# muscles = "..."`, JSON strings); `None` for the thesis's arm compiled in (no
    /// such lines).
    pub rig_files: Option<RigFiles>,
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
    /// Positive mechanical work since t = 0 (Eq 2.19), J, and supplied fluid energy since
    /// t = 0 (Eq 2.20), J; `None` in logs written before they were recorded.
    pub energies: Option<[f64; 2]>,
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

/// An I/O error on `path`.
pub(crate) fn io(path: &Path) -> impl FnOnce(std::io::Error) -> TestbedError + '_ {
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
        if let Some(f) = &m.rig_files {
            // before the column header, which the format string ends with
            let at = h.rfind('\n').map_or(0, |i| i + 1);
            let quoted = |p: &Path| {
                serde_json::to_string(&p.to_string_lossy()).unwrap_or_else(|_| "\"\"".into())
            };
            let lines = format!(
                "# urdf = {}\n# muscles = {}\n",
                quoted(&f.urdf),
                quoted(&f.muscles)
            );
            h.insert_str(at, &lines);
        }
        for k in 1..=m.fibers {
            let _ = write!(
                h,
                ",fiber{k}_tension_N,fiber{k}_own_length_m,fiber{k}_slack"
            );
        }
        for k in 1..=units {
            let _ = write!(h, ",unit{k}_pressure_Pa");
        }
        h.push_str(",reference_rad,recruitment_level,supply_power_W,efficiency");
        h.push_str(",positive_work_J,fluid_energy_J\n");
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
        for k in 0..2 {
            opt(&mut row, record.energies.map(|e| e[k]));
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
        self.end()?;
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
            energies: Some([view.work_so_far, view.fluid_energy_so_far]),
        };
        self.write(&record)
    }

    /// Writes the header if no frame did, and flushes the file.
    fn end(&mut self) -> Result<()> {
        if !self.header_written {
            self.write_header(0)?;
        }
        self.out.flush().map_err(TestbedError::write(&self.path))
    }
}
