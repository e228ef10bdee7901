//! Chapter 1 study: blocked force, free strain, work, fluid energy and hydraulic and
//! pneumatic efficiency of the latex, Viton and LDPE bladder muscles over 1-6.9 bar,
//! with the thesis's stated numbers beside the model's.
//!
//! Run: `cargo run -p hydromuscle-models --example chapter1`

use hydromuscle_models::Result;
use hydromuscle_models::physics::calibration::Bladder;
use hydromuscle_models::studies::quasi_static::QuasiStaticMuscle;
use hydromuscle_models::units::{P_ATM, bar, psi, to_bar};

/// Pressure at which the contraction free strain first reaches `target` (bisection).
fn pressure_for_free_strain(m: &QuasiStaticMuscle, target: f64) -> f64 {
    let (mut lo, mut hi) = (1.0, bar(20.0));
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if m.free_strain(mid) >= target {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

fn main() -> Result<()> {
    let pressures: Vec<f64> = [1.0, 2.0, 3.0, 4.1, 5.2, 6.0, 6.9]
        .iter()
        .map(|&p| bar(p))
        .collect();
    let muscles: Vec<(Bladder, QuasiStaticMuscle)> = Bladder::ALL
        .iter()
        .map(|&b| Ok((b, QuasiStaticMuscle::from_calibrated(&b.muscle()?)?)))
        .collect::<Result<_>>()?;

    println!(
        "Chapter 1: quasi-static A -> B -> C cycle (Eq 1.1-1.7), modified model (Eq 1.17-1.19)"
    );
    println!(
        "hydraulic: incompressible water; pneumatic: isothermal air sized for V_C (Eq 1.5-1.7)"
    );
    println!();
    for (b, m) in &muscles {
        let g = &m.geometry;
        println!(
            "{}: l0 = {:.1} cm, r0 = {:.2} mm, alpha0 = {:.1} deg, V_P = {:.2} mL, ideal max strain {:.1} %",
            b.label(),
            g.l0 * 100.0,
            g.r0 * 1e3,
            g.alpha0.to_degrees(),
            m.swelling.slack_volume * 1e6,
            100.0 * g.max_strain()
        );
        println!(
            "  {:>6} {:>9} {:>8} {:>8} {:>9} {:>9} {:>8} {:>8} {:>8}",
            "P bar",
            "F_block N",
            "eps_C %",
            "W J",
            "E_hyd J",
            "E_pneu J",
            "eta_h %",
            "eta_p %",
            "Eq1.20 %"
        );
        for c in m.cycle_vs_pressure(&pressures, P_ATM)? {
            println!(
                "  {:>6.2} {:>9.1} {:>8.1} {:>8.3} {:>9.3} {:>9.3} {:>8.1} {:>8.1} {:>8.1}",
                to_bar(c.p_max),
                c.blocked_force,
                100.0 * c.free_strain,
                c.work,
                c.hydraulic_energy,
                c.pneumatic_energy,
                100.0 * c.hydraulic_efficiency,
                100.0 * c.pneumatic_efficiency,
                100.0 * m.model_efficiency(c.p_max)?
            );
        }
        println!();
    }

    let get = |b: Bladder| &muscles.iter().find(|(x, _)| *x == b).unwrap().1;
    let (latex, viton, ldpe) = (get(Bladder::Latex), get(Bladder::Viton), get(Bladder::Ldpe));
    let tested: Vec<f64> = (1..=20).map(|k| psi(5.0 * f64::from(k))).collect();
    let avg_ratio = |m: &QuasiStaticMuscle| {
        tested
            .iter()
            .map(|&p| {
                m.force.contraction.blocked_force(&m.geometry, p)
                    / latex.force.contraction.blocked_force(&latex.geometry, p)
            })
            .sum::<f64>()
            / tested.len() as f64
    };
    let p52 = bar(5.2);
    let cl = latex.cycle(p52, P_ATM, None)?;
    let cd = ldpe.cycle(p52, P_ATM, None)?;
    let p20 = |m: &QuasiStaticMuscle| to_bar(pressure_for_free_strain(m, 0.20));
    let rows: Vec<(String, String, String)> = vec![
        (
            "ideal maximum strain, alpha0 = 28.7 deg".into(),
            "34 %".into(),
            format!("{:.1} %", 100.0 * latex.geometry.max_strain()),
        ),
        (
            "20 % free strain, latex".into(),
            "2.9 bar".into(),
            format!("{:.2} bar", p20(latex)),
        ),
        (
            "20 % free strain, Viton".into(),
            "5.3 bar".into(),
            format!("{:.2} bar", p20(viton)),
        ),
        (
            "20 % free strain, LDPE".into(),
            "0.2 bar".into(),
            format!("{:.2} bar", p20(ldpe)),
        ),
        (
            "blocked force LDPE vs latex (avg 0.34-6.9 bar)".into(),
            "+28 %".into(),
            format!("{:+.1} %", 100.0 * (avg_ratio(ldpe) - 1.0)),
        ),
        (
            "blocked force Viton vs latex (avg 0.34-6.9 bar)".into(),
            "-13 %".into(),
            format!("{:+.1} %", 100.0 * (avg_ratio(viton) - 1.0)),
        ),
        (
            "max hysteresis at 5.2 bar, latex".into(),
            "7.0 % FSO".into(),
            format!(
                "{:.1} % FSO",
                100.0 * latex.max_hysteresis(p52)?.fraction_fso
            ),
        ),
        (
            "max hysteresis at 5.2 bar, LDPE".into(),
            "11 % FSO".into(),
            format!(
                "{:.1} % FSO",
                100.0 * ldpe.max_hysteresis(p52)?.fraction_fso
            ),
        ),
        (
            "max hysteresis at 5.2 bar, Viton".into(),
            "9.9 % FSO".into(),
            format!(
                "{:.1} % FSO",
                100.0 * viton.max_hysteresis(p52)?.fraction_fso
            ),
        ),
        (
            "latex hydraulic cycle efficiency, 5.2 bar".into(),
            "> 60 %".into(),
            format!("{:.1} %", 100.0 * cl.hydraulic_efficiency),
        ),
        (
            "latex pneumatic cycle efficiency, 5.2 bar".into(),
            "~27 %".into(),
            format!("{:.1} %", 100.0 * cl.pneumatic_efficiency),
        ),
        (
            "hydraulic / pneumatic, latex, 5.2 bar".into(),
            "> 2".into(),
            format!("{:.2}", cl.hydraulic_efficiency / cl.pneumatic_efficiency),
        ),
        (
            "LDPE model efficiency (Eq 1.20), 6.9 bar".into(),
            "~80 % plateau".into(),
            format!("{:.1} %", 100.0 * ldpe.model_efficiency(bar(6.9))?),
        ),
        (
            "LDPE hydraulic cycle efficiency, 5.2 bar".into(),
            "almost 80 %".into(),
            format!("{:.1} %", 100.0 * cd.hydraulic_efficiency),
        ),
    ];
    println!("Thesis numbers beside the model's");
    println!("  {:<50} {:>14} {:>14}", "quantity", "thesis", "model");
    for (q, s, m) in rows {
        println!("  {q:<50} {s:>14} {m:>14}");
    }
    println!();
    println!("Efficiency versus contraction at 4.1 bar (Fig 1.3 (h), 1.5 (f), 1.9 (f))");
    println!(
        "  {:<8} {:>8} {:>8} {:>8} {:>8}",
        "bladder", "eps %", "F N", "eta_h %", "eta_p %"
    );
    for (b, m) in &muscles {
        let p = bar(4.1);
        let top = m.free_strain(p);
        let strains: Vec<f64> = (1..=8).map(|k| top * f64::from(k) / 8.0).collect();
        for c in m.cycle_vs_contraction(p, P_ATM, &strains)? {
            println!(
                "  {:<8} {:>8.1} {:>8.1} {:>8.1} {:>8.1}",
                b.label(),
                100.0 * c.strain,
                c.tension,
                100.0 * c.hydraulic_efficiency,
                100.0 * c.pneumatic_efficiency
            );
        }
    }
    Ok(())
}
