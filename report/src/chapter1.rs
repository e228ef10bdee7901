//! Chapter 1 with the models crate: quasi-static A -> B -> C cycles of the latex, Viton
//! and LDPE bladder muscles (Eq 1.1-1.7, modified model Eq 1.17-1.19), hydraulic and
//! pneumatic (Fig 1.3, 1.5, 1.8, 1.9, 1.10, 1.11, 1.13, 1.15).

use crate::band::{Row, Stated};
use crate::error::Result;
use crate::ledger::{Fixes, Kind, PresetKey};
use crate::section::{Claim, Section, yes_no};
use hydromuscle_models::physics::calibration::Bladder;
use hydromuscle_models::studies::bladder_numbers::{BladderNumbers, bladder_muscles, muscle_of};
use hydromuscle_models::studies::quasi_static::{CycleResult, QuasiStaticMuscle};
use hydromuscle_models::units::{P_ATM, bar, to_bar};
use hydromuscle_testbed::view::plot::{Figure, Panel, Series};
use std::path::Path;

/// The qualitative claims of chapter 1 the tests assert.
#[derive(Clone, Debug, PartialEq)]
pub struct Chapter1Claims {
    /// Hydraulic cycle efficiency rises with pressure over 1-6.9 bar, per bladder.
    pub efficiency_rises_with_pressure: Vec<(String, bool)>,
    /// Hydraulic beats pneumatic at every pressure, per bladder.
    pub hydraulic_beats_pneumatic: Vec<(String, bool)>,
}

impl Chapter1Claims {
    /// The claims as report rows of the claims table.
    pub fn claims(&self) -> Vec<Claim> {
        let all = |v: &[(String, bool)]| !v.is_empty() && v.iter().all(|x| x.1);
        vec![
            Claim::new(
                "claim.ch1.efficiency_rises_with_pressure",
                "efficiency rises with pressure (ch 1, every bladder)",
                all(&self.efficiency_rises_with_pressure),
            ),
            Claim::new(
                "claim.ch1.hydraulic_beats_pneumatic",
                "hydraulic beats pneumatic (ch 1, every bladder, wherever it does work)",
                all(&self.hydraulic_beats_pneumatic),
            ),
        ]
    }
}

/// The muscles and their cycles over 1-6.9 bar (60 pressures), the data of every
/// chapter 1 figure.
struct Chapter1Data {
    muscles: Vec<(Bladder, QuasiStaticMuscle)>,
    cycles: Vec<Vec<CycleResult>>,
}

impl Chapter1Data {
    fn compute() -> Result<Self> {
        let muscles = bladder_muscles()?;
        let fine: Vec<f64> = (0..=59).map(|k| bar(1.0 + 5.9 * k as f64 / 59.0)).collect();
        let cycles: Vec<Vec<CycleResult>> = muscles
            .iter()
            .map(|(_, m)| m.cycle_vs_pressure(&fine, P_ATM))
            .collect::<std::result::Result<_, _>>()?;
        Ok(Self { muscles, cycles })
    }

    /// The qualitative claims on the 1-6.9 bar cycles.
    fn claims(&self) -> Chapter1Claims {
        let mut rises = Vec::new();
        let mut beats = Vec::new();
        for ((b, _), c) in self.muscles.iter().zip(&self.cycles) {
            let r = c
                .windows(2)
                .all(|w| w[1].hydraulic_efficiency >= w[0].hydraulic_efficiency - 1e-9);
            // where the muscle does work: below its swelling pressure an elastomer muscle
            // (Viton at 1 bar) does none, and both efficiencies are zero
            let h = c
                .iter()
                .filter(|x| x.work > 0.0)
                .all(|x| x.hydraulic_efficiency > x.pneumatic_efficiency);
            rises.push((b.label().to_string(), r));
            beats.push((b.label().to_string(), h));
        }
        Chapter1Claims {
            efficiency_rises_with_pressure: rises,
            hydraulic_beats_pneumatic: beats,
        }
    }

    /// The stated numbers ([`BladderNumbers`], the study the `chapter1` example and the
    /// thesis tests share).
    fn numbers(&self) -> Result<BladderNumbers> {
        let get = |b: Bladder| muscle_of(&self.muscles, b);
        Ok(BladderNumbers::compute(
            get(Bladder::Latex).expect("Bladder::ALL holds latex"),
            get(Bladder::Viton).expect("Bladder::ALL holds Viton"),
            get(Bladder::Ldpe).expect("Bladder::ALL holds LDPE"),
        )?)
    }
}

