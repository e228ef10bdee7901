//! Line and scatter charts as PNG (plotters' bitmap backend), laid out like the thesis's
//! figures: one or more panels stacked vertically over a shared x axis, each with its own
//! y axis label (with units) and a legend of labelled series in a column right of the
//! plotting area (never over the data). Lines are clipped to their panel's ranges, so a
//! spike beyond a fixed range ends at the frame instead of crossing titles and axes.
//! Colours come from [`crate::view::palette`]: a series given a role colour ([`Series::rgb`])
//! keeps it in every figure.
//!
//! Text uses the DejaVu Sans Mono embedded in the renderer
//! (`testbed/render/assets/DejaVuSansMono.ttf`, registered with plotters' `ab_glyph`
//! font registry), so plotting needs no system fonts; `GlyphBackend` (`glyphs.rs`) draws the text,
//! each glyph at its bearing (plotters' own text drops the bearings).
//!
//! ```no_run
//! use hydromuscle_testbed::view::plot::{Figure, Panel, Series};
//! let t: Vec<f64> = (0..100).map(|k| k as f64 * 0.01).collect();
//! let fig = Figure::new("demo", "time (s)").panel(
//!     Panel::new("angle (deg)").series(Series::line("angle", t.iter().map(|&t| (t, t.sin())))),
//! );
//! fig.save_png(std::path::Path::new("demo.png")).unwrap();
//! ```

use crate::error::{Result, TestbedError};
use crate::view::glyphs::GlyphBackend;
use plotters::coord::cartesian::Cartesian2d;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::Path;
use std::sync::OnceLock;

/// The font family every chart's text uses (registered from the embedded TTF).
const FAMILY: &str = "sans-serif";

/// The colours of successive series without a role ([`crate::view::palette::GENERAL`]).
pub const PALETTE: [RGBColor; 8] = {
    let g = crate::view::palette::GENERAL;
    let mut out = [RGBColor(0, 0, 0); 8];
    let mut i = 0;
    while i < 8 {
        out[i] = RGBColor(g[i].0, g[i].1, g[i].2);
        i += 1;
    }
    out
};

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mark {
    /// A solid polyline through the points.
    Line,
    /// A dashed polyline (references, model predictions).
    Dashed,
    /// A filled circle at each point (measured scatter).
    Points,
    /// A staircase holding each value until the next point (recruitment level, states).
    Step,
}

/// One labelled series of (x, y) points.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// The points, in the order drawn.
    pub points: Vec<(f64, f64)>,
    /// How they are drawn.
    pub mark: Mark,
    /// Palette index override (default: the series' position in its panel).
    pub color: Option<usize>,
    /// A role colour ([`crate::view::palette`]); wins over `color`.
    pub rgb: Option<crate::view::palette::Rgb>,
}

impl Series {
    /// A solid line.
    pub fn line(label: impl Into<String>, points: impl IntoIterator<Item = (f64, f64)>) -> Self {
        Self::with_mark(label, points, Mark::Line)
    }

    /// A dashed line.
    pub fn dashed(label: impl Into<String>, points: impl IntoIterator<Item = (f64, f64)>) -> Self {
        Self::with_mark(label, points, Mark::Dashed)
    }

    /// A scatter of filled circles.
    pub fn points(label: impl Into<String>, points: impl IntoIterator<Item = (f64, f64)>) -> Self {
        Self::with_mark(label, points, Mark::Points)
    }

    /// A staircase.
    pub fn step(label: impl Into<String>, points: impl IntoIterator<Item = (f64, f64)>) -> Self {
        Self::with_mark(label, points, Mark::Step)
    }

    /// A series drawn with `mark`.
    pub fn with_mark(
        label: impl Into<String>,
        points: impl IntoIterator<Item = (f64, f64)>,
        mark: Mark,
    ) -> Self {
        Self {
            label: label.into(),
            points: points.into_iter().collect(),
            mark,
            color: None,
            rgb: None,
        }
    }

