//! Acceptance bands and the comparison table: every number the thesis reports, beside
//! ours, with the band it must fall in and the kind of agreement it is
//! ([`crate::ledger::Kind`]: a prediction, or a row a preset was calibrated or fitted to).
//!
//! **The band rule** (stated once, at the top of the report, from the thesis's own
//! wording; no per-row tolerances):
//! - a number stated plainly (a table entry, "57 %"): within +-10 % of it;
//! - a number the thesis qualifies ("approximately", "about", "~", "around"): within
//!   +-20 % of it;
//! - a bound ("> 60 %", "below 1 deg", "over 4 deg"): that side of the bound;
//! - a range the thesis gives ("0.2-0.3 bar"): inside the range.
//!
//! **A missing value is never zero**: a row whose value was not produced (a run that
//! reports no efficiency, a step that never settles) carries the reason instead of a
//! number, prints it, and counts as outside its band.

use crate::ledger::Kind;
use crate::reason::Reason;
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
    /// "approximately" / "about" / "~" / "around": +-20 %.
    About(f64),
    /// "more than" / "over" / "> x".
    Above(f64),
    /// "less than" / "below" / "do not exceed" / "< x".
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

    /// Whether `ours` falls inside the band (NaN never does, nor anything against a NaN
    /// thesis value; an infinite value only inside a band open on that side, e.g. a
    /// bandwidth above the tested range).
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

/// Our value of a row, or why there is none.
#[derive(Clone, Debug, PartialEq)]
pub enum Ours {
    /// The number we produced.
    Value(f64),
    /// No number: the reason (counts as outside the band).
    Missing(String),
}

impl Ours {
    /// `Some(v)` as a value, `None` as missing with `reason`.
    pub fn from_option(v: Option<f64>, reason: impl Into<String>) -> Self {
        v.map_or_else(|| Ours::Missing(reason.into()), Ours::Value)
    }

    /// The number, if there is one.
    pub fn value(&self) -> Option<f64> {
        match self {
            Ours::Value(v) => Some(*v),
            Ours::Missing(_) => None,
        }
    }
}

/// One row of a comparison table.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Stable, readable identifier (`ch2.table_2_2.4.54kg.rl2`): the key of the row in
    /// the expectation file ([`crate::ledger`]).
    pub id: String,
    /// What is compared.
    pub quantity: String,
    /// Where the thesis reports it (figure, table, section).
    pub source: String,
    /// The thesis's value.
    pub thesis: Stated,
    /// Unit of both values (as printed).
    pub unit: String,
    /// Our value, or why there is none.
    pub ours: Ours,
    /// Decimals printed.
    pub digits: usize,
    /// Prediction, check, or calibrated / fitted to this number (with the preset values
    /// it fixes).
    pub kind: Kind,
    /// Why the row lies outside its band (printed only when it does; none given prints
    /// `unexplained`).
    pub reason: Option<Reason>,
}

impl Row {
    /// A predicted row with 2 decimals and no value yet (missing: "not produced");
    /// give it one with [`Row::value`] or [`Row::maybe`].
    pub fn new(
        id: impl Into<String>,
        quantity: impl Into<String>,
        source: impl Into<String>,
        thesis: Stated,
        unit: impl Into<String>,
    ) -> Self {
        Self {
            id: id.into(),
            quantity: quantity.into(),
            source: source.into(),
            thesis,
            unit: unit.into(),
            ours: Ours::Missing("not produced".into()),
            digits: 2,
            kind: Kind::Predicted,
            reason: None,
        }
    }

    /// The row with `reason`, the cause it gives where it lies outside its band.
    pub fn why(mut self, reason: Reason) -> Self {
        self.reason = Some(reason);
        self
    }

    /// The "why outside" cell: empty inside the band, the reason (or `unexplained`)
    /// outside it.
    pub fn why_outside(&self) -> String {
        if self.inside() {
            return String::new();
        }
        self.reason
            .clone()
            .unwrap_or(Reason::Unexplained(String::new()))
            .render()
    }

