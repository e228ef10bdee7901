//! The command line's bad-input paths and its output on a pipe: a missing FMU archive, a
//! malformed scenario file (path and line, labelled as a scenario), a malformed URDF (path
//! and line), no progress bars on a stderr that is not a terminal, and `bench`'s rows.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn exe() -> Command {
    Command::new(env!("CARGO_BIN_EXE_hydromuscle-testbed"))
}

fn scratch(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("testbed-cli")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn text(o: &Output) -> (String, String) {
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn shipped(name: &str) -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../scenarios")
            .join(name),
    )
    .unwrap()
}

#[test]
fn a_run_on_a_pipe_draws_no_progress_bars() {
    let dir = scratch("pipe");
    let scenario = dir.join("short.toml");
    std::fs::write(
        &scenario,
        shipped("buckling_demo_constant.toml").replace("duration = 2.0", "duration = 0.5"),
    )
    .unwrap();
    let out = exe()
        .arg("run")
        .arg(&scenario)
        .arg("--out")
        .arg(dir.join("runs"))
        .output()
        .unwrap();
    let (stdout, stderr) = text(&out);
    assert!(out.status.success(), "{stderr}");
    assert!(stdout.contains("\"steps\": 500"), "{stdout}");
    // stderr is a pipe here: indicatif draws nothing, so nothing at all is printed
    assert_eq!(stderr, "", "stderr of a piped run");
    assert!(dir.join("runs/buckling_demo_constant/frames.csv").is_file());
    // --quiet is accepted and keeps it so
    let out = exe()
        .arg("run")
        .arg(&scenario)
        .arg("--quiet")
        .arg("--out")
        .arg(dir.join("runs"))
        .output()
        .unwrap();
    assert!(out.status.success() && out.stderr.is_empty());
}

#[test]
fn a_missing_fmu_archive_is_named_with_how_to_build_it() {
    let dir = scratch("missing_fmu");
    let scenario = dir.join("lift.toml");
    let text_in = shipped("ch3_step_pi.toml");
    let line = text_in
        .lines()
        .find(|l| l.starts_with("archive"))
        .expect("an FMU scenario names its archive");
    std::fs::write(
        &scenario,
        text_in.replace(line, "archive = \"nowhere/missing.fmu\""),
    )
    .unwrap();
    let out = exe()
        .arg("run")
        .arg(&scenario)
        .arg("--out")
        .arg(dir.join("runs"))
        .output()
        .unwrap();
    let (_, stderr) = text(&out);
    assert!(!out.status.success());
    assert!(
        stderr.contains("nowhere/missing.fmu") && stderr.contains("scripts/build-fmu.sh"),
        "{stderr}"
    );
}

#[test]
fn scenario_errors_are_not_labelled_muscle_sidecar() {
    // regression: a malformed scenario file was reported as "muscle sidecar <path>"
    let dir = scratch("bad_scenario");
    let scenario = dir.join("bad.toml");
    std::fs::write(&scenario, "name = \"x\"\nduration = [\n").unwrap();
    let out = exe().arg("run").arg(&scenario).output().unwrap();
    let (_, stderr) = text(&out);
    assert!(!out.status.success());
    assert!(
        stderr.contains("scenario ") && stderr.contains("bad.toml") && stderr.contains("line 2"),
        "{stderr}"
    );
    assert!(!stderr.contains("sidecar"), "{stderr}");
}

#[test]
fn a_malformed_urdf_names_the_file_and_the_line() {
    use hydromuscle_testbed::rig::{Rig, RigOptions, THESIS_SIDECAR, THESIS_URDF};
    // an unclosed element on line 3 of an otherwise valid start
    let broken =
        "<?xml version=\"1.0\"?>\n<robot name=\"arm\">\n  <link name=\"frame\">\n</robot>\n";
    let e = Rig::from_strs(
        broken,
        Path::new("urdf/broken.urdf"),
        THESIS_SIDECAR,
        Path::new("urdf/muscles.toml"),
        RigOptions::default(),
    )
    .err()
    .expect("a broken URDF is an error")
    .to_string();
    eprintln!("{e}");
    assert!(e.contains("urdf/broken.urdf"), "{e}");
    // the parser notices at `</robot>` on line 4 that `<link>` of line 3 is unclosed
    assert!(e.contains("line 4"), "no line in: {e}");
    assert!(!THESIS_URDF.is_empty());
}

/// Regression: `run --video/--png-every` parsed the scenario on its own and ignored
/// `--no-plots`, writing the run-folder plots anyway.
#[test]
fn no_plots_is_honoured_when_a_run_renders() {
    let dir = scratch("no_plots_render");
    let scenario = dir.join("short.toml");
    std::fs::write(
        &scenario,
        shipped("buckling_demo_constant.toml").replace("duration = 2.0", "duration = 0.5"),
    )
    .unwrap();
    let run = |out: &str, no_plots: bool| {
        let mut c = exe();
        c.arg("run")
            .arg(&scenario)
            .args(["--png-every", "0.25", "--width", "320", "--height", "180"])
            .args(["--msaa", "1", "-q", "--out"])
            .arg(dir.join(out));
        if no_plots {
            c.arg("--no-plots");
        }
        let o = c.output().unwrap();
        assert!(o.status.success(), "{}", text(&o).1);
        let folder = dir.join(out).join("buckling_demo_constant");
        assert!(folder.join("frames").read_dir().unwrap().count() > 0);
        std::fs::read_dir(&folder)
            .unwrap()
            .filter(|e| {
                e.as_ref()
                    .unwrap()
                    .path()
                    .extension()
                    .is_some_and(|x| x == "png")
            })
            .count()
    };
    assert!(run("with", false) > 0, "a rendered run writes its plots");
    assert_eq!(run("without", true), 0, "--no-plots writes none");
}

/// `hydromuscle-testbed bench` works (a short run: the figures are not checked, only
/// that every row `scripts/bench.sh` reads is printed), and a
/// missing scenario file for `bench --scenario` is an error naming it.
#[test]
fn bench_prints_the_rows_bench_sh_reads() {
    let o = exe().args(["bench", "--steps", "200"]).output().unwrap();
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}\n{err}");
    for row in [
        "driver + physics step:",
        "buckled shapes (all 6):",
        "+ shapes every step:",
        "+ shapes per 30 fps frame:",
    ] {
        assert!(
            out.lines().any(|l| l.starts_with(row)),
            "no `{row}` in\n{out}"
        );
    }
    let missing = scratch("bench").join("missing.toml");
    let o = exe()
        .args(["bench", "--scenario"])
        .arg(&missing)
        .output()
        .unwrap();
    let (out, err) = text(&o);
    assert!(!o.status.success(), "{out}");
    assert!(err.contains("missing.toml"), "{err}");
}
