//! Rendering during a run: a scenario run with `VideoRecorder` writes an H.264 MP4 that
//! ffprobe reads back with every frame, and PNG frames that show the rig where the
//! physics put it (the load's centre, projected through the run's camera, is the load's
//! red). The PNGs and MP4s land in `target/tmp/testbed-video/` so they can be opened.
//!
//! The FMU test needs the packaged archive (`scripts/build-fmu.sh`, or
//! `HYDROMUSCLE_FMU_DIR`) and is ignored by default like the other end-to-end tests.

use hydromuscle_render::Image;
use hydromuscle_testbed::rig::{Rig, RigOptions};
use hydromuscle_testbed::scenario::Scenario;
use hydromuscle_testbed::view::recorder::{VideoOptions, VideoRecorder};
use hydromuscle_testbed::view::rig_scene::{CameraPreset, SceneBuilder};
use std::path::{Path, PathBuf};

fn out_dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("testbed-video")
        .join(name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The thesis rig with 2.27 kg held at +5 deg by unit 1's constant tensions (units 2 and 3
/// slack), after five steps.
fn held_rig() -> hydromuscle_testbed::Testbed<hydromuscle_testbed::ConstantTension> {
    use hydromuscle_testbed::{ConstantTension, Testbed};
    let load = 2.27;
    let rig = Rig::thesis(RigOptions {
        load_mass: Some(load),
        initial_angle: Some(5f64.to_radians()),
        ..RigOptions::default()
    })
    .unwrap();
    let f = rig.sidecar().static_tension(load, rig.gravity());
    let driver = ConstantTension::recruited(f, 6, 2, 1, 0.1778).unwrap();
    let mut tb = Testbed::new(rig, driver).unwrap();
    tb.run(5).unwrap();
    tb
}

fn last_angle_deg(run_dir: &Path) -> f64 {
    let csv = std::fs::read_to_string(run_dir.join("timeseries.csv")).unwrap();
    let last = csv.lines().last().unwrap();
    last.split(',').nth(1).unwrap().parse().unwrap()
}

/// The load's red at the projected load centre of a rig at `angle_deg`.
fn assert_load_where_the_angle_says(
    frame: &Image,
    camera: CameraPreset,
    angle_deg: f64,
    load: f64,
    time: f64,
) {
    let rig = Rig::thesis(RigOptions {
        load_mass: Some(load),
        initial_angle: Some(angle_deg.to_radians()),
        ..RigOptions::default()
    })
    .unwrap();
    let builder = SceneBuilder::new(&rig, 827e3).unwrap();
    let cam = builder.camera(camera, time, frame.width as f32 / frame.height as f32);
    let p = rig.load_pose().translation;
    let px = cam
        .project(p.to_array(), frame.width, frame.height)
        .expect("load centre inside the image");
    let c = frame.pixel(px[0] as u32, px[1] as u32).unwrap();
    assert!(
        c[0] > 150 && c[1] < 80 && c[2] < 80,
        "pixel {px:?} at the load centre (arm at {angle_deg:.2} deg) is {c:?}, not the load's red"
    );
    // and 15 deg higher the arm's load would sit somewhere else: not red there
    let rig_up = Rig::thesis(RigOptions {
        load_mass: Some(load),
        initial_angle: Some((angle_deg + 15.0).to_radians()),
        ..RigOptions::default()
    })
    .unwrap();
    let q = rig_up.load_pose().translation;
    let qx = cam
        .project(q.to_array(), frame.width, frame.height)
        .unwrap();
    let d = frame.pixel(qx[0] as u32, qx[1] as u32).unwrap();
    assert!(
        !(d[0] > 150 && d[1] < 80 && d[2] < 80),
        "pixel {qx:?} 15 deg above the arm is red too ({d:?}): the check cannot tell"
    );
}

fn ffprobe(file: &Path) -> String {
    let out = std::process::Command::new("ffprobe")
        .args(["-v", "error", "-select_streams", "v:0", "-count_frames"])
        .args([
            "-show_entries",
            "stream=codec_name,width,height,nb_read_frames",
            "-of",
            "default=noprint_wrappers=1",
        ])
        .arg(file)
        .output()
        .unwrap_or_else(|e| {
            panic!(
                "ffprobe could not be run ({e}): install Debian's ffmpeg package \
                 (`apt-get install -y ffmpeg`, in scripts/setup.sh)"
            )
        });
    assert!(
        out.status.success(),
        "ffprobe failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn field(info: &str, k: &str) -> String {
    info.lines()
        .find_map(|l| l.strip_prefix(&format!("{k}=")))
        .unwrap_or_else(|| panic!("ffprobe gave no {k}: {info}"))
        .to_string()
}

#[test]
fn buckling_demo_frames_show_the_arm_where_the_physics_put_it() {
    let dir = out_dir("buckling_demo");
    let mut s = Scenario::from_file(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/buckling_demo_constant.toml"),
    )
    .unwrap();
    s.duration = 0.3;
    let options = VideoOptions {
        video: Some(dir.join("video.mp4")),
        fps: 10.0,
        width: 320,
        height: 240,
        msaa: 1,
        frames_dir: Some(dir.join("frames")),
        png_every: Some(0.1),
        ..VideoOptions::default()
    };
    let mut rec = VideoRecorder::new(options, s.supply_pressure()).unwrap();
    s.run_observed(&dir, Some(&mut rec)).unwrap();
    let frame = rec.last_frame().expect("drawn on this thread").clone();
    let camera = rec.camera();
    let v = rec.finish().unwrap();
    // frames at t = 0, 0.1, 0.2, 0.3 s; PNGs at the same times
    assert_eq!(v.frames, 4);
    assert_eq!(v.video_frames, 4);
    assert_eq!(v.pngs.len(), 4, "{:?}", v.pngs);
    assert!(v.pngs.iter().all(|p| p.is_file()));
    let angle = last_angle_deg(&dir.join(&s.name));
    assert_load_where_the_angle_says(&frame, camera, angle, s.load_mass, s.duration);
    let info = ffprobe(&dir.join("video.mp4"));
    assert_eq!(field(&info, "codec_name"), "h264");
    assert_eq!(field(&info, "nb_read_frames"), "4");
}

fn fmu_archive() -> PathBuf {
    let dir = std::env::var_os("HYDROMUSCLE_FMU_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../build/fmu"));
    let path = dir.join("HydraulicMuscleBundle-fmi3.fmu");
    assert!(
        path.is_file(),
        "missing {}: run scripts/build-fmu.sh (or set HYDROMUSCLE_FMU_DIR)",
        path.display()
    );
    path
}

#[test]
#[ignore = "needs the packaged archives (scripts/build-fmu.sh)"]
fn lift_through_the_fmu_renders_an_mp4_and_frames() {
    let dir = out_dir("ch2_lift_short");
    let mut s = Scenario::from_file(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/ch2_lift_4.54kg_vr.toml"),
    )
    .unwrap();
    s.duration = 0.5;
    s.measure_from = 0.0;
    if let hydromuscle_testbed::scenario::DriverSpec::Fmu { archive, .. } = &mut s.driver {
        *archive = fmu_archive();
    }
    let options = VideoOptions {
        video: Some(dir.join("video.mp4")),
        fps: 20.0,
        width: 320,
        height: 240,
        msaa: 4,
        frames_dir: Some(dir.join("frames")),
        png_every: Some(0.25),
        ..VideoOptions::default()
    };
    let mut rec = VideoRecorder::new(options, s.supply_pressure()).unwrap();
    s.run_observed(&dir, Some(&mut rec)).unwrap();
    let frame = rec.last_frame().expect("drawn on this thread").clone();
    let camera = rec.camera();
    let v = rec.finish().unwrap();
    eprintln!("{v:?}");
    // frames at t = 0, 0.05, ..., 0.5 s
    assert_eq!(v.frames, 11);
    assert_eq!(v.video_frames, 11);
    assert_eq!(v.pngs.len(), 3, "{:?}", v.pngs);
    let angle = last_angle_deg(&dir.join(&s.name));
    assert_load_where_the_angle_says(&frame, camera, angle, s.load_mass, s.duration);
    let info = ffprobe(&dir.join("video.mp4"));
    assert_eq!(field(&info, "codec_name"), "h264");
    assert_eq!(field(&info, "width"), "320");
    assert_eq!(field(&info, "height"), "240");
    assert_eq!(field(&info, "nb_read_frames"), "11");
}

#[test]
fn a_unit_s_fibers_change_colour_with_its_pressure_and_only_there() {
    use hydromuscle_testbed::view::rig_scene::FrameInfo;
    let tb = held_rig();
    let options = VideoOptions {
        frames_dir: Some(out_dir("pressure_colour")),
        width: 480,
        height: 360,
        msaa: 1,
        camera: CameraPreset::Bundle,
        ..VideoOptions::default()
    };
    let mut rec = VideoRecorder::new(options, 827e3).unwrap();
    let mut info = FrameInfo {
        unit_pressures: vec![0.0, 0.0, 0.0],
        ..FrameInfo::default()
    };
    let low = rec
        .render_frame(tb.rig(), tb.chords(), tb.outputs(), &info)
        .unwrap()
        .clone();
    info.unit_pressures[0] = 827e3;
    let high = rec
        .render_frame(tb.rig(), tb.chords(), tb.outputs(), &info)
        .unwrap()
        .clone();
    let dir = out_dir("pressure_colour");
    low.write_png(dir.join("unit1_0bar.png")).unwrap();
    high.write_png(dir.join("unit1_8.27bar.png")).unwrap();
    // the pixels that changed are unit 1's fibers (0 and 1): inside their projected
    // bounding box, and yellow (the top of viridis) at the supply pressure
    let builder = SceneBuilder::new(tb.rig(), 827e3).unwrap();
    let cam = builder.camera(CameraPreset::Bundle, 0.0, 480.0 / 360.0);
    // the overlay prints the pressures too: its box is left out
    let overlay = builder
        .scene(tb.rig(), tb.chords(), tb.outputs(), &info)
        .unwrap()
        .overlay;
    let [ox, oy, ow, oh] = rec
        .renderer()
        .expect("drawn on this thread")
        .overlay_rect(&overlay)
        .unwrap();
    let in_overlay = |x: u32, y: u32| x >= ox && x < ox + ow && y >= oy && y < oy + oh;
    let (mut x0, mut x1, mut y0, mut y1) = (f32::MAX, f32::MIN, f32::MAX, f32::MIN);
    for c in &tb.chords()[0..2] {
        for p in [c.upper, c.lower] {
            let q = cam
                .project([p.x as f32, p.y as f32, p.z as f32], 480, 360)
                .unwrap();
            (x0, x1, y0, y1) = (x0.min(q[0]), x1.max(q[0]), y0.min(q[1]), y1.max(q[1]));
        }
    }
    let margin = 16.0;
    let (mut changed, mut outside, mut yellow) = (0, 0, 0);
    for y in 0..360 {
        for x in 0..480 {
            let (a, b) = (low.pixel(x, y).unwrap(), high.pixel(x, y).unwrap());
            let d: i32 = (0..3).map(|k| (a[k] as i32 - b[k] as i32).abs()).sum();
            if d > 30 && !in_overlay(x, y) {
                changed += 1;
                let (xf, yf) = (x as f32, y as f32);
                if xf < x0 - margin || xf > x1 + margin || yf < y0 - margin || yf > y1 + margin {
                    outside += 1;
                }
                if b[0] > 150 && b[1] > 150 && b[2] < 110 {
                    yellow += 1;
                }
            }
        }
    }
    assert!(
        changed > 400,
        "only {changed} pixels changed with the pressure"
    );
    assert_eq!(
        outside, 0,
        "{outside} changed pixels lie outside unit 1's fibers"
    );
    assert!(
        yellow * 2 > changed,
        "{yellow} of {changed} changed pixels are yellow at the supply pressure"
    );
}

/// Symptom: the default camera showed the six-fiber bundle at about
/// 50 x 140 px of a 1280 x 720 frame, with the overlay over the rig. Cause: one whole-rig
/// view, overlay on top. Fix: the default `side` layout puts the whole rig in the left 60
/// % and a close-up of the bundle (the `bundle` camera) in a framed inset on the right,
/// with the overlay under the inset, off the rig. Checked by what a viewer sees: the
/// pixels that change when unit 1 is pressurised (its two fibers) are over 4 times more
/// in the inset than in the whole-rig view (5.5x at 720p when written; the old default
/// view drew the whole bundle on ~50 x 140 px), the bundle spans most of the inset's height,
/// and the overlay region overlaps neither the inset nor the rig.
#[test]
fn the_default_view_shows_the_bundle_large_and_off_the_overlay() {
    use hydromuscle_testbed::view::rig_scene::FrameInfo;
    let tb = held_rig();
    let (w, h) = (1280u32, 720u32);
    let dir = out_dir("default_view");
    let options = VideoOptions {
        frames_dir: Some(dir.clone()),
        width: w,
        height: h,
        msaa: 1,
        ..VideoOptions::default()
    };
    assert_eq!(options.camera, CameraPreset::Side, "the default camera");
    let mut rec = VideoRecorder::new(options, 827e3).unwrap();
    let mut info = FrameInfo {
        unit_pressures: vec![0.0, 0.0, 0.0],
        ..FrameInfo::default()
    };
    let low = rec
        .render_frame(tb.rig(), tb.chords(), tb.outputs(), &info)
        .unwrap()
        .clone();
    info.unit_pressures[0] = 827e3;
    let high = rec
        .render_frame(tb.rig(), tb.chords(), tb.outputs(), &info)
        .unwrap()
        .clone();
    high.write_png(dir.join("side_720p.png")).unwrap();
    let ([ix, iy, iw, ih], [rx, ry, rw, rh]) = rec.inset_layout().expect("side has an inset");
    let inside = |x: u32, y: u32, [ax, ay, aw, ah]: [u32; 4]| {
        x >= ax && x < ax + aw && y >= ay && y < ay + ah
    };
    let inset = [ix, iy, iw, ih];
    let region = [rx, ry, rw, rh];
    // the layout: inset right of the rig's 60 %, overlay under it, all inside the frame
    assert!(ix as f32 >= 0.6 * w as f32 && ix + iw <= w && iy + ih <= h);
    assert!(ry >= iy + ih && rx + rw <= w && ry + rh <= h);
    let (mut in_inset, mut in_rig, mut in_region) = (0, 0, 0);
    for y in 0..h {
        for x in 0..w {
            let (a, b) = (low.pixel(x, y).unwrap(), high.pixel(x, y).unwrap());
            let d: i32 = (0..3).map(|k| (a[k] as i32 - b[k] as i32).abs()).sum();
            if d <= 30 {
                continue;
            }
            if inside(x, y, inset) {
                in_inset += 1;
            } else if inside(x, y, region) {
                in_region += 1; // the overlay's pressure figures
            } else {
                in_rig += 1;
            }
        }
    }
    eprintln!("unit 1's fibers: {in_inset} px in the inset, {in_rig} px in the whole-rig view");
    assert!(
        in_rig > 50,
        "the whole-rig view still shows the fibers ({in_rig} px)"
    );
    assert!(
        in_inset > 4 * in_rig && in_inset > 8000,
        "the inset shows unit 1's fibers on {in_inset} px (whole rig: {in_rig} px)"
    );
    assert!(
        in_region > 0,
        "the overlay under the inset prints the new pressure"
    );
    // the fibers (attachment point to attachment point) span over half the inset's
    // height (234 of 414 px when written)
    let builder = SceneBuilder::new(tb.rig(), 827e3).unwrap();
    let cam = builder.camera(CameraPreset::Bundle, 0.0, iw as f32 / ih as f32);
    let (mut y0, mut y1) = (f32::MAX, f32::MIN);
    for c in tb.chords() {
        for p in [c.upper, c.lower] {
            let q = cam
                .project([p.x as f32, p.y as f32, p.z as f32], iw, ih)
                .expect("the bundle is inside the inset");
            (y0, y1) = (y0.min(q[1]), y1.max(q[1]));
        }
    }
    assert!(
        y1 - y0 > 0.5 * ih as f32 && y0 >= 0.0 && y1 <= ih as f32,
        "the bundle spans {y0:.0}..{y1:.0} px of the inset's {ih}"
    );
    // the whole rig (its projected bounding box in the side view) is left of the overlay
    let side = builder.camera(CameraPreset::Side, 0.0, w as f32 / h as f32);
    let load = tb.rig().world.bodies[tb.rig().bodies().load].translation();
    let q = side.project(load.to_array(), w, h).unwrap();
    assert!(q[0] < rx as f32, "the load at {q:?} is under the overlay");
}

/// Symptom: at 320 x 240 the side
/// layout's overlay column was too narrow and its lines were cut ("unit pressures 4."),
/// the inset a thumbnail. Fix: a frame whose right column cannot hold the overlay's lines
/// is drawn with the `wide` camera (one whole-rig view, overlay top left), said by
/// `VideoRecorder::camera`.
#[test]
fn a_frame_too_small_for_the_side_layout_gets_the_wide_view() {
    let dir = out_dir("small_side");
    for (w, h, want) in [
        (1920, 1080, CameraPreset::Side),
        (1280, 720, CameraPreset::Side),
        (960, 540, CameraPreset::Side),
        (320, 240, CameraPreset::Wide),
        (320, 180, CameraPreset::Wide),
    ] {
        let rec = VideoRecorder::new(
            VideoOptions {
                frames_dir: Some(dir.clone()),
                width: w,
                height: h,
                msaa: 1,
                ..VideoOptions::default()
            },
            827e3,
        )
        .unwrap();
        assert_eq!(rec.camera(), want, "{w} x {h}");
        assert_eq!(rec.inset_layout().is_some(), want == CameraPreset::Side);
    }
}

/// The command line's overlapped video (`VideoOptions::overlap`: the renderers on a
/// render thread behind a one-frame queue) writes the very frames the run's own thread
/// draws: every PNG byte-identical, the MP4s byte-identical (on the render thread each
/// frame's pixels move to the encoder and the next frame is drawn into a recycled buffer:
/// a pixel left stale would show here).
#[test]
fn frames_drawn_on_the_render_thread_are_the_frames_drawn_inline() {
    let mut s = Scenario::from_file(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/buckling_demo_constant.toml"),
    )
    .unwrap();
    s.duration = 0.3;
    let mut pngs = Vec::new();
    let mut mp4s = Vec::new();
    for overlap in [false, true] {
        let dir = out_dir(&format!("overlap_{overlap}"));
        let options = VideoOptions {
            video: Some(dir.join("video.mp4")),
            fps: 20.0,
            width: 320,
            height: 240,
            frames_dir: Some(dir.join("frames")),
            overlap,
            ..VideoOptions::default()
        };
        let mut rec = VideoRecorder::new(options, s.supply_pressure()).unwrap();
        assert_eq!(rec.last_frame().is_some(), !overlap);
        s.run_observed(&dir, Some(&mut rec)).unwrap();
        let v = rec.finish().unwrap();
        assert_eq!(v.frames, 7);
        assert_eq!(v.video_frames, 7);
        let bytes: Vec<Vec<u8>> = v.pngs.iter().map(|p| std::fs::read(p).unwrap()).collect();
        pngs.push(bytes);
        mp4s.push(std::fs::read(dir.join("video.mp4")).unwrap());
    }
    assert!(mp4s[0] == mp4s[1], "the MP4 differs on the render thread");
    assert_eq!(pngs[0].len(), 7);
    for (k, (a, b)) in pngs[0].iter().zip(&pngs[1]).enumerate() {
        assert!(a == b, "frame {k} differs on the render thread");
    }
}
