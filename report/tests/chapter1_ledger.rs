//! Chapter 1 of the report needs no FMU (the models crate's quasi-static cycles), so its
//! claims and its rows' ledger run with every `cargo test`:
//! `cargo test --release -p hydromuscle-report --test chapter1_ledger`.
//!
//! The claims are the thesis's own (efficiency rises with pressure; hydraulic beats
//! pneumatic), asserted as it states them. The rows are checked against the expectation
//! file `report/expected_rows.txt` (its `ch1.` and `claim.ch1.` lines): a row that leaves
//! its band or changes kind fails; one that enters it is printed, to be recorded in the
//! file.

use hydromuscle_report::chapter1::chapter1;
use hydromuscle_report::ledger::{self, Entry};

#[test]
fn chapter1_claims_hold_and_its_rows_are_as_the_expectation_file_says() {
    let dir = tempfile::tempdir().unwrap();
    let (section, claims) = chapter1(dir.path()).unwrap_or_else(|e| panic!("{e}"));
    for c in claims.claims() {
        assert!(
            c.holds,
            "thesis claim does not hold: {}\nrises: {:?}\nhydraulic > pneumatic: {:?}",
            c.text, claims.efficiency_rises_with_pressure, claims.hydraulic_beats_pneumatic
        );
    }
    // every calibrated row names preset values that exist
    for r in &section.rows {
        if let Some(f) = r.kind.fixes() {
            f.render().unwrap_or_else(|e| panic!("row {}: {e}", r.id));
        }
    }
    let mut actual: Vec<Entry> = section
        .rows
        .iter()
        .map(|r| Entry::new(r.id.clone(), r.kind.name(), r.inside()))
        .collect();
    actual.extend(
        claims
            .claims()
            .iter()
            .map(|c| Entry::new(c.id, "predicted", c.holds)),
    );
    let expected = ledger::parse(ledger::EXPECTED, ledger::EXPECTED_PATH).unwrap();
    let c = ledger::compare(&expected, &actual, |id| {
        id.starts_with("ch1.") || id.starts_with("claim.ch1.")
    });
    c.announce("chapter 1 against report/expected_rows.txt:");
    assert!(
        !c.fails(),
        "chapter 1 rows differ from {}:\n{}\nchapter 1's ledger now:\n{}",
        ledger::EXPECTED_PATH,
        c.describe(),
        ledger::format("", &actual)
    );
    for p in [
        "fig1_efficiency_vs_pressure.png",
        "fig1_blocked_free.png",
        "fig1_vs_contraction.png",
        "fig1_hysteresis.png",
    ] {
        let len = std::fs::metadata(dir.path().join(p)).map_or(0, |m| m.len());
        assert!(len > 5_000, "{p} is {len} bytes");
    }
}
