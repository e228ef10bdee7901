//! Acceptance bands and the comparison table: every number the thesis reports, beside
//! ours, with the band it must fall in.
//!
//! **The band rule** (stated once, at the top of the report, from the thesis's own
//! wording; no per-row tolerances):
//! - a number stated plainly (a table entry, "57 %"): within +-10 % of it;
//! - a number the thesis qualifies ("approximately", "about", "~", "almost"): within
//!   +-20 % of it;
//! - a bound ("> 60 %", "below 1 deg", "over 4 deg"): that side of the bound;
//! - a range the thesis gives ("0.2-0.3 bar"): inside the range.

use std::fmt;

/// Relative half-width of the band of a plainly stated number.
pub const PLAIN_TOLERANCE: f64 = 0.10;
/// Relative half-width of the band of an "approximately" / "about" number.
pub const ABOUT_TOLERANCE: f64 = 0.20;

/// How the thesis states a value; decides its acceptance band.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stated {
    /// A plain number (table entries, measured averages): +-10 %.
    Plain(f64),
    /// "approximately" / "about" / "~" / "almost": +-20 %.
    About(f64),
    /// "more than" / "over" / "> x".
    Above(f64),
    /// "less than" / "below" / "< x".
    Below(f64),
    /// "from a to b".
    Range(f64, f64),
}

impl Stated {
    /// The acceptance band `[lo, hi]` (infinite on an open side).
    pub fn band(self) -> (f64, f64) {
        let rel = |v: f64, t: f64| {
            let d = (v * t).abs();
            (v - d, v + d)
        };
        match self {
            Stated::Plain(v) => rel(v, PLAIN_TOLERANCE),
            Stated::About(v) => rel(v, ABOUT_TOLERANCE),
            Stated::Above(v) => (v, f64::INFINITY),
            Stated::Below(v) => (f64::NEG_INFINITY, v),
            Stated::Range(a, b) => (a.min(b), a.max(b)),
        }
    }

    /// The value the difference is taken against (a bound, or a range's midpoint).
    pub fn nominal(self) -> f64 {
        match self {
            Stated::Plain(v) | Stated::About(v) | Stated::Above(v) | Stated::Below(v) => v,
            Stated::Range(a, b) => 0.5 * (a + b),
        }
    }

    /// Whether `ours` falls inside the band (NaN never does; an infinite value only
    /// inside a band open on that side, e.g. a bandwidth above the tested range).
    pub fn accepts(self, ours: f64) -> bool {
        let (lo, hi) = self.band();
        !ours.is_nan() && ours >= lo && ours <= hi
    }

    /// The thesis's wording of the value, with `unit`.
    pub fn describe(self, unit: &str, digits: usize) -> String {
        let f = |v: f64| format!("{v:.digits$}");
        let u = if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        };
        match self {
            Stated::Plain(v) => format!("{}{u}", f(v)),
            Stated::About(v) => format!("~{}{u}", f(v)),
            Stated::Above(v) => format!("> {}{u}", f(v)),
            Stated::Below(v) => format!("< {}{u}", f(v)),
            Stated::Range(a, b) => format!("{} .. {}{u}", f(a), f(b)),
        }
    }
}

/// One row of a comparison table.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// What is compared.
    pub quantity: String,
    /// Where the thesis reports it (figure, table, section).
    pub source: String,
    /// The thesis's value.
    pub thesis: Stated,
    /// Unit of both values (as printed).
    pub unit: String,
    /// Our value (`None`: not produced by this run, e.g. a reduced report).
    pub ours: Option<f64>,
    /// Decimals printed.
    pub digits: usize,
}

impl Row {
    /// A row with 2 decimals.
    pub fn new(
        quantity: impl Into<String>,
        source: impl Into<String>,
        thesis: Stated,
        unit: impl Into<String>,
        ours: Option<f64>,
    ) -> Self {
        Self {
            quantity: quantity.into(),
            source: source.into(),
            thesis,
            unit: unit.into(),
            ours,
            digits: 2,
        }
    }

    /// The same row printed with `digits` decimals.
    pub fn digits(mut self, digits: usize) -> Self {
        self.digits = digits;
        self
    }

    /// Ours minus the thesis's nominal value.
    pub fn difference(&self) -> Option<f64> {
        self.ours.map(|o| o - self.thesis.nominal())
    }

    /// Whether ours lies inside the band (`None`: no value of ours).
    pub fn inside(&self) -> Option<bool> {
        self.ours.map(|o| self.thesis.accepts(o))
    }
}

/// Formats a band end (infinite ends print as `-inf` / `inf`).
fn end(v: f64, digits: usize) -> String {
    if v == f64::INFINITY {
        "inf".into()
    } else if v == f64::NEG_INFINITY {
        "-inf".into()
    } else {
        format!("{v:.digits$}")
    }
}

