//! FXAA on the CPU (after T. Lottes' FXAA 3.11 "console" variant), the reference of the
//! GPU pass ([`crate::fxaa`], `fxaa.wgsl`: same algorithm and constants), which the
//! renderer runs instead. Each pixel's perceptual luma is compared with its four diagonal
//! neighbours; where the local contrast passes the threshold, the edge direction follows
//! from the luma gradient and the pixel is blended from bilinear taps along the edge;
//! flat areas are left untouched.
//!
//! Kept for the pixel tests (the GPU pass against it, `tests/look.rs`) and for callers
//! that anti-alias an image they did not render. It was the renderer's FXAA before the
//! GPU pass: on llvmpipe at 720p it cost 8-14 ms of CPU per frame after the read-back.

use crate::image::Image;

/// Luma contrast below which a pixel is left alone: the larger of this and
/// [`EDGE_THRESHOLD`] times the local maximum.
const EDGE_THRESHOLD_MIN: f32 = 0.0312;
/// Relative contrast threshold.
const EDGE_THRESHOLD: f32 = 0.125;
/// Direction reduction terms and the longest blend span, pixels.
const REDUCE_MIN: f32 = 1.0 / 128.0;
const REDUCE_MUL: f32 = 1.0 / 8.0;
const SPAN_MAX: f32 = 8.0;

/// CPU FXAA with its scratch buffers (reused from frame to frame).
#[derive(Debug, Default)]
pub struct CpuFxaa {
    luma: Vec<f32>,
    out: Vec<u8>,
}

fn luma_of(p: &[u8]) -> f32 {
    (0.299 * p[0] as f32 + 0.587 * p[1] as f32 + 0.114 * p[2] as f32) / 255.0
}

impl CpuFxaa {
    /// Anti-aliases `img` in place (RGBA8, sRGB-encoded: luma and blends in the encoded
    /// values, as FXAA is meant to run).
    pub fn apply(&mut self, img: &mut Image) {
        let (w, h) = (img.width as usize, img.height as usize);
        if w < 3 || h < 3 {
            return;
        }
        let src = &img.rgba;
        self.luma.clear();
        self.luma.extend(src.chunks_exact(4).map(luma_of));
        self.out.clear();
        self.out.extend_from_slice(src);
        let luma = &self.luma;
        // bilinear tap at continuous pixel coordinates (pixel centres at k + 0.5)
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
        // rows split over the cores (each band writes only its own rows of `out`)
        let threads = std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
            .clamp(1, 8);
        let rows_per = (h - 2).div_ceil(threads);
        let row_bytes = w * 4;
        let band = |y0: usize, out: &mut [u8]| {
            for (r, row) in out.chunks_exact_mut(row_bytes).enumerate() {
                let y = y0 + r;
                if y == 0 || y + 1 >= h {
                    continue;
                }
                for x in 1..w - 1 {
                    let i = y * w + x;
                    let l_m = luma[i];
                    let (l_nw, l_ne) = (luma[i - w - 1], luma[i - w + 1]);
                    let (l_sw, l_se) = (luma[i + w - 1], luma[i + w + 1]);
                    let l_min = l_m.min(l_nw.min(l_ne)).min(l_sw.min(l_se));
                    let l_max = l_m.max(l_nw.max(l_ne)).max(l_sw.max(l_se));
                    if l_max - l_min < EDGE_THRESHOLD_MIN.max(l_max * EDGE_THRESHOLD) {
                        continue;
                    }
                    let mut dx = -((l_nw + l_ne) - (l_sw + l_se));
                    let mut dy = (l_nw + l_sw) - (l_ne + l_se);
                    let reduce =
                        ((l_nw + l_ne + l_sw + l_se) * (0.25 * REDUCE_MUL)).max(REDUCE_MIN);
                    let rcp_min = 1.0 / (dx.abs().min(dy.abs()) + reduce);
                    dx = (dx * rcp_min).clamp(-SPAN_MAX, SPAN_MAX);
                    dy = (dy * rcp_min).clamp(-SPAN_MAX, SPAN_MAX);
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
                    for k in 0..3 {
                        row[x * 4 + k] = (c[k] + 0.5).clamp(0.0, 255.0) as u8;
                    }
                }
            }
        };
        if threads == 1 {
            band(0, &mut self.out);
        } else {
            std::thread::scope(|scope| {
                let mut rest: &mut [u8] = &mut self.out;
                let mut y0 = 0;
                while !rest.is_empty() {
                    let rows = if y0 == 0 { rows_per + 1 } else { rows_per };
                    let take = (rows * row_bytes).min(rest.len());
                    let (mine, tail) = rest.split_at_mut(take);
                    rest = tail;
                    let band = &band;
                    scope.spawn(move || band(y0, mine));
                    y0 += rows;
                }
            });
        }
        std::mem::swap(&mut img.rgba, &mut self.out);
    }
}
