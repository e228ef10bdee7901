//! Beyond the thesis: model-predictive recruitment (the thesis's Conclusions
//! suggest "more advanced model-predictive ... techniques" for the transitions between
//! recruitment levels). The MPC of models `control::mpc` against the thesis's
//! controllers on the chapter 2 lift (models `studies::mpc_recruitment`), and one
//! 6.80 kg cycle with its planned and actual level.
//!
//! These numbers have no thesis value to sit beside: they are not band rows (no
//! [`crate::band::Row`]), so they enter neither the tally of predictions nor the
//! ledger; the section's table gives each of them the kind `predicted (no thesis
//! value)`: a prediction, with nothing in the thesis to compare it with.

use crate::error::{ReportError, Result};
use crate::section::Section;
use hydromuscle_models::rig::mpc_model::MpcKnowledge;
use hydromuscle_models::studies::lift::LiftOptions;
use hydromuscle_models::studies::mpc_recruitment::{
    CHAPTER3_SINES, ComparisonCase, ComparisonRow, LiftController, chapter3_sine, trace_cycle,
};
use hydromuscle_testbed::view::plot::{Figure, Legend, Panel, Series};
use std::path::Path;

/// The section's heading.
pub const TITLE: &str = "Beyond the thesis: model-predictive recruitment";

/// The kind column of this section's rows: predictions (no preset was fitted to them)
/// that have no thesis value to sit beside, so they are not band rows.
pub const KIND: &str = "predicted (no thesis value)";

/// The figure's file under `figures/`.
pub const FIGURE: &str = "beyond_mpc_6.80kg.png";

/// Loads of the full report's comparison, kg (chapter 2's lifts).
const LOADS: [f64; 3] = [4.54, 6.80, 9.07];

/// The baseline of the goal: variable recruitment with PI-P + FF, the gains the
/// shipped scenarios run (the hardware ultimate-gain set).
const BASELINE: LiftController = LiftController::PiPFeedforwardHardware;

/// The cases and loads of the report: every case at the three loads over two cycles,
/// or (reduced) the baseline and the MPC at 6.80 kg over one.
fn plan(reduced: bool) -> (Vec<(f64, ComparisonCase)>, LiftOptions) {
    let perfect = MpcKnowledge::default();
    if reduced {
        let cases = [BASELINE, LiftController::Mpc]
            .into_iter()
            .map(|controller| {
                (
                    6.80,
                    ComparisonCase {
                        controller,
                        knows: perfect,
                    },
                )
            })
            .collect();
        let o = LiftOptions {
            cycles: 1,
            ..LiftOptions::default()
        };
        return (cases, o);
    }
    let mut v = Vec::new();
    for m in LOADS {
        for c in ComparisonCase::all() {
            v.push((m, c));
        }
    }
    let o = LiftOptions {
        cycles: 2,
        ..LiftOptions::default()
    };
    (v, o)
}

/// Runs every case in parallel threads.
fn run(cases: &[(f64, ComparisonCase)], o: &LiftOptions) -> Result<Vec<ComparisonRow>> {
    let rows: Vec<Result<ComparisonRow>> = std::thread::scope(|sc| {
        let hs: Vec<_> = cases
            .iter()
            .map(|(m, c)| sc.spawn(move || c.run(*m, o).map_err(ReportError::from)))
            .collect();
        hs.into_iter()
            .map(|h| {
                h.join().unwrap_or_else(|_| {
                    Err(ReportError::invalid(
                        "MPC comparison thread",
                        "studies::mpc_recruitment",
                        "panicked",
                    ))
                })
            })
            .collect()
    });
    rows.into_iter().collect()
}

fn label(r: &ComparisonRow) -> String {
    ComparisonCase {
        controller: r.controller,
        knows: r.knows,
    }
    .label()
}

/// The table: one line per load and case.
fn table(rows: &[ComparisonRow]) -> String {
    let mut s = String::from(
        "| load (kg) | controller | RMS over the cycle (deg) | RMS in the 0.5 s after \
         each upshift (deg) | phase lag (deg) | shifts per cycle | lift efficiency | MPC \
         solve per period, median / worst (ms) | kind |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let x = &r.metrics;
        let up = if x.upshifts > 0 {
            format!("{:.3}", x.post_upshift_rms.to_degrees())
        } else {
            "- (no upshift)".to_string()
        };
        let solve = if r.controller == LiftController::Mpc {
            format!(
                "{:.2} / {:.1}",
                1e3 * x.solve_time_median,
                1e3 * x.solve_time_max
            )
        } else {
            "-".to_string()
        };
        s.push_str(&format!(
            "| {:.2} | `{}` | {:.3} | {} | {:+.2} | {:.1} | {:.3} | {} | {KIND} |\n",
            r.load_mass,
            label(r),
            x.rms_error.to_degrees(),
            up,
            x.phase_lag.to_degrees(),
            x.shifts_per_cycle(r.cycles),
            x.efficiency,
            solve
        ));
    }
    s
}

