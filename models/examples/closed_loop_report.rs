//! Prints the closed-loop reproduction of sec 2.6 (Table 2.2, Fig 2.16) and sec 3.5
//! (Table 3.2, phase lag) with the built-in arm and the preset's tuned gains.
//! `cargo run --release --example closed_loop_report`
use hydromuscle_models::recruitment::RecruitmentParams;
use hydromuscle_models::reference::{ReferenceParams, SineReference, SmoothStepReference};
use hydromuscle_models::system::{ControllerKind, System, SystemParams};
use hydromuscle_models::units::deg;

fn lift(load: f64, rec: RecruitmentParams) -> (f64, [f64; 3], usize) {
    let mut s = System::new(SystemParams::chapter2_lift(load, rec).unwrap()).unwrap();
    s.advance(8.0).unwrap(); // ramp + one cycle
    let _ = s.take_shift_events();
    let (w0, e0) = (
        s.bundle().ledger().positive_work,
        s.bundle().ledger().supply_energy,
    );
    let mut lv = [0.0; 3];
    let n = 20_000; // five cycles, as in sec 2.6.1
    for _ in 0..n {
        s.advance(1e-3).unwrap();
        lv[(s.recruitment().level() - 1).min(2)] += 100.0 / n as f64;
    }
    let l = s.bundle().ledger();
    (
        (l.positive_work - w0) / (l.supply_energy - e0),
        lv,
        s.take_shift_events().len(),
    )
}

fn main() {
    println!("sec 2.6: 1/4 Hz lift -25..+5 deg, five steady cycles");
    println!("load kg | SEM eff | VR eff | VR time in RL1/RL2/RL3 % | shifts");
    let (mut a_sem, mut a_vr) = (0.0, 0.0);
    for load in [2.27, 4.54, 6.80, 9.07] {
        let (e_sem, _, _) = lift(load, RecruitmentParams::Sem);
        let (e_vr, lv, n) = lift(load, RecruitmentParams::seed_variable(3));
        a_sem += e_sem / 4.0;
        a_vr += e_vr / 4.0;
        println!(
            "{load:7.2} | {e_sem:7.3} | {e_vr:6.3} | {:5.1} {:5.1} {:5.1} | {n}",
            lv[0], lv[1], lv[2]
        );
    }
    println!(
        "average over 2.27..9.07 kg: SEM {a_sem:.3}, VR {a_vr:.3} (seed over 0..9.07 kg: 0.39, 0.57)"
    );

    println!("\nsec 3.5: SEM at 7.6 bar, 4.54 kg, 10 deg peak-to-peak");
    for kind in [
        ControllerKind::Pi,
        ControllerKind::PiFeedforward,
        ControllerKind::PiPFeedforward,
    ] {
        for f in [0.25, 1.0] {
            let r = ReferenceParams::Sine(SineReference::chapter3_tracking(deg(0.0), f));
            let mut s = System::new(SystemParams::chapter3(kind, r).unwrap()).unwrap();
            s.advance(6.0).unwrap();
            let (mut se, mut n, mut amax, mut rmax) = (0.0, 0.0, f64::MIN, f64::MIN);
            for _ in 0..4000 {
                s.advance(1e-3).unwrap();
                let o = s.outputs();
                se += (o.reference_angle - o.angle).powi(2);
                n += 1.0;
                amax = amax.max(o.angle);
                rmax = rmax.max(o.reference_angle);
            }
            println!(
                "{kind:?} {f} Hz: RMS error {:.3} deg, peak {:.2} deg (ref {:.2})",
                (se / n).sqrt().to_degrees(),
                amax.to_degrees(),
                rmax.to_degrees()
            );
        }
        let st = SmoothStepReference::eq_3_9();
        let mut s = System::new(
            SystemParams::chapter3(kind, ReferenceParams::SmoothStep(st.clone())).unwrap(),
        )
        .unwrap();
        s.advance(5.0).unwrap();
        let (mut last_out, mut peak, mut t100) = (st.time, f64::MIN, None);
        for _ in 0..8000 {
            s.advance(1e-3).unwrap();
            let o = s.outputs();
            if (o.angle - st.final_angle()).abs() > 0.05 * st.step {
                last_out = o.time;
            }
            if t100.is_none() && o.angle >= st.final_angle() {
                t100 = Some(o.time);
            }
            peak = peak.max(o.angle);
        }
        println!(
            "{kind:?} step (Eq 3.9): rise 0->100 % {:?} s after 5.0 s, settling 5 % {:.3} s after the midpoint, overshoot {:.1} %",
            t100.map(|t| ((t - 5.0) * 1000.0).round() / 1000.0),
            last_out - st.time,
            (peak - st.final_angle()) / st.step * 100.0
        );
    }
}
