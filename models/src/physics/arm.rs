//! The reduced one-degree-of-freedom robot arm of the test rig (sec 2.5.1, 3.2).
//!
//! The bundle's tendon is attached at distance `R` from the elbow and pulls along a
//! vertical line, so that its stroke is (Eq 3.2)
//! `x = l0 - l = R (sin theta - sin theta_0)`,
//! with `theta` the arm angle w.r.t. the horizontal and `theta_0` the angle at which the
//! muscles are at full length. By virtual work the tendon's moment about the joint is
//! `dx/dtheta = R cos theta`, the load `m` at distance `L` has the moment arm
//! `L cos theta`, and so has the arm's own weight: mass `m_a` with its centre of mass at
//! `l_a` along the arm (the bundle lifts "the robot arm and load", sec 2.6.2; the thesis
//! states neither number, preset `arm_rig` gives the fitted moment `m_a g l_a`). With the
//! unbalanced moment `M = (m L + m_a l_a) g` the equation of motion is
//!
//! `I theta'' = F R cos theta - M cos theta - c theta' - T_c tanh(theta'/w) + T_stop`
//!
//! with `I = I_arm + m L^2`. The holding tension is therefore `F = M / R` at every
//! angle; its load part `m g L / R` is the thesis's 578 N at 4.54 kg (sec 3.2) and
//! 1157 N at 9.07 kg (sec 2.6.1) ([`ArmParams::load_holding_tension`]). The mechanical
//! power is `F R cos theta theta'` (the integrand of Eq 2.19; Eq 2.21 integrated).
//!
//! Stops. The arm's mechanical stops are stiff contacts, a spring `k` with a damper `c`
//! acting only while the arm presses into a stop and never pulling: a steel stop yields
//! a fraction of a milliradian under the largest load the bundle can pull (at 1e6 N m/rad,
//! 0.3 deg under 5 kN m; the earlier 2e4 N m/rad let a bundle at a 50 MPa supply drive
//! the arm 15 deg through its upper stop).
//!
//! Integration: semi-implicit (symplectic) Euler in substeps of at most
//! [`ArmParams::max_substep`], with the tendon tension held constant over a step (the
//! bundle and the arm are advanced in staggered fashion by [`crate::system`]). A substep
//! that touches a stop is redone in contact substeps short enough for the stiff contact
//! (`0.05 / omega_c` and `0.05 I / c`, with `omega_c = sqrt(k / I)`), so the stiffness
//! costs time only while the arm is on a stop.
//! Symplectic Euler keeps the energy error bounded (no drift) for the conservative part;
//! damping, friction and the stops' dampers are dissipative and their dissipated energy
//! is accumulated so that the energy balance can be checked.

use serde::{Deserialize, Serialize};

use crate::error::{self, ModelError, Result};
use crate::presets::{self, Quantity};

/// Parameters of the reduced arm. All SI.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArmParams {
    /// Tendon lever arm `R` (distance from the elbow to the bundle attachment), m.
    pub lever_arm: f64,
    /// Angle `theta_0` at which the muscles are at full length, rad.
    pub theta0: f64,
    /// Load mass `m`, kg.
    pub load_mass: f64,
    /// Distance `L` of the load from the joint, m.
    pub load_distance: f64,
    /// Mass `m_a` of the arm itself (everything that turns with it except the load), kg.
    #[serde(default)]
    pub arm_mass: f64,
    /// Distance `l_a` of the arm's centre of mass from the joint along the arm (towards
    /// the load positive), m. `m_a g l_a` is the arm's own unbalanced moment.
    #[serde(default)]
    pub arm_com_distance: f64,
    /// Moment of inertia of the arm itself about the joint (the load's `m L^2` is
    /// added), kg m^2.
    pub arm_inertia: f64,
    /// Viscous joint damping, N m s/rad.
    pub viscous_damping: f64,
    /// Coulomb joint friction torque, N m.
    pub coulomb_friction: f64,
    /// Regularisation rate `w` of the Coulomb friction `T_c tanh(theta'/w)`, rad/s.
    pub friction_rate: f64,
    /// Lower hard stop, rad.
    pub lower_stop: f64,
    /// Upper hard stop, rad.
    pub upper_stop: f64,
    /// Stiffness of the hard stops, N m/rad.
    pub stop_stiffness: f64,
    /// Damping of the hard stops (acts only while in contact, never pulls), N m s/rad.
    pub stop_damping: f64,
    /// Gravitational acceleration, m/s^2.
    pub gravity: f64,
    /// Angle at `t = 0` (at rest), rad.
    pub initial_angle: f64,
    /// Longest integration substep, s.
    pub max_substep: f64,
}

