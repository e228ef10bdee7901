//! The renderer over a long run and at its edges: a long render reuses its buffers and
//! does not grow, the MP4 is H.264 with every frame and decodes (ffprobe/ffmpeg), bad input
//! is a typed error naming the parameter, and `WGPU_BACKEND` picks the backend.

mod common;

use common::*;
use hydromuscle_render::demo::{self, DemoState};
use hydromuscle_render::{
    Camera, Image, RenderError, RenderSettings, Renderer, VideoSettings, VideoWriter,
};

fn rss_bytes() -> u64 {
    let s = std::fs::read_to_string("/proc/self/statm").unwrap();
    s.split_whitespace().nth(1).unwrap().parse::<u64>().unwrap() * 4096
}

#[test]
fn a_long_render_reuses_its_buffers_and_does_not_grow() {
    let mut r = renderer();
    let cam = Camera::orbit(0.4);
    let mut frame = Image::default();
    let n = 400;
    let (mut allocs_after_warmup, mut rss_after_warmup) = (0, 0);
    for k in 0..n {
        let scene = demo::demo_scene(&demo::demo_animation(k as f32 / 30.0, n as f32 / 30.0));
        r.render_into(&scene, &cam, &mut frame).unwrap();
        if k == 49 {
            allocs_after_warmup = r.stats().buffer_allocations;
            rss_after_warmup = rss_bytes();
        }
    }
    let stats = r.stats();
    assert_eq!(
        stats.buffer_allocations, allocs_after_warmup,
        "GPU buffers were created during the render"
    );
    let growth = rss_bytes() as i64 - rss_after_warmup as i64;
    eprintln!(
        "{n} frames: {} GPU buffers, RSS {} MiB, growth over the last {} frames {} KiB",
        stats.buffer_allocations,
        rss_bytes() >> 20,
        n - 50,
        growth / 1024
    );
    assert!(
        growth < 16 << 20,
        "RSS grew by {} KiB over {} frames",
        growth / 1024,
        n - 50
    );
}