/// Runs chapter 1 and writes its figures into `figures`.
pub fn chapter1(figures: &Path) -> Result<(Section, Chapter1Claims)> {
    let data = Chapter1Data::compute()?;
    let claims = data.claims();
    let mut s = Section::new(
        "Chapter 1: bladder materials, energetics and efficiency",
        "Quasi-static A -> B -> C cycles of the calibrated latex, Viton and LDPE muscles \
         (`QuasiStaticMuscle::from_calibrated`, presets `models/presets/`), hydraulic \
         (incompressible water) and pneumatic (isothermal air sized for V_C, Eq 1.5-1.7), \
         1 to 6.9 bar. No testbed runs: the thesis's tests are on a materials test machine.",
    );
    figure_vs_pressure(&data, figures)?;
    s.figure(
        "fig1_efficiency_vs_pressure.png",
        "Fig 1.3 (a)-(c), 1.5 (a)-(c), 1.9 (a)-(e), 1.15: work, fluid energy and efficiency vs pressure",
        prose_vs_pressure(&claims),
    );
    figure_blocked_free(&data, figures)?;
    s.figure(
        "fig1_blocked_free.png",
        "Fig 1.8, 1.13: blocked force and free contraction vs pressure",
        "The LDPE muscle contracts almost at once (20 % free strain near 0.2 bar) while the \
         elastomer bladders need their swelling pressure first (latex before Viton), as in \
         Fig 1.8 (a); blocked force is ordered LDPE > latex > Viton as in Fig 1.8 (b). The \
         rows below give the pressures and force ratios the text states.",
    );
    figure_vs_contraction(&data, figures)?;
    s.figure(
        "fig1_vs_contraction.png",
        "Fig 1.3 (f)-(h), 1.5 (d)-(f), 1.9 (f), 1.11: efficiency and delivered volume vs contraction at 4.1 bar",
        "Efficiency grows along the stroke because work accumulates while the fluid energy \
         of the first filling (A -> B) is already spent; pneumatic stays below hydraulic at \
         every strain. The delivered volume follows the cylindrical volume of Eq 1.11 minus \
         the initial volume plus the swelling volume, as Fig 1.11 shows for the measured \
         muscles.",
    );
    figure_hysteresis(&data, figures)?;
    s.figure(
        "fig1_hysteresis.png",
        "Fig 1.10: hysteresis loops at 5.2 bar",
        "Contraction runs along the lower branch and extension along the upper one \
         (counter-clockwise, as in the thesis); latex has the narrowest loop, LDPE the widest \
         (rows below, in % of full-scale output).",
    );
    s.rows = rows(&data.numbers()?);
    s.rows.push(crate::independent::opensim_row()?);
    Ok((s, claims))
}

