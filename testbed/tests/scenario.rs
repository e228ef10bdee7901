//! Scenario files: every shipped file parses and validates; a constant-tension scenario
//! runs and writes its CSV and JSON; malformed files name the path and the line.

use hydromuscle_testbed::rig::YokeModel;
use hydromuscle_testbed::scenario::{DriverSpec, Scenario, list};
use std::path::{Path, PathBuf};

fn scenarios_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios")
}

#[test]
fn shipped_scenarios_are_valid() {
    let files = list(&scenarios_dir()).unwrap();
    assert!(files.len() >= 38, "{files:?}");
    let (mut lifts, mut sines, mut steps) = (0, 0, 0);
    for f in &files {
        let s = Scenario::from_file(f).unwrap_or_else(|e| panic!("{e}"));
        let DriverSpec::Fmu { parameters, .. } = &s.driver else {
            continue;
        };
        let p = |k: &str| parameters[k].as_float().unwrap();
        let sine = || {
            (
                p("reference.sine.offset").to_degrees(),
                p("reference.sine.amplitude").to_degrees(),
            )
        };
        if s.name.starts_with("ch2_") {
            lifts += 1;
            let (off, amp) = sine();
            // sec 2.6.1: 827 kPa, 1/4 Hz, -25 .. +5 deg
            assert_eq!(p("supply.pressure"), 827370.0);
            assert_eq!(p("reference.sine.frequency"), 0.25);
            assert!(((off - amp) - -25.0).abs() < 1e-6 && ((off + amp) - 5.0).abs() < 1e-6);
        } else if s.name.starts_with("ch3_step_") {
            steps += 1;
            // Eq 3.9: 10 deg about 0 deg, tau = 0.04 s, after its 5.4 s of rest at -5 deg
            // following the 4 s start-up ramp (midpoint at 9.4 s)
            assert_eq!(p("reference.step.height").to_degrees().round(), 10.0);
            assert_eq!(p("reference.step.time"), 9.4);
            assert!((p("reference.step.rise_time") - 2.0 * 0.8f64.atanh() * 0.04).abs() < 1e-9);
        } else if s.name.starts_with("ch3_sine_") {
            sines += 1;
            let (_, amp) = sine();
            // sec 3.2, 3.5: 7.6 bar, 4.54 kg, 10 deg peak to peak, 1/8 .. 1 Hz
            assert_eq!(p("supply.pressure"), 760000.0);
            assert_eq!(s.load_mass, 4.54);
            assert!((2.0 * amp - 10.0).abs() < 1e-6);
            let f = p("reference.sine.frequency");
            assert!((8.0 * f - (8.0 * f).round()).abs() < 1e-12 && (0.125..=1.0).contains(&f));
            // after the 4 s start-up ramp: two warm-up cycles, five measured ones
            assert!(
                ((s.duration - 4.0) * f - 7.0).abs() < 1e-5
                    && ((s.measure_from - 4.0) * f - 2.0).abs() < 1e-5
            );
        }
    }
    assert_eq!(lifts, 10, "five loads x (SEM, VR)");
    assert_eq!(sines, 24, "eight frequencies x three controllers");
    assert_eq!(steps, 3, "the Eq 3.9 step for each controller");
}