/// The preset file's layout (`models/presets/arm_rig.toml`).
#[derive(Debug, Deserialize)]
struct ArmPreset {
    arm: ArmPresetTable,
}

#[derive(Debug, Deserialize)]
struct ArmPresetTable {
    lever_arm: Quantity,
    theta0: Quantity,
    load_mass: Quantity,
    load_distance: Quantity,
    arm_mass: Quantity,
    arm_com_distance: Quantity,
    arm_inertia: Quantity,
    viscous_damping: Quantity,
    coulomb_friction: Quantity,
    friction_rate: Quantity,
    lower_stop: Quantity,
    upper_stop: Quantity,
    stop_stiffness: Quantity,
    stop_damping: Quantity,
    gravity: Quantity,
    initial_angle: Quantity,
    max_substep: Quantity,
}

/// Name of the compiled-in arm preset.
pub const ARM_PRESET: &str = "arm_rig";

impl ArmParams {
    /// The thesis's rig (preset `arm_rig`) carrying `load_mass` kg.
    pub fn rig(load_mass: f64) -> Result<Self> {
        let mut p = Self::from_preset(ARM_PRESET)?;
        p.load_mass = load_mass;
        p.validate()?;
        Ok(p)
    }

    /// Reads the arm from a compiled-in preset.
    pub fn from_preset(name: &str) -> Result<Self> {
        let text = presets::preset_text(name).ok_or_else(|| ModelError::Preset {
            preset: name.to_string(),
            message: "no such preset".to_string(),
        })?;
        Self::from_preset_text(name, text)
    }

    /// Reads the arm from preset text (the `[arm]` table).
    pub fn from_preset_text(name: &str, text: &str) -> Result<Self> {
        let a = presets::parse::<ArmPreset>(name, text)?.arm;
        let p = Self {
            lever_arm: a.lever_arm.si(name, "arm.lever_arm", "m")?,
            theta0: a.theta0.si(name, "arm.theta0", "rad")?,
            load_mass: a.load_mass.si(name, "arm.load_mass", "kg")?,
            load_distance: a.load_distance.si(name, "arm.load_distance", "m")?,
            arm_mass: a.arm_mass.si(name, "arm.arm_mass", "kg")?,
            arm_com_distance: a.arm_com_distance.si(name, "arm.arm_com_distance", "m")?,
            arm_inertia: a.arm_inertia.si(name, "arm.arm_inertia", "kg*m2")?,
            viscous_damping: a
                .viscous_damping
                .si(name, "arm.viscous_damping", "N*m*s/rad")?,
            coulomb_friction: a.coulomb_friction.si(name, "arm.coulomb_friction", "N*m")?,
            friction_rate: a.friction_rate.si(name, "arm.friction_rate", "rad/s")?,
            lower_stop: a.lower_stop.si(name, "arm.lower_stop", "rad")?,
            upper_stop: a.upper_stop.si(name, "arm.upper_stop", "rad")?,
            stop_stiffness: a.stop_stiffness.si(name, "arm.stop_stiffness", "N*m/rad")?,
            stop_damping: a.stop_damping.si(name, "arm.stop_damping", "N*m*s/rad")?,
            gravity: a.gravity.si(name, "arm.gravity", "m/s2")?,
            initial_angle: a.initial_angle.si(name, "arm.initial_angle", "rad")?,
            max_substep: a.max_substep.si(name, "arm.max_substep", "s")?,
        };
        p.validate()?;
        Ok(p)
    }

