//! Frequency responses of the rig from simulation (sec 3.5.2, Fig 3.11): the closed
//! loop's Bode points and RMS error while tracking a sine, and the open-loop response of
//! the plant (valve voltage -> arm angle) by closed-loop identification.
//!
//! Both use the Fourier coefficient at the excitation frequency over whole periods of a
//! steady response (`hydromuscle_signal::fourier`; the tracking point is
//! `hydromuscle_signal::BodePoint::from_fourier`): the ratio of two coefficients is the
//! response of one signal to the other at `f`, whatever else is in the signals
//! (harmonics, drift, a mean) to first order.
//!
//! **Plant response by closed-loop identification.** The plant contains an integrator
//! (valve flow -> muscle volume -> stroke), so it cannot be run open loop about an
//! operating point; as on a rig, a weak proportional loop holds the arm and tracks a
//! small sine, and `G(jw) = Theta(jw) / U(jw)` is the ratio of the angle's and the
//! commanded voltage's coefficients (valid for any stabilising controller, since both
//! signals are measured). The spool position and the unit pressure are returned
//! alongside, so that the element setting each part of the phase can be read off.
//!
//! **Finding (chapter 3 SEM, 7.6 bar, 4.54 kg, about 0 deg; `examples/plant_frequency_response`,
//! 10 V/rad holding loop, 1 deg sine).** Below 16 Hz the plant is an integrator `K / s`
//! with `K = K_q / (dV/dtheta)` (0.54 rad/s/V at 1/8 Hz: the valve's flow gain at the
//! operating pressure over the bundle's volume per radian, Eq 3.3-3.5), lagged by the
//! 10 Hz first-order spool (-5.5 deg at 1 Hz, -48 deg at 12 Hz), the controller's
//! sample-and-hold delay (about 1.5 ms: -6.5 deg at 12 Hz) and the hydro-mechanical
//! dynamics of the oil column and the arm: phase -96 deg at 1 Hz, -114 deg at 4 Hz,
//! -150 deg at 12 Hz, -165 deg at 16 Hz, so the small-signal -180 deg frequency lies
//! near 20 Hz (with 0.3 deg and 100 V/rad: -173 deg at 12 Hz, about 13 Hz).
//! At the few-degree amplitude of the tuning test (3 deg, 60 V/rad) the response breaks
//! down above 3 Hz (-191 deg at 4 Hz): the muscles can only pull, the arm returns under
//! gravity, and its downward acceleration is bounded by `m g L / I` (about 20 rad/s^2 at
//! 4.54 kg); a 3 deg oscillation reaches that bound at `sqrt(20 / 0.052) / 2 pi` = 3.1 Hz.
//! That (amplitude-dependent) bound, not a linear lag, sets the 4 Hz (`P_u` = 0.25 s)
//! ultimate oscillation of the simulated Tyreus-Luyben test. The thesis's slow PI
//! (67 deg lag at 1/4 Hz, -11 dB at 1 Hz) implies `K_u` near 10 V/rad, i.e. -180 deg
//! near 0.9 Hz where `K / w` = 0.1 rad/V; no element of the simulated plant lags near
//! 1 Hz, and none of the unstated parameters within plausible values moves it there
//! (`examples/plant_sensitivity`).

use hydromuscle_signal::{BodePoint, coefficient_ratio, fourier_coefficient, wrap_phase_deg};

use crate::control::tuning::p_only;
use crate::error::{self, ModelError, Result};
use crate::reference::{ReferenceParams, SineReference};
use crate::system::{PlantMode, System, SystemParams};

use crate::rig::system_presets::STARTUP_RAMP;

/// One point of the plant's open-loop response.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlantResponsePoint {
    /// Excitation frequency, Hz.
    pub frequency: f64,
    /// `|Theta / U|`, rad/V.
    pub gain: f64,
    /// Phase of `Theta / U`, deg (an integrator is -90 deg).
    pub phase: f64,
    /// Phase of the spool position relative to the command, deg.
    pub spool_phase: f64,
    /// `|P / U|`, Pa/V (unit pressure relative to the command).
    pub pressure_gain: f64,
    /// Phase of `P / U`, deg.
    pub pressure_phase: f64,
}

/// Settings of the closed-loop identification.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlantResponseSetup {
    /// Proportional gain of the holding loop, V/rad (stable, weak).
    pub holding_gain: f64,
    /// Mean angle, rad.
    pub operating_angle: f64,
    /// Amplitude of the reference sine, rad.
    pub amplitude: f64,
    /// Time before the analysed window (start-up ramp and transient), s.
    pub settle_time: f64,
    /// Whole periods analysed (at least 2 s worth are used).
    pub periods: usize,
}

impl Default for PlantResponseSetup {
    /// 10 V/rad, about 0 deg, 1 deg amplitude, 6 s settling, 2 periods.
    fn default() -> Self {
        Self {
            holding_gain: 10.0,
            operating_angle: 0.0,
            amplitude: 1f64.to_radians(),
            settle_time: 6.0,
            periods: 2,
        }
    }
}

