//! Chapter 2's comparison rows, each with its kind: Eq 2.6 (identities of a closed
//! form), the rig's geometry and the oil (identities of the derived inputs, calibrated),
//! the lift efficiencies of sec 2.6-2.7, the per-level VR/SEM ratios of sec 2.6.2, and
//! Table 2.2 (calibrated: the bundle's force constants and the arm's moment were fitted
//! to its cells). The thesis's own model curve of Fig 2.16 evaluated on our presets, and
//! its refill-aware version, are `check` rows: our simulation beside a formula on our own
//! parameters, not a prediction of a number the thesis measured.

use crate::band::{Row, Stated};
use crate::error::Result;
use crate::ledger::Kind;
use hydromuscle_models::physics::arm::ArmParams;
use hydromuscle_models::physics::bundle::BundleParams;
use hydromuscle_models::physics::fluid::{FluidParams, RIG_PRESSURE};
use hydromuscle_models::studies::operating_efficiency::{
    average_operating_efficiency, levels_for_average_efficiency,
};
use hydromuscle_models::units::deg;

/// The five loads of sec 2.6.1, kg, as the scenario names spell them.
pub const LOADS: [(&str, f64); 5] = [
    ("0.00", 0.0),
    ("2.27", 2.27),
    ("4.54", 4.54),
    ("6.80", 6.80),
    ("9.07", 9.07),
];

/// Table 2.2: share of the cycle in RL1, RL2, RL3 per load, %.
pub const TABLE_2_2: [[f64; 3]; 5] = [
    [100.0, 0.0, 0.0],
    [100.0, 0.0, 0.0],
    [27.0, 73.0, 0.0],
    [0.0, 57.0, 43.0],
    [0.0, 34.0, 66.0],
];

/// The highest recruitment level the thesis's bundle uses at load `i` of [`LOADS`]
/// (Table 2.2), and the VR/SEM efficiency ratio sec 2.6.2 expects there: 3x in RL1,
/// 1.5x in RL2, 1x in RL3 (the SEM is RL3 all the time, Eq 2.18's volume scales with the
/// level).
pub fn expected_ratio(i: usize) -> (usize, f64) {
    let top = TABLE_2_2[i].iter().rposition(|&x| x > 0.0).unwrap_or(0) + 1;
    (top, 3.0 / top as f64)
}

/// What the rows compare.
#[derive(Clone, Copy, Debug)]
pub struct Chapter2Numbers<'a> {
    /// (load kg, SEM efficiency, VR efficiency) of the testbed lifts.
    pub lifts: &'a [(f64, Option<f64>, Option<f64>)],
    /// (load kg, VR, SEM): the thesis's model of Fig 2.16 (Eq 2.21 + 2.18 + 2.9) on the
    /// presets; `None` where no level lifts the load.
    pub model: &'a [(f64, Option<f64>, Option<f64>)],
    /// (load kg, VR): the same model with each released unit refilled from vented every
    /// cycle (`RecruitmentStudy::arm_cycle_with_refill`).
    pub refill_model: &'a [(f64, Option<f64>)],
    /// Share of the VR lift's cycle per level (index = level), per load.
    pub levels: &'a [Option<Vec<f64>>],
    /// SEM phase lag at 4.54 kg, deg.
    pub sem_lag_4_54: Option<f64>,
}

/// The rig's static tension of the load alone, `m g L / R`, N (the part the 578 N and
/// 1157 N of sec 3.2 / 2.6.1 state; independent of any moment of the arm itself).
pub fn load_tension(mass: f64) -> Result<f64> {
    let a = ArmParams::rig(mass)?;
    Ok(a.load_mass * a.gravity * a.load_distance / a.lever_arm)
}

/// The calibrated row of a static tension the rig's load distance was derived from.
pub fn static_tension_row(id: &str, mass: f64, tension: f64, source: &str) -> Result<Row> {
    Ok(Row::new(
        id,
        format!("static bundle tension of the {mass:.2} kg load, m g L / R"),
        source,
        Stated::About(tension),
        "N",
    )
    .value(load_tension(mass)?)
    .digits(0)
    .kind(Kind::calibrated(
        "the load distance L was derived from 578 N at 4.54 kg (sec 3.2) and 1157 N at \
         9.07 kg (sec 2.6.1) with F = m g L / R",
        &[
            ("arm_rig", "arm.load_distance"),
            ("arm_rig", "arm.lever_arm"),
        ],
    )))
}

