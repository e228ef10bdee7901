//! Chapter 2: the variable-recruitment bundle. Eq 2.6 and the quasi-static study with the
//! models crate (Fig 2.4, 2.5, 2.10, the model curve of Fig 2.16); the arm lifts of sec
//! 2.6.1 through the testbed's `ch2_lift_*` scenarios (Fig 2.15, 2.16, Table 2.2).

use crate::error::Result;
use crate::runs::{Run, find};
use crate::section::{Claim, Section, yes_no};
use hydromuscle_models::physics::calibration::silicone_bundle_force;
use hydromuscle_models::physics::force::ForceBranch;
use hydromuscle_models::rig::recruitment_statics::{RecruitmentLevelStatics, RigLever};
use hydromuscle_models::studies::operating_efficiency::average_operating_efficiency;
use hydromuscle_models::studies::recruitment_efficiency::{Actuation, RecruitmentStudy};
use hydromuscle_models::units::{deg, psi};
use hydromuscle_testbed::view::palette;
use hydromuscle_testbed::view::plot::{Figure, Legend, Panel, Series};
use std::path::Path;

pub use crate::chapter2_rows::{LOADS, TABLE_2_2};

/// Scenario names of the lifts.
pub fn lift_scenarios() -> Vec<String> {
    LOADS
        .iter()
        .flat_map(|(l, _)| [format!("ch2_lift_{l}kg_sem"), format!("ch2_lift_{l}kg_vr")])
        .collect()
}

/// The qualitative claims of chapter 2 the tests assert.
#[derive(Clone, Debug, PartialEq)]
pub struct Chapter2Claims {
    /// (load kg, SEM efficiency, VR efficiency) of each lift run; `None` where the run
    /// reports no efficiency.
    pub lifts: Vec<(f64, Option<f64>, Option<f64>)>,
}

impl Chapter2Claims {
    /// Sec 2.7: the variable-recruitment average efficiency over the five loads exceeds
    /// the SEM's ("increase actuation efficiency from 39% to 57%"); a load without both
    /// efficiencies fails it.
    pub fn vr_average_above_sem(&self) -> bool {
        let avg = |k: usize| mean(self.lifts.iter().map(|x| [x.1, x.2][k]));
        matches!((avg(0), avg(1)), (Some(s), Some(v)) if v > s)
    }

    /// Sec 2.6.2: at the loads Table 2.2 runs in RL1 and RL2 only (0, 2.27, 4.54 kg)
    /// variable recruitment is at least as efficient as the SEM (3x in RL1, 1.5x in RL2;
    /// in RL3 "we would expect the efficiencies to be the same", so the heavier loads
    /// claim nothing). A load without both efficiencies fails it.
    pub fn vr_at_least_sem_in_rl1_rl2(&self) -> bool {
        let light: Vec<_> = self.lifts.iter().filter(|(m, _, _)| *m < 5.0).collect();
        !light.is_empty()
            && light
                .iter()
                .all(|(_, s, v)| matches!((s, v), (Some(s), Some(v)) if v >= s))
    }

    /// The claims as report rows of the claims table.
    pub fn claims(&self) -> Vec<Claim> {
        vec![
            Claim::new(
                "claim.ch2.vr_average_above_sem",
                "VR's average lift efficiency is above the SEM's (sec 2.7)",
                self.vr_average_above_sem(),
            ),
            Claim::new(
                "claim.ch2.vr_at_least_sem_rl1_rl2",
                "VR at least as efficient as the SEM at 0, 2.27 and 4.54 kg, the loads \
                 Table 2.2 runs in RL1-RL2 only (sec 2.6.2)",
                self.vr_at_least_sem_in_rl1_rl2(),
            ),
        ]
    }
}

/// The lift's efficiency (Eq 2.16 over the measured cycles); `None` when the run
/// reports none (never zero: a missing value counts as outside).
fn efficiency(r: &Run) -> Option<f64> {
    r.summary.efficiency
}

/// Mean of `v`, `None` when any is missing or `v` is empty.
fn mean(v: impl IntoIterator<Item = Option<f64>>) -> Option<f64> {
    let v: Option<Vec<f64>> = v.into_iter().collect();
    v.filter(|v| !v.is_empty())
        .map(|v| v.iter().sum::<f64>() / v.len() as f64)
}

