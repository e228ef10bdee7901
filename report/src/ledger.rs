//! The honest ledger: what kind of agreement each row is, and the checked-in
//! expectation of which rows are inside their band.
//!
//! **Kinds** ([`Kind`]), attached to each row where it is produced:
//! - `calibrated`: a preset value was chosen so that this number holds, or the number is
//!   an identity (of an input value, or of a closed-form equation with no model
//!   parameter); the row shows that the calibration is still in place, it predicts
//!   nothing;
//! - `fitted`: one parameter was identified from this number (one row per fitted point);
//! - `check`: our simulation beside a formula or a simpler model evaluated on our own
//!   parameters (the thesis's model curve of Fig 2.16 on the presets, an independent
//!   implementation of the same force law): a consistency check, shown in its own table
//!   and not counted as a prediction, since no number the thesis measured enters it;
//! - `predicted`: everything else, the rows that test the model against what the thesis
//!   measured or states.
//!
//! A calibrated or fitted row names the preset values it fixes ([`Fixes`],
//! [`PresetKey`]); the report prints them with their current values, read from the
//! compiled-in presets of `hydromuscle_models::presets` (a key that no longer exists is
//! an error naming the row).
//!
//! **The expectation file** (`report/expected_rows.txt`, [`EXPECTED`]): one line per row
//! id and claim id, `<id> <kind> <inside>` with `inside` `yes` or `no`, `#` comments. The
//! reduced report's test compares the report against it ([`compare`]): a row or claim
//! that leaves its band (or stops holding), changes kind, appears or disappears fails the
//! test; one that enters its band is printed, and recording it is an edit of the file (or
//! a copy of the `ledger.txt` every report writes, [`format()`]).

use crate::error::{ReportError, Result};
use std::fmt::Write as _;

/// The expectation file of the reduced report, compiled in.
pub const EXPECTED: &str = include_str!("../expected_rows.txt");

/// Its name, for messages (relative to the workspace root).
pub const EXPECTED_PATH: &str = "report/expected_rows.txt";

/// One preset value: the compiled-in preset `preset` (file stem under
/// `models/presets/`) and the dotted key of the entry inside it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PresetKey {
    /// Preset file stem (`ldpe`).
    pub preset: String,
    /// Dotted key (`contraction.kappa_f.trend`).
    pub key: String,
}

impl PresetKey {
    /// `preset` / `key`.
    pub fn new(preset: impl Into<String>, key: impl Into<String>) -> Self {
        Self {
            preset: preset.into(),
            key: key.into(),
        }
    }

    /// `` `preset.toml` key = value unit `` with the preset's current value; an error
    /// naming the preset and key when either does not exist.
    pub fn render(&self) -> Result<String> {
        let bad = |reason: String| {
            ReportError::invalid(
                "preset key",
                format!("{}.toml {}", self.preset, self.key),
                reason,
            )
        };
        let text = hydromuscle_models::presets::preset_text(&self.preset)
            .ok_or_else(|| bad("no such compiled-in preset".into()))?;
        let doc: toml::Value = toml::from_str(text).map_err(|e| bad(e.to_string()))?;
        let mut v = &doc;
        for part in self.key.split('.') {
            v = v
                .get(part)
                .ok_or_else(|| bad(format!("the preset has no `{part}` on this path")))?;
        }
        Ok(format!(
            "`{}.toml` {} = {}",
            self.preset,
            self.key,
            render_value(v)
        ))
    }
}

/// A preset entry as one line: `{value, unit}` as `value unit`, a trend as its
/// coefficients and unit, other tables as `k = v` pairs (sources left out).
fn render_value(v: &toml::Value) -> String {
    let unit = |t: &toml::Table| {
        t.get("unit")
            .and_then(|u| u.as_str())
            .filter(|u| !u.is_empty() && *u != "1")
            .map_or(String::new(), |u| format!(" {u}"))
    };
    match v {
        toml::Value::Table(t) if t.contains_key("value") => {
            format!("{}{}", scalar(&t["value"]), unit(t))
        }
        toml::Value::Table(t) if t.contains_key("coefficients") => {
            let mut s = format!("{}{}", scalar(&t["coefficients"]), unit(t));
            if let Some(p) = t.get("p_ref") {
                s.push_str(&format!(" (p_ref {})", render_value(p)));
            }
            s
        }
        toml::Value::Table(t) => t
            .iter()
            .filter(|(k, _)| k.as_str() != "source")
            .map(|(k, v)| format!("{k} = {}", render_value(v)))
            .collect::<Vec<_>>()
            .join(", "),
        other => scalar(other),
    }
}

