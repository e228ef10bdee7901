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
pub mod chapter2_rows;
pub mod chapter3;
pub mod disturbance;
pub mod error;
pub mod identification;
pub mod independent;
pub mod ledger;
pub mod misses;
pub mod mpc;
pub mod reason;
pub mod runs;
pub mod section;
pub mod tradeoff;

pub use error::{ReportError, Result};

use band::Tally;
use section::{Claim, Section};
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
/// Duration of the step runs, s (both reports): long enough after the step at 9.4 s
/// (Eq 3.9's 5.4 s of rest after the 4 s start-up ramp) to see the thesis's 7.5 s
/// settling times and beyond (the shipped files stop at 20 s).
pub const STEP_DURATION: f64 = 24.0;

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
        st.duration = st.duration.max(STEP_DURATION);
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
    // the full report's run folders get their Rerun recordings (the reduced one, CI's,
    // leaves them out: a few seconds each)
    if !o.reduced {
        runs::record_all(&runs, o.jobs)?;
    }

    let (s1, c1) = chapter1::chapter1(&figures)?;
    let (s2, c2) = chapter2::chapter2(&figures, &runs)?;
    let (s3, c3) = chapter3::chapter3(&figures, &runs, sines)?;
    let mut sections = vec![s1, s2, s3];
    if !o.reduced {
        sections.push(beyond::beyond(&figures, &runs)?);
    }
    let t_mpc = Instant::now();
    sections.push(mpc::mpc_section(&figures, o.reduced)?);
    if o.verbose {
        eprintln!(
            "MPC section (beyond the thesis): {:.1} s",
            t_mpc.elapsed().as_secs_f64()
        );
    }
    if let Some(t) = tradeoff::tradeoff(&figures, &o.out, &o.sweep, o.verbose)? {
        sections.push(t);
    }
    for sec in &mut sections {
        misses::annotate(&mut sec.rows);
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
    let md = report.markdown(o)?;
    write(&report.markdown_path, &md)?;
    write(&o.out.join(LEDGER_FILE), &report.ledger_text(o.reduced))?;
    Ok(report)
}

/// The ledger every report writes beside `REPORT.md`, in the expectation file's format
/// ([`ledger::format`]): a reduced report's copy is the new `report/expected_rows.txt`.
pub const LEDGER_FILE: &str = "ledger.txt";

fn write(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).map_err(|source| ReportError::Io {
        path: path.to_path_buf(),
        source,
    })
}

impl Report {
    /// The qualitative claims of the thesis with their verdicts, in the report's order
    /// (every claim is a prediction: no preset was chosen to make one hold).
    pub fn claims(&self) -> Vec<Claim> {
        let mut v = self.chapter1.claims();
        v.extend(self.chapter2.claims());
        v.extend(self.chapter3.claims());
        v
    }

    /// Every row of every section, in order.
    pub fn rows(&self) -> impl Iterator<Item = &band::Row> {
        self.sections.iter().flat_map(|s| &s.rows)
    }

    /// The ledger: one entry per row and claim (id, kind, inside / holds).
    pub fn ledger(&self) -> Vec<ledger::Entry> {
        let mut v: Vec<ledger::Entry> = self
            .rows()
            .map(|r| ledger::Entry::new(r.id.clone(), r.kind.name(), r.inside()))
            .collect();
        v.extend(
            self.claims()
                .iter()
                .map(|c| ledger::Entry::new(c.id, "predicted", c.holds)),
        );
        v
    }

    /// The ledger as the expectation file's text.
    pub fn ledger_text(&self, reduced: bool) -> String {
        ledger::format(
            &format!(
                "Which rows of the {} report are inside their band, and their kinds \
                 (hydromuscle-report{}).\nThe reduced report's test compares against \
                 report/expected_rows.txt: a row that leaves its band or changes kind \
                 fails it.\nRecord rows that entered their band by editing that file, \
                 or copy a reduced report's ledger.txt over it.",
                if reduced { "reduced" } else { "full" },
                if reduced { " --reduced" } else { "" }
            ),
            &self.ledger(),
        )
    }

    /// The calibrated and fitted rows with what they fix, as a Markdown table (preset
    /// values read from the compiled-in presets; an error names a key that is gone).
    fn calibration_table(&self) -> Result<String> {
        let mut s = String::from(
            "| id | quantity | kind | how the number fixes them | preset values it fixes \
             (current) |\n|---|---|---|---|---|\n",
        );
        for r in self.rows() {
            if let Some(f) = r.kind.fixes() {
                let values = f.render().map_err(|e| {
                    ReportError::invalid(format!("row {}", r.id), "its preset keys", e.to_string())
                })?;
                s.push_str(&format!(
                    "| `{}` | {} | {} | {} | {} |\n",
                    r.id,
                    r.quantity,
                    r.kind.name(),
                    f.how,
                    values
                ));
            }
        }
        Ok(s)
    }

