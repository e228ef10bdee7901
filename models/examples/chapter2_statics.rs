//! Chapter 2 statics of the silicone variable-recruitment bundle: which recruitment
//! level holds which load on the arm rig (Table 2.2), the quasi-static efficiency study
//! (Fig 2.10, sec 2.6.2) and the theoretical operating efficiency (Eq 2.6).
//!
//! Run: `cargo run -p hydromuscle-models --example chapter2_statics`

use hydromuscle_models::Result;
use hydromuscle_models::physics::calibration::silicone_bundle_force;
use hydromuscle_models::rig::recruitment_statics::{RecruitmentLevelStatics, RigLever};
use hydromuscle_models::studies::operating_efficiency::{
    average_operating_efficiency, levels_for_average_efficiency,
};
use hydromuscle_models::studies::recruitment_efficiency::{Actuation, RecruitmentStudy};
use hydromuscle_models::units::{deg, psi};

fn kpa(p: Option<f64>) -> String {
    p.map_or("-".into(), |p| format!("{:.0}", p / 1e3))
}

fn main() -> Result<()> {
    let (g, f) = silicone_bundle_force()?;
    let st = RecruitmentLevelStatics::new(g, f, 2)?;
    let lever = RigLever::thesis_arm().unwrap();
    let p_s = psi(120.0);
    print_level_pressures(&st, &lever, p_s)?;
    print_vertical_lift(&st, p_s)?;
    print_arm_lifts(&st, &lever, p_s)?;
    print_eq_2_6()
}

/// Table 2.2's levels: the pressure each level needs to hold each load at -25 and +5 deg.
fn print_level_pressures(st: &RecruitmentLevelStatics, lever: &RigLever, p_s: f64) -> Result<()> {
    let g = st.geometry;
    let p_up = 0.9 * psi(120.0);
    let (e_lo, e_hi) = (lever.strain(g.l0, deg(-25.0)), lever.strain(g.l0, deg(5.0)));
    println!(
        "Silicone bundle fiber: r0 {:.2} mm, l0 {:.2} cm, alpha0 {:.1} deg; rig strain {:.1} % (-25 deg) .. {:.1} % (+5 deg)",
        g.r0 * 1e3,
        g.l0 * 100.0,
        g.alpha0.to_degrees(),
        100.0 * e_lo,
        100.0 * e_hi
    );
    println!(
        "Pressure (kPa) each recruitment level needs on the contraction branch; upshift at {:.0} kPa, supply {:.0} kPa",
        p_up / 1e3,
        p_s / 1e3
    );
    println!(
        "  {:>7} {:>8} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10} {:>9}",
        "load kg", "F N", "RL1 -25", "RL1 +5", "RL2 -25", "RL2 +5", "RL3 -25", "RL3 +5", "level +5"
    );
    for m in [0.0, 2.27, 4.54, 6.80, 9.07] {
        let t = lever.tension_for_load(m);
        let mut cells = Vec::new();
        for level in 1..=3 {
            cells.push(kpa(st.pressure_to_hold(level, t, e_lo)?));
            cells.push(kpa(st.pressure_to_hold(level, t, e_hi)?));
        }
        let level = st.minimum_level(3, t, e_hi, p_up, p_s)?;
        println!(
            "  {:>7.2} {:>8.0} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10} {:>9}",
            m,
            t,
            cells[0],
            cells[1],
            cells[2],
            cells[3],
            cells[4],
            cells[5],
            level.map_or("none".into(), |l| format!("RL{l}"))
        );
    }
    println!(
        "  thesis (Table 2.2): 0 and 2.27 kg stay in RL1, 4.54 kg needs RL2, 6.80 and 9.07 kg need RL3"
    );
    println!();
    Ok(())
}

/// Fig 2.10 (a): the quasi-static vertical lift 0 -> 5 % strain.
fn print_vertical_lift(st: &RecruitmentLevelStatics, p_s: f64) -> Result<()> {
    let study = RecruitmentStudy::new(st.clone(), 3, p_s, 1.0)?;
    println!("Fig 2.10 (a): efficiency lifting a load 0 -> 5 % strain at 827 kPa");
    println!(
        "  {:>7} {:>6} {:>8} {:>8}",
        "load kg", "level", "VR %", "SEM %"
    );
    for m in (0..=12).map(|k| 17.0 * f64::from(k)) {
        let v = study.vertical_lift(m, 0.0, 0.05, Actuation::VariableRecruitment)?;
        let s = study.vertical_lift(m, 0.0, 0.05, Actuation::SingleEquivalentMuscle)?;
        if let (Some(v), Some(s)) = (v, s) {
            println!(
                "  {:>7.0} {:>6} {:>8.1} {:>8.1}",
                m,
                format!("RL{}", v.level),
                100.0 * v.efficiency,
                100.0 * s.efficiency
            );
        }
    }
    println!();
    Ok(())
}

/// Sec 2.6.2's simple model of the arm lifts -25 -> +5 deg.
fn print_arm_lifts(st: &RecruitmentLevelStatics, lever: &RigLever, p_s: f64) -> Result<()> {
    let arm = RecruitmentStudy::new(st.clone(), 3, p_s, 0.9)?;
    println!("Sec 2.6.2 simple model: arm lifts -25 -> +5 deg, 90 % upshift threshold");
    println!(
        "  {:>7} {:>6} {:>8} {:>8} {:>8}",
        "load kg", "level", "VR %", "SEM %", "VR/SEM"
    );
    let (mut sum_v, mut sum_s) = (0.0, 0.0);
    for m in [0.0, 2.27, 4.54, 6.80, 9.07] {
        let v = arm.arm_lift(
            lever,
            m,
            deg(-25.0),
            deg(5.0),
            Actuation::VariableRecruitment,
        )?;
        let s = arm.arm_lift(
            lever,
            m,
            deg(-25.0),
            deg(5.0),
            Actuation::SingleEquivalentMuscle,
        )?;
        if let (Some(v), Some(s)) = (v, s) {
            sum_v += v.efficiency;
            sum_s += s.efficiency;
            let ratio = if s.efficiency > 0.0 {
                format!("{:.2}", v.efficiency / s.efficiency)
            } else {
                "-".into()
            };
            println!(
                "  {:>7.2} {:>6} {:>8.1} {:>8.1} {:>8}",
                m,
                format!("RL{}", v.level),
                100.0 * v.efficiency,
                100.0 * s.efficiency,
                ratio
            );
        }
    }
    println!(
        "  average over the five loads: VR {:.1} %, SEM {:.1} % (thesis, measured: 57 % and 39 %)",
        20.0 * sum_v,
        20.0 * sum_s
    );
    println!();
    Ok(())
}

/// Eq 2.6 vs the number of levels, and the levels for 95 %.
fn print_eq_2_6() -> Result<()> {
    println!("Eq 2.6 average operating efficiency vs number of recruitment levels");
    for n in [1, 2, 3, 5, 10, 44] {
        println!(
            "  n = {:>2}: {:.1} %",
            n,
            100.0 * average_operating_efficiency(n)?
        );
    }
    println!(
        "  first n over 95 %: {} (thesis: 44)",
        levels_for_average_efficiency(0.95)?
    );
    Ok(())
}