fn eq26() -> Kind {
    Kind::calibrated(
        "identity: Eq 2.6 is a closed form with no model parameter (throttling only)",
        &[],
    )
}

fn which_levels() -> Kind {
    Kind::calibrated(
        "Table 2.2: the bundle's contraction constants and the arm's own moment were \
         fitted by least squares to Table 2.2's 15 cells with the SEM's 39 % average (sec \
         2.7) and sec 2.6.1's 827 kPa lifting 9.07 kg to +5 deg (models \
         studies::rig_calibration)",
        &[
            ("silicone_bundle_force", "contraction.kappa_f"),
            ("silicone_bundle_force", "contraction.kappa_eps"),
            ("arm_rig", "arm.arm_mass"),
        ],
    )
}

/// Every number chapter 2 states, beside ours.
pub fn rows(n: &Chapter2Numbers) -> Result<Vec<Row>> {
    let mut rows = eq26_rows()?;
    rows.extend(rig_rows()?);
    rows.extend(average_rows(n));
    rows.extend(per_load_rows(n));
    rows.extend(table_2_2_rows(n));
    Ok(rows)
}

/// Eq 2.6's numbers (sec 2.2.4): identities of the closed form.
fn eq26_rows() -> Result<Vec<Row>> {
    Ok(vec![
        Row::new(
            "ch2.eq2_6.n1",
            "Eq 2.6, n = 1",
            "sec 2.2.4, Fig 2.4",
            Stated::Plain(50.0),
            "%",
        )
        .value(100.0 * average_operating_efficiency(1)?)
        .digits(1)
        .kind(eq26()),
        Row::new(
            "ch2.eq2_6.n3",
            "Eq 2.6, n = 3",
            "sec 2.2.4, 2.7, Fig 2.4",
            Stated::Plain(69.4),
            "%",
        )
        .value(100.0 * average_operating_efficiency(3)?)
        .digits(1)
        .kind(eq26()),
        Row::new(
            "ch2.eq2_6.n10",
            "Eq 2.6, n = 10",
            "sec 2.2.4",
            Stated::Above(85.0),
            "%",
        )
        .value(100.0 * average_operating_efficiency(10)?)
        .digits(1)
        .kind(eq26()),
        Row::new(
            "ch2.eq2_6.levels_for_95pct",
            "levels for 95 % (Eq 2.6)",
            "sec 2.2.4",
            Stated::Plain(44.0),
            "",
        )
        .value(levels_for_average_efficiency(0.95)? as f64)
        .digits(0)
        .kind(eq26()),
        Row::new(
            "ch2.eq2_6.gain_n3_over_n1",
            "Eq 2.6 gain of 3 levels over 1 (the predicted VR - SEM)",
            "sec 2.2.4, 2.7",
            Stated::Plain(19.4),
            "points",
        )
        .value(100.0 * (average_operating_efficiency(3)? - average_operating_efficiency(1)?))
        .digits(1)
        .kind(eq26()),
    ])
}

