//! `hydromuscle-report`: reruns the thesis's experiments and writes `REPORT.md`.

use clap::Parser;
use hydromuscle_report::tradeoff::SweepSource;
use hydromuscle_report::{Options, generate, ledger};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "hydromuscle-report",
    version,
    about = "Reproduction report: the thesis's experiments rerun, every reported number beside ours"
)]
struct Cli {
    /// The reduced report (CI): fewer sine frequencies, no extensions, no run plots.
    #[arg(long)]
    reduced: bool,
    /// Output folder (REPORT.md, figures/, runs/).
    #[arg(long, default_value = "report-out")]
    out: PathBuf,
    /// Folder holding HydraulicMuscleBundle-fmi3.fmu (scripts/build-fmu.sh).
    #[arg(long, default_value = "build/fmu")]
    fmu_dir: PathBuf,
    /// Folder of the scenario files.
    #[arg(long, default_value = "scenarios")]
    scenarios: PathBuf,
    /// Parallel scenario runs (default: the available cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// Embed this finished design-study folder as the trade-off section instead of
    /// running the full study (`hydromuscle-sweep run ... --plot` wrote it).
    #[arg(long)]
    sweep_from: Option<PathBuf>,
    /// No trade-off section (the full report otherwise runs the full study,
    /// `studies/recruitment_tradeoff.toml`, through `--sweep-command`).
    #[arg(long)]
    no_sweep: bool,
    /// The design-study command the full report runs.
    #[arg(long, default_value = ".venv/bin/hydromuscle-sweep")]
    sweep_command: PathBuf,
    /// The study file the full report runs.
    #[arg(long, default_value = "studies/recruitment_tradeoff.toml")]
    sweep_study: PathBuf,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let jobs = cli.jobs.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    let sweep = if cli.no_sweep || (cli.reduced && cli.sweep_from.is_none()) {
        SweepSource::Skip
    } else if let Some(dir) = cli.sweep_from {
        SweepSource::From(dir)
    } else {
        SweepSource::Run {
            command: cli.sweep_command,
            study: cli.sweep_study,
        }
    };
    let o = Options {
        sweep,
        reduced: cli.reduced,
        out: cli.out,
        fmu_dir: cli.fmu_dir,
        scenarios: cli.scenarios,
        jobs,
        verbose: true,
    };
    match generate(&o) {
        Ok(r) => {
            println!(
                "{}: {} runs in {:.1} s, {:.1} s in all; {}",
                r.markdown_path.display(),
                r.run_count,
                r.runs_wall,
                r.total_wall,
                hydromuscle_report::band::Tally::of(r.rows())
            );
            for c in r.claims() {
                println!(
                    "  {:68} {}",
                    c.text,
                    if c.holds { "holds" } else { "DOES NOT HOLD" }
                );
            }
            if o.reduced {
                // the expectation file is the reduced report's: say what moved
                match ledger::parse(ledger::EXPECTED, ledger::EXPECTED_PATH) {
                    Ok(expected) => {
                        let c = ledger::compare(&expected, &r.ledger(), |_| true);
                        if c.fails() || !c.entered.is_empty() {
                            println!(
                                "against {} (the reduced report's expectation):\n{}",
                                ledger::EXPECTED_PATH,
                                c.describe()
                            );
                        } else {
                            println!("every row as {} expects", ledger::EXPECTED_PATH);
                        }
                    }
                    Err(e) => eprintln!("error: {e}"),
                }
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
