//! The rows of the bundle's variable table, in value-reference order: the independent
//! `time`, the parameters (bundle, fit constants, fluid, supply, valve, recruitment,
//! controller, reference, plant and arm), the per-level gains, the inputs and the
//! outputs. Start values are the fresh model's (see `VariableTable::new`).
//!
//! Array sizes are fixed by the table: up to [`MAX_UNITS`] motor units and
//! [`MAX_FIBERS`] fibers (`bundle.units` x `bundle.fibers_per_unit` <= 12, structural
//! parameters). Variables of fibers and units beyond the configured count read 0
//! (`slack` false) and their inputs are ignored. Indices in names are 1-based: fiber `k`
//! belongs to unit `(k - 1) / fibers_per_unit + 1`.

use crate::bundle::access::{Access, Gain, Input, Output};
use crate::bundle::config::{MAX_FIBERS, MAX_UNITS};
use crate::variables::{Variable, independent, input, output, param};
use hydromuscle_models::control::VALVE_COMMAND_LIMIT;

macro_rules! rp {
    ($field:ident) => {
        Access::Real(|p| p.$field, |p, x| p.$field = x)
    };
}
macro_rules! ip {
    ($field:ident) => {
        Access::Int(|p| p.$field, |p, x| p.$field = x)
    };
}