    /// The whole report as Markdown.
    pub fn markdown(&self, o: &Options) -> Result<String> {
        let tally = Tally::of(self.rows());
        let claims = self.claims();
        let held = claims.iter().filter(|c| c.holds).count();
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
        if !o.reduced {
            s.push_str(
                "Each run folder under `runs/` holds its Rerun recording `recording.rrd` (the \
                 rig, every fiber and the time series on the simulation-time timeline): open \
                 one with `hydromuscle-testbed view runs/<name>` (native viewer; `--web` \
                 serves the web viewer on 127.0.0.1).\n\n",
            );
        }
        s.push_str(
            "## Band rule and kinds\n\n\
             Every number the thesis reports is a row: quantity, where it is reported, the \
             thesis's value, the acceptance band, ours, the difference (ours minus the \
             thesis's value, or the bound), whether ours is inside the band, the row's kind \
             and its id. The band follows the thesis's wording, one rule for all rows:\n\n\
             - a number stated plainly (table entries, averages): within +-10 % of it;\n\
             - a number the thesis qualifies (\"approximately\", \"about\", \"~\", \
             \"around\"): within +-20 % of it;\n\
             - a bound (\"> 60 %\", \"over 4 deg\", \"below 1 deg\", \"> 1 Hz\", \
             \"do not exceed 1.5 V\"): that side of it (a bandwidth of `inf` means no \
             -3 dB crossing up to 1 Hz);\n\
             - a stated range: inside it.\n\n\
             A zero stated plainly (Table 2.2) therefore needs exactly zero. A value we do \
             not produce (a run without an efficiency, a step that never settles) is never \
             read as zero: the row says `missing` with the reason and counts as outside.\n\n\
             Each row has a **kind**. `calibrated`: a preset value was chosen so that this \
             number holds, or the number is an identity (of an input, or of a closed-form \
             equation with no model parameter); such a row shows the calibration is in \
             place and predicts nothing. `fitted`: one parameter was identified from this \
             number (one row per fitted point). `check`: our simulation beside a formula \
             or a simpler model on our own parameters (the thesis's model curve on our \
             presets, an independent implementation of the force law), in a table of its \
             own under each section, not counted as a prediction. `predicted`: everything \
             else, the thesis's measured or stated numbers. The calibrated and fitted rows \
             and the preset values they fix are listed after the claims. Where a row \
             misses its band, the row says **no** and its \"why outside\" column says \
             why: `model gap` (the missing mechanism and the experiment that showed it), \
             `thesis inconsistent` (with the computation) or `unexplained`.\n\n",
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
             ultimate-gain* set (`controller.gain_set` = 1, models `rig::gains`, \
             preset `hardware_gains`): the rig's ultimate point of the chapter 3 PI, Ku_hw \
             identified from one thesis point (PI at 1 Hz: -11 dB, Fig 3.11; the `fitted` \
             row `ch3.pi.magnitude_1hz`) at Pu_hw, every other loop derived from it \
             (chapter 2 loops by their plant's integrator gain). The arm's own weight \
             (preset `arm_rig`: 6.608 N m) and the bundle's contraction constants are one \
             calibration, fitted by least squares to stated numbers only: Table 2.2's 15 \
             cells, the SEM's 39 % average at its value (the `fitted` row \
             `ch2.lift_efficiency_avg.sem`) and sec 2.6.1's 827 kPa lifting 9.07 kg to +5 \
             deg (models `studies::rig_calibration`; the rule, both optima and each \
             target's residual in docs/architecture.md). With the simulated tuning (`controller.gain_set` \
             = 0) the loops are about ten times stiffer: PI lags 2 deg at 1/4 Hz and the \
             recruitment level chatters (~60 shifts per cycle at 4.54 kg; \
             `cargo run --release -p hydromuscle-models --example closed_loop_report` prints \
             both sets side by side).\n\n",
        );
        s.push_str(&format!(
            "**Summary:** {tally}. {held} of {} qualitative claims hold (all \
             predictions).\n\n",
            claims.len()
        ));
        s.push_str("| thesis claim | kind | holds here | id |\n|---|---|---|---|\n");
        for c in &claims {
            s.push_str(&format!(
                "| {} | predicted | {} | `{}` |\n",
                c.text,
                if c.holds { "yes" } else { "**no**" },
                c.id
            ));
        }
        s.push_str("\n## Calibrated and fitted rows\n\n");
        s.push_str(
            "These rows reproduce numbers the presets were chosen or identified to meet; \
             they are not counted as predictions. Each names the preset values it fixes, \
             with their values as compiled into this build.\n\n",
        );
        s.push_str(&self.calibration_table()?);
        s.push('\n');
        for sec in &self.sections {
            s.push_str(&sec.markdown());
        }
        Ok(s)
    }
}
