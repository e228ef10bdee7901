//! The reduced reproduction report through the real `HydraulicMuscleBundle` archive
//! (`scripts/build-fmu.sh`; `HYDROMUSCLE_FMU_DIR` overrides `build/fmu`). Ignored by
//! default (needs the archives):
//! `HYDROMUSCLE_FMU_DIR=$PWD/build/fmu cargo test --release -p hydromuscle-report --test reduced_report -- --ignored`
//!
//! What the report must show is data, not code: `report/expected_rows.txt` lists every
//! row and claim with its kind and whether it is inside its band (holds). The test fails
//! when a row leaves its band, a claim stops holding, a kind changes, or a row appears
//! or disappears; rows that entered their band are printed, and recording them is an
//! edit of that file (or a copy of the reduced report's `ledger.txt`). No test here pins
//! a shortfall: the model may move toward the thesis without editing a test.

use hydromuscle_report::{Options, generate, ledger};
use std::path::PathBuf;

fn report() -> (hydromuscle_report::Report, tempfile::TempDir) {
    let fmu_dir = std::env::var_os("HYDROMUSCLE_FMU_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../build/fmu"));
    assert!(
        fmu_dir.join("HydraulicMuscleBundle-fmi3.fmu").is_file(),
        "missing {}/HydraulicMuscleBundle-fmi3.fmu: run scripts/build-fmu.sh (or set HYDROMUSCLE_FMU_DIR)",
        fmu_dir.display()
    );
    let out = tempfile::tempdir().unwrap();
    let o = Options {
        sweep: hydromuscle_report::tradeoff::SweepSource::Skip,
        reduced: true,
        out: out.path().to_path_buf(),
        fmu_dir,
        scenarios: PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenarios"),
        jobs: std::thread::available_parallelism().map_or(1, |n| n.get()),
        verbose: false,
    };
    let r = generate(&o).unwrap_or_else(|e| panic!("{e}"));
    eprintln!(
        "reduced report: {} runs in {:.1} s, {:.1} s in all",
        r.run_count, r.runs_wall, r.total_wall
    );
    (r, out)
}

/// One reduced report shared by every test of this file (generated on first use).
fn shared() -> &'static (hydromuscle_report::Report, tempfile::TempDir) {
    static R: std::sync::OnceLock<(hydromuscle_report::Report, tempfile::TempDir)> =
        std::sync::OnceLock::new();
    R.get_or_init(report)
}

#[test]
#[ignore = "needs build/fmu (scripts/build-fmu.sh) or HYDROMUSCLE_FMU_DIR"]
fn reduced_report_rows_and_claims_are_as_the_expectation_file_says() {
    let (r, _) = shared();
    let expected = ledger::parse(ledger::EXPECTED, ledger::EXPECTED_PATH).unwrap();
    let c = ledger::compare(&expected, &r.ledger(), |_| true);
    c.announce("reduced report against report/expected_rows.txt:");
    assert!(
        !c.fails(),
        "the reduced report differs from {}:\n{}\nthe ledger now (copy it over the file \
         once every difference is explained):\n{}\nlifts (kg, SEM, VR): {:?}\n\
         bandwidths (PI, PI+FF, PI-P+FF) Hz: {:?}\nstep metrics: {:?}\nload step: {:?}",
        ledger::EXPECTED_PATH,
        c.describe(),
        r.ledger_text(true),
        r.chapter2.lifts,
        r.chapter3.bandwidth,
        r.chapter3.step,
        r.chapter3.disturbance
    );
}

#[test]
#[ignore = "needs build/fmu (scripts/build-fmu.sh) or HYDROMUSCLE_FMU_DIR"]
fn reduced_report_writes_its_tables_figures_and_ledger() {
    let (r, out) = shared();
    let md = std::fs::read_to_string(&r.markdown_path).unwrap();
    assert!(md.contains("## Band rule") && md.contains("| quantity | figure/table | thesis |"));
    assert!(md.contains("## Calibrated and fitted rows") && md.contains("predictions inside"));
    assert_eq!(r.claims().len(), 10);
    assert!(md.contains("checks agree") && md.contains("| why outside |"));
    // every prediction outside its band says why (a reason attached where the row is
    // made or in report::misses; none left to the table's default)
    for row in r.rows() {
        if row.kind.name() == "predicted" && !row.inside() {
            assert!(row.reason.is_some(), "{} is outside with no reason", row.id);
        }
    }
    // every thesis section has rows; the MPC's (beyond the thesis) has none by design:
    // its numbers have no thesis value and stay out of the tally and the ledger
    let (beyond, thesis): (Vec<_>, Vec<_>) = r
        .sections
        .iter()
        .partition(|s| s.title == hydromuscle_report::mpc::TITLE);
    assert!(thesis.iter().all(|s| !s.rows.is_empty()));
    assert_eq!(beyond.len(), 1, "the MPC section is in the reduced report");
    assert!(
        beyond[0].rows.is_empty()
            && beyond[0]
                .intro
                .contains(&format!("| {} |", hydromuscle_report::mpc::KIND))
    );
    let ids: std::collections::HashSet<_> = r.rows().map(|x| x.id.as_str()).collect();
    assert_eq!(ids.len(), r.rows().count(), "row ids are unique");
    for name in [
        "fig1_efficiency_vs_pressure.png",
        "fig1_blocked_free.png",
        "fig1_hysteresis.png",
        "fig2_4_eq26.png",
        "fig2_16_efficiency.png",
        "fig3_11_bode.png",
        "fig3_12_step.png",
        "table3_2_disturbance.png",
        hydromuscle_report::mpc::FIGURE,
    ] {
        let p = out.path().join("figures").join(name);
        let len = std::fs::metadata(&p).map(|m| m.len()).unwrap_or(0);
        assert!(len > 5_000, "{} is {len} bytes", p.display());
    }
    let written = std::fs::read_to_string(out.path().join("ledger.txt")).unwrap();
    assert_eq!(
        ledger::parse(&written, "ledger.txt").unwrap().len(),
        r.ledger().len()
    );
    println!("{md}");
}
