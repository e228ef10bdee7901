//! End to end through the real `HydraulicMuscleBundle` archives (FMI 3 and FMI 2) in
//! external-plant mode: the testbed feeds angle, rate, chords and chord rates from the
//! rapier rig, applies the FMU's fiber tensions, and the arm lifts the chapter 3 load.
//!
//! The archives are built by the fmu crate (`scripts/build-fmu.sh` writes
//! `build/fmu/HydraulicMuscleBundle-fmi{2,3}.fmu`; `HYDROMUSCLE_FMU_DIR` overrides the
//! folder). Without them these tests fail with that instruction, so they are ignored by
//! default: run `cargo test -p hydromuscle-testbed -- --ignored` after building the FMU.

use hydromuscle_testbed::fmu::archive::FmiVersion;
use hydromuscle_testbed::fmu::driver::{FmuDriver, FmuDriverOptions, ParamValue};
use hydromuscle_testbed::*;
use std::path::PathBuf;

fn archive(version: FmiVersion) -> PathBuf {
    let dir = std::env::var_os("HYDROMUSCLE_FMU_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../build/fmu"));
    let name = match version {
        FmiVersion::Fmi2 => "HydraulicMuscleBundle-fmi2.fmu",
        FmiVersion::Fmi3 => "HydraulicMuscleBundle-fmi3.fmu",
    };
    let path = dir.join(name);
    assert!(
        path.is_file(),
        "missing {}: run scripts/build-fmu.sh (or set HYDROMUSCLE_FMU_DIR)",
        path.display()
    );
    path
}

fn lift(version: FmiVersion, seconds: f64, yoke: YokeModel) -> (Vec<(f64, f64, f64)>, f64) {
    let load = 4.54;
    let rig = Rig::thesis(RigOptions {
        load_mass: Some(load),
        yoke,
        ..RigOptions::default()
    })
    .unwrap();
    let options = FmuDriverOptions {
        version,
        parameters: vec![("arm.load_mass".into(), ParamValue::Real(load))],
        ..FmuDriverOptions::default()
    };
    let driver = FmuDriver::open(&archive(version), rig.fiber_count(), &options).unwrap();
    // the holding tension of load and arm, (m g L + M_a) / R
    let static_tension =
        hydromuscle_testbed::rig::reduced_arm::ReducedArm::from_rig(&rig).holding_tension();
    let mut tb = Testbed::new(rig, driver).unwrap();
    let steps = (seconds / tb.rig().dt()).round() as usize;
    let mut trace = Vec::with_capacity(steps);
    for _ in 0..steps {
        tb.step().unwrap();
        let total: f64 = tb.outputs().iter().map(|o| o.tension).sum();
        trace.push((tb.time(), tb.rig().arm_angle(), total));
    }
    (trace, static_tension)
}

fn check(version: FmiVersion, yoke: YokeModel) {
    let (trace, static_tension) = lift(version, 4.0, yoke);
    let lo = (-40f64).to_radians() - 1e-3;
    let hi = 20f64.to_radians() + 1e-3;
    assert!(
        trace
            .iter()
            .all(|(_, th, f)| th.is_finite() && *th >= lo && *th <= hi && f.is_finite())
    );
    let (min, max) = trace
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), (_, th, _)| {
            (a.min(*th), b.max(*th))
        });
    let last_second: Vec<_> = trace.iter().filter(|(t, _, _)| *t > 3.0).collect();
    let mean_f = last_second.iter().map(|(_, _, f)| f).sum::<f64>() / last_second.len() as f64;
    eprintln!(
        "{version:?}, {yoke:?} yoke: angle {:.1} .. {:.1} deg, mean tension over the last second {mean_f:.0} N ((m g L + M_a) / R = {static_tension:.0} N)",
        min.to_degrees(),
        max.to_degrees()
    );
    // the FMU's controller lifts the arm off its stop and carries the load: the mean
    // tension over a second of tracking is the static tension within the dynamic part
    assert!(
        max > (-30f64).to_radians(),
        "the arm never lifted: max {max}"
    );
    assert!(
        (mean_f / static_tension - 1.0).abs() < 0.3,
        "mean tension {mean_f} vs {static_tension}"
    );
}

