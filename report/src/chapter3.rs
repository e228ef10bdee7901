//! Chapter 3: angular position control (PI, PI + feedforward, cascaded PI-P +
//! feedforward) through the testbed's `ch3_sine_*` and `ch3_step_*` scenarios: Bode
//! magnitude, phase lag and RMS error 1/8..1 Hz (Fig 3.8-3.11), the smooth step of Eq 3.9
//! (Fig 3.12, Table 3.2) and the pressure ratio and valve commands at 1 Hz (Fig 3.13).

use crate::band::{Row, Stated};
use crate::error::Result;
use crate::ledger::Kind;
use crate::runs::{Run, find};
use crate::section::{Claim, Section, yes_no};
use hydromuscle_models::studies::disturbance_rejection::{LoadStepResponse, SupplyDropResponse};
use hydromuscle_signal::step::{Step, StepMetrics};
use hydromuscle_signal::{DisturbanceMetrics, Trace, bandwidth_3db};
use hydromuscle_testbed::run::timeseries::columns;
use hydromuscle_testbed::view::palette;
use hydromuscle_testbed::view::plot::{Figure, Panel, Series};
use std::path::Path;

/// The controllers: scenario suffix and the thesis's name.
pub const CONTROLLERS: [(&str, &str); 3] = [("pi", "PI"), ("piff", "PI+FF"), ("pipff", "PI-P+FF")];

/// Table 3.2 per controller: rise (0 -> 100 %) s, delay s, settling (5 %) s, overshoot %.
pub const TABLE_3_2: [[f64; 4]; 3] = [
    [0.88, 0.26, 7.52, 22.8],
    [0.61, 0.13, 7.38, 13.8],
    [0.27, 0.16, 1.81, 20.3],
];

/// Sine scenario name for `k`/8 Hz and a controller suffix.
pub fn sine_name(k: usize, controller: &str) -> String {
    format!("ch3_sine_{k}of8Hz_{controller}")
}

/// Step scenario name of a controller suffix.
pub fn step_name(controller: &str) -> String {
    format!("ch3_step_{controller}")
}

/// Table 3.2's metrics (`hydromuscle_signal::step`) of an angle response `y` to a
/// reference `r` on times `t` (deg): the step the sampled reference makes (rise time
/// from its 1 % point, the other times from its 50 % crossing); `None` when the
/// reference does not step.
pub fn table_3_2(t: &[f64], y: &[f64], r: &[f64]) -> Option<StepMetrics> {
    let step = Step::from_reference(Trace::new("reference_deg", t, r).ok()?, 1e-9)?;
    Some(StepMetrics::table_3_2(
        &step,
        Trace::new("angle_deg", t, y).ok()?,
    ))
}

/// One tested frequency: (Hz, magnitude dB, phase lag deg, RMS error deg).
pub type BodePoint = (f64, f64, f64, f64);

/// Frequency response of one controller, by rising frequency.
pub type Bode = Vec<BodePoint>;

/// The -3 dB bandwidth of one controller's Bode data
/// (`hydromuscle_signal::bandwidth_3db`: the first crossing of -3 dB, interpolated
/// linearly in frequency; infinite when above -3 dB over the tested range).
pub fn bandwidth(bode: &Bode) -> f64 {
    bandwidth_3db(bode.iter().map(|&(f, m, ..)| (f, m)))
}

/// The qualitative claims of chapter 3 the tests assert.
#[derive(Clone, Debug, PartialEq)]
pub struct Chapter3Claims {
    /// Bode data per controller (PI, PI+FF, PI-P+FF).
    pub bode: [Bode; 3],
    /// Bandwidth per controller, Hz (infinite: above the tested range).
    pub bandwidth: [f64; 3],
    /// Step metrics per controller.
    pub step: [Option<StepMetrics>; 3],
    /// Response to the load step during a hold per controller (angle in rad).
    pub disturbance: Vec<DisturbanceMetrics>,
    /// Tracking at 1/4 Hz with the pump 10 % low, per controller.
    pub supply_drop: Vec<SupplyDropResponse>,
}

impl Chapter3Claims {
    /// PI lags more than both feedforward controllers at every tested frequency.
    pub fn pi_has_largest_lag(&self) -> bool {
        let [pi, ff, pp] = &self.bode;
        !pi.is_empty()
            && pi
                .iter()
                .zip(ff)
                .zip(pp)
                .all(|((a, b), c)| a.2 > b.2 && a.2 > c.2)
    }