fn scalar(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        toml::Value::Array(a) => {
            format!("[{}]", a.iter().map(scalar).collect::<Vec<_>>().join(", "))
        }
        other => other.to_string(),
    }
}

/// What a calibrated or fitted row fixes: how, and which preset values.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Fixes {
    /// How the number fixes them ("kappa_eps's trend passes through 20 % at 2.9 bar").
    pub how: String,
    /// The preset values (none for an identity of a closed-form equation).
    pub presets: Vec<PresetKey>,
}

impl Fixes {
    /// `how`, fixing `presets`.
    pub fn new(how: impl Into<String>, presets: Vec<PresetKey>) -> Self {
        Self {
            how: how.into(),
            presets,
        }
    }

    /// The preset values with their current values, `; `-separated ("none" when
    /// empty).
    pub fn render(&self) -> Result<String> {
        if self.presets.is_empty() {
            return Ok("none".into());
        }
        Ok(self
            .presets
            .iter()
            .map(PresetKey::render)
            .collect::<Result<Vec<_>>>()?
            .join("; "))
    }
}

/// The kind of agreement a row is (module docs).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A prediction of the model.
    Predicted,
    /// A preset was calibrated to this number, or it is an identity.
    Calibrated(Fixes),
    /// One parameter was identified from this number.
    Fitted(Fixes),
    /// Our simulation beside a formula or simpler model on our own parameters.
    Check,
}

impl Kind {
    /// A calibrated row fixing `keys` (preset, dotted key) as `how` says.
    pub fn calibrated(how: impl Into<String>, keys: &[(&str, &str)]) -> Self {
        Kind::Calibrated(Fixes::new(how, keys_of(keys)))
    }

    /// A fitted row fixing `keys` as `how` says.
    pub fn fitted(how: impl Into<String>, keys: &[(&str, &str)]) -> Self {
        Kind::Fitted(Fixes::new(how, keys_of(keys)))
    }

    /// `predicted`, `calibrated`, `fitted` or `check`.
    pub fn name(&self) -> &'static str {
        match self {
            Kind::Predicted => "predicted",
            Kind::Calibrated(_) => "calibrated",
            Kind::Fitted(_) => "fitted",
            Kind::Check => "check",
        }
    }

    /// What the row fixes (`None` for a prediction or a check).
    pub fn fixes(&self) -> Option<&Fixes> {
        match self {
            Kind::Predicted | Kind::Check => None,
            Kind::Calibrated(f) | Kind::Fitted(f) => Some(f),
        }
    }
}

fn keys_of(keys: &[(&str, &str)]) -> Vec<PresetKey> {
    keys.iter().map(|(p, k)| PresetKey::new(*p, *k)).collect()
}

/// One line of the ledger: an id, its kind and whether it is inside (a claim: holds).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Entry {
    /// Row or claim id.
    pub id: String,
    /// `predicted`, `calibrated`, `fitted` or `check`.
    pub kind: String,
    /// Inside the band (a claim: holds).
    pub inside: bool,
    /// Line in the expectation file (0 for an entry of a report).
    pub line: usize,
}

impl Entry {
    /// An entry of a report.
    pub fn new(id: impl Into<String>, kind: &str, inside: bool) -> Self {
        Self {
            id: id.into(),
            kind: kind.into(),
            inside,
            line: 0,
        }
    }
}

