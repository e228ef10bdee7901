//! One colour per thing across every plot of a run folder and every report figure: each
//! motor unit (MU1..MU6), each recruitment scheme (SEM, variable recruitment) and each
//! controller (PI, PI + FF, PI-P + FF) keeps its colour wherever it is drawn; the bundle
//! or measured signal is near-black and references and the supply are grey. Other
//! categories (loads, materials, levels) take [`GENERAL`] by position.
//!
//! Colours from Tableau 10 / 20 (they print and read well, and stay apart for the common
//! colour-vision deficiencies better than a rainbow).

/// An sRGB colour, 0..=255 per channel.
pub type Rgb = (u8, u8, u8);

/// MU1..MU6 (motor unit k is `MOTOR_UNITS[k - 1]`).
pub const MOTOR_UNITS: [Rgb; 6] = [
    (31, 119, 180),
    (255, 127, 14),
    (44, 160, 44),
    (214, 39, 40),
    (148, 103, 189),
    (140, 86, 75),
];

/// The colour of motor unit `k` (1-based; beyond 6 they repeat).
pub fn motor_unit(k: usize) -> Rgb {
    MOTOR_UNITS[(k.max(1) - 1) % MOTOR_UNITS.len()]
}

/// The bundle's total, the measured angle: near-black.
pub const BUNDLE: Rgb = (33, 33, 33);
/// The measured arm angle (as the bundle: the rig's own signal).
pub const MEASURED: Rgb = BUNDLE;
/// A reference (the setpoint), drawn dashed.
pub const REFERENCE: Rgb = (127, 127, 127);
/// The supply (rail pressure P_S), drawn dashed.
pub const SUPPLY: Rgb = (127, 127, 127);
/// The thesis's own numbers beside ours.
pub const THESIS: Rgb = (0, 0, 0);

/// The single equivalent muscle (sec 2.5.2).
pub const SEM: Rgb = (23, 190, 207);
/// Variable recruitment (sec 2.5.3).
pub const VR: Rgb = (227, 119, 194);

/// PI (sec 3.3.1), PI + feedforward (sec 3.3.2), cascaded PI-P + feedforward (sec 3.3.3).
pub const CONTROLLERS: [Rgb; 3] = [(188, 189, 34), (57, 59, 121), (0, 128, 128)];

/// Mechanical power (Eq 2.19's integrand).
pub const MECHANICAL: Rgb = (99, 121, 57);
/// Fluid power P_S Q_S (Eq 2.20's integrand).
pub const FLUID: Rgb = (231, 150, 156);

/// Colours of other categories, by position (Tableau 20's darker half, apart from the
/// roles above).
pub const GENERAL: [Rgb; 8] = [
    (31, 119, 180),
    (214, 39, 40),
    (44, 160, 44),
    (255, 127, 14),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (23, 190, 207),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roles_are_told_apart() {
        let mut all: Vec<Rgb> = MOTOR_UNITS.to_vec();
        all.extend([BUNDLE, REFERENCE, SEM, VR, MECHANICAL, FLUID]);
        all.extend(CONTROLLERS);
        for (i, a) in all.iter().enumerate() {
            for b in &all[i + 1..] {
                let d = (a.0 as i32 - b.0 as i32).abs()
                    + (a.1 as i32 - b.1 as i32).abs()
                    + (a.2 as i32 - b.2 as i32).abs();
                assert!(d > 60, "{a:?} and {b:?} look alike");
            }
        }
        assert_eq!(motor_unit(1), MOTOR_UNITS[0]);
        assert_eq!(motor_unit(7), MOTOR_UNITS[0]);
    }
}
