//! Millisecond trace of a window of one chapter 2 lift around its recruitment shifts:
//! level, effective pressure over the measured supply pressure, unit pressures, valve
//! command, spools, angle, arm rate, tension.
//!
//! ```text
//! cargo run --release -p hydromuscle-models --example shift_trace -- \
//!     [--load KG] [--from S] [--to S] [--stride MS] [--recruitment vr|sem|rl1|rl2|rl3] \
//!     [--gains simulated|hardware] [--prefill FRACTION]
//! ```
//!
//! The gains default to the **simulated** Tyreus-Luyben tuning (`GainSet::SimulatedTuning`,
//! what `SystemParams::chapter2_lift` uses), not the hardware set the shipped scenarios
//! run with (`--gains hardware`, `GainSet::HardwareUltimateGain`): the simulated loops are
//! about ten times stiffer and shift far more often (README, Known limits). Bad values are
//! refused with the flag and the value, never replaced by a default.
use hydromuscle_models::recruitment::{RecruitmentParams, RecruitmentThresholds};
use hydromuscle_models::rig::gains::GainSet;
use hydromuscle_models::system::{System, SystemParams};

const USAGE: &str = "\
shift_trace: millisecond trace of a chapter 2 lift around its recruitment shifts

options (defaults in brackets):
  --load KG              load at L, kg, 0..=9.07 [4.54]
  --from S               start of the window, s [8]
  --to S                 end of the window, s, > --from, <= 120 [12]
  --stride MS            print every MS-th millisecond, >= 1 [1]
  --recruitment MODE     vr (orderly state machine), sem, rl1, rl2 or rl3 (a fixed level) [vr]
  --gains SET            simulated (Tyreus-Luyben on the simulated rig) or hardware
                         (the set the shipped scenarios use) [simulated]
  --prefill FRACTION     pre-fill the next unit from this fraction of the upshift
                         threshold, in (0, 1); 0 = off (future direction 4) [0]
  -h, --help             this text";

struct Args {
    load: f64,
    from: f64,
    to: f64,
    stride: usize,
    recruitment: String,
    gains: GainSet,
    prefill: f64,
}

fn parse(args: &[String]) -> Result<Option<Args>, String> {
    let mut a = Args {
        load: 4.54,
        from: 8.0,
        to: 12.0,
        stride: 1,
        recruitment: "vr".into(),
        gains: GainSet::SimulatedTuning,
        prefill: 0.0,
    };
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        if flag == "-h" || flag == "--help" {
            return Ok(None);
        }
        let value = it
            .next()
            .ok_or_else(|| format!("{flag} needs a value (see --help)"))?;
        let num = |lo: f64, hi: f64| -> Result<f64, String> {
            let v: f64 = value
                .parse()
                .map_err(|_| format!("{flag} {value}: not a number"))?;
            if v.is_finite() && v >= lo && v <= hi {
                Ok(v)
            } else {
                Err(format!("{flag} {value}: must lie in [{lo}, {hi}]"))
            }
        };
        match flag.as_str() {
            "--load" => a.load = num(0.0, 9.07)?,
            "--from" => a.from = num(0.0, 120.0)?,
            "--to" => a.to = num(0.0, 120.0)?,
            "--stride" => {
                a.stride = value
                    .parse()
                    .ok()
                    .filter(|s| *s >= 1)
                    .ok_or_else(|| format!("--stride {value}: must be a whole number >= 1"))?
            }
            "--recruitment" => {
                if !["vr", "sem", "rl1", "rl2", "rl3"].contains(&value.as_str()) {
                    return Err(format!(
                        "--recruitment {value}: must be vr, sem, rl1, rl2 or rl3"
                    ));
                }
                a.recruitment = value.clone()
            }
            "--gains" => {
                a.gains = match value.as_str() {
                    "simulated" => GainSet::SimulatedTuning,
                    "hardware" => GainSet::HardwareUltimateGain,
                    _ => return Err(format!("--gains {value}: must be simulated or hardware")),
                }
            }
            "--prefill" => {
                a.prefill = num(0.0, 1.0)?;
                if a.prefill >= 1.0 {
                    return Err(format!("--prefill {value}: must be below 1"));
                }
            }
            other => return Err(format!("unknown option {other} (see --help)")),
        }
    }
    if a.to <= a.from {
        return Err(format!("--to {} must be after --from {}", a.to, a.from));
    }
    Ok(Some(a))
}