/// The ledger as the expectation file's text, headed by `header` (comment lines).
pub fn format(header: &str, entries: &[Entry]) -> String {
    let w = entries.iter().map(|e| e.id.len()).max().unwrap_or(2).max(2);
    let mut s = String::new();
    for l in header.lines() {
        let _ = writeln!(s, "# {l}");
    }
    let _ = writeln!(s, "# {:w$} {:10} inside", "id", "kind", w = w - 2);
    for e in entries {
        let _ = writeln!(
            s,
            "{:w$} {:10} {}",
            e.id,
            e.kind,
            if e.inside { "yes" } else { "no" }
        );
    }
    s
}

/// Parses an expectation file's `text` (`path` names it in errors, with the line).
pub fn parse(text: &str, path: &str) -> Result<Vec<Entry>> {
    let mut out: Vec<Entry> = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let at = format!("{path} line {}", i + 1);
        let f: Vec<&str> = line.split_whitespace().collect();
        let [id, kind, inside] = f[..] else {
            return Err(ReportError::invalid(
                at,
                raw.trim(),
                "expected three fields: <id> <predicted|calibrated|fitted|check> <yes|no>",
            ));
        };
        if !["predicted", "calibrated", "fitted", "check"].contains(&kind) {
            return Err(ReportError::invalid(
                at,
                kind,
                "kind must be predicted, calibrated, fitted or check",
            ));
        }
        let inside = match inside {
            "yes" => true,
            "no" => false,
            other => {
                return Err(ReportError::invalid(at, other, "inside must be yes or no"));
            }
        };
        if let Some(prev) = out.iter().find(|e| e.id == id) {
            return Err(ReportError::invalid(
                at,
                id,
                format!("id already listed on line {}", prev.line),
            ));
        }
        out.push(Entry {
            id: id.into(),
            kind: kind.into(),
            inside,
            line: i + 1,
        });
    }
    Ok(out)
}

/// How a report differs from its expectation.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Comparison {
    /// Expected inside, now outside (a claim: stopped holding).
    pub left: Vec<Entry>,
    /// Expected outside, now inside: improvements to record in the file.
    pub entered: Vec<Entry>,
    /// (expected, now) where the kind changed.
    pub kind_changed: Vec<(Entry, Entry)>,
    /// In the report, not in the file.
    pub unlisted: Vec<Entry>,
    /// In the file (within the compared scope), not in the report.
    pub gone: Vec<Entry>,
}

impl Comparison {
    /// Whether the report breaks its expectation (everything but rows that entered).
    pub fn fails(&self) -> bool {
        !(self.left.is_empty()
            && self.kind_changed.is_empty()
            && self.unlisted.is_empty()
            && self.gone.is_empty())
    }

    /// The differences, one line each.
    pub fn describe(&self) -> String {
        let mut s = String::new();
        for e in &self.left {
            let _ = writeln!(
                s,
                "LEFT its band: {} ({}; line {} expects inside)",
                e.id, e.kind, e.line
            );
        }
        for (a, b) in &self.kind_changed {
            let _ = writeln!(
                s,
                "KIND changed: {} was {} (line {}), is {}",
                a.id, a.kind, a.line, b.kind
            );
        }
        for e in &self.unlisted {
            let _ = writeln!(
                s,
                "NEW row not in the file: {} {} {}",
                e.id,
                e.kind,
                if e.inside { "yes" } else { "no" }
            );
        }
        for e in &self.gone {
            let _ = writeln!(s, "GONE from the report: {} (line {})", e.id, e.line);
        }
        for e in &self.entered {
            let _ = writeln!(
                s,
                "entered its band: {} ({}; line {} says no: record it as yes)",
                e.id, e.kind, e.line
            );
        }
        s
    }

    /// Writes [`Comparison::describe`] straight to the process's stderr when there is
    /// anything to say, under `title`: the test harness captures `println!` of a test
    /// that passes, so rows that entered their band would otherwise go unseen.
    pub fn announce(&self, title: &str) {
        use std::io::Write as _;
        let d = self.describe();
        if !d.is_empty() {
            let _ = write!(std::io::stderr(), "{title}\n{d}");
        }
    }
}