    /// Checks signs and ranges; errors name the parameter.
    pub fn validate(&self) -> Result<()> {
        error::positive("arm.lever_arm", self.lever_arm)?;
        error::in_open_range(
            "arm.theta0",
            self.theta0,
            -std::f64::consts::FRAC_PI_2,
            std::f64::consts::FRAC_PI_2,
            "must lie in (-90 deg, 90 deg)",
        )?;
        error::non_negative("arm.load_mass", self.load_mass)?;
        error::non_negative("arm.load_distance", self.load_distance)?;
        error::non_negative("arm.arm_mass", self.arm_mass)?;
        error::in_closed_range(
            "arm.arm_com_distance",
            self.arm_com_distance,
            -2.0,
            2.0,
            "must lie within 2 m of the joint",
        )?;
        error::positive("arm.arm_inertia", self.arm_inertia)?;
        error::non_negative("arm.viscous_damping", self.viscous_damping)?;
        error::non_negative("arm.coulomb_friction", self.coulomb_friction)?;
        error::positive("arm.friction_rate", self.friction_rate)?;
        error::finite("arm.lower_stop", self.lower_stop)?;
        error::in_open_range(
            "arm.upper_stop",
            self.upper_stop,
            self.lower_stop,
            std::f64::consts::FRAC_PI_2,
            "must lie above arm.lower_stop and below 90 deg",
        )?;
        if self.lower_stop <= -std::f64::consts::FRAC_PI_2 {
            return Err(error::out_of_range(
                "arm.lower_stop",
                self.lower_stop,
                "must lie above -90 deg",
            ));
        }
        error::positive("arm.stop_stiffness", self.stop_stiffness)?;
        error::non_negative("arm.stop_damping", self.stop_damping)?;
        error::non_negative("arm.gravity", self.gravity)?;
        error::in_closed_range(
            "arm.initial_angle",
            self.initial_angle,
            self.lower_stop - 0.1,
            self.upper_stop + 0.1,
            "must lie within 0.1 rad of the stops",
        )?;
        error::in_closed_range(
            "arm.max_substep",
            self.max_substep,
            1e-6,
            1e-2,
            "must lie in [1 us, 10 ms]",
        )?;
        Ok(())
    }

    /// Total moment of inertia about the joint `I_arm + m L^2`, kg m^2.
    pub fn total_inertia(&self) -> f64 {
        self.arm_inertia + self.load_mass * self.load_distance * self.load_distance
    }

    /// Bundle stroke `x = R (sin theta - sin theta_0)`, m (Eq 3.2).
    pub fn stroke(&self, theta: f64) -> f64 {
        self.lever_arm * (theta.sin() - self.theta0.sin())
    }

    /// Stroke rate `x' = R cos(theta) theta'`, m/s (time derivative of Eq 3.2).
    pub fn stroke_rate(&self, theta: f64, theta_dot: f64) -> f64 {
        self.lever_arm * theta.cos() * theta_dot
    }

    /// Arm angle at stroke `x` (inverse of Eq 3.2 on `(-90, 90) deg`), rad.
    pub fn angle_at_stroke(&self, x: f64) -> f64 {
        (x / self.lever_arm + self.theta0.sin())
            .clamp(-1.0, 1.0)
            .asin()
    }

    /// The arm's own unbalanced moment at the horizontal `m_a g l_a`, N m.
    pub fn arm_moment(&self) -> f64 {
        self.arm_mass * self.gravity * self.arm_com_distance
    }

    /// Unbalanced moment of arm and load at the horizontal `M = (m L + m_a l_a) g`, N m.
    pub fn unbalanced_moment(&self) -> f64 {
        self.load_mass * self.gravity * self.load_distance + self.arm_moment()
    }

    /// Tendon tension that holds arm and load at any angle, `M / R`, N.
    pub fn holding_tension(&self) -> f64 {
        self.unbalanced_moment() / self.lever_arm
    }

    /// The load's part of the holding tension, `m g L / R`, N: the thesis's 578 N at
    /// 4.54 kg (sec 3.2) and 1157 N at 9.07 kg (sec 2.6.1).
    pub fn load_holding_tension(&self) -> f64 {
        self.load_mass * self.gravity * self.load_distance / self.lever_arm
    }

    /// Gravity torque of arm and load about the joint (positive lowers the arm), N m.
    pub fn gravity_torque(&self, theta: f64) -> f64 {
        self.unbalanced_moment() * theta.cos()
    }

    /// Torque of tendon tension `f` (N) about the joint, N m.
    pub fn tendon_torque(&self, f: f64, theta: f64) -> f64 {
        f * self.lever_arm * theta.cos()
    }

    /// Torque of the hard stops (spring-damper, never pulling), N m.
    pub fn stop_torque(&self, theta: f64, theta_dot: f64) -> f64 {
        if theta < self.lower_stop {
            (self.stop_stiffness * (self.lower_stop - theta) - self.stop_damping * theta_dot)
                .max(0.0)
        } else if theta > self.upper_stop {
            (-self.stop_stiffness * (theta - self.upper_stop) - self.stop_damping * theta_dot)
                .min(0.0)
        } else {
            0.0
        }
    }

    /// Potential energy stored in the stops' springs, J.
    pub fn stop_energy(&self, theta: f64) -> f64 {
        let pen = if theta < self.lower_stop {
            self.lower_stop - theta
        } else if theta > self.upper_stop {
            theta - self.upper_stop
        } else {
            0.0
        };
        0.5 * self.stop_stiffness * pen * pen
    }