#[test]
#[ignore = "needs the packaged archives (scripts/build-fmu.sh)"]
fn fmi3_archive_lifts_the_arm_in_the_rapier_rig() {
    check(FmiVersion::Fmi3, YokeModel::Joint);
}

/// The same lift with the analytic yoke: the elbow starts on its stop (-40 deg) and the
/// carriage's stops map onto it, so the arm stays within the elbow limits as well.
#[test]
#[ignore = "needs the packaged archives (scripts/build-fmu.sh)"]
fn fmi3_archive_lifts_the_arm_in_the_analytic_yoke_rig() {
    check(FmiVersion::Fmi3, YokeModel::Analytic);
}

#[test]
#[ignore = "needs the packaged archives (scripts/build-fmu.sh)"]
fn fmi2_archive_lifts_the_arm_in_the_rapier_rig() {
    check(FmiVersion::Fmi2, YokeModel::Joint);
}

#[test]
#[ignore = "needs the packaged archives (scripts/build-fmu.sh)"]
fn wrong_version_and_unknown_parameter_are_named() {
    let e = FmuDriver::open(&archive(FmiVersion::Fmi2), 6, &FmuDriverOptions::default())
        .err()
        .unwrap();
    assert!(e.to_string().contains("Fmi3"), "{e}");
    let options = FmuDriverOptions {
        parameters: vec![("no.such".into(), ParamValue::Real(1.0))],
        ..FmuDriverOptions::default()
    };
    let e = FmuDriver::open(&archive(FmiVersion::Fmi3), 6, &options)
        .err()
        .unwrap();
    assert!(e.to_string().contains("no.such"), "{e}");
}

/// The rapier rig under the FMU against the FMU's built-in 1-DOF arm (Eq 3.2) on the same
/// experiment: the built-in arm's inertia is set to the rig's (ReducedArm at theta = -10
/// deg, minus the m L^2 the FMU adds itself). Reports the angle RMS difference.
#[test]
#[ignore = "needs the packaged archives (scripts/build-fmu.sh)"]
fn rig_agrees_with_the_fmu_built_in_arm() {
    rig_against_the_built_in_arm(YokeModel::Joint);
}

/// The same with the analytic yoke (`YokeModel::Analytic`), within the same tolerance.
#[test]
#[ignore = "needs the packaged archives (scripts/build-fmu.sh)"]
fn analytic_yoke_rig_agrees_with_the_fmu_built_in_arm() {
    rig_against_the_built_in_arm(YokeModel::Analytic);
}

