//! The reduced reproduction report through the real `HydraulicMuscleBundle` archive
//! (`scripts/build-fmu.sh`; `HYDROMUSCLE_FMU_DIR` overrides `build/fmu`), asserting the
//! thesis's qualitative claims. Ignored by default (needs the archives):
//! `HYDROMUSCLE_FMU_DIR=$PWD/build/fmu cargo test --release -p hydromuscle-report --test reduced_report -- --ignored`
//!
//! The claims are asserted as the thesis states them, on today's models; a claim that
//! fails is a finding about the models (plant calibration, gains, recruitment), not a
//! reason to weaken it here: the one that does not hold today (VR vs SEM at 6.80 kg) is
//! asserted as the shortfall it is, named in its test.

use hydromuscle_report::{Options, generate};
use std::path::PathBuf;

fn report() -> hydromuscle_report::Report {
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
    // the report and its figures exist and are not empty
    let md = std::fs::read_to_string(&r.markdown_path).unwrap();
    assert!(md.contains("## Band rule") && md.contains("| quantity | figure/table | thesis |"));
    for name in [
        "fig1_efficiency_vs_pressure.png",
        "fig1_blocked_free.png",
        "fig1_hysteresis.png",
        "fig2_4_eq26.png",
        "fig2_16_efficiency.png",
        "fig3_11_bode.png",
        "fig3_12_step.png",
    ] {
        let p = out.path().join("figures").join(name);
        let len = std::fs::metadata(&p).map(|m| m.len()).unwrap_or(0);
        assert!(len > 5_000, "{} is {len} bytes", p.display());
    }
    println!("{md}");
    eprintln!(
        "reduced report: {} runs in {:.1} s, {:.1} s in all",
        r.run_count, r.runs_wall, r.total_wall
    );
    r
}

/// One reduced report shared by every test of this file (generated on first use).
fn shared() -> &'static hydromuscle_report::Report {
    static R: std::sync::OnceLock<hydromuscle_report::Report> = std::sync::OnceLock::new();
    R.get_or_init(report)
}

/// Asserts the claim named `claim` (as `Report::claims` names it), printing the data.
fn assert_claim(claim: &str) {
    let r = shared();
    let (name, ok) = r
        .claims()
        .into_iter()
        .find(|(c, _)| c.starts_with(claim))
        .unwrap_or_else(|| panic!("no claim '{claim}'"));
    assert!(
        ok,
        "thesis claim does not hold on today's models: {name}\n\
         ch 1 efficiency rises: {:?}\nch 1 hydraulic > pneumatic: {:?}\n\
         lifts (kg, SEM, VR): {:?}\nbandwidths (PI, PI+FF, PI-P+FF) Hz: {:?}\n\
         Bode (Hz, dB, lag deg, RMS deg): {:?}\nstep metrics: {:?}",
        r.chapter1.efficiency_rises_with_pressure,
        r.chapter1.hydraulic_beats_pneumatic,
        r.chapter2.lifts,
        r.chapter3.bandwidth,
        r.chapter3.bode,
        r.chapter3.step
    );
}

#[test]
#[ignore = "needs build/fmu (scripts/build-fmu.sh) or HYDROMUSCLE_FMU_DIR"]
fn chapter1_efficiency_rises_with_pressure() {
    assert_claim("efficiency rises with pressure");
}

#[test]
#[ignore = "needs build/fmu (scripts/build-fmu.sh) or HYDROMUSCLE_FMU_DIR"]
fn chapter1_hydraulic_beats_pneumatic() {
    assert_claim("hydraulic beats pneumatic");
}

/// The thesis: VR beats SEM at every load below the top one (Fig 2.16). Here it holds
/// where the lift stays in RL1/RL2 (2.27, 4.54 kg) but not at 6.80 kg, where each cycle
/// upshifts into RL3 at high strain and fills a buckled unit from the rail at full
/// throttling loss (Table 2.2 split and shifts match the thesis with the hardware gain set;
/// the efficiency does not). Asserted both ways so a fix shows up here.
#[test]
#[ignore = "needs build/fmu (scripts/build-fmu.sh) or HYDROMUSCLE_FMU_DIR"]
fn chapter2_vr_beats_sem_at_2_27_and_4_54_kg_but_falls_short_at_6_80_kg() {
    let lifts = &shared().chapter2.lifts;
    let at = |kg: f64| {
        lifts
            .iter()
            .find(|l| (l.0 - kg).abs() < 0.01)
            .unwrap_or_else(|| panic!("no {kg} kg lift in {lifts:?}"))
    };
    for kg in [2.27, 4.54] {
        let (_, sem, vr) = *at(kg);
        assert!(vr > sem, "{kg} kg: VR {vr} vs SEM {sem}");
    }
    let (_, sem, vr) = *at(6.80);
    assert!(
        vr < sem,
        "6.80 kg: VR {vr} now beats SEM {sem}: the thesis's claim holds, assert it instead"
    );
}

#[test]
#[ignore = "needs build/fmu (scripts/build-fmu.sh) or HYDROMUSCLE_FMU_DIR"]
fn chapter3_pi_has_the_largest_phase_lag() {
    assert_claim("PI has the largest phase lag");
}

#[test]
#[ignore = "needs build/fmu (scripts/build-fmu.sh) or HYDROMUSCLE_FMU_DIR"]
fn chapter3_pi_has_the_lowest_bandwidth() {
    assert_claim("PI has the lowest bandwidth");
}

#[test]
#[ignore = "needs build/fmu (scripts/build-fmu.sh) or HYDROMUSCLE_FMU_DIR"]
fn chapter3_feedforward_removes_most_of_the_lag() {
    assert_claim("feedforward removes most");
}

#[test]
#[ignore = "needs build/fmu (scripts/build-fmu.sh) or HYDROMUSCLE_FMU_DIR"]
fn chapter3_pi_p_ff_settles_fastest() {
    assert_claim("PI-P+FF settles fastest");
}

#[test]
#[ignore = "needs build/fmu (scripts/build-fmu.sh) or HYDROMUSCLE_FMU_DIR"]
fn reduced_report_writes_its_tables_and_figures() {
    let r = shared();
    assert_eq!(r.claims().len(), 7);
    assert!(r.sections.iter().all(|s| !s.rows.is_empty()));
}