/// The rig's strains and the load's tension (inputs the geometry was derived from) and
/// the oil's bulk modulus with entrained air.
fn rig_rows() -> Result<Vec<Row>> {
    let mut rows = Vec::new();
    // the rig: strains of the lift and the load's tension (inputs the geometry was
    // derived from)
    let arm = ArmParams::rig(9.07)?;
    let l0 = BundleParams::try_silicone_bundle()?.geometry.l0;
    let strain = |theta: f64| 100.0 * arm.stroke(deg(theta)) / l0;
    let geometry = || {
        Kind::calibrated(
            "the lever arm R and theta_0 were derived from these two strains with Eq 3.2",
            &[
                ("arm_rig", "arm.lever_arm"),
                ("arm_rig", "arm.theta0"),
                ("silicone_bundle_force", "geometry.l0"),
            ],
        )
    };
    rows.push(
        Row::new(
            "ch2.rig.strain_at_minus25deg",
            "bundle strain at -25 deg (Eq 3.2)",
            "sec 2.6.1",
            Stated::Plain(4.4),
            "%",
        )
        .value(strain(-25.0))
        .digits(1)
        .kind(geometry()),
    );
    rows.push(
        Row::new(
            "ch2.rig.strain_at_plus5deg",
            "bundle strain at +5 deg (Eq 3.2)",
            "sec 2.6.1",
            Stated::Plain(14.6),
            "%",
        )
        .value(strain(5.0))
        .digits(1)
        .kind(geometry()),
    );
    rows.push(static_tension_row(
        "ch2.rig.static_tension_9.07kg",
        9.07,
        1157.0,
        "sec 2.6.1",
    )?);
    // sec 2.2.2: "as little as 1% entrained air can result in a decrease in the
    // effective bulk modulus by 75%", at the rig's 7.6 bar
    let oil = BundleParams::try_silicone_bundle()?.fluid;
    let aerated = FluidParams {
        air_fraction: 0.01,
        ..oil.clone()
    };
    rows.push(
        Row::new(
            "ch2.fluid.bulk_modulus_drop_1pct_air",
            "effective bulk modulus drop with 1 % entrained air, 7.6 bar",
            "sec 2.2.2",
            Stated::Plain(75.0),
            "%",
        )
        .value(
            100.0
                * (1.0
                    - aerated.effective_bulk_modulus(RIG_PRESSURE)
                        / oil.effective_bulk_modulus(RIG_PRESSURE)),
        )
        .digits(1)
        .kind(Kind::calibrated(
            "the oil's liquid bulk modulus was chosen so that 1 % air (adiabatic bubbles) \
             lowers the effective modulus by 75 % at 7.6 bar",
            &[
                ("silicone_bundle", "fluid.liquid_bulk_modulus"),
                ("silicone_bundle", "fluid.polytropic_exponent"),
            ],
        )),
    );
    Ok(rows)
}