/// "12.3 %" or "-" for a missing fraction.
fn pct_text(v: Option<f64>) -> String {
    v.map_or("-".into(), |v| format!("{:.0} %", 100.0 * v))
}

/// A load, kg, and two efficiencies at it (which two, in which order, each use says).
type LoadEfficiencies = (f64, Option<f64>, Option<f64>);

/// A load, kg, and one efficiency at it (`None`: no level lifts it).
type LoadEfficiency = (f64, Option<f64>);

/// Runs chapter 2's models and reads the lift runs; writes figures into `figures`.
pub fn chapter2(figures: &Path, runs: &[Run]) -> Result<(Section, Chapter2Claims)> {
    let mut s = Section::new(
        "Chapter 2: variable recruitment",
        "Eq 2.6 and the quasi-static recruitment study use the models crate \
         (`operating_efficiency`, `RecruitmentStudy` on the calibrated silicone bundle fiber). \
         The arm lifts are the testbed scenarios `ch2_lift_<load>kg_{sem,vr}`: the rapier rig \
         co-simulating the `HydraulicMuscleBundle` FMU, 1/4 Hz sine -25..+5 deg, 827 kPa, \
         two warm-up cycles then the measured cycles (run folders under `runs/`). Not covered \
         here: the measured scatter of Fig 2.8 and 2.9 (the fits of the semi-empirical \
         model are the calibration, tested in `models/tests/thesis_ch2_bundle_statics.rs`).",
    );

    fig2_4(&mut s, figures)?;
    let (g, f) = silicone_bundle_force()?;
    let st = RecruitmentLevelStatics::new(g, f, 2)?;
    fig2_5(&mut s, figures, &st)?;
    fig2_7(&mut s, figures, &st)?;
    // Fig 2.10 and the model curve of Fig 2.16
    let (p_s, lever) = (psi(120.0), RigLever::thesis_arm()?);
    fig2_10(&mut s, figures, &st, p_s)?;
    let (model, refill_model) = model_lifts(st, p_s, &lever)?;
    let LiftRuns { lifts, levels } = lift_runs(runs)?;
    figure_2_16(figures, &lifts, &model, &refill_model)?;
    let claims = Chapter2Claims { lifts };
    s.figure(
        "fig2_16_efficiency.png",
        "Fig 2.16: efficiency vs load, SEM and variable recruitment",
        prose_2_16(&claims, &model, &refill_model),
    );
    fig2_15(&mut s, runs)?;

    let sem454 = find(runs, "ch2_lift_4.54kg_sem")?;
    let sem_lag = sem454
        .summary
        .sine_response
        .as_ref()
        .map(|x| x.phase_lag_deg);
    s.rows = crate::chapter2_rows::rows(&crate::chapter2_rows::Chapter2Numbers {
        lifts: &claims.lifts,
        model: &model,
        refill_model: &refill_model,
        levels: &levels,
        sem_lag_4_54: sem_lag,
    })?;
    Ok((s, claims))
}

/// Fig 2.4: Eq 2.6 vs n, and its paragraph.
fn fig2_4(s: &mut Section, figures: &Path) -> Result<()> {
    let eq26: Vec<(f64, f64)> = (1..=44)
        .map(|n| Ok((n as f64, 100.0 * average_operating_efficiency(n)?)))
        .collect::<Result<_>>()?;
    Figure::new(
        "Fig 2.4: average operating efficiency (Eq 2.6) vs recruitment levels",
        "number of recruitment levels n",
    )
    .panel(
        Panel::new("efficiency (%)")
            .series(Series::line("Eq 2.6", eq26.clone()))
            .series(Series::points(
                "n = 1, 3, 44",
                eq26.iter()
                    .copied()
                    .filter(|(n, _)| [1.0, 3.0, 44.0].contains(n)),
            )),
    )
    .save_png(&figures.join("fig2_4_eq26.png"))?;
    s.figure(
        "fig2_4_eq26.png",
        "Fig 2.4: Eq 2.6 vs number of recruitment levels",
        "Eq 2.6 is closed-form; the model reproduces the thesis's 50 % for one level, 69.4 % \
         for three and the 44 levels needed for 95 % exactly (rows below).",
    );
    Ok(())
}

