//! The command line's run folders, signals, bounds and messages: each test names the
//! symptom it pins (two runs into one folder, Ctrl-C, a run that fails to start, a killed
//! run's unpacked archive, unbounded runs, errors that name the file and the key).

mod common;

use common::*;
use std::path::Path;
use std::process::Command;

fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

fn kill(pid: u32, signal: &str) {
    let ok = Command::new("kill")
        .args([signal, &pid.to_string()])
        .status()
        .unwrap()
        .success();
    assert!(ok, "kill {signal} {pid}");
}

/// Waits until `path` exists (a run has got that far), at most 120 s.
fn wait_for(path: &Path) {
    let start = std::time::Instant::now();
    while !path.exists() {
        assert!(
            start.elapsed().as_secs() < 120,
            "{} never appeared",
            path.display()
        );
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
}

/// Symptom: two scenarios with one `name` (or one file given twice) ran
/// into one folder, both failed with a misleading "muscle sidecar ... 36 fields" and left
/// the summary of one beside the time series of the other. Cause: runs wrote straight
/// into `<out>/<name>/`. Fix: one invocation refuses duplicate names; a run claims its
/// folder with a lock (a second one is refused while it goes on) and writes a staging
/// folder renamed into place when done.
#[test]
fn two_runs_into_one_run_folder_are_refused_not_mixed() {
    let dir = scratch("one_folder");
    let a = demo(&dir, "a.toml", "same", 0.2);
    let b = demo(&dir, "b.toml", "same", 0.2);
    for args in [[&a, &a], [&a, &b]] {
        let stderr = refused(
            exe()
                .arg("run")
                .args(args)
                .arg("--out")
                .arg(dir.join("runs")),
        );
        assert!(
            stderr.contains("both are named `same`") && stderr.contains("a.toml"),
            "{stderr}"
        );
        assert!(!dir.join("runs").exists(), "nothing written: {stderr}");
    }
    // a second process while the first holds the folder
    let long = demo(&dir, "long.toml", "same", 600.0);
    let mut first = exe()
        .arg("run")
        .arg(&long)
        .args(["--no-plots", "--out"])
        .arg(dir.join("runs"))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    wait_for(&dir.join("runs/.same.staging/frames.csv"));
    let second = exe()
        .arg("run")
        .arg(&a)
        .arg("--out")
        .arg(dir.join("runs"))
        .output()
        .unwrap();
    let (_, stderr) = text(&second);
    assert!(!second.status.success());
    assert!(
        stderr.contains("another run is writing it") && stderr.contains(".same.lock"),
        "{stderr}"
    );
    kill(first.id(), "-INT");
    let status = first.wait().unwrap();
    assert_eq!(
        status.code(),
        Some(130),
        "an interrupted run exits with 130"
    );
    // the first run's folder is in place and whole; no lock or staging left
    assert_eq!(entries(&dir.join("runs")), ["same"]);
    let summary = std::fs::read_to_string(dir.join("runs/same/summary.json")).unwrap();
    assert!(summary.contains("\"status\": \"interrupted\""), "{summary}");
    // the time series reads back whole (its own error names it, not a sidecar)
    let ts = hydromuscle_testbed::run::timeseries::TimeSeries::read(
        &dir.join("runs/same/timeseries.csv"),
    )
    .unwrap();
    assert!(!ts.is_empty());
}

/// Symptom: Ctrl-C left a 0-byte MP4 (no moov atom), partial CSVs and no
/// summary, with no message. Cause: the process died in the middle of the run. Fix: SIGINT
/// and SIGTERM stop the run after its step; the MP4 is finished, `summary.json` says
/// `"status": "interrupted"` with the simulated time reached, stderr says so, and `render`
/// warns on the folder.
#[test]
fn ctrl_c_finishes_the_mp4_and_marks_the_run_interrupted() {
    if Command::new("ffprobe").arg("-version").output().is_err() {
        panic!("ffprobe is needed (scripts/setup.sh installs ffmpeg)");
    }
    let dir = scratch("ctrl_c");
    let long = demo(&dir, "long.toml", "long", 600.0);
    for signal in ["-INT", "-TERM"] {
        let runs = dir.join(format!("runs{signal}"));
        let child = exe()
            .arg("run")
            .arg(&long)
            .args([
                "--width", "320", "--height", "180", "--msaa", "1", "--fps", "10",
            ])
            .arg("--video")
            .arg(runs.join("long/video.mp4"))
            .arg("--out")
            .arg(&runs)
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        wait_for(&runs.join(".long.staging/frames.csv"));
        std::thread::sleep(std::time::Duration::from_millis(1500));
        kill(child.id(), signal);
        let out = child.wait_with_output().unwrap();
        let (_, stderr) = text(&out);
        assert_eq!(out.status.code(), Some(130), "{stderr}");
        assert!(
            stderr.contains("interrupted: long stopped at t = "),
            "{stderr}"
        );
        let folder = runs.join("long");
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(folder.join("summary.json")).unwrap())
                .unwrap();
        assert_eq!(summary["status"], "interrupted");
        let reached = summary["simulated_time"].as_f64().unwrap();
        assert!(reached > 0.0 && reached < 600.0, "{reached}");
        assert_eq!(summary["duration"], 600.0);
        // the MP4 decodes and lasts about as long as the run got
        let probe = Command::new("ffprobe")
            .args([
                "-v",
                "error",
                "-show_entries",
                "format=duration",
                "-of",
                "csv=p=0",
            ])
            .arg(folder.join("video.mp4"))
            .output()
            .unwrap();
        assert!(probe.status.success(), "{}", text(&probe).1);
        let seconds: f64 = text(&probe).0.trim().parse().unwrap();
        assert!(
            (seconds - reached).abs() < 0.5,
            "{seconds} s of video, {reached} s run"
        );
        assert_eq!(entries(&runs), ["long"], "no lock or staging left");
        // render afterwards warns that the folder holds an interrupted run
        let r = exe()
            .arg("render")
            .arg(&folder)
            .args([
                "--width", "160", "--height", "90", "--msaa", "1", "--fps", "2",
            ])
            .arg("--video")
            .arg(dir.join(format!("replay{signal}.mp4")))
            .output()
            .unwrap();
        let (_, stderr) = text(&r);
        assert!(r.status.success(), "{stderr}");
        assert!(
            stderr.contains("warning:") && stderr.contains("interrupted run"),
            "{stderr}"
        );
    }
}