    /// The same series in palette colour `index`.
    pub fn color(mut self, index: usize) -> Self {
        self.color = Some(index);
        self
    }

    /// The same series in a role colour of [`crate::view::palette`] (a motor unit, a scheme, a
    /// controller, the reference, ...).
    pub fn rgb(mut self, colour: crate::view::palette::Rgb) -> Self {
        self.rgb = Some(colour);
        self
    }

    fn colour_at(&self, position: usize) -> RGBColor {
        match self.rgb {
            Some((r, g, b)) => RGBColor(r, g, b),
            None => PALETTE[self.color.unwrap_or(position) % PALETTE.len()],
        }
    }
}

/// Where a panel's legend sits in the column right of its plotting area (legends are
/// never drawn over the data): `Upper*` at the top of the column, `Lower*` at its
/// bottom (left and right are kept for the callers that named a corner).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Legend {
    /// Top of the column (default).
    #[default]
    UpperRight,
    /// Top of the column.
    UpperLeft,
    /// Bottom of the column.
    LowerRight,
    /// Bottom of the column.
    LowerLeft,
}

/// One panel: a y axis and the series drawn on it.
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// Y axis label with units, e.g. `angle (deg)`.
    pub y_label: String,
    /// The series.
    pub series: Vec<Series>,
    /// Fixed y range (default: the data's range with a 5 % margin).
    pub y_range: Option<(f64, f64)>,
    /// Where the legend goes.
    pub legend: Legend,
    /// Only whole numbers on the y axis (a count, such as the recruitment level).
    pub integer_ticks: bool,
}

impl Panel {
    /// An empty panel with a y axis label.
    pub fn new(y_label: impl Into<String>) -> Self {
        Self {
            y_label: y_label.into(),
            series: Vec::new(),
            y_range: None,
            legend: Legend::UpperRight,
            integer_ticks: false,
        }
    }

    /// Puts the legend in `corner`.
    pub fn legend(mut self, corner: Legend) -> Self {
        self.legend = corner;
        self
    }

    /// Adds a series.
    pub fn series(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }

    /// Fixes the y range.
    pub fn y_range(mut self, lo: f64, hi: f64) -> Self {
        self.y_range = Some((lo, hi));
        self
    }

    /// Labels only whole numbers on the y axis, one tick each (a count).
    pub fn integer_ticks(mut self) -> Self {
        self.integer_ticks = true;
        self
    }
}

/// A tick label: the value with no more digits than it has (`5`, `0.25`, `-40`, not
/// `5.0`), in scientific notation when very small or large.
pub fn tick_label(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return if v.is_finite() {
            "0".into()
        } else {
            v.to_string()
        };
    }
    if !(1e-3..1e7).contains(&v.abs()) {
        return format!("{v:.2e}");
    }
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.to_string() }
}

/// A figure: a title, a shared x axis and panels stacked top to bottom.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// Title above the top panel.
    pub title: String,
    /// X axis label with units, e.g. `time (s)`.
    pub x_label: String,
    /// Panels, top first.
    pub panels: Vec<Panel>,
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels (default: 300 per panel plus the title).
    pub height: Option<u32>,
    /// Fixed x range (default: the data's range).
    pub x_range: Option<(f64, f64)>,
}

impl Figure {
    /// Default width, pixels.
    pub const WIDTH: u32 = 1000;
    /// Height of one panel, pixels.
    pub const PANEL_HEIGHT: u32 = 300;
    /// Height of the title strip, pixels.
    pub const TITLE_HEIGHT: u32 = 36;

