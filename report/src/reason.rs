//! Why a row misses its band: every row outside its band carries one of three reasons,
//! printed in the table's "why outside" column.
//!
//! - `model gap`: a mechanism the model leaves out, named with the experiment that shows
//!   it;
//! - `thesis inconsistent`: the thesis's own numbers disagree with each other, with the
//!   computation that shows it;
//! - `unexplained`: neither is known (the default of a row given no reason).

/// Why a row lies outside its band.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Reason {
    /// A mechanism the model leaves out, with the experiment that showed it.
    ModelGap(String),
    /// The thesis's own numbers disagree; the text gives the computation.
    ThesisInconsistent(String),
    /// No known cause (what was ruled out, if anything).
    Unexplained(String),
}

impl Reason {
    /// `model gap`, `thesis inconsistent` or `unexplained`.
    pub fn name(&self) -> &'static str {
        match self {
            Reason::ModelGap(_) => "model gap",
            Reason::ThesisInconsistent(_) => "thesis inconsistent",
            Reason::Unexplained(_) => "unexplained",
        }
    }

    /// The explanation.
    pub fn text(&self) -> &str {
        match self {
            Reason::ModelGap(t) | Reason::ThesisInconsistent(t) | Reason::Unexplained(t) => t,
        }
    }

    /// `**name**: text` (the name alone when there is no text), for the table.
    pub fn render(&self) -> String {
        let t = self.text().replace('|', "/");
        if t.is_empty() {
            format!("**{}**", self.name())
        } else {
            format!("**{}**: {t}", self.name())
        }
    }
}

/// The 5 % settling time (s) of the underdamped second-order step response with
/// Table 3.2's definitions: rise time `rise` from 0 to 100 % (s), maximum overshoot
/// `overshoot` (%). `zeta = -ln M / sqrt(pi^2 + ln^2 M)` from the overshoot, the damped
/// frequency `omega_d = (pi - acos zeta) / t_r` from the first crossing of the final
/// value, and the time the envelope `e^(-zeta omega_n t) / sqrt(1 - zeta^2)` falls to
/// 5 %: `t_s = (ln 20 - ln sqrt(1 - zeta^2)) / (zeta omega_n)`. `None` for an overshoot
/// outside (0, 100) % or a non-positive rise time.
pub fn second_order_settling(rise: f64, overshoot: f64) -> Option<f64> {
    if !(rise > 0.0 && overshoot > 0.0 && overshoot < 100.0) {
        return None;
    }
    let ln_m = (overshoot / 100.0).ln();
    let zeta = -ln_m / (std::f64::consts::PI.powi(2) + ln_m * ln_m).sqrt();
    let root = (1.0 - zeta * zeta).sqrt();
    let wd = (std::f64::consts::PI - zeta.acos()) / rise;
    let wn = wd / root;
    Some((20.0f64.ln() - root.ln()) / (zeta * wn))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reasons_render_their_name_and_text() {
        let r = Reason::ModelGap("no refill of released units".into());
        assert_eq!(r.render(), "**model gap**: no refill of released units");
        assert_eq!(
            Reason::Unexplained(String::new()).render(),
            "**unexplained**"
        );
        assert_eq!(Reason::ThesisInconsistent("a | b".into()).text(), "a | b");
        assert!(
            !Reason::ThesisInconsistent("a | b".into())
                .render()
                .contains('|')
        );
    }

    #[test]
    fn second_order_settling_follows_rise_and_overshoot() {
        // zeta = 0.5: 16.3 % overshoot; omega_n = 1 rad/s: 0-100 % rise (pi - pi/3) /
        // (sqrt 3 / 2) = 2.418 s; 5 % envelope (ln 20 - ln(sqrt 3 / 2)) / 0.5 = 6.279 s
        let t = second_order_settling(2.418, 16.303).unwrap();
        assert!((t - 6.279).abs() < 0.01, "{t}");
        // more overshoot: less damping, longer settling for the same rise
        assert!(
            second_order_settling(1.0, 30.0).unwrap() > second_order_settling(1.0, 10.0).unwrap()
        );
        assert_eq!(second_order_settling(1.0, 0.0), None);
        assert_eq!(second_order_settling(0.0, 10.0), None);
    }
}
