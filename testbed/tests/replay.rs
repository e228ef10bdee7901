//! Rendering afterwards from a run folder: the frames rebuilt from `frames.csv` (rig posed
//! from the URDF and the recorded angle and carriage coordinate, buckled shapes recomputed
//! from the recorded own lengths, overlay from the recorded figures) match the frames a
//! live run rendered at the same instants; the CLI renders a run folder and names what is
//! missing in one without a frame log. Images land in `target/tmp/testbed-replay/`.

use hydromuscle_render::Image;
use hydromuscle_testbed::Result;
use hydromuscle_testbed::run::frames::{FRAMES_FILE, RECORD_FPS};
use hydromuscle_testbed::run::observer::{RunObserver, StepView};
use hydromuscle_testbed::scenario::{DriverSpec, Scenario};
use hydromuscle_testbed::view::recorder::{VideoOptions, VideoRecorder};
use hydromuscle_testbed::view::replay::Replay;
use hydromuscle_testbed::view::rig_scene::CameraPreset;
use std::path::{Path, PathBuf};

fn out_dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("testbed-replay")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A video recorder that keeps a copy of every frame it renders.
struct Keep {
    rec: VideoRecorder,
    frames: Vec<(f64, Image)>,
}

impl RunObserver for Keep {
    fn after_step(&mut self, view: &StepView<'_>) -> Result<()> {
        let before = self.rec.frames();
        self.rec.after_step(view)?;
        if self.rec.frames() > before {
            self.frames.push((
                view.time,
                self.rec.last_frame().expect("drawn on this thread").clone(),
            ));
        }
        Ok(())
    }
}

/// Peak signal-to-noise ratio of two RGB images, dB (infinite when equal), and the
/// number of pixels that differ at all.
fn psnr(a: &Image, b: &Image) -> (f64, usize) {
    assert_eq!((a.width, a.height), (b.width, b.height));
    let (mut se, mut differ) = (0.0f64, 0usize);
    for y in 0..a.height {
        for x in 0..a.width {
            let (p, q) = (a.pixel(x, y).unwrap(), b.pixel(x, y).unwrap());
            let mut any = false;
            for k in 0..3 {
                let d = p[k] as f64 - q[k] as f64;
                se += d * d;
                any |= d != 0.0;
            }
            differ += any as usize;
        }
    }
    let mse = se / (3.0 * a.width as f64 * a.height as f64);
    let db = if mse == 0.0 {
        f64::INFINITY
    } else {
        10.0 * (255.0f64 * 255.0 / mse).log10()
    };
    (db, differ)
}

fn falling_arm() -> Scenario {
    let mut s = Scenario::from_file(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/buckling_demo_constant.toml"),
    )
    .unwrap();
    // 80 % of m g L / R: the arm sinks about 10 deg in 0.3 s, the carriage and the
    // slack fibers' chords move with it
    s.duration = 0.3;
    if let DriverSpec::Constant {
        tension_fraction, ..
    } = &mut s.driver
    {
        *tension_fraction = 0.8;
    }
    s
}

#[test]
fn frames_rendered_from_the_run_folder_match_the_live_frames() {
    let dir = out_dir("live_vs_replay");
    let s = falling_arm();
    let options = |sub: &str| VideoOptions {
        fps: 20.0,
        width: 320,
        height: 240,
        msaa: 4,
        camera: CameraPreset::Bundle,
        frames_dir: Some(dir.join(sub)),
        ..VideoOptions::default()
    };
    let mut live = Keep {
        rec: VideoRecorder::new(options("live"), s.supply_pressure()).unwrap(),
        frames: Vec::new(),
    };
    s.run_observed(&dir, Some(&mut live)).unwrap();
    let run_dir = dir.join(&s.name);
    assert!(run_dir.join(FRAMES_FILE).is_file());
    // t = 0, 0.05, ..., 0.3 s
    assert_eq!(live.frames.len(), 7);

    let mut replay = Replay::open(&run_dir).unwrap();
    assert_eq!(replay.run.meta.fps, RECORD_FPS);
    assert_eq!(replay.run.meta.name, s.name);
    let picks = replay.run.frames_for(20.0).unwrap();
    assert_eq!(picks.len(), live.frames.len());
    let mut rec = VideoRecorder::new(options("replay"), s.supply_pressure()).unwrap();
    let first_angle = replay.run.frames[0].angle;
    let last_angle = replay.run.frames.last().unwrap().angle;
    assert!(
        (first_angle - last_angle).to_degrees() > 3.0,
        "the arm must move for the check to mean anything: {first_angle} -> {last_angle} rad"
    );
    let mut worst = f64::INFINITY;
    for ((t, live_frame), i) in live.frames.iter().zip(picks) {
        let (rig, chords, record) = replay.pose(i).unwrap();
        assert_eq!(record.info.time, *t, "frame {i} is the live frame's step");
        rec.push_frame(rig, chords, &record.outputs, &record.info)
            .unwrap();
        let (db, differ) = psnr(live_frame, rec.last_frame().expect("drawn on this thread"));
        eprintln!("t = {t:.3} s: PSNR {db:.1} dB, {differ} pixels differ");
        worst = worst.min(db);
    }
    let v = rec.finish().unwrap();
    assert_eq!(v.pngs.len(), 7);
    assert!(worst > 40.0, "worst PSNR {worst:.1} dB (must be > 40 dB)");
}