/// Every row of the table.
pub fn rows() -> Vec<Variable<Access>> {
    let mut v = vec![
        independent("time", Access::Time)
            .unit("s")
            .description("Simulation time"),
    ];
    v.extend([
        param("bundle.units", ip!(units))
            .fixed()
            .integer()
            .range(1.0, MAX_UNITS as f64)
            .description("Number of motor units N (structural; units x fibers_per_unit <= 12), sec 2.2.3"),
        param("bundle.fibers_per_unit", ip!(fibers_per_unit))
            .fixed()
            .integer()
            .range(1.0, MAX_FIBERS as f64)
            .description("Fibers per motor unit k (structural), sec 2.2.3"),
        param("bundle.r0", rp!(r0))
            .fixed()
            .unit("m")
            .range(1e-4, 0.1)
            .description("Initial fiber radius r0 (sec 2.2.1: 6.35 mm)"),
        param("bundle.l0", rp!(l0))
            .fixed()
            .unit("m")
            .range(1e-3, 2.0)
            .description("Initial active fiber length l0 (sec 2.2.1: 17.78 cm)"),
        param("bundle.alpha0", rp!(alpha0))
            .fixed()
            .unit("rad")
            .range(1e-3, 0.954)
            .description("Initial braid angle alpha0 (sec 3.4.1: effective 29.7 deg), below 54.7 deg"),
        param("force.contraction.kappa_f", rp!(contraction_kappa_f))
            .fixed()
            .unit("1")
            .range(1e-3, 2.0)
            .description("Force constant kappa_F of the contraction branch (Eq 2.14)"),
        param("force.contraction.kappa_eps_a", rp!(contraction_kappa_eps_a))
            .fixed()
            .unit("1")
            .min(0.0)
            .description("a of kappa_eps = 1 + a exp(-b P), contraction branch (Eq 2.14)"),
        param("force.contraction.kappa_eps_b", rp!(contraction_kappa_eps_b))
            .fixed()
            .unit("1/Pa")
            .min(0.0)
            .description("b of kappa_eps = 1 + a exp(-b P), contraction branch (Eq 2.14)"),
        param("force.extension.kappa_f", rp!(extension_kappa_f))
            .fixed()
            .unit("1")
            .range(1e-3, 2.0)
            .description("Force constant kappa_F of the extension branch (hysteresis, sec 1.5.2)"),
        param("force.extension.kappa_eps_a", rp!(extension_kappa_eps_a))
            .fixed()
            .unit("1")
            .min(0.0)
            .description("a of kappa_eps, extension branch"),
        param("force.extension.kappa_eps_b", rp!(extension_kappa_eps_b))
            .fixed()
            .unit("1/Pa")
            .min(0.0)
            .description("b of kappa_eps, extension branch"),
        param("fiber.activation_pressure", rp!(activation_pressure))
            .fixed()
            .unit("Pa")
            .min(1.0)
            .description("Activation pressure of the bladder: below it the free strain ramps to 0"),
        param("fiber.post_buckling_force", rp!(post_buckling_force))
            .fixed()
            .unit("N")
            .min(0.0)
            .description("Pushing force of a slack (buckled) fiber"),
        param("fluid.kind", ip!(fluid_kind))
            .fixed()
            .integer()
            .range(0.0, 2.0)
            .description("Working fluid: 0 hydraulic oil, 1 water, 2 air (sec 2.2.2, Eq 1.4-1.7)"),
        param("fluid.bulk_modulus", rp!(bulk_modulus))
            .fixed()
            .unit("Pa")
            .min(1e5)
            .description("Bulk modulus of the pure liquid"),
        param("fluid.air_fraction", rp!(air_fraction))
            .fixed()
            .unit("1")
            .range(0.0, 1.0)
            .description("Entrained air volume fraction at tank pressure (1 %: -75 % bulk modulus)"),
        param("supply.model", ip!(supply_model))
            .fixed()
            .integer()
            .range(0.0, 3.0)
            .description("Supply: 0 ideal source, 1 droop at peak flow, 2 fixed pump + relief, 3 load-sensing pump"),
        param("supply.pressure", rp!(supply_pressure))
            .fixed()
            .unit("Pa")
            .range(1e4, 5e7)
            .description("Supply pressure P_S (sec 2.6: 827 kPa; chapter 3: 7.6 bar)"),
        param("supply.droop", rp!(supply_droop))
            .fixed()
            .unit("1")
            .range(1e-3, 0.99)
            .description("Relative pressure drop at the rated flow (model 1; sec 2.6.2: about 10 %), in (0, 1)"),
        param("supply.rated_flow", rp!(supply_rated_flow))
            .fixed()
            .unit("m3/s")
            .min(1e-9)
            .description("Flow at which the droop is reached (model 1)"),
        param("supply.pump_flow", rp!(pump_flow))
            .fixed()
            .unit("m3/s")
            .min(1e-9)
            .description("Pump delivery (model 2)"),
        param("supply.relief_resistance", rp!(relief_resistance))
            .fixed()
            .unit("Pa/(m3/s)")
            .min(0.0)
            .description("Relief override resistance (model 2)"),
        param("supply.load_sensing_margin", rp!(load_sensing_margin))
            .fixed()
            .unit("Pa")
            .min(0.0)
            .description("Margin above the highest unit pressure (model 3)"),
        param("valve.cv", rp!(valve_cv))
            .fixed()
            .unit("m3/(s.V.Pa0.5)")
            .min(1e-12)
            .description("Valve orifice coefficient c_v (Eq 3.4; sec 3.4.2: 1.34 L/min/V/sqrt(bar))"),
        param("valve.bandwidth", rp!(valve_bandwidth))
            .fixed()
            .unit("Hz")
            .range(0.1, 1e4)
            .description("Spool bandwidth (sec 3.3.2: 10 Hz at the pilot pressure)"),
        param("valve.leakage", rp!(valve_leakage))
            .fixed()
            .unit("m3/(s.Pa)")
            .min(0.0)
            .description("Laminar leakage coefficient of each metering land"),
        param("valve.relief_pressure", rp!(relief_pressure))
            .fixed()
            .unit("Pa")
            .range(0.0, 1e8)
            .description("Cracking pressure of the relief valve in each unit line, gauge; 0 (default): none, the thesis names none. 150 psi (1.034e6 Pa, 25 % above the 120 psi rail) is the estimate to model one: it bounds the pressure a falling load drives into a unit whose valve is closed (31 bar in the default experiment without it)"),
        param("valve.relief_gain", rp!(relief_gain))
            .fixed()
            .unit("m3/(s.Pa)")
            .range(1e-12, 1e-6)
            .description("Override gain of the relief valves: flow per pressure above cracking (estimated: 10 L/min per bar)"),
        param("recruitment.mode", ip!(recruitment_mode))
            .fixed()
            .integer()
            .range(0.0, 2.0)
            .description("0 single equivalent muscle (sec 2.5.2), 1 variable recruitment (sec 2.5.4), 2 fixed level"),
        param("recruitment.fixed_level", ip!(fixed_level))
            .fixed()
            .integer()
            .range(1.0, MAX_UNITS as f64)
            .description("Recruitment level held in mode 2"),
        param("recruitment.upshift_fraction", rp!(upshift_fraction))
            .fixed()
            .unit("1")
            .range(0.01, 1.0)
            .description("Upshift when the effective pressure reaches this fraction of P_S (sec 2.5.4: 90 %)"),
        param("recruitment.post_downshift_fraction", rp!(post_downshift_fraction))
            .fixed()
            .unit("1")
            .range(0.01, 1.0)
            .description("Downshift from level i at this fraction x (i-1)/i of P_S (sec 2.5.4: 80 %)"),
        param("recruitment.min_dwell", rp!(min_dwell))
            .fixed()
            .unit("s")
            .min(0.0)
            .description("Minimum time between shifts (the seed uses none)"),
        param("recruitment.pressure_filter", rp!(pressure_filter))
            .fixed()
            .unit("s")
            .range(0.0, 1.0)
            .description("Time constant of the low-pass filter on the unit pressures the recruitment machine reads (0: unfiltered, the seed's; default 0.02 s, the rig configuration: the simulated oil column rings in milliseconds after a shift where the rig's measured pressures did not)"),
        param("recruitment.prefill_threshold", rp!(prefill_threshold))
            .fixed()
            .unit("1")
            .range(0.0, 1.0)
            .description("Pre-fill the next unit while the effective pressure is at or above this fraction of P_S (0: off; future direction 4)"),
        param("recruitment.prefill_pressure", rp!(prefill_pressure))
            .fixed()
            .unit("1")
            .range(0.0, 1.0)
            .description("Pressure the pre-filled next unit is held at, fraction of P_S"),
        param("controller.mode", ip!(controller_mode))
            .fixed()
            .integer()
            .range(0.0, 4.0)
            .description("0 PI (sec 3.3.1), 1 PI + feedforward (Eq 3.7), 2 cascaded PI-P + feedforward (sec 3.3.3), 3 external controller: each unit's valve command is the input unit[k].valve_command_input (V, +-10 V, -5 V vents, Table 2.1), 4 MPC that plans the recruitment shifts (beyond the thesis; controller.mpc.*)"),
        param("controller.mpc.energy_weight", rp!(mpc_energy_weight))
            .fixed()
            .unit("rad2.s/J")
            .min(0.0)
            .description("MPC: weight of the fluid energy from the rail against the squared angle error (1e-5: 1 J weighs as a 1 deg error held 33 ms)"),
        param("controller.mpc.shift_weight", rp!(mpc_shift_weight))
            .fixed()
            .unit("rad2.s")
            .min(0.0)
            .description("MPC: cost of one recruitment shift (3e-4: a 1 deg error held 1 s)"),
        param("controller.mpc.horizon", rp!(mpc_horizon))
            .fixed()
            .unit("s")
            .range(0.02, 5.0)
            .description("MPC: prediction horizon"),
        param("controller.mpc.steps", ip!(mpc_steps))
            .fixed()
            .integer()
            .range(2.0, 40.0)
            .description("MPC: steps over the horizon"),
        param("controller.mpc.period", rp!(mpc_period))
            .fixed()
            .unit("s")
            .range(1e-4, 0.1)
            .description("MPC: re-plan period (at most one horizon step; the valve commands are refreshed every controller.period by the inner loop)"),
        param("controller.mpc.inner_gain", rp!(mpc_inner_gain))
            .fixed()
            .unit("V/rad")
            .min(0.0)
            .description("MPC: inner loop on the angle's deviation from the plan, every controller.period"),
        param("controller.mpc.load_factor", rp!(mpc_load_factor))
            .fixed()
            .unit("1")
            .range(0.1, 10.0)
            .description("MPC: the controller's load estimate over arm.load_mass (1 exact; 1.1 a 10 % overestimate)"),
        param(
            "controller.mpc.arm_weight_known",
            Access::Bool(|p| p.mpc_arm_weight_known, |p, x| p.mpc_arm_weight_known = x),
        )
        .fixed()
        .boolean()
        .description("MPC: the controller's model knows the arm's own unbalanced moment (arm.arm_mass g arm.arm_com_distance); off: it takes 0 N m and its disturbance estimate absorbs the weight"),
        param("controller.gain_source", ip!(gain_source))
            .fixed()
            .integer()
            .range(0.0, 2.0)
            .description("0 the controller.level[i] gains, 1 (default) the rig's tuning: with PI the preset's chapter 2 lift tuning for arm.load_mass and the recruitment mode (Tyreus-Luyben, sec 2.5.2-2.5.3), with PI+FF or PI-P+FF the chapter 3 tuning; 2 the rig preset's chapter 3 tuning for controller.mode (sec 3.3)"),
        param("controller.gain_set", ip!(gain_set))
            .fixed()
            .integer()
            .range(0.0, 1.0)
            .description("0 simulated tuning (the gains of controller.gain_source as they are), 1 (default) hardware ultimate gain: the source's PI and outer-loop gains times r = Ku_hw/Ku_sim identified from Fig 3.11 (-11 dB at 1 Hz); inner gain kept"),
        param("controller.anti_windup", ip!(anti_windup))
            .fixed()
            .integer()
            .range(0.0, 1.0)
            .description("0 none (the seed's PI winds up, sec 3.5.3), 1 conditional integration: the integral holds while the valve command (or the limited pressure reference) is saturated in the direction the error pushes"),
        param(
            "controller.pressure_saturation_hold",
            Access::Bool(|p| p.pressure_saturation_hold, |p, x| p.pressure_saturation_hold = x),
        )
        .fixed()
        .boolean()
        .description("Hold the (outer) integral while an active unit is at 98 % of the measured supply pressure and the error asks for more force (off: the seed's)"),
        param(
            "controller.limit_pressure_reference",
            Access::Bool(|p| p.limit_pressure_reference, |p, x| p.limit_pressure_reference = x),
        )
        .fixed()
        .boolean()
        .description("Limit the cascade's pressure reference to [0, P_S] (off: the seed's, the outer PI's output is the pressure reference, sec 3.3.3)"),
        param("controller.feedforward_entry", ip!(feedforward_entry))
            .fixed()
            .integer()
            .range(0.0, 1.0)
            .description("Where the feedforward enters the cascade: 0 added to the valve command after the inner P loop (the seed's reading of Fig 3.5), 1 added to the pressure reference as u_ff / K_P"),
        param("controller.period", rp!(control_period))
            .fixed()
            .unit("s")
            .range(1e-4, 0.1)
            .description("Controller sample period (sec 3.2: 1 kHz)"),
        param("reference.mode", ip!(reference_mode))
            .fixed()
            .integer()
            .range(0.0, 3.0)
            .description("0 external input, 1 sine, 2 smooth tanh step (Eq 3.9), 3 constant"),
        param("reference.sine.offset", rp!(sine_offset))
            .tunable()
            .unit("rad")
            .description("Sine reference offset (sec 2.6.1 lift: -10 deg)"),
        param("reference.sine.amplitude", rp!(sine_amplitude))
            .tunable()
            .unit("rad")
            .description("Sine reference amplitude (sec 2.6.1 lift: 15 deg)"),
        param("reference.sine.frequency", rp!(sine_frequency))
            .tunable()
            .unit("Hz")
            .min(1e-6)
            .description("Sine reference frequency (sec 2.6.1: 1/4 Hz)"),
        param("reference.sine.phase", rp!(sine_phase))
            .tunable()
            .unit("rad")
            .description("Sine reference phase (-pi/2: start at the bottom)"),
        param("reference.step.center", rp!(step_center))
            .tunable()
            .unit("rad")
            .description("Smooth step: mid angle (Eq 3.9)"),
        param("reference.step.height", rp!(step_height))
            .tunable()
            .unit("rad")
            .description("Smooth step: height (Eq 3.9)"),
        param("reference.step.time", rp!(step_time))
            .tunable()
            .unit("s")
            .description("Smooth step: time of the mid point (Eq 3.9)"),
        param("reference.step.rise_time", rp!(step_rise_time))
            .tunable()
            .unit("s")
            .min(1e-6)
            .description("Smooth step: rise time (Eq 3.9)"),
        param("reference.constant", rp!(constant_angle))
            .tunable()
            .unit("rad")
            .description("Constant reference angle (mode 3)"),
        param("reference.startup_ramp", rp!(startup_ramp))
            .tunable()
            .unit("s")
            .min(0.0)
            .description("Start-up ramp from arm.initial_angle to the reference (zero rate at both ends), s; 0: none; not applied to an external reference"),
        param("plant.mode", ip!(plant_mode))
            .fixed()
            .integer()
            .range(0.0, 1.0)
            .description("0 external plant (angle and chords are inputs), 1 built-in reduced 1-DOF arm (Eq 3.2)"),
        param("arm.load_mass", rp!(load_mass))
            .fixed()
            .unit("kg")
            .range(0.0, 100.0)
            .description("Load mass on the arm (sec 2.6: 0..9.07 kg, chapter 3: 4.54 kg)"),
        param("arm.load_distance", rp!(load_distance))
            .fixed()
            .unit("m")
            .min(0.0)
            .description("Distance of the load from the elbow (derived: 0.46 m)"),
        param("arm.lever_arm", rp!(lever_arm))
            .fixed()
            .unit("m")
            .min(1e-4)
            .description("Tendon lever arm R of Eq 3.2 (derived: 35.6 mm)"),
        param("arm.theta0", rp!(theta0))
            .fixed()
            .unit("rad")
            .range(-1.57, 0.52)
            .description("Arm angle at which the muscles are at full length, the arm's lower stop (Eq 3.2; derived: -40 deg); below the upper stop at 30 deg"),
        param("arm.arm_mass", rp!(arm_mass))
            .fixed()
            .unit("kg")
            .range(0.0, 100.0)
            .description("Mass of the arm itself, load excluded (its weight is part of what the bundle lifts, sec 2.6.2; fitted moment m_a g l_a, preset arm_rig)"),
        param("arm.arm_com_distance", rp!(arm_com_distance))
            .fixed()
            .unit("m")
            .range(-2.0, 2.0)
            .description("Distance of the arm's centre of mass from the elbow along the arm (estimated from the rig, preset arm_rig)"),
        param("arm.arm_inertia", rp!(arm_inertia))
            .fixed()
            .unit("kg.m2")
            .min(1e-6)
            .description("Inertia of the arm itself about the elbow (the load's m L^2 is added)"),
        param("arm.initial_angle", rp!(initial_angle))
            .fixed()
            .unit("rad")
            .range(-1.67, 0.62)
            .description("Initial arm angle (default: at rest on the lower stop); within 0.1 rad of the stops arm.theta0 and 30 deg"),
    ]);
    v.push(
        param("recruitment.external_level", Access::Bool(|p| p.external_level, |p, x| p.external_level = x))
            .fixed()
            .boolean()
            .description("External controller (controller.mode = 3): the recruitment level is the input recruitment.level_input; false: the bundle's own state machine observes the unit pressures and reports its level"),
    );
    v.push(
        param("plant.external_chords", Access::Bool(|p| p.external_chords, |p, x| p.external_chords = x))
            .fixed()
            .boolean()
            .description("External plant: take each fiber's chord and chord rate from the inputs (3D plant); false: derive them from the angle by Eq 3.2"),
    );
    let gains = [
        (
            Gain::PiKp,
            "pi.kp",
            "V/rad",
            "PI proportional gain (modes 0, 1)",
        ),
        (
            Gain::PiKi,
            "pi.ki",
            "V/(rad.s)",
            "PI integral gain (modes 0, 1)",
        ),
        (
            Gain::OuterKp,
            "outer.kp",
            "Pa/rad",
            "Outer PI proportional gain, pressure reference per angle error (mode 2)",
        ),
        (
            Gain::OuterKi,
            "outer.ki",
            "Pa/(rad.s)",
            "Outer PI integral gain (mode 2)",
        ),
        (
            Gain::Inner,
            "inner.kp",
            "V/Pa",
            "Inner proportional pressure gain (mode 2)",
        ),
    ];
    for i in 0..MAX_UNITS {
        let l = i + 1;
        for (g, n, unit, descr) in gains {
            v.push(
                param(
                    format!("controller.level[{l}].{n}"),
                    Access::LevelGain(g, i),
                )
                .tunable()
                .unit(unit)
                .min(0.0)
                .description(format!(
                    "{descr} at recruitment level {l} (gain table, sec 2.5.3)"
                )),
            );
        }
    }
    v.extend([
        input("angle", Access::In(Input::Angle))
            .unit("rad")
            .description("Measured arm angle (external plant)"),
        input("angular_rate", Access::In(Input::Rate))
            .unit("rad/s")
            .description("Measured arm angular rate (external plant)"),
        input("reference_angle", Access::In(Input::ReferenceAngle))
            .unit("rad")
            .description("Desired angle (reference.mode = 0)"),
        input("reference_rate", Access::In(Input::ReferenceRate))
            .unit("rad/s")
            .description("Desired angular rate (reference.mode = 0)"),
    ]);
    for i in 0..MAX_FIBERS {
        let k = i + 1;
        v.push(
            input(format!("fiber[{k}].chord_input"), Access::In(Input::Chord(i)))
                .unit("m")
                .min(1e-6)
                .description(format!("Chord of fiber {k}: distance between its attachment points (external plant with plant.external_chords)")),
        );
        v.push(
            input(
                format!("fiber[{k}].chord_rate_input"),
                Access::In(Input::ChordRate(i)),
            )
            .unit("m/s")
            .description(format!("Rate of change of the chord of fiber {k}")),
        );
    }
    for u in 0..MAX_UNITS {
        let k = u + 1;
        v.push(
            input(format!("unit[{k}].valve_command_input"), Access::In(Input::ValveCommand(u)))
                .unit("V")
                .range(-VALVE_COMMAND_LIMIT, VALVE_COMMAND_LIMIT)
                .description(format!("Valve command of unit {k} from an external controller (controller.mode = 3), held over the step; -5 V vents (Table 2.1)")),
        );
    }
    v.push(
        input("recruitment.level_input", Access::In(Input::Level))
            .discrete()
            .integer()
            .range(1.0, MAX_UNITS as f64)
            .description("Recruitment level from an external controller (controller.mode = 3 with recruitment.external_level), reported as recruitment.level"),
    );
    fn out(name: impl Into<String>, o: Output) -> Variable<Access> {
        output(name, Access::Out(o))
    }
    v.extend([
        out("arm.angle", Output::Angle)
            .unit("rad")
            .description("Arm angle (built-in arm) or the measured angle input"),
        out("arm.angular_rate", Output::Rate)
            .unit("rad/s")
            .description("Arm angular rate"),
        out("reference.angle", Output::ReferenceAngle)
            .unit("rad")
            .description("Desired angle at the latest controller sample"),
        out("reference.rate", Output::ReferenceRate)
            .unit("rad/s")
            .description("Desired rate at the latest controller sample"),
        out("recruitment.level", Output::Level)
            .discrete()
            .integer()
            .description("Recruitment level: number of active motor units (sec 2.5.4)"),
        out("recruitment.shift_count", Output::Shifts)
            .discrete()
            .integer()
            .description("Number of recruitment shifts so far"),
    ]);
    for i in 0..MAX_FIBERS {
        let k = i + 1;
        v.extend([
            out(format!("fiber[{k}].tension"), Output::Tension(i))
                .unit("N")
                .description(format!(
                    "Tension of fiber {k} (Eq 2.13-2.14); while slack (buckled) the post-buckling pushing force, <= 0 (-fiber.post_buckling_force)"
                )),
            out(format!("fiber[{k}].own_length"), Output::OwnLength(i))
                .unit("m")
                .description(format!(
                    "Own (arc) length of fiber {k}: longer than its chord while slack"
                )),
            out(format!("fiber[{k}].chord"), Output::Chord(i))
                .unit("m")
                .description(format!("Chord of fiber {k} used by the model")),
            out(format!("fiber[{k}].slack"), Output::Slack(i))
                .discrete()
                .boolean()
                .description(format!("Fiber {k} is slack (buckled, no tension)")),
        ]);
    }
    for u in 0..MAX_UNITS {
        let k = u + 1;
        v.extend([
            out(format!("unit[{k}].pressure"), Output::Pressure(u))
                .unit("Pa")
                .description(format!("Gauge pressure of motor unit {k}")),
            out(format!("unit[{k}].valve_command"), Output::Command(u))
                .unit("V")
                .description(format!(
                    "Valve command of unit {k} (held since the latest sample; -5 V vents)"
                )),
            out(format!("unit[{k}].spool_position"), Output::Spool(u))
                .unit("V")
                .description(format!(
                    "Spool position of the valve of unit {k}, V equivalent"
                )),
            out(format!("unit[{k}].flow"), Output::UnitFlow(u))
                .unit("m3/s")
                .description(format!("Flow into unit {k}")),
        ]);
    }
    v.extend([
        out("bundle.tension", Output::TotalTension)
            .unit("N")
            .description("Total tension of the bundle"),
        out("supply.rail_pressure", Output::SupplyPressure)
            .unit("Pa")
            .description("Supply rail pressure"),
        out("supply.flow", Output::SupplyFlow)
            .unit("m3/s")
            .description("Flow from the supply rail"),
        out("power.fluid", Output::FluidPower)
            .unit("W")
            .description("Fluid power from the rail P_S Q_S"),
        out("power.mechanical", Output::MechanicalPower)
            .unit("W")
            .description("Mechanical power of the bundle on its load"),
        out("energy.positive_work", Output::PositiveWork)
            .unit("J")
            .description("Positive mechanical work since the start (Eq 2.19)"),
        out("energy.supply", Output::SupplyEnergy)
            .unit("J")
            .description("Fluid energy from the supply rail since the start (Eq 2.20)"),
        out("efficiency.total", Output::Efficiency)
            .unit("1")
            .description("Total efficiency since the start, Eq 2.16 without the factor 100: energy.positive_work / energy.supply (0 before any supply energy); for a window (e.g. whole lift cycles after the start-up ramp) divide the two accumulators' increments over it"),
        out("energy.throttling_loss", Output::ThrottlingLoss)
            .unit("J")
            .description("Throttling loss in the valve orifices since the start"),
        out("energy.unit_relief_loss", Output::UnitReliefLoss)
            .unit("J")
            .description("Part of energy.throttling_loss over the unit lines' relief valves since the start (0 while no unit reached valve.relief_pressure, and with no relief valves)"),
        out("energy.transduction_loss", Output::TransductionLoss)
            .unit("J")
            .description("Muscle transduction loss (friction, bladder) since the start"),
        out("energy.stored", Output::StoredEnergy)
            .unit("J")
            .description("Energy stored now in fluid compression and hose walls"),
        out("control.command", Output::ControlCommand)
            .unit("V")
            .description("Controller output (saturated at +-10 V)"),
        out("control.feedforward", Output::ControlFeedforward)
            .unit("V")
            .description("Feedforward part u_ff = Q_m / K_q0 (Eq 3.7)"),
        out("control.pressure_reference", Output::PressureReference)
            .unit("Pa")
            .description("Pressure reference of the cascade (mode 2)"),
        out("control.error", Output::ControlError)
            .unit("rad")
            .description("Angle tracking error at the latest sample"),
    ]);
    v
}