/// Fig 2.5: force-strain of each level at 965 kPa, and its paragraph.
fn fig2_5(s: &mut Section, figures: &Path, st: &RecruitmentLevelStatics) -> Result<()> {
    let p965 = psi(140.0); // 965 kPa
    let top = st.free_strain(p965);
    let mut fs = Panel::new("bundle tension (N)");
    for level in 1..=3 {
        fs = fs.series(Series::line(
            format!("RL{level}"),
            (0..=50).map(|k| {
                let e = top * k as f64 / 50.0;
                (
                    100.0 * e,
                    st.tension(level, p965, e, ForceBranch::Contraction),
                )
            }),
        ));
    }
    Figure::new(
        "Fig 2.5: force-strain of recruitment levels 1-3 at 965 kPa",
        "strain (%)",
    )
    .panel(fs)
    .save_png(&figures.join("fig2_5_levels.png"))?;
    s.figure(
        "fig2_5_levels.png",
        "Fig 2.5: force-strain of each recruitment level at 965 kPa (contraction branch)",
        format!(
            "Every level reaches zero tension at the same free strain ({:.1} %), and the \
             blocked force scales with the number of active motor units, as in Fig 2.5: a \
             level adds parallel fibers, it does not change the strain range.",
            100.0 * top
        ),
    );
    Ok(())
}

/// Fig 2.7: each level at the pressure the ideal model says gives RL1's force, and its
/// paragraph.
fn fig2_7(s: &mut Section, figures: &Path, st: &RecruitmentLevelStatics) -> Result<()> {
    let mut eqp = Vec::new();
    let mut fig27 = Figure::new(
        "Fig 2.7: force-strain of each level at the ideal 'equivalent' pressures P/i",
        "strain (%)",
    );
    for p1 in [psi(140.0), psi(70.0)] {
        let mut panel = Panel::new(format!("tension (N), RL1 at {:.0} kPa", p1 / 1e3));
        let mut blocked = Vec::new();
        let mut free = Vec::new();
        for level in 1..=3 {
            let p = p1 / level as f64;
            let e_free = st.free_strain(p);
            blocked.push(st.tension(level, p, 0.0, ForceBranch::Contraction));
            free.push(e_free);
            panel = panel.series(Series::line(
                format!("RL{level} at {:.0} kPa", p / 1e3),
                (0..=50).map(|k| {
                    let e = e_free * k as f64 / 50.0;
                    (100.0 * e, st.tension(level, p, e, ForceBranch::Contraction))
                }),
            ));
        }
        eqp.push((p1, blocked, free));
        fig27 = fig27.panel(panel);
    }
    fig27.save_png(&figures.join("fig2_7_equivalent.png"))?;
    let eq_text = eqp
        .iter()
        .map(|(p1, b, e)| {
            format!(
                "RL1 at {:.0} kPa: blocked force RL2/RL1 {:.2}, RL3/RL1 {:.2}; free strain \
                 {:.1} / {:.1} / {:.1} %",
                p1 / 1e3,
                b[1] / b[0],
                b[2] / b[0],
                100.0 * e[0],
                100.0 * e[1],
                100.0 * e[2]
            )
        })
        .collect::<Vec<_>>()
        .join("; ");
    s.figure(
        "fig2_7_equivalent.png",
        "Fig 2.7: each recruitment level at the pressure the ideal model predicts for equal force (RL i at P/i)",
        format!(
            "The two cases use RL1 at 965 kPa and at 483 kPa (pressures of Fig 2.5 and \
             Fig 2.8; the text of the thesis does not give Fig 2.7's). {eq_text}. As the \
             thesis observes, the ideal proportionality holds at the blocked force (ratios above) \
             and fails near free strain: the higher levels run at lower pressure, where the \
             bladder's activation pressure and the nonlinear strain dependence (Eq 2.15) \
             cut the free strain. The semi-empirical model is the calibrated one, so this \
             reproduces the thesis's explanation rather than its measured scatter."
        ),
    );
    Ok(())
}

