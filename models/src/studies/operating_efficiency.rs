//! Theoretical operating efficiency of variable recruitment (sec 2.2.4, Eq 2.1-2.6).
//!
//! Only valve throttling is counted: with no leakage the flow into and out of a valve is
//! the same, so the efficiency is the ratio of the recruitment-level pressure to the
//! supply pressure (Eq 2.3). Level `i` of `n` equal motor units works between
//! `P_RL,min,i = (i-1)/i P_S` (just after recruiting unit `i`, which starts at zero
//! pressure while `i-1` units are at `P_S`) and `P_RL,max,i = P_S` (Eq 2.1, 2.2).
//! Efficiencies are returned as fractions; the thesis's percentages are 100 times these.

use crate::error::{self, Result};

fn check_level(i: usize) -> Result<()> {
    if i == 0 {
        Err(error::out_of_range(
            "level",
            0.0,
            "recruitment levels start at 1",
        ))
    } else {
        Ok(())
    }
}

/// Minimum pressure of recruitment level `i`, Pa (Eq 2.1): `(i-1)/i P_S`.
pub fn level_min_pressure(i: usize, p_supply: f64) -> Result<f64> {
    check_level(i)?;
    error::positive("p_supply", p_supply)?;
    Ok((i - 1) as f64 / i as f64 * p_supply)
}

/// Maximum pressure of recruitment level `i`, Pa (Eq 2.2): `P_S`.
pub fn level_max_pressure(i: usize, p_supply: f64) -> Result<f64> {
    check_level(i)?;
    error::positive("p_supply", p_supply)
}

/// Operating efficiency at recruitment-level pressure `p_rl` (Eq 2.3): `P_RL / P_S`.
pub fn operating_efficiency(p_rl: f64, p_supply: f64) -> Result<f64> {
    error::positive("p_supply", p_supply)?;
    error::in_closed_range(
        "p_rl",
        p_rl,
        0.0,
        p_supply,
        "recruitment-level pressure must lie in [0, P_S]",
    )?;
    Ok(p_rl / p_supply)
}

/// Minimum operating efficiency of level `i` (Eq 2.4): `(i-1)/i`.
pub fn level_min_efficiency(i: usize) -> Result<f64> {
    check_level(i)?;
    Ok((i - 1) as f64 / i as f64)
}

/// Maximum operating efficiency of level `i` (Eq 2.5): 1.
pub fn level_max_efficiency(i: usize) -> Result<f64> {
    check_level(i)?;
    Ok(1.0)
}

/// Average operating efficiency within level `i`, spending equal time at every pressure
/// between its bounds: `(2i - 1)/(2i)`.
pub fn level_average_efficiency(i: usize) -> Result<f64> {
    check_level(i)?;
    Ok((2 * i - 1) as f64 / (2 * i) as f64)
}

/// Average operating efficiency of a bundle with `n` recruitment levels, spending equal
/// time in each level (Eq 2.6): `sum_{i=1..n} (2i - 1)/(2 n i)`.
pub fn average_operating_efficiency(n: usize) -> Result<f64> {
    if n == 0 {
        return Err(error::out_of_range(
            "n",
            0.0,
            "a bundle has at least one recruitment level",
        ));
    }
    Ok((1..=n)
        .map(|i| (2 * i - 1) as f64 / (2 * n * i) as f64)
        .sum())
}

/// Smallest number of recruitment levels whose average operating efficiency (Eq 2.6)
/// exceeds `target` (a fraction in `(0.5, 1)`); it grows without bound as `target -> 1`
/// (the average is `1 - H_n/(2n)` with the harmonic number `H_n`). Searches up to
/// `10^7` levels.
pub fn levels_for_average_efficiency(target: f64) -> Result<usize> {
    error::in_open_range(
        "target",
        target,
        0.0,
        1.0,
        "target efficiency must lie in (0, 1)",
    )?;
    let mut harmonic = 0.0;
    for n in 1..=10_000_000usize {
        harmonic += 1.0 / n as f64;
        if 1.0 - harmonic / (2.0 * n as f64) > target {
            return Ok(n);
        }
    }
    Err(error::out_of_range(
        "target",
        target,
        "needs more than 10^7 recruitment levels",
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_form_matches_the_sum() {
        for n in 1..50 {
            let h: f64 = (1..=n).map(|i| 1.0 / i as f64).sum();
            let closed = 1.0 - h / (2.0 * n as f64);
            assert!((average_operating_efficiency(n).unwrap() - closed).abs() < 1e-12);
            let mean_of_levels: f64 = (1..=n)
                .map(|i| level_average_efficiency(i).unwrap())
                .sum::<f64>()
                / n as f64;
            assert!((mean_of_levels - closed).abs() < 1e-12);
        }
    }
}
