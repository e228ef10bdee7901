//! Chapter 1 study: blocked force, free strain, work, fluid energy and hydraulic and
//! pneumatic efficiency of the latex, Viton and LDPE bladder muscles over 1-6.9 bar,
//! with the thesis's stated numbers beside the model's
//! ([`hydromuscle_models::studies::bladder_numbers`]).
//!
//! Run: `cargo run -p hydromuscle-models --example chapter1`

use hydromuscle_models::Result;
use hydromuscle_models::physics::calibration::Bladder;
use hydromuscle_models::studies::bladder_numbers::{BladderNumbers, bladder_muscles, muscle_of};
use hydromuscle_models::studies::quasi_static::QuasiStaticMuscle;
use hydromuscle_models::units::{P_ATM, bar, to_bar};

fn main() -> Result<()> {
    let muscles = bladder_muscles()?;
    println!(
        "Chapter 1: quasi-static A -> B -> C cycle (Eq 1.1-1.7), modified model (Eq 1.17-1.19)"
    );
    println!(
        "hydraulic: incompressible water; pneumatic: isothermal air sized for V_C (Eq 1.5-1.7)"
    );
    println!();
    for (b, m) in &muscles {
        print_cycles(*b, m)?;
    }
    let get = |b| muscle_of(&muscles, b).expect("bladder_muscles holds every bladder");
    let n = BladderNumbers::compute(get(Bladder::Latex), get(Bladder::Viton), get(Bladder::Ldpe))?;
    print_numbers(&n);
    println!();
    print_vs_contraction(&muscles)
}

/// One bladder's geometry and its cycle at 1-6.9 bar.
fn print_cycles(b: Bladder, m: &QuasiStaticMuscle) -> Result<()> {
    let pressures: Vec<f64> = [1.0, 2.0, 3.0, 4.1, 5.2, 6.0, 6.9]
        .iter()
        .map(|&p| bar(p))
        .collect();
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
    Ok(())
}

/// The thesis's numbers beside the model's.
fn print_numbers(n: &BladderNumbers) {
    let pct = |x: f64| format!("{:.1} %", 100.0 * x);
    let fso = |x: f64| format!("{:.1} % FSO", 100.0 * x);
    let rows: [(&str, &str, String); 15] = [
        (
            "ideal maximum strain, alpha0 = 28.7 deg",
            "34 %",
            pct(n.max_strain),
        ),
        (
            "20 % free strain, latex",
            "2.9 bar",
            format!("{:.2} bar", n.p20[0]),
        ),
        (
            "20 % free strain, Viton",
            "5.3 bar",
            format!("{:.2} bar", n.p20[1]),
        ),
        (
            "20 % free strain, LDPE",
            "0.2 bar",
            format!("{:.2} bar", n.p20[2]),
        ),
        (
            "blocked force LDPE vs latex (avg 0.34-6.9 bar)",
            "+28 %",
            format!("{:+.1} %", 100.0 * n.blocked_vs_latex[0]),
        ),
        (
            "blocked force Viton vs latex (avg 0.34-6.9 bar)",
            "-13 %",
            format!("{:+.1} %", 100.0 * n.blocked_vs_latex[1]),
        ),
        (
            "max hysteresis at 5.2 bar, latex",
            "7.0 % FSO",
            fso(n.hysteresis[0]),
        ),
        (
            "max hysteresis at 5.2 bar, LDPE",
            "11 % FSO",
            fso(n.hysteresis[2]),
        ),
        (
            "max hysteresis at 5.2 bar, Viton",
            "9.9 % FSO",
            fso(n.hysteresis[1]),
        ),
        (
            "latex hydraulic cycle efficiency, 5.2 bar",
            "> 60 %",
            pct(n.latex_cycle.0),
        ),
        (
            "latex pneumatic cycle efficiency, 5.2 bar",
            "~27 %",
            pct(n.latex_cycle.1),
        ),
        (
            "hydraulic / pneumatic, latex, 5.2 bar",
            "> 2",
            format!("{:.2}", n.latex_cycle.0 / n.latex_cycle.1),
        ),
        (
            "latex best stroke from full length, 5.2 bar",
            "> 80 %",
            pct(n.latex_limited_stroke),
        ),
        (
            "LDPE model efficiency (Eq 1.20), 6.9 bar",
            "~80 % plateau",
            pct(n.ldpe_model_6_9),
        ),
        (
            "LDPE hydraulic cycle efficiency, 5.2 bar",
            "almost 80 %",
            pct(n.ldpe_cycle),
        ),
    ];
    println!("Thesis numbers beside the model's");
    println!("  {:<50} {:>14} {:>14}", "quantity", "thesis", "model");
    for (q, s, m) in rows {
        println!("  {q:<50} {s:>14} {m:>14}");
    }
}

/// Efficiency versus contraction at 4.1 bar, 8 strains per bladder.
fn print_vs_contraction(muscles: &[(Bladder, QuasiStaticMuscle)]) -> Result<()> {
    println!("Efficiency versus contraction at 4.1 bar (Fig 1.3 (h), 1.5 (f), 1.9 (f))");
    println!(
        "  {:<8} {:>8} {:>8} {:>8} {:>8}",
        "bladder", "eps %", "F N", "eta_h %", "eta_p %"
    );
    for (b, m) in muscles {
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
