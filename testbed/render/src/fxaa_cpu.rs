//! FXAA on the CPU (after T. Lottes' FXAA 3.11 "console" variant), the reference of the
//! GPU pass ([`crate::fxaa`], `fxaa.wgsl`: same algorithm and constants). Each pixel's
//! perceptual luma is compared with its four diagonal neighbours; where the local
//! contrast passes the threshold, the edge direction follows from the luma gradient and
//! the pixel is blended from bilinear taps along the edge; flat areas are left untouched.
//!
//! The renderer runs it on a CPU rasteriser ([`crate::FxaaStage::Auto`]) straight out of
//! the mapped read-back buffer ([`CpuFxaa::apply_from`]): one pass that copies each row
//! out (the copy the frame needs anyway) and blends the few edge pixels (2.4 % of the demo
//! frame) over it, after a luma pass whose loops the compiler vectorises; the edge test
//! runs on 16 pixels at a time, branch-free, and only a block with an edge pixel goes
//! through the per-pixel blend. Rows are split over the cores. The scratch buffers live
//! in [`CpuFxaa`] and are reused from frame to frame. The results are bit-identical to
//! the straightforward per-pixel loop it replaced (same f32 expressions in the same order;
//! `tests/look.rs` checks the pass against the GPU one).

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
/// Pixels per block of the branch-free edge test.
const BLOCK: usize = 16;

/// CPU FXAA with its scratch buffers (reused from frame to frame).
#[derive(Debug, Default)]
pub struct CpuFxaa {
    luma: Vec<f32>,
    scratch: Vec<u8>,
}

/// The perceptual luma of one RGBA8 pixel, 0..1 (Rec. 601 weights on the encoded values).
#[inline(always)]
fn luma_of(p: &[u8]) -> f32 {
    (0.299 * p[0] as f32 + 0.587 * p[1] as f32 + 0.114 * p[2] as f32) / 255.0
}

/// Min and max without `f32::min`'s NaN handling (lumas are finite), so the edge test
/// vectorises.
#[inline(always)]
fn lo(a: f32, b: f32) -> f32 {
    if a < b { a } else { b }
}
#[inline(always)]
fn hi(a: f32, b: f32) -> f32 {
    if a > b { a } else { b }
}

/// One frame's source: RGBA8 rows `stride` bytes apart (the read-back buffer's rows are
/// padded), `w` x `h` pixels.
#[derive(Clone, Copy)]
struct Source<'a> {
    rgba: &'a [u8],
    stride: usize,
    w: usize,
    h: usize,
}

impl Source<'_> {
    /// Bilinear tap at continuous pixel coordinates (pixel centres at k + 0.5), edges
    /// clamped.
    #[inline(always)]
    fn tap(&self, fx: f32, fy: f32) -> [f32; 3] {
        let (w, h) = (self.w, self.h);
        let u = (fx - 0.5).clamp(0.0, (w - 1) as f32);
        let v = (fy - 0.5).clamp(0.0, (h - 1) as f32);
        // u, v >= 0: truncation is the floor (and needs no libm call)
        let (x0, y0) = (u as usize, v as usize);
        let (x1, y1) = ((x0 + 1).min(w - 1), (y0 + 1).min(h - 1));
        let (tx, ty) = (u - x0 as f32, v - y0 as f32);
        let (r0, r1) = (y0 * self.stride, y1 * self.stride);
        let (p00, p10) = (
            &self.rgba[r0 + x0 * 4..][..3],
            &self.rgba[r0 + x1 * 4..][..3],
        );
        let (p01, p11) = (
            &self.rgba[r1 + x0 * 4..][..3],
            &self.rgba[r1 + x1 * 4..][..3],
        );
        let mut c = [0.0; 3];
        for (k, ck) in c.iter_mut().enumerate() {
            let top = p00[k] as f32 * (1.0 - tx) + p10[k] as f32 * tx;
            let bottom = p01[k] as f32 * (1.0 - tx) + p11[k] as f32 * tx;
            *ck = top * (1.0 - ty) + bottom * ty;
        }
        c
    }
}

