//! What the render tests share: one renderer used one test at a time, the output folder,
//! pixel probes of the demo rig's picture and the PSNR of two images. Each test file uses
//! some of them.
#![allow(dead_code)]

use std::path::PathBuf;
use std::sync::{Mutex, MutexGuard, OnceLock};

use hydromuscle_render::demo::{RIG, colours};
use hydromuscle_render::{Camera, Image, RenderSettings, Renderer};

pub const W: u32 = 1280;
pub const H: u32 = 720;

/// One renderer for all the file's tests, used one test at a time (memory measurements stay clean).
pub fn renderer() -> MutexGuard<'static, Renderer> {
    static R: OnceLock<Mutex<Renderer>> = OnceLock::new();
    R.get_or_init(|| {
        let r = Renderer::new(RenderSettings::HD)
            .expect("headless adapter (see the error for the package to install)");
        eprintln!("adapter: {}", r.adapter());
        Mutex::new(r)
    })
    .lock()
    .unwrap_or_else(|e| e.into_inner())
}

pub fn out_dir() -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("render-tests");
    std::fs::create_dir_all(&d).unwrap();
    d
}

pub fn save(img: &Image, name: &str) {
    let p = out_dir().join(name);
    img.write_png(&p).unwrap();
    eprintln!("wrote {}", p.display());
}

pub fn px(img: &Image, p: [f32; 2]) -> [u8; 4] {
    img.pixel(p[0] as u32, p[1] as u32)
        .expect("projected point inside the image")
}

pub fn is_background(c: [u8; 4]) -> bool {
    let bg = colours::BACKGROUND.map(|v| (v * 255.0).round() as i32);
    (0..3).all(|k| (c[k] as i32 - bg[k]).abs() <= 4)
}

pub fn is_load_red(c: [u8; 4]) -> bool {
    c[0] > 120 && (c[1] as u32) * 3 < c[0] as u32 && (c[2] as u32) * 3 < c[0] as u32
}

/// Looking straight at the bundle from -y.
pub fn front_of_bundle() -> Camera {
    let c = RIG.bundle_centre();
    Camera {
        eye: [c[0], c[1] - 0.45, c[2]],
        target: c,
        ..Camera::bundle_close_up()
    }
}

/// Peak signal-to-noise ratio of the RGB channels of two images, dB.
pub fn psnr(a: &Image, b: &Image) -> f64 {
    let mut sq = 0.0f64;
    for (p, q) in a.rgba.chunks_exact(4).zip(b.rgba.chunks_exact(4)) {
        for k in 0..3 {
            sq += (p[k] as f64 - q[k] as f64).powi(2);
        }
    }
    let mse = sq / (a.width as f64 * a.height as f64 * 3.0);
    10.0 * (255.0f64.powi(2) / mse.max(1e-12)).log10()
}