#[test]
fn the_cli_renders_a_run_folder_and_names_a_missing_frame_log() {
    let dir = out_dir("cli");
    let s = falling_arm();
    s.run(&dir).unwrap();
    let run_dir = dir.join(&s.name);
    let exe = env!("CARGO_BIN_EXE_hydromuscle-testbed");
    // as on a headless machine without a session: no XDG_RUNTIME_DIR, every backend
    // enumerated (the Vulkan probe made libwayland complain about the variable)
    let out = std::process::Command::new(exe)
        .arg("render")
        .arg(&run_dir)
        .args(["--width", "160", "--height", "120", "--msaa", "1"])
        .args(["--fps", "10", "--png-every", "0.1"])
        .env_remove("XDG_RUNTIME_DIR")
        .env_remove("WGPU_BACKEND")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "render failed: {stderr}");
    assert!(
        !stderr.contains("XDG_RUNTIME_DIR"),
        "the private runtime folder must silence Mesa's line: {stderr}"
    );
    let pngs = std::fs::read_dir(run_dir.join("frames")).unwrap().count();
    // frames at 0, 0.1, 0.2, 0.3 s
    assert_eq!(pngs, 4, "{}", String::from_utf8_lossy(&out.stdout));

    // a folder without frames.csv: a failure that says what is missing and what to do
    std::fs::remove_file(run_dir.join(FRAMES_FILE)).unwrap();
    let out = std::process::Command::new(exe)
        .arg("render")
        .arg(&run_dir)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        stderr.contains("frames.csv") && stderr.contains(&s.name) && stderr.contains("run"),
        "{stderr}"
    );
    // a frame rate above the recorded one is refused before anything is rendered
    s.run(&dir).unwrap();
    let out = std::process::Command::new(exe)
        .arg("render")
        .arg(&run_dir)
        .args(["--fps", "120"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && stderr.contains("fps"), "{stderr}");
}

#[test]
#[ignore = "needs the packaged archives (scripts/build-fmu.sh)"]
fn a_lift_through_the_fmu_replays_with_its_pressures_and_overlay() {
    let dir = out_dir("fmu_lift");
    let mut s = Scenario::from_file(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/ch2_lift_4.54kg_vr.toml"),
    )
    .unwrap();
    s.duration = 0.6;
    s.measure_from = 0.0;
    let fmu_dir = std::env::var_os("HYDROMUSCLE_FMU_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../build/fmu"));
    if let DriverSpec::Fmu { archive, .. } = &mut s.driver {
        *archive = fmu_dir.join("HydraulicMuscleBundle-fmi3.fmu");
    }
    let options = |sub: &str| VideoOptions {
        fps: 30.0,
        width: 480,
        height: 270,
        msaa: 4,
        frames_dir: Some(dir.join(sub)),
        png_every: Some(0.2),
        ..VideoOptions::default()
    };
    let mut live = Keep {
        rec: VideoRecorder::new(options("live"), s.supply_pressure()).unwrap(),
        frames: Vec::new(),
    };
    s.run_observed(&dir, Some(&mut live)).unwrap();
    let mut replay = Replay::open(&dir.join(&s.name)).unwrap();
    let last = replay.run.frames.last().unwrap().clone();
    // the FMU reports three unit pressures, the reference, the level and the supply power
    assert_eq!(last.info.unit_pressures.len(), 3, "{last:?}");
    assert!(last.info.reference.is_some() && last.info.recruitment_level.is_some());
    assert!(last.info.supply_power.is_some());
    assert!(
        last.info.unit_pressures.iter().any(|&p| p > 1e5),
        "{last:?}"
    );
    let picks = replay.run.frames_for(30.0).unwrap();
    assert_eq!(picks.len(), live.frames.len());
    let mut rec = VideoRecorder::new(options("replay"), s.supply_pressure()).unwrap();
    for ((t, live_frame), i) in live.frames.iter().zip(picks) {
        let (rig, chords, record) = replay.pose(i).unwrap();
        assert_eq!(record.info.time, *t);
        rec.push_frame(rig, chords, &record.outputs, &record.info)
            .unwrap();
        let (db, differ) = psnr(live_frame, rec.last_frame().expect("drawn on this thread"));
        assert!(
            db > 40.0,
            "t = {t:.3} s: PSNR {db:.1} dB ({differ} pixels differ)"
        );
    }
    rec.finish().unwrap();
}

#[test]
fn a_pose_recorded_a_little_past_a_stop_replays_and_a_wild_one_is_refused() {
    use hydromuscle_testbed::rig::{Rig, RigOptions};
    let mut rig = Rig::thesis(RigOptions::default()).unwrap();
    let d = rig.elbow_dynamics();
    let r = rig.sidecar().arm.lever_arm;
    // the stops are stiff constraints: a run can record an angle 0.1 deg past one
    let theta = d.lower - 0.1f64.to_radians();
    rig.set_pose(theta, r * theta.sin()).unwrap();
    assert!((rig.arm_angle() - theta).abs() < 1e-6);
    let e = rig
        .set_pose(d.lower - 0.2, r * d.lower.sin())
        .unwrap_err()
        .to_string();
    assert!(e.contains("theta") && e.contains("elbow limits"), "{e}");
    let e = rig.set_pose(0.0, 0.5).unwrap_err().to_string();
    assert!(e.contains("carriage") && e.contains("limits"), "{e}");
}