impl CpuFxaa {
    /// Anti-aliases `img` in place (RGBA8, sRGB-encoded: luma and blends in the encoded
    /// values, as FXAA is meant to run).
    pub fn apply(&mut self, img: &mut Image) {
        let (w, h) = (img.width as usize, img.height as usize);
        if w < 3 || h < 3 {
            return;
        }
        // the frame becomes the source; the scratch buffer (the last frame's source)
        // receives the result
        std::mem::swap(&mut self.scratch, &mut img.rgba);
        img.rgba.resize(w * h * 4, 255);
        let src = Source {
            rgba: &self.scratch,
            stride: w * 4,
            w,
            h,
        };
        filter(&mut self.luma, src, &mut img.rgba);
    }

    /// Anti-aliases the `out.width` x `out.height` RGBA8 frame whose rows lie `stride`
    /// bytes apart in `src` (a mapped read-back buffer, rows padded) into `out`: the copy
    /// out of the buffer and the pass in one.
    ///
    /// # Panics
    ///
    /// If `src` is shorter than the frame or `stride` less than a row.
    pub fn apply_from(&mut self, src: &[u8], stride: usize, out: &mut Image) {
        let (w, h) = (out.width as usize, out.height as usize);
        let row = w * 4;
        assert!(stride >= row && (h == 0 || src.len() >= (h - 1) * stride + row));
        if w < 3 || h < 3 {
            for (y, dst) in out.rgba.chunks_exact_mut(row).enumerate() {
                dst.copy_from_slice(&src[y * stride..y * stride + row]);
            }
            return;
        }
        let src = Source {
            rgba: src,
            stride,
            w,
            h,
        };
        filter(&mut self.luma, src, &mut out.rgba);
    }
}

/// Rows per band and the bands' count for `h` rows on this machine's cores.
fn bands(h: usize) -> (usize, usize) {
    let threads = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
        .clamp(1, 8);
    let rows = h.div_ceil(threads);
    (rows, h.div_ceil(rows))
}

/// Runs `f(first_row, rows_of_out)` on the bands of `out` (`row_len` elements a row), the
/// last on this thread.
fn split_rows<T: Send>(
    out: &mut [T],
    row_len: usize,
    h: usize,
    f: impl Fn(usize, &mut [T]) + Sync,
) {
    let (rows, n) = bands(h);
    if n <= 1 {
        f(0, out);
        return;
    }
    std::thread::scope(|scope| {
        let mut chunks = out.chunks_mut(rows * row_len).enumerate();
        let last = chunks.next_back();
        for (k, chunk) in chunks {
            let f = &f;
            scope.spawn(move || f(k * rows, chunk));
        }
        if let Some((k, chunk)) = last {
            f(k * rows, chunk);
        }
    });
}

/// The pass: `luma` (scratch) filled from `src`, then `out` (`w * h * 4` bytes, no
/// padding) written row by row.
fn filter(luma: &mut Vec<f32>, src: Source<'_>, out: &mut [u8]) {
    let (w, h, stride) = (src.w, src.h, src.stride);
    luma.resize(w * h, 0.0);
    split_rows(luma, w, h, |y0, band| {
        for (r, lrow) in band.chunks_exact_mut(w).enumerate() {
            let s = &src.rgba[(y0 + r) * stride..][..w * 4];
            for (l, p) in lrow.iter_mut().zip(s.chunks_exact(4)) {
                *l = luma_of(p);
            }
        }
    });
    let luma = &luma[..];
    split_rows(out, w * 4, h, |y0, band| {
        for (r, row) in band.chunks_exact_mut(w * 4).enumerate() {
            let y = y0 + r;
            row.copy_from_slice(&src.rgba[y * stride..][..w * 4]);
            if y == 0 || y + 1 >= h {
                continue;
            }
            filter_row(luma, src, y, row);
        }
    });
}

