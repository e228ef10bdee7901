//! A run folder's Rerun recording read back with the pinned SDK's reader
//! (`python -m hydromuscle_recording.readback`, the project's `.venv`): it holds one
//! time point per frame of `frames.csv`, each fiber's line strip equals the shape the
//! testbed draws from the frame log (rig posed, buckled polylines recomputed) at three
//! chosen frames, the arm angle equals `timeseries.csv` to its printed precision; and
//! `view` on a folder without `frames.csv`, with a truncated one or one of an older
//! version fails with the file and line and writes nothing.
//!
//! Needs the project's `.venv` with rerun-sdk (./scripts/setup.sh); fails, naming it,
//! without.

use hydromuscle_testbed::rig::buckling::{BucklingParams, BundleShaper};
use hydromuscle_testbed::scenario::Scenario;
use hydromuscle_testbed::view::replay::Replay;
use hydromuscle_testbed::view::rerun_recording::{
    RECORDING_FILE, RecordingTarget, write_recording, writer_python,
};
use std::path::{Path, PathBuf};

fn out_dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("testbed-rerun")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The buckling demonstration (units 2 and 3 slack and bowed), 0.5 s.
fn run_folder(name: &str) -> PathBuf {
    let mut s = Scenario::from_file(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/buckling_demo_constant.toml"),
    )
    .unwrap();
    s.duration = 0.5;
    s.no_plots = true;
    let out = out_dir(name);
    s.run_observed(&out, None).unwrap();
    out.join(&s.name)
}

/// `(times, values)` of `component` of `entity` in `rrd`, read back by the SDK.
fn read_back(rrd: &Path, entity: &str, component: &str) -> (Vec<f64>, serde_json::Value) {
    let out = std::process::Command::new(writer_python().unwrap())
        .args(["-m", "hydromuscle_recording.readback"])
        .arg(rrd)
        .args([entity, component])
        .env("RERUN_ANALYTICS", "0")
        .output()
        .expect("the readback runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let times = v["times"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t.as_f64().unwrap())
        .collect();
    (times, v["values"].clone())
}

fn csv_column(path: &Path, name: &str) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let c = header.iter().position(|h| *h == name).unwrap();
    lines
        .map(|l| l.split(',').nth(c).unwrap().to_string())
        .collect()
}

#[test]
fn a_recording_holds_the_frame_log_s_frames_shapes_and_time_series() {
    let run = run_folder("readback");
    let rrd = run.join(RECORDING_FILE);
    write_recording(
        &run,
        &RecordingTarget {
            file: Some(rrd.clone()),
            ..RecordingTarget::default()
        },
    )
    .unwrap();
    let mut replay = Replay::open(&run).unwrap();
    let frames = replay.run.frames.len();
    let shaper = {
        let (rig, _, _) = replay.pose(0).unwrap();
        BundleShaper::new(rig, BucklingParams::default()).unwrap()
    };
    for fiber in [1, 3, 6] {
        let (times, strips) = read_back(
            &rrd,
            &format!("bundle/fiber[{fiber}]"),
            "LineStrips3D:strips",
        );
        assert_eq!(
            times.len(),
            frames,
            "one time point per frame of frames.csv"
        );
        for (t, f) in times.iter().zip(&replay.run.frames) {
            assert!((t - f.info.time).abs() < 1e-9, "{t} vs {}", f.info.time);
        }
        for i in [0, frames / 2, frames - 1] {
            let (rig, chords, record) = replay.pose(i).unwrap();
            let shapes = shaper.shapes(rig, chords, &record.outputs).unwrap();
            let want = &shapes[fiber - 1];
            if i == frames - 1 {
                assert_eq!(
                    want.slack,
                    fiber > 2,
                    "the demo's units 2 and 3 are buckled"
                );
            }
            let got = strips[i][0].as_array().unwrap();
            assert_eq!(got.len(), want.points.len(), "fiber {fiber} frame {i}");
            for (g, w) in got.iter().zip(&want.points) {
                for (k, w) in [w.x, w.y, w.z].into_iter().enumerate() {
                    // stored as f32
                    let g = g[k].as_f64().unwrap();
                    assert!((g - w).abs() < 1e-6, "fiber {fiber} frame {i}: {g} vs {w}");
                }
            }
        }
    }
    let (times, angles) = read_back(&rrd, "series/arm.angle", "Scalars:scalars");
    let printed = csv_column(&run.join("timeseries.csv"), "angle_deg");
    assert_eq!(times.len(), printed.len());
    for (a, p) in angles.as_array().unwrap().iter().zip(&printed) {
        assert_eq!(&format!("{:.6}", a[0].as_f64().unwrap()), p);
    }
}

#[test]
fn view_names_the_file_and_line_of_a_folder_it_cannot_record_and_writes_nothing() {
    let run = run_folder("bad");
    let frames = run.join("frames.csv");
    let text = std::fs::read_to_string(&frames).unwrap();
    let bin = env!("CARGO_BIN_EXE_hydromuscle-testbed");
    let view = |expect: &str| {
        let out = std::process::Command::new(bin)
            .args(["view", "--no-open"])
            .arg(&run)
            .output()
            .unwrap();
        let e = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && e.contains(expect), "{e}");
        assert!(!run.join(RECORDING_FILE).exists(), "nothing written");
        let left: Vec<_> = std::fs::read_dir(&run)
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().contains("rrd"))
            .collect();
        assert!(left.is_empty(), "{left:?}");
    };
    // truncated: the last row cut in the middle of a number
    let cut = text.trim_end().rfind(',').unwrap();
    std::fs::write(&frames, &text[..cut]).unwrap();
    let last = text[..cut].lines().count();
    view(&format!("frames.csv line {last}"));
    // an older version's format line
    std::fs::write(&frames, text.replacen("frame log v1", "frame log v0", 1)).unwrap();
    view("frames.csv line 1");
    std::fs::remove_file(&frames).unwrap();
    view("has no frames.csv");
}
