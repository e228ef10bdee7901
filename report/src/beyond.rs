//! Beyond the thesis (its Conclusions' future directions): more motor units, and the
//! load-sensing supply, each as a run or a model study that shows its effect.

use crate::chapter2::LOADS;
use crate::error::Result;
use crate::runs::{Run, find};
use crate::section::Section;
use hydromuscle_models::calibration::silicone_bundle_force;
use hydromuscle_models::operating_efficiency::average_operating_efficiency;
use hydromuscle_models::recruitment_efficiency::{Actuation, RecruitmentStudy};
use hydromuscle_models::recruitment_statics::{RecruitmentLevelStatics, RigLever};
use hydromuscle_models::units::{deg, psi};
use hydromuscle_testbed::plot::{Figure, Legend, Panel, Series};
use hydromuscle_testbed::scenario::{DriverSpec, Scenario};
use std::path::Path;

/// FMU value of `supply.model` for the load-sensing pump.
pub const LOAD_SENSING: i64 = 3;

/// The lift scenario `base` with the load-sensing supply, renamed `<base>_ls`.
pub fn load_sensing_variant(base: &Scenario) -> Scenario {
    let mut s = base.clone();
    s.name = format!("{}_ls", base.name);
    s.description = format!("{} with the load-sensing supply", base.description);
    if let DriverSpec::Fmu { parameters, .. } = &mut s.driver {
        parameters.insert("supply.model".into(), toml::Value::Integer(LOAD_SENSING));
    }
    s
}

/// Builds the section from the model study and the `_ls` runs.
pub fn beyond(figures: &Path, runs: &[Run]) -> Result<Section> {
    let mut s = Section::new(
        "Beyond the thesis",
        "The thesis's future directions (Conclusions): more motor units, pre-filling the next \
         unit before an upshift, and a supply that follows the load.",
    );

    // more motor units: Eq 2.6 to n = 10, and the quasi-static arm lifts with the six
    // fibers split into 1, 2, 3 or 6 motor units
    let eq: Vec<(f64, f64)> = (1..=10)
        .map(|n| Ok((n as f64, 100.0 * average_operating_efficiency(n)?)))
        .collect::<Result<_>>()?;
    let (g, f) = silicone_bundle_force()?;
    let lever = RigLever::thesis_arm();
    let mut split = Vec::new();
    for n in [1usize, 2, 3, 6] {
        let st = RecruitmentLevelStatics::new(g, f.clone(), 6 / n)?;
        let study = RecruitmentStudy::new(st, n, psi(120.0), 0.9)?;
        let (mut sum, mut k) = (0.0, 0);
        for (_, m) in LOADS {
            if let Some(v) = study.arm_lift(
                &lever,
                m,
                deg(-25.0),
                deg(5.0),
                Actuation::VariableRecruitment,
            )? {
                sum += v.efficiency;
                k += 1;
            }
        }
        if k > 0 {
            split.push((n as f64, 100.0 * sum / k as f64));
        }
    }
    Figure::new(
        "More motor units: Eq 2.6 and quasi-static arm lifts",
        "motor units n",
    )
    .panel(
        Panel::new("efficiency (%)")
            .series(Series::line(
                "Eq 2.6 average operating efficiency",
                eq.clone(),
            ))
            .series(Series::points(
                "arm lifts, 6 fibers in n units (model)",
                split.clone(),
            ))
            .legend(Legend::LowerRight),
    )
    .save_png(&figures.join("beyond_motor_units.png"))?;
    let split_text = split
        .iter()
        .map(|(n, e)| format!("n = {n:.0}: {e:.0} %"))
        .collect::<Vec<_>>()
        .join(", ");
    s.figure(
        "beyond_motor_units.png",
        "More motor units: Eq 2.6 for n = 1..10 and the quasi-static arm lifts",
        format!(
            "Eq 2.6 rises from 50 % (n = 1) to {:.1} % (n = 10) with diminishing returns. \
             Splitting the rig's six fibers into more, smaller motor units raises the \
             quasi-static lift efficiency averaged over the five loads ({split_text}): finer \
             levels let the bundle run nearer the supply pressure. This is a model study \
             (the rig has six fibers); more units also mean more valves and, at each upshift, \
             a buckled unit to fill.",
            eq.last().map_or(f64::NAN, |x| x.1)
        ),
    );

    // load-sensing supply, through the testbed
    let mut pts = [Vec::new(), Vec::new(), Vec::new(), Vec::new()];
    let mut lines = Vec::new();
    let mut gain = [0.0f64; 2];
    for (l, m) in LOADS {
        let mut row = format!("{l} kg:");
        for (k, kind) in ["sem", "vr"].iter().enumerate() {
            let fixed = find(runs, &format!("ch2_lift_{l}kg_{kind}"))?;
            let Ok(ls) = find(runs, &format!("ch2_lift_{l}kg_{kind}_ls")) else {
                continue;
            };
            let (a, b) = (
                fixed.summary.efficiency.unwrap_or(0.0),
                ls.summary.efficiency.unwrap_or(0.0),
            );
            gain[k] += 100.0 * (b - a) / LOADS.len() as f64;
            pts[2 * k].push((m, 100.0 * a));
            pts[2 * k + 1].push((m, 100.0 * b));
            row.push_str(&format!(
                " {} {:.0} % -> {:.0} % (RMS error {:.2} -> {:.2} deg)",
                kind.to_uppercase(),
                100.0 * a,
                100.0 * b,
                fixed.summary.rms_tracking_error_deg.unwrap_or(f64::NAN),
                ls.summary.rms_tracking_error_deg.unwrap_or(f64::NAN)
            ));
        }
        lines.push(row);
    }
    if !pts[1].is_empty() {
        let [a, b, c, d] = pts;
        Figure::new("Load-sensing supply: lift efficiency vs load", "load (kg)")
            .panel(
                Panel::new("efficiency (%)")
                    .series(Series::points("SEM, fixed 827 kPa", a).color(0))
                    .series(Series::dashed("SEM, load-sensing", b).color(0))
                    .series(Series::points("VR, fixed 827 kPa", c).color(1))
                    .series(Series::dashed("VR, load-sensing", d).color(1))
                    .legend(Legend::LowerRight),
            )
            .save_png(&figures.join("beyond_load_sensing.png"))?;
        s.figure(
            "beyond_load_sensing.png",
            "Load-sensing supply (FMU `supply.model` = 3) against the fixed 827 kPa rail, testbed lifts",
            format!(
                "{}. The pump holds the rail a margin above the highest unit pressure, so \
                 the throttling loss P_S - P_u that variable recruitment attacks shrinks for \
                 both schemes: on average over the loads SEM gains {:+.0} points and VR \
                 {:+.0} points. With the rail following the load, the pressure margin left \
                 for the valves is smaller, which shows in the tracking error.",
                lines.join("; "),
                gain[0],
                gain[1]
            ),
        );
    }
    s.intro.push_str(
        " Pre-filling the next motor unit before an upshift needs a recruitment-state-machine \
         option the models crate does not have on this branch (helper B's branch \
         b-recruitment adds it); it is not run here.",
    );
    Ok(s)
}