/// Fig 2.10 (a): the quasi-static vertical lift vs load at `p_s`, and its paragraph.
fn fig2_10(s: &mut Section, figures: &Path, st: &RecruitmentLevelStatics, p_s: f64) -> Result<()> {
    let study = RecruitmentStudy::new(st.clone(), 3, p_s, 1.0)?;
    let (mut v_pts, mut s_pts) = (Vec::new(), Vec::new());
    for m in (0..=48).map(|k| 4.25 * k as f64) {
        if let (Some(v), Some(x)) = (
            study.vertical_lift(m, 0.0, 0.05, Actuation::VariableRecruitment)?,
            study.vertical_lift(m, 0.0, 0.05, Actuation::SingleEquivalentMuscle)?,
        ) {
            v_pts.push((m, 100.0 * v.efficiency));
            s_pts.push((m, 100.0 * x.efficiency));
        }
    }
    Figure::new(
        "Fig 2.10 (a): quasi-static lift 0 -> 5 % strain at 827 kPa",
        "load (kg)",
    )
    .panel(
        Panel::new("efficiency (%)")
            .series(Series::line("variable recruitment", v_pts).rgb(palette::VR))
            .series(Series::dashed("SEM", s_pts).rgb(palette::SEM)),
    )
    .save_png(&figures.join("fig2_10_study.png"))?;
    s.figure(
        "fig2_10_study.png",
        "Fig 2.10 (a): quasi-static efficiency of a vertical lift vs load",
        "The sawtooth of the path of highest efficiency appears where a level's force \
         capacity runs out and the next one is recruited; SEM rises monotonically and meets \
         variable recruitment only where all three units are needed.",
    );
    Ok(())
}

/// The thesis's model of Fig 2.16 (Eq 2.21 + 2.18) per load of [`LOADS`]: (load kg,
/// VR, SEM efficiency), `None` where no level lifts the load.
fn model_lifts(
    st: RecruitmentLevelStatics,
    p_s: f64,
    lever: &RigLever,
) -> Result<(Vec<LoadEfficiencies>, Vec<LoadEfficiency>)> {
    let arm = RecruitmentStudy::new(st, 3, p_s, 0.9)?;
    let (lo, hi) = (deg(-25.0), deg(5.0));
    let mut model = Vec::new();
    let mut refill = Vec::new();
    for (_, m) in LOADS {
        let v = arm.arm_lift(lever, m, lo, hi, Actuation::VariableRecruitment)?;
        let x = arm.arm_lift(lever, m, lo, hi, Actuation::SingleEquivalentMuscle)?;
        model.push((m, v.map(|v| v.efficiency), x.map(|x| x.efficiency)));
        let r = arm.arm_cycle_with_refill(lever, m, lo, hi)?;
        refill.push((m, r.map(|r| r.efficiency)));
    }
    Ok((model, refill))
}

/// The testbed lifts per load of [`LOADS`].
struct LiftRuns {
    /// (load kg, SEM, VR efficiency).
    lifts: Vec<LoadEfficiencies>,
    /// The VR run's share of the cycle per level (index = level).
    levels: Vec<Option<Vec<f64>>>,
}

/// The lift runs per load: (load kg, SEM, VR efficiency) and the VR run's share of the
/// cycle per level.
fn lift_runs(runs: &[Run]) -> Result<LiftRuns> {
    let mut lifts = Vec::new();
    let mut levels = Vec::new();
    for (l, m) in LOADS {
        let sem = find(runs, &format!("ch2_lift_{l}kg_sem"))?;
        let vr = find(runs, &format!("ch2_lift_{l}kg_vr"))?;
        lifts.push((m, efficiency(sem), efficiency(vr)));
        levels.push(vr.summary.time_in_level_percent.clone());
    }
    Ok(LiftRuns { lifts, levels })
}