    /// Joint friction torque (viscous + regularised Coulomb), opposing the motion, N m.
    pub fn friction_torque(&self, theta_dot: f64) -> f64 {
        self.viscous_damping * theta_dot
            + self.coulomb_friction * (theta_dot / self.friction_rate).tanh()
    }
}

/// State of the reduced arm.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Arm {
    params: ArmParams,
    angle: f64,
    rate: f64,
    /// Energy dissipated by joint friction and stop dampers, J.
    dissipated: f64,
    /// Work done on the arm by the tendon, J.
    tendon_work: f64,
}

impl Arm {
    /// The arm at rest at [`ArmParams::initial_angle`].
    pub fn new(params: ArmParams) -> Result<Self> {
        params.validate()?;
        Ok(Self {
            angle: params.initial_angle,
            rate: 0.0,
            dissipated: 0.0,
            tendon_work: 0.0,
            params,
        })
    }

    /// Checks an arm that came from outside (a saved state): its parameters are valid,
    /// its angle lies within 0.1 rad of the stops (the bound of
    /// [`ArmParams::initial_angle`]; the stops' springs hold it within well under a
    /// degree) and the dissipated energy is not negative. (That every number is finite
    /// is the caller's check.) Errors name the part.
    pub fn validate_state(&self) -> Result<()> {
        let p = &self.params;
        p.validate()?;
        let (lo, hi) = (p.lower_stop - 0.1, p.upper_stop + 0.1);
        error::state_check((lo..=hi).contains(&self.angle), "arm.angle", || {
            format!(
                "{} rad lies more than 0.1 rad beyond the stops [{}, {}] rad",
                self.angle, p.lower_stop, p.upper_stop
            )
        })?;
        error::state_check(self.dissipated >= 0.0, "arm.dissipated", || {
            format!("{} J dissipated must be >= 0", self.dissipated)
        })
    }

    /// Parameters.
    pub fn params(&self) -> &ArmParams {
        &self.params
    }

    /// Arm angle `theta`, rad.
    pub fn angle(&self) -> f64 {
        self.angle
    }

    /// Angular rate `theta'`, rad/s.
    pub fn rate(&self) -> f64 {
        self.rate
    }

    /// Bundle stroke at the current angle, m (Eq 3.2).
    pub fn stroke(&self) -> f64 {
        self.params.stroke(self.angle)
    }

    /// Bundle stroke rate at the current state, m/s.
    pub fn stroke_rate(&self) -> f64 {
        self.params.stroke_rate(self.angle, self.rate)
    }

    /// Sets angle and rate (e.g. to start a test at an operating point).
    pub fn set_state(&mut self, angle: f64, rate: f64) -> Result<()> {
        error::finite("arm.angle", angle)?;
        error::finite("arm.rate", rate)?;
        self.angle = angle;
        self.rate = rate;
        Ok(())
    }

    /// Energy dissipated in joint friction and stop dampers since the start, J.
    pub fn dissipated_energy(&self) -> f64 {
        self.dissipated
    }

    /// Work done on the arm by the tendon since the start, J.
    pub fn tendon_work(&self) -> f64 {
        self.tendon_work
    }

    /// Mechanical energy of the arm: kinetic + potential of arm and load + stop springs,
    /// J (zero potential at the horizontal).
    pub fn mechanical_energy(&self) -> f64 {
        let p = &self.params;
        0.5 * p.total_inertia() * self.rate * self.rate
            + p.unbalanced_moment() * self.angle.sin()
            + p.stop_energy(self.angle)
    }

    /// Advances the arm by `dt` (s) with the tendon tension `tension` (N) held constant.
    pub fn step(&mut self, dt: f64, tension: f64) -> Result<()> {
        self.step_with_ends(dt, tension).map(|_| ())
    }