    /// An empty figure.
    pub fn new(title: impl Into<String>, x_label: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            panels: Vec::new(),
            width: Self::WIDTH,
            height: None,
            x_range: None,
        }
    }

    /// Adds a panel below the others.
    pub fn panel(mut self, p: Panel) -> Self {
        self.panels.push(p);
        self
    }

    /// Fixes the x range.
    pub fn x_range(mut self, lo: f64, hi: f64) -> Self {
        self.x_range = Some((lo, hi));
        self
    }

    /// The image size this figure is drawn at, pixels.
    pub fn size(&self) -> (u32, u32) {
        let n = self.panels.len().max(1) as u32;
        (
            self.width,
            self.height
                .unwrap_or(Self::TITLE_HEIGHT + n * Self::PANEL_HEIGHT),
        )
    }

    /// Draws the figure into a PNG at `path`.
    ///
    /// Errors: no panel, a panel without finite points, an image smaller than 200 x 150
    /// pixels, or a drawing or file error (each naming `path`).
    pub fn save_png(&self, path: &Path) -> Result<()> {
        let fail = |message: String| TestbedError::Plot {
            path: path.to_path_buf(),
            message,
        };
        if self.panels.is_empty() {
            return Err(fail(format!("figure '{}' has no panel", self.title)));
        }
        let (w, h) = self.size();
        if w < 200 || h < 150 {
            return Err(TestbedError::invalid(
                "figure size",
                format!("{w}x{h}"),
                "must be at least 200x150 pixels",
            ));
        }
        register_font().map_err(&fail)?;
        let x_range = match self.x_range {
            Some(r) => checked_range("x range", r).map_err(&fail)?,
            None => padded(
                data_range(self.panels.iter().flat_map(|p| &p.series), |pt| pt.0),
                0.0,
            )
            .ok_or_else(|| fail(format!("figure '{}' has no finite points", self.title)))?,
        };
        let root = GlyphBackend(BitMapBackend::new(path, (w, h))).into_drawing_area();
        let de = |e: &dyn std::fmt::Display| fail(e.to_string());
        root.fill(&WHITE).map_err(|e| de(&e))?;
        let (top, body) = root.split_vertically(Self::TITLE_HEIGHT);
        top.draw_text(
            &self.title,
            &TextStyle::from((FAMILY, 20).into_font()).color(&BLACK),
            (12, 8),
        )
        .map_err(|e| de(&e))?;
        let areas = body.split_evenly((self.panels.len(), 1));
        let legend_w = self.legend_width();
        for (i, (area, panel)) in areas.iter().zip(&self.panels).enumerate() {
            let last = i + 1 == self.panels.len();
            self.draw_panel(path, area, panel, last, x_range, legend_w)?;
        }
        root.present().map_err(|e| de(&e))?;
        Ok(())
    }

    /// One legend column for all panels, as wide as the longest label (none without
    /// labels), px.
    fn legend_width(&self) -> Option<u32> {
        let label_px = |l: &str| 40 + (l.chars().count() as f64 * 8.5).ceil() as u32;
        self.panels
            .iter()
            .flat_map(|p| &p.series)
            .filter(|s| !s.label.is_empty())
            .map(|s| label_px(&s.label))
            .max()
            .map(|w| (w + 16).max(120).min(self.width / 3))
    }

    /// Draws `panel` into `area` (the x axis labelled when it is the `last`), its legend
    /// in a column `legend_w` px wide.
    fn draw_panel(
        &self,
        path: &Path,
        area: &DrawingArea<GlyphBackend<BitMapBackend<'_>>, plotters::coord::Shift>,
        panel: &Panel,
        last: bool,
        x_range: (f64, f64),
        legend_w: Option<u32>,
    ) -> Result<()> {
        let fail = |message: String| TestbedError::Plot {
            path: path.to_path_buf(),
            message,
        };
        let de = |e: &dyn std::fmt::Display| fail(e.to_string());
        let y_range = match panel.y_range {
            Some(r) => checked_range("y range", r).map_err(&fail)?,
            None => padded(data_range(&panel.series, |pt| pt.1), 0.05).ok_or_else(|| {
                fail(format!(
                    "panel '{}' of figure '{}' has no finite points",
                    panel.y_label, self.title
                ))
            })?,
        };
        let (plot_area, legend_area) = match legend_w {
            Some(lw) => {
                let (a, b) = area.split_horizontally(area.dim_in_pixel().0 - lw);
                (a, Some(b))
            }
            None => (area.clone(), None),
        };
        let mut chart = ChartBuilder::on(&plot_area)
            .margin_left(10)
            .margin_right(if legend_area.is_some() { 8 } else { 20 })
            .margin_top(6)
            .margin_bottom(6)
            .x_label_area_size(if last { 44 } else { 24 })
            .y_label_area_size(78)
            .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)
            .map_err(|e| de(&e))?;
        let mut mesh = chart.configure_mesh();
        let whole = |v: &f64| {
            if (v - v.round()).abs() < 1e-9 {
                tick_label(v.round())
            } else {
                String::new()
            }
        };
        let plain = |v: &f64| tick_label(*v);
        if panel.integer_ticks {
            let count = (y_range.1.floor() - y_range.0.ceil()).max(0.0) as usize + 1;
            mesh.y_labels(count.clamp(2, 12)).y_label_formatter(&whole);
        } else {
            mesh.y_label_formatter(&plain);
        }
        mesh.x_label_formatter(&plain);
        mesh.y_desc(panel.y_label.as_str())
            .label_style((FAMILY, 14))
            .axis_desc_style((FAMILY, 15))
            .max_light_lines(4)
            .light_line_style(RGBColor(240, 240, 240))
            .bold_line_style(RGBColor(210, 210, 210));
        if last {
            mesh.x_desc(self.x_label.as_str());
        }
        mesh.draw().map_err(|e| de(&e))?;
        let mut legend = Vec::new();
        for (k, s) in panel.series.iter().enumerate() {
            let color = s.colour_at(k);
            draw_series(&mut chart, s, color, (x_range, y_range)).map_err(|e| de(&e))?;
            if !s.label.is_empty() {
                legend.push((s.label.as_str(), s.mark, color));
            }
        }
        if let (Some(la), false) = (legend_area, legend.is_empty()) {
            draw_legend(&la, &legend, panel.legend).map_err(|e| de(&e))?;
        }
        Ok(())
    }
}

