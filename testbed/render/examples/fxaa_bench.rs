//! The CPU FXAA pass ([`hydromuscle_render::fxaa_cpu::CpuFxaa`]) on a 1280 x 720 frame of
//! the demo arm (side view, no anti-aliasing), with the load average beside it: how many
//! pixels the pass changes, the wall time per frame (median and best of `frames` runs),
//! the CPU time per frame (all threads: what counts on shared cores) and the PSNR of the
//! result against the plain frame.
//!
//! `cargo run --release -p hydromuscle-render --example fxaa_bench -- [frames]`

use std::time::Instant;

use hydromuscle_render::fxaa_cpu::CpuFxaa;
use hydromuscle_render::{Antialiasing, Camera, RenderSettings, Renderer, demo};

/// CPU seconds this process has used, all threads (`/proc/self/stat`: utime + stime, in
/// clock ticks of 10 ms).
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // the fields after the command name (which is in parentheses)
    let rest = stat.rsplit_once(')').map_or("", |(_, r)| r);
    let f: Vec<f64> = rest
        .split_whitespace()
        .map(|x| x.parse().unwrap_or(0.0))
        .collect();
    (f.get(11).copied().unwrap_or(0.0) + f.get(12).copied().unwrap_or(0.0)) / 100.0
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // SAFETY: first thing in main, before any thread exists
    unsafe { hydromuscle_render::prepare_runtime_dir() };
    let n: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(60);
    let load = || std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    let mut r = Renderer::new(RenderSettings::new(1280, 720, Antialiasing::None))?;
    let scene = demo::demo_scene(&demo::DemoState::default());
    let plain = r.render(&scene, &Camera::side_view())?;
    let mut fxaa = CpuFxaa::default();
    let mut img = plain.clone();
    fxaa.apply(&mut img);
    let changed = plain
        .rgba
        .chunks_exact(4)
        .zip(img.rgba.chunks_exact(4))
        .filter(|(a, b)| a != b)
        .count();
    let mut times = Vec::with_capacity(n);
    let cpu0 = cpu_seconds();
    for _ in 0..n {
        img.rgba.copy_from_slice(&plain.rgba);
        let t = Instant::now();
        fxaa.apply(&mut img);
        times.push(t.elapsed().as_secs_f64() * 1e3);
    }
    let cpu_ms = (cpu_seconds() - cpu0) * 1e3 / n as f64;
    times.sort_by(f64::total_cmp);
    let se: f64 = plain
        .rgba
        .iter()
        .zip(&img.rgba)
        .map(|(&a, &b)| (a as f64 - b as f64).powi(2))
        .sum();
    let mse = se / plain.rgba.len() as f64;
    println!(
        "CPU FXAA 1280x720: {changed} of {} pixels changed ({:.1} %); median {:.2} ms, best {:.2} ms \
         wall over {n} frames, CPU {cpu_ms:.2} ms per frame (all threads, incl. the frame's copy); PSNR vs the plain frame {:.1} dB; load average {}",
        plain.rgba.len() / 4,
        100.0 * changed as f64 / (plain.rgba.len() / 4) as f64,
        times[n / 2],
        times[0],
        10.0 * (255.0f64 * 255.0 / mse).log10(),
        load().trim()
    );
    Ok(())
}
