//! Prints the closed-loop reproduction of sec 2.6 (Table 2.2, Fig 2.16) and sec 3.5
//! (Table 3.2, phase lag) with the built-in arm and the preset's tuned gains.
//! `cargo run --release --example closed_loop_report`
use hydromuscle_models::lift::{LiftOptions, run_lift};
use hydromuscle_models::operating_efficiency::average_operating_efficiency;
use hydromuscle_models::recruitment::{RecruitmentParams, RecruitmentThresholds};
use hydromuscle_models::reference::{ReferenceParams, SineReference, SmoothStepReference};
use hydromuscle_models::supply::{SupplyModel, SupplyParams};
use hydromuscle_models::system::{ControllerKind, System, SystemParams};
use hydromuscle_models::units::{bar, deg, psi};

fn main() {
    println!("sec 2.6: 1/4 Hz lift -25..+5 deg, five steady cycles (lift::run_lift)");
    println!(
        "load kg | SEM eff | VR eff | VR time in RL1/RL2/RL3 % | shifts | upshift lag s | VR lag deg"
    );
    let o = LiftOptions::default();
    let (mut a_sem, mut a_vr) = (0.0, 0.0);
    for load in [2.27, 4.54, 6.80, 9.07] {
        let sem = run_lift(load, RecruitmentParams::Sem, &o).unwrap();
        let vr = run_lift(load, RecruitmentParams::seed_variable(3), &o).unwrap();
        a_sem += sem.efficiency / 4.0;
        a_vr += vr.efficiency / 4.0;
        let t = &vr.time_in_level;
        println!(
            "{load:7.2} | {:7.3} | {:6.3} | {:5.1} {:5.1} {:5.1} | {:6} | {:.3} | {:.1}",
            sem.efficiency,
            vr.efficiency,
            100.0 * t[0],
            100.0 * t[1],
            100.0 * t[2],
            vr.shifts,
            vr.upshift_lag,
            vr.phase_lag.to_degrees()
        );
    }
    println!(
        "average over 2.27..9.07 kg: SEM {a_sem:.3}, VR {a_vr:.3} (seed over 0..9.07 kg: 0.39, 0.57)"
    );

    println!("\nfuture direction 4: pre-filling the next unit from 70 % of P_S");
    let pre = RecruitmentParams::Variable(RecruitmentThresholds::seed(3).with_prefill(0.7));
    for load in [4.54, 6.80, 9.07] {
        let vr = run_lift(load, pre.clone(), &o).unwrap();
        let t = &vr.time_in_level;
        println!(
            "{load:7.2} kg: eff {:.3}, RL1/RL2/RL3 {:.1} {:.1} {:.1} %, {} shifts, upshift lag {:.3} s, RMS error {:.2} deg",
            vr.efficiency,
            100.0 * t[0],
            100.0 * t[1],
            100.0 * t[2],
            vr.shifts,
            vr.upshift_lag,
            vr.rms_error.to_degrees()
        );
    }

    println!("\nfuture direction 5: load-sensing pump (margin 0.7 bar, max 827 kPa)");
    let ls = LiftOptions {
        supply: Some(SupplyParams {
            pressure: psi(120.0),
            tank_pressure: 0.0,
            model: SupplyModel::LoadSensing { margin: bar(0.7) },
        }),
        ..LiftOptions::default()
    };
    for load in [2.27, 4.54, 6.80, 9.07] {
        let sem = run_lift(load, RecruitmentParams::Sem, &ls).unwrap();
        let vr = run_lift(load, RecruitmentParams::seed_variable(3), &ls).unwrap();
        println!(
            "{load:7.2} kg: SEM {:.3}, VR {:.3}",
            sem.efficiency, vr.efficiency
        );
    }

    println!(
        "\nfuture direction 2: n units of 2 fibers, loads 2.27/4.54/6.80 kg x n/3, ideal 827 kPa rail"
    );
    for n in [1usize, 2, 3, 4, 6, 8, 10] {
        let (mut vr, mut sem) = (0.0, 0.0);
        for l3 in [2.27, 4.54, 6.80] {
            let o = LiftOptions {
                layout: Some((n, 2)),
                supply: Some(SupplyParams::ideal(psi(120.0))),
                gains_from_sem_at: Some(l3),
                ..LiftOptions::default()
            };
            let load = l3 * n as f64 / 3.0;
            vr += run_lift(load, RecruitmentParams::seed_variable(n), &o)
                .unwrap()
                .efficiency
                / 3.0;
            sem += run_lift(load, RecruitmentParams::Sem, &o)
                .unwrap()
                .efficiency
                / 3.0;
        }
        println!(
            "n = {n:2}: VR {vr:.3}, SEM {sem:.3}, Eq 2.6 (throttling only) {:.3}",
            average_operating_efficiency(n).unwrap()
        );
    }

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