    /// PI has the lowest -3 dB bandwidth.
    pub fn pi_has_lowest_bandwidth(&self) -> bool {
        let [a, b, c] = self.bandwidth;
        a.is_finite() && a < b && a < c
    }

    /// Feedforward removes most of the lag: both feedforward controllers lag less than
    /// half of PI's lag at every tested frequency.
    pub fn feedforward_removes_most_lag(&self) -> bool {
        let [pi, ff, pp] = &self.bode;
        !pi.is_empty()
            && pi
                .iter()
                .zip(ff)
                .zip(pp)
                .all(|((a, b), c)| b.2.abs() < 0.5 * a.2 && c.2.abs() < 0.5 * a.2)
    }

    /// PI-P+FF settles (5 %) before the other two (an unsettled run counts as never).
    pub fn pipff_settles_fastest(&self) -> bool {
        let t = |k: usize| {
            self.step[k]
                .and_then(|s| s.settling_time)
                .unwrap_or(f64::INFINITY)
        };
        t(2).is_finite() && t(2) < t(0) && t(2) < t(1)
    }

    /// PI-P+FF rejects the load step during a hold best (smaller peak deviation and
    /// integral absolute error than PI and PI+FF).
    pub fn pipff_rejects_load_step_best(&self) -> bool {
        crate::disturbance::cascade_rejects_best(&self.disturbance)
    }

    /// PI-P+FF's tracking suffers least when the pump's pressure drops (a disturbance
    /// inside its inner loop).
    pub fn pipff_rejects_supply_drop_best(&self) -> bool {
        crate::disturbance::cascade_rejects_supply_drop_best(&self.supply_drop)
    }

    /// The claims as report rows of the claims table.
    pub fn claims(&self) -> Vec<Claim> {
        vec![
            Claim::new(
                "claim.ch3.pi_has_largest_lag",
                "PI has the largest phase lag (ch 3)",
                self.pi_has_largest_lag(),
            ),
            Claim::new(
                "claim.ch3.pi_has_lowest_bandwidth",
                "PI has the lowest bandwidth (ch 3)",
                self.pi_has_lowest_bandwidth(),
            ),
            Claim::new(
                "claim.ch3.feedforward_removes_most_lag",
                "feedforward removes most of the lag (ch 3)",
                self.feedforward_removes_most_lag(),
            ),
            Claim::new(
                "claim.ch3.pipff_settles_fastest",
                "PI-P+FF settles fastest (ch 3)",
                self.pipff_settles_fastest(),
            ),
            Claim::new(
                "claim.ch3.pipff_rejects_load_step_best",
                "PI-P+FF rejects a load step best (ch 3, Table 3.2: good vs fair)",
                self.pipff_rejects_load_step_best(),
            ),
            Claim::new(
                "claim.ch3.pipff_rejects_supply_drop_best",
                "PI-P+FF rejects a supply pressure drop best (ch 3, Table 3.2: good vs fair)",
                self.pipff_rejects_supply_drop_best(),
            ),
        ]
    }
}

