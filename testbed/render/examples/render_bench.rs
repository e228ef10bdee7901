//! Frames per second at 1280 x 720 with 4x MSAA on each available backend: render alone
//! (scene -> mesh -> GPU -> readback -> overlay), encode alone (RGBA -> YUV -> H.264 ->
//! MP4 on the encoder thread), and render + encode pipelined (the encoder thread runs
//! while the next frame renders), and the same with FXAA instead of MSAA.
//!
//! `cargo run --release -p hydromuscle-render --example render_bench [frames]`

use std::time::Instant;

use hydromuscle_render::{
    Camera, GpuContext, Image, RenderSettings, Renderer, VideoSettings, VideoWriter, demo,
};

/// CPU seconds (user + system, all threads incl. llvmpipe's and the encoder's) used by
/// this process so far, from /proc/self/stat (Linux; 0 elsewhere).
fn cpu_seconds() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else {
        return 0.0;
    };
    // fields after the ")" that ends the command name: state is field 3, utime 14, stime 15
    let rest = stat.rsplit_once(')').map(|(_, r)| r).unwrap_or("");
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks: f64 = f.get(11).and_then(|s| s.parse().ok()).unwrap_or(0.0)
        + f.get(12).and_then(|s| s.parse().ok()).unwrap_or(0.0);
    ticks / 100.0
}

/// Wall time and CPU time of a closure, printed as fps and CPU ms per frame.
fn measure(
    label: &str,
    n: usize,
    f: impl FnOnce() -> Result<(), Box<dyn std::error::Error>>,
) -> Result<(), Box<dyn std::error::Error>> {
    let (t, c) = (Instant::now(), cpu_seconds());
    f()?;
    let (wall, cpu) = (t.elapsed().as_secs_f64(), cpu_seconds() - c);
    println!(
        "  {label:<16} {:6.1} fps wall ({:5.2} ms/frame), CPU {:5.2} ms/frame",
        n as f64 / wall,
        1e3 * wall / n as f64,
        1e3 * cpu / n as f64
    );
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // SAFETY: first thing in main, before any thread exists
    unsafe { hydromuscle_render::prepare_runtime_dir() };
    let n: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(150);
    let fps = 30.0;
    let dir = std::env::temp_dir().join("hydromuscle-render-bench");
    std::fs::create_dir_all(&dir)?;
    let cam = Camera::side_view();
    let scene_at =
        |k: usize| demo::demo_scene(&demo::demo_animation(k as f32 / fps, n as f32 / fps));
    println!(
        "1280x720, 4x MSAA, {n} frames of the demo arm lift, {} CPU cores",
        std::thread::available_parallelism()?.get()
    );

    let mut first = true;
    for (name, backends) in [
        ("gl", wgpu::Backends::GL),
        ("vulkan", wgpu::Backends::VULKAN),
    ] {
        let gpu = match GpuContext::with_backends(backends) {
            Ok(g) => g,
            Err(e) => {
                println!("{name}: not available ({e})");
                continue;
            }
        };
        let adapter = gpu.describe();
        let mut r = Renderer::with_context(gpu, RenderSettings::HD)?;
        println!("{name}: {adapter}, MSAA {}x", r.settings().msaa_samples);
        let mut frame = Image::default();
        // warm-up (shader compilation, first allocations)
        for k in 0..5 {
            r.render_into(&scene_at(k), &cam, &mut frame)?;
        }

        measure("scene build:", n, || {
            for k in 0..n {
                std::hint::black_box(scene_at(k));
            }
            Ok(())
        })?;
        measure("render alone:", n, || {
            for k in 0..n {
                r.render_into(&scene_at(k), &cam, &mut frame)?;
            }
            Ok(())
        })?;

        if first {
            first = false;
            // encode alone: 30 distinct pre-rendered frames, cycled
            let frames: Vec<Image> = (0..30)
                .map(|k| r.render(&scene_at(k * n / 30), &cam))
                .collect::<Result<_, _>>()?;
            measure("encode alone:", n, || {
                let mut v =
                    VideoWriter::create(dir.join("encode_only.mp4"), VideoSettings::hd(fps))?;
                for k in 0..n {
                    v.push(&frames[k % frames.len()])?;
                }
                let stats = v.finish()?;
                println!(
                    "  (encoded {} frames, {} kB for {:.1} s of video)",
                    stats.frames,
                    stats.bytes / 1000,
                    stats.duration_s
                );
                Ok(())
            })?;
        }

        measure("render + encode:", n, || {
            let mut v = VideoWriter::create(
                dir.join(format!("render_encode_{name}.mp4")),
                VideoSettings::hd(fps),
            )?;
            for k in 0..n {
                r.render_into(&scene_at(k), &cam, &mut frame)?;
                v.push(&frame)?;
            }
            v.finish()?;
            Ok(())
        })?;
        // the same without anti-aliasing, for comparison
        let gpu = GpuContext::with_backends(backends)?;
        let mut r1 = Renderer::with_context(
            gpu,
            RenderSettings {
                msaa_samples: 1,
                ..RenderSettings::HD
            },
        )?;
        for k in 0..5 {
            r1.render_into(&scene_at(k), &cam, &mut frame)?;
        }
        measure("render, no AA:", n, || {
            for k in 0..n {
                r1.render_into(&scene_at(k), &cam, &mut frame)?;
            }
            Ok(())
        })?;
        // FXAA instead of MSAA: the cheap anti-aliasing on CPU rasterisers
        drop(r1);
        let gpu = GpuContext::with_backends(backends)?;
        let mut rf = Renderer::with_context(
            gpu,
            RenderSettings {
                msaa_samples: 1,
                fxaa: true,
                ..RenderSettings::HD
            },
        )?;
        for k in 0..5 {
            rf.render_into(&scene_at(k), &cam, &mut frame)?;
        }
        measure("render, FXAA:", n, || {
            for k in 0..n {
                rf.render_into(&scene_at(k), &cam, &mut frame)?;
            }
            Ok(())
        })?;
        measure("render+enc FXAA:", n, || {
            let mut v = VideoWriter::create(
                dir.join(format!("render_encode_fxaa_{name}.mp4")),
                VideoSettings::hd(fps),
            )?;
            for k in 0..n {
                rf.render_into(&scene_at(k), &cam, &mut frame)?;
                v.push(&frame)?;
            }
            v.finish()?;
            Ok(())
        })?;
    }
    Ok(())
}