/// The paragraph of the efficiency-vs-pressure figure, with the claims' verdicts.
fn prose_vs_pressure(claims: &Chapter1Claims) -> String {
    let list = |v: &[(String, bool)]| {
        v.iter()
            .map(|(n, ok)| format!("{n}: {}", yes_no(*ok)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    format!(
        "Efficiency rises with pressure (thesis: it climbs and plateaus) — {}. \
         Hydraulic beats pneumatic at every pressure where the muscle does work (thesis: \
         by more than 2x for latex) — {}. \
         The fluid energy grows almost linearly with pressure as in Fig 1.3 (b). The LDPE \
         curve is highest because its bladder is inextensible: nearly no energy goes into \
         swelling (V_P) or strain energy of the bladder.",
        list(&claims.efficiency_rises_with_pressure),
        list(&claims.hydraulic_beats_pneumatic)
    )
}

/// Fig 1.3 / 1.5 / 1.9 / 1.15: work, energy, efficiency vs pressure.
fn figure_vs_pressure(data: &Chapter1Data, figures: &Path) -> Result<()> {
    let mut work = Panel::new("work W (J)");
    let mut energy = Panel::new("fluid energy (J)");
    let mut eff = Panel::new("efficiency (%)");
    for (k, ((b, _), c)) in data.muscles.iter().zip(&data.cycles).enumerate() {
        let p = |f: &dyn Fn(&CycleResult) -> f64| -> Vec<(f64, f64)> {
            c.iter().map(|r| (to_bar(r.p_max), f(r))).collect()
        };
        work = work.series(Series::line(b.label(), p(&|r| r.work)).color(k));
        energy = energy
            .series(
                Series::line(
                    format!("{} hydraulic", b.label()),
                    p(&|r| r.hydraulic_energy),
                )
                .color(k),
            )
            .series(
                Series::dashed(
                    format!("{} pneumatic", b.label()),
                    p(&|r| r.pneumatic_energy),
                )
                .color(k),
            );
        eff = eff
            .series(
                Series::line(
                    format!("{} hydraulic", b.label()),
                    p(&|r| 100.0 * r.hydraulic_efficiency),
                )
                .color(k),
            )
            .series(
                Series::dashed(
                    format!("{} pneumatic", b.label()),
                    p(&|r| 100.0 * r.pneumatic_efficiency),
                )
                .color(k),
            );
    }
    Figure::new(
        "Fig 1.3/1.5/1.9/1.15: cycle work, fluid energy, efficiency vs pressure",
        "pressure (bar)",
    )
    .panel(work)
    .panel(energy)
    .panel(eff)
    .save_png(&figures.join("fig1_efficiency_vs_pressure.png"))?;
    Ok(())
}

/// Fig 1.8 / 1.13: blocked force and free contraction vs pressure.
fn figure_blocked_free(data: &Chapter1Data, figures: &Path) -> Result<()> {
    let mut bf = Panel::new("blocked force (N)");
    let mut fc = Panel::new("free contraction (%)");
    for (k, ((b, _), c)) in data.muscles.iter().zip(&data.cycles).enumerate() {
        bf = bf.series(
            Series::line(
                b.label(),
                c.iter().map(|r| (to_bar(r.p_max), r.blocked_force)),
            )
            .color(k),
        );
        fc = fc.series(
            Series::line(
                b.label(),
                c.iter().map(|r| (to_bar(r.p_max), 100.0 * r.free_strain)),
            )
            .color(k),
        );
    }
    Figure::new(
        "Fig 1.8/1.13: blocked force and free contraction vs pressure",
        "pressure (bar)",
    )
    .panel(bf)
    .panel(fc)
    .save_png(&figures.join("fig1_blocked_free.png"))?;
    Ok(())
}

/// Fig 1.3 (f)-(h), 1.5 (d)-(f), 1.9 (f), 1.11: efficiency and volume vs contraction at 4.1 bar.
fn figure_vs_contraction(data: &Chapter1Data, figures: &Path) -> Result<()> {
    let p41 = bar(4.1);
    let mut ec = Panel::new("efficiency (%)");
    let mut vol = Panel::new("delivered volume (mL)");
    for (k, (b, m)) in data.muscles.iter().enumerate() {
        let top = m.free_strain(p41);
        let strains: Vec<f64> = (1..=40).map(|i| top * i as f64 / 40.0).collect();
        let c = m.cycle_vs_contraction(p41, P_ATM, &strains)?;
        ec = ec
            .series(
                Series::line(
                    format!("{} hydraulic", b.label()),
                    c.iter()
                        .map(|x| (100.0 * x.strain, 100.0 * x.hydraulic_efficiency)),
                )
                .color(k),
            )
            .series(
                Series::dashed(
                    format!("{} pneumatic", b.label()),
                    c.iter()
                        .map(|x| (100.0 * x.strain, 100.0 * x.pneumatic_efficiency)),
                )
                .color(k),
            );
        let v = m.volume_vs_contraction(p41, &strains)?;
        vol = vol.series(
            Series::line(
                b.label(),
                strains.iter().zip(&v).map(|(e, v)| (100.0 * e, v * 1e6)),
            )
            .color(k),
        );
    }
    Figure::new(
        "Fig 1.3 (h), 1.5 (f), 1.9 (f), 1.11: efficiency and volume vs contraction at 4.1 bar",
        "contraction (%)",
    )
    .panel(ec)
    .panel(vol)
    .save_png(&figures.join("fig1_vs_contraction.png"))?;
    Ok(())
}

/// Fig 1.10: hysteresis loops at 5.2 bar.
fn figure_hysteresis(data: &Chapter1Data, figures: &Path) -> Result<()> {
    let p52 = bar(5.2);
    let mut hy = Panel::new("tension (N)");
    for (k, (b, m)) in data.muscles.iter().enumerate() {
        let l = m.hysteresis_loop(p52, 60)?;
        hy = hy
            .series(
                Series::line(
                    format!("{} contraction", b.label()),
                    l.strains
                        .iter()
                        .zip(&l.contraction)
                        .map(|(e, f)| (100.0 * e, *f)),
                )
                .color(k),
            )
            .series(
                Series::dashed(
                    format!("{} extension", b.label()),
                    l.strains
                        .iter()
                        .zip(&l.extension)
                        .map(|(e, f)| (100.0 * e, *f)),
                )
                .color(k),
            );
    }
    Figure::new(
        "Fig 1.10: tension-contraction hysteresis loops at 5.2 bar",
        "contraction (%)",
    )
    .panel(hy)
    .save_png(&figures.join("fig1_hysteresis.png"))?;
    Ok(())
}

/// Every number chapter 1 states, with its kind: most of them are what the bladder
/// presets were calibrated to (their sources say so), so they are `calibrated` rows
/// naming the preset values they fix; the rest are predictions.
fn rows(n: &BladderNumbers) -> Vec<Row> {
    let mut rows = statics_rows(n);
    rows.extend(efficiency_rows(n));
    rows
}

/// Chapter 1's statics rows (sec 1.4.2, 1.5.1): the ideal maximum strain, the pressures
/// for 20 % free strain, the blocked-force ratios and the maximum hysteresis.
fn statics_rows(n: &BladderNumbers) -> Vec<Row> {
    let alpha0 = Kind::calibrated(
        "identity of the input braid angle: Eq 1.14's free strain 1 - 1/(sqrt 3 cos alpha0)",
        &[
            ("latex", "geometry.alpha0"),
            ("viton", "geometry.alpha0"),
            ("ldpe", "geometry.alpha0"),
        ],
    );
    let free = |b: &str, p: &str| {
        Kind::Calibrated(Fixes::new(
            format!("the free-strain trend (Eq 1.19) passes through 20 % at {p} bar"),
            vec![PresetKey::new(b, "contraction.kappa_eps.trend")],
        ))
    };
    let blocked = |b: &str, pct: &str| {
        Kind::Calibrated(Fixes::new(
            format!(
                "the blocked-force trend (Eq 1.18) is scaled so its mean over 5-100 psi is \
                 {pct} of latex's"
            ),
            vec![
                PresetKey::new(b, "contraction.kappa_f.trend"),
                PresetKey::new("latex", "contraction.kappa_f.trend"),
            ],
        ))
    };
    let hyst = |b: &str| {
        Kind::Calibrated(Fixes::new(
            "the extension branch's blocked-force trend is the contraction trend times the \
             factor that gives this maximum hysteresis",
            vec![
                PresetKey::new(b, "extension.kappa_f.trend"),
                PresetKey::new(b, "contraction.kappa_f.trend"),
            ],
        ))
    };
    let mut rows = vec![
        Row::new(
            "ch1.ideal_max_strain",
            "ideal maximum strain (Eq 1.14), alpha0 = 28.7 deg",
            "sec 1.5.1, Fig 1.12 (b)",
            Stated::Plain(34.0),
            "%",
        )
        .value(100.0 * n.max_strain)
        .digits(1)
        .kind(alpha0),
    ];
    // per bladder: (preset, label, pressure for 20 % free strain bar, maximum hysteresis
    // % FSO, Fig 1.10 panel)
    let bladders = [
        ("latex", "latex", 2.9, 7.0, "(a)"),
        ("viton", "Viton", 5.3, 9.9, "(c)"),
        ("ldpe", "LDPE", 0.2, 11.0, "(b)"),
    ];
    for (k, (id, label, p, _, _)) in bladders.iter().enumerate() {
        rows.push(
            Row::new(
                format!("ch1.free_strain_20pct_pressure.{id}"),
                format!("pressure for 20 % free strain, {label}"),
                "sec 1.4.2, Fig 1.8 (a)",
                Stated::Plain(*p),
                "bar",
            )
            .value(n.p20[k])
            .kind(free(id, &format!("{p}"))),
        );
    }
    rows.extend(vec![
        Row::new(
            "ch1.blocked_force_vs_latex.ldpe",
            "blocked force LDPE vs latex (mean 0.34-6.9 bar)",
            "sec 1.4.2, Fig 1.8 (b)",
            Stated::Plain(28.0),
            "%",
        )
        .value(100.0 * n.blocked_vs_latex[0])
        .digits(1)
        .kind(blocked("ldpe", "+28 %")),
        Row::new(
            "ch1.blocked_force_vs_latex.viton",
            "blocked force Viton vs latex (mean 0.34-6.9 bar)",
            "sec 1.4.2, Fig 1.8 (b)",
            Stated::Plain(-13.0),
            "%",
        )
        .value(100.0 * n.blocked_vs_latex[1])
        .digits(1)
        .kind(blocked("viton", "-13 %")),
    ]);
    for (k, (id, label, _, h, panel)) in bladders.iter().enumerate() {
        rows.push(
            Row::new(
                format!("ch1.max_hysteresis_5_2bar.{id}"),
                format!("max hysteresis at 5.2 bar, {label}"),
                format!("sec 1.4.2, Fig 1.10 {panel}"),
                Stated::Plain(*h),
                "% FSO",
            )
            .value(100.0 * n.hysteresis[k])
            .digits(1)
            .kind(hyst(id)),
        );
    }
    rows
}

/// Chapter 1's efficiency rows (sec 1.3.2, 1.5.2, 1.6): latex's cycle at 5.2 bar,
/// its best stroke, LDPE's Eq 1.20 plateau and cycle.
fn efficiency_rows(n: &BladderNumbers) -> Vec<Row> {
    let latex_level = |what: &str| {
        Kind::calibrated(
            format!(
                "latex's blocked-force level and free-strain slope were chosen so that the \
                 hydraulic cycle at 5.2 bar is over 60 % and the pneumatic about 27 % \
                 efficient{what}"
            ),
            &[
                ("latex", "contraction.kappa_f.trend"),
                ("latex", "contraction.kappa_eps.trend"),
            ],
        )
    };
    vec![
        Row::new(
            "ch1.latex.hydraulic_cycle_efficiency_5_2bar",
            "latex hydraulic cycle efficiency, 5.2 bar",
            "sec 1.6, Fig 1.3 (c)",
            Stated::Above(60.0),
            "%",
        )
        .value(100.0 * n.latex_cycle.0)
        .digits(1)
        .kind(latex_level("")),
        Row::new(
            "ch1.latex.pneumatic_cycle_efficiency_5_2bar",
            "latex pneumatic cycle efficiency, 5.2 bar",
            "Abstract, Conclusions, Fig 1.5 (c)",
            Stated::Plain(27.0),
            "%",
        )
        .value(100.0 * n.latex_cycle.1)
        .digits(1)
        .kind(latex_level("")),
        Row::new(
            "ch1.latex.hydraulic_over_pneumatic_5_2bar",
            "hydraulic / pneumatic efficiency, latex, 5.2 bar",
            "sec 1.3.2",
            Stated::Above(2.0),
            "",
        )
        .value(n.latex_cycle.0 / n.latex_cycle.1)
        .kind(latex_level(" (this row is the ratio of the two)")),
        Row::new(
            "ch1.latex.limited_stroke_efficiency_5_2bar",
            "latex hydraulic efficiency over the best stroke from full length, 5.2 bar",
            "sec 1.6, Fig 1.3 (h)",
            Stated::Above(80.0),
            "%",
        )
        .value(100.0 * n.latex_limited_stroke)
        .digits(1),
        Row::new(
            "ch1.ldpe.model_efficiency_6_9bar",
            "LDPE model efficiency (Eq 1.20) where it levels off, 6.9 bar",
            "sec 1.5.2, Fig 1.15",
            Stated::About(80.0),
            "%",
        )
        .value(100.0 * n.ldpe_model_6_9)
        .digits(1)
        .kind(Kind::calibrated(
            "LDPE's slack volume V_P (Eq 1.12) was chosen so that Eq 1.20 levels off near 80 %",
            &[("ldpe", "slack_volume")],
        )),
        Row::new(
            "ch1.ldpe.hydraulic_cycle_efficiency_5_2bar",
            "LDPE hydraulic cycle efficiency, 5.2 bar",
            "Abstract (\"to 80 %\"), sec 1.6, Fig 1.9 (c)",
            Stated::Plain(80.0),
            "%",
        )
        .value(100.0 * n.ldpe_cycle)
        .digits(1),
    ]
}
