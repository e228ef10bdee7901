//! FXAA on the CPU (after T. Lottes' FXAA 3.11 "console" variant), the reference of the
//! GPU pass ([`crate::fxaa`], `fxaa.wgsl`: same algorithm and constants). Each pixel's
//! perceptual luma is compared with its four diagonal neighbours; where the local
//! contrast passes the threshold, the edge direction follows from the luma gradient and
//! the pixel is blended from bilinear taps along the edge; flat areas are left untouched.
//!
//! The renderer runs it on a CPU rasteriser ([`crate::FxaaStage::Auto`]) straight out of
//! the mapped read-back buffer ([`CpuFxaa::apply_from`]): one pass that copies each row
//! out (the copy the frame needs anyway) and blends the few edge pixels (2.4 % of the demo
//! frame) over it. The luma of a row is computed just before the row below needs it and
//! kept for three rows only (it stays in the cache); the edge test runs on 16 pixels at
//! a time, branch-free (the compiler vectorises it), and only a block with an edge pixel
//! goes through the per-pixel blend. Rows are split over the cores. The scratch buffer
//! lives in [`CpuFxaa`] and is reused from frame to frame. The results are bit-identical
//! to the straightforward per-pixel loop it replaced (same f32 expressions in the same
//! order: `tests/fxaa_cpu.rs`; `tests/look.rs` checks the pass against the GPU one).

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
    /// Three rows of luma per band of rows.
    luma: Vec<f32>,
    /// The source frame of [`CpuFxaa::apply`] (the frame's pixels move here).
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

/// The pass: `out` (`w * h * 4` bytes, no padding) written row by row from `src`, in
/// bands of rows on the cores (the last on this thread). Each band keeps the luma of
/// three rows (the one above, its own, the one below) in its part of `luma` (scratch),
/// computing a row's luma just before it is needed, so the luma stays in the cache.
fn filter(luma: &mut Vec<f32>, src: Source<'_>, out: &mut [u8]) {
    let (w, h) = (src.w, src.h);
    let (rows, n) = bands(h);
    luma.resize(n * 3 * w, 0.0);
    let band = |y0: usize, out: &mut [u8], ring: &mut [f32]| {
        let y1 = y0 + out.len() / (w * 4);
        // rows of luma computed so far: y0 - 1 (or 0) up to `next`, exclusive
        let mut next = y0.saturating_sub(1);
        for (y, row) in (y0..y1).zip(out.chunks_exact_mut(w * 4)) {
            row.copy_from_slice(&src.rgba[y * src.stride..][..w * 4]);
            while next <= (y + 1).min(h - 1) {
                let at = (next % 3) * w;
                let s = &src.rgba[next * src.stride..][..w * 4];
                for (l, p) in ring[at..at + w].iter_mut().zip(s.chunks_exact(4)) {
                    *l = luma_of(p);
                }
                next += 1;
            }
            if y == 0 || y + 1 >= h {
                continue;
            }
            let line = |r: usize| &ring[(r % 3) * w..(r % 3) * w + w];
            filter_row([line(y - 1), line(y), line(y + 1)], src, y, row);
        }
    };
    if n <= 1 {
        band(0, out, luma);
        return;
    }
    std::thread::scope(|scope| {
        let mut parts = out
            .chunks_mut(rows * w * 4)
            .zip(luma.chunks_mut(3 * w))
            .enumerate();
        let last = parts.next_back();
        for (k, (chunk, ring)) in parts {
            let band = &band;
            scope.spawn(move || band(k * rows, chunk, ring));
        }
        if let Some((k, (chunk, ring))) = last {
            band(k * rows, chunk, ring);
        }
    });
}

/// The edge pixels of row `y` (not the first or last) blended into `row`, from the luma
/// of the rows above, at and below it.
fn filter_row(luma: [&[f32]; 3], src: Source<'_>, y: usize, row: &mut [u8]) {
    let w = src.w;
    let [up, mid, down] = luma;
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