/// Symptom: a failed run left an empty run folder (and an empty `--out`).
/// Cause: the folder was made before the driver opened. Fix: a run that fails before its
/// first step removes its staging folder, and the `--out` it made.
#[test]
fn a_run_that_fails_to_start_leaves_no_folder() {
    let dir = scratch("fails_to_start");
    let scenario = dir.join("lift.toml");
    let text_in = shipped("ch3_step_pi.toml");
    let line = text_in.lines().find(|l| l.starts_with("archive")).unwrap();
    std::fs::write(
        &scenario,
        text_in.replace(line, "archive = \"missing.fmu\""),
    )
    .unwrap();
    std::fs::create_dir_all(dir.join("tmp")).unwrap();
    let out = exe()
        .arg("run")
        .arg(&scenario)
        .arg("--out")
        .arg(dir.join("runs"))
        .env("TMPDIR", dir.join("tmp"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(text(&out).1.contains("missing.fmu"), "{}", text(&out).1);
    assert!(
        !dir.join("runs").exists(),
        "{:?}",
        entries(&dir.join("runs"))
    );
    // (the renderer's private XDG_RUNTIME_DIR folder may be there: not an archive)
    let unpacked: Vec<String> = entries(&dir.join("tmp"))
        .into_iter()
        .filter(|e| e.starts_with(hydromuscle_testbed::fmu::archive::UNPACK_PREFIX))
        .collect();
    assert_eq!(unpacked, Vec::<String>::new());
}

/// Symptom: a killed run left its unpacked archive in the temp folder
/// for good. Cause: only the import's destructor removed it. Fix: each unpack folder has a
/// lock beside it; the next import removes folders whose lock no process holds.
#[test]
fn a_killed_run_s_unpacked_archive_is_removed_by_the_next_run() {
    use hydromuscle_testbed::fmu::archive::{UNPACK_PREFIX, clean_stale_unpacked};
    let dir = scratch("stale_unpack");
    let tmp = dir.join("tmp");
    // what a kill -9 leaves: the folder and its (no longer locked) lock file
    let stale = tmp.join(format!("{UNPACK_PREFIX}dead"));
    std::fs::create_dir_all(stale.join("binaries")).unwrap();
    std::fs::write(tmp.join(format!("{UNPACK_PREFIX}dead.lock")), "").unwrap();
    // a live import's folder: its lock is held
    let live = tmp.join(format!("{UNPACK_PREFIX}live"));
    std::fs::create_dir_all(&live).unwrap();
    let lock = std::fs::File::create(tmp.join(format!("{UNPACK_PREFIX}live.lock"))).unwrap();
    lock.lock().unwrap();
    assert_eq!(clean_stale_unpacked(&tmp), 1);
    assert!(!stale.exists() && live.exists());
    drop(lock);
    // the command line cleans on start (a scenario whose archive is not a zip still
    // imports, and fails there)
    let scenario = dir.join("lift.toml");
    let text_in = shipped("ch3_step_pi.toml");
    let line = text_in.lines().find(|l| l.starts_with("archive")).unwrap();
    std::fs::write(dir.join("broken.fmu"), "not a zip").unwrap();
    std::fs::write(&scenario, text_in.replace(line, "archive = \"broken.fmu\"")).unwrap();
    let out = exe()
        .arg("run")
        .arg(&scenario)
        .arg("--out")
        .arg(dir.join("runs"))
        .env("TMPDIR", &tmp)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let unpacked: Vec<String> = entries(&tmp)
        .into_iter()
        .filter(|e| e.starts_with(UNPACK_PREFIX))
        .collect();
    assert_eq!(
        unpacked,
        Vec::<String>::new(),
        "stale folder and own folder gone"
    );
}

/// Symptom: `duration = 1e300` ran for ever, writing 36 MB a minute.
/// Cause: no bound on a run's length. Fix: durations beyond 600 s and outputs beyond 256
/// MB are refused unless the scenario raises them with `[limits]`.
#[test]
fn an_unbounded_run_is_refused_unless_the_scenario_raises_the_limit() {
    use hydromuscle_testbed::scenario::Scenario;
    let dir = scratch("bounds");
    let endless = demo(&dir, "endless.toml", "endless", 1e300);
    let out = exe().arg("run").arg(&endless).output().unwrap();
    let (_, stderr) = text(&out);
    assert!(!out.status.success());
    assert!(
        stderr.contains("endless.toml")
            && stderr.contains("duration")
            && stderr.contains("limit of 600 s")
            && stderr.contains("[limits]"),
        "{stderr}"
    );
    // raising the duration limit alone: the output estimate still bounds it
    let raised = dir.join("raised.toml");
    std::fs::write(
        &raised,
        format!(
            "{}\n[limits]\nduration = 1e300\n",
            std::fs::read_to_string(&endless).unwrap()
        ),
    )
    .unwrap();
    let e = Scenario::from_file(&raised).unwrap_err().to_string();
    assert!(e.contains("output") && e.contains("256 MB"), "{e}");
    // an hour at 1 kHz is allowed once the file says so
    let hour = dir.join("hour.toml");
    std::fs::write(
        &hour,
        format!(
            "{}\n[limits]\nduration = 3600.0\noutput_mb = 1024.0\n",
            std::fs::read_to_string(demo(&dir, "h.toml", "h", 3600.0)).unwrap()
        ),
    )
    .unwrap();
    let s = Scenario::from_file(&hour).unwrap();
    assert!(
        s.estimated_output_bytes() > 256_000_000,
        "the estimate is not a toy"
    );
    // a step too small for the output: refused by the estimate, naming output_every
    let mut s = Scenario::from_file(&demo(&dir, "fine.toml", "fine", 600.0)).unwrap();
    s.dt = 1e-5;
    s.output_every = 1;
    let e = s.validate().unwrap_err().to_string();
    assert!(e.contains("output_every"), "{e}");
}

/// Symptom: `dt` and initial-angle errors named neither the scenario
/// file nor its key. Cause: the rig's own errors went out as they were. Fix: the schema
/// checks `dt`'s domain, and the run wraps the rig's refusals with the file and the key.
#[test]
fn dt_and_initial_angle_errors_name_the_file_and_the_key() {
    let dir = scratch("keys");
    let base = std::fs::read_to_string(demo(&dir, "x.toml", "x", 0.2)).unwrap();
    for (file, from, to, key) in [
        ("dt.toml", "dt = 0.001", "dt = 0.5", "dt"),
        (
            "angle.toml",
            "initial_angle_deg = 5.0",
            "initial_angle_deg = 80.0",
            "initial_angle_deg = 80",
        ),
    ] {
        let p = dir.join(file);
        std::fs::write(&p, base.replace(from, to)).unwrap();
        let stderr = refused(exe().arg("run").arg(&p).arg("--out").arg(dir.join("runs")));
        assert!(stderr.contains(file) && stderr.contains(key), "{stderr}");
    }
}

/// Symptom: `run ch3_step_pi` (a name `list` prints) failed with "cannot
/// read ch3_step_pi", and `list` failed outside the repository root. Cause: both took
/// paths relative to the working directory only. Fix: names resolve in ./scenarios, then
/// the shipped folder; `list` defaults to the same.
#[test]
fn list_and_run_by_name_work_from_another_directory() {
    let dir = scratch("elsewhere");
    let out = exe().arg("list").current_dir(&dir).output().unwrap();
    let (stdout, stderr) = text(&out);
    assert!(out.status.success(), "{stderr}");
    assert!(
        stdout.contains("ch3_step_pi") && stdout.contains("buckling_demo_constant"),
        "{stdout}"
    );
    let out = exe()
        .args([
            "run",
            "buckling_demo_constant",
            "--no-plots",
            "--out",
            "runs",
        ])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", text(&out).1);
    assert!(
        dir.join("runs/buckling_demo_constant/summary.json")
            .is_file()
    );
    let stderr = refused(exe().args(["run", "no_such_scenario"]).current_dir(&dir));
    assert!(
        stderr.contains("no_such_scenario") && stderr.contains("list"),
        "{stderr}"
    );
}

/// Symptom: `--camera top` without `--video` was silently ignored.
/// Cause: the render options were only read when a video was asked for. Fix: rendering
/// options on a run that renders nothing are refused, naming them.
#[test]
fn render_options_without_a_video_are_refused() {
    let dir = scratch("camera");
    let s = demo(&dir, "x.toml", "x", 0.2);
    for flags in [
        &["--camera", "top"][..],
        &["--camera", "bundle"],
        &["--fps", "60"],
    ] {
        let out = exe().arg("run").arg(&s).args(flags).output().unwrap();
        let (_, stderr) = text(&out);
        assert!(!out.status.success(), "{flags:?}");
        assert!(
            stderr.contains(flags[0]) && stderr.contains("--video"),
            "{stderr}"
        );
    }
}

/// Symptom: a scenario set the load twice (`load_mass` for the rig,
/// `"arm.load_mass"` for the FMU) and nothing checked they agree. Fix: `load_mass` and
/// `initial_angle_deg` set the FMU's `arm.load_mass` / `arm.initial_angle`; a disagreeing
/// `driver.parameters` entry is refused, naming both.
#[test]
fn a_load_given_twice_must_agree() {
    let dir = scratch("load_twice");
    let p = dir.join("two_loads.toml");
    std::fs::write(
        &p,
        with_parameter(&shipped("ch3_step_pi.toml"), "\"arm.load_mass\" = 6.8"),
    )
    .unwrap();
    let e = hydromuscle_testbed::scenario::Scenario::from_file(&p)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("two_loads.toml")
            && e.contains("arm.load_mass")
            && e.contains("load_mass = 4.54"),
        "{e}"
    );
    // absent (the shipped files) or agreeing is fine
    hydromuscle_testbed::scenario::Scenario::from_file(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/ch3_step_pi.toml"),
    )
    .unwrap();
    std::fs::write(
        &p,
        with_parameter(&shipped("ch3_step_pi.toml"), "\"arm.load_mass\" = 4.54"),
    )
    .unwrap();
    hydromuscle_testbed::scenario::Scenario::from_file(&p).unwrap();
}

/// `text` with `line` added at the top of its `[driver.parameters]`.
fn with_parameter(text: &str, line: &str) -> String {
    text.replace(
        "[driver.parameters]\n",
        &format!("[driver.parameters]\n{line}\n"),
    )
}

/// Symptom: a file that could not be written was reported as "cannot
/// read". Fix: writes fail with "cannot write <path>".
#[test]
fn a_folder_that_cannot_be_written_says_write() {
    let dir = scratch("cannot_write");
    std::fs::write(dir.join("a_file"), "").unwrap();
    let s = demo(&dir, "x.toml", "x", 0.2);
    let stderr = refused(
        exe()
            .arg("run")
            .arg(&s)
            .arg("--out")
            .arg(dir.join("a_file/runs")),
    );
    assert!(
        stderr.contains("cannot write") && !stderr.contains("cannot read"),
        "{stderr}"
    );
}

/// Symptom: `summary.json`'s rise and settling keys did not say their
/// definitions (Table 3.2 has several rise times; settling bands of 2 % and 5 % are both
/// usual). Fix: every summary carries `definitions`, one sentence per measured key, the
/// window included.
#[test]
fn summary_json_says_what_its_rise_and_settling_keys_mean() {
    let dir = scratch("definitions");
    let s = demo(&dir, "x.toml", "x", 0.1);
    let out = exe()
        .arg("run")
        .arg(&s)
        .args(["--no-plots", "--out"])
        .arg(dir.join("runs"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", text(&out).1);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("runs/x/summary.json")).unwrap())
            .unwrap();
    let d = &summary["definitions"];
    for (key, says) in [
        ("step_response.rise_time_0_100", "0 -> 100 %"),
        ("step_response.delay_time_50", "50 %"),
        ("step_response.settling_time_5pct", "within 5 %"),
        ("step_response.overshoot_percent", "% of the step"),
        ("efficiency", "Eq 2.16"),
        ("window", "measure_from"),
    ] {
        let text = d[key]
            .as_str()
            .unwrap_or_else(|| panic!("no definition of {key}: {d}"));
        assert!(text.contains(says), "{key}: {text}");
    }
}

/// `--aa` names the anti-aliasing (`fxaa`, `msaa4`, `none`) and the run says which it drew
/// with; a misspelt name is refused naming the flag, the value and the choices, and `--aa`
/// beside the older `--msaa` is refused as a conflict.
#[test]
fn aa_is_picked_by_name_and_a_wrong_name_is_refused() {
    let dir = scratch("aa");
    let s = demo(&dir, "aa.toml", "aa", 0.2);
    let run = |flags: &[&str]| {
        exe()
            .arg("run")
            .arg(&s)
            .args(["--width", "160", "--height", "90", "--fps", "10", "-q"])
            .args(flags)
            .arg("--video")
            .arg(dir.join("runs/aa/video.mp4"))
            .arg("--out")
            .arg(dir.join("runs"))
            .output()
            .unwrap()
    };
    let out = run(&["--aa", "fxa"]);
    let (_, stderr) = text(&out);
    assert!(!out.status.success());
    assert!(
        stderr.contains("--aa") && stderr.contains("fxa") && stderr.contains("msaa4"),
        "{stderr}"
    );
    let out = run(&["--aa", "none", "--msaa", "4"]);
    let (_, stderr) = text(&out);
    assert!(!out.status.success());
    assert!(stderr.contains("--msaa"), "{stderr}");
    for (aa, said) in [("none", "no AA"), ("fxaa", "FXAA"), ("msaa4", "MSAA 4")] {
        let out = run(&["--aa", aa]);
        let (stdout, stderr) = text(&out);
        assert!(out.status.success(), "{stderr}");
        assert!(stdout.contains(&format!("160x90 {said} on")), "{stdout}");
    }
}
