//! A run folder as a Rerun recording (`.rrd`): the writer is the project's Python package
//! `recording/` (`python -m hydromuscle_recording`, on the pinned `rerun-sdk` of the
//! project's `.venv`), which reads `frames.csv`, `timeseries.csv` and `summary.json` by
//! column name. This side gives it what only the testbed can compute: each recorded
//! frame's fiber shapes, exactly as the renderer draws them (the rig posed from the frame
//! log, a taut fiber straight between its attachment points, a slack one along its buckled
//! polyline, [`crate::rig::buckling`]), one JSON line a frame on the writer's standard
//! input (the format is `recording/hydromuscle_recording/shapes.py`'s).
//!
//! The frame log is read and checked first ([`Replay::open`]: errors name the file and
//! line), so a folder that cannot be recorded leaves nothing; the writer makes the file
//! under a hidden name and renames it when it is complete.

use crate::error::{Result, TestbedError};
use crate::rig::buckling::{BucklingParams, BundleShaper};
use crate::view::replay::Replay;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// File name of a run folder's recording.
pub const RECORDING_FILE: &str = "recording.rrd";

/// First line's format tag of the shape stream.
const SHAPES_FORMAT: &str = "hydromuscle fiber shapes v1";

/// The Python that has the writer: `$HYDROMUSCLE_PYTHON`, else the project's `.venv`
/// (beside the workspace this binary was built from, then in the current folder).
pub fn writer_python() -> Result<PathBuf> {
    if let Some(p) = std::env::var_os("HYDROMUSCLE_PYTHON") {
        return Ok(PathBuf::from(p));
    }
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    let built = manifest
        .parent()
        .unwrap_or(manifest)
        .join(".venv/bin/python");
    let here = PathBuf::from(".venv/bin/python");
    [built.clone(), here]
        .into_iter()
        .find(|p| p.is_file())
        .ok_or_else(|| {
            TestbedError::Rerun(format!(
                "no writer: {} not found; recordings need the project's .venv with \
                 rerun-sdk 0.36.3 and recording/ (run ./scripts/setup.sh), or \
                 HYDROMUSCLE_PYTHON set to such a Python",
                built.display()
            ))
        })
}

/// Each recorded frame's fiber shapes of the run in `run_dir`, as JSON lines.
pub fn shape_stream(run_dir: &Path, urdf: &Path) -> Result<String> {
    let mut replay = Replay::open(run_dir)?;
    let frames = replay.run.frames.len();
    let fibers = replay.run.meta.fibers;
    let shaper = {
        let (rig, _, _) = replay.pose(0)?;
        BundleShaper::new(rig, BucklingParams::default())?
    };
    let head = serde_json::json!({
        "format": SHAPES_FORMAT, "frames": frames, "fibers": fibers, "urdf": urdf,
    });
    let mut out = format!("{head}\n");
    for i in 0..frames {
        let (rig, chords, record) = replay.pose(i)?;
        let shapes = shaper.shapes(rig, chords, &record.outputs)?;
        let points: Vec<Vec<f64>> = shapes
            .iter()
            .map(|s| s.points.iter().flat_map(|p| [p.x, p.y, p.z]).collect())
            .collect();
        let slack: Vec<u8> = shapes.iter().map(|s| s.slack as u8).collect();
        let line = serde_json::json!({ "t": record.info.time, "fibers": points, "slack": slack });
        out.push_str(&line.to_string());
        out.push('\n');
    }
    Ok(out)
}

/// Where the recording goes.
#[derive(Clone, Debug, Default)]
pub struct RecordingTarget {
    /// The `.rrd` file to write.
    pub file: Option<PathBuf>,
    /// A viewer's gRPC URL to send it to (`rerun+http://127.0.0.1:9876/proxy`).
    pub connect: Option<String>,
    /// The scenario file, shown as text in the recording.
    pub scenario: Option<PathBuf>,
}

/// Writes the recording of the run folder `run_dir`; returns what the writer printed.
pub fn write_recording(run_dir: &Path, target: &RecordingTarget) -> Result<String> {
    let python = writer_python()?;
    // the rig's URDF as the run used it (compiled in), for the viewer's URDF loader
    let urdf = std::env::temp_dir().join(format!("hydromuscle-arm-{}.urdf", std::process::id()));
    std::fs::write(&urdf, crate::rig::THESIS_URDF).map_err(TestbedError::write(&urdf))?;
    let result =
        shape_stream(run_dir, &urdf).and_then(|s| run_writer(&python, run_dir, target, &s));
    let _ = std::fs::remove_file(&urdf);
    result
}

fn run_writer(
    python: &Path,
    run_dir: &Path,
    target: &RecordingTarget,
    shapes: &str,
) -> Result<String> {
    // the package must be there before its input is fed (a writer that is not there
    // would close the pipe under a write); it reads all its input before anything else
    let probe = Command::new(python)
        .args(["-c", "import hydromuscle_recording.shapes"])
        .output()
        .map_err(|e| TestbedError::Rerun(format!("writer {}: {e}", python.display())))?;
    if !probe.status.success() {
        return Err(TestbedError::Rerun(format!(
            "{} has no recording/ package (run ./scripts/setup.sh): {}",
            python.display(),
            String::from_utf8_lossy(&probe.stderr).trim()
        )));
    }
    let mut cmd = Command::new(python);
    cmd.args(["-m", "hydromuscle_recording", "write"])
        .arg(run_dir)
        .env("RERUN_ANALYTICS", "0");
    if let Some(f) = &target.file {
        cmd.arg("--out").arg(f);
    }
    if let Some(c) = &target.connect {
        cmd.arg("--connect").arg(c);
    }
    if let Some(s) = &target.scenario {
        cmd.arg("--scenario").arg(s);
    }
    let failed =
        |e: std::io::Error| TestbedError::Rerun(format!("writer {}: {e}", python.display()));
    let mut child = cmd
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(failed)?;
    let mut stdin = child.stdin.take().expect("stdin is piped");
    let fed = stdin.write_all(shapes.as_bytes());
    drop(stdin);
    let out = child.wait_with_output().map_err(failed)?;
    let stderr = String::from_utf8_lossy(&out.stderr);
    if !out.status.success() {
        return Err(TestbedError::Rerun(format!(
            "the writer failed ({}): {}",
            out.status,
            stderr.trim()
        )));
    }
    fed.map_err(failed)?;
    Ok(String::from_utf8_lossy(&out.stdout).trim().to_string())
}
