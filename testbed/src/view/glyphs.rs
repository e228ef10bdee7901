//! Chart text with each glyph at its own place. plotters 0.3.7's `ab_glyph` text drops
//! every glyph's left side bearing (it draws a glyph's ink from the pen position), so in
//! the monospace DejaVu Sans Mono a narrow glyph sits at the left of its cell: "- 40. 0",
//! "( deg)". [`GlyphBackend`] wraps a drawing backend and draws text itself, each glyph's
//! ink at the pen position plus its bearing (ab_glyph's pixel bounds of the glyph
//! positioned at the pen), keeping plotters' layout box, anchors, rotation and vertical
//! placement; everything else goes to the wrapped backend.

use ab_glyph::{Font, FontRef, ScaleFont};
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
};
use std::sync::OnceLock;

/// The embedded DejaVu Sans Mono, parsed once.
fn font() -> Option<&'static FontRef<'static>> {
    static FONT: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    FONT.get_or_init(|| FontRef::try_from_slice(hydromuscle_render::overlay::FONT_TTF).ok())
        .as_ref()
}

/// Calls `put(x, y, coverage)` for the pixels of `text` at `size` px, the pen starting at
/// x = 0 and the text's middle at y = size / 2 (plotters' vertical placement).
fn draw_glyphs<E>(
    text: &str,
    size: f32,
    mut put: impl FnMut(i32, i32, f32) -> Result<(), E>,
) -> Result<(), E> {
    let Some(font) = font() else { return Ok(()) };
    let scaled = font.as_scaled(size);
    let (mut pen, mut prev) = (0.0f32, None);
    let mut pixels = Vec::new();
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(p) = prev {
            pen += scaled.kern(p, id);
        }
        prev = Some(id);
        let glyph = id.with_scale_and_position(size, ab_glyph::point(pen, 0.0));
        if let Some(q) = scaled.outline_glyph(glyph) {
            let r = q.px_bounds();
            let (x0, y0) = (r.min.x as i32, (size / 2.0 + r.min.y) as i32);
            pixels.clear();
            q.draw(|x, y, a| pixels.push((x as i32, y as i32, a)));
            for &(x, y, a) in &pixels {
                put(x0 + x, y0 + y, a)?;
            }
        }
        pen += scaled.h_advance(id);
    }
    Ok(())
}

/// A drawing backend whose text glyphs keep their bearings (see the module's doc).
pub struct GlyphBackend<DB>(pub DB);

impl<DB: DrawingBackend> DrawingBackend for GlyphBackend<DB> {
    type ErrorType = DB::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.0.get_size()
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.present()
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_path(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.fill_polygon(vert, style)
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.0.blit_bitmap(pos, size, src)
    }

    /// plotters' own text drawing (layout box, anchor, rotation) with [`draw_glyphs`].
    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let ((min_x, min_y), (max_x, max_y)) = style
            .layout_box(text)
            .map_err(|e| DrawingErrorKind::FontError(Box::new(e)))?;
        let (width, height) = (max_x - min_x, max_y - min_y);
        let dx = match style.anchor().h_pos {
            HPos::Left => 0,
            HPos::Right => -width,
            HPos::Center => -width / 2,
        };
        let dy = match style.anchor().v_pos {
            VPos::Top => 0,
            VPos::Center => -height / 2,
            VPos::Bottom => -height,
        };
        let trans = style.transform();
        let (w, h) = self.get_size();
        draw_glyphs(text, style.size() as f32, |x, y, a| {
            let (x, y) = trans.transform(x + dx - min_x, y + dy - min_y);
            let (x, y) = (pos.0 + x, pos.1 + y);
            if x >= 0 && x < w as i32 && y >= 0 && y < h as i32 {
                let c = BackendColor {
                    alpha: color.alpha * f64::from(a),
                    rgb: color.rgb,
                };
                self.0.draw_pixel((x, y), c)
            } else {
                Ok(())
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The ink of the "0" after a "." starts one cell after the dot's cell, not at the
    /// dot's ink's end: the gap between a "." and the next glyph is the font's own.
    #[test]
    fn a_glyph_after_a_dot_starts_in_its_own_cell() {
        let ink_columns = |text: &str| {
            let mut xs = std::collections::BTreeSet::new();
            draw_glyphs::<()>(text, 20.0, |x, _, a| {
                if a > 0.3 {
                    xs.insert(x);
                }
                Ok(())
            })
            .unwrap();
            xs
        };
        let cell = font()
            .unwrap()
            .as_scaled(20.0)
            .h_advance(font().unwrap().glyph_id('0'));
        // "0" alone and "." + "0": the second's "0" is exactly one cell to the right
        let zero = ink_columns("0");
        let dot_zero = ink_columns(".0");
        let first_zero = *zero.iter().next().unwrap();
        let last = *dot_zero.iter().next_back().unwrap();
        let shifted = *zero.iter().next_back().unwrap() + cell.round() as i32;
        assert!((last - shifted).abs() <= 1, "{last} vs {shifted}");
        // the dot's ink is in the middle of its cell, not at its left edge
        let dot = ink_columns(".");
        let dot_left = *dot.iter().next().unwrap();
        assert!(dot_left >= 3 && first_zero >= 0, "dot at {dot_left}");
    }
}