/// Reads chapter 3's runs (sines at `sine_eighths` x 1/8 Hz, the three steps), runs the
/// load step during a hold on the models' closed loop, and writes the figures into
/// `figures`.
pub fn chapter3(
    figures: &Path,
    runs: &[Run],
    sine_eighths: &[usize],
) -> Result<(Section, Chapter3Claims)> {
    let mut s = Section::new(
        "Chapter 3: PI, feedforward and cascaded PI-P control",
        "Testbed scenarios `ch3_sine_<k>of8Hz_<controller>` (10 deg peak-to-peak about 0 deg, \
         4.54 kg, 7.6 bar, all motor units on one valve, two warm-up cycles then the measured \
         ones) and `ch3_step_<controller>` (Eq 3.9). Magnitude and phase come from \
         least-squares sine fits of angle and reference at the reference frequency \
         (testbed `SineResponse`); Table 3.2's metrics are computed here from the time \
         series in the thesis's definitions (0 -> 100 % rise, 5 % settling). Fig 3.6's \
         identification is rerun on the models' closed loop (`report::identification`: the \
         oil content of the six fibers vs the arm angle while PI+FF lifts 4.54 kg at 7.6 \
         bar, least squares on Eq 3.8). Not covered: Fig 3.7 (flow gain vs supply pressure, \
         c_v): the valve model is parameterised with the thesis's identified c_v = 1.34 \
         Lpm/V/sqrt(bar), so refitting its own static flow law would only return that \
         number; `identification::flow_coefficient` is tested on noisy data in \
         `models/tests/studies_identification.rs`.",
    );
    let bode = bode_of(runs, sine_eighths)?;
    let bw = [
        bandwidth(&bode[0]),
        bandwidth(&bode[1]),
        bandwidth(&bode[2]),
    ];
    figure_bode(figures, &bode)?;
    let step = figure_step(figures, runs)?;
    let max_command = figure_ratio(figures, runs, sine_eighths)?;

    // Table 3.2's disturbance rejection: a load step during a hold (models' closed loop)
    let load_steps = crate::disturbance::load_step_runs()?;
    crate::disturbance::figure(figures, &load_steps)?;
    let supply_drops = crate::disturbance::supply_drop_runs()?;
    let claims = Chapter3Claims {
        bode,
        bandwidth: bw,
        step,
        disturbance: load_steps.iter().map(|r| r.metrics).collect(),
        supply_drop: supply_drops,
    };
    s.figure(
        "fig3_11_bode.png",
        "Fig 3.8-3.11: Bode magnitude, phase and RMS error of the three controllers",
        prose_bode(&claims),
    );
    s.figure(
        "fig3_12_step.png",
        "Fig 3.12: smooth step (Eq 3.9), angle and valve command",
        prose_step(&claims),
    );
    if figures.join("fig3_13_ratio.png").is_file() {
        s.figure(
            "fig3_13_ratio.png",
            "Fig 3.13: ratio of muscle to supply pressure and valve commands at 1 Hz",
            "The feedforward controllers drive the pressure ratio over a wider range with a \
             larger, earlier valve command than PI, whose command grows only with the \
             accumulated error.",
        );
    }

    s.figure(
        "table3_2_disturbance.png",
        "Table 3.2 disturbance rejection: a +2.27 kg load step while holding 0 deg (models' closed loop, hardware gain set)",
        prose_disturbance(&claims, &load_steps),
    );

    s.rows = rows(&claims, &max_command, sine_eighths)?;
    Ok((s, claims))
}

/// Bode points per controller from the sine runs' fits (frequency, magnitude, lag, RMS).
fn bode_of(runs: &[Run], sine_eighths: &[usize]) -> Result<[Bode; 3]> {
    let mut bode: [Bode; 3] = Default::default();
    for (c, (suffix, _)) in CONTROLLERS.iter().enumerate() {
        for &k in sine_eighths {
            let r = find(runs, &sine_name(k, suffix))?;
            if let (Some(sr), Some(rms)) =
                (&r.summary.sine_response, r.summary.rms_tracking_error_deg)
            {
                bode[c].push((sr.frequency, sr.magnitude_db, sr.phase_lag_deg, rms));
            }
        }
    }
    Ok(bode)
}

/// Fig 3.11: Bode magnitude, phase and RMS error.
fn figure_bode(figures: &Path, bode: &[Bode; 3]) -> Result<()> {
    let panel = |label: &str, f: &dyn Fn(&BodePoint) -> f64| {
        let mut p = Panel::new(label);
        for (c, (_, name)) in CONTROLLERS.iter().enumerate() {
            let colour = palette::CONTROLLERS[c];
            p = p.series(Series::line(*name, bode[c].iter().map(|x| (x.0, f(x)))).rgb(colour));
            p = p.series(Series::points("", bode[c].iter().map(|x| (x.0, f(x)))).rgb(colour));
        }
        p
    };
    Figure::new(
        "Fig 3.11: Bode magnitude, phase and RMS error, 1/8..1 Hz",
        "frequency (Hz)",
    )
    .panel(panel("magnitude (dB)", &|x| x.1))
    .panel(panel("phase (deg)", &|x| -x.2))
    .panel(panel("RMS error (deg)", &|x| x.3))
    .save_png(&figures.join("fig3_11_bode.png"))?;
    Ok(())
}

