//! The video pipeline's speed at 1280 x 720, each figure beside the render without
//! anti-aliasing in the same run, with the machine's load (`/proc/loadavg`) before and
//! after:
//!
//! 1. per stage, on the demo arm lift (`hydromuscle_render::demo`), for each anti-aliasing
//!    mode (`fxaa`, `msaa4`, `none`) on each available backend: scene build, submit (mesh
//!    build, upload, passes recorded and submitted), wait (the rasteriser drawing the scene
//!    and the AA pass until the read-back buffer maps: the AA's cost is this column's
//!    excess over `none`), copy (rows out of the mapped buffer, through the CPU FXAA pass
//!    where FXAA runs on the CPU, overlay painted); render
//!    alone one frame at a time and with two frames in flight; render + encode;
//!    encode alone (RGBA -> YUV -> H.264 -> MP4 on the encoder thread);
//! 2. the whole pipeline, physics + FMU + render + encode, as `scripts/run.sh`'s video:
//!    the chapter 2 lift (4.54 kg, VR) through the FMI 3 archive, the `side` layout (rig
//!    and bundle inset), rendered while it runs, for each mode, drawn on the run's thread
//!    and on a render thread (`VideoOptions::overlap`, the command line's way), beside
//!    the same run with no video; with the CPU time per frame of all threads (the
//!    physics, the renderer and llvmpipe's threads, the encoder), which on shared cores
//!    says more than the wall time.
//!
//! `cargo run --release -p hydromuscle-testbed --example render_bench -- [frames] [seconds]`
//! (defaults 150 demo frames, 6 s of the lift; the lift needs `scripts/build-fmu.sh`,
//! or `HYDROMUSCLE_FMU_DIR`).

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use hydromuscle_render::{
    Antialiasing, Camera, FxaaStage, GpuContext, Image, RenderSettings, Renderer, VideoSettings,
    VideoWriter, demo, wgpu,
};
use hydromuscle_testbed::bench;
use hydromuscle_testbed::scenario::{DriverSpec, Scenario};
use hydromuscle_testbed::view::recorder::{VideoOptions, VideoRecorder};

type Res<T> = Result<T, Box<dyn std::error::Error>>;

/// CPU seconds used by this process so far, all threads incl. llvmpipe's and the
/// encoder's ([`bench::process_cpu_seconds`]).
fn cpu_seconds() -> f64 {
    bench::process_cpu_seconds()
}

/// The load averages (1, 5, 15 min), as `uptime` prints them.
fn load() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "unknown".into())
}

/// Wall and CPU time of `f` over `n` frames: (fps, wall ms/frame, CPU ms/frame).
fn measure(n: usize, f: impl FnOnce() -> Res<()>) -> Res<(f64, f64, f64)> {
    let (t, c) = (Instant::now(), cpu_seconds());
    f()?;
    let (wall, cpu) = (t.elapsed().as_secs_f64(), cpu_seconds() - c);
    Ok((n as f64 / wall, 1e3 * wall / n as f64, 1e3 * cpu / n as f64))
}

fn row(label: &str, (fps, wall, cpu): (f64, f64, f64), beside: Option<f64>) {
    let ratio = beside
        .map(|b| format!(", {:.2}x the no-AA render's fps", fps / b))
        .unwrap_or_default();
    println!("  {label:<30} {fps:6.1} fps ({wall:6.2} ms/frame wall, CPU {cpu:6.2} ms){ratio}");
}

fn ms(d: Duration, n: usize) -> f64 {
    1e3 * d.as_secs_f64() / n as f64
}

fn main() -> Res<()> {
    // SAFETY: first thing in main, before any thread exists
    unsafe { hydromuscle_render::prepare_runtime_dir() };
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().map(|s| s.parse()).transpose()?.unwrap_or(150);
    let seconds: f64 = args.next().map(|s| s.parse()).transpose()?.unwrap_or(6.0);
    let fps = 30.0;
    let dir = std::env::temp_dir().join("hydromuscle-render-bench");
    std::fs::create_dir_all(&dir)?;
    println!(
        "1280x720, {n} frames of the demo arm lift, {} CPU cores, load average {}",
        std::thread::available_parallelism()?.get(),
        load()
    );
    // FXAA where `Auto` puts it (the CPU on a CPU rasteriser) and forced onto the GPU
    let modes = [
        (Antialiasing::None, FxaaStage::Auto),
        (Antialiasing::Fxaa, FxaaStage::Auto),
        (Antialiasing::Fxaa, FxaaStage::Gpu),
        (Antialiasing::Msaa4, FxaaStage::Auto),
    ];
    let mut demo = DemoBench {
        n,
        fps,
        dir: &dir,
        cam: Camera::side_view(),
        encode_timed: false,
        no_aa_fps: None,
    };
    for (name, backends) in [
        ("gl", wgpu::Backends::GL),
        ("vulkan", wgpu::Backends::VULKAN),
    ] {
        if let Err(e) = GpuContext::with_backends(backends) {
            println!("{name}: not available ({e})");
            continue;
        }
        demo.no_aa_fps = None;
        for (aa, stage) in modes {
            demo.mode(name, backends, aa, stage)?;
        }
    }
    println!("load average {}", load());
    whole_pipeline(seconds, &dir)
}

