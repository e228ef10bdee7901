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
            .with_key("eta", steady_eta)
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
            .with_key("eta", steady_eta)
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

/// Wall time a bar has been running and the share it has done below which its ETA is not
/// shown: indicatif's own estimate starts from its first few ticks (a 1.3 s run showed
/// "eta 28m" at its start, while the FMU was loading).
const ETA_AFTER: (f64, f64) = (0.5, 0.02);

/// The remaining wall time of a bar at the mean rate since it started (elapsed x the
/// share left over the share done), `-` until [`ETA_AFTER`].
fn eta_text(elapsed_s: f64, fraction: f64) -> String {
    if elapsed_s < ETA_AFTER.0 || fraction < ETA_AFTER.1 {
        return "-".into();
    }
    let left = elapsed_s * (1.0 - fraction).max(0.0) / fraction;
    let s = left.round() as u64;
    if s >= 60 {
        format!("{}m {:02}s", s / 60, s % 60)
    } else {
        format!("{s}s")
    }
}

/// The `{eta}` of the bars ([`eta_text`]).
fn steady_eta(state: &indicatif::ProgressState, w: &mut dyn std::fmt::Write) {
    let _ = w.write_str(&eta_text(
        state.elapsed().as_secs_f64(),
        f64::from(state.fraction()),
    ));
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

    /// Symptom: the bar of a 1.3 s run said "eta 28m" at its start. Cause: indicatif's
    /// estimate from the first ticks, taken while the FMU loads. Fix: the mean rate since
    /// the start, shown once the bar has run 0.5 s and done 2 %.
    #[test]
    fn the_eta_waits_for_a_steady_rate_then_uses_the_mean_rate() {
        assert_eq!(eta_text(0.1, 0.001), "-");
        assert_eq!(eta_text(2.0, 0.01), "-");
        assert_eq!(eta_text(1.0, 0.5), "1s");
        assert_eq!(eta_text(30.0, 0.25), "1m 30s");
        assert_eq!(eta_text(5.0, 1.0), "0s");
    }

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