/// The edge pixels of row `y` (not the first or last) blended into `row`.
fn filter_row(luma: &[f32], src: Source<'_>, y: usize, row: &mut [u8]) {
    let w = src.w;
    let up = &luma[(y - 1) * w..y * w];
    let mid = &luma[y * w..(y + 1) * w];
    let down = &luma[(y + 1) * w..(y + 2) * w];
    let mut x = 1;
    while x < w - 1 {
        if x + BLOCK < w {
            // branch-free over a whole block (fixed lengths: the loop vectorises): which
            // pixels pass the contrast test?
            let m: &[f32; BLOCK] = mid[x..x + BLOCK].try_into().expect("block");
            let nw: &[f32; BLOCK] = up[x - 1..x - 1 + BLOCK].try_into().expect("block");
            let ne: &[f32; BLOCK] = up[x + 1..x + 1 + BLOCK].try_into().expect("block");
            let sw: &[f32; BLOCK] = down[x - 1..x - 1 + BLOCK].try_into().expect("block");
            let se: &[f32; BLOCK] = down[x + 1..x + 1 + BLOCK].try_into().expect("block");
            let mut edge = [false; BLOCK];
            for k in 0..BLOCK {
                edge[k] = is_edge(m[k], nw[k], ne[k], sw[k], se[k]);
            }
            if edge.iter().any(|&e| e) {
                for (k, _) in edge.iter().enumerate().filter(|(_, e)| **e) {
                    let i = x + k;
                    blend_pixel(src, i, y, [m[k], nw[k], ne[k], sw[k], se[k]], row);
                }
            }
            x += BLOCK;
        } else {
            let l = [mid[x], up[x - 1], up[x + 1], down[x - 1], down[x + 1]];
            if is_edge(l[0], l[1], l[2], l[3], l[4]) {
                blend_pixel(src, x, y, l, row);
            }
            x += 1;
        }
    }
}

/// Whether a pixel's luma (m) and its diagonal neighbours' span more than FXAA's
/// contrast threshold.
#[inline(always)]
fn is_edge(m: f32, nw: f32, ne: f32, sw: f32, se: f32) -> bool {
    let (l_min, l_max) = min_max(m, nw, ne, sw, se);
    let threshold = hi(EDGE_THRESHOLD_MIN, l_max * EDGE_THRESHOLD);
    l_max - l_min >= threshold
}

/// Local luma range of a pixel (m) and its diagonal neighbours.
#[inline(always)]
fn min_max(m: f32, nw: f32, ne: f32, sw: f32, se: f32) -> (f32, f32) {
    (
        lo(lo(m, lo(nw, ne)), lo(sw, se)),
        hi(hi(m, hi(nw, ne)), hi(sw, se)),
    )
}

/// FXAA of pixel (x, y) from its luma and its diagonal neighbours' (m, nw, ne, sw, se),
/// written into `row` (a pixel that passed [`is_edge`]).
#[inline(always)]
fn blend_pixel(src: Source<'_>, x: usize, y: usize, l: [f32; 5], row: &mut [u8]) {
    let [l_m, l_nw, l_ne, l_sw, l_se] = l;
    let (l_min, l_max) = min_max(l_m, l_nw, l_ne, l_sw, l_se);
    let mut dx = -((l_nw + l_ne) - (l_sw + l_se));
    let mut dy = (l_nw + l_sw) - (l_ne + l_se);
    let reduce = ((l_nw + l_ne + l_sw + l_se) * (0.25 * REDUCE_MUL)).max(REDUCE_MIN);
    let rcp_min = 1.0 / (dx.abs().min(dy.abs()) + reduce);
    dx = (dx * rcp_min).clamp(-SPAN_MAX, SPAN_MAX);
    dy = (dy * rcp_min).clamp(-SPAN_MAX, SPAN_MAX);
    let (px, py) = (x as f32 + 0.5, y as f32 + 0.5);
    let at = |s: f32| src.tap(px + dx * s, py + dy * s);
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
