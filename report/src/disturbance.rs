//! Table 3.2's "disturbance rejection" (PI fair, PI+FF fair, PI-P+FF good) as an
//! experiment on the models' closed loop (`studies::disturbance_rejection`): the
//! chapter 3 rig with the hardware gain set holds 0 deg and 2.27 kg is added to its
//! 4.54 kg load at 20 s. The thesis reports no numbers, only the ranking and that PI+FF
//! "has the same disturbance rejection as the PI-only controller" (sec 3.6); the rows
//! compare each feedforward controller's peak deviation and integral absolute error
//! (IAE) with PI's: equal for PI+FF (a ratio of 1, stated plainly), below for the
//! cascade. The same ratios for a disturbance inside the cascade's inner loop: the pump
//! 10 % below the pressure the gains and feedforward assume (sec 2.6.2's droop at peak
//! flow) while tracking 1/4 Hz (`studies::disturbance_rejection::SupplyDrop`), compared
//! by the growth of the RMS tracking error.

use crate::band::{Row, Stated};
use crate::error::{ReportError, Result};
use hydromuscle_models::control::ControllerKind;
use hydromuscle_models::reference::ReferenceParams;
use hydromuscle_models::rig::gains::GainSet;
use hydromuscle_models::studies::disturbance_rejection::{
    LoadStep, LoadStepResponse, SupplyDrop, SupplyDropResponse, load_step_response,
    supply_drop_response,
};
use hydromuscle_models::system::SystemParams;
use hydromuscle_signal::DisturbanceMetrics;
use hydromuscle_signal::Trace;
use hydromuscle_signal::disturbance::disturbance_response;
use hydromuscle_testbed::view::plot::{Figure, Panel, Series};
use std::path::Path;

/// The controllers, in chapter 3's order, with the thesis's names.
const KINDS: [(ControllerKind, &str); 3] = [
    (ControllerKind::Pi, "PI"),
    (ControllerKind::PiFeedforward, "PI+FF"),
    (ControllerKind::PiPFeedforward, "PI-P+FF"),
];

/// The comparisons of every disturbance experiment: (controller index in [`KINDS`], row
/// id, the thesis's statement, source). PI+FF rejects like PI (sec 3.6: "the same
/// disturbance rejection"); the cascade better (Table 3.2: good vs fair; sec 3.3.3).
const RATIOS: [(usize, &str, Stated, &str); 2] = [
    (
        1,
        "piff_over_pi",
        Stated::Plain(1.0),
        "sec 3.6 (\"the same disturbance rejection\"), Table 3.2",
    ),
    (
        2,
        "pipff_over_pi",
        Stated::Below(1.0),
        "sec 3.3.3, Table 3.2 (good vs fair)",
    ),
];

/// `run` on the chapter 3 rig with the hardware gain set under each controller (PI,
/// PI+FF, PI-P+FF), in parallel; `what` names the experiment if a thread panics.
fn per_controller<T, F>(what: &str, run: F) -> Result<Vec<T>>
where
    T: Send,
    F: Fn(&SystemParams) -> Result<T> + Sync,
{
    std::thread::scope(|sc| {
        let hs: Vec<_> = KINDS
            .iter()
            .map(|&(k, _)| {
                let run = &run;
                sc.spawn(move || -> Result<T> {
                    let base = SystemParams::chapter3_with_gains(
                        k,
                        ReferenceParams::External,
                        GainSet::HardwareUltimateGain,
                    )?;
                    run(&base)
                })
            })
            .collect();
        hs.into_iter()
            .map(|h| {
                h.join().unwrap_or_else(|_| {
                    Err(ReportError::invalid(
                        format!("{what} thread"),
                        "studies::disturbance_rejection",
                        "panicked",
                    ))
                })
            })
            .collect()
    })
}

/// The load step of [`LoadStep::chapter3`] under each controller (PI, PI+FF, PI-P+FF),
/// run in parallel.
pub fn load_step_runs() -> Result<Vec<LoadStepResponse>> {
    let step = LoadStep::chapter3();
    per_controller("load step", |base| Ok(load_step_response(base, &step)?))
}

