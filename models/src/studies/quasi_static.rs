//! The quasi-static Instron cycle of chapter 1 (sec 1.2.1, Fig 1.2): mechanical work,
//! fluid energy and efficiency of one McKibben muscle, hydraulic and pneumatic.
//!
//! The cycle: **A** unpressurised at full length; **A -> B** pressurised to `P_max`
//! blocked at full length, while the slack (swelling) volume `V_P` is delivered as the
//! pressure rises; **B -> C** isobaric contraction at `P_max` until the tension vanishes
//! (free strain). Then (Eq 1.1-1.3)
//! - `W = l0 int_0^{eps_C} F(P_max, eps) d eps` on the contraction branch,
//! - `E_hyd = int_A^B P dV + P_max (V_C - V_B)`,
//! - `eta = W / E`.
//!
//! Hydraulic: water is taken incompressible (sec 1.2.1: 0.18 % at the highest test
//! pressure), so the delivered volume is the muscle's. Pneumatic (sec 1.3.1, Eq 1.4-1.7):
//! the minimum quantity of air that fills the muscle's free-stroke volume `V_C` at
//! `P_max` is compressed isothermally (Boyle) from atmospheric pressure; Boyle's law uses
//! **absolute** pressure (`P + P_atm`), the energy integrals use **gauge** pressure `P`
//! (the atmosphere pushes on the far side of the supply piston and on the muscle's
//! outside). The air is at `P_max` at B, so the compression energy
//! `E_comp = V_C [(P_max + P_atm) ln(1 + P_max/P_atm) - P_max]` is spent during A -> B
//! and `E_pneu = E_hyd + E_comp` (Fig 1.5 (e): the pneumatic curve is the hydraulic one
//! offset by the compression work).
//!
//! Swelling A -> B: the slack volume follows `V_sw(P) = V_P (1 - e^(-P/p_sw))`, so
//! `int_A^B P dV = V_P p_sw [1 - (1 + x) e^(-x)]`, `x = P_max/p_sw` (with `p_sw = 0` all
//! slack is taken out at zero pressure and costs nothing). Eq 1.12 uses the full `V_P`;
//! here `V_B = V_sw(P_max)`, which equals `V_P` to within `e^(-P_max/p_sw)`.
//!
//! Integrals are done by [`adaptive_simpson`]; tests compare with the closed forms.

use serde::{Deserialize, Serialize};

use crate::error::{self, Result};
use crate::physics::calibration::CalibratedMuscle;
use crate::physics::force::{ForceBranch, MuscleForceModel};
use crate::physics::geometry::MuscleGeometry;
use crate::quadrature::adaptive_simpson;

/// Slack (swelling) volume taken up while the muscle is pressurised at full length.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SlackSwelling {
    /// Slack volume `V_P`, m^3 (Eq 1.12).
    pub slack_volume: f64,
    /// Pressure scale `p_sw` over which the slack is taken out, Pa (0: at once).
    pub swelling_pressure: f64,
}

impl SlackSwelling {
    /// No slack (the bundle fibers of chapter 2).
    pub fn none() -> Self {
        Self {
            slack_volume: 0.0,
            swelling_pressure: 0.0,
        }
    }

    /// Checks both values are finite and not negative.
    pub fn validate(&self) -> Result<()> {
        error::non_negative("swelling.slack_volume", self.slack_volume)?;
        error::non_negative("swelling.swelling_pressure", self.swelling_pressure)?;
        Ok(())
    }

    /// Slack volume delivered at gauge pressure `p` at full length, m^3.
    pub fn volume(&self, p: f64) -> f64 {
        if p <= 0.0 {
            0.0
        } else if self.swelling_pressure == 0.0 {
            self.slack_volume
        } else {
            self.slack_volume * (1.0 - (-p / self.swelling_pressure).exp())
        }
    }

    /// `dV_sw/dP`, m^3/Pa.
    pub fn dvolume_dpressure(&self, p: f64) -> f64 {
        if p < 0.0 || self.swelling_pressure == 0.0 {
            0.0
        } else {
            self.slack_volume / self.swelling_pressure * (-p / self.swelling_pressure).exp()
        }
    }