fn ffprobe(args: &[&str], file: &std::path::Path) -> String {
    let out = std::process::Command::new("ffprobe")
        .args(["-v", "error"])
        .args(args)
        .arg(file)
        .output()
        .unwrap_or_else(|e| {
            panic!(
                "ffprobe could not be run ({e}): the video test needs Debian's ffmpeg package \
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

#[test]
fn the_mp4_is_h264_with_every_frame_and_decodes() {
    let mut r = renderer();
    let path = out_dir().join("arm_lift_test.mp4");
    let fps = 30.0;
    let n = 45;
    let mut video = VideoWriter::create(&path, VideoSettings::hd(fps)).unwrap();
    let mut frame = Image::default();
    let mut frame_30 = Image::default();
    for k in 0..n {
        let scene = demo::demo_scene(&demo::demo_animation(k as f32 / fps, n as f32 / fps));
        r.render_into(&scene, &Camera::side_view(), &mut frame)
            .unwrap();
        video.push(&frame).unwrap();
        if k == 30 {
            frame_30 = frame.clone();
        }
    }
    let stats = video.finish().unwrap();
    eprintln!("wrote {}: {stats:?}", path.display());
    assert_eq!(stats.frames, n);
    let info = ffprobe(
        &[
            "-select_streams",
            "v:0",
            "-count_frames",
            "-show_entries",
            "stream=codec_name,width,height,nb_read_frames,avg_frame_rate:format=duration",
            "-of",
            "default=noprint_wrappers=1",
        ],
        &path,
    );
    let field = |k: &str| {
        info.lines()
            .find_map(|l| l.strip_prefix(&format!("{k}=")))
            .unwrap_or_else(|| panic!("ffprobe gave no {k}: {info}"))
            .to_string()
    };
    assert_eq!(field("codec_name"), "h264");
    assert_eq!(field("width"), "1280");
    assert_eq!(field("height"), "720");
    assert_eq!(field("nb_read_frames"), n.to_string());
    assert_eq!(field("avg_frame_rate"), "30/1");
    let duration: f64 = field("duration").parse().unwrap();
    assert!(
        (duration - n as f64 / fps as f64).abs() < 0.05,
        "duration {duration} s"
    );
    // a full decode reports no errors
    let dec = std::process::Command::new("ffmpeg")
        .args(["-v", "error", "-i"])
        .arg(&path)
        .args(["-f", "null", "-"])
        .output()
        .expect("ffmpeg (Debian package ffmpeg) runs");
    assert!(
        dec.status.success() && dec.stderr.is_empty(),
        "decode errors: {}",
        String::from_utf8_lossy(&dec.stderr)
    );
    // frame 30 (mid-motion, a P frame) decodes to what was rendered: no colour shift,
    // no blocks left behind by the moving arm
    let raw = std::process::Command::new("ffmpeg")
        .args(["-v", "error", "-i"])
        .arg(&path)
        .args([
            "-vf",
            "select=eq(n\\,30)",
            "-frames:v",
            "1",
            "-f",
            "rawvideo",
            "-pix_fmt",
            "rgb24",
            "-",
        ])
        .output()
        .expect("ffmpeg runs");
    assert_eq!(
        raw.stdout.len(),
        (W * H * 3) as usize,
        "{}",
        String::from_utf8_lossy(&raw.stderr)
    );
    let mut worst_block = 0.0f64;
    let mut sq = 0.0f64;
    // pixels of the plain background (far from any edge in the render) that decode
    // visibly off: leftovers of skipped blocks show up here
    let mut background_off = 0;
    for by in 0..H / 16 {
        for bx in 0..W / 16 {
            let mut err = 0.0f64;
            for y in by * 16..by * 16 + 16 {
                for x in bx * 16..bx * 16 + 16 {
                    let a = frame_30.pixel(x, y).unwrap();
                    let i = ((y * W + x) * 3) as usize;
                    let flat = (x.saturating_sub(3)..(x + 4).min(W)).all(|xx| {
                        (y.saturating_sub(3)..(y + 4).min(H))
                            .all(|yy| is_background(frame_30.pixel(xx, yy).unwrap()))
                    });
                    if flat && (0..3).any(|k| (a[k] as i32 - raw.stdout[i + k] as i32).abs() > 24) {
                        background_off += 1;
                    }
                    for (k, &ak) in a.iter().take(3).enumerate() {
                        let d = ak as f64 - raw.stdout[i + k] as f64;
                        err += d * d;
                    }
                }
            }
            sq += err;
            worst_block = worst_block.max((err / (16.0 * 16.0 * 3.0)).sqrt());
        }
    }
    let psnr = 10.0 * (255.0f64.powi(2) / (sq / (W * H * 3) as f64)).log10();
    eprintln!(
        "decoded frame 30: PSNR {psnr:.1} dB, worst 16x16 block RMS error {worst_block:.1}, \
         {background_off} background pixels off by more than 24"
    );
    assert!(
        background_off < 20,
        "{background_off} background pixels decode visibly off (speckles)"
    );
    assert!(psnr > 35.0, "PSNR {psnr:.1} dB");
    assert!(
        worst_block < 20.0,
        "a 16x16 block is off by RMS {worst_block:.1}"
    );
}

#[test]
fn bad_input_is_a_typed_error_naming_the_parameter() {
    let mut r = renderer();
    let mut scene = demo::demo_scene(&DemoState::default());
    scene.fibers[2].polyline[5][1] = f32::NAN;
    match r.render(&scene, &Camera::side_view()) {
        Err(RenderError::InvalidParameter { parameter, .. }) => {
            assert_eq!(parameter, "fibers[2].polyline[5][1]")
        }
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
    let mut scene = demo::demo_scene(&DemoState::default());
    scene.fibers[0].radius = hydromuscle_render::FiberRadius::PerPoint(vec![0.006; 3]);
    let e = r.render(&scene, &Camera::side_view()).unwrap_err();
    assert!(e.to_string().contains("fibers[0].radius"), "{e}");
    let cam = Camera {
        up: [0.0, 1.0, 0.0],
        eye: [0.0, -1.0, 0.0],
        target: [0.0, 0.0, 0.0],
        ..Camera::side_view()
    };
    let e = r
        .render(&demo::demo_scene(&DemoState::default()), &cam)
        .unwrap_err();
    assert!(e.to_string().contains("camera.up"), "{e}");
    let e = VideoWriter::create(
        out_dir().join("odd.mp4"),
        VideoSettings {
            width: 641,
            ..VideoSettings::hd(30.0)
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("video width"), "{e}");
    let mut v = VideoWriter::create(
        out_dir().join("mismatch.mp4"),
        VideoSettings {
            width: 640,
            height: 360,
            ..VideoSettings::hd(30.0)
        },
    )
    .unwrap();
    let e = v.push(&Image::new(1280, 720)).unwrap_err();
    assert!(e.to_string().contains("frame size"), "{e}");
}

/// Run in a child process by the test below, with `WGPU_BACKEND` set.
#[test]
#[ignore = "run by backend_selection_follows_wgpu_backend in a child process"]
fn child_backend_probe() {
    match Renderer::new(RenderSettings {
        width: 64,
        height: 64,
        msaa_samples: 4,
        fxaa: false,
        ..RenderSettings::HD
    }) {
        Ok(r) => println!("PROBE backend={:?}", r.backend()),
        Err(e) => println!("PROBE error={e}"),
    }
}

fn probe(backend: &str) -> String {
    let out = std::process::Command::new(std::env::current_exe().unwrap())
        .args(["--ignored", "--exact", "child_backend_probe", "--nocapture"])
        .env("WGPU_BACKEND", backend)
        .output()
        .unwrap();
    let s = String::from_utf8_lossy(&out.stdout).to_string();
    s.lines()
        .find_map(|l| l.strip_prefix("PROBE ").map(str::to_string))
        .unwrap_or_else(|| panic!("child printed no probe line: {s}"))
}

#[test]
fn backend_selection_follows_wgpu_backend() {
    assert_eq!(probe("gl"), "backend=Gl");
    // a backend this build does not have: no adapter, and the error names the packages
    let e = probe("metal");
    assert!(e.starts_with("error=no graphics adapter"), "{e}");
    assert!(
        e.contains("mesa-vulkan-drivers libvulkan1") && e.contains("libgl1-mesa-dri"),
        "{e}"
    );
    // Vulkan works where lavapipe is installed; say so rather than fail where it is not
    let vk = probe("vulkan");
    if vk.starts_with("error=") {
        eprintln!(
            "NOTE: no Vulkan adapter here ({vk}); install mesa-vulkan-drivers libvulkan1 to cover it"
        );
    } else {
        assert_eq!(vk, "backend=Vulkan");
    }
}