/// Fig 2.16: lift efficiency vs load, testbed runs and the quasi-static model.
fn figure_2_16(
    figures: &Path,
    lifts: &[LoadEfficiencies],
    model: &[LoadEfficiencies],
    refill: &[(f64, Option<f64>)],
) -> Result<()> {
    let refill_pts: Vec<(f64, f64)> = refill
        .iter()
        .filter_map(|(m, e)| e.map(|e| (*m, 100.0 * e)))
        .collect();
    // the thesis's measured averages over the five loads (sec 2.7), across the loads
    let stated = |v: f64| vec![(0.0, v), (9.07, v)];
    let pct = |k: usize| -> Vec<(f64, f64)> {
        lifts
            .iter()
            .filter_map(|x| [x.1, x.2][k].map(|e| (x.0, 100.0 * e)))
            .collect()
    };
    let model_pts = |k: usize| -> Vec<(f64, f64)> {
        model
            .iter()
            .filter_map(|(m, v, x)| [*x, *v][k].map(|e| (*m, 100.0 * e)))
            .collect()
    };
    Figure::new(
        "Fig 2.16: lift efficiency vs load (testbed runs and quasi-static model)",
        "load (kg)",
    )
    .panel(
        Panel::new("efficiency (%)")
            .series(Series::points("SEM, testbed", pct(0)).rgb(palette::SEM))
            .series(Series::points("VR, testbed", pct(1)).rgb(palette::VR))
            .series(Series::dashed("SEM, model (Eq 2.21/2.18)", model_pts(0)).rgb(palette::SEM))
            .series(Series::dashed("VR, model (Eq 2.21/2.18)", model_pts(1)).rgb(palette::VR))
            .series(
                Series::line("VR, model + refill of released units", refill_pts).rgb(palette::VR),
            )
            .series(
                Series::dashed("thesis: SEM average 39 % (sec 2.7)", stated(39.0))
                    .rgb(palette::THESIS),
            )
            .series(
                Series::line("thesis: VR average 57 % (sec 2.7)", stated(57.0))
                    .rgb(palette::THESIS),
            )
            .legend(Legend::LowerRight),
    )
    .save_png(&figures.join("fig2_16_efficiency.png"))?;
    Ok(())
}

/// Fig 2.16's paragraph: the lifts per load, the averages against the thesis and the model.
fn prose_2_16(
    claims: &Chapter2Claims,
    model: &[LoadEfficiencies],
    refill: &[(f64, Option<f64>)],
) -> String {
    let refill_avg = mean(refill.iter().map(|(_, e)| *e));
    let avg = |k: usize| mean(claims.lifts.iter().map(|x| [x.1, x.2][k]));
    let per_load = claims
        .lifts
        .iter()
        .map(|(m, s, v)| format!("{m:.2} kg: SEM {}, VR {}", pct_text(*s), pct_text(*v)))
        .collect::<Vec<_>>()
        .join("; ");
    let model_avg = |k: usize| mean(model.iter().map(|(_, vr, sem)| [*sem, *vr][k]));
    let compare = |ours: Option<f64>, theirs: Option<f64>| match (ours, theirs) {
        (Some(o), Some(t)) if o > t => "above",
        (Some(_), Some(_)) => "below",
        _ => "(not comparable)",
    };
    let gain = match (avg(1), avg(0)) {
        (Some(v), Some(s)) => format!("{:+.0} points", 100.0 * (v - s)),
        _ => "not available (a lift reports no efficiency)".into(),
    };
    format!(
        "Testbed lifts (Eq 2.16 with Eq 2.19/2.20 integrated over the measured cycles): \
         {per_load}. VR at least SEM at 0, 2.27 and 4.54 kg, the RL1-RL2 loads (thesis: \
         yes; in RL3 it expects them equal, sec 2.6.2) — {}. \
         Averages over the five loads: SEM {}, VR {} (thesis, measured: 39 %, \
         57 %; the quasi-static model of Eq 2.21/2.18: SEM {}, VR {}, so the \
         runs lie {} the model for SEM and {} it for VR; with each released unit refilled \
         from vented every cycle, which Eq 2.18 leaves out, the model's VR average is {}: \
         the `check` rows below). The thesis's measured VR gain \
         (+18 points) is close to its Eq 2.6 prediction (+19.4); ours is {gain}. \
         Where VR falls short, the recruitment level chatters between levels inside a \
         cycle (Table 2.2 rows: time spent in levels the thesis never enters), and each \
         upshift fills a buckled unit from the supply at full throttling loss.",
        yes_no(claims.vr_at_least_sem_in_rl1_rl2()),
        pct_text(avg(0)),
        pct_text(avg(1)),
        pct_text(model_avg(0)),
        pct_text(model_avg(1)),
        compare(avg(0), model_avg(0)),
        compare(avg(1), model_avg(1)),
        pct_text(refill_avg),
    )
}