/// The lift efficiencies averaged over the five loads (sec 2.7, Fig 2.16).
fn average_rows(n: &Chapter2Numbers) -> Vec<Row> {
    let mut rows = Vec::new();
    // lift efficiencies: averages over the five loads
    let none_at = |k: usize| {
        n.lifts
            .iter()
            .filter(|x| [x.1, x.2][k].is_none())
            .map(|x| format!("{:.2} kg", x.0))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let avg = |k: usize| -> Option<f64> {
        let v: Option<Vec<f64>> = n.lifts.iter().map(|x| [x.1, x.2][k]).collect();
        v.filter(|v| !v.is_empty())
            .map(|v| v.iter().sum::<f64>() / v.len() as f64)
    };
    let why = |k: usize| format!("no efficiency from the lift at {}", none_at(k));
    let both = || format!("{}; {}", why(0), why(1));
    let (sem, vr) = (avg(0), avg(1));
    rows.push(
        Row::new(
            "ch2.lift_efficiency_avg.sem",
            "average lift efficiency, SEM",
            "sec 2.7, Fig 2.16",
            Stated::Plain(39.0),
            "%",
        )
        .maybe(sem.map(|x| 100.0 * x), why(0))
        .digits(1)
        .kind(Kind::fitted(
            "the one fitted average: the arm's own moment m_a g l_a was fitted with the \
             bundle's force constants to it and Table 2.2 (models studies::rig_calibration); \
             the VR average stays a prediction",
            &[
                ("arm_rig", "arm.arm_mass"),
                ("arm_rig", "arm.arm_com_distance"),
            ],
        )),
    );
    rows.push(
        Row::new(
            "ch2.lift_efficiency_avg.vr",
            "average lift efficiency, VR",
            "sec 2.7, Fig 2.16",
            Stated::Plain(57.0),
            "%",
        )
        .maybe(vr.map(|x| 100.0 * x), why(1))
        .digits(1),
    );
    rows.push(
        Row::new(
            "ch2.lift_efficiency_avg.vr_minus_sem",
            "VR - SEM average efficiency",
            "sec 2.7, 2.8",
            Stated::Plain(18.0),
            "points",
        )
        .maybe(sem.zip(vr).map(|(s, v)| 100.0 * (v - s)), both())
        .digits(1),
    );
    rows.push(
        Row::new(
            "ch2.lift_efficiency_avg.vr_over_sem",
            "VR / SEM average efficiency (\"46 % increase\")",
            "sec 2.7, 2.8",
            Stated::Plain(1.46),
            "",
        )
        .maybe(
            sem.zip(vr).filter(|(s, _)| *s > 0.0).map(|(s, v)| v / s),
            both(),
        ),
    );
    rows
}

/// Per load: Fig 2.16 against the thesis's model curve, sec 2.6.2's VR / SEM ratios,
/// and the SEM's lag at 4.54 kg.
fn per_load_rows(n: &Chapter2Numbers) -> Vec<Row> {
    let mut rows = Vec::new();
    rows.extend(model_check_rows(n));

    // sec 2.6.2: VR / SEM per load, 3x in RL1, 1.5x in RL2, 1x in RL3
    for (i, ((l, _), (m, sem, vr))) in LOADS.iter().zip(n.lifts).enumerate() {
        let (top, ratio) = expected_ratio(i);
        let ours = match (sem, vr) {
            (Some(s), Some(v)) if *s > 0.0 => Ok(v / s),
            (Some(_), Some(_)) => Err("the SEM lift does no positive work (efficiency 0)"),
            _ => Err("a lift reports no efficiency"),
        };
        rows.push(
            Row::new(
                format!("ch2.vr_over_sem.{l}kg"),
                format!("VR / SEM lift efficiency, {m:.2} kg (RL{top} in Table 2.2)"),
                "sec 2.6.2",
                Stated::Plain(ratio),
                "",
            )
            .maybe(ours.ok(), ours.err().unwrap_or_default()),
        );
    }

    rows.push(
        Row::new(
            "ch2.sem_phase_lag_4.54kg",
            "SEM phase lag, 4.54 kg, 1/4 Hz",
            "sec 2.6.1, Fig 2.15 (a)",
            Stated::About(59.0),
            "deg",
        )
        .maybe(n.sem_lag_4_54, "the run reports no sine fit")
        .digits(1),
    );
    rows
}

/// Checks: the testbed lifts beside the thesis's model curve of Fig 2.16 (Eq 2.21 +
/// 2.18 + 2.9) on our presets, and VR beside the refill-aware version of that model.
fn model_check_rows(n: &Chapter2Numbers) -> Vec<Row> {
    let mut rows = Vec::new();
    let no_level = "the thesis's model (Eq 2.15 at 90 % of P_S) lifts no level to +5 deg here";
    for (((l, _), (m, sem, vr)), ((_, model_vr, model_sem), (_, refill_vr))) in LOADS
        .iter()
        .zip(n.lifts)
        .zip(n.model.iter().zip(n.refill_model))
    {
        for (id, scheme, what, ours, theirs) in [
            ("fig2_16.sem", "SEM", "the thesis's model", sem, model_sem),
            ("fig2_16.vr", "VR", "the thesis's model", vr, model_vr),
            (
                "fig2_16_refill.vr",
                "VR",
                "the thesis's model with refill",
                vr,
                refill_vr,
            ),
        ] {
            let source = if id.contains("refill") {
                "Fig 2.16 model (Eq 2.21, 2.18, 2.9) + released units' refill"
            } else {
                "Fig 2.16 model (Eq 2.21, 2.18, 2.9), sec 2.6.2"
            };
            let row = Row::new(
                format!("ch2.{id}.{l}kg"),
                format!("lift efficiency {scheme}, {m:.2} kg, vs {what}"),
                source,
                Stated::Plain(theirs.map_or(f64::NAN, |t| 100.0 * t)),
                "%",
            )
            .kind(Kind::Check);
            rows.push(match theirs {
                None => row.maybe(None, no_level),
                Some(_) => row.maybe(ours.map(|e| 100.0 * e), "the lift reports no efficiency"),
            });
        }
    }
    rows
}

/// Table 2.2: the VR lift's time in each level per load.
fn table_2_2_rows(n: &Chapter2Numbers) -> Vec<Row> {
    let mut rows = Vec::new();
    // Table 2.2
    for (i, ((l, _), t)) in LOADS.iter().zip(TABLE_2_2).enumerate() {
        for (k, thesis) in t.iter().enumerate() {
            // time_in_level_percent is indexed by level (index 0: level 0, unused) and
            // ends at the highest level the run entered: a run that records its level
            // and never enters level k spent a measured 0 % there. A run that records no
            // level has no value (never read as 0 %).
            let ours = match &n.levels[i] {
                None => Err("the VR run reports no recruitment level".to_string()),
                Some(v) => Ok(v.get(k + 1).copied().unwrap_or(0.0)),
            };
            let row = Row::new(
                format!("ch2.table_2_2.{l}kg.rl{}", k + 1),
                format!("time in RL{}, {l} kg", k + 1),
                "Table 2.2",
                Stated::Plain(*thesis),
                "%",
            )
            .maybe(ours.clone().ok(), ours.err().unwrap_or_default())
            .digits(1);
            // every cell is a target of the rig calibration (models
            // studies::rig_calibration), not only the 0 and 100 % ones
            rows.push(row.kind(which_levels()));
        }
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_expected_ratio_follows_the_top_level_of_table_2_2() {
        assert_eq!(expected_ratio(0), (1, 3.0));
        assert_eq!(expected_ratio(1), (1, 3.0));
        assert_eq!(expected_ratio(2), (2, 1.5));
        assert_eq!(expected_ratio(3), (3, 1.0));
        assert_eq!(expected_ratio(4), (3, 1.0));
    }

    #[test]
    fn the_load_tensions_are_the_ones_the_rig_was_derived_from() {
        // m g L / R: "approximately 578 N" at 4.54 kg (sec 3.2), "about 1157 N" at
        // 9.07 kg (sec 2.6.1), proportional to the load
        let (a, b) = (load_tension(4.54).unwrap(), load_tension(9.07).unwrap());
        assert!(Stated::About(578.0).accepts(a) && Stated::About(1157.0).accepts(b));
        assert!((b / a - 9.07 / 4.54).abs() < 1e-12);
    }

    /// Regression: a lift without an efficiency or a recruitment summary
    /// became 0 (Table 2.2's zero rows passed); now the rows are missing with a reason.
    #[test]
    fn missing_lift_numbers_are_outside_with_their_reason() {
        let lifts: Vec<_> = LOADS.iter().map(|(_, m)| (*m, Some(0.3), None)).collect();
        let model: Vec<_> = LOADS
            .iter()
            .map(|(_, m)| (*m, Some(0.5), Some(0.3)))
            .collect();
        let mut levels = vec![None; 5];
        // a run that records its level and only entered RL1 spent 0 % in RL2 and RL3
        levels[1] = Some(vec![0.0, 100.0]);
        let rows = rows(&Chapter2Numbers {
            lifts: &lifts,
            model: &model,
            refill_model: &[(0.0, Some(0.5)); 5],
            levels: &levels,
            sem_lag_4_54: None,
        })
        .unwrap();
        let get = |id: &str| rows.iter().find(|r| r.id == id).unwrap();
        assert!(get("ch2.table_2_2.2.27kg.rl3").inside());
        assert!(get("ch2.table_2_2.2.27kg.rl1").inside());
        for id in [
            "ch2.table_2_2.0.00kg.rl3",
            "ch2.lift_efficiency_avg.vr",
            "ch2.fig2_16.vr.4.54kg",
            "ch2.vr_over_sem.2.27kg",
            "ch2.sem_phase_lag_4.54kg",
        ] {
            assert!(!get(id).inside(), "{id}: {:?}", get(id));
        }
        let r = get("ch2.lift_efficiency_avg.vr");
        assert_eq!(
            r.ours,
            crate::band::Ours::Missing(
                "no efficiency from the lift at 0.00 kg, 2.27 kg, 4.54 kg, 6.80 kg, 9.07 kg".into()
            )
        );
        assert!(get("ch2.lift_efficiency_avg.sem").ours.value().is_some());
        assert_eq!(
            get("ch2.table_2_2.0.00kg.rl3").ours,
            crate::band::Ours::Missing("the VR run reports no recruitment level".into())
        );
        assert_eq!(get("ch2.table_2_2.2.27kg.rl3").kind.name(), "calibrated");
        assert_eq!(get("ch2.table_2_2.4.54kg.rl2").kind.name(), "calibrated");
        let ids: std::collections::HashSet<_> = rows.iter().map(|r| r.id.as_str()).collect();
        assert_eq!(ids.len(), rows.len(), "row ids are unique");
        // every calibrated row names preset values that exist (a renamed key fails here,
        // not only in the reduced report that needs the FMUs)
        for r in &rows {
            if let Some(f) = r.kind.fixes() {
                f.render().unwrap_or_else(|e| panic!("row {}: {e}", r.id));
            }
        }
    }
}