fn rig_against_the_built_in_arm(yoke: YokeModel) {
    use hydromuscle_testbed::rig::reduced_arm::ReducedArm;
    let load = 4.54;
    let seconds = 8.0;
    let rig = Rig::thesis(RigOptions {
        load_mass: Some(load),
        yoke,
        ..RigOptions::default()
    })
    .unwrap();
    let model = ReducedArm::from_rig(&rig);
    let arm_inertia = model.inertia((-10f64).to_radians()) - load * 0.46 * 0.46;
    let parameters = vec![
        ("arm.load_mass".to_string(), ParamValue::Real(load)),
        ("arm.arm_inertia".to_string(), ParamValue::Real(arm_inertia)),
        (
            "arm.initial_angle".to_string(),
            ParamValue::Real((-25f64).to_radians()),
        ),
    ];
    let external = FmuDriverOptions {
        parameters: parameters.clone(),
        ..FmuDriverOptions::default()
    };
    let builtin = FmuDriverOptions {
        parameters,
        external_plant: false,
        instance_name: "builtin".into(),
        ..FmuDriverOptions::default()
    };
    let path = archive(FmiVersion::Fmi3);
    let mut tb = Testbed::new(rig, FmuDriver::open(&path, 6, &external).unwrap()).unwrap();
    let mut plant = FmuDriver::open(&path, 6, &builtin).unwrap();
    let (chords, rates) = (vec![0.17; 6], vec![0.0; 6]);
    let mut out = vec![FiberOutput::default(); 6];
    let steps = (seconds / 1e-3) as usize;
    let (mut sum2, mut max_diff) = (0.0, 0.0f64);
    for _ in 0..steps {
        tb.step().unwrap();
        let inputs = DriverInputs {
            time: plant.time(),
            dt: 1e-3,
            joint_angle: 0.0,
            joint_rate: 0.0,
            chords: &chords,
            chord_rates: &rates,
        };
        plant.step(&inputs, &mut out).unwrap();
        let d = tb.rig().arm_angle() - plant.real("arm.angle").unwrap();
        sum2 += d * d;
        max_diff = max_diff.max(d.abs());
    }
    let rms = (sum2 / steps as f64).sqrt();
    eprintln!(
        "rig ({yoke:?} yoke) vs built-in arm over {seconds} s: angle RMS difference {:.3} deg, max {:.3} deg",
        rms.to_degrees(),
        max_diff.to_degrees()
    );
    assert!(rms.to_degrees() < 2.0, "RMS {} deg", rms.to_degrees());
}

/// The FMU reports how it plumbs the fibers: three pairs by default, all six on one valve
/// in SEM mode even when `bundle.*` is left at its defaults (the rig regroups from this).
#[test]
#[ignore = "needs the packaged archives (scripts/build-fmu.sh)"]
fn the_driver_reads_the_fmus_motor_unit_plumbing() {
    let per_unit = |parameters: Vec<(String, ParamValue)>| {
        let options = FmuDriverOptions {
            parameters,
            ..FmuDriverOptions::default()
        };
        FmuDriver::open(&archive(FmiVersion::Fmi3), 6, &options)
            .unwrap()
            .fibers_per_unit()
            .unwrap()
    };
    assert_eq!(per_unit(vec![]), 2);
    assert_eq!(
        per_unit(vec![("recruitment.mode".into(), ParamValue::Integer(0))]),
        6
    );
}

/// Symptom: `setting recruitment.mode: Error`, the FMU's own reason
/// dropped. Cause: no FMI logger was listened to. Fix: the FMU's last logged message
/// (through the `fmi` crate's logger callbacks) is appended to a failed call's status.
#[test]
#[ignore = "needs the packaged archives (scripts/build-fmu.sh)"]
fn a_refused_parameter_says_the_fmu_s_reason() {
    for version in [FmiVersion::Fmi3, FmiVersion::Fmi2] {
        let options = FmuDriverOptions {
            version,
            parameters: vec![("recruitment.mode".into(), ParamValue::Integer(7))],
            ..FmuDriverOptions::default()
        };
        let e = FmuDriver::open(&archive(version), 6, &options)
            .err()
            .expect("mode 7 is refused")
            .to_string();
        assert!(
            e.contains("setting `recruitment.mode`: Error: ") && e.contains("7"),
            "{version:?}: {e}"
        );
        assert!(!e.contains("logged no reason"), "{e}");
    }
}

/// Symptom: a 3-unit rig's plots listed MU4-MU6 and drew a non-existent
/// MU6 at 0 V. Cause: the driver reported every `unit[k]` channel the model description
/// declares (up to 6). Fix: only the motor units the FMU plumbs (the SEM: one).
#[test]
#[ignore = "needs the packaged archives (scripts/build-fmu.sh)"]
fn only_the_bundle_s_motor_units_are_reported() {
    for (mode, units) in [(1, 3), (0, 1)] {
        let options = FmuDriverOptions {
            parameters: vec![("recruitment.mode".into(), ParamValue::Integer(mode))],
            ..FmuDriverOptions::default()
        };
        let d = FmuDriver::open(&archive(FmiVersion::Fmi3), 6, &options).unwrap();
        assert_eq!(d.units(), units);
        let ch = d.channels();
        for k in 1..=6 {
            let name = format!("unit{k}_pressure_Pa");
            assert_eq!(ch.contains(&name), k <= units, "mode {mode}: {ch:?}");
        }
    }
}

