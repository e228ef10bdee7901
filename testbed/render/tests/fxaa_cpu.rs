//! The CPU FXAA pass (`fxaa_cpu`) against the straightforward per-pixel loop it replaced
//! (kept here, single-threaded, as the reference): bit-identical results in place
//! (`CpuFxaa::apply`) and straight out of a padded read-back buffer
//! (`CpuFxaa::apply_from`), on frames with hard edges at every angle, flat areas, a
//! checker and the image borders. No GPU needed.

use hydromuscle_render::Image;
use hydromuscle_render::fxaa_cpu::CpuFxaa;

fn luma_of(p: &[u8]) -> f32 {
    (0.299 * p[0] as f32 + 0.587 * p[1] as f32 + 0.114 * p[2] as f32) / 255.0
}

/// The pass as it was written before it was sped up (FXAA 3.11 console, the constants
/// of `fxaa_cpu.rs`).
fn reference_fxaa(img: &mut Image) {
    let (w, h) = (img.width as usize, img.height as usize);
    if w < 3 || h < 3 {
        return;
    }
    let src = img.rgba.clone();
    let luma: Vec<f32> = src.chunks_exact(4).map(luma_of).collect();
    let tap = |fx: f32, fy: f32| -> [f32; 3] {
        let u = (fx - 0.5).clamp(0.0, (w - 1) as f32);
        let v = (fy - 0.5).clamp(0.0, (h - 1) as f32);
        let (x0, y0) = (u.floor() as usize, v.floor() as usize);
        let (x1, y1) = ((x0 + 1).min(w - 1), (y0 + 1).min(h - 1));
        let (tx, ty) = (u - x0 as f32, v - y0 as f32);
        let p = |x: usize, y: usize, k: usize| src[(y * w + x) * 4 + k] as f32;
        let mut c = [0.0; 3];
        for (k, ck) in c.iter_mut().enumerate() {
            let top = p(x0, y0, k) * (1.0 - tx) + p(x1, y0, k) * tx;
            let bottom = p(x0, y1, k) * (1.0 - tx) + p(x1, y1, k) * tx;
            *ck = top * (1.0 - ty) + bottom * ty;
        }
        c
    };
    for y in 1..h - 1 {
        for x in 1..w - 1 {
            let i = y * w + x;
            let l_m = luma[i];
            let (l_nw, l_ne) = (luma[i - w - 1], luma[i - w + 1]);
            let (l_sw, l_se) = (luma[i + w - 1], luma[i + w + 1]);
            let l_min = l_m.min(l_nw.min(l_ne)).min(l_sw.min(l_se));
            let l_max = l_m.max(l_nw.max(l_ne)).max(l_sw.max(l_se));
            if l_max - l_min < 0.0312f32.max(l_max * 0.125) {
                continue;
            }
            let mut dx = -((l_nw + l_ne) - (l_sw + l_se));
            let mut dy = (l_nw + l_sw) - (l_ne + l_se);
            let reduce = ((l_nw + l_ne + l_sw + l_se) * (0.25 * (1.0 / 8.0))).max(1.0 / 128.0);
            let rcp_min = 1.0 / (dx.abs().min(dy.abs()) + reduce);
            dx = (dx * rcp_min).clamp(-8.0, 8.0);
            dy = (dy * rcp_min).clamp(-8.0, 8.0);
            let (px, py) = (x as f32 + 0.5, y as f32 + 0.5);
            let at = |s: f32| tap(px + dx * s, py + dy * s);
            let (a1, a2) = (at(1.0 / 3.0 - 0.5), at(2.0 / 3.0 - 0.5));
            let (b1, b2) = (at(-0.5), at(0.5));
            let mut a = [0.0f32; 3];
            let mut b = [0.0f32; 3];
            for k in 0..3 {
                a[k] = 0.5 * (a1[k] + a2[k]);
                b[k] = 0.5 * a[k] + 0.25 * (b1[k] + b2[k]);
            }
            let l_b = (0.299 * b[0] + 0.587 * b[1] + 0.114 * b[2]) / 255.0;
            let c = if l_b < l_min || l_b > l_max { a } else { b };
            for (k, ck) in c.iter().enumerate() {
                img.rgba[i * 4 + k] = (ck + 0.5).clamp(0.0, 255.0) as u8;
            }
        }
    }
}

/// A `w` x `h` test frame: a dark background, a light disc (edges at every angle), a
/// thin diagonal line, a 7 px checker band and a colour ramp.
fn test_frame(w: u32, h: u32) -> Image {
    let mut img = Image::new(w, h);
    let (cx, cy, r) = (w as f32 * 0.4, h as f32 * 0.5, h as f32 * 0.3);
    for y in 0..h {
        for x in 0..w {
            let (fx, fy) = (x as f32, y as f32);
            let mut c = [30u8, 34, 40];
            if (fx - cx).powi(2) + (fy - cy).powi(2) < r * r {
                c = [220, 200, 120];
            }
            if ((fx - 0.37 * fy) - w as f32 * 0.7).abs() < 0.8 {
                c = [250, 250, 250];
            }
            if y > h * 3 / 4 && ((x / 7) + (y / 7)) % 2 == 1 {
                c = [90, 110, 60];
            }
            if y < h / 8 {
                c = [(x * 255 / w) as u8, (y * 8) as u8, 128];
            }
            let i = ((y * w + x) * 4) as usize;
            img.rgba[i..i + 3].copy_from_slice(&c);
        }
    }
    img
}

#[test]
fn cpu_fxaa_matches_the_per_pixel_reference_in_place_and_from_a_padded_buffer() {
    let mut fxaa = CpuFxaa::default();
    for (w, h) in [(1280, 720), (333, 101), (3, 3), (17, 2)] {
        let frame = test_frame(w, h);
        let mut expected = frame.clone();
        reference_fxaa(&mut expected);
        if w >= 3 && h >= 3 {
            assert_ne!(expected, frame, "{w}x{h}: the frame has edges to smooth");
        }
        // twice, so the reused scratch buffers are exercised
        for _ in 0..2 {
            let mut img = frame.clone();
            fxaa.apply(&mut img);
            assert_eq!(img, expected, "{w}x{h} in place");
        }
        // rows padded as wgpu pads a read-back buffer (256 bytes), junk in the padding
        let stride = (w as usize * 4).next_multiple_of(256);
        let mut padded = vec![7u8; stride * h as usize];
        for y in 0..h as usize {
            let row = w as usize * 4;
            padded[y * stride..y * stride + row].copy_from_slice(&frame.rgba[y * row..][..row]);
        }
        let mut out = Image::new(w, h);
        fxaa.apply_from(&padded, stride, &mut out);
        assert_eq!(out, expected, "{w}x{h} from a padded buffer");
    }
}