/// The deviation from the held angle after the step, per controller, as a figure.
pub fn figure(figures: &Path, runs: &[LoadStepResponse]) -> Result<()> {
    let step = LoadStep::chapter3();
    let mut p = Panel::new("angle - held angle (deg)");
    for (c, (r, (_, name))) in runs.iter().zip(KINDS).enumerate() {
        p = p.series(
            Series::line(
                name,
                r.time
                    .iter()
                    .zip(&r.angle)
                    .map(|(t, a)| (t - step.time, (a - step.hold_angle).to_degrees())),
            )
            .color(c),
        );
    }
    Figure::new(
        "Table 3.2 disturbance rejection: +2.27 kg on 4.54 kg while holding 0 deg",
        "time after the load step (s)",
    )
    .panel(p)
    .save_png(&figures.join("table3_2_disturbance.png"))?;
    Ok(())
}

/// One line per controller: peak deviation (deg, at s), IAE (deg s) and the recovery
/// time into +-10 % of PI's peak deviation (a common band, so the three compare; the
/// study's own +-0.5 deg band is wider than these peaks).
pub fn describe(runs: &[LoadStepResponse]) -> String {
    let step = LoadStep::chapter3();
    let band = runs
        .first()
        .map_or(0.0, |r| 0.1 * r.metrics.peak_deviation.abs());
    runs.iter()
        .zip(KINDS)
        .map(|(r, (_, name))| {
            let m = r.metrics;
            let recovery = Trace::new("angle", &r.time, &r.angle)
                .ok()
                .and_then(|tr| disturbance_response(tr, step.hold_angle, step.time, band))
                .map(|d| d.recovery_time);
            let recovery = match recovery {
                Some(Some(t)) => {
                    format!("back within +-{:.4} deg after {t:.3} s", band.to_degrees())
                }
                Some(None) => format!(
                    "not back within +-{:.4} deg {:.0} s after the step",
                    band.to_degrees(),
                    step.after
                ),
                None => "no recovery time (PI's peak is zero)".into(),
            };
            format!(
                "{name}: peak {:+.3} deg after {:.3} s, IAE {:.4} deg s, {recovery}",
                m.peak_deviation.to_degrees(),
                m.peak_time,
                m.integral_absolute_error.to_degrees()
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// Whether PI-P+FF rejects the step best: smaller peak and IAE than both others.
pub fn cascade_rejects_best(m: &[DisturbanceMetrics]) -> bool {
    let peak = |k: usize| m[k].peak_deviation.abs();
    let iae = |k: usize| m[k].integral_absolute_error;
    m.len() == 3 && peak(2) < peak(0) && peak(2) < peak(1) && iae(2) < iae(0) && iae(2) < iae(1)
}

/// The four ratio rows (PI+FF and PI-P+FF over PI; peak deviation and IAE).
pub fn rows(m: &[DisturbanceMetrics]) -> Vec<Row> {
    let metric = |k: usize, what: &str| -> f64 {
        if what == "peak" {
            m[k].peak_deviation.abs()
        } else {
            m[k].integral_absolute_error
        }
    };
    let mut rows = Vec::new();
    for what in ["peak", "iae"] {
        let label = if what == "peak" {
            "peak deviation"
        } else {
            "integral absolute error"
        };
        for (k, id, stated, source) in RATIOS {
            let ours =
                (m.len() == 3 && metric(0, what) > 0.0).then(|| metric(k, what) / metric(0, what));
            rows.push(
                Row::new(
                    format!("ch3.disturbance.load_step.{id}.{what}"),
                    format!(
                        "{} / PI {label} after a +2.27 kg load step during a hold",
                        KINDS[k].1
                    ),
                    source,
                    stated,
                    "",
                )
                .maybe(ours, "PI's response to the step is zero"),
            );
        }
    }
    rows
}

/// The supply drop of [`SupplyDrop::chapter3`] under each controller (PI, PI+FF,
/// PI-P+FF), run in parallel.
pub fn supply_drop_runs() -> Result<Vec<SupplyDropResponse>> {
    let drop = SupplyDrop::chapter3();
    per_controller("supply drop", |base| Ok(supply_drop_response(base, &drop)?))
}

/// One line per controller: RMS tracking error at the nominal and the dropped supply
/// pressure and its growth, deg.
pub fn describe_supply_drop(runs: &[SupplyDropResponse]) -> String {
    runs.iter()
        .zip(KINDS)
        .map(|(r, (_, name))| {
            format!(
                "{name}: RMS error {:.3} -> {:.3} deg (+{:.3})",
                r.nominal_rms.to_degrees(),
                r.dropped_rms.to_degrees(),
                r.rms_increase().to_degrees()
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// Whether PI-P+FF's tracking suffers least from the supply drop.
pub fn cascade_rejects_supply_drop_best(runs: &[SupplyDropResponse]) -> bool {
    let inc = |k: usize| runs[k].rms_increase();
    runs.len() == 3 && inc(2) < inc(0) && inc(2) < inc(1)
}

/// The two ratio rows of the supply drop (PI+FF and PI-P+FF over PI; growth of the RMS
/// tracking error).
pub fn supply_drop_rows(runs: &[SupplyDropResponse]) -> Vec<Row> {
    let inc = |k: usize| runs[k].rms_increase();
    RATIOS
        .into_iter()
        .map(|(k, id, stated, source)| {
            let ours = (runs.len() == 3 && inc(0) > 0.0).then(|| inc(k) / inc(0));
            Row::new(
                format!("ch3.disturbance.supply_drop.{id}.rms_increase"),
                format!(
                    "{} / PI growth of the RMS error at 1/4 Hz with the pump 10 % low",
                    KINDS[k].1
                ),
                source,
                stated,
                "",
            )
            .maybe(ours, "the drop does not degrade PI's tracking")
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(peak: f64, iae: f64) -> DisturbanceMetrics {
        DisturbanceMetrics {
            peak_deviation: -peak,
            peak_time: 0.0,
            recovery_time: Some(0.0),
            integral_absolute_error: iae,
            final_deviation: 0.0,
        }
    }

    #[test]
    fn ratios_compare_magnitudes_with_pi_and_the_cascade_must_win_both() {
        let ms = [m(2.0, 1.0), m(2.0, 1.0), m(1.0, 0.5)];
        let best = rows(&ms);
        assert_eq!(best.len(), 4);
        assert!(best.iter().all(|r| r.inside()), "{best:?}");
        assert!(cascade_rejects_best(&ms));
        let worse = [m(2.0, 1.0), m(2.0, 1.0), m(1.0, 1.5)];
        assert!(!cascade_rejects_best(&worse));
        assert!(!rows(&worse)[3].inside());
        let zero = rows(&[m(0.0, 0.0), m(1.0, 1.0), m(1.0, 1.0)]);
        assert!(zero.iter().all(|r| !r.inside() && r.ours.value().is_none()));
    }

    #[test]
    fn recovery_is_timed_into_a_tenth_of_pis_peak() {
        // knocked down at the step, back with tau = 0.1 s (PI) and 0.2 s (the others):
        // into 10 % of PI's peak after tau ln 10 and 2 tau ln 10
        let step = LoadStep::chapter3();
        let run = |peak: f64, tau: f64| {
            let time: Vec<f64> = (0..6500)
                .map(|k| step.time - 0.5 + k as f64 * 1e-3)
                .collect();
            let angle: Vec<f64> = time
                .iter()
                .map(|&t| {
                    if t < step.time - 1e-9 {
                        0.0
                    } else {
                        -peak * (-(t - step.time).max(0.0) / tau).exp()
                    }
                })
                .collect();
            let metrics = disturbance_response(
                Trace::new("angle", &time, &angle).unwrap(),
                0.0,
                step.time,
                step.band,
            )
            .unwrap();
            LoadStepResponse {
                metrics,
                time,
                angle,
            }
        };
        let d = describe(&[run(0.01, 0.1), run(0.01, 0.2), run(0.01, 0.2)]);
        // the last 1 ms sample outside: tau ln 10 = 0.2303 s and 0.4605 s, on the grid
        let pi = "back within +-0.0573 deg after 0.230 s";
        let other = "back within +-0.0573 deg after 0.460 s";
        assert!(
            d.starts_with("PI: peak") && d.contains(pi) && d.contains(other),
            "{d}"
        );
    }
}