/// The open-loop response of the plant of `base` (bundle, supply, arm; the controller
/// and reference are replaced) at `frequency` Hz, by closed-loop identification under
/// a P-only loop ([`p_only`]) tracking a sine about the operating angle,
/// started from a [`STARTUP_RAMP`] off the stop. The first unit's
/// command, spool and pressure are analysed (the SEM has one).
pub fn plant_response(
    base: &SystemParams,
    frequency: f64,
    setup: &PlantResponseSetup,
) -> Result<PlantResponsePoint> {
    error::in_closed_range(
        "frequency",
        frequency,
        1e-3,
        100.0,
        "must lie in [1 mHz, 100 Hz]",
    )?;
    error::positive("setup.holding_gain", setup.holding_gain)?;
    error::positive("setup.amplitude", setup.amplitude)?;
    let mut p = base.clone();
    p.controller = p_only(setup.holding_gain);
    p.plant = PlantMode::BuiltInArm;
    p.reference = ReferenceParams::Sine(SineReference {
        offset: setup.operating_angle,
        amplitude: setup.amplitude,
        frequency,
        phase: 0.0,
    })
    .ramped_from(p.arm.initial_angle, STARTUP_RAMP);
    let mut s = System::new(p)?;
    let settle = setup.settle_time.max(STARTUP_RAMP);
    s.advance(settle)?;
    let dt = s.params().control_period;
    let periods = (setup.periods.max(1) as f64).max((2.0 * frequency).ceil());
    let n = (periods / frequency / dt).round() as usize;
    let (mut th, mut u, mut x, mut pr) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    for _ in 0..n {
        s.advance(dt)?;
        let o = s.outputs();
        th.push(o.angle);
        u.push(o.valve_command[0]);
        x.push(o.spool_position[0]);
        pr.push(o.unit_pressure[0]);
    }
    let cu = fourier_coefficient(&u, dt, frequency);
    if cu.magnitude() == 0.0 {
        return Err(ModelError::Convergence {
            solver: "plant response".to_string(),
            reason: format!("no command at {frequency} Hz (the loop did not move)"),
        });
    }
    let g = coefficient_ratio(fourier_coefficient(&th, dt, frequency), cu);
    let gx = coefficient_ratio(fourier_coefficient(&x, dt, frequency), cu);
    let gp = coefficient_ratio(fourier_coefficient(&pr, dt, frequency), cu);
    Ok(PlantResponsePoint {
        frequency,
        gain: g.0,
        phase: g.1,
        spool_phase: wrap_phase_deg(gx.1),
        pressure_gain: gp.0,
        pressure_phase: wrap_phase_deg(gp.1),
    })
}

/// One point of the closed loop's tracking response (Fig 3.11, 3.13).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackingPoint {
    /// Frequency of the reference sine, Hz.
    pub frequency: f64,
    /// Amplitude ratio of the angle to the reference, dB.
    pub amplitude_ratio_db: f64,
    /// Phase lag of the angle behind the reference, deg (positive: lags).
    pub phase_lag: f64,
    /// RMS tracking error, rad.
    pub rms_error: f64,
    /// Largest |valve command|, V.
    pub max_command: f64,
    /// Smallest unit-to-supply pressure ratio (Fig 3.13 a).
    pub min_pressure_ratio: f64,
    /// Largest unit-to-supply pressure ratio.
    pub max_pressure_ratio: f64,
}

/// Tracks the sine `sine` with the system `base` (its controller, started from a
/// [`STARTUP_RAMP`] off the stop) and measures, over `periods` whole
/// periods after `settle_time` s, the amplitude ratio and phase lag of the angle behind
/// the reference, the RMS error, the largest command and the pressure-ratio range.
pub fn tracking_point(
    base: &SystemParams,
    sine: SineReference,
    settle_time: f64,
    periods: usize,
) -> Result<TrackingPoint> {
    let f = error::in_closed_range(
        "sine.frequency",
        sine.frequency,
        1e-3,
        100.0,
        "must lie in [1 mHz, 100 Hz]",
    )?;
    let mut p = base.clone();
    p.reference = ReferenceParams::Sine(sine).ramped_from(p.arm.initial_angle, STARTUP_RAMP);
    let mut s = System::new(p)?;
    s.advance(settle_time.max(STARTUP_RAMP))?;
    let dt = s.params().control_period;
    let n = (periods.max(1) as f64 / f / dt).round() as usize;
    let (mut th, mut rf) = (Vec::with_capacity(n), Vec::with_capacity(n));
    let (mut se, mut umax, mut rmin, mut rmax) = (0.0, 0.0f64, f64::INFINITY, f64::NEG_INFINITY);
    for _ in 0..n {
        s.advance(dt)?;
        let o = s.outputs();
        th.push(o.angle);
        rf.push(o.reference_angle);
        se += (o.reference_angle - o.angle).powi(2);
        umax = umax.max(o.control.command.abs());
        for &pu in &o.unit_pressure {
            let r = pu / o.supply_pressure;
            rmin = rmin.min(r);
            rmax = rmax.max(r);
        }
    }
    let bode = BodePoint::from_fourier(&th, &rf, dt, f);
    Ok(TrackingPoint {
        frequency: f,
        amplitude_ratio_db: bode.magnitude_db(),
        phase_lag: bode.phase_lag_deg,
        rms_error: (se / n as f64).sqrt(),
        max_command: umax,
        min_pressure_ratio: rmin,
        max_pressure_ratio: rmax,
    })
}
