//! Hydraulic figures of the silicone bundle: entrained air (sec 2.2.2), flow gain
//! (Eq 3.5), the upshift fill lag (sec 2.6.1), the rig pump's droop (sec 2.6.2) and the
//! energy ledger of a vented-RL1 lift. Run: `cargo run -p hydromuscle-models --release
//! --example bundle_hydraulics`.

use hydromuscle_models::physics::bundle::{Bundle, BundleInputs, BundleParams};
use hydromuscle_models::physics::fluid::{FluidParams, RIG_PRESSURE};
use hydromuscle_models::physics::supply::SupplyParams;
use hydromuscle_models::physics::valve::VENT_COMMAND;
use hydromuscle_models::units::{bar, lpm, to_lpm};

fn main() -> hydromuscle_models::Result<()> {
    let oil = FluidParams::hydraulic_oil();
    let aerated = FluidParams::hydraulic_oil_with_air(0.01);
    println!(
        "sec 2.2.2: 1 % air lowers the oil's bulk modulus at 7.6 bar by {:.1} % (thesis: 75 %)",
        100.0
            * (1.0
                - aerated.effective_bulk_modulus(RIG_PRESSURE)
                    / oil.effective_bulk_modulus(RIG_PRESSURE))
    );
    let p = BundleParams::try_silicone_bundle()?;
    println!(
        "Eq 3.5: K_q0 = {:.3} Lpm/V at 7.6 bar, {:.3} Lpm/V at 827 kPa",
        to_lpm(p.valve.flow_gain(bar(7.6))),
        to_lpm(p.valve.flow_gain(p.supply.pressure))
    );
    println!(
        "sec 2.6.2: rig pump at the SEM lift's peak flow {:.2} Lpm: {:.0} kPa of {:.0} kPa",
        2.34,
        p.supply.droop_pressure(lpm(2.34)) / 1e3,
        p.supply.pressure / 1e3
    );

    // upshift lag: a vented unit recruited with 1 V at the arm's two extreme strains
    for eps in [0.044, 0.146] {
        let mut q = p.clone();
        q.supply = SupplyParams::ideal(p.supply.pressure);
        let l = q.geometry.l0 * (1.0 - eps);
        let mut b = Bundle::at_rest(q.clone(), &[l; 6])?;
        let m0 = b.unit_content(0);
        let mut t = 0.0;
        while b.fiber_tension(0) + b.fiber_tension(1) < 100.0 && t < 5.0 {
            b.step(
                1e-4,
                &BundleInputs {
                    valve_commands: &[1.0, VENT_COMMAND, VENT_COMMAND],
                    chords: &[l; 6],
                    chord_rates: &[0.0; 6],
                },
            )?;
            t += 1e-4;
        }
        println!(
            "sec 2.6.1: unit recruited at {:.1} % strain pulls 100 N after {:.3} s, having taken {:.1} mL",
            100.0 * eps,
            t,
            (b.unit_content(0) - m0) * 1e6
        );
    }

    // RL1 lift: unit 1 active, units 2 and 3 vented, chords shortening 4.4 -> 14.6 %
    let mut b = Bundle::new(p.clone())?;
    let l0 = p.geometry.l0;
    let (e0, e1, dur) = (0.044, 0.146, 2.0);
    let rate = -(e1 - e0) * l0 / dur;
    let fill = [l0 * (1.0 - e0); 6];
    for _ in 0..1000 {
        b.step(
            1e-3,
            &BundleInputs {
                valve_commands: &[1.0, VENT_COMMAND, VENT_COMMAND],
                chords: &fill,
                chord_rates: &[0.0; 6],
            },
        )?;
    }
    let before = b.ledger().clone();
    let n = (dur / 1e-3) as usize;
    for k in 0..n {
        let c = [l0 * (1.0 - e0) + rate * k as f64 * 1e-3; 6];
        b.step(
            1e-3,
            &BundleInputs {
                valve_commands: &[3.0, VENT_COMMAND, VENT_COMMAND],
                chords: &c,
                chord_rates: &[rate; 6],
            },
        )?;
    }
    let l = b.ledger();
    let d = |a: f64, b: f64| a - b;
    println!("RL1 lift 4.4 -> 14.6 % strain in 2 s at 3 V (energies of the lift, J):");
    println!(
        "  supply   {:8.3}",
        d(l.supply_energy, before.supply_energy)
    );
    println!(
        "  work+    {:8.3}",
        d(l.positive_work, before.positive_work)
    );
    println!(
        "  throttle {:8.3}",
        d(l.throttling_loss, before.throttling_loss)
    );
    println!(
        "  transd.  {:8.3}",
        d(l.transduction_loss, before.transduction_loss)
    );
    println!(
        "  stored   {:8.3}",
        d(l.stored_energy, before.stored_energy)
    );
    println!(
        "  numeric  {:8.4}",
        d(l.numerical_dissipation, before.numerical_dissipation)
    );
    println!(
        "  efficiency of the lift {:.1} %, ledger closure {:.1e} (relative)",
        100.0 * d(l.positive_work, before.positive_work) / d(l.supply_energy, before.supply_energy),
        l.relative_closure_error()
    );
    Ok(())
}
