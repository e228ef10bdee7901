//! The known cause of each row that misses its band ([`Reason`]), by row id: what the
//! model leaves out (with the experiment that showed it), where the thesis's own numbers
//! disagree (with the computation), or that no cause is known (with what was ruled
//! out). Attached to the rows after they are made ([`annotate`]); a row that is inside
//! its band prints none, a row outside with no entry here prints `unexplained`.

use crate::band::Row;
use crate::chapter3::{CONTROLLERS, TABLE_3_2};
use crate::reason::{Reason, second_order_settling};

/// The VR averages: our lifts follow the thesis's own model on our presets, and the
/// thesis's measured average lies above that model.
const SUPPLY: &str = "our lifts follow the thesis's own simple model on these presets \
    (Eq 2.21 + 2.18 + 2.9, the check rows `ch2.fig2_16.vr.*`: VR inside at 0, 4.54, 6.80 \
    and 9.07 kg), and the thesis's measured 57 % lies above that model; the thesis says \
    its pump's supply \"would drop by about 10% at peak flow conditions, resulting in \
    less fluid energy delivered than our assumed constant supply pressure\" (sec \
    2.6.2): the rail here is held at 827 kPa";

/// Table 3.2's PI rows the identified plant does not meet: the response the shipped
/// gains give and what was ruled out.
const TABLE_3_2_RULED_OUT: &str = "no cause found: without force hysteresis, with \
    10x the elbow's friction, with the thesis's departures as options (ControlOptions, \
    StepClock) the metric stays (docs/known-limits.md); the thesis gives no data for a \
    volume-strain hysteresis or creep";

/// The reason for row `id`, if one is known.
pub fn reason(id: &str) -> Option<Reason> {
    if let Some(r) = settling(id) {
        return Some(r);
    }
    let gap = |t: &str| Some(Reason::ModelGap(t.to_string()));
    let unexplained = |t: &str| Some(Reason::Unexplained(t.to_string()));
    match id {
        "ch2.lift_efficiency_avg.vr"
        | "ch2.lift_efficiency_avg.vr_minus_sem"
        | "ch2.lift_efficiency_avg.vr_over_sem" => gap(SUPPLY),
        "ch2.vr_over_sem.2.27kg" => unexplained(
            "the calibrated arm (6.608 N m, for the SEM's 39 %) puts RL1 at its capacity \
             near +5 deg and the level toggles into RL2 (12 % of the cycle, Table 2.2: \
             none), which costs RL2's oil",
        ),
        _ if id.starts_with("ch2.vr_over_sem.") => unexplained(
            "VR is on the thesis's own model at this load (check row `ch2.fig2_16.vr.*`) \
             but the SEM lies above it: the SEM lift overshoots the -25..+5 deg sweep and \
             does more work than the model counts",
        ),
        _ if id.starts_with("ch2.table_2_2.") => unexplained(
            "the calibration's residual: Table 2.2's 2.27 kg row (all RL1) and the SEM's \
             39 % pull the arm's moment apart (models studies::rig_calibration)",
        ),
        "ch3.pi.phase_lag_0.25hz" | "ch3.pi.bandwidth" | "ch3.pi.rms_error_max" => gap(
            "the chapter 3 PI is the Tyreus-Luyben set from one identified point (-11 dB \
             at 1 Hz): on this plant no Tyreus-Luyben PI with that point lags more than \
             ~43 deg at 1/4 Hz (models examples/hardware_gains); the plant's lag at 1/4 \
             Hz is not the rig's",
        ),
        "ch3.disturbance.load_step.pipff_over_pi.peak"
        | "ch3.disturbance.load_step.pipff_over_pi.iae" => unexplained(
            "the simulated cascade's inner P loop holds its pressure reference against \
             the load and bleeds oil when the load raises the pressure; the thesis rates \
             the cascade's rejection 'good' (Table 3.2) without a load-step experiment",
        ),
        _ if id.starts_with("ch3.disturbance.supply_drop.") => unexplained(
            "the feedforward's valve-flow term sees the 10 % supply drop (Eq 3.6's \
             flow gain at the nominal supply) and PI alone does not",
        ),
        _ if id.starts_with("ch3.table_3_2.") => unexplained(TABLE_3_2_RULED_OUT),
        _ if id.starts_with("ch1.") => unexplained(
            "chapter 1's bladder presets are calibrated to its blocked-force, free-strain \
             and hysteresis rows; the cycle efficiencies follow from them and no \
             parameter was fitted to these",
        ),
        _ => None,
    }
}

/// Table 3.2's settling rows: a second-order response with the table's own rise time
/// and overshoot settles much sooner than the table says.
fn settling(id: &str) -> Option<Reason> {
    let (c, _) = CONTROLLERS
        .iter()
        .enumerate()
        .find(|(_, (suffix, _))| id == format!("ch3.table_3_2.{suffix}.settling"))?;
    let [rise, _, settle, overshoot] = TABLE_3_2[c];
    let t = second_order_settling(rise, overshoot)?;
    Some(Reason::ThesisInconsistent(format!(
        "a second-order step response with Table 3.2's own rise time ({rise} s, 0-100 %) \
         and overshoot ({overshoot} %) settles to 5 % in {t:.2} s, not {settle} s: the \
         table's settling needs a slow mode its rise and overshoot do not show (zeta \
         from the overshoot, omega_d = (pi - acos zeta) / t_r, 5 % envelope)"
    )))
}

/// Attaches [`reason`] to every row outside its band that has none.
pub fn annotate(rows: &mut [Row]) {
    for r in rows
        .iter_mut()
        .filter(|r| !r.inside() && r.reason.is_none())
    {
        r.reason = reason(&r.id);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_3_2s_settling_is_inconsistent_with_its_rise_and_overshoot() {
        for (suffix, want) in [("pi", "2.88"), ("piff", "1.44"), ("pipff", "0.81")] {
            let r = reason(&format!("ch3.table_3_2.{suffix}.settling")).unwrap();
            assert_eq!(r.name(), "thesis inconsistent");
            assert!(
                r.text().contains(&format!("{want:.1}")),
                "{suffix}: {}",
                r.text()
            );
        }
        assert_eq!(
            reason("ch3.table_3_2.pi.rise").unwrap().name(),
            "unexplained"
        );
        assert_eq!(
            reason("ch2.lift_efficiency_avg.vr").unwrap().name(),
            "model gap"
        );
        assert_eq!(
            reason("ch2.vr_over_sem.9.07kg").unwrap().name(),
            "unexplained"
        );
        assert_eq!(reason("no.such.row"), None);
    }
}