/// Part 1: the demo lift rendered `n` frames at a time in each mode.
struct DemoBench<'a> {
    n: usize,
    fps: f32,
    dir: &'a Path,
    cam: Camera,
    /// Whether the encoder alone was timed (once, on the first mode).
    encode_timed: bool,
    /// The frame rate without anti-aliasing on this backend, the figures' reference.
    no_aa_fps: Option<f64>,
}

impl DemoBench<'_> {
    /// The demo scene of frame `k`.
    fn scene_at(&self, k: usize) -> hydromuscle_render::Scene {
        let (fps, n) = (self.fps, self.n as f32);
        demo::demo_scene(&demo::demo_animation(k as f32 / fps, n / fps))
    }

    /// The figures of anti-aliasing `aa` (its FXAA on `stage`) on `backends`.
    fn mode(
        &mut self,
        name: &str,
        backends: wgpu::Backends,
        aa: Antialiasing,
        stage: FxaaStage,
    ) -> Res<()> {
        let gpu = GpuContext::with_backends(backends)?;
        let adapter = gpu.describe();
        let settings = RenderSettings {
            fxaa_stage: stage,
            ..RenderSettings::new(1280, 720, aa)
        };
        let mut r = Renderer::with_context(gpu, settings)?;
        let used = r.settings();
        println!(
            "{name} --aa {aa} ({adapter}; MSAA {}x{}):",
            used.msaa_samples,
            if used.fxaa {
                format!(", FXAA on the {:?}", used.fxaa_stage)
            } else {
                String::new()
            }
        );
        let mut frame = Image::default();
        // warm-up (shader compilation, first allocations)
        for k in 0..5 {
            r.render_into(&self.scene_at(k), &self.cam, &mut frame)?;
        }
        let n = self.n;
        if aa == Antialiasing::None {
            let t = measure(n, || {
                for k in 0..n {
                    std::hint::black_box(self.scene_at(k));
                }
                Ok(())
            })?;
            println!("  {:<30} {:8.3} ms/frame", "scene build (demo):", t.1);
        }
        self.render_alone(&mut r, &mut frame, aa == Antialiasing::None)?;
        self.render_piped(&mut r, &mut frame)?;
        if !self.encode_timed {
            self.encode_timed = true;
            self.encode_alone(&mut r)?;
        }
        let tag = format!("{name}_{aa}_{:?}", used.fxaa_stage);
        self.render_encode(&mut r, &mut frame, &tag)
    }

    /// Renders one frame at a time; its frame rate is the reference of the backend's
    /// figures when `reference` (no anti-aliasing).
    fn render_alone(&mut self, r: &mut Renderer, frame: &mut Image, reference: bool) -> Res<()> {
        let n = self.n;
        let before = r.stats();
        let alone = measure(n, || {
            for k in 0..n {
                r.render_into(&self.scene_at(k), &self.cam, frame)?;
            }
            Ok(())
        })?;
        let after = r.stats();
        if reference {
            self.no_aa_fps = Some(alone.0);
        }
        row("render alone, 1 in flight:", alone, self.no_aa_fps);
        println!(
            "    per frame: submit {:.2} ms, wait (draw + AA) {:.2} ms, copy + overlay \
             {:.2} ms; {} triangles",
            ms(after.submit_time - before.submit_time, n),
            ms(after.wait_time - before.wait_time, n),
            ms(after.copy_time - before.copy_time, n),
            after.last_triangles
        );
        Ok(())
    }

    /// Renders with two frames in flight.
    fn render_piped(&self, r: &mut Renderer, frame: &mut Image) -> Res<()> {
        let n = self.n;
        let before = r.stats();
        let piped = measure(n, || {
            for k in 0..n {
                r.submit(&self.scene_at(k), &self.cam)?;
                if r.in_flight() == hydromuscle_render::FRAMES_IN_FLIGHT {
                    r.collect(frame)?;
                }
            }
            while r.collect(frame)? {}
            Ok(())
        })?;
        let after = r.stats();
        row("render alone, 2 in flight:", piped, self.no_aa_fps);
        println!(
            "    per frame: submit {:.2} ms, wait {:.2} ms, copy + overlay {:.2} ms",
            ms(after.submit_time - before.submit_time, n),
            ms(after.wait_time - before.wait_time, n),
            ms(after.copy_time - before.copy_time, n),
        );
        Ok(())
    }

    /// Encodes alone: 30 distinct pre-rendered frames, cycled.
    fn encode_alone(&self, r: &mut Renderer) -> Res<()> {
        let n = self.n;
        let frames: Vec<Image> = (0..30)
            .map(|k| r.render(&self.scene_at(k * n / 30), &self.cam))
            .collect::<Result<_, _>>()?;
        let t = measure(n, || {
            let mut v = VideoWriter::create(
                self.dir.join("encode_only.mp4"),
                VideoSettings::hd(self.fps),
            )?;
            for k in 0..n {
                v.push(&frames[k % frames.len()])?;
            }
            v.finish()?;
            Ok(())
        })?;
        row("encode alone:", t, None);
        Ok(())
    }

    /// Renders with two frames in flight and encodes each.
    fn render_encode(&self, r: &mut Renderer, frame: &mut Image, tag: &str) -> Res<()> {
        let n = self.n;
        let t = measure(n, || {
            let mut v = VideoWriter::create(
                self.dir.join(format!("render_encode_{tag}.mp4")),
                VideoSettings::hd(self.fps),
            )?;
            for k in 0..n {
                r.submit(&self.scene_at(k), &self.cam)?;
                if r.in_flight() == hydromuscle_render::FRAMES_IN_FLIGHT {
                    r.collect(frame)?;
                    v.push(frame)?;
                }
            }
            while r.collect(frame)? {
                v.push(frame)?;
            }
            v.finish()?;
            Ok(())
        })?;
        row("render + encode, 2 in flight:", t, self.no_aa_fps);
        Ok(())
    }
}

