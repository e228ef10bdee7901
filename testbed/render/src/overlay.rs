//! The text overlay, rasterised on the CPU with `fontdue` from the embedded DejaVu Sans
//! Mono (Bitstream Vera licence, `assets/DejaVu-LICENSE`) and composited onto the
//! read-back frame: pixel-exact glyphs at any resolution, no GPU text pipeline.

use std::collections::HashMap;

use crate::colormap::viridis;
use crate::image::Image;
use crate::scene::Overlay;

/// The embedded font file.
pub const FONT_TTF: &[u8] = include_bytes!("../assets/DejaVuSansMono.ttf");

/// Text colour (sRGB bytes).
pub const TEXT_COLOUR: [u8; 3] = [238, 238, 238];
/// Background of the text box (sRGB bytes) and its opacity.
pub const BOX_COLOUR: ([u8; 3], f32) = ([10, 12, 16], 0.66);

/// Rasterises and caches glyphs at one size and paints overlays.
pub struct OverlayPainter {
    font: fontdue::Font,
    px: f32,
    ascent: f32,
    line_height: i32,
    advance: i32,
    glyphs: HashMap<char, (fontdue::Metrics, Vec<u8>)>,
}

/// Where the overlay's box was drawn: x, y, width, height in pixels.
pub type OverlayRect = [u32; 4];

impl OverlayPainter {
    /// A painter whose text size suits an image `image_height` pixels tall (17 px at 720p).
    pub fn new(image_height: u32) -> OverlayPainter {
        let font = fontdue::Font::from_bytes(FONT_TTF, fontdue::FontSettings::default())
            .expect("the embedded DejaVu Sans Mono parses (checked by a test)");
        let px = (image_height as f32 / 720.0 * 17.0).round().max(9.0);
        let lm = font
            .horizontal_line_metrics(px)
            .expect("DejaVu has horizontal metrics");
        let advance = font.metrics('M', px).advance_width.round() as i32;
        OverlayPainter {
            font,
            px,
            ascent: lm.ascent,
            line_height: lm.new_line_size.ceil() as i32,
            advance,
            glyphs: HashMap::new(),
        }
    }

    /// Font size in pixels.
    pub fn font_px(&self) -> f32 {
        self.px
    }

    fn text_lines(overlay: &Overlay) -> Vec<String> {
        let key_w = overlay
            .rows
            .iter()
            .map(|(k, _)| k.chars().count())
            .max()
            .unwrap_or(0);
        let mut lines = overlay.lines.clone();
        lines.extend(
            overlay
                .rows
                .iter()
                .map(|(k, v)| format!("{k:<key_w$}  {v}")),
        );
        lines
    }

    /// The rectangle the overlay occupies in an image of the given size, `None` when the
    /// overlay is empty.
    pub fn layout(&self, overlay: &Overlay, width: u32, height: u32) -> Option<OverlayRect> {
        let lines = Self::text_lines(overlay);
        if lines.is_empty() && overlay.legend.is_none() {
            return None;
        }
        let pad = (self.px * 0.6) as i32;
        let margin = self.px as i32;
        let mut cols = lines.iter().map(|l| l.chars().count()).max().unwrap_or(0) as i32;
        let mut rows = lines.len() as i32;
        if let Some(label) = &overlay.legend {
            cols = cols.max(label.chars().count() as i32 + 1).max(24);
            rows += 2;
        }
        let w = (cols * self.advance + 2 * pad)
            .min(width as i32 - margin)
            .max(0) as u32;
        let h = (rows * self.line_height + 2 * pad)
            .min(height as i32 - margin)
            .max(0) as u32;
        Some([margin as u32, margin as u32, w, h])
    }

