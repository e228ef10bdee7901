//! # hydromuscle-report
//!
//! The reproduction report: reruns the thesis's experiments (chapter 1 with the models
//! crate's quasi-static cycles; chapters 2 and 3 through the testbed's scenarios, the
//! rapier rig co-simulating the packaged FMU) and writes `REPORT.md` with figures and a
//! table per chapter putting every number the thesis reports beside ours, with the band
//! rule of [`band`] deciding whether it agrees.
//!
//! `hydromuscle-report [--reduced] [--out report-out] [--fmu-dir build/fmu] [--jobs N]
//! [--sweep-from DIR | --no-sweep]`: the full report also runs the design study of
//! [`tradeoff`] (`studies/recruitment_tradeoff.toml` through `.venv/bin/hydromuscle-sweep`).

#![warn(missing_docs)]

pub mod band;
pub mod beyond;
pub mod chapter1;
pub mod chapter2;
pub mod chapter3;
pub mod error;
pub mod identification;
pub mod runs;
pub mod section;
pub mod tradeoff;

pub use error::{ReportError, Result};

use band::Tally;
use section::Section;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What to run and where to write it.
#[derive(Clone, Debug)]
pub struct Options {
    /// The reduced report (CI): fewer sine frequencies, no load-sensing runs, no run plots.
    pub reduced: bool,
    /// Output folder (`REPORT.md`, `figures/`, `runs/`).
    pub out: PathBuf,
    /// Folder of `HydraulicMuscleBundle-fmi3.fmu`.
    pub fmu_dir: PathBuf,
    /// Folder of the scenario files.
    pub scenarios: PathBuf,
    /// Parallel runs.
    pub jobs: usize,
    /// Print progress to stderr.
    pub verbose: bool,
    /// The design study behind the section "Beyond the thesis: the efficiency-tracking
    /// trade-off" ([`tradeoff::SweepSource`]).
    pub sweep: tradeoff::SweepSource,
}

/// Sine frequencies (in 1/8 Hz) of the reduced report: 1/4, 3/8, 1/2 and 1 Hz, enough to
/// locate PI's -3 dB bandwidth and to see the phase lag at both ends.
pub const REDUCED_SINES: [usize; 4] = [2, 3, 4, 8];
/// Sine frequencies of the full report: 1/8 .. 1 Hz (Fig 3.11).
pub const FULL_SINES: [usize; 8] = [1, 2, 3, 4, 5, 6, 7, 8];
/// Duration of the step runs in the full report, s: long enough after the step at 5.4 s
/// to see the thesis's 7.5 s settling times (the shipped files stop at 10 s).
pub const FULL_STEP_DURATION: f64 = 16.0;

/// The report as generated.
#[derive(Clone, Debug)]
pub struct Report {
    /// Sections in order.
    pub sections: Vec<Section>,
    /// Chapter 1's claims.
    pub chapter1: chapter1::Chapter1Claims,
    /// Chapter 2's claims.
    pub chapter2: chapter2::Chapter2Claims,
    /// Chapter 3's claims.
    pub chapter3: chapter3::Chapter3Claims,
    /// Wall time of the scenario runs, s.
    pub runs_wall: f64,
    /// Wall time of everything, s.
    pub total_wall: f64,
    /// Number of scenario runs.
    pub run_count: usize,
    /// `<out>/REPORT.md`.
    pub markdown_path: PathBuf,
}

fn mkdir(p: &Path) -> Result<()> {
    std::fs::create_dir_all(p).map_err(|source| ReportError::Io {
        path: p.to_path_buf(),
        source,
    })
}

/// Runs everything and writes the report.
pub fn generate(o: &Options) -> Result<Report> {
    let start = Instant::now();
    if o.jobs == 0 {
        return Err(ReportError::invalid("--jobs", 0, "must be >= 1"));
    }
    let figures = o.out.join("figures");
    let runs_dir = o.out.join("runs");
    mkdir(&figures)?;
    mkdir(&runs_dir)?;

    // the scenarios
    let sines: &[usize] = if o.reduced {
        &REDUCED_SINES
    } else {
        &FULL_SINES
    };
    let mut list = Vec::new();
    for name in chapter2::lift_scenarios() {
        list.push(runs::load(&o.scenarios, &name, &o.fmu_dir)?);
    }
    if !o.reduced {
        let ls: Vec<_> = list.iter().map(beyond::load_sensing_variant).collect();
        list.extend(ls);
    }
    for (c, _) in chapter3::CONTROLLERS {
        for &k in sines {
            list.push(runs::load(
                &o.scenarios,
                &chapter3::sine_name(k, c),
                &o.fmu_dir,
            )?);
        }
        let mut st = runs::load(&o.scenarios, &chapter3::step_name(c), &o.fmu_dir)?;
        if !o.reduced {
            st.duration = st.duration.max(FULL_STEP_DURATION);
        }
        list.push(st);
    }
    for s in &mut list {
        s.no_plots = o.reduced;
    }
    let run_count = list.len();
    if o.verbose {
        eprintln!("running {run_count} scenarios on {} threads", o.jobs);
    }
    let t_runs = Instant::now();
    let runs = runs::run_all(list, &runs_dir, o.jobs, o.verbose)?;
    let runs_wall = t_runs.elapsed().as_secs_f64();

    let (s1, c1) = chapter1::chapter1(&figures)?;
    let (s2, c2) = chapter2::chapter2(&figures, &runs)?;
    let (s3, c3) = chapter3::chapter3(&figures, &runs, sines)?;
    let mut sections = vec![s1, s2, s3];
    if !o.reduced {
        sections.push(beyond::beyond(&figures, &runs)?);
    }
    if let Some(t) = tradeoff::tradeoff(&figures, &o.out, &o.sweep, o.verbose)? {
        sections.push(t);
    }
    let total_wall = start.elapsed().as_secs_f64();
    let report = Report {
        sections,
        chapter1: c1,
        chapter2: c2,
        chapter3: c3,
        runs_wall,
        total_wall,
        run_count,
        markdown_path: o.out.join("REPORT.md"),
    };
    let md = report.markdown(o);
    std::fs::write(&report.markdown_path, md).map_err(|source| ReportError::Io {
        path: report.markdown_path.clone(),
        source,
    })?;
    Ok(report)
}