/// Draws the legend entries (label, mark, colour) into `area`, top- or bottom-aligned.
/// Draws the finite points of `s` in `color`, clipped to `bounds`.
fn draw_series<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    s: &Series,
    color: RGBColor,
    bounds: ((f64, f64), (f64, f64)),
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let pts: Vec<(f64, f64)> = s
        .points
        .iter()
        .copied()
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .collect();
    let style = color.stroke_width(2);
    match s.mark {
        Mark::Points => {
            let inside = pts.into_iter().filter(|p| inside(*p, bounds));
            chart.draw_series(inside.map(|p| Circle::new(p, 4, color.filled())))?;
        }
        Mark::Line | Mark::Step | Mark::Dashed => {
            let line = if s.mark == Mark::Step {
                staircase(&pts)
            } else {
                pts
            };
            for run in clip_polyline(&line, bounds) {
                if s.mark == Mark::Dashed {
                    chart.draw_series(DashedLineSeries::new(run, 8, 5, style))?;
                } else {
                    chart.draw_series(LineSeries::new(run, style))?;
                }
            }
        }
    }
    Ok(())
}

fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    entries: &[(&str, Mark, RGBColor)],
    place: Legend,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let row = 20i32;
    let (_, h) = area.dim_in_pixel();
    let block = row * entries.len() as i32 + 8;
    let top = match place {
        Legend::UpperRight | Legend::UpperLeft => 12,
        Legend::LowerRight | Legend::LowerLeft => (h as i32 - block - 40).max(12),
    };
    let font = TextStyle::from((FAMILY, 14).into_font()).color(&BLACK);
    for (i, (label, mark, colour)) in entries.iter().enumerate() {
        let y = top + 8 + row * i as i32 + row / 2;
        let x = 8;
        match mark {
            Mark::Dashed => {
                area.draw(&PathElement::new(
                    vec![(x, y), (x + 8, y)],
                    colour.stroke_width(3),
                ))?;
                area.draw(&PathElement::new(
                    vec![(x + 14, y), (x + 22, y)],
                    colour.stroke_width(3),
                ))?;
            }
            Mark::Points => area.draw(&Circle::new((x + 11, y), 4, colour.filled()))?,
            Mark::Line | Mark::Step => area.draw(&PathElement::new(
                vec![(x, y), (x + 22, y)],
                colour.stroke_width(3),
            ))?,
        }
        area.draw_text(label, &font, (x + 30, y - 8))?;
    }
    Ok(())
}

