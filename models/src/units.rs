//! Unit conversions used at the edges (presets, reports, FMU display units).
//!
//! Everything inside the crate is SI: m, m^3, Pa, N, s, rad, m^3/s, V.

/// Pascals per bar.
pub const PA_PER_BAR: f64 = 1.0e5;
/// Pascals per psi.
pub const PA_PER_PSI: f64 = 6_894.757_293_168_361;
/// Newtons per pound-force.
pub const N_PER_LBF: f64 = 4.448_221_615_260_5;
/// Kilograms per pound (mass).
pub const KG_PER_LB: f64 = 0.453_592_37;
/// m^3/s per litre per minute.
pub const M3S_PER_LPM: f64 = 1.0e-3 / 60.0;
/// Standard gravity, m/s^2.
pub const G: f64 = 9.806_65;
/// Standard atmospheric pressure, Pa (absolute), used by the isothermal gas law.
pub const P_ATM: f64 = 101_325.0;

/// bar -> Pa.
pub fn bar(p_bar: f64) -> f64 {
    p_bar * PA_PER_BAR
}
/// Pa -> bar.
pub fn to_bar(p_pa: f64) -> f64 {
    p_pa / PA_PER_BAR
}
/// psi -> Pa.
pub fn psi(p_psi: f64) -> f64 {
    p_psi * PA_PER_PSI
}
/// Pa -> psi.
pub fn to_psi(p_pa: f64) -> f64 {
    p_pa / PA_PER_PSI
}
/// degrees -> radians.
pub fn deg(angle_deg: f64) -> f64 {
    angle_deg.to_radians()
}
/// radians -> degrees.
pub fn to_deg(angle_rad: f64) -> f64 {
    angle_rad.to_degrees()
}
/// L/min -> m^3/s.
pub fn lpm(q_lpm: f64) -> f64 {
    q_lpm * M3S_PER_LPM
}
/// m^3/s -> L/min.
pub fn to_lpm(q_m3s: f64) -> f64 {
    q_m3s / M3S_PER_LPM
}
/// Valve orifice coefficient: Lpm / V / sqrt(bar) -> m^3/s / V / sqrt(Pa).
pub fn cv_from_lpm_per_v_sqrt_bar(cv: f64) -> f64 {
    cv * M3S_PER_LPM / PA_PER_BAR.sqrt()
}
/// Valve orifice coefficient: m^3/s / V / sqrt(Pa) -> Lpm / V / sqrt(bar).
pub fn cv_to_lpm_per_v_sqrt_bar(cv: f64) -> f64 {
    cv / M3S_PER_LPM * PA_PER_BAR.sqrt()
}