#[test]
fn constant_scenario_runs_and_writes_its_folder() {
    let s = Scenario::from_file(&scenarios_dir().join("buckling_demo_constant.toml")).unwrap();
    let out = std::env::temp_dir().join(format!("hydromuscle-scenario-{}", std::process::id()));
    let summary = s.run(&out).unwrap();
    assert_eq!(summary.steps, 2000);
    assert!((summary.simulated_time - 2.0).abs() < 1e-9);
    assert!((summary.mean_tension / summary.static_tension - 1.0).abs() < 1e-12);
    assert!(
        (summary.angle_range_deg[0] - 5.0).abs() < 0.01
            && (summary.angle_range_deg[1] - 5.0).abs() < 0.01
    );
    let csv = std::fs::read_to_string(out.join(&s.name).join("timeseries.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 1 + 200);
    assert_eq!(lines[0].split(',').count(), 4 + 4 * 6);
    // units 2 and 3 slack: the last four slack flags are 1
    let last: Vec<&str> = lines[200].split(',').collect();
    let flags: Vec<&str> = (0..6).map(|i| last[4 + 4 * i + 3]).collect();
    assert_eq!(flags, ["0", "0", "1", "1", "1", "1"]);
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join(&s.name).join("summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(json["steps"], 2000);
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn malformed_scenario_names_path_and_line() {
    let dir = std::env::temp_dir().join(format!("hydromuscle-bad-scenario-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.toml");
    std::fs::write(&path, "name = \"x\"\nduration = 1.0\nload_mass = \"heavy\"\ninitial_angle_deg = 0.0\n[driver]\nkind = \"constant\"\ntension_fraction = 1.0\nactive_units = 3\n").unwrap();
    let msg = Scenario::from_file(&path).unwrap_err().to_string();
    assert!(msg.contains("bad.toml") && msg.contains("line 3"), "{msg}");
    std::fs::write(&path, "name = \"x\"\nduration = -1.0\nload_mass = 1.0\ninitial_angle_deg = 0.0\n[driver]\nkind = \"constant\"\ntension_fraction = 1.0\nactive_units = 3\n").unwrap();
    let msg = Scenario::from_file(&path).unwrap_err().to_string();
    assert!(msg.contains("duration"), "{msg}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `[rig] yoke` picks how the run's rig closes the Scotch yoke: both models sink the arm
/// alike under 80 % of the holding tension, the summary says which ran, and a wrong value
/// or key names itself, the file and the line.
#[test]
fn rig_yoke_key_selects_the_yoke_model_of_the_run() {
    let dir = std::env::temp_dir().join(format!("hydromuscle-yoke-key-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let head = "name = \"sinking\"\nduration = 0.3\nload_mass = 2.27\ninitial_angle_deg = 5.0\n\
                [driver]\nkind = \"constant\"\ntension_fraction = 0.8\nactive_units = 1\n";
    let mut runs = Vec::new();
    for (yoke, model) in [
        ("joint", YokeModel::Joint),
        ("analytic", YokeModel::Analytic),
    ] {
        let path = dir.join(format!("{yoke}.toml"));
        std::fs::write(&path, format!("{head}[rig]\nyoke = \"{yoke}\"\n")).unwrap();
        let s = Scenario::from_file(&path).unwrap();
        assert_eq!(s.rig.yoke, model);
        let summary = s.run(&dir.join(yoke)).unwrap();
        assert_eq!(summary.yoke, model);
        let json = std::fs::read_to_string(dir.join(yoke).join("sinking/summary.json")).unwrap();
        assert!(json.contains(&format!("\"yoke\": \"{yoke}\"")), "{json}");
        let csv = std::fs::read_to_string(dir.join(yoke).join("sinking/timeseries.csv")).unwrap();
        runs.push((summary, csv));
    }
    let (joint, analytic) = (&runs[0].0, &runs[1].0);
    println!(
        "0.3 s at 80 % of m g L / R: joint {:?} deg (yoke residual {:.2e} m), analytic {:?} deg \
         ({:.2e} m)",
        joint.angle_range_deg,
        joint.max_yoke_error,
        analytic.angle_range_deg,
        analytic.max_yoke_error
    );
    // the arm sinks (by ~10 deg), the same way in both rigs
    assert!(
        joint.angle_range_deg[0] < 0.0,
        "{:?}",
        joint.angle_range_deg
    );
    for i in 0..2 {
        let d = (joint.angle_range_deg[i] - analytic.angle_range_deg[i]).abs();
        assert!(d < 0.05, "{i}: {d} deg");
    }
    // and the key changed the rig: the two logs differ
    assert_ne!(runs[0].1, runs[1].1);
    // not given: the default
    let path = dir.join("default.toml");
    std::fs::write(&path, head).unwrap();
    assert_eq!(
        Scenario::from_file(&path).unwrap().rig.yoke,
        YokeModel::default()
    );
    // a wrong value, a wrong key
    for (bad, what) in [
        ("yoke = \"rigid\"", "rigid"),
        ("yokes = \"joint\"", "yokes"),
    ] {
        let path = dir.join("bad.toml");
        std::fs::write(&path, format!("{head}\n[rig]\n{bad}\n")).unwrap();
        let msg = Scenario::from_file(&path).unwrap_err().to_string();
        println!("{msg}");
        assert!(
            msg.contains("bad.toml") && msg.contains("line 11") && msg.contains(what),
            "{msg}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Regression: the SEM lifts and the chapter 3 runs used the FMU's default bundle of three
/// motor units on three valves (three times the thesis's flow gain, feedforward sized for
/// one valve) with the 4.54 kg RL1 gains, and started unpressurised at -5 deg, so the arm
/// fell onto the stop and the cascade (valve command capped at K_inner P_S) crawled back.
/// The thesis plumbs all six fibers to one EHSV for the SEM (sec 2.5.2) and in chapter 3
/// (sec 3.2), tunes per load and controller, and the rig starts at rest on its stop.
#[test]
fn sem_and_chapter3_scenarios_run_all_six_fibers_on_one_valve() {
    let mut checked = 0;
    for f in &list(&scenarios_dir()).unwrap() {
        let s = Scenario::from_file(f).unwrap();
        let DriverSpec::Fmu { parameters, .. } = &s.driver else {
            continue;
        };
        let int = |k: &str| parameters.get(k).and_then(|v| v.as_integer());
        if !(s.name.starts_with("ch2_") || s.name.starts_with("ch3_")) {
            continue;
        }
        checked += 1;
        assert_eq!(
            s.initial_angle_deg, -40.0,
            "{}: at rest on the stop",
            s.name
        );
        // the load and the start pose are given once, by load_mass and initial_angle_deg
        for k in ["arm.load_mass", "arm.initial_angle"] {
            assert!(!parameters.contains_key(k), "{}: {k} given twice", s.name);
        }
        let sem = int("recruitment.mode") == Some(0);
        if sem {
            assert_eq!(int("bundle.units"), Some(1), "{}: one valve", s.name);
            assert_eq!(int("bundle.fibers_per_unit"), Some(6), "{}", s.name);
        }
        let source = if s.name.starts_with("ch2_") { 1 } else { 2 };
        assert_eq!(int("controller.gain_source"), Some(source), "{}", s.name);
        // the thesis's rig: Tyreus-Luyben from the hardware ultimate gain (models
        // rig::gains, identified once from Fig 3.11)
        assert_eq!(int("controller.gain_set"), Some(1), "{}", s.name);
    }
    assert_eq!(checked, 37);
}

/// A copied scenario finds the archive: `archive = "build/fmu/..."` is looked up next to
/// the scenario file first, then in the project root, and a misspelt FMU variable is
/// named at its line with a caret and the variable meant.
///
/// Symptom: a shipped scenario copied elsewhere failed with "no such archive" though the
/// archives were built (the path was relative to the scenario file only), and
/// `"recruitment.mod"` got "no variable" without file, line or suggestion. Fix:
/// `scenario::paths` (scenario folder, then project root; the error lists both) and the
/// driver's error located in the file.
#[test]
fn a_copied_scenario_finds_its_archive_and_a_misspelt_variable_is_pointed_at() {
    let src = std::fs::read_to_string(scenarios_dir().join("ch3_step_pi.toml")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let copy = dir.path().join("copy.toml");
    std::fs::write(
        &copy,
        src.replace("\"recruitment.mode\"", "\"recruitment.mod\""),
    )
    .unwrap();
    let s = Scenario::from_file(&copy).unwrap();
    let DriverSpec::Fmu { archive, .. } = &s.driver else {
        panic!("an FMU scenario")
    };
    let tried = hydromuscle_testbed::scenario::paths::candidates(archive, dir.path());
    assert_eq!(tried.len(), 2, "{tried:?}");
    assert!(tried[0].starts_with(dir.path()), "{tried:?}");
    if !tried[1].is_file() {
        eprintln!("skipped the run: {} is not built", tried[1].display());
        return;
    }
    let e = s.run(&dir.path().join("out")).unwrap_err().to_string();
    let line = src
        .lines()
        .position(|l| l.starts_with("\"recruitment.mode\""))
        .unwrap()
        + 1;
    assert!(e.contains(&format!("copy.toml:{line}:")), "{e}");
    assert!(e.contains("did you mean `recruitment.mode`?"), "{e}");
    assert!(
        e.ends_with(&format!(
            "{line} | \"recruitment.mod\" = 0\n   | {}",
            "^".repeat(17)
        )),
        "{e}"
    );
}

/// Stops a run at its first step after `at` s.
struct StopAt(f64);

impl hydromuscle_testbed::RunObserver for StopAt {
    fn after_step(
        &mut self,
        view: &hydromuscle_testbed::StepView<'_>,
    ) -> hydromuscle_testbed::Result<()> {
        if view.time > self.0 {
            return Err(hydromuscle_testbed::TestbedError::Driver(
                "stopped by the test".into(),
            ));
        }
        Ok(())
    }
}

/// A run that stopped before its measured window writes its window figures as null,
/// each with the reason, and rounds what it did measure.
///
/// Symptom: an interrupted run's summary.json showed `"rms_tracking_error_deg": 0.0`
/// and `"positive_work": 0.0`, as if measured. Cause: the window's empty sums were
/// written as they were. Fix: `Measurements::measured` gives `None` for an empty window
/// and `not_measured` says why.
#[test]
fn a_run_stopped_before_its_window_writes_null_with_the_reason_not_zero() {
    let mut s = Scenario::from_file(&scenarios_dir().join("buckling_demo_constant.toml")).unwrap();
    s.duration = 1.0;
    s.measure_from = 0.5;
    s.no_plots = true;
    let out = tempfile::tempdir().unwrap();
    assert!(s.run_observed(out.path(), Some(&mut StopAt(0.1))).is_err());
    let text = std::fs::read_to_string(out.path().join(&s.name).join("summary.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["status"], "failed");
    assert!(v["positive_work"].is_null(), "{text}");
    let why = v["not_measured"]["positive_work"].as_str().unwrap();
    assert!(why.contains("before its measured window"), "{why}");
    // the constant driver reports no reference: null, with that reason
    assert!(v["rms_tracking_error_deg"].is_null());
    // rounded to its meaning: the simulated time to the ns
    let t = v["simulated_time"].as_f64().unwrap();
    assert_eq!(t, (t * 1e9).round() / 1e9, "{t}");
}