/// Symptom: a killed run left its unpacked archive in the temp folder.
/// Fix: the next run removes unpack folders whose lock no process holds.
#[test]
#[ignore = "needs the packaged archives (scripts/build-fmu.sh)"]
fn a_killed_fmu_run_leaves_no_unpacked_archive_after_the_next_run() {
    let dir = std::env::temp_dir().join(format!("hm-killed-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let tmp = dir.join("tmp");
    std::fs::create_dir_all(&tmp).unwrap();
    let scenario = dir.join("lift.toml");
    let shipped = std::fs::read_to_string(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenarios/ch2_lift_4.54kg_vr.toml"),
    )
    .unwrap();
    let line = shipped.lines().find(|l| l.starts_with("archive")).unwrap();
    let arch = archive(FmiVersion::Fmi3);
    std::fs::write(
        &scenario,
        shipped.replace(line, &format!("archive = {:?}", arch.display().to_string())),
    )
    .unwrap();
    let run = || {
        let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_hydromuscle-testbed"));
        c.arg("run")
            .arg(&scenario)
            .args(["--no-plots", "--out"])
            .arg(dir.join("runs"))
            .env("TMPDIR", &tmp)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null());
        c
    };
    let mut child = run().spawn().unwrap();
    let start = std::time::Instant::now();
    while !dir
        .join("runs/.ch2_lift_4.54kg_vr.staging/frames.csv")
        .exists()
    {
        assert!(start.elapsed().as_secs() < 120, "the run never started");
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    child.kill().unwrap(); // SIGKILL: no handler runs
    child.wait().unwrap();
    // (the renderer's private XDG_RUNTIME_DIR folder is there too: not an archive)
    let left = |p: &std::path::Path| {
        std::fs::read_dir(p)
            .unwrap()
            .filter(|e| {
                e.as_ref()
                    .unwrap()
                    .file_name()
                    .to_string_lossy()
                    .starts_with(hydromuscle_testbed::fmu::archive::UNPACK_PREFIX)
            })
            .count()
    };
    assert!(left(&tmp) >= 1, "the killed run left its unpack folder");
    // the next run (to its end) cleans it and its own
    assert!(run().status().unwrap().success());
    assert_eq!(
        left(&tmp),
        0,
        "unpack folders left in {}: {:?}",
        tmp.display(),
        std::fs::read_dir(&tmp)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect::<Vec<_>>()
    );
    let summary =
        std::fs::read_to_string(dir.join("runs/ch2_lift_4.54kg_vr/summary.json")).unwrap();
    assert!(summary.contains("\"status\": \"complete\""));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A rig lifting `load` kg, driven by its own instance of the FMI 3 archive.
fn lift_testbed(load: f64) -> Testbed<FmuDriver> {
    let rig = Rig::thesis(RigOptions {
        load_mass: Some(load),
        ..RigOptions::default()
    })
    .unwrap();
    let options = FmuDriverOptions {
        parameters: vec![("arm.load_mass".into(), ParamValue::Real(load))],
        ..FmuDriverOptions::default()
    };
    let driver = FmuDriver::open(&archive(FmiVersion::Fmi3), rig.fiber_count(), &options).unwrap();
    Testbed::new(rig, driver).unwrap()
}

/// Angle and every fiber's tension after each step.
type Trace = Vec<(f64, Vec<f64>)>;

fn record(tb: &Testbed<FmuDriver>, trace: &mut Trace) {
    let tensions = tb.outputs().iter().map(|o| o.tension).collect();
    trace.push((tb.rig().arm_angle(), tensions));
}

#[test]
#[ignore = "needs the packaged archives (scripts/build-fmu.sh)"]
fn several_fmu_instances_in_one_process_stay_independent() {
    // two instances of one archive with different loads, stepped in turn, as the bundles
    // of one rig would be, against each run alone: the same values to the bit
    let (loads, steps) = ([4.54, 2.27], 1500);
    let alone: Vec<Trace> = loads
        .iter()
        .map(|&m| {
            let mut tb = lift_testbed(m);
            let mut trace = Vec::new();
            for _ in 0..steps {
                tb.step().unwrap();
                record(&tb, &mut trace);
            }
            trace
        })
        .collect();
    let mut pair: Vec<Testbed<FmuDriver>> = loads.iter().map(|&m| lift_testbed(m)).collect();
    let mut together: Vec<Trace> = vec![Vec::new(), Vec::new()];
    for _ in 0..steps {
        for (tb, trace) in pair.iter_mut().zip(&mut together) {
            tb.step().unwrap();
            record(tb, trace);
        }
    }
    assert_ne!(
        alone[0], alone[1],
        "the two loads must give two different runs"
    );
    for (k, (a, t)) in alone.iter().zip(&together).enumerate() {
        let first = a.iter().zip(t).position(|(x, y)| x != y);
        assert_eq!(
            first, None,
            "instance {k} differs from its run alone at step {first:?}"
        );
    }
}

/// The bundle tension's peaks at an upshift are a recruited unit turning taut (what the
/// run plots mark and testbed/README.md explains): in the 4.54 kg lift the peak within
/// 50 ms of the second unit's fibers reaching their chord is about twice the holding
/// tension, and that unit's pressure is then near the rail's (the oil's stiffness).
#[test]
#[ignore = "needs build/fmu (scripts/build-fmu.sh)"]
fn an_upshift_s_tension_peak_is_the_recruited_unit_turning_taut() {
    use hydromuscle_testbed::run::timeseries::{TimeSeries, columns};
    use hydromuscle_testbed::scenario::{DriverSpec, Scenario};
    let file =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenarios/ch2_lift_4.54kg_vr.toml");
    let mut s = Scenario::from_file(&file).unwrap();
    (s.duration, s.measure_from, s.no_plots) = (6.0, 4.0, true);
    if let DriverSpec::Fmu { archive: a, .. } = &mut s.driver {
        *a = archive(FmiVersion::Fmi3);
    }
    let out = tempfile::tempdir().unwrap();
    let summary = s.run(out.path()).unwrap();
    let ts = TimeSeries::read(&out.path().join(&s.name).join("timeseries.csv")).unwrap();
    let col = |n: &str| ts.column(n).unwrap();
    let (t, slack, bundle) = (
        col(columns::TIME),
        col(&columns::fiber_slack(3)),
        col(columns::BUNDLE_TENSION),
    );
    let (unit2, rail) = (
        col(&columns::unit_pressure(2)),
        col(columns::SUPPLY_PRESSURE),
    );
    let taut = (1..t.len())
        .find(|&i| t[i] > 1.0 && slack[i - 1] > 0.5 && slack[i] < 0.5)
        .expect("the second unit turns taut at the first upshift");
    let end = t.partition_point(|x| *x <= t[taut] + 0.05);
    let peak = (taut..end)
        .max_by(|&a, &b| bundle[a].total_cmp(&bundle[b]))
        .unwrap();
    let ratio = bundle[peak] / summary.static_tension;
    assert!(
        (1.7..2.4).contains(&ratio),
        "peak {} N = {ratio:.2} x holding",
        bundle[peak]
    );
    assert!(
        unit2[peak] > 0.9 * rail[peak],
        "unit 2 at {} Pa, rail {} Pa",
        unit2[peak],
        rail[peak]
    );
    assert!(
        t[peak] - t[taut] < 0.03,
        "peak {} s after turning taut",
        t[peak] - t[taut]
    );
}
