//! Regression tests: the arm's stops hold and the unit lines' relief valves bound the
//! pressure.
//!
//! Symptom: the built-in arm's stops were overrun by about 15 deg at a 50 MPa supply;
//! unit pressures reached 31 bar on the 8.27 bar rail in the default experiment.
//! Cause: the stops were a 2e4 N m/rad spring (the stiffest the arm's explicit 0.25 ms
//! substeps allowed); with the simulated (stiff) gains the controller catches the arm
//! falling at 1.3 rad/s on a closed valve, and the unit's oil column stops the 4.54 kg
//! load (about 1 J) by compressing to 31 bar; nothing on the rig's model limited it.
//! Fix: stiff contact stops (1e6 N m/rad, damping ratio about 0.5, contact substeps only
//! while on a stop), and a relief valve in each unit line that a user turns on with
//! `valve.relief_pressure` (estimate 150 psi, 10 L/min per bar of override; off by
//! default: the thesis names none, and turning it on changes the simulated tuning the
//! gain presets store). With the hardware gain set the relief never opens in any shipped
//! scenario, so it changes none of their results.

mod common;

use hydromuscle_fmu::bundle::HydraulicMuscleBundle;
use hydromuscle_fmu::simulate;

/// The estimated cracking pressure, 150 psi, Pa.
const RELIEF: f64 = 150.0 * 6894.757293168361;

fn max_of(run: &simulate::Series, name: &str) -> f64 {
    run.column(name)
        .unwrap()
        .into_iter()
        .fold(f64::MIN, f64::max)
}

/// The default experiment as it was when the symptom was seen: the simulated (stiff)
/// gains (`controller.gain_set` = 0) with the model's earlier control limits
/// (`ControlOptions::limited`). The FMU's default is the hardware gain set with the
/// thesis's options, under which nothing opens (the test below).
const SYMPTOM_CONFIGURATION: [(&str, f64); 4] = [
    ("controller.gain_set", 0.0),
    ("controller.anti_windup", 1.0),
    ("controller.pressure_saturation_hold", 1.0),
    ("controller.limit_pressure_reference", 1.0),
];

#[test]
fn a_relief_valve_in_each_unit_line_bounds_the_default_experiments_pressures() {
    let relieved = simulate::run::<HydraulicMuscleBundle>(
        16.0,
        1e-3,
        1,
        &[
            &[("valve.relief_pressure", RELIEF)][..],
            &SYMPTOM_CONFIGURATION,
        ]
        .concat(),
    )
    .unwrap();
    assert!(
        max_of(&relieved, "energy.unit_relief_loss") > 0.0,
        "it opens"
    );
    // Without relief valves (the default) the same run drives a caught unit far above
    // the rail (about 31 bar before the hardware gain set became the default), and none is booked.
    let bare =
        simulate::run::<HydraulicMuscleBundle>(16.0, 1e-3, 1, &SYMPTOM_CONFIGURATION).unwrap();
    assert_eq!(max_of(&bare, "energy.unit_relief_loss"), 0.0);
    for u in 1..=3 {
        let name = format!("unit[{u}].pressure");
        let (p, p_bare) = (max_of(&relieved, &name), max_of(&bare, &name));
        eprintln!(
            "unit {u}: peak {:.2} bar with the relief valve, {:.2} bar without",
            p / 1e5,
            p_bare / 1e5
        );
        // The override is cracking plus the flow the caught arm drives over the relief's
        // estimated gain (10 L/min per bar), so its size scales with the arm's calibrated
        // weight and the estimated gain, not with anything the thesis states; what the
        // valve must do is take away at least half of the pressure rise above cracking
        // the bare unit line sees.
        if p_bare > RELIEF {
            assert!(
                p - RELIEF < 0.5 * (p_bare - RELIEF),
                "unit {u}: {:.2} vs {:.2} bar",
                p / 1e5,
                p_bare / 1e5
            );
        }
    }
    assert!(max_of(&bare, "unit[1].pressure") > 2.0 * RELIEF);
}