    /// [`step`](Self::step), returning the sines and cosine of [`ArmStepEnds`], which the
    /// integrator evaluates anyway (for the gravity torque and the tendon's work): the
    /// stroke of Eq 3.2 at both ends and its rate without evaluating them again.
    pub fn step_with_ends(&mut self, dt: f64, tension: f64) -> Result<ArmStepEnds> {
        error::positive("arm.dt", dt)?;
        error::finite("arm.tension", tension)?;
        let p = &self.params;
        let n = (dt / p.max_substep).ceil().max(1.0) as usize;
        let h = dt / n as f64;
        let inertia = p.total_inertia();
        let inv_i = 1.0 / inertia;
        let m_contact = (h / p.contact_substep(inertia)).ceil().max(1.0) as usize;
        let moment = p.unbalanced_moment();
        let (mut th, mut w) = (self.angle, self.rate);
        let (mut diss, mut work) = (0.0, 0.0);
        // sin and cos of the substep's start angle (the previous substep's end angle)
        let (mut sin_th, mut cos_th) = th.sin_cos();
        let sin_start = sin_th;
        // One symplectic Euler substep of `h` from the angle `th` (cosine `cos_th`): the
        // new angle and rate, the dissipative torque.
        let substep = |th: f64, cos_th: f64, w: f64, h: f64| {
            let conservative =
                (tension * p.lever_arm - moment) * cos_th + p.stop_stiffness_torque(th);
            let dissipative = -p.friction_torque(w) + p.stop_damping_torque(th, w);
            let w_new = w + h * inv_i * (conservative + dissipative);
            (th + h * w_new, w_new, dissipative)
        };
        for _ in 0..n {
            let free = substep(th, cos_th, w, h);
            let on_stop = |a: f64| a < p.lower_stop || a > p.upper_stop;
            let pieces = if on_stop(th) || on_stop(free.0) {
                m_contact
            } else {
                1
            };
            let hk = h / pieces as f64;
            for k in 0..pieces {
                let (th_new, w_new, dissipative) = if pieces == 1 && k == 0 {
                    free
                } else {
                    substep(th, cos_th, w, hk)
                };
                // Work over the substep (the tendon's potential difference) and the
                // dissipative torque's work on the discrete kinetic energy: the substep
                // changes `I w^2 / 2` by exactly `h T (w + w_new) / 2` for the torque `T`
                // it applied, so the dissipation is booked with the mean rate (booked with
                // the end rate it was off by `c h / I` of itself, 20 % on a stop's damper).
                let (sin_new, cos_new) = th_new.sin_cos();
                work += tension * p.lever_arm * (sin_new - sin_th);
                diss -= dissipative * hk * 0.5 * (w + w_new);
                (th, w, sin_th, cos_th) = (th_new, w_new, sin_new, cos_new);
            }
        }
        if !(th.is_finite() && w.is_finite()) {
            return Err(ModelError::Convergence {
                solver: "arm integrator".to_string(),
                reason: format!("state became non-finite (angle {th}, rate {w})"),
            });
        }
        self.angle = th;
        self.rate = w;
        self.dissipated += diss;
        self.tendon_work += work;
        Ok(ArmStepEnds {
            sin_start,
            sin_end: sin_th,
            cos_end: cos_th,
        })
    }
}

/// Trigonometry of the angles at the ends of one [`Arm::step_with_ends`].
#[derive(Clone, Copy, Debug)]
pub struct ArmStepEnds {
    /// `sin theta` of the angle at the start of the step.
    pub sin_start: f64,
    /// `sin theta` of the angle at the end.
    pub sin_end: f64,
    /// `cos theta` of the angle at the end.
    pub cos_end: f64,
}

impl ArmParams {
    /// Spring part of the stop torque (conservative), N m.
    fn stop_stiffness_torque(&self, theta: f64) -> f64 {
        if theta < self.lower_stop {
            self.stop_stiffness * (self.lower_stop - theta)
        } else if theta > self.upper_stop {
            -self.stop_stiffness * (theta - self.upper_stop)
        } else {
            0.0
        }
    }

    /// Longest substep for an arm of inertia `inertia` (kg m^2) on a stop, s: accurate for
    /// the stiff contact (`omega_c h <= CONTACT_STEP`, `c h / I <= CONTACT_STEP`). The
    /// energy error of one impact is about `k (w h)^2 / 2` (the penetration one substep
    /// misses at the contact's kink): at `omega_c h = 0.2` that was 0.07 J for the loaded
    /// arm hitting a stop at 2 rad/s, at 0.05 it is 16 times smaller.
    fn contact_substep(&self, inertia: f64) -> f64 {
        /// `omega_c h` and `c h / I` of a contact substep.
        const CONTACT_STEP: f64 = 0.05;
        let omega = (self.stop_stiffness / inertia).sqrt();
        let mut h = CONTACT_STEP / omega;
        if self.stop_damping > 0.0 {
            h = h.min(CONTACT_STEP * inertia / self.stop_damping);
        }
        h.min(self.max_substep)
    }

    /// Damper part of the stop torque, limited so that the stop never pulls, N m.
    fn stop_damping_torque(&self, theta: f64, theta_dot: f64) -> f64 {
        self.stop_torque(theta, theta_dot) - self.stop_stiffness_torque(theta)
    }
}
