//! The bundle's parameters ([`FmuParams`], SI units, defaults the chapter 2 rig), one
//! group per name prefix. Each group's file holds its fields, their defaults, the step
//! that builds its part of the models' `SystemParams`, and its rows of the variable
//! table (each row with the models' name of the value it sets, from which errors are
//! renamed, `bundle/names.rs`):
//!
//! | file | variables | builds |
//! |---|---|---|
//! | `geometry.rs` | `bundle.*` | the layout and fiber geometry of `BundleParams` |
//! | `force.rs` | `force.*`, `fiber.*` | its force laws and fiber |
//! | `fluid.rs` | `fluid.*` | its fluid |
//! | `supply.rs` | `supply.*` | its supply |
//! | `valve.rs` | `valve.*` | its valves |
//! | `recruitment.rs` | `recruitment.*` | `RecruitmentParams` |
//! | `controller.rs` | `controller.*` (mode, gain source and set, options, period) | `ControllerParams`, `ControlOptions`, `CommandSource` |
//! | `mpc.rs` | `controller.mpc.*` | the MPC |
//! | `level_gains.rs` | `controller.level[i].*` | the controller from the per-level gains |
//! | `reference.rs` | `reference.*` | `ReferenceParams` |
//! | `plant.rs` | `plant.*` | `PlantMode` |
//! | `arm.rs` | `arm.*` (shared with the arm archive) | `ArmParams` |
//! | `metrics.rs` | `metrics.*` (after the outputs in the table) | the window of `WindowMetrics` |
//!
//! Adding a parameter is one edit in one of these files (fmu/README.md, "Adding a
//! parameter").

/// The access key of a real field of [`FmuParams`] (`real!(valve.cv)`).
macro_rules! real {
    ($($f:ident).+) => {
        $crate::bundle::params::Access::Param($crate::variables::Field::Real(
            |p| p.$($f).+,
            |p, x| p.$($f).+ = x,
        ))
    };
}

/// The access key of an integer field of [`FmuParams`].
macro_rules! int {
    ($($f:ident).+) => {
        $crate::bundle::params::Access::Param($crate::variables::Field::Int(
            |p| p.$($f).+,
            |p, x| p.$($f).+ = x,
        ))
    };
}

/// The access key of a boolean field of [`FmuParams`].
macro_rules! flag {
    ($($f:ident).+) => {
        $crate::bundle::params::Access::Param($crate::variables::Field::Bool(
            |p| p.$($f).+,
            |p, x| p.$($f).+ = x,
        ))
    };
}

pub mod arm;
pub mod controller;
pub mod fluid;
pub mod force;
pub mod geometry;
pub mod level_gains;
pub mod metrics;
pub mod mpc;
pub mod plant;
pub mod recruitment;
pub mod reference;
pub mod supply;
pub mod valve;

use hydromuscle_models::error::Result;
use hydromuscle_models::physics::bundle::BundleParams;
use hydromuscle_models::system::SystemParams;
use serde::{Deserialize, Serialize};

use crate::bundle::access::{Gain, Input, Output};
use crate::variables::{Field, Variable};

pub use controller::{EXTERNAL_CONTROLLER, GainSource, MPC_CONTROLLER};

/// How a variable is read and written: the bundle's access key in the variable table.
#[derive(Clone, Copy, Debug)]
pub enum Access {
    /// The independent variable.
    Time,
    /// A parameter field; `tunable` ones are applied to a running system.
    Param(Field<FmuParams>),
    /// A per-level gain (level index 0-based).
    LevelGain(Gain, usize),
    /// An input.
    In(Input),
    /// An output.
    Out(Output),
}

/// The bundle's parameters, by group (SI units); [`FmuParams::system_params`] builds the
/// nested `SystemParams` from them.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FmuParams {
    /// `bundle.*`.
    pub geometry: geometry::Geometry,
    /// `force.*`, `fiber.*`.
    pub force: force::Force,
    /// `fluid.*`.
    pub fluid: fluid::Fluid,
    /// `supply.*`.
    pub supply: supply::Supply,
    /// `valve.*`.
    pub valve: valve::Valve,
    /// `recruitment.*`.
    pub recruitment: recruitment::Recruitment,
    /// `controller.*`.
    pub controller: controller::Controller,
    /// `controller.mpc.*`.
    pub mpc: mpc::Mpc,
    /// `controller.level[i].*`.
    pub level_gains: level_gains::LevelGains,
    /// `reference.*`.
    pub reference: reference::Reference,
    /// `plant.*`.
    pub plant: plant::Plant,
    /// `arm.*`.
    pub arm: arm::Arm,
    /// `metrics.*`.
    pub metrics: metrics::Metrics,
}

impl FmuParams {
    /// The models' bundle: the silicone bundle preset with these groups.
    pub fn bundle(&self) -> Result<BundleParams> {
        let mut b = self
            .geometry
            .lay_out(BundleParams::silicone_bundle(), self.recruitment.is_sem())?;
        self.force.apply(&mut b);
        self.fluid.apply(&mut b);
        self.supply.apply(&mut b);
        self.valve.apply(&mut b);
        Ok(b)
    }

    /// The recruitment, controller and reference modes by name ("recruitment variable,
    /// controller PI-P+FF, reference sine"), for the configuration line each model logs
    /// at initialisation.
    pub fn describe_modes(&self) -> String {
        let s = |m: i32, names: &[&'static str]| names.get(m as usize).copied().unwrap_or("?");
        format!(
            "recruitment {}, controller {}, reference {}",
            s(self.recruitment.mode, &["SEM", "variable", "fixed"]),
            s(
                self.controller.mode,
                &["PI", "PI+FF", "PI-P+FF", "external", "MPC"]
            ),
            s(
                self.reference.mode,
                &["external", "sine", "smooth step", "constant"]
            ),
        )
    }

    /// The nested `SystemParams` (validated by `System::new`, whose errors name the
    /// parameter).
    pub fn system_params(&self) -> Result<SystemParams> {
        let recruitment = self.recruitment()?;
        let controller = self.controller(&recruitment)?;
        Ok(SystemParams {
            bundle: self.bundle()?,
            arm: self.arm.build()?,
            recruitment,
            controller,
            reference: self.reference(),
            plant: self.plant.mode(),
            control_period: self.controller.period,
            control_options: self.control_options()?,
            commands: self.command_source(),
        })
    }
}

/// Every parameter row, in value-reference order. The order is the released
/// archives' (value references do not change): the groups in the order of this
/// module's table, except that `controller.mode` comes before the MPC's rows,
/// `plant.mode` before the arm's, and `recruitment.external_level`,
/// `plant.external_chords` and the per-level gains after them.
pub fn rows() -> Vec<Variable<Access>> {
    let mut v = geometry::rows();
    v.extend(force::rows());
    v.extend(fluid::rows());
    v.extend(supply::rows());
    v.extend(valve::rows());
    v.extend(recruitment::rows());
    v.push(controller::mode_row());
    v.extend(mpc::rows());
    v.extend(controller::rows());
    v.extend(reference::rows());
    v.push(plant::mode_row());
    v.extend(
        arm::rows::<FmuParams>()
            .into_iter()
            .map(|r| r.map_access(Access::Param)),
    );
    v.push(recruitment::external_level_row());
    v.push(plant::external_chords_row());
    v.extend(level_gains::rows());
    v
}