/// Compares a report's `actual` entries with `expected`, over the expected ids for which
/// `in_scope` holds (every actual entry is compared).
pub fn compare(
    expected: &[Entry],
    actual: &[Entry],
    in_scope: impl Fn(&str) -> bool,
) -> Comparison {
    let mut c = Comparison::default();
    for a in actual {
        match expected.iter().find(|e| e.id == a.id) {
            None => c.unlisted.push(a.clone()),
            Some(e) => {
                if e.kind != a.kind {
                    c.kind_changed.push((e.clone(), a.clone()));
                }
                if e.inside && !a.inside {
                    c.left.push(e.clone());
                } else if !e.inside && a.inside {
                    c.entered.push(e.clone());
                }
            }
        }
    }
    for e in expected.iter().filter(|e| in_scope(&e.id)) {
        if !actual.iter().any(|a| a.id == e.id) {
            c.gone.push(e.clone());
        }
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn preset_keys_render_their_current_values_and_name_a_missing_key() {
        let k = PresetKey::new("ldpe", "slack_volume");
        assert_eq!(k.render().unwrap(), "`ldpe.toml` slack_volume = 3.0 mL");
        let t = PresetKey::new("ldpe", "contraction.kappa_f.trend")
            .render()
            .unwrap();
        assert!(t.contains("[0.0, 69.02] N (p_ref 1.0 bar)"), "{t}");
        let e = PresetKey::new("ldpe", "contraction.no_such")
            .render()
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("ldpe.toml contraction.no_such") && e.contains("no_such"),
            "{e}"
        );
        assert!(PresetKey::new("nope", "x").render().is_err());
        let f = Fixes::new("identity", vec![]);
        assert_eq!(f.render().unwrap(), "none");
    }

    #[test]
    fn the_file_round_trips_and_bad_lines_name_the_file_and_line() {
        let entries = vec![
            Entry::new("ch1.a", "calibrated", true),
            Entry::new("claim.ch2.b", "predicted", false),
        ];
        let text = format("reduced report\nsecond line", &entries);
        assert!(
            text.starts_with("# reduced report\n# second line\n"),
            "{text}"
        );
        let back = parse(&text, "f.txt").unwrap();
        assert_eq!(back.len(), 2);
        assert_eq!(
            (back[1].id.as_str(), back[1].inside),
            ("claim.ch2.b", false)
        );
        assert_eq!(back[1].line, 5);
        for (bad, what) in [
            ("a predicted", "three fields"),
            ("a guessed yes", "kind must be"),
            ("a predicted maybe", "inside must be"),
            ("a predicted yes\na fitted no", "already listed on line 1"),
        ] {
            let e = parse(bad, "f.txt").unwrap_err().to_string();
            assert!(e.contains("f.txt line") && e.contains(what), "{bad}: {e}");
        }
    }

    #[test]
    fn leaving_a_band_changing_kind_or_the_row_set_fails_and_entering_only_reports() {
        let expected = parse(
            "r.keep predicted yes\nr.leave predicted yes\nr.enter predicted no\n\
             r.kind calibrated yes\nr.gone fitted yes\nother.gone predicted no\n",
            "f",
        )
        .unwrap();
        let actual = vec![
            Entry::new("r.keep", "predicted", true),
            Entry::new("r.leave", "predicted", false),
            Entry::new("r.enter", "predicted", true),
            Entry::new("r.kind", "predicted", true),
            Entry::new("r.new", "predicted", false),
        ];
        let c = compare(&expected, &actual, |id| id.starts_with("r."));
        assert_eq!(c.left.len(), 1);
        assert_eq!(c.left[0].id, "r.leave");
        assert_eq!(c.entered[0].id, "r.enter");
        assert_eq!(c.kind_changed[0].1.kind, "predicted");
        assert_eq!(c.unlisted[0].id, "r.new");
        assert_eq!(c.gone.len(), 1, "out-of-scope ids are not missed: {c:?}");
        assert!(c.fails());
        let d = c.describe();
        assert!(d.contains("LEFT its band: r.leave") && d.contains("entered its band: r.enter"));
        // only an improvement: passes, and says so
        let ok = compare(&expected[2..3], &actual[2..3], |_| true);
        assert!(!ok.fails() && ok.entered.len() == 1);
    }
}
