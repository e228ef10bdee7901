//! Pre-filling the next motor unit (future direction 4: "pre-filling the next inactive
//! motor unit just prior to an upshift in recruitment level could mitigate the lag
//! observed in Chapter 2 when this occurred - which was especially apparent in high
//! strain upshifts"), measured on the bundle alone at a held chord.

use hydromuscle_models::physics::bundle::{Bundle, BundleInputs, BundleParams};
use hydromuscle_models::physics::supply::SupplyParams;
use hydromuscle_models::recruitment::{
    RecruitmentMachine, RecruitmentParams, RecruitmentThresholds,
};

/// Unit 1 (the second) at strain `eps`: for 1 s the machine sits in RL1 with unit 0
/// read at 80 % of `P_S` (above the 70 % pre-fill threshold, below the 90 % upshift), so
/// with pre-fill on unit 1 is filled by the machine's pre-fill loop, otherwise vented;
/// then unit 1 is recruited with 1 V. Returns the time until its two fibers pull
/// `threshold` N, the oil it held when recruited (m^3), and the supply energy spent
/// before the recruitment (J).
fn lag_after(eps: f64, threshold: f64, prefill: bool) -> (f64, f64, f64) {
    let mut p = BundleParams::silicone_bundle();
    p.supply = SupplyParams::ideal(p.supply.pressure);
    let ps = p.supply.pressure;
    let l = p.geometry.l0 * (1.0 - eps);
    let n = p.fiber_count();
    let (chords, rates) = (vec![l; n], vec![0.0; n]);
    let mut b = Bundle::at_rest(p, &chords).unwrap();
    let m0 = b.unit_content(1);
    let th = RecruitmentThresholds::thesis(3).with_prefill(if prefill { 0.7 } else { 0.0 });
    let mut m = RecruitmentMachine::new(RecruitmentParams::Variable(th), 3).unwrap();
    let dt = 1e-3;
    let mut u = [0.0; 3];
    let step = |b: &mut Bundle, u: &[f64; 3]| {
        b.step(
            dt,
            &BundleInputs {
                valve_commands: u,
                chords: &chords,
                chord_rates: &rates,
            },
        )
        .unwrap()
    };
    // 1 s in RL1 with unit 0's measured pressure read as 80 % of P_S (between the
    // pre-fill threshold and the upshift): unit 0 itself is held closed
    for k in 0..1000 {
        let p_meas = [0.8 * ps, b.unit_pressure(1), b.unit_pressure(2)];
        m.update(k as f64 * dt, &p_meas, ps).unwrap();
        m.valve_commands_with_prefill(0.0, &p_meas, ps, 10.0, &mut u)
            .unwrap();
        step(&mut b, &u);
    }
    let held = b.unit_content(1) - m0;
    let e_prefill = b.ledger().supply_energy;
    // recruited: 1 V on unit 1
    let u = [0.0, 1.0, -5.0];
    for k in 1..=20_000 {
        step(&mut b, &u);
        if b.fiber_tension(2) + b.fiber_tension(3) >= threshold {
            return (k as f64 * dt, held, e_prefill);
        }
    }
    panic!("unit never pulled {threshold} N at strain {eps}");
}

/// At the high-strain upshift of sec 2.6.1 (14.6 %, the arm at +5 deg) a vented unit
/// needs its whole buckled fill before it pulls; pre-filled to 15 % of `P_S` it is taut
/// and pulls 100 N within a few ms. The price: the oil it holds (its geometric fill
/// volume), drawn from the rail at `P_S` and vented unused if the upshift never comes.
#[test]
fn prefilled_unit_pulls_at_once_at_the_high_strain_upshift() {
    let (t_vented, held_vented, e_vented) = lag_after(0.146, 100.0, false);
    let (t_pre, held_pre, e_pre) = lag_after(0.146, 100.0, true);
    let g = BundleParams::silicone_bundle().geometry;
    let fill = 2.0 * (g.volume(0.146) - g.volume(0.0));
    eprintln!(
        "lag {t_vented:.3} s vented, {t_pre:.3} s pre-filled; oil held {held_pre:.3e} m3 (fill {fill:.3e}); pre-fill energy {e_pre:.2} J (vented: {e_vented:.2} J)"
    );
    assert!(held_vented.abs() < 1e-3 * fill && e_vented.abs() < 1e-6);
    assert!(t_vented > 0.1, "{t_vented}");
    assert!(t_pre < 0.1 * t_vented, "{t_pre} vs {t_vented}");
    // the pre-filled unit holds (at least) its geometric fill
    assert!(held_pre > fill, "{held_pre} vs {fill}");
    // its cost is the oil at the rail pressure, within the compression of the oil
    let ps = BundleParams::silicone_bundle().supply.pressure;
    assert!(
        (e_pre / (ps * held_pre) - 1.0).abs() < 0.05,
        "{e_pre} J vs P_S V = {} J",
        ps * held_pre
    );
}