impl Report {
    /// The qualitative claims of the thesis with their verdicts, in the report's order.
    pub fn claims(&self) -> Vec<(&'static str, bool)> {
        let all = |v: &[(String, bool)]| !v.is_empty() && v.iter().all(|x| x.1);
        vec![
            (
                "efficiency rises with pressure (ch 1, every bladder)",
                all(&self.chapter1.efficiency_rises_with_pressure),
            ),
            (
                "hydraulic beats pneumatic (ch 1, every bladder, wherever it does work)",
                all(&self.chapter1.hydraulic_beats_pneumatic),
            ),
            (
                "VR beats SEM at every load below the top one (ch 2)",
                self.chapter2.vr_beats_sem_below_top(),
            ),
            (
                "PI has the largest phase lag (ch 3)",
                self.chapter3.pi_has_largest_lag(),
            ),
            (
                "PI has the lowest bandwidth (ch 3)",
                self.chapter3.pi_has_lowest_bandwidth(),
            ),
            (
                "feedforward removes most of the lag (ch 3)",
                self.chapter3.feedforward_removes_most_lag(),
            ),
            (
                "PI-P+FF settles fastest (ch 3)",
                self.chapter3.pipff_settles_fastest(),
            ),
        ]
    }

    /// The whole report as Markdown.
    pub fn markdown(&self, o: &Options) -> String {
        let rows = self.sections.iter().flat_map(|s| &s.rows);
        let tally = Tally::of(rows);
        let mut s = String::from("# hydromuscle reproduction report\n\n");
        s.push_str(&format!(
            "{} report: {} scenario runs through `{}` ({} parallel jobs) in {:.1} s, \
             {:.1} s in all. Generated by `hydromuscle-report{}`.\n\n",
            if o.reduced { "Reduced (CI)" } else { "Full" },
            self.run_count,
            o.fmu_dir.join("HydraulicMuscleBundle-fmi3.fmu").display(),
            o.jobs,
            self.runs_wall,
            self.total_wall,
            if o.reduced { " --reduced" } else { "" }
        ));
        s.push_str(
            "## Band rule\n\n\
             Every number the thesis reports is a row: quantity, where it is reported, the \
             thesis's value, the acceptance band, ours, the difference (ours minus the \
             thesis's value, or the bound), and whether ours is inside the band. The band \
             follows the thesis's wording, one rule for all rows:\n\n\
             - a number stated plainly (table entries, averages): within +-10 % of it;\n\
             - a number the thesis qualifies (\"approximately\", \"about\", \"~\", \"almost\"): \
             within +-20 % of it;\n\
             - a bound (\"> 60 %\", \"over 4 deg\", \"below 1 deg\", \"> 1 Hz\"): that side of \
             it (a bandwidth of `inf` means no -3 dB crossing up to 1 Hz);\n\
             - a stated range: inside it.\n\n\
             A zero stated plainly (Table 2.2) therefore needs exactly zero. Where the model \
             misses a band, the row says **no** and the figure's paragraph says why; no value \
             is tuned per row.\n\n",
        );
        s.push_str(
            "## Plant and gains\n\n\
             One parameter set for every run: the presets of `models/presets/` (every value \
             with its unit and source; the thesis's unstated ones marked estimated). The \
             controllers are tuned the thesis's way, Tyreus-Luyben (Kc = Ku/3.2, \
             tau_I = 2.2 Pu) per load, level and controller, inner P = inverse valve \
             pressure sensitivity. The simulated ultimate-gain test finds Ku ~105 V/rad for \
             chapter 3, about ten times what the thesis's PI response implies, and no \
             plausible unstated plant parameter closes that gap \
             (`examples/plant_sensitivity`). The scenarios therefore run the *hardware \
             ultimate-gain* set (`controller.gain_set` = 1, models `studies::rig_gains`, \
             preset `hardware_gains`): every Tyreus-Luyben loop from r Ku_sim with the \
             simulated Pu, where r = Ku_hw / Ku_sim = 0.094 is one number identified from one \
             thesis point (PI at 1 Hz: -11 dB, Fig 3.11). That row is marked as fitted; \
             every other row is a prediction. With the simulated tuning (`controller.gain_set` \
             = 0) the loops are about ten times stiffer: PI lags 2 deg at 1/4 Hz and the \
             recruitment level chatters (~60 shifts per cycle at 4.54 kg; \
             `cargo run --release -p hydromuscle-models --example closed_loop_report` prints \
             both sets side by side).\n\n",
        );
        s.push_str(&format!("**Summary:** {tally}.\n\n"));
        s.push_str("| thesis claim | holds here |\n|---|---|\n");
        for (c, ok) in self.claims() {
            s.push_str(&format!(
                "| {c} | {} |\n",
                if ok { "yes" } else { "**no**" }
            ));
        }
        s.push('\n');
        for sec in &self.sections {
            s.push_str(&sec.markdown());
        }
        s
    }
}
