//! A scenario names its robot (`[rig] urdf`, `muscles`), and a sidecar that does not fit
//! its URDF is refused with the file, the key and the element at fault.

use hydromuscle_testbed::rig::{ATTACHMENT_TOLERANCE, REST_LENGTH_TOLERANCE};
use hydromuscle_testbed::run::recorded::RecordedRun;
use hydromuscle_testbed::scenario::Scenario;
use hydromuscle_testbed::{Rig, RigOptions};
use std::path::{Path, PathBuf};

fn urdf_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../urdf")
}

fn thesis_texts() -> (String, String) {
    let read = |f: &str| std::fs::read_to_string(urdf_dir().join(f)).unwrap();
    (read("arm.urdf"), read("muscles.toml"))
}

/// The rig of these texts, as files named `my_arm.urdf` and `my_arm.toml`.
fn build(urdf: &str, sidecar: &str) -> hydromuscle_testbed::Result<Rig> {
    Rig::from_strs(
        urdf,
        Path::new("my_arm.urdf"),
        sidecar,
        Path::new("my_arm.toml"),
        RigOptions::default(),
    )
}

/// The error of building these texts, which must name both files and every `needle`.
fn refused(urdf: &str, sidecar: &str, needles: &[&str]) {
    let e = match build(urdf, sidecar) {
        Ok(_) => panic!("accepted; expected an error naming {needles:?}"),
        Err(e) => e.to_string(),
    };
    for n in ["my_arm.toml", "my_arm.urdf"].iter().chain(needles) {
        assert!(e.contains(n), "`{n}` missing from: {e}");
    }
}

#[test]
fn the_thesis_files_pass_every_check() {
    let (urdf, sidecar) = thesis_texts();
    assert_eq!(build(&urdf, &sidecar).unwrap().fiber_count(), 6);
}

#[test]
fn a_link_the_urdf_lacks_is_named_with_its_sidecar_key() {
    let (urdf, sidecar) = thesis_texts();
    let bad = sidecar.replace("upper_link = \"upper_cap\"", "upper_link = \"upper_lid\"");
    refused(
        &urdf,
        &bad,
        &["`bundle.upper_link`", "<link name=\"upper_lid\">"],
    );
    let bad = sidecar.replace("pin_link = \"arm\"", "pin_link = \"forearm\"");
    refused(&urdf, &bad, &["`yoke.pin_link`", "forearm"]);
}

#[test]
fn a_joint_the_rig_cannot_drive_is_named_with_its_type() {
    let (urdf, sidecar) = thesis_texts();
    let bad = urdf.replace(
        "<joint name=\"elbow\" type=\"revolute\">",
        "<joint name=\"elbow\" type=\"continuous\">",
    );
    assert_ne!(bad, urdf);
    refused(
        &bad,
        &sidecar,
        &[
            "`arm.joint`",
            "<joint name=\"elbow\">",
            "Continuous",
            "Revolute",
        ],
    );
    let bad = urdf.replace(
        "<joint name=\"carriage\" type=\"prismatic\">",
        "<joint name=\"carriage\" type=\"revolute\">",
    );
    refused(&bad, &sidecar, &["`carriage.joint`", "Prismatic"]);
    let bad = sidecar.replace("joint = \"elbow\"", "joint = \"knee\"");
    refused(&urdf, &bad, &["`arm.joint`", "<joint name=\"knee\">"]);
}

/// The first fiber's upper attachment moved to `x` m from the bundle axis (the cap's
/// radius is 38.1 mm; the thesis's point is at 25 mm).
fn first_upper_at(sidecar: &str, x: f64) -> String {
    sidecar.replacen(
        "upper = [0.025, 0.0, 0.0]",
        &format!("upper = [{x}, 0.0, 0.0]"),
        1,
    )
}

#[test]
fn an_attachment_point_off_its_link_is_refused_beyond_the_stated_tolerance() {
    let (urdf, sidecar) = thesis_texts();
    let radius = 0.0381;
    // within the tolerance outside the cap's rim: accepted (its chord grows by
    // sqrt(l0^2 + dx^2) - l0 = 0.6 mm, within the rest-length tolerance)
    let inside = first_upper_at(&sidecar, radius + 0.7 * ATTACHMENT_TOLERANCE);
    build(&urdf, &inside).unwrap();
    // past it: refused, with the distance
    let outside = first_upper_at(&sidecar, radius + 1.2 * ATTACHMENT_TOLERANCE);
    refused(
        &urdf,
        &outside,
        &[
            "`fiber[0].upper`",
            "2.4 mm outside",
            "<link name=\"upper_cap\">",
        ],
    );
    // a point below the lower cap's face by 10 mm
    let below = sidecar.replacen(
        "lower = [0.025, 0.0, 0.0]",
        "lower = [0.025, 0.0, -0.0354]",
        1,
    );
    refused(&urdf, &below, &["`fiber[0].lower`", "10.0 mm outside"]);
}

