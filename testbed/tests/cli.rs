//! The command line's bad-input paths and its output on a pipe: a missing FMU archive, a
//! malformed scenario file (path and line, labelled as a scenario), a malformed URDF (path
//! and line), no progress bars on a stderr that is not a terminal, `bench`'s rows, and
//! `run` building the rig `[rig] yoke` asks for.

mod common;

use common::*;
use std::path::Path;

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
    // the headline, not the whole summary: how it ended, the figures, the folder
    assert!(stdout.contains("complete after 0.500 s"), "{stdout}");
    assert!(
        stdout.contains("not measured: the driver reports no reference angle"),
        "{stdout}"
    );
    assert!(stdout.contains("runs/buckling_demo_constant"), "{stdout}");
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

/// `run` builds the rig a scenario's `[rig] yoke` asks for (summary.json's `yoke`; the
/// analytic yoke without the key) and refuses a wrong value naming it, the file and the line.
#[test]
fn run_honours_the_scenarios_rig_yoke() {
    let dir = scratch("rig_yoke");
    let body = std::fs::read_to_string(demo(&dir, "base.toml", "yoke_run", 0.2)).unwrap();
    for (tail, yoke) in [
        ("", "analytic"),
        ("\n[rig]\nyoke = \"joint\"\n", "joint"),
        ("\n[rig]\nyoke = \"analytic\"\n", "analytic"),
    ] {
        let scenario = dir.join(format!("{yoke}{}.toml", tail.len()));
        std::fs::write(&scenario, format!("{body}{tail}")).unwrap();
        let out_dir = dir.join(format!("runs{}", tail.len()));
        let out = exe()
            .arg("run")
            .arg(&scenario)
            .arg("--no-plots")
            .arg("--out")
            .arg(&out_dir)
            .output()
            .unwrap();
        let (_, stderr) = text(&out);
        assert!(out.status.success(), "{stderr}");
        let summary = std::fs::read_to_string(out_dir.join("yoke_run/summary.json")).unwrap();
        assert!(
            summary.contains(&format!("\"yoke\": \"{yoke}\"")),
            "{yoke}: {summary}"
        );
    }
    let bad = dir.join("bad_yoke.toml");
    let file = format!("{body}\n[rig]\nyoke = \"Analytic\"\n");
    let line = 1 + file.lines().position(|l| l.starts_with("yoke")).unwrap();
    std::fs::write(&bad, file).unwrap();
    let stderr = refused(exe().arg("run").arg(&bad));
    assert!(
        stderr.contains("bad_yoke.toml")
            && stderr.contains(&format!("line {line}"))
            && stderr.contains("yoke = \"Analytic\"")
            && stderr.contains("expected `joint` or `analytic`"),
        "{stderr}"
    );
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
    let stderr = refused(
        exe()
            .arg("run")
            .arg(&scenario)
            .arg("--out")
            .arg(dir.join("runs")),
    );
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
    // the options bench.sh times beside the default rig
    let o = exe()
        .args(["bench", "--steps", "200", "--elbow", "impulse"])
        .output()
        .unwrap();
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}\n{err}");
    assert!(
        out.lines()
            .any(|l| l.starts_with("rig:") && l.contains("impulse elbow"))
            && out.lines().any(|l| l.starts_with("driver + physics step:")),
        "{out}"
    );
    let o = exe()
        .args([
            "bench", "--steps", "20", "--yoke", "joint", "--elbow", "impulse",
        ])
        .output()
        .unwrap();
    let (out, err) = text(&o);
    assert!(!o.status.success(), "{out}");
    assert!(err.contains("analytic yoke"), "{err}");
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

/// Symptom: `hydromuscle-testbed bench | head` ended in a panic ("failed printing to
/// stdout: Broken pipe", exit code 101). Cause: `println!` panics when the reader has
/// gone and Rust ignores SIGPIPE. Fix: the binary restores SIGPIPE's default at start, so
/// a closed pipe ends it quietly, as it ends `cat`.
#[cfg(unix)]
#[test]
fn bench_into_a_closed_pipe_ends_quietly() {
    use std::os::unix::process::ExitStatusExt;
    use std::process::Stdio;
    let mut child = exe()
        .args(["bench", "--steps", "200"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // the reader goes before the first row is printed
    let o = child.wait_with_output().unwrap();
    let (_, err) = text(&o);
    assert!(!err.contains("panicked"), "{err}");
    // ended by SIGPIPE (13 on Linux and macOS), not by a panic's exit code 101
    assert_eq!(o.status.signal(), Some(13), "{:?}\n{err}", o.status);
}