/// Fig 3.12: the step runs' angle and valve command; returns Table 3.2's metrics per
/// controller.
fn figure_step(figures: &Path, runs: &[Run]) -> Result<[Option<StepMetrics>; 3]> {
    let mut step: [Option<StepMetrics>; 3] = [None; 3];
    let mut ang = Panel::new("arm angle (deg)");
    let mut valve = Panel::new("valve command (V)");
    for (c, (suffix, name)) in CONTROLLERS.iter().enumerate() {
        let r = find(runs, &step_name(suffix))?;
        let ts = r.timeseries()?;
        let (t, y, rr) = (
            ts.require(columns::TIME)?,
            ts.require(columns::ANGLE)?,
            ts.require(columns::REFERENCE)?,
        );
        let from = r.scenario.measure_from;
        let i0 = t.iter().position(|x| *x >= from).unwrap_or(0);
        let rd: Vec<f64> = rr.to_vec();
        step[c] = table_3_2(&t[i0..], &y[i0..], &rd[i0..]);
        if c == 0 {
            ang = ang.series(
                Series::dashed(
                    "reference",
                    t[i0..].iter().copied().zip(rd[i0..].iter().copied()),
                )
                .rgb(palette::REFERENCE),
            );
        }
        ang = ang.series(
            Series::line(*name, t[i0..].iter().copied().zip(y[i0..].iter().copied()))
                .rgb(palette::CONTROLLERS[c]),
        );
        if let Some(v) = ts.column(&columns::unit_valve_command(1)) {
            valve = valve.series(
                Series::line(*name, t[i0..].iter().copied().zip(v[i0..].iter().copied()))
                    .rgb(palette::CONTROLLERS[c]),
            );
        }
    }
    let mut fig = Figure::new("Fig 3.12: smooth step response (Eq 3.9)", "time (s)").panel(ang);
    if !valve.series.is_empty() {
        fig = fig.panel(valve);
    }
    fig.save_png(&figures.join("fig3_12_step.png"))?;
    Ok(step)
}

/// Fig 3.13: pressure ratio and valve commands of the 1 Hz runs (when run); returns the
/// largest valve command per controller, or why there is none.
fn figure_ratio(
    figures: &Path,
    runs: &[Run],
    sine_eighths: &[usize],
) -> Result<[std::result::Result<f64, String>; 3]> {
    let mut max_command: [std::result::Result<f64, String>; 3] = [
        Err("no 1 Hz run".into()),
        Err("no 1 Hz run".into()),
        Err("no 1 Hz run".into()),
    ];
    if sine_eighths.contains(&8) {
        let mut ratio = Panel::new("P_1 / P_S");
        let mut cmd = Panel::new("valve command (V)");
        for (c, (suffix, name)) in CONTROLLERS.iter().enumerate() {
            let r = find(runs, &sine_name(8, suffix))?;
            let ts = r.timeseries()?;
            let t = ts.require(columns::TIME)?;
            if let (Some(p), Some(ps)) = (
                ts.column(&columns::unit_pressure(1)),
                ts.column(columns::SUPPLY_PRESSURE),
            ) {
                ratio = ratio.series(
                    Series::line(
                        *name,
                        t.iter()
                            .zip(p.iter().zip(ps))
                            .filter(|(x, _)| **x >= r.scenario.measure_from)
                            .map(|(x, (p, s))| (*x, p / s)),
                    )
                    .rgb(palette::CONTROLLERS[c]),
                );
            }
            max_command[c] = match ts.column(&columns::unit_valve_command(1)) {
                None => Err("the run records no valve command".into()),
                Some(v) => Ok(t
                    .iter()
                    .zip(v)
                    .filter(|(x, _)| **x >= r.scenario.measure_from)
                    .map(|(_, v)| v.abs())
                    .fold(0.0, f64::max)),
            };
            if let Some(v) = ts.column(&columns::unit_valve_command(1)) {
                cmd = cmd.series(
                    Series::line(
                        *name,
                        t.iter()
                            .zip(v)
                            .filter(|(x, _)| **x >= r.scenario.measure_from)
                            .map(|(x, v)| (*x, *v)),
                    )
                    .rgb(palette::CONTROLLERS[c]),
                );
            }
        }
        if !ratio.series.is_empty() && !cmd.series.is_empty() {
            Figure::new(
                "Fig 3.13: pressure ratio and valve commands at 1 Hz",
                "time (s)",
            )
            .panel(ratio)
            .panel(cmd)
            .save_png(&figures.join("fig3_13_ratio.png"))?;
        }
    }
    Ok(max_command)
}