#[test]
fn a_bundle_whose_rest_length_does_not_fit_its_attachments_is_refused() {
    let (urdf, sidecar) = thesis_texts();
    // 2 mm short of the chord at theta_0 (the tolerance is 1 mm)
    const { assert!(REST_LENGTH_TOLERANCE < 0.002) };
    let bad = sidecar.replace("active_length = 0.1778", "active_length = 0.1758");
    refused(
        &urdf,
        &bad,
        &["`fiber[0]`", "177.80 mm", "175.80 mm", "does not fit"],
    );
    // half the tolerance: accepted
    let ok = sidecar.replace("active_length = 0.1778", "active_length = 0.1783");
    build(&urdf, &ok).unwrap();
}

/// A constant-tension scenario in `dir` whose `[rig]` table is `rig`.
fn scenario_in(dir: &Path, rig: &str) -> PathBuf {
    let text = format!(
        "name = \"own_robot\"\nduration = 0.3\nload_mass = 2.27\ninitial_angle_deg = 5.0\n\
         [driver]\nkind = \"constant\"\ntension_fraction = 1.0\nactive_units = 1\n{rig}"
    );
    let path = dir.join("own_robot.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn run(path: &Path, out: &Path) -> (String, String) {
    let mut s = Scenario::from_file(path).unwrap();
    s.no_plots = true;
    s.run(out).unwrap();
    let read = |f: &str| std::fs::read_to_string(out.join("own_robot").join(f)).unwrap();
    (read("timeseries.csv"), read("frames.csv"))
}

#[test]
fn a_scenario_runs_the_robot_it_names_and_its_replay_rebuilds_it() {
    let dir = tempfile::tempdir().unwrap();
    let (urdf, sidecar) = thesis_texts();
    std::fs::write(dir.path().join("my_arm.urdf"), &urdf).unwrap();
    std::fs::write(dir.path().join("my_arm.toml"), &sidecar).unwrap();
    let default = scenario_in(dir.path(), "");
    let (ts_default, frames_default) = run(&default, &dir.path().join("a"));
    assert!(!frames_default.contains("# urdf"), "{frames_default}");
    let own = scenario_in(
        dir.path(),
        "[rig]\nurdf = \"my_arm.urdf\"\nmuscles = \"my_arm.toml\"\n",
    );
    let (ts_own, frames_own) = run(&own, &dir.path().join("b"));
    // the same robot from files: the same run
    assert_eq!(ts_own, ts_default);
    let urdf_line = frames_own
        .lines()
        .find(|l| l.starts_with("# urdf = "))
        .unwrap();
    assert!(urdf_line.ends_with("my_arm.urdf\""), "{urdf_line}");
    let replay = RecordedRun::read(&dir.path().join("b").join("own_robot")).unwrap();
    let files = replay.meta.rig_files.clone().unwrap();
    assert!(files.urdf.is_absolute() && files.muscles.ends_with("my_arm.toml"));
    assert_eq!(replay.rig().unwrap().fiber_count(), 6);
    // a broken copy breaks the replay with the file named
    std::fs::write(dir.path().join("my_arm.toml"), "[bundle]\n").unwrap();
    let e = replay.rig().err().unwrap().to_string();
    assert!(e.contains("my_arm.toml"), "{e}");
}

#[test]
fn a_rig_path_falls_back_to_the_project_root_and_a_missing_one_lists_every_path_tried() {
    let dir = tempfile::tempdir().unwrap();
    // not next to the scenario: found in the project root
    let path = scenario_in(dir.path(), "[rig]\nurdf = \"urdf/arm.urdf\"\n");
    let s = Scenario::from_file(&path).unwrap();
    let files = s.rig_files().unwrap().unwrap();
    assert_eq!(
        files.urdf,
        std::fs::canonicalize(urdf_dir().join("arm.urdf")).unwrap()
    );
    assert!(files.muscles.ends_with("urdf/muscles.toml"));
    // nowhere: the rule and both candidates in the error, which names the scenario file
    let path = scenario_in(dir.path(), "[rig]\nmuscles = \"nope/muscles.toml\"\n");
    let e = Scenario::from_file(&path)
        .unwrap()
        .run(&dir.path().join("out"))
        .unwrap_err()
        .to_string();
    for needle in [
        "own_robot.toml",
        "[rig] muscles = \"nope/muscles.toml\"",
        "scenario file's folder, then in the project root",
        &dir.path().join("nope/muscles.toml").display().to_string(),
        &std::fs::canonicalize(urdf_dir().join(".."))
            .unwrap()
            .join("nope/muscles.toml")
            .display()
            .to_string(),
    ] {
        assert!(e.contains(needle), "`{needle}` missing from: {e}");
    }
    // the key is checked as any other: a typo is refused
    let path = scenario_in(dir.path(), "[rig]\nurdff = \"x.urdf\"\n");
    let e = Scenario::from_file(&path).unwrap_err().to_string();
    assert!(e.contains("urdff"), "{e}");
}