    /// Closed form of `int_0^{p_max} P dV_sw`, J.
    pub fn energy_closed_form(&self, p_max: f64) -> f64 {
        if self.swelling_pressure == 0.0 || p_max <= 0.0 {
            return 0.0;
        }
        let x = p_max / self.swelling_pressure;
        self.slack_volume * self.swelling_pressure * (1.0 - (1.0 + x) * (-x).exp())
    }
}

/// Initial volume of air at atmospheric pressure that fills `v_c` at gauge `p_max`,
/// m^3 (Eq 1.5): `(P_max/P_atm + 1) V_C`.
pub fn pneumatic_initial_volume(p_max: f64, p_atm: f64, v_c: f64) -> f64 {
    (p_max / p_atm + 1.0) * v_c
}

/// Volume of that air at gauge pressure `p`, m^3 (Eq 1.6, Boyle with absolute
/// pressures): `(P_max + P_atm)/(P + P_atm) V_C`.
pub fn pneumatic_gas_volume(p: f64, p_max: f64, p_atm: f64, v_c: f64) -> f64 {
    (p_max + p_atm) / (p + p_atm) * v_c
}

/// Volume displaced by the supply to bring the air to gauge `p` while the muscle has
/// taken `v_muscle`, m^3 (Eq 1.7, where the thesis writes the end state `v_muscle = V_C`):
/// `V_pneu,i - V_pneu(P) + V_muscle`.
pub fn pneumatic_delivered_volume(p: f64, p_max: f64, p_atm: f64, v_c: f64, v_muscle: f64) -> f64 {
    pneumatic_initial_volume(p_max, p_atm, v_c) - pneumatic_gas_volume(p, p_max, p_atm, v_c)
        + v_muscle
}

/// Isothermal compression energy of the air of Eq 1.5 from atmospheric to gauge
/// `p_max`, `int_0^{P_max} P d(-V_pneu)`, J, by quadrature to absolute tolerance `tol`.
pub fn pneumatic_compression_energy(p_max: f64, p_atm: f64, v_c: f64, tol: f64) -> Result<f64> {
    error::non_negative("p_max", p_max)?;
    error::positive("p_atm", p_atm)?;
    error::non_negative("v_c", v_c)?;
    // -dV_pneu/dP = (P_max + P_atm) V_C / (P + P_atm)^2
    let n_rt = (p_max + p_atm) * v_c;
    adaptive_simpson(|p| p * n_rt / ((p + p_atm) * (p + p_atm)), 0.0, p_max, tol)
}

/// Closed form of [`pneumatic_compression_energy`]:
/// `V_C [(P_max + P_atm) ln(1 + P_max/P_atm) - P_max]`, J.
pub fn pneumatic_compression_energy_closed_form(p_max: f64, p_atm: f64, v_c: f64) -> f64 {
    v_c * ((p_max + p_atm) * (p_max / p_atm).ln_1p() - p_max)
}

/// Energies and efficiencies of one A -> B -> C cycle at `p_max`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CycleResult {
    /// Operating gauge pressure `P_max`, Pa.
    pub p_max: f64,
    /// Tension at B (blocked force), N.
    pub blocked_force: f64,
    /// Strain at C (free strain of the contraction branch).
    pub free_strain: f64,
    /// Volume delivered at B, m^3.
    pub volume_b: f64,
    /// Volume delivered at C, m^3 (`V_C` of Eq 1.5-1.7).
    pub volume_c: f64,
    /// Mechanical work B -> C, J (Eq 1.1).
    pub work: f64,
    /// `int_A^B P dV`, J.
    pub energy_ab: f64,
    /// `P_max (V_C - V_B)`, J.
    pub energy_bc: f64,
    /// Hydraulic fluid energy `E_ab + E_bc`, J (Eq 1.2).
    pub hydraulic_energy: f64,
    /// Isothermal compression energy of the air, J (Eq 1.4-1.7).
    pub compression_energy: f64,
    /// Pneumatic fluid energy `E_hyd + E_comp`, J.
    pub pneumatic_energy: f64,
    /// `W / E_hyd` (Eq 1.3), 0 if nothing is delivered.
    pub hydraulic_efficiency: f64,
    /// `W / E_pneu`.
    pub pneumatic_efficiency: f64,
}