/// The Bode figure's paragraph: bandwidths and the lag claims.
fn prose_bode(claims: &Chapter3Claims) -> String {
    let bw = claims.bandwidth;
    let bw_text = |b: f64| {
        if b.is_finite() {
            format!("{b:.2} Hz")
        } else {
            "above 1 Hz".into()
        }
    };
    format!(
        "-3 dB bandwidth: PI {}, PI+FF {}, PI-P+FF {} (thesis: about 3/8 Hz, > 1 Hz, > 1 Hz). \
         PI lags most at every frequency — {}; feedforward removes most of the lag (both \
         feedforward controllers below half of PI's lag everywhere) — {}. The feedforward \
         term supplies the flow the muscles' volume change needs (Eq 3.6-3.8), so the PI \
         loop only corrects the residual; without it the integrator must build the valve \
         command from the error, which is the lag.",
        bw_text(bw[0]),
        bw_text(bw[1]),
        bw_text(bw[2]),
        yes_no(claims.pi_has_largest_lag()),
        yes_no(claims.feedforward_removes_most_lag())
    )
}

/// The step figure's paragraph: Table 3.2's metrics per controller.
fn prose_step(claims: &Chapter3Claims) -> String {
    let st_text = |c: usize| {
        claims.step[c].map_or("no step".into(), |m| {
            format!(
                "rise {}, settling {}, overshoot {:.1} %",
                m.rise_time.map_or("never".into(), |x| format!("{x:.2} s")),
                m.settling_time
                    .map_or("not settled".into(), |x| format!("{x:.2} s")),
                m.overshoot_percent
            )
        })
    };
    format!(
        "PI: {}; PI+FF: {}; PI-P+FF: {}. PI-P+FF settles fastest (thesis: yes) — {}. \
         The inner pressure loop turns the valve into a pressure source, so the outer loop \
         no longer waits for the muscle to fill.",
        st_text(0),
        st_text(1),
        st_text(2),
        yes_no(claims.pipff_settles_fastest())
    )
}

/// The disturbance figure's paragraph: the load step during a hold and the supply drop.
fn prose_disturbance(claims: &Chapter3Claims, load_steps: &[LoadStepResponse]) -> String {
    let cascade_softer = claims.disturbance.len() == 3
        && claims.disturbance[2].peak_deviation.abs() > claims.disturbance[0].peak_deviation.abs();
    format!(
        "{}. PI-P+FF rejects the step best (thesis: good vs fair, fair) — {}. PI and \
         PI+FF share their gains and the feedforward is zero during a hold, so they \
         respond alike, as sec 3.6 says. The held arm barely moves: with the valve \
         near null the trapped oil is a stiff spring, and the integral restores the \
         angle.{} The thesis does not say which disturbance it judged; a cascade \
         classically rejects disturbances inside its inner loop (sec 3.3.3 after \
         Marlin), such as the pump's pressure, which drops about 10 % at peak flow \
         (sec 2.6.2). With the pump 10 % below the pressure the gains and the \
         feedforward assume, tracking 1/4 Hz: {}. PI-P+FF rejects the supply drop \
         best — {}.",
        crate::disturbance::describe(load_steps),
        yes_no(claims.pipff_rejects_load_step_best()),
        if cascade_softer {
            " The cascade deviates more: its inner loop holds the pressure at the outer \
             loop's reference, so when the load raises the muscle pressure it bleeds \
             oil first, and against a load step the pressure loop softens the arm."
        } else {
            ""
        },
        crate::disturbance::describe_supply_drop(&claims.supply_drop),
        yes_no(claims.pipff_rejects_supply_drop_best())
    )
}

/// The kind of the PI's 1 Hz magnitude: the one point the hardware gain set was
/// identified from.
pub fn hardware_gain_fit() -> Kind {
    Kind::fitted(
        "the hardware gain set's ultimate gain Ku_hw of the chapter 3 PI was identified \
         from this point (bisection on the models' chapter 3 PI loop at Pu_hw, -11 dB at \
         1 Hz; studies::hardware_ultimate)",
        &[("hardware_gains", "ultimate_gain")],
    )
}

