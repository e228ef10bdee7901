//! Beyond the thesis (its Conclusions' future directions): more motor units, and the
//! load-sensing supply, each as a run or a model study that shows its effect.

use crate::chapter2::LOADS;
use crate::error::{ReportError, Result};
use crate::runs::{Run, find};
use crate::section::Section;
use hydromuscle_models::physics::calibration::silicone_bundle_force;
use hydromuscle_models::physics::supply::SupplyParams;
use hydromuscle_models::recruitment::{RecruitmentParams, RecruitmentThresholds};
use hydromuscle_models::rig::recruitment_statics::{RecruitmentLevelStatics, RigLever};
use hydromuscle_models::studies::lift::{LiftMetrics, LiftOptions, run_lift};
use hydromuscle_models::studies::operating_efficiency::average_operating_efficiency;
use hydromuscle_models::studies::recruitment_efficiency::{Actuation, RecruitmentStudy};
use hydromuscle_models::units::{deg, psi};
use hydromuscle_testbed::scenario::{DriverSpec, Scenario};
use hydromuscle_testbed::view::palette;
use hydromuscle_testbed::view::plot::{Figure, Legend, Panel, Series};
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

/// Average closed-loop lift efficiency (VR, SEM) of `n` units of two fibers over the
/// rig's loads 2.27/4.54/6.80 kg scaled by `n / 3`, ideal 827 kPa rail (as
/// `models/tests/thesis_ch2_lift.rs`).
fn more_units_lift(n: usize) -> Result<(usize, f64, f64)> {
    let (mut vr, mut sem) = (0.0, 0.0);
    for l3 in [2.27, 4.54, 6.80] {
        let o = LiftOptions {
            layout: Some((n, 2)),
            supply: Some(SupplyParams::ideal(psi(120.0))),
            gains_from_sem_at: Some(l3),
            cycles: 2,
            ..LiftOptions::default()
        };
        let load = l3 * n as f64 / 3.0;
        vr += run_lift(load, RecruitmentParams::thesis_variable(n), &o)?.efficiency / 3.0;
        sem += run_lift(load, RecruitmentParams::Sem, &o)?.efficiency / 3.0;
    }
    Ok((n, vr, sem))
}

/// A lift with and without pre-filling.
struct PrefillRow {
    load: f64,
    plain: LiftMetrics,
    prefilled: LiftMetrics,
}

fn prefill_lift(load: f64) -> Result<PrefillRow> {
    let o = LiftOptions::default();
    let pre = RecruitmentParams::Variable(RecruitmentThresholds::thesis(3).with_prefill(0.7));
    Ok(PrefillRow {
        load,
        plain: run_lift(load, RecruitmentParams::thesis_variable(3), &o)?,
        prefilled: run_lift(load, pre, &o)?,
    })
}

/// Builds the section from the model studies and the `_ls` runs.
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
    let split = split_units_quasi_static()?;
    fig_motor_units(&mut s, figures, &eq, &split)?;

    // closed-loop model studies (models::lift, the built-in arm): more motor units and
    // pre-filling, run in parallel
    let unit_rows = in_parallel(&[1usize, 2, 3, 4, 6, 10], more_units_lift)?;
    let prefill_rows = in_parallel(&[4.54, 6.80, 9.07], prefill_lift)?;
    fig_units_closed_loop(&mut s, figures, &unit_rows, &eq)?;
    figure_prefill(figures, &prefill_rows)?;
    s.figure(
        "beyond_prefill.png",
        "Pre-filling the next motor unit before an upshift (future direction 4)",
        prose_prefill(&prefill_rows),
    );

    // load-sensing supply, through the testbed
    fig_load_sensing(&mut s, figures, LoadSensing::from_runs(runs)?)?;
    s.intro.push_str(
        " More motor units and pre-filling run closed loop in the models crate \
         (`models::lift`, the FMU's built-in arm: the testbed rig has six fibers; the FMU \
         offers pre-filling too, `recruitment.prefill_threshold` and \
         `recruitment.prefill_pressure`) with the simulated Tyreus-Luyben gains \
         (`GainSet::SimulatedTuning`, the models crate's default; the thesis-matching runs \
         use the hardware set); the load-sensing supply runs through the testbed with the \
         shipped lift scenarios' hardware gains (`controller.gain_set` = 1).",
    );
    Ok(s)
}

/// `f` of every argument, each on its own thread, in the arguments' order.
fn in_parallel<A: Copy + Send, T: Send>(args: &[A], f: fn(A) -> Result<T>) -> Result<Vec<T>> {
    let rows: Vec<Result<T>> = std::thread::scope(|sc| {
        let hs: Vec<_> = args.iter().map(|&a| sc.spawn(move || f(a))).collect();
        hs.into_iter()
            .map(|h| {
                h.join().unwrap_or_else(|_| {
                    Err(ReportError::invalid(
                        "lift thread",
                        "models::lift::run_lift",
                        "panicked",
                    ))
                })
            })
            .collect()
    });
    rows.into_iter().collect()
}