/// Work, energies and efficiency at one strain along B -> C (Fig 1.3 (f)-(h),
/// Fig 1.5 (d)-(f)).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContractionPoint {
    /// Strain (clamped to the free strain).
    pub strain: f64,
    /// Tension on the contraction branch, N.
    pub tension: f64,
    /// Volume delivered since A, m^3.
    pub delivered_volume: f64,
    /// Work since B, J.
    pub work: f64,
    /// Hydraulic energy since A, J.
    pub hydraulic_energy: f64,
    /// Pneumatic energy since A, J (air sized for the full stroke, Eq 1.5).
    pub pneumatic_energy: f64,
    /// `work / hydraulic_energy`.
    pub hydraulic_efficiency: f64,
    /// `work / pneumatic_energy`.
    pub pneumatic_efficiency: f64,
}

/// Contraction and extension branches at one pressure (Fig 1.10), for reports.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HysteresisLoop {
    /// Gauge pressure, Pa.
    pub pressure: f64,
    /// Strains, from 0 to the larger free strain of the two branches.
    pub strains: Vec<f64>,
    /// Tension while shortening (lower branch), N.
    pub contraction: Vec<f64>,
    /// Tension while lengthening (upper branch), N.
    pub extension: Vec<f64>,
}

/// Maximum hysteresis at one pressure: `max over eps of (F_ext - F_con) / F_FSO`,
/// where the full-scale output `F_FSO` is the largest tension of the loop at that
/// pressure (sec 1.4.2 quotes it in % FSO).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MaxHysteresis {
    /// The maximum, as a fraction of full-scale output.
    pub fraction_fso: f64,
    /// Strain where it occurs.
    pub strain: f64,
    /// Full-scale output, N.
    pub full_scale: f64,
}

/// One muscle on the quasi-static test machine.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct QuasiStaticMuscle {
    /// Initial geometry.
    pub geometry: MuscleGeometry,
    /// Force model (contraction branch does the work).
    pub force: MuscleForceModel,
    /// Slack swelling A -> B.
    pub swelling: SlackSwelling,
}

/// Default quadrature tolerance as a fraction of the scale `P_max V0` (J).
const REL_TOL: f64 = 1e-10;

impl QuasiStaticMuscle {
    /// Builds and validates.
    pub fn new(
        geometry: MuscleGeometry,
        force: MuscleForceModel,
        swelling: SlackSwelling,
    ) -> Result<Self> {
        geometry.validate()?;
        swelling.validate()?;
        Ok(Self {
            geometry,
            force,
            swelling,
        })
    }

    /// From a calibrated preset.
    pub fn from_calibrated(m: &CalibratedMuscle) -> Result<Self> {
        Self::new(
            m.geometry,
            m.force.clone(),
            SlackSwelling {
                slack_volume: m.slack_volume,
                swelling_pressure: m.swelling_pressure,
            },
        )
    }

    fn check_pressure(p_max: f64) -> Result<f64> {
        error::positive("p_max", p_max)
    }

    fn tol(&self, p_max: f64, rel_tol: Option<f64>) -> Result<f64> {
        let r = match rel_tol {
            Some(r) => error::positive("rel_tol", r)?,
            None => REL_TOL,
        };
        Ok(r * p_max * self.geometry.initial_volume())
    }

    /// Volume delivered at `p_max` and strain `eps` on B -> C, m^3 (Eq 1.12 with
    /// `V_P` replaced by `V_sw(P_max)`); Fig 1.11 plots it against strain.
    pub fn delivered_volume(&self, p_max: f64, eps: f64) -> f64 {
        self.swelling.volume(p_max) + self.geometry.volume(eps) - self.geometry.initial_volume()
    }

    /// Volume versus contraction at `p_max` (Fig 1.11), m^3 per strain in `strains`.
    pub fn volume_vs_contraction(&self, p_max: f64, strains: &[f64]) -> Result<Vec<f64>> {
        Self::check_pressure(p_max)?;
        error::finite_slice("strains", strains, strains.len())?;
        Ok(strains
            .iter()
            .map(|&e| self.delivered_volume(p_max, e))
            .collect())
    }

    /// Free strain at C (contraction branch).
    pub fn free_strain(&self, p_max: f64) -> f64 {
        self.force.contraction.free_strain(&self.geometry, p_max)
    }