/// Whether `p` lies in the ranges `((x0, x1), (y0, y1))`.
fn inside(p: (f64, f64), ((x0, x1), (y0, y1)): ((f64, f64), (f64, f64))) -> bool {
    p.0 >= x0 && p.0 <= x1 && p.1 >= y0 && p.1 <= y1
}

/// The parts of the polyline `pts` inside the ranges (Liang-Barsky on each segment): a
/// segment leaving the box ends on its edge, and the line goes on where it comes back.
fn clip_polyline(pts: &[(f64, f64)], bounds: ((f64, f64), (f64, f64))) -> Vec<Vec<(f64, f64)>> {
    let ((x0, x1), (y0, y1)) = bounds;
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    if pts.len() == 1 && inside(pts[0], bounds) {
        return vec![pts.to_vec()];
    }
    for w in pts.windows(2) {
        let ((ax, ay), (bx, by)) = (w[0], w[1]);
        let (dx, dy) = (bx - ax, by - ay);
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        let mut visible = true;
        for (p, q) in [(-dx, ax - x0), (dx, x1 - ax), (-dy, ay - y0), (dy, y1 - ay)] {
            if p == 0.0 {
                if q < 0.0 {
                    visible = false;
                    break;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
            }
        }
        if !visible || t0 > t1 {
            if !current.is_empty() {
                runs.push(std::mem::take(&mut current));
            }
            continue;
        }
        let a = (ax + t0 * dx, ay + t0 * dy);
        let b = (ax + t1 * dx, ay + t1 * dy);
        if current.last() != Some(&a) {
            if !current.is_empty() {
                runs.push(std::mem::take(&mut current));
            }
            current.push(a);
        }
        current.push(b);
        if t1 < 1.0 {
            runs.push(std::mem::take(&mut current));
        }
    }
    if !current.is_empty() {
        runs.push(current);
    }
    runs
}

/// Registers the embedded DejaVu Sans Mono as plotters' `sans-serif` family (once).
fn register_font() -> std::result::Result<(), String> {
    static DONE: OnceLock<std::result::Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        plotters::style::register_font(
            FAMILY,
            FontStyle::Normal,
            hydromuscle_render::overlay::FONT_TTF,
        )
        .map_err(|_| "the embedded DejaVu Sans Mono font does not load".to_string())
    })
    .clone()
}

fn checked_range(what: &str, (lo, hi): (f64, f64)) -> std::result::Result<(f64, f64), String> {
    if lo.is_finite() && hi.is_finite() && hi > lo {
        Ok((lo, hi))
    } else {
        Err(format!("{what} {lo} .. {hi} must be finite and increasing"))
    }
}

/// Smallest and largest finite coordinate of all points of `series`.
fn data_range<'a>(
    series: impl IntoIterator<Item = &'a Series>,
    coord: impl Fn(&(f64, f64)) -> f64,
) -> Option<(f64, f64)> {
    let mut r: Option<(f64, f64)> = None;
    for s in series {
        for p in s
            .points
            .iter()
            .filter(|(x, y)| x.is_finite() && y.is_finite())
        {
            let v = coord(p);
            r = Some(r.map_or((v, v), |(lo, hi)| (lo.min(v), hi.max(v))));
        }
    }
    r
}

