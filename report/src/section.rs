//! A report section: figures with their paragraphs, and the comparison rows.

use crate::band::Row;

/// One figure of the report and what it shows.
#[derive(Clone, Debug, PartialEq)]
pub struct FigureNote {
    /// File under `figures/` (or a path relative to the report, for run plots).
    pub file: String,
    /// Caption, naming the thesis figure it reproduces.
    pub caption: String,
    /// What agrees, what does not, and why.
    pub paragraph: String,
}

/// One chapter's part of the report.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Section {
    /// Heading.
    pub title: String,
    /// Text before the figures (what was run, with which model or scenarios).
    pub intro: String,
    /// Figures, in order.
    pub figures: Vec<FigureNote>,
    /// Every number the thesis reports in this chapter, beside ours.
    pub rows: Vec<Row>,
}

impl Section {
    /// A section with a heading and an introduction.
    pub fn new(title: impl Into<String>, intro: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            intro: intro.into(),
            ..Self::default()
        }
    }

    /// Adds a figure.
    pub fn figure(
        &mut self,
        file: impl Into<String>,
        caption: impl Into<String>,
        paragraph: impl Into<String>,
    ) {
        self.figures.push(FigureNote {
            file: file.into(),
            caption: caption.into(),
            paragraph: paragraph.into(),
        });
    }

    /// The section as Markdown (figures under `figures/`, unless `file` has a `/`).
    pub fn markdown(&self) -> String {
        let mut s = format!("## {}\n\n{}\n\n", self.title, self.intro);
        for f in &self.figures {
            let path = if f.file.contains('/') {
                f.file.clone()
            } else {
                format!("figures/{}", f.file)
            };
            s.push_str(&format!(
                "![{}]({})\n\n*{}.* {}\n\n",
                f.caption, path, f.caption, f.paragraph
            ));
        }
        let (checks, rows): (Vec<_>, Vec<_>) = self
            .rows
            .iter()
            .cloned()
            .partition(|r| r.kind == crate::ledger::Kind::Check);
        if !rows.is_empty() {
            s.push_str(&crate::band::markdown_table(&rows));
            s.push('\n');
        }
        if !checks.is_empty() {
            s.push_str(
                "**Checks** (our simulation beside a formula or a simpler model on our own \
                 parameters; not predictions of a thesis number):\n\n",
            );
            s.push_str(&crate::band::markdown_table(&checks));
            s.push('\n');
        }
        s
    }
}

/// One qualitative claim of the thesis and whether it holds here (a prediction: no
/// preset was chosen to make a claim hold).
#[derive(Clone, Debug, PartialEq)]
pub struct Claim {
    /// Stable id (`claim.ch2.vr_average_above_sem`), a key of the expectation file.
    pub id: &'static str,
    /// The claim as the report words it.
    pub text: &'static str,
    /// Whether it holds on this report's numbers.
    pub holds: bool,
}

impl Claim {
    /// `id`, `text`, `holds`.
    pub fn new(id: &'static str, text: &'static str, holds: bool) -> Self {
        Self { id, text, holds }
    }
}

/// "yes" / "no" for a claim.
pub fn yes_no(b: bool) -> &'static str {
    if b { "yes" } else { "no" }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::band::Stated;

    #[test]
    fn markdown_links_figures_and_appends_the_table() {
        let mut s = Section::new("Chapter X", "intro");
        s.figure("a.png", "Fig 1", "agrees");
        s.figure("runs/r/tracking.png", "Fig 2", "lags");
        s.rows
            .push(Row::new("t.q", "q", "Fig 1", Stated::Plain(1.0), "s").value(1.05));
        let md = s.markdown();
        assert!(md.starts_with("## Chapter X\n\nintro"));
        assert!(md.contains("![Fig 1](figures/a.png)") && md.contains("*Fig 1.* agrees"));
        assert!(md.contains("![Fig 2](runs/r/tracking.png)"));
        assert!(
            md.contains(
                "| q | Fig 1 | 1.00 s | [0.90, 1.10] | 1.05 | +0.05 | yes | predicted | `t.q` |  |"
            ),
            "{md}"
        );
        assert_eq!(yes_no(false), "no");
    }
}