/// The FMI 3 archive of the bundle: `HYDROMUSCLE_FMU_DIR` or the workspace's build/fmu.
fn fmu_archive() -> PathBuf {
    std::env::var_os("HYDROMUSCLE_FMU_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../build/fmu"))
        .join("HydraulicMuscleBundle-fmi3.fmu")
}

/// `scripts/run.sh`'s video for `seconds` of simulated time, per anti-aliasing mode,
/// beside the run without video.
fn whole_pipeline(seconds: f64, dir: &Path) -> Res<()> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut s = Scenario::from_file(&root.join("scenarios/ch2_lift_4.54kg_vr.toml"))?;
    s.duration = seconds;
    s.no_plots = true;
    let archive = fmu_archive();
    if !archive.is_file() {
        println!(
            "whole pipeline: skipped, no {} (run scripts/build-fmu.sh or set HYDROMUSCLE_FMU_DIR)",
            archive.display()
        );
        return Ok(());
    }
    if let DriverSpec::Fmu { archive: a, .. } = &mut s.driver {
        *a = archive;
    }
    let frames = (seconds * 30.0).floor() as usize + 1;
    println!(
        "whole pipeline (physics + FMU + render + encode), {} {seconds} s, 1280x720 30 fps, \
         side layout, {frames} frames, load average {}:",
        s.name,
        load()
    );
    let out = tempfile::tempdir_in(dir)?;
    let (t, c) = (Instant::now(), cpu_seconds());
    s.run(&out.path().join("no_video"))?;
    let (physics, physics_cpu) = (t.elapsed().as_secs_f64(), cpu_seconds() - c);
    println!(
        "  {:<30} {:6.1} frames/s ({:.2} s for the run: the physics + FMU alone; CPU {:.2} \
         ms/frame)",
        "no video:",
        frames as f64 / physics,
        physics,
        1e3 * physics_cpu / frames as f64
    );
    let mut no_aa_fps = None;
    for aa in [Antialiasing::None, Antialiasing::Fxaa, Antialiasing::Msaa4] {
        for overlap in [false, true] {
            let run_dir = out.path().join(format!("{aa}_{overlap}"));
            let options = VideoOptions {
                video: Some(run_dir.join("video.mp4")),
                overlap,
                ..VideoOptions::default()
            }
            .with_antialiasing(aa);
            let c = cpu_seconds();
            let mut rec = VideoRecorder::new(options, s.supply_pressure())?;
            s.run_observed(&run_dir, Some(&mut rec))?;
            let v = rec.finish()?;
            let cpu = cpu_seconds() - c;
            let fps = v.pipeline_fps;
            if aa == Antialiasing::None && !overlap {
                no_aa_fps = Some(fps);
            }
            let per = |x: f64| 1e3 * x / v.frames.max(1) as f64;
            println!(
                "  --aa {:<6} {:<15} {:6.1} frames/s{} ({} frames, {:.2} s wall; render \
                 {:.1} ms/frame of which waiting {:.1}, encoder hand-off {:.1} ms; CPU \
                 {:.1} ms/frame, all threads)",
                aa.name(),
                if overlap {
                    "render thread:"
                } else {
                    "one thread:"
                },
                fps,
                no_aa_fps
                    .map(|b| format!(", {:.2}x no AA", fps / b))
                    .unwrap_or_default(),
                v.frames,
                v.wall_s,
                per(v.render_s),
                per(v.render_wait_s),
                per(v.output_s),
                per(cpu),
            );
        }
    }
    println!("load average {}", load());
    Ok(())
}