    /// The row with our value `v`.
    pub fn value(mut self, v: f64) -> Self {
        self.ours = Ours::Value(v);
        self
    }

    /// The row with our value `v`, or missing with `reason` when `v` is `None`.
    pub fn maybe(mut self, v: Option<f64>, reason: impl Into<String>) -> Self {
        self.ours = Ours::from_option(v, reason);
        self
    }

    /// The row with `ours`.
    pub fn ours(mut self, ours: Ours) -> Self {
        self.ours = ours;
        self
    }

    /// The same row printed with `digits` decimals.
    pub fn digits(mut self, digits: usize) -> Self {
        self.digits = digits;
        self
    }

    /// The row with kind `kind`.
    pub fn kind(mut self, kind: Kind) -> Self {
        self.kind = kind;
        self
    }

    /// Ours minus the thesis's nominal value (`None`: no value of ours).
    pub fn difference(&self) -> Option<f64> {
        self.ours.value().map(|o| o - self.thesis.nominal())
    }

    /// Whether ours lies inside the band; a missing value never does.
    pub fn inside(&self) -> bool {
        self.ours.value().is_some_and(|o| self.thesis.accepts(o))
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
/// difference, inside band, kind, id, why outside.
pub fn markdown_table(rows: &[Row]) -> String {
    let mut s = String::from(
        "| quantity | figure/table | thesis | acceptance band | ours | difference | inside band | kind | id | why outside |\n\
         |---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let d = r.digits;
        let (lo, hi) = r.thesis.band();
        let ours = match &r.ours {
            Ours::Value(o) => format!("{o:.d$}"),
            Ours::Missing(why) => format!("missing: {why}"),
        };
        let diff = r.difference().map_or("-".into(), |x| format!("{x:+.d$}"));
        s.push_str(&format!(
            "| {} | {} | {} | [{}, {}] | {} | {} | {} | {} | `{}` | {} |\n",
            r.quantity,
            r.source,
            r.thesis.describe(&r.unit, d),
            end(lo, d),
            end(hi, d),
            ours,
            diff,
            if r.inside() { "yes" } else { "**no**" },
            r.kind.name(),
            r.id,
            r.why_outside()
        ));
    }
    s
}

/// Inside / total of one kind of row.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Count {
    /// Inside the band.
    pub inside: usize,
    /// All rows of the kind.
    pub total: usize,
    /// Of them, rows without a value (counted as outside).
    pub missing: usize,
}

impl Count {
    fn add(&mut self, r: &Row) {
        self.total += 1;
        if r.inside() {
            self.inside += 1;
        }
        if r.ours.value().is_none() {
            self.missing += 1;
        }
    }
}

/// Rows inside their band, per kind: predictions apart from the checks and from the
/// rows calibrated or fitted to their number.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Tally {
    /// Predictions.
    pub predicted: Count,
    /// Rows a preset was calibrated to (or identities).
    pub calibrated: Count,
    /// Rows a parameter was identified from.
    pub fitted: Count,
    /// Our simulation beside a formula or simpler model on our own parameters.
    pub check: Count,
}

impl Tally {
    /// Counts `rows`.
    pub fn of<'a>(rows: impl IntoIterator<Item = &'a Row>) -> Self {
        let mut t = Self::default();
        for r in rows {
            match r.kind {
                Kind::Predicted => t.predicted.add(r),
                Kind::Calibrated(_) => t.calibrated.add(r),
                Kind::Fitted(_) => t.fitted.add(r),
                Kind::Check => t.check.add(r),
            }
        }
        t
    }
}

impl fmt::Display for Tally {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (p, c, x, k) = (self.predicted, self.calibrated, self.fitted, self.check);
        write!(
            f,
            "{} of {} predictions inside their band",
            p.inside, p.total
        )?;
        if p.missing > 0 {
            write!(
                f,
                " ({} of them without a value, counted outside)",
                p.missing
            )?;
        }
        write!(
            f,
            "; {} of {} checks agree; {} of {} calibrated rows and {} of {} fitted rows \
             reproduce their targets",
            k.inside, k.total, c.inside, c.total, x.inside, x.total
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ledger::{Fixes, PresetKey};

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
        assert!(!Stated::Plain(f64::NAN).accepts(1.0));
    }

