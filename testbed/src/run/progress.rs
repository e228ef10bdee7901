//! Progress bars on stderr (indicatif) for long runs and parallel scenario sets: one bar per
//! running scenario in simulated seconds, and an overall bar of finished runs for a set.
//! Nothing is drawn when stderr is not a terminal (logs, CI, pipes) or when `quiet`.

use crate::error::Result;
use crate::run::observer::{RunObserver, StepView};
use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};

/// The bars of one invocation of the CLI.
pub struct Progress {
    multi: MultiProgress,
    total: Option<ProgressBar>,
}

/// Simulated time between bar updates, s.
const UPDATE_EVERY_S: f64 = 0.02;

impl Progress {
    /// Bars for `runs` scenarios (an overall bar when there are several), drawn on stderr
    /// unless `quiet` or stderr is not a terminal.
    pub fn new(quiet: bool, runs: usize) -> Self {
        let target = if quiet {
            ProgressDrawTarget::hidden()
        } else {
            ProgressDrawTarget::stderr()
        };
        Self::with_target(target, runs)
    }

    /// As [`Progress::new`] onto `target`.
    pub fn with_target(target: ProgressDrawTarget, runs: usize) -> Self {
        let multi = MultiProgress::with_draw_target(target);
        let total = (runs > 1).then(|| {
            let bar = multi.add(ProgressBar::new(runs as u64));
            bar.set_style(
                ProgressStyle::with_template("{prefix:>32} [{bar:30}] {pos}/{len} runs, {elapsed}")
                    .unwrap_or_else(|_| ProgressStyle::default_bar())
                    .progress_chars("=> "),
            );
            bar.set_prefix("scenario set");
            bar
        });
        Self { multi, total }
    }

    /// Whether the bars are drawn at all.
    pub fn is_hidden(&self) -> bool {
        self.multi.is_hidden()
    }

    /// A bar for scenario `name` of `duration` s simulated time.
    pub fn run(&self, name: &str, duration: f64) -> RunProgress {
        let bar = ProgressBar::new((duration.max(0.0) * 1e3).round() as u64);
        let bar = match &self.total {
            Some(t) => self.multi.insert_before(t, bar),
            None => self.multi.add(bar),
        };
        bar.set_style(
            ProgressStyle::with_template(
                "{prefix:>32} [{bar:30}] {msg} simulated, {elapsed} (eta {eta})",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        bar.set_prefix(name.to_string());
        bar.set_message(format!("0.0 / {duration:.1} s"));
        RunProgress {
            bar,
            duration,
            next: 0.0,
        }
    }

    /// A bar of `total` video frames rendered from run `name`'s frame log.
    pub fn frames(&self, name: &str, total: usize) -> ProgressBar {
        let bar = self.multi.add(ProgressBar::new(total as u64));
        bar.set_style(
            ProgressStyle::with_template(
                "{prefix:>32} [{bar:30}] {pos}/{len} frames, {elapsed} (eta {eta})",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        bar.set_prefix(name.to_string());
        bar
    }

    /// Marks one run of the set finished and removes its bar.
    pub fn finished(&self, run: RunProgress) {
        run.bar.finish_and_clear();
        self.multi.remove(&run.bar);
        if let Some(t) = &self.total {
            t.inc(1);
        }
    }

    /// Prints `line` on stdout without tearing the bars.
    pub fn println(&self, line: &str) {
        self.multi.suspend(|| println!("{line}"));
    }

    /// Clears the overall bar.
    pub fn finish(&self) {
        if let Some(t) = &self.total {
            t.finish_and_clear();
        }
    }
}

/// The bar of one run: a [`RunObserver`] that follows the simulated time.
pub struct RunProgress {
    bar: ProgressBar,
    duration: f64,
    next: f64,
}

impl RunProgress {
    /// Position of the bar: simulated milliseconds reached.
    pub fn position(&self) -> u64 {
        self.bar.position()
    }
}

impl RunObserver for RunProgress {
    fn after_step(&mut self, view: &StepView<'_>) -> Result<()> {
        let done = view.time + 0.5 * view.rig.dt() >= self.duration;
        if view.time >= self.next || done {
            self.bar.set_position((view.time * 1e3).round() as u64);
            self.bar
                .set_message(format!("{:.1} / {:.1} s", view.time, self.duration));
            self.next = view.time + UPDATE_EVERY_S;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;

    #[test]
    fn a_run_s_bar_follows_the_simulated_time_to_the_end() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../scenarios/buckling_demo_constant.toml");
        let mut s = Scenario::from_file(&path).unwrap();
        s.duration = 0.25;
        let p = Progress::with_target(ProgressDrawTarget::hidden(), 1);
        assert!(p.is_hidden());
        let mut bar = p.run(&s.name, s.duration);
        assert_eq!(bar.position(), 0);
        let out = tempfile::tempdir().unwrap();
        s.run_observed(out.path(), Some(&mut bar)).unwrap();
        assert_eq!(bar.position(), 250);
        p.finished(bar);
    }
}