    /// Paints `overlay` onto `img`; `max_pa` labels the colour bar.
    pub fn paint(
        &mut self,
        img: &mut Image,
        overlay: &Overlay,
        max_pa: f32,
    ) -> Option<OverlayRect> {
        let rect = self.layout(overlay, img.width, img.height)?;
        let [bx, by, bw, bh] = rect;
        let (bg, alpha) = BOX_COLOUR;
        // the box's blend of each channel value, tabulated (the same arithmetic as
        // `blend`, once per value instead of once per pixel)
        let table: [[u8; 256]; 3] =
            std::array::from_fn(|k| std::array::from_fn(|d| blend_value(d as u8, bg[k], alpha)));
        let (x0, x1) = (
            bx.min(img.width) as usize,
            (bx + bw).min(img.width) as usize,
        );
        let w = img.width as usize;
        for y in by..(by + bh).min(img.height) {
            let row = &mut img.rgba[(y as usize * w + x0) * 4..(y as usize * w + x1) * 4];
            for p in row.chunks_exact_mut(4) {
                for k in 0..3 {
                    p[k] = table[k][p[k] as usize];
                }
            }
        }
        let pad = (self.px * 0.6) as i32;
        let x0 = bx as i32 + pad;
        let mut baseline = by as i32 + pad + self.ascent.round() as i32;
        for line in Self::text_lines(overlay) {
            self.draw_text(img, x0, baseline, &line);
            baseline += self.line_height;
        }
        if let Some(label) = &overlay.legend {
            // label line, then a gradient bar with 0 and the maximum at its ends
            self.draw_text(img, x0, baseline, label);
            let bar_top = baseline + self.line_height - self.ascent.round() as i32;
            let bar_h = (self.line_height as f32 * 0.6) as i32;
            let max_label = format!("{:.1} bar", max_pa / 1e5);
            let bar_x0 = x0 + 2 * self.advance;
            let bar_x1 =
                (bx + bw) as i32 - pad - (max_label.chars().count() as i32 + 1) * self.advance;
            self.draw_text(img, x0, bar_top + bar_h, "0");
            self.draw_text(img, bar_x1 + self.advance, bar_top + bar_h, &max_label);
            for x in bar_x0..bar_x1.max(bar_x0) {
                let t = (x - bar_x0) as f32 / (bar_x1 - bar_x0).max(1) as f32;
                let c = viridis(t).map(|v| (v * 255.0).round() as u8);
                for y in bar_top..bar_top + bar_h {
                    blend(img, x, y, c, 1.0);
                }
            }
        }
        Some(rect)
    }

    fn draw_text(&mut self, img: &mut Image, x: i32, baseline: i32, text: &str) {
        let mut pen = x;
        for ch in text.chars() {
            let (font, px) = (&self.font, self.px);
            let (m, bitmap) = self
                .glyphs
                .entry(ch)
                .or_insert_with(|| font.rasterize(ch, px));
            let left = pen + m.xmin;
            let top = baseline - m.ymin - m.height as i32;
            for gy in 0..m.height {
                for gx in 0..m.width {
                    let cov = bitmap[gy * m.width + gx];
                    if cov > 0 {
                        blend(
                            img,
                            left + gx as i32,
                            top + gy as i32,
                            TEXT_COLOUR,
                            cov as f32 / 255.0,
                        );
                    }
                }
            }
            pen += self.advance;
        }
    }
}

fn blend(img: &mut Image, x: i32, y: i32, c: [u8; 3], a: f32) {
    if x < 0 || y < 0 || x >= img.width as i32 || y >= img.height as i32 {
        return;
    }
    let i = (y as usize * img.width as usize + x as usize) * 4;
    for (k, &ck) in c.iter().enumerate() {
        img.rgba[i + k] = blend_value(img.rgba[i + k], ck, a);
    }
}

/// `d` blended towards `c` by the opacity `a` (sRGB bytes).
#[inline]
fn blend_value(d: u8, c: u8, a: f32) -> u8 {
    let d = d as f32;
    (d + (c as f32 - d) * a).round() as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_font_parses_and_has_the_glyphs_we_print() {
        let f = fontdue::Font::from_bytes(FONT_TTF, fontdue::FontSettings::default()).unwrap();
        for ch in "0123456789.,:-+% abcxyz ABCXYZ theta".chars() {
            assert!(
                ch == ' ' || f.lookup_glyph_index(ch) != 0,
                "glyph {ch:?} missing"
            );
        }
        assert_ne!(f.lookup_glyph_index('θ'), 0, "theta");
        assert_ne!(f.lookup_glyph_index('°'), 0, "degree sign");
    }

    #[test]
    fn text_lands_inside_the_box_and_nowhere_else() {
        let mut img = Image::new(640, 360);
        img.rgba.fill(255);
        let mut p = OverlayPainter::new(360);
        let ov = Overlay {
            lines: vec!["t = 1.250 s".into()],
            rows: vec![("level".into(), "2 of 3".into())],
            legend: None,
        };
        let [x, y, w, h] = p.paint(&mut img, &ov, 8.27e5).unwrap();
        let mut bright_in_box = 0;
        for yy in 0..img.height {
            for xx in 0..img.width {
                let px = img.pixel(xx, yy).unwrap();
                let inside = xx >= x && xx < x + w && yy >= y && yy < y + h;
                if !inside {
                    assert_eq!(
                        px,
                        [255, 255, 255, 255],
                        "pixel ({xx}, {yy}) outside the box changed"
                    );
                } else if px[0] > 150 {
                    bright_in_box += 1;
                }
            }
        }
        // box background is dark; glyph strokes are bright
        assert!(bright_in_box > 100, "only {bright_in_box} text pixels");
        assert!(
            img.pixel(x + 1, y + h - 2).unwrap()[0] < 120,
            "box background is dark"
        );
    }
}