    #[test]
    fn an_infinite_bandwidth_is_inside_an_open_bound_only() {
        // regression: "> 1 Hz" rejected a bandwidth with no -3 dB crossing (inf)
        assert!(Stated::Above(1.0).accepts(f64::INFINITY));
        assert!(!Stated::About(0.375).accepts(f64::INFINITY));
        assert!(!Stated::Below(1.0).accepts(f64::INFINITY));
        assert!(!Stated::Plain(1.0).accepts(f64::NEG_INFINITY));
    }

    /// Regression: a missing recruitment summary was turned into 0 %, so
    /// Table 2.2's zero rows passed without a run. A missing value is now outside, with
    /// its reason printed.
    #[test]
    fn a_missing_value_is_outside_even_against_a_stated_zero() {
        let r = Row::new(
            "t.zero",
            "time in RL3",
            "Table 2.2",
            Stated::Plain(0.0),
            "%",
        )
        .maybe(None, "the run reports no recruitment level");
        assert!(!r.inside());
        assert_eq!(r.difference(), None);
        let t = markdown_table(std::slice::from_ref(&r));
        assert!(
            t.contains("| missing: the run reports no recruitment level | - | **no** |"),
            "{t}"
        );
        // outside with no reason given: unexplained, said so
        assert!(t.ends_with("`t.zero` | **unexplained** |\n"), "{t}");
        let why = r.clone().why(Reason::ModelGap("no run".into()));
        assert_eq!(why.why_outside(), "**model gap**: no run");
        let zero = r.clone().value(0.0);
        assert!(zero.inside());
    }

    #[test]
    fn rows_report_difference_verdict_and_kind_and_the_table_prints_them() {
        let fixes = Fixes::new(
            "fitted by hand",
            vec![PresetKey::new("latex", "slack_volume")],
        );
        let rows = vec![
            Row::new(
                "a.sem",
                "SEM average efficiency",
                "Fig 2.16",
                Stated::Plain(39.0),
                "%",
            )
            .value(41.0)
            .digits(1),
            Row::new(
                "a.lag",
                "PI lag, 1/4 Hz",
                "Fig 3.8",
                Stated::About(67.0),
                "deg",
            )
            .value(40.0)
            .kind(Kind::Fitted(fixes.clone())),
            Row::new("a.bw", "bandwidth", "Table 3.2", Stated::Above(1.0), "Hz")
                .kind(Kind::Calibrated(fixes)),
        ];
        assert_eq!(rows[0].difference(), Some(2.0));
        assert!(rows[0].inside());
        assert!(!rows[1].inside());
        assert!(!rows[2].inside());
        let t = markdown_table(&rows);
        assert!(
            t.contains(
                "| SEM average efficiency | Fig 2.16 | 39.0 % | [35.1, 42.9] | 41.0 | +2.0 | yes | predicted | `a.sem` |  |"
            ),
            "{t}"
        );
        assert!(
            t.contains("| ~67.00 deg |") && t.contains("**no** | fitted |"),
            "{t}"
        );
        assert!(
            t.contains("[1.00, inf] | missing: not produced | - | **no** | calibrated |"),
            "{t}"
        );
        let tally = Tally::of(&rows);
        assert_eq!(
            tally.predicted,
            Count {
                inside: 1,
                total: 1,
                missing: 0
            }
        );
        assert_eq!(tally.calibrated.missing, 1);
        assert_eq!(
            tally.to_string(),
            "1 of 1 predictions inside their band; 0 of 0 checks agree; 0 of 1 calibrated \
             rows and 0 of 1 fitted rows reproduce their targets"
        );
    }
}