fn main() {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    let a = match parse(&argv) {
        Ok(Some(a)) => a,
        Ok(None) => {
            println!("{USAGE}");
            return;
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    };
    let (load, t0, t1, stride) = (a.load, a.from, a.to, a.stride as f64);
    let rec = match a.recruitment.as_str() {
        "sem" => RecruitmentParams::Sem,
        l if l.starts_with("rl") => RecruitmentParams::Fixed {
            level: l[2..].parse().expect("checked by parse"),
        },
        _ => {
            let mut th = RecruitmentThresholds::thesis(3);
            th.prefill_threshold = a.prefill;
            RecruitmentParams::Variable(th)
        }
    };
    println!(
        "# {load} kg, {} recruitment, {} gains, t = {t0} .. {t1} s",
        a.recruitment,
        match a.gains {
            GainSet::SimulatedTuning => "simulated (Tyreus-Luyben on the model)",
            _ => "hardware ultimate-gain",
        }
    );
    let p = SystemParams::chapter2_lift_with_gains(load, rec, a.gains).unwrap();
    let mut s = System::new(p).unwrap();
    s.advance(t0).unwrap();
    println!(
        "t | ref | angle | rate deg/s | RL | Peff/PS | P1 P2 P3 /PS | PS kPa | cmd | x1 x2 x3 | F N | Q_S l/min"
    );
    let n = ((t1 - t0) / 1e-3).round() as usize;
    for k in 0..n {
        s.advance(1e-3).unwrap();
        for e in s.take_shift_events() {
            println!(
                "  shift {} -> {} at {:.3}, Peff/PS {:.3}",
                e.from,
                e.to,
                e.time,
                e.effective_pressure / e.supply_pressure
            );
        }
        if k % (stride as usize).max(1) == 0 {
            let o = s.outputs();
            let ps = o.supply_pressure;
            let pe = s.recruitment().effective_pressure(&o.unit_pressure);
            let g = |v: &Vec<f64>, i: usize| v.get(i).copied().unwrap_or(0.0);
            println!(
                "{:.3} | {:6.2} | {:6.2} | {:7.1} | {} | {:.3} | {:.3} {:.3} {:.3} | {:.0} | {:6.2} | {:5.2} {:5.2} {:5.2} | {:7.1} | {:.2}",
                o.time,
                o.reference_angle.to_degrees(),
                o.angle.to_degrees(),
                o.angular_rate.to_degrees(),
                o.recruitment_level,
                pe / ps,
                g(&o.unit_pressure, 0) / ps,
                g(&o.unit_pressure, 1) / ps,
                g(&o.unit_pressure, 2) / ps,
                ps / 1e3,
                o.control.command,
                g(&o.spool_position, 0),
                g(&o.spool_position, 1),
                g(&o.spool_position, 2),
                o.total_tension,
                o.supply_flow * 6e4
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(s: &str) -> Vec<String> {
        s.split_whitespace().map(String::from).collect()
    }

    /// Regression. Symptom: `shift_trace` took positional arguments, had no
    /// `--help`, and silently replaced a bad value by its default. Fix: named options,
    /// `--help`, and every bad value refused with its flag.
    #[test]
    fn bad_values_are_refused_not_replaced() {
        for bad in [
            "--load heavy",
            "--load -1",
            "--load 20",
            "--stride 0",
            "--stride 1.5",
            "--from 5 --to 4",
            "--recruitment rl9",
            "--gains fast",
            "--prefill 1",
            "--wat 3",
            "--load",
        ] {
            let e = parse(&args(bad))
                .err()
                .unwrap_or_else(|| panic!("{bad} accepted"));
            let flag = bad.split_whitespace().next().unwrap();
            assert!(e.contains(flag), "{bad}: {e}");
        }
        assert!(parse(&args("--help")).unwrap().is_none());
        let a = parse(&args(
            "--load 6.8 --from 1 --to 2 --gains hardware --recruitment sem",
        ))
        .unwrap()
        .unwrap();
        assert_eq!((a.load, a.from, a.to), (6.8, 1.0, 2.0));
        assert_eq!(a.gains, GainSet::HardwareUltimateGain);
        let d = parse(&[]).unwrap().unwrap();
        assert_eq!(
            d.gains,
            GainSet::SimulatedTuning,
            "the default set, stated in --help"
        );
        assert!(USAGE.contains("simulated"));
    }
}