/// The goal at each load where both the baseline and the perfect-estimate
/// MPC ran: efficiency at least the baseline's, post-upshift error at most half of
/// it (or no upshift at all), no more shifts per cycle.
fn goal(rows: &[ComparisonRow]) -> String {
    let find = |m: f64, c: LiftController| {
        rows.iter().find(|r| {
            (r.load_mass - m).abs() < 1e-9
                && r.controller == c
                && r.knows == MpcKnowledge::default()
        })
    };
    let mut parts = Vec::new();
    for m in LOADS {
        let (Some(b), Some(p)) = (find(m, BASELINE), find(m, LiftController::Mpc)) else {
            continue;
        };
        let (bx, px) = (&b.metrics, &p.metrics);
        let eff = px.efficiency >= bx.efficiency;
        let shifts = px.shifts_per_cycle(p.cycles) <= bx.shifts_per_cycle(b.cycles);
        let up = if px.upshifts == 0 {
            "no upshift to fill".to_string()
        } else if bx.upshifts == 0 {
            format!(
                "{:.3} deg after its upshifts where the baseline has none",
                px.post_upshift_rms.to_degrees()
            )
        } else {
            format!(
                "post-upshift RMS {:.3} vs {:.3} deg ({})",
                px.post_upshift_rms.to_degrees(),
                bx.post_upshift_rms.to_degrees(),
                if px.post_upshift_rms <= 0.5 * bx.post_upshift_rms {
                    "halved"
                } else {
                    "**not halved**"
                }
            )
        };
        parts.push(format!(
            "{m:.2} kg: efficiency {:.3} vs {:.3} ({}), shifts per cycle {:.1} vs {:.1} ({}), \
             {up}, whole-cycle RMS {:.3} vs {:.3} deg",
            px.efficiency,
            bx.efficiency,
            if eff { "met" } else { "**not met**" },
            px.shifts_per_cycle(p.cycles),
            bx.shifts_per_cycle(b.cycles),
            if shifts { "met" } else { "**not met**" },
            px.rms_error.to_degrees(),
            bx.rms_error.to_degrees(),
        ));
    }
    parts.join("; ")
}

/// The chapter 3 sines (full report): RMS error and phase lag of PI-P + FF (both gain
/// sets) and the MPC at each frequency, as a Markdown table.
fn sines_table() -> Result<String> {
    let controllers = [
        LiftController::PiPFeedforward,
        LiftController::PiPFeedforwardHardware,
        LiftController::Mpc,
    ];
    let mut s = String::from(
        "| frequency (Hz) | controller | RMS error (deg) | phase lag (deg) | amplitude \
         ratio (dB) | kind |\n|---|---|---|---|---|---|\n",
    );
    let (mut better, mut n) = (Vec::new(), 0);
    for f in CHAPTER3_SINES {
        let mut rms = [0.0; 3];
        for (i, c) in controllers.into_iter().enumerate() {
            let t = chapter3_sine(c, f)?;
            rms[i] = t.rms_error;
            s.push_str(&format!(
                "| {f} | `{}` | {:.4} | {:+.2} | {:+.2} | {KIND} |\n",
                c.name(),
                t.rms_error.to_degrees(),
                t.phase_lag,
                t.amplitude_ratio_db
            ));
        }
        n += 1;
        if rms[2] < rms[0] {
            better.push(format!("{f} Hz"));
        }
    }
    s.push_str(&format!(
        "\nThe MPC tracks better than PI-P + FF with the chapter 3 tuning at {} of {n} \
         frequencies{}; its 20 ms re-plan and the plan's stiff-oil model leave an error the \
         cascade's 1 kHz pressure loop does not have.\n",
        better.len(),
        if better.is_empty() {
            String::new()
        } else {
            format!(" ({})", better.join(", "))
        }
    ));
    Ok(s)
}

/// The figure of one traced MPC cycle: angle and reference, held and planned level.
fn figure_trace(
    figures: &Path,
    trace: &[hydromuscle_models::studies::mpc_recruitment::TracePoint],
) -> Result<()> {
    let angle = |f: fn(&hydromuscle_models::studies::mpc_recruitment::TracePoint) -> f64| {
        trace
            .iter()
            .map(|p| (p.time, f(p).to_degrees()))
            .collect::<Vec<_>>()
    };
    let level = |f: fn(&hydromuscle_models::studies::mpc_recruitment::TracePoint) -> usize| {
        trace
            .iter()
            .map(|p| (p.time, f(p) as f64))
            .collect::<Vec<_>>()
    };
    Figure::new(
        "Model-predictive recruitment: one 6.80 kg lift cycle",
        "time in the cycle (s)",
    )
    .panel(
        Panel::new("angle (deg)")
            .series(Series::dashed("reference", angle(|p| p.reference)))
            .series(Series::line("arm", angle(|p| p.angle)))
            .legend(Legend::LowerRight),
    )
    .panel(
        Panel::new("recruitment level")
            .series(Series::step("held", level(|p| p.level)))
            .series(Series::dashed(
                "planned (end of horizon)",
                level(|p| p.planned_level),
            ))
            .y_range(0.0, 3.5)
            .legend(Legend::LowerRight),
    )
    .save_png(&figures.join(FIGURE))?;
    Ok(())
}