/// Quasi-static arm lifts with the six fibers split into 1, 2, 3 or 6 motor units:
/// (units, efficiency % averaged over the loads a level lifts).
fn split_units_quasi_static() -> Result<Vec<(f64, f64)>> {
    let (g, f) = silicone_bundle_force()?;
    let lever = RigLever::thesis_arm()?;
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
    Ok(split)
}

/// The figure of Eq 2.6 to n = 10 and the quasi-static split lifts, and its paragraph.
fn fig_motor_units(
    s: &mut Section,
    figures: &Path,
    eq: &[(f64, f64)],
    split: &[(f64, f64)],
) -> Result<()> {
    Figure::new(
        "More motor units: Eq 2.6 and quasi-static arm lifts",
        "motor units n",
    )
    .panel(
        Panel::new("efficiency (%)")
            .series(Series::line(
                "Eq 2.6 average operating efficiency",
                eq.to_vec(),
            ))
            .series(Series::points(
                "arm lifts, 6 fibers in n units (model)",
                split.to_vec(),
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
    Ok(())
}

/// The closed-loop lifts with more motor units (units, VR, SEM efficiency), and their
/// paragraph.
fn fig_units_closed_loop(
    s: &mut Section,
    figures: &Path,
    unit_rows: &[(usize, f64, f64)],
    eq: &[(f64, f64)],
) -> Result<()> {
    Figure::new(
        "More motor units, closed loop (models::lift): n units of 2 fibers, loads x n/3",
        "motor units n",
    )
    .panel(
        Panel::new("average lift efficiency (%)")
            .series(
                Series::line(
                    "VR, closed loop",
                    unit_rows.iter().map(|r| (r.0 as f64, 100.0 * r.1)),
                )
                .rgb(palette::VR),
            )
            .series(
                Series::line(
                    "SEM, closed loop",
                    unit_rows.iter().map(|r| (r.0 as f64, 100.0 * r.2)),
                )
                .rgb(palette::SEM),
            )
            .series(Series::dashed("Eq 2.6", eq.iter().copied()).color(2))
            .legend(Legend::LowerRight),
    )
    .save_png(&figures.join("beyond_motor_units_closed_loop.png"))?;
    let ut = unit_rows
        .iter()
        .map(|(n, v, x)| format!("n = {n}: VR {:.0} %, SEM {:.0} %", 100.0 * v, 100.0 * x))
        .collect::<Vec<_>>()
        .join("; ");
    s.figure(
        "beyond_motor_units_closed_loop.png",
        "More motor units in closed loop: bundles of n units of two fibers, the rig's loads scaled by n/3, ideal 827 kPa rail",
        format!(
            "Closed-loop lifts of the models crate's built-in arm (`models::lift::run_lift`, \
             simulated Tyreus-Luyben gains: every valve with the tuned SEM's gain per fiber, \
             2 measured cycles per load, \
             loads 2.27/4.54/6.80 kg x n/3): {ut}. Eq 2.6 (throttling only) rises \
             monotonically; the closed loop gains less, because each extra level adds \
             shifts, buckled units to fill and transduction losses Eq 2.6 leaves out."
        ),
    );
    Ok(())
}

/// The pre-filling figure: upshift lag and RMS error per load, with and without.
fn figure_prefill(figures: &Path, prefill_rows: &[PrefillRow]) -> Result<()> {
    Figure::new(
        "Pre-filling the next motor unit (models::lift, 4.54-9.07 kg)",
        "load (kg)",
    )
    .panel(
        Panel::new("upshift lag (s)")
            .series(
                Series::points(
                    "orderly thresholds",
                    prefill_rows.iter().map(|r| (r.load, r.plain.upshift_lag)),
                )
                .color(0),
            )
            .series(
                Series::points(
                    "pre-fill at 70 % of P_S",
                    prefill_rows
                        .iter()
                        .map(|r| (r.load, r.prefilled.upshift_lag)),
                )
                .color(1),
            ),
    )
    .panel(
        Panel::new("RMS error (deg)")
            .series(
                Series::points(
                    "orderly thresholds",
                    prefill_rows
                        .iter()
                        .map(|r| (r.load, r.plain.rms_error.to_degrees())),
                )
                .color(0),
            )
            .series(
                Series::points(
                    "pre-fill at 70 % of P_S",
                    prefill_rows
                        .iter()
                        .map(|r| (r.load, r.prefilled.rms_error.to_degrees())),
                )
                .color(1),
            ),
    )
    .save_png(&figures.join("beyond_prefill.png"))?;
    Ok(())
}

/// The pre-filling paragraph: per load, and where pre-filling helps and costs.
fn prose_prefill(prefill_rows: &[PrefillRow]) -> String {
    let pt = prefill_rows
        .iter()
        .map(|r| {
            format!(
                "{:.2} kg: efficiency {:.0} % -> {:.0} %, RMS error {:.2} -> {:.2} deg, upshift lag {:.2} -> {:.2} s",
                r.load,
                100.0 * r.plain.efficiency,
                100.0 * r.prefilled.efficiency,
                r.plain.rms_error.to_degrees(),
                r.prefilled.rms_error.to_degrees(),
                r.plain.upshift_lag,
                r.prefilled.upshift_lag
            )
        })
        .collect::<Vec<_>>()
        .join("; ");
    let count = |f: &dyn Fn(&PrefillRow) -> bool| prefill_rows.iter().filter(|r| f(r)).count();
    format!(
        "Variable recruitment with and without pre-filling the next unit once the active \
         units pass 70 % of P_S (`RecruitmentThresholds::with_prefill(0.7)`), built-in \
         arm, five measured cycles: {pt}. The upshift lag is the time from an upshift \
         until every fiber of the recruited unit is taut; a pre-filled unit is already \
         straight when it is recruited, so the lag the thesis blames on filling a \
         buckled unit (sec 2.6.1) shrinks at {} of {} loads. The price: efficiency \
         falls at {} of them (the pre-filled unit is filled from the rail before it \
         does work, and a pre-fill that is not followed by an upshift is spent), and \
         the RMS error rises at {}.",
        count(&|r| r.prefilled.upshift_lag < r.plain.upshift_lag),
        prefill_rows.len(),
        count(&|r| r.prefilled.efficiency < r.plain.efficiency),
        count(&|r| r.prefilled.rms_error > r.plain.rms_error)
    )
}

/// The testbed's lifts with the load-sensing supply against the fixed rail.
struct LoadSensing {
    /// Efficiency % vs load: SEM fixed, SEM load-sensing, VR fixed, VR load-sensing.
    pts: [Vec<(f64, f64)>; 4],
    /// One line of text per load.
    lines: Vec<String>,
    /// Mean efficiency gain, points: SEM, VR.
    gain: [f64; 2],
    /// Mean change of the RMS tracking error, deg: SEM, VR.
    rms: [f64; 2],
}

impl LoadSensing {
    fn from_runs(runs: &[Run]) -> Result<Self> {
        let mut pts = [Vec::new(), Vec::new(), Vec::new(), Vec::new()];
        let mut lines = Vec::new();
        let mut gain = [0.0f64; 2];
        let mut rms = [0.0f64; 2];
        let mut counted = [0usize; 2];
        for (l, m) in LOADS {
            let mut row = format!("{l} kg:");
            for (k, kind) in ["sem", "vr"].iter().enumerate() {
                let fixed = find(runs, &format!("ch2_lift_{l}kg_{kind}"))?;
                let Ok(ls) = find(runs, &format!("ch2_lift_{l}kg_{kind}_ls")) else {
                    continue;
                };
                // a missing efficiency is never zero: the load is left out, and said so
                let (Some(a), Some(b)) = (fixed.summary.efficiency, ls.summary.efficiency) else {
                    row.push_str(&format!(" {} no efficiency reported", kind.to_uppercase()));
                    continue;
                };
                counted[k] += 1;
                gain[k] += 100.0 * (b - a);
                rms[k] += ls.summary.rms_tracking_error_deg.unwrap_or(f64::NAN)
                    - fixed.summary.rms_tracking_error_deg.unwrap_or(f64::NAN);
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
        for k in 0..2 {
            // averages over the loads that report both efficiencies (NaN: none does)
            gain[k] /= counted[k] as f64;
            rms[k] /= counted[k] as f64;
        }
        Ok(Self {
            pts,
            lines,
            gain,
            rms,
        })
    }
}

/// The load-sensing figure and its paragraph (when a load-sensing run reports).
fn fig_load_sensing(s: &mut Section, figures: &Path, ls: LoadSensing) -> Result<()> {
    let LoadSensing {
        pts,
        lines,
        gain,
        rms,
    } = ls;
    if !pts[1].is_empty() {
        let [a, b, c, d] = pts;
        Figure::new("Load-sensing supply: lift efficiency vs load", "load (kg)")
            .panel(
                Panel::new("efficiency (%)")
                    .series(Series::points("SEM, fixed 827 kPa", a).rgb(palette::SEM))
                    .series(Series::dashed("SEM, load-sensing", b).rgb(palette::SEM))
                    .series(Series::points("VR, fixed 827 kPa", c).rgb(palette::VR))
                    .series(Series::dashed("VR, load-sensing", d).rgb(palette::VR))
                    .legend(Legend::LowerRight),
            )
            .save_png(&figures.join("beyond_load_sensing.png"))?;
        s.figure(
            "beyond_load_sensing.png",
            "Load-sensing supply (FMU `supply.model` = 3) against the fixed 827 kPa rail, testbed lifts",
            format!(
                "{}. The pump holds the rail a margin above the highest unit pressure, so \
                 the throttling loss P_S - P_u that variable recruitment attacks shrinks for \
                 both schemes: on average over the loads with both runs' efficiencies SEM gains {:+.0} points and VR \
                 {:+.0} points. With the rail following the load the valves have a smaller \
                 pressure drop to work with; the mean RMS tracking error changes by \
                 {:+.2} deg for SEM and {:+.2} deg for VR.",
                lines.join("; "),
                gain[0],
                gain[1],
                rms[0],
                rms[1]
            ),
        );
    }
    Ok(())
}