/// Fig 2.15: the 4.54 kg runs' tracking plots (run folders), each caption about its
/// own run: the thesis states the SEM's lag at 4.54 kg only (about 59 deg).
fn fig2_15(s: &mut Section, runs: &[Run]) -> Result<()> {
    for name in [
        "ch2_lift_4.54kg_sem",
        "ch2_lift_4.54kg_vr",
        "ch2_lift_6.80kg_vr",
    ] {
        let r = find(runs, name)?;
        if r.dir.join("tracking.png").is_file() {
            let text = fig2_15_paragraph(name, &r.summary);
            s.figure(
                format!("runs/{name}/tracking.png"),
                format!("Fig 2.15: {name}, arm angle vs reference and recruitment level"),
                text,
            );
        }
    }
    Ok(())
}

/// The paragraph under one run's Fig 2.15 tracking plot, about that run only: its RMS
/// error and 1/4 Hz lag; the thesis's SEM lag (about 59 deg at 4.54 kg, the one it
/// states) beside the 4.54 kg SEM run only; a variable-recruitment run's time in each
/// level.
fn fig2_15_paragraph(name: &str, summary: &hydromuscle_testbed::scenario::RunSummary) -> String {
    let lag = summary.sine_response.as_ref().map(|x| x.phase_lag_deg);
    let measured = format!(
        "RMS tracking error {}, phase lag {} at 1/4 Hz",
        summary
            .rms_tracking_error_deg
            .map_or("-".into(), |e| format!("{e:.2} deg")),
        lag.map_or("-".into(), |l| format!("{l:.1} deg"))
    );
    if name.ends_with("_sem") {
        let thesis = if name.contains("4.54kg") {
            "; the thesis's SEM at 4.54 kg lags by about 59 deg"
        } else {
            ""
        };
        return format!("{measured}{thesis}. One valve drives all six fibers: no shifts.");
    }
    let levels = summary
        .time_in_level_percent
        .as_ref()
        .map(|l| {
            l.iter()
                .enumerate()
                .skip(1)
                .map(|(k, p)| format!("RL{k} {p:.0} %"))
                .collect::<Vec<_>>()
                .join(", ")
        })
        .unwrap_or_else(|| "-".into());
    format!(
        "{measured}; time in level {levels} (the thesis gives no lag for variable \
         recruitment). After an upshift the newly recruited unit is buckled and must fill \
         before it pulls (sec 2.6.1), so the arm falls behind the reference right after \
         each shift."
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Regression. Symptom: the Fig 2.15 captions of the VR and 6.80 kg runs
    /// compared them with the thesis's SEM lag (a caption copied between runs). Fix: each
    /// paragraph is about its own run; the thesis's 59 deg stands beside the 4.54 kg SEM
    /// run only, a VR run's paragraph gives its time in each level.
    #[test]
    fn fig2_15_captions_are_about_their_own_run() {
        let summary = |levels: Option<Vec<f64>>| -> hydromuscle_testbed::scenario::RunSummary {
            let mut v = serde_json::json!({
                "name": "x", "status": "complete", "duration": 28.0, "steps": 1,
                "simulated_time": 28.0, "wall_time": 1.0, "steps_per_second": 1.0,
                "angle_range_deg": [-25.0, 5.0], "mean_tension": 1.0,
                "static_tension": 1.0, "max_yoke_error": 0.0, "max_pivot_error": 0.0,
                "measure_from": 8.0, "positive_work": 1.0, "fluid_energy": 3.0,
                "efficiency": 0.33, "rms_tracking_error_deg": 4.25,
                "time_in_level_percent": null,
                "sine_response": {"frequency": 0.25, "amplitude_ratio": 0.9,
                    "magnitude_db": -0.9, "phase_lag_deg": 47.5},
                "step_response": null
            });
            v["time_in_level_percent"] = serde_json::json!(levels);
            serde_json::from_value(v).unwrap()
        };
        let sem = fig2_15_paragraph("ch2_lift_4.54kg_sem", &summary(None));
        assert!(
            sem.contains("4.25 deg") && sem.contains("47.5 deg"),
            "{sem}"
        );
        assert!(sem.contains("about 59 deg"), "{sem}");
        for name in ["ch2_lift_4.54kg_vr", "ch2_lift_6.80kg_vr"] {
            let vr = fig2_15_paragraph(name, &summary(Some(vec![0.0, 40.0, 35.0, 25.0])));
            assert!(!vr.contains("59") && !vr.contains("SEM"), "{name}: {vr}");
            assert!(vr.contains("RL1 40 %, RL2 35 %, RL3 25 %"), "{name}: {vr}");
        }
    }
}
