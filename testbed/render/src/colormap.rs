//! Pressure colour map: viridis (perceptually uniform, readable in grey and by
//! colour-blind viewers), 0 Pa dark violet, the supply pressure yellow.

use crate::scene::Srgb;

/// Viridis sampled at 9 equally spaced points (sRGB).
const VIRIDIS: [Srgb; 9] = [
    [0.267, 0.005, 0.329],
    [0.283, 0.141, 0.458],
    [0.254, 0.265, 0.530],
    [0.207, 0.372, 0.553],
    [0.164, 0.471, 0.558],
    [0.128, 0.567, 0.551],
    [0.135, 0.659, 0.518],
    [0.478, 0.821, 0.319],
    [0.993, 0.906, 0.144],
];

/// The colour for a value `t` in 0..=1 (clamped; NaN maps to 0).
pub fn viridis(t: f32) -> Srgb {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let x = t * (VIRIDIS.len() - 1) as f32;
    let i = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let f = x - i as f32;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    [
        a[0] + (b[0] - a[0]) * f,
        a[1] + (b[1] - a[1]) * f,
        a[2] + (b[2] - a[2]) * f,
    ]
}

/// The colour of gauge pressure `p_pa` on a scale from 0 to `max_pa` (Pa).
pub fn pressure_colour(p_pa: f32, max_pa: f32) -> Srgb {
    viridis(p_pa / max_pa)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ends_and_clamping() {
        assert_eq!(viridis(0.0), VIRIDIS[0]);
        assert_eq!(viridis(1.0), VIRIDIS[8]);
        assert_eq!(viridis(-3.0), VIRIDIS[0]);
        assert_eq!(viridis(7.0), VIRIDIS[8]);
        assert_eq!(viridis(f32::NAN), VIRIDIS[0]);
    }

    #[test]
    fn luminance_increases_with_pressure() {
        let lum = |c: Srgb| 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
        let mut prev = -1.0;
        for k in 0..=50 {
            let l = lum(pressure_colour(k as f32 * 827e3 / 50.0, 827e3));
            assert!(l > prev, "luminance must rise monotonically, step {k}");
            prev = l;
        }
    }
}