/// `range` widened by `margin` of its span on each side; a flat range gets +-1 (or +-5 %).
fn padded(range: Option<(f64, f64)>, margin: f64) -> Option<(f64, f64)> {
    let (lo, hi) = range?;
    let span = hi - lo;
    if span <= f64::EPSILON * lo.abs().max(hi.abs()).max(1.0) {
        let d = if lo == 0.0 { 1.0 } else { 0.05 * lo.abs() };
        return Some((lo - d, hi + d));
    }
    Some((lo - margin * span, hi + margin * span))
}

/// The staircase through `pts`: each value held until the next point's x.
fn staircase(pts: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(2 * pts.len());
    for (i, &(x, y)) in pts.iter().enumerate() {
        if i > 0 {
            out.push((x, pts[i - 1].1));
        }
        out.push((x, y));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn staircase_holds_each_value_until_the_next_point() {
        let s = staircase(&[(0.0, 1.0), (1.0, 2.0), (3.0, 1.0)]);
        assert_eq!(
            s,
            vec![(0.0, 1.0), (1.0, 1.0), (1.0, 2.0), (3.0, 2.0), (3.0, 1.0)]
        );
    }

    /// Symptom: spikes ran through the titles and below the axes of a
    /// panel with a fixed range. Cause: plotters draws lines beyond the plotting area.
    /// Fix: lines are clipped to the panel's ranges.
    #[test]
    fn lines_are_clipped_to_their_panel() {
        let b = ((0.0, 10.0), (-1.0, 1.0));
        // a spike to 100 between x = 4 and 6 leaves at y = 1 and comes back
        let runs = clip_polyline(&[(0.0, 0.0), (5.0, 100.0), (10.0, 0.0)], b);
        assert_eq!(runs.len(), 2, "{runs:?}");
        for r in &runs {
            assert!(r.iter().all(|p| inside(*p, b)), "{r:?}");
        }
        assert!((runs[0].last().unwrap().1 - 1.0).abs() < 1e-12);
        assert!((runs[0].last().unwrap().0 - 0.05).abs() < 1e-12);
        // entirely inside: one run, the points themselves
        let pts = [(1.0, 0.5), (2.0, -0.5), (3.0, 0.0)];
        assert_eq!(clip_polyline(&pts, b), vec![pts.to_vec()]);
        // entirely outside: nothing
        assert!(clip_polyline(&[(1.0, 5.0), (2.0, 6.0)], b).is_empty());
    }

    #[test]
    fn ranges_skip_non_finite_points_and_pad_flat_data() {
        let s = Series::line("a", [(0.0, 2.0), (f64::NAN, 9.0), (1.0, 2.0)]);
        assert_eq!(data_range([&s], |p| p.0), Some((0.0, 1.0)));
        let (lo, hi) = padded(data_range([&s], |p| p.1), 0.05).unwrap();
        assert!(lo < 2.0 && hi > 2.0, "{lo} {hi}");
        assert_eq!(padded(None, 0.05), None);
    }

    #[test]
    fn a_figure_without_panels_or_points_is_an_error_naming_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x.png");
        let e = Figure::new("t", "x").save_png(&p).unwrap_err().to_string();
        assert!(e.contains("x.png") && e.contains("no panel"), "{e}");
        let e = Figure::new("t", "x")
            .panel(Panel::new("y").series(Series::line("a", [(f64::NAN, 1.0)])))
            .save_png(&p)
            .unwrap_err()
            .to_string();
        assert!(e.contains("no finite points"), "{e}");
        let e = Figure::new("t", "x")
            .x_range(1.0, 0.0)
            .panel(Panel::new("y").series(Series::line("a", [(0.0, 1.0)])))
            .save_png(&p)
            .unwrap_err()
            .to_string();
        assert!(e.contains("x range"), "{e}");
    }
}