/// Chapter 3's rows: the Bode and RMS numbers of sec 3.5, Table 3.2, Fig 3.13's command
/// bound, the disturbance ratios, the rig's 578 N and the Fig 3.6 braid angle.
fn rows(
    claims: &Chapter3Claims,
    max_command: &[std::result::Result<f64, String>; 3],
    sine_eighths: &[usize],
) -> Result<Vec<Row>> {
    let mut rows = tracking_rows(claims, sine_eighths);
    rows.extend(table_3_2_rows(claims));
    rows.extend(command_rows(max_command));
    rows.extend(crate::disturbance::rows(&claims.disturbance));
    rows.extend(crate::disturbance::supply_drop_rows(&claims.supply_drop));
    rows.push(crate::chapter2_rows::static_tension_row(
        "ch3.rig.static_tension_4.54kg",
        4.54,
        578.0,
        "sec 3.2",
    )?);
    rows.push(crate::identification::braid_angle_row()?);
    Ok(rows)
}

/// Sec 3.5's tracking rows: the PI's lag and magnitude, the bandwidths and RMS errors.
fn tracking_rows(claims: &Chapter3Claims, sine_eighths: &[usize]) -> Vec<Row> {
    let at = |c: usize, f: f64| claims.bode[c].iter().find(|x| (x.0 - f).abs() < 1e-9);
    let lag_at = |c: usize, f: f64| at(c, f).map(|x| x.2);
    let mag_at = |c: usize, f: f64| at(c, f).map(|x| x.1);
    let no_sine = |f: &str| format!("no sine fit at {f} (run missing or not a sine)");
    let rms_max = claims.bode[0].iter().map(|x| x.3).fold(f64::NAN, f64::max);
    let median = |c: usize| {
        let mut v: Vec<f64> = claims.bode[c].iter().map(|x| x.3).collect();
        v.sort_by(f64::total_cmp);
        (!v.is_empty()).then(|| v[v.len() / 2])
    };
    let tested = format!(
        "{} of 1/8..1 Hz",
        sine_eighths
            .iter()
            .map(|k| format!("{k}/8"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let bw = claims.bandwidth;
    vec![
        Row::new(
            "ch3.pi.phase_lag_0.25hz",
            "PI phase lag at 1/4 Hz",
            "sec 3.5.1, Fig 3.8 (a)",
            Stated::About(67.0),
            "deg",
        )
        .maybe(lag_at(0, 0.25), no_sine("1/4 Hz"))
        .digits(1),
        Row::new(
            "ch3.pi.magnitude_1hz",
            "PI magnitude at 1 Hz (about 28 % of the reference amplitude, sec 3.5.1)",
            "sec 3.5.1-3.5.2, Fig 3.8 (b), 3.11",
            Stated::About(-11.0),
            "dB",
        )
        .maybe(mag_at(0, 1.0), no_sine("1 Hz"))
        .digits(1)
        .kind(hardware_gain_fit()),
        Row::new(
            "ch3.pi.bandwidth",
            "PI -3 dB bandwidth",
            "sec 3.5.2, Table 3.2",
            Stated::About(0.375),
            "Hz",
        )
        .value(bw[0]),
        Row::new(
            "ch3.piff.bandwidth",
            "PI+FF -3 dB bandwidth",
            "Table 3.2",
            Stated::Above(1.0),
            "Hz",
        )
        .value(bw[1]),
        Row::new(
            "ch3.pipff.bandwidth",
            "PI-P+FF -3 dB bandwidth",
            "Table 3.2",
            Stated::Above(1.0),
            "Hz",
        )
        .value(bw[2]),
        Row::new(
            "ch3.pi.rms_error_max",
            format!("PI largest RMS error over {tested}"),
            "sec 3.5.2, Fig 3.11 (b)",
            Stated::Above(4.0),
            "deg",
        )
        .maybe(rms_max.is_finite().then_some(rms_max), "no PI sine run"),
        Row::new(
            "ch3.piff.rms_error_median",
            format!("PI+FF median RMS error over {tested}"),
            "sec 3.5.2, Fig 3.11 (b)",
            Stated::Below(1.0),
            "deg",
        )
        .maybe(median(1), "no PI+FF sine run"),
        Row::new(
            "ch3.pipff.rms_error_median",
            format!("PI-P+FF median RMS error over {tested}"),
            "sec 3.5.2, Fig 3.11 (b)",
            Stated::Below(1.0),
            "deg",
        )
        .maybe(median(2), "no PI-P+FF sine run"),
    ]
}

/// Table 3.2's step metrics per controller.
fn table_3_2_rows(claims: &Chapter3Claims) -> Vec<Row> {
    let mut rows = Vec::new();
    let names = [
        (
            "rise",
            "rise time (0 -> 100 %)",
            "s",
            "never reaches the target",
        ),
        ("delay", "delay time", "s", "never reaches 50 % of the step"),
        (
            "settling",
            "settling time (5 %)",
            "s",
            "not settled within 5 % by the end of the run",
        ),
        ("overshoot", "max overshoot", "%", ""),
    ];
    for (c, (suffix, name)) in CONTROLLERS.iter().enumerate() {
        let m = claims.step[c];
        let ours = [
            m.and_then(|m| m.rise_time),
            m.and_then(|m| m.delay_time),
            m.and_then(|m| m.settling_time),
            m.map(|m| m.overshoot_percent),
        ];
        for (k, (id, what, unit, why)) in names.iter().enumerate() {
            let why = if m.is_none() {
                "the run's reference does not step"
            } else {
                why
            };
            rows.push(
                Row::new(
                    format!("ch3.table_3_2.{suffix}.{id}"),
                    format!("{name} {what}"),
                    "Table 3.2",
                    Stated::Plain(TABLE_3_2[c][k]),
                    *unit,
                )
                .maybe(ours[k], why),
            );
        }
    }
    rows
}

/// Fig 3.13's bound on the valve command at 1 Hz per controller.
fn command_rows(max_command: &[std::result::Result<f64, String>; 3]) -> Vec<Row> {
    let mut rows = Vec::new();
    for (c, (suffix, name)) in CONTROLLERS.iter().enumerate() {
        rows.push(
            Row::new(
                format!("ch3.fig3_13.{suffix}.max_command_1hz"),
                format!("{name} largest valve command, 1 Hz sine"),
                "sec 3.6, Fig 3.13 (b)",
                Stated::Below(1.5),
                "V",
            )
            .maybe(
                max_command[c].clone().ok(),
                max_command[c].clone().err().unwrap_or_default(),
            ),
        );
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fitted row names preset values that exist (a renamed key fails here, in
    /// every `cargo test`, not only in the reduced report that needs the FMUs).
    #[test]
    fn the_fitted_row_names_existing_preset_values() {
        let k = hardware_gain_fit();
        assert_eq!(k.name(), "fitted");
        let f = k.fixes().unwrap();
        assert!(!f.presets.is_empty());
        f.render().unwrap_or_else(|e| panic!("{e}"));
    }

    #[test]
    fn bandwidth_reads_the_magnitude_column() {
        // the lag column (third) would cross -3 between the points; the magnitude does
        // not, and crosses between the second and third point
        let b: Bode = vec![
            (0.25, 0.0, 0.0, 9.0),
            (0.5, -1.0, -10.0, 9.0),
            (0.75, -5.0, -10.0, 9.0),
        ];
        assert!((bandwidth(&b) - 0.625).abs() < 1e-12, "{}", bandwidth(&b));
    }

    #[test]
    fn table_3_2_needs_a_stepping_reference_of_the_same_length() {
        let t: Vec<f64> = (0..3000).map(|k| k as f64 * 1e-3).collect();
        let r: Vec<f64> = t
            .iter()
            .map(|&t| if t >= 1.0 { 5.0 } else { -5.0 })
            .collect();
        let late: Vec<f64> = t
            .iter()
            .map(|&t| if t >= 1.2 { 5.0 } else { -5.0 })
            .collect();
        let m = table_3_2(&t, &late, &r).unwrap();
        assert!((m.delay_time.unwrap() - 0.2).abs() < 1e-9, "{m:?}");
        assert_eq!(
            m.settling_time.map(|s| (s - 0.199).abs() < 1e-9),
            Some(true),
            "{m:?}"
        );
        assert!(table_3_2(&t, &late, &late[..10]).is_none());
        assert!(table_3_2(&t, &late, &vec![1.0; 3000]).is_none());
    }
}