/// Converts `value` given in `unit` to SI, checking that the unit measures the
/// quantity whose SI unit is `si_unit`. Returns `None` for an unknown or mismatched unit.
///
/// Known units: `m`, `mm`, `cm`, `in`; `m3`, `mL`, `L`; `Pa`, `kPa`, `MPa`, `bar`, `psi`;
/// `N`, `lbf`; `kg`, `lb`, `g`; `rad`, `deg`; `s`, `ms`; `Hz`; `V`; `m3/s`, `Lpm`;
/// `m3/s/V/sqrt(Pa)`, `Lpm/V/sqrt(bar)`; `1` (dimensionless); `dB` (amplitude ratio
/// in decibels, kept as is); `1/Pa`, `1/bar`;
/// `kg*m2`; `N*m*s/rad`; `N*m`; `rad/s`, `deg/s`; `N*m/rad`; controller gains `V/rad`,
/// `V/deg`, `V/rad/s`, `V/deg/s`, `Pa/rad`, `bar/deg`, `Pa/rad/s`, `bar/deg/s`, `V/Pa`,
/// `V/bar`; `m/s2`.
pub fn to_si(value: f64, unit: &str, si_unit: &str) -> Option<f64> {
    let (factor, si) = match unit {
        "m" => (1.0, "m"),
        "mm" => (1e-3, "m"),
        "cm" => (1e-2, "m"),
        "in" => (0.0254, "m"),
        "m3" => (1.0, "m3"),
        "mL" => (1e-6, "m3"),
        "L" => (1e-3, "m3"),
        "Pa" => (1.0, "Pa"),
        "kPa" => (1e3, "Pa"),
        "MPa" => (1e6, "Pa"),
        "GPa" => (1e9, "Pa"),
        "bar" => (PA_PER_BAR, "Pa"),
        "psi" => (PA_PER_PSI, "Pa"),
        "N" => (1.0, "N"),
        "lbf" => (N_PER_LBF, "N"),
        "kg" => (1.0, "kg"),
        "g" => (1e-3, "kg"),
        "lb" => (KG_PER_LB, "kg"),
        "rad" => (1.0, "rad"),
        "deg" => (std::f64::consts::PI / 180.0, "rad"),
        "s" => (1.0, "s"),
        "ms" => (1e-3, "s"),
        "Hz" => (1.0, "Hz"),
        "V" => (1.0, "V"),
        "m3/s" => (1.0, "m3/s"),
        "Lpm" => (M3S_PER_LPM, "m3/s"),
        "m3/s/V/sqrt(Pa)" => (1.0, "m3/s/V/sqrt(Pa)"),
        "Lpm/V/sqrt(bar)" => (M3S_PER_LPM / PA_PER_BAR.sqrt(), "m3/s/V/sqrt(Pa)"),
        "1" => (1.0, "1"),
        "dB" => (1.0, "dB"),
        "1/Pa" => (1.0, "1/Pa"),
        "1/bar" => (1.0 / PA_PER_BAR, "1/Pa"),
        "kg*m2" => (1.0, "kg*m2"),
        "N*m*s/rad" => (1.0, "N*m*s/rad"),
        "N*m" => (1.0, "N*m"),
        "N/m" => (1.0, "N/m"),
        "N*s/m" => (1.0, "N*s/m"),
        "m3/s/Pa" => (1.0, "m3/s/Pa"),
        "Lpm/bar" => (M3S_PER_LPM / PA_PER_BAR, "m3/s/Pa"),
        "rad/s" => (1.0, "rad/s"),
        "deg/s" => (std::f64::consts::PI / 180.0, "rad/s"),
        "N*m/rad" => (1.0, "N*m/rad"),
        "V/rad" => (1.0, "V/rad"),
        "V/deg" => (180.0 / std::f64::consts::PI, "V/rad"),
        "V/rad/s" => (1.0, "V/rad/s"),
        "V/deg/s" => (180.0 / std::f64::consts::PI, "V/rad/s"),
        "Pa/rad" => (1.0, "Pa/rad"),
        "bar/deg" => (PA_PER_BAR * 180.0 / std::f64::consts::PI, "Pa/rad"),
        "Pa/rad/s" => (1.0, "Pa/rad/s"),
        "bar/deg/s" => (PA_PER_BAR * 180.0 / std::f64::consts::PI, "Pa/rad/s"),
        "V/Pa" => (1.0, "V/Pa"),
        "V/bar" => (1.0 / PA_PER_BAR, "V/Pa"),
        "m/s2" => (1.0, "m/s2"),
        _ => return None,
    };
    (si == si_unit).then_some(value * factor)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_conversions() {
        // sec 2.6.1: 827 kPa (120 psi); sec 3.2: 17.24 bar (250 psi); 578 N (130 lbf)
        assert!((psi(120.0) - 827_371.0).abs() < 1.0);
        assert!((to_bar(psi(250.0)) - 17.237).abs() < 1e-3);
        assert!((130.0 * N_PER_LBF - 578.27).abs() < 0.01);
        assert!((20.0 * KG_PER_LB - 9.07).abs() < 0.01);
        assert_eq!(to_si(17.78, "cm", "m"), Some(0.1778));
        assert_eq!(to_si(1.0, "bar", "m"), None);
        assert_eq!(to_si(1.0, "furlong", "m"), None);
        let cv = to_si(1.34, "Lpm/V/sqrt(bar)", "m3/s/V/sqrt(Pa)").unwrap();
        assert!((cv_to_lpm_per_v_sqrt_bar(cv) - 1.34).abs() < 1e-12);
    }
}
