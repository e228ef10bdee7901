//! Renders the built-in demo rig: three PNGs (side view, bundle close-up, orbit) and a
//! 4-second 720p MP4 of an arm lift with recruitment, into the folder given as the
//! first argument (default `target/render-demo`).
//!
//! `cargo run --release -p hydromuscle-render --example render_demo -- out/`

use std::time::Instant;

use hydromuscle_render::{Camera, RenderSettings, Renderer, VideoSettings, VideoWriter, demo};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // SAFETY: first thing in main, before any thread exists
    unsafe { hydromuscle_render::prepare_runtime_dir() };
    let dir = std::path::PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "target/render-demo".into()),
    );
    std::fs::create_dir_all(&dir)?;
    let mut r = Renderer::new(RenderSettings::HD)?;
    println!("adapter: {}", r.adapter());
    let state = demo::DemoState::default();
    let scene = demo::demo_scene(&state);
    for (name, cam) in [
        ("side_view.png", Camera::side_view()),
        ("bundle_close_up.png", Camera::bundle_close_up()),
        ("orbit_60deg.png", Camera::orbit(60f32.to_radians())),
    ] {
        r.render(&scene, &cam)?.write_png(dir.join(name))?;
        println!("wrote {}", dir.join(name).display());
    }
    let fps = 30.0;
    let path = dir.join("arm_lift.mp4");
    let mut video = VideoWriter::create(&path, VideoSettings::hd(fps))?;
    let t0 = Instant::now();
    let mut frame = hydromuscle_render::Image::default();
    let n = (4.0 * fps) as usize;
    for k in 0..n {
        let s = demo::demo_scene(&demo::demo_animation(k as f32 / fps, 4.0));
        r.render_into(&s, &Camera::side_view(), &mut frame)?;
        video.push(&frame)?;
    }
    let stats = video.finish()?;
    let dt = t0.elapsed().as_secs_f64();
    println!(
        "wrote {}: {} frames, {:.2} s, {} bytes, rendered+encoded in {:.2} s ({:.1} fps)",
        path.display(),
        stats.frames,
        stats.duration_s,
        stats.bytes,
        dt,
        n as f64 / dt
    );
    Ok(())
}