/// Every shipped scenario that drives the FMU (`scenarios/*.toml`, `[driver] kind =
/// "fmu"`), its parameters and duration on the FMU's built-in arm (which tracks the
/// rapier rig within 2 deg RMS, `testbed/tests/fmu_end_to_end.rs`) with the relief valves
/// at 150 psi: no unit reaches the cracking pressure, nothing flows over them.
#[test]
fn the_relief_never_opens_in_the_shipped_scenarios() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios");
    let mut runs = 0;
    let mut paths: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    paths.sort();
    for path in paths {
        let text = std::fs::read_to_string(&path).unwrap();
        let s: toml::Table = toml::from_str(&text).unwrap();
        let driver = s["driver"].as_table().unwrap();
        if driver["kind"].as_str() != Some("fmu") {
            continue;
        }
        let mut params: Vec<(String, f64)> = driver
            .get("parameters")
            .and_then(|p| p.as_table())
            .map(|t| {
                t.iter()
                    .map(|(k, v)| {
                        let x = v
                            .as_float()
                            .or_else(|| v.as_integer().map(|i| i as f64))
                            .or_else(|| v.as_bool().map(|b| b as u8 as f64))
                            .unwrap_or_else(|| panic!("{}: {k} = {v}", path.display()));
                        (k.clone(), x)
                    })
                    .collect()
            })
            .unwrap_or_default();
        // the scenario's load and start pose, which the testbed sets as the FMU's
        // arm.load_mass and arm.initial_angle (testbed/README.md)
        let number = |k: &str| {
            s.get(k)
                .and_then(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)))
        };
        if let Some(m) = number("load_mass") {
            params.push(("arm.load_mass".into(), m));
        }
        if let Some(a) = number("initial_angle_deg") {
            params.push(("arm.initial_angle".into(), a.to_radians()));
        }
        params.push(("valve.relief_pressure".into(), RELIEF));
        let params: Vec<(&str, f64)> = params.iter().map(|(k, v)| (k.as_str(), *v)).collect();
        let duration = s["duration"]
            .as_float()
            .or_else(|| s["duration"].as_integer().map(|i| i as f64))
            .unwrap();
        let run = simulate::run::<HydraulicMuscleBundle>(duration, 1e-3, 10, &params)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let peak = (1..=6)
            .map(|u| max_of(&run, &format!("unit[{u}].pressure")))
            .fold(f64::MIN, f64::max);
        let name = path.file_name().unwrap().to_string_lossy();
        eprintln!("{name}: peak unit pressure {:.2} bar", peak / 1e5);
        if params.contains(&("controller.mode", 4.0)) {
            // Beyond the thesis: the MPC drives a unit above the 150 psi
            // estimate (11.7 bar at 6.80 kg), so its results would change with a relief
            // valve in the unit lines; it is the one shipped scenario that does.
            assert!(peak > RELIEF, "{name}: {:.2} bar", peak / 1e5);
            continue;
        }
        assert!(peak < RELIEF, "{name}: {:.2} bar", peak / 1e5);
        assert_eq!(max_of(&run, "energy.unit_relief_loss"), 0.0, "{name}");
        runs += 1;
    }
    assert!(runs >= 30, "{runs} FMU scenarios");
}

#[test]
fn the_stops_hold_the_arm_at_a_50_mpa_supply() {
    let run =
        simulate::run::<HydraulicMuscleBundle>(10.0, 1e-3, 1, &[("supply.pressure", 5e7)]).unwrap();
    let angle = run.column("arm.angle").unwrap();
    let (hi, lo) = (
        angle.iter().cloned().fold(f64::MIN, f64::max).to_degrees(),
        angle.iter().cloned().fold(f64::MAX, f64::min).to_degrees(),
    );
    // Stops at 30 deg and theta0 = -40 deg; the arm is thrown against both at up to
    // 10 rad/s: a steel stop yields by its impact deflection sqrt(I w^2 / k) (< 1 deg).
    assert!(hi > 29.0 && hi < 31.0, "upper {hi} deg");
    assert!(lo > -41.0, "lower {lo} deg");
}
