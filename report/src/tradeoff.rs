//! Beyond the thesis: the efficiency-tracking trade-off (the Conclusions' "optimization
//! ... will need to balance trade-offs between maximizing energy efficiency and ensuring
//! adequate actuator bandwidth, tracking performance, and speed"). The numbers come from
//! a design study of the FMU on Dask (`sweep/`, `studies/recruitment_tradeoff.toml`):
//! `hydromuscle-sweep ... --plot` writes `report/tradeoff.md` (the numbers read off its
//! Parquet table) and `figures/tradeoff.png` into the study folder; this section embeds
//! both. The full report runs the full study (resuming a partial one); `--sweep-from DIR`
//! embeds a finished study folder instead (`scripts/run.sh`: the reduced study).

use crate::error::{ReportError, Result};
use crate::section::Section;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The section's heading.
pub const TITLE: &str = "Beyond the thesis: the efficiency-tracking trade-off";

/// Where the trade-off section's study comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum SweepSource {
    /// No trade-off section (the reduced report).
    Skip,
    /// Run `study` with the `hydromuscle-sweep` at `command` into `<out>/sweep/<study
    /// name>` (`--resume`: a rerun completes the table).
    Run {
        /// The console command (`.venv/bin/hydromuscle-sweep` after `scripts/setup.sh`).
        command: PathBuf,
        /// The study file.
        study: PathBuf,
    },
    /// Embed a finished (or partial) study folder.
    From(PathBuf),
}

/// The study folder `src` names or produces (after running it), or `None` for `Skip`.
fn study_folder(src: &SweepSource, out: &Path, verbose: bool) -> Result<Option<PathBuf>> {
    match src {
        SweepSource::Skip => Ok(None),
        SweepSource::From(dir) => Ok(Some(dir.clone())),
        SweepSource::Run { command, study } => {
            let stem = study
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "study".into());
            let dir = out.join("sweep").join(stem);
            let mut c = Command::new(command);
            c.arg("run").arg(study).arg("--out").arg(&dir);
            c.args(["--resume", "--plot"]);
            if !verbose {
                c.arg("-q");
            }
            if verbose {
                eprintln!(
                    "running the design study {} ({} run ... --out {})",
                    study.display(),
                    command.display(),
                    dir.display()
                );
            }
            let status = c.status().map_err(|e| {
                ReportError::invalid(
                    "sweep command",
                    command.display(),
                    format!("cannot be started ({e}); scripts/setup.sh installs it into .venv"),
                )
            })?;
            // 2: the study finished with failed cases, which are rows of the table
            match status.code() {
                Some(0) | Some(2) => Ok(Some(dir)),
                _ => Err(ReportError::invalid(
                    "sweep study",
                    study.display(),
                    format!("hydromuscle-sweep exited with {status}"),
                )),
            }
        }
    }
}

/// The trade-off section (None for [`SweepSource::Skip`]): the study folder's fragment
/// as its text and its figure copied into `figures`.
pub fn tradeoff(
    figures: &Path,
    out: &Path,
    src: &SweepSource,
    verbose: bool,
) -> Result<Option<Section>> {
    let Some(dir) = study_folder(src, out, verbose)? else {
        return Ok(None);
    };
    let md = dir.join("report").join("tradeoff.md");
    let text = std::fs::read_to_string(&md).map_err(|source| ReportError::Io {
        path: md.clone(),
        source,
    })?;
    let png = dir.join("figures").join("tradeoff.png");
    std::fs::copy(&png, figures.join("tradeoff.png")).map_err(|source| ReportError::Io {
        path: png.clone(),
        source,
    })?;
    let mut s = Section::new(TITLE, text.trim_end());
    s.figure(
        "tradeoff.png",
        "Efficiency (Eq 2.16) against RMS tracking error, one panel per load: every case \
         of the study by motor-unit layout, the Pareto front (black) and the thesis's \
         operating point (star: upshift 90 %, downshift 40 % from RL2, 3 x 2, 827 kPa).",
        format!(
            "Data: `{}` (one row per case: parameters, metrics, status, error, wall \
             time, worker); `hydromuscle-sweep plot {}` redraws it.",
            dir.join("results.parquet").display(),
            dir.display()
        ),
    );
    Ok(Some(s))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_study_folder_becomes_the_section_and_a_missing_fragment_is_named() {
        let root = std::env::temp_dir().join(format!("hm-tradeoff-{}", std::process::id()));
        let (dir, figures) = (root.join("study"), root.join("figures"));
        for d in [dir.join("report"), dir.join("figures"), figures.clone()] {
            std::fs::create_dir_all(d).unwrap();
        }
        let src = SweepSource::From(dir.clone());
        let err = tradeoff(&figures, &root, &src, false)
            .unwrap_err()
            .to_string();
        assert!(err.contains("tradeoff.md"), "{err}");
        std::fs::write(dir.join("report/tradeoff.md"), "| load | eff |\n").unwrap();
        std::fs::write(dir.join("figures/tradeoff.png"), b"png").unwrap();
        let s = tradeoff(&figures, &root, &src, false).unwrap().unwrap();
        assert_eq!(s.title, TITLE);
        assert!(s.markdown().contains("| load | eff |"));
        assert!(figures.join("tradeoff.png").is_file());
        assert!(
            tradeoff(&figures, &root, &SweepSource::Skip, false)
                .unwrap()
                .is_none()
        );
        std::fs::remove_dir_all(root).unwrap();
    }
}
