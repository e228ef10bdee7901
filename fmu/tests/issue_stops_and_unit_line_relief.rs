//! Regression tests for issue 12, item 7.
//!
//! Symptom: the built-in arm's stops were overrun by about 15 deg at a 50 MPa supply;
//! unit pressures reached 31 bar on the 8.27 bar rail in the default experiment.
//! Cause: the stops were a 2e4 N m/rad spring (the stiffest the arm's explicit 0.25 ms
//! substeps allowed); with the simulated (stiff) gains the controller catches the arm
//! falling at 1.3 rad/s on a closed valve, and the unit's oil column stops the 4.54 kg
//! load (about 1 J) by compressing to 31 bar; nothing on the rig's model limited it.
//! Fix: stiff contact stops (1e6 N m/rad, damping ratio about 0.5, contact substeps only
//! while on a stop) and a relief valve in each unit line (cracking at 150 psi, 10 L/min
//! per bar of override; `valve.relief_pressure`, 0 = none). With the hardware gain set
//! (the shipped scenarios') the relief never opens.

mod common;

use hydromuscle_fmu::bundle::HydraulicMuscleBundle;
use hydromuscle_fmu::simulate;

fn max_of(run: &simulate::Series, name: &str) -> f64 {
    run.column(name)
        .unwrap()
        .into_iter()
        .fold(f64::MIN, f64::max)
}

#[test]
fn unit_pressures_stay_below_the_relief_setting_in_the_default_experiment() {
    let run = simulate::run::<HydraulicMuscleBundle>(16.0, 1e-3, 1, &[]).unwrap();
    let relief = 150.0 * 6894.757293168361;
    for u in 1..=3 {
        let p = max_of(&run, &format!("unit[{u}].pressure"));
        // The override at the flow a caught arm drives: a few percent above cracking.
        assert!(p < 1.05 * relief, "unit {u}: {:.2} bar", p / 1e5);
    }
    // Without the relief valves the same run reaches about 31 bar.
    let bare =
        simulate::run::<HydraulicMuscleBundle>(8.0, 1e-3, 1, &[("valve.relief_pressure", 0.0)])
            .unwrap();
    assert!(max_of(&bare, "unit[1].pressure") > 2.0 * relief);
}

#[test]
fn the_stops_hold_the_arm_at_a_50_mpa_supply() {
    let run = simulate::run::<HydraulicMuscleBundle>(
        10.0,
        1e-3,
        1,
        &[("supply.pressure", 5e7), ("valve.relief_pressure", 0.0)],
    )
    .unwrap();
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
