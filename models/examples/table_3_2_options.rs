//! Table 3.2 and Fig 3.11 with the hardware gain set both ways: the thesis's control
//! options (the default: no anti-windup, unlimited cascade pressure reference, the
//! feedforward at the valve; delay and settling times from the step's start) and, with
//! `limited`, this model's earlier choices (`ControlOptions::limited`). Per controller:
//! rise, delay, settling (s), overshoot (%), then dB and lag at 1/8..1 Hz, the largest
//! command at 1 Hz (Fig 3.13: under 1.5 V), the pressure ratio range and the RMS error.
//! `cargo run --release -p hydromuscle-models --example table_3_2_options [-- limited]`
use hydromuscle_models::control::{ControlOptions, ControllerKind};
use hydromuscle_models::reference::{ReferenceParams, SineReference};
use hydromuscle_models::rig::gains::GainSet;
use hydromuscle_models::studies::frequency_response::tracking_point;
use hydromuscle_models::studies::step_response::{rested_eq_3_9, smooth_step_response_with};
use hydromuscle_models::system::SystemParams;
use hydromuscle_signal::StepClock;
fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let limited = args.iter().any(|a| a == "limited");
    for kind in [
        ControllerKind::Pi,
        ControllerKind::PiFeedforward,
        ControllerKind::PiPFeedforward,
    ] {
        let mut base = SystemParams::chapter3_with_gains(
            kind,
            ReferenceParams::External,
            GainSet::HardwareUltimateGain,
        )
        .unwrap();
        if limited {
            base.control_options = ControlOptions::limited();
        }
        let m = smooth_step_response_with(&base, rested_eq_3_9(), 10.0, StepClock::Start).unwrap();
        print!(
            "{kind:?}: rise {:.2} delay {:.3} settle {:.2} OS {:.1} |",
            m.rise_time.unwrap_or(f64::NAN),
            m.delay_time.unwrap_or(f64::NAN),
            m.settling_time.unwrap_or(f64::NAN),
            m.overshoot_percent
        );
        for k in [1usize, 2, 3, 4, 8] {
            let f = k as f64 / 8.0;
            let t = tracking_point(
                &base,
                SineReference::chapter3_tracking(0.0, f),
                4.0 + 2.0 / f.min(1.0),
                2,
            )
            .unwrap();
            print!(" {f}: {:.1}dB {:.0}deg", t.amplitude_ratio_db, t.phase_lag);
            if k == 8 {
                print!(
                    " umax {:.2} P/PS {:.2}..{:.2} rms {:.2}",
                    t.max_command,
                    t.min_pressure_ratio,
                    t.max_pressure_ratio,
                    t.rms_error.to_degrees()
                );
            }
        }
        println!();
    }
}