/// The rows as a Markdown table: quantity, figure/table, thesis value, band, ours,
/// difference, inside band.
pub fn markdown_table(rows: &[Row]) -> String {
    let mut s = String::from(
        "| quantity | figure/table | thesis | acceptance band | ours | difference | inside band |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let d = r.digits;
        let (lo, hi) = r.thesis.band();
        let ours = r.ours.map_or("not run".into(), |o| format!("{o:.d$}"));
        let diff = r.difference().map_or("-".into(), |x| format!("{x:+.d$}"));
        let inside = match r.inside() {
            Some(true) => "yes",
            Some(false) => "**no**",
            None => "-",
        };
        s.push_str(&format!(
            "| {} | {} | {} | [{}, {}] | {} | {} | {} |\n",
            r.quantity,
            r.source,
            r.thesis.describe(&r.unit, d),
            end(lo, d),
            end(hi, d),
            ours,
            diff,
            inside
        ));
    }
    s
}

/// Counts of rows inside, outside and without a value.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Tally {
    /// Inside the band.
    pub inside: usize,
    /// Outside the band.
    pub outside: usize,
    /// Not produced.
    pub missing: usize,
}

impl Tally {
    /// Counts `rows`.
    pub fn of<'a>(rows: impl IntoIterator<Item = &'a Row>) -> Self {
        let mut t = Self::default();
        for r in rows {
            match r.inside() {
                Some(true) => t.inside += 1,
                Some(false) => t.outside += 1,
                None => t.missing += 1,
            }
        }
        t
    }
}

impl fmt::Display for Tally {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} inside the band, {} outside, {} not run",
            self.inside, self.outside, self.missing
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_values_get_ten_percent_and_about_values_twenty() {
        assert_eq!(Stated::Plain(57.0).band(), (57.0 - 5.7, 57.0 + 5.7));
        assert!(Stated::Plain(57.0).accepts(51.4) && !Stated::Plain(57.0).accepts(51.2));
        let (lo, hi) = Stated::About(67.0).band();
        assert!((lo - 53.6).abs() < 1e-9 && (hi - 80.4).abs() < 1e-9);
        // negative values (dB) widen symmetrically too
        let (lo, hi) = Stated::About(-11.0).band();
        assert!(
            (lo + 13.2).abs() < 1e-9 && (hi + 8.8).abs() < 1e-9,
            "{lo} {hi}"
        );
    }

    #[test]
    fn bounds_and_ranges_are_one_sided_or_closed() {
        assert!(Stated::Above(60.0).accepts(60.0) && !Stated::Above(60.0).accepts(59.9));
        assert!(Stated::Below(1.0).accepts(-5.0) && !Stated::Below(1.0).accepts(1.01));
        assert!(Stated::Range(0.3, 0.2).accepts(0.25) && !Stated::Range(0.2, 0.3).accepts(0.31));
        assert_eq!(Stated::Range(0.2, 0.3).nominal(), 0.25);
        assert!(!Stated::Plain(1.0).accepts(f64::NAN));
    }

    #[test]
    fn an_infinite_bandwidth_is_inside_an_open_bound_only() {
        // regression: "> 1 Hz" rejected a bandwidth with no -3 dB crossing (inf)
        assert!(Stated::Above(1.0).accepts(f64::INFINITY));
        assert!(!Stated::About(0.375).accepts(f64::INFINITY));
        assert!(!Stated::Below(1.0).accepts(f64::INFINITY));
        assert!(!Stated::Plain(1.0).accepts(f64::NEG_INFINITY));
    }

    #[test]
    fn rows_report_difference_and_verdict_and_the_table_prints_them() {
        let rows = vec![
            Row::new(
                "SEM average efficiency",
                "Fig 2.16",
                Stated::Plain(39.0),
                "%",
                Some(41.0),
            )
            .digits(1),
            Row::new(
                "PI lag, 1/4 Hz",
                "Fig 3.8",
                Stated::About(67.0),
                "deg",
                Some(40.0),
            ),
            Row::new("bandwidth", "Table 3.2", Stated::Above(1.0), "Hz", None),
        ];
        assert_eq!(rows[0].difference(), Some(2.0));
        assert_eq!(rows[0].inside(), Some(true));
        assert_eq!(rows[1].inside(), Some(false));
        assert_eq!(rows[2].inside(), None);
        let t = markdown_table(&rows);
        assert!(
            t.contains(
                "| SEM average efficiency | Fig 2.16 | 39.0 % | [35.1, 42.9] | 41.0 | +2.0 | yes |"
            ),
            "{t}"
        );
        assert!(t.contains("| ~67.00 deg |") && t.contains("**no**"), "{t}");
        assert!(t.contains("[1.00, inf] | not run | - | - |"), "{t}");
        assert_eq!(
            Tally::of(&rows),
            Tally {
                inside: 1,
                outside: 1,
                missing: 1
            }
        );
    }
}