    /// Work B -> strain `eps`, J (Eq 1.1), by quadrature to `tol` J.
    fn work_to(&self, p_max: f64, eps: f64, tol: f64) -> Result<f64> {
        let law = &self.force.contraction;
        let g = &self.geometry;
        Ok(g.l0 * adaptive_simpson(|e| law.tension(g, p_max, e), 0.0, eps, tol / g.l0)?)
    }

    /// `int_A^B P dV` by quadrature, J.
    fn energy_ab(&self, p_max: f64, tol: f64) -> Result<f64> {
        adaptive_simpson(|p| p * self.swelling.dvolume_dpressure(p), 0.0, p_max, tol)
    }

    /// The full A -> B -> C cycle at gauge `p_max` (Pa) with atmospheric pressure
    /// `p_atm` (Pa, absolute) for the pneumatic case. `rel_tol` scales the quadrature
    /// tolerance (absolute `rel_tol * P_max * V0` J; default `1e-10`).
    pub fn cycle(&self, p_max: f64, p_atm: f64, rel_tol: Option<f64>) -> Result<CycleResult> {
        Self::check_pressure(p_max)?;
        error::positive("p_atm", p_atm)?;
        let tol = self.tol(p_max, rel_tol)?;
        let eps_c = self.free_strain(p_max);
        let work = if eps_c > 0.0 {
            self.work_to(p_max, eps_c, tol)?
        } else {
            0.0
        };
        let volume_b = self.swelling.volume(p_max);
        let volume_c = self.delivered_volume(p_max, eps_c);
        let energy_ab = self.energy_ab(p_max, tol)?;
        let energy_bc = p_max * (volume_c - volume_b);
        let hydraulic_energy = energy_ab + energy_bc;
        let compression_energy = pneumatic_compression_energy(p_max, p_atm, volume_c, tol)?;
        let pneumatic_energy = hydraulic_energy + compression_energy;
        Ok(CycleResult {
            p_max,
            blocked_force: self
                .force
                .tension(&self.geometry, p_max, 0.0, ForceBranch::Contraction),
            free_strain: eps_c,
            volume_b,
            volume_c,
            work,
            energy_ab,
            energy_bc,
            hydraulic_energy,
            compression_energy,
            pneumatic_energy,
            hydraulic_efficiency: ratio(work, hydraulic_energy),
            pneumatic_efficiency: ratio(work, pneumatic_energy),
        })
    }

    /// The cycle at each pressure in `pressures` (Fig 1.3 (a)-(c), 1.5 (a)-(c)).
    pub fn cycle_vs_pressure(&self, pressures: &[f64], p_atm: f64) -> Result<Vec<CycleResult>> {
        error::finite_slice("pressures", pressures, pressures.len())?;
        pressures
            .iter()
            .map(|&p| self.cycle(p, p_atm, None))
            .collect()
    }

    /// Work, energies and efficiencies along B -> C at the strains `strains` (clamped to
    /// `[0, eps_C]`); the pneumatic air is sized for the full stroke (Eq 1.5).
    pub fn cycle_vs_contraction(
        &self,
        p_max: f64,
        p_atm: f64,
        strains: &[f64],
    ) -> Result<Vec<ContractionPoint>> {
        Self::check_pressure(p_max)?;
        error::positive("p_atm", p_atm)?;
        error::finite_slice("strains", strains, strains.len())?;
        let tol = self.tol(p_max, None)?;
        let eps_c = self.free_strain(p_max);
        let e_ab = self.energy_ab(p_max, tol)?;
        let v_b = self.swelling.volume(p_max);
        let e_comp =
            pneumatic_compression_energy(p_max, p_atm, self.delivered_volume(p_max, eps_c), tol)?;
        strains
            .iter()
            .map(|&e| {
                let eps = e.clamp(0.0, eps_c.max(0.0));
                let work = self.work_to(p_max, eps, tol)?;
                let v = self.delivered_volume(p_max, eps);
                let hyd = e_ab + p_max * (v - v_b);
                let pneu = hyd + e_comp;
                Ok(ContractionPoint {
                    strain: eps,
                    tension: self.force.tension(
                        &self.geometry,
                        p_max,
                        eps,
                        ForceBranch::Contraction,
                    ),
                    delivered_volume: v,
                    work,
                    hydraulic_energy: hyd,
                    pneumatic_energy: pneu,
                    hydraulic_efficiency: ratio(work, hyd),
                    pneumatic_efficiency: ratio(work, pneu),
                })
            })
            .collect()
    }