/// Builds the section: the comparison (reduced: the baseline and the MPC at 6.80 kg)
/// and the figure of one 6.80 kg MPC cycle.
pub fn mpc_section(figures: &Path, reduced: bool) -> Result<Section> {
    let (cases, o) = plan(reduced);
    let rows = run(&cases, &o)?;
    let trace = trace_cycle(
        6.80,
        &MpcKnowledge::default(),
        &LiftOptions::default(),
        0.01,
    )?;
    figure_trace(figures, &trace)?;
    let shifts_in_trace = trace
        .windows(2)
        .filter(|w| w[0].level != w[1].level)
        .count();
    let plan_changes = trace
        .windows(2)
        .filter(|w| w[0].planned_level != w[1].planned_level)
        .count();
    let held: Vec<String> = {
        let mut v: Vec<usize> = trace.iter().map(|p| p.level).collect();
        v.dedup();
        v.iter().map(|l| format!("RL{l}")).collect()
    };
    let mut s = Section::new(
        TITLE,
        format!(
            "The thesis ends by suggesting model-predictive control for the transitions \
             between recruitment levels. `controller.mode` = 4 (models `control::mpc`) \
             re-plans every 20 ms over 0.4 s on a model the controller owns (the reduced \
             arm of Eq 3.2, the force law, fill volumes, the orifice flow of Eq 3.4 limited \
             by the supply, the buckled unit's fill lag): it enumerates stay / recruit / \
             release at step 0 or 4 of 8, solves each plan's valve QP with Clarabel for \
             tracking, adds the plan's fluid energy from the rail (1e-5 rad^2 s/J) and \
             3e-4 rad^2 s per shift, and commits the cheapest plan's first move; the valve \
             commands are refreshed at 1 kHz. The plant is the full simulation, so the \
             model's errors are real; `mpc_load+10%` / `mpc_load-10%` misjudge the load, \
             `mpc_no_arm_weight` does not know the arm's own 4.50 N m. The lift is \
             chapter 2's (1/4 Hz, -25..+5 deg, 827 kPa rig pump, {} measured cycle(s) \
             after the start-up ramp and one cycle); the others run the thesis's variable \
             recruitment (`pi_prefill`: pre-fill from 70 %), `pi_p_ff` the chapter 3 \
             simulated tuning, `pi_p_ff_hw` the hardware ultimate-gain set of the shipped \
             scenarios, the baseline.\n\n\
             These rows are predictions with no thesis value (kind `{KIND}`): they are \
             not band rows and do not change the counts of predictions above or the ledger. Solve \
             times are wall clock on the machine that made this report and vary with its \
             load.\n\n{}\n\
             Goal (against `{}`): {}.",
            o.cycles,
            table(&rows),
            BASELINE.name(),
            goal(&rows)
        ),
    );
    s.figure(
        FIGURE,
        "Model-predictive recruitment: one 6.80 kg lift cycle, angle and level",
        format!(
            "One cycle after settling, sampled every 10 ms: reference and arm angle (top), \
             the level held and the level the chosen plan holds at the end of its 0.4 s \
             horizon (bottom). Levels held: {}; {shifts_in_trace} shifts and \
             {plan_changes} changes of the planned level in the cycle. With the shift \
             weight of 3e-4 rad^2 s the MPC finds one level that lifts the whole cycle \
             cheaper than shifting, so there is no buckled unit to fill and no upshift \
             plateau (the thesis's machine shifts on pressure thresholds instead). Where the \
             held level works near its supply limit the error sits at the top of the \
             cycle: the arm overshoots the reversal and wobbles on the way down, which the \
             plan's stiff-oil model does not predict.",
            held.join(" -> ")
        ),
    );
    if !reduced {
        s.intro.push_str(&format!(
            "\n\nThe chapter 3 sines (sec 3.5.1: the SEM on the ideal 7.6 bar supply, \
             4.54 kg, 10 deg peak to peak about 0 deg; two periods after 4 + 2/f s). One \
             level, so nothing to plan: this is the MPC as a tracking controller against \
             the cascade.\n\n{}",
            sines_table()?
        ));
    }
    Ok(s)
}