    /// Modelled efficiency of Eq 1.20: `l0 int_0^{eps_max} F_mod d eps / (P dV(eps_max))`
    /// with `dV` from Eq 1.12 (full `V_P`, all delivered at `P`).
    pub fn model_efficiency(&self, p: f64) -> Result<f64> {
        Self::check_pressure(p)?;
        let tol = self.tol(p, None)?;
        let eps = self.free_strain(p);
        let work = if eps > 0.0 {
            self.work_to(p, eps, tol)?
        } else {
            0.0
        };
        let dv = self
            .geometry
            .delivered_volume(eps, self.swelling.slack_volume);
        Ok(ratio(work, p * dv))
    }

    /// Contraction and extension branches at `p` on `n >= 2` strains from 0 to the
    /// larger free strain (Fig 1.10).
    pub fn hysteresis_loop(&self, p: f64, n: usize) -> Result<HysteresisLoop> {
        Self::check_pressure(p)?;
        if n < 2 {
            return Err(error::out_of_range(
                "n",
                n as f64,
                "need at least 2 strains",
            ));
        }
        let g = &self.geometry;
        let top = self.loop_strain_range(p);
        let strains: Vec<f64> = (0..n).map(|k| top * k as f64 / (n - 1) as f64).collect();
        let contraction = strains
            .iter()
            .map(|&e| self.force.tension(g, p, e, ForceBranch::Contraction))
            .collect();
        let extension = strains
            .iter()
            .map(|&e| self.force.tension(g, p, e, ForceBranch::Extension))
            .collect();
        Ok(HysteresisLoop {
            pressure: p,
            strains,
            contraction,
            extension,
        })
    }

    fn loop_strain_range(&self, p: f64) -> f64 {
        let g = &self.geometry;
        self.force
            .contraction
            .free_strain(g, p)
            .max(self.force.extension.free_strain(g, p))
            .max(1e-9)
    }

    /// Maximum hysteresis at `p` (see [`MaxHysteresis`]): a dense scan of 4001 strains
    /// refined by golden-section search.
    pub fn max_hysteresis(&self, p: f64) -> Result<MaxHysteresis> {
        Self::check_pressure(p)?;
        let g = &self.geometry;
        let top = self.loop_strain_range(p);
        let fe = |e: f64| self.force.tension(g, p, e, ForceBranch::Extension);
        let fc = |e: f64| self.force.tension(g, p, e, ForceBranch::Contraction);
        let gap = |e: f64| fe(e) - fc(e);
        let n = 4000;
        let (mut best, mut best_k, mut fso) = (f64::NEG_INFINITY, 0, 0.0_f64);
        for k in 0..=n {
            let e = top * k as f64 / n as f64;
            fso = fso.max(fe(e)).max(fc(e));
            let d = gap(e);
            if d > best {
                best = d;
                best_k = k;
            }
        }
        let h = top / n as f64;
        let (mut lo, mut hi) = (
            (best_k as f64 - 1.0).max(0.0) * h,
            ((best_k + 1) as f64 * h).min(top),
        );
        let phi = 0.5 * (5.0_f64.sqrt() - 1.0);
        for _ in 0..60 {
            let a = hi - phi * (hi - lo);
            let b = lo + phi * (hi - lo);
            if gap(a) >= gap(b) {
                hi = b;
            } else {
                lo = a;
            }
        }
        let mut strain = 0.5 * (lo + hi);
        let mut value = gap(strain);
        if best > value {
            strain = best_k as f64 * h;
            value = best;
        }
        if fso <= 0.0 {
            return Err(error::out_of_range(
                "p",
                p,
                "the muscle produces no tension at this pressure",
            ));
        }
        Ok(MaxHysteresis {
            fraction_fso: value / fso,
            strain,
            full_scale: fso,
        })
    }
}

fn ratio(num: f64, den: f64) -> f64 {
    if den > 0.0 { num / den } else { 0.0 }
}
