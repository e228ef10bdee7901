//! The muscle sidecar (`urdf/muscles.toml`): fiber attachment points, bundle dimensions,
//! the arm's lever geometry and the Scotch-yoke loop closure that URDF cannot express.

use crate::error::{Result, TestbedError, positive};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Bundle dimensions and the links the fibers attach to.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BundleSpec {
    /// Active length at rest l0, m (sec 3.2: 17.78 cm).
    pub active_length: f64,
    /// Rest radius r0, m (sec 3.2: 6.35 mm).
    pub rest_radius: f64,
    /// Initial braid angle alpha0, deg (sec 3.4.1: 29.7 deg).
    pub rest_braid_angle_deg: f64,
    /// Fibers per motor unit (sec 2.2.2: 2); fiber i belongs to unit i / fibers_per_unit.
    pub fibers_per_unit: usize,
    /// URDF link of the upper (fixed) manifold end cap.
    pub upper_link: String,
    /// URDF link of the lower (moving) manifold end cap.
    pub lower_link: String,
}

/// One fiber's attachment points, each in its end cap's link frame, m.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FiberSpec {
    /// Attachment on the upper end cap.
    pub upper: [f64; 3],
    /// Attachment on the lower end cap.
    pub lower: [f64; 3],
}

/// The arm's lever geometry (DESIGN.md rig numbers).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArmSpec {
    /// URDF name of the elbow joint.
    pub joint: String,
    /// URDF name of the arm link.
    pub link: String,
    /// URDF name of the load link (its mass is reset per scenario).
    pub load_link: String,
    /// Lever arm of the tendon pin R, m (35.6 mm).
    pub lever_arm: f64,
    /// Load distance L, m (0.46 m).
    pub load_distance: f64,
    /// Angle with every fiber at full length theta_0, deg (-40 deg).
    pub theta0_deg: f64,
    /// Default initial elbow angle, deg.
    pub initial_angle_deg: f64,
    /// Radius of the load plates, m.
    pub load_plate_radius: f64,
    /// Density of the load plates, kg/m^3.
    pub load_density: f64,
}

/// The lower end cap's vertical guide.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CarriageSpec {
    /// URDF name of the prismatic joint.
    pub joint: String,
}

/// The Scotch yoke: the arm's pin slides in a slot of the tendon; the pin's position along
/// `locked_axis` of the tendon frame is locked.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct YokeSpec {
    /// URDF link holding the slot.
    pub link: String,
    /// Slot centre in that link's frame, m.
    pub slot_center: [f64; 3],
    /// Locked direction in that link's frame (unit vector).
    pub locked_axis: [f64; 3],
    /// URDF link holding the pin.
    pub pin_link: String,
    /// Pin position in the pin link's frame, m.
    pub pin: [f64; 3],
}

/// The whole sidecar file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MuscleSidecar {
    /// Bundle dimensions.
    pub bundle: BundleSpec,
    /// Fibers, in unit order.
    #[serde(rename = "fiber")]
    pub fibers: Vec<FiberSpec>,
    /// Arm lever geometry.
    pub arm: ArmSpec,
    /// Lower end cap guide.
    pub carriage: CarriageSpec,
    /// Loop closure.
    pub yoke: YokeSpec,
}

impl MuscleSidecar {
    /// Reads and validates a sidecar file.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|source| TestbedError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_str_at(&text, path)
    }

    /// Parses and validates sidecar text; `path` only names the source in errors.
    pub fn from_str_at(text: &str, path: &Path) -> Result<Self> {
        let sidecar: Self = toml::from_str(text).map_err(|e| TestbedError::Sidecar {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        sidecar.validate().map_err(|e| TestbedError::Sidecar {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        Ok(sidecar)
    }

    /// Checks every value's domain.
    pub fn validate(&self) -> Result<()> {
        let b = &self.bundle;
        positive("bundle.active_length", b.active_length)?;
        positive("bundle.rest_radius", b.rest_radius)?;
        if !(b.rest_braid_angle_deg > 0.0 && b.rest_braid_angle_deg < 54.7356) {
            return Err(TestbedError::invalid(
                "bundle.rest_braid_angle_deg",
                b.rest_braid_angle_deg,
                "must lie in (0, 54.74) deg (below the neutral braid angle)",
            ));
        }
        if b.fibers_per_unit == 0
            || self.fibers.is_empty()
            || !self.fibers.len().is_multiple_of(b.fibers_per_unit)
        {
            return Err(TestbedError::invalid(
                "fiber",
                self.fibers.len(),
                format!(
                    "need a non-zero multiple of bundle.fibers_per_unit = {}",
                    b.fibers_per_unit
                ),
            ));
        }
        for (i, f) in self.fibers.iter().enumerate() {
            for (k, v) in f.upper.iter().chain(f.lower.iter()).enumerate() {
                crate::error::finite(&format!("fiber[{i}] coordinate {k}"), *v)?;
            }
        }
        let a = &self.arm;
        positive("arm.lever_arm", a.lever_arm)?;
        positive("arm.load_distance", a.load_distance)?;
        positive("arm.load_plate_radius", a.load_plate_radius)?;
        positive("arm.load_density", a.load_density)?;
        for (name, v) in [
            ("arm.theta0_deg", a.theta0_deg),
            ("arm.initial_angle_deg", a.initial_angle_deg),
        ] {
            if !(v.is_finite() && v.abs() < 90.0) {
                return Err(TestbedError::invalid(name, v, "must lie in (-90, 90) deg"));
            }
        }
        let n = self.yoke.locked_axis;
        let norm = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        if norm.is_nan() || (norm - 1.0).abs() >= 1e-6 {
            return Err(TestbedError::invalid(
                "yoke.locked_axis",
                format!("{n:?}"),
                "must be a unit vector",
            ));
        }
        Ok(())
    }

    /// Number of fibers.
    pub fn fiber_count(&self) -> usize {
        self.fibers.len()
    }

    /// Motor unit of fiber `i` (fibers are numbered unit by unit).
    pub fn unit_of(&self, i: usize) -> usize {
        i / self.bundle.fibers_per_unit
    }

    /// Muscle stroke x = R (sin theta - sin theta_0) at elbow angle `theta` (rad), m (Eq 3.2).
    pub fn stroke(&self, theta: f64) -> f64 {
        self.arm.lever_arm * (theta.sin() - self.arm.theta0_deg.to_radians().sin())
    }

    /// Bundle strain x / l0 at elbow angle `theta` (rad).
    pub fn strain(&self, theta: f64) -> f64 {
        self.stroke(theta) / self.bundle.active_length
    }

    /// The load's part of the static bundle tension, F = m g L / R, N (the thesis's 578 N at
    /// 4.54 kg, 1157 N at 9.07 kg); the arm's own moment adds to it
    /// (`ReducedArm::holding_tension`).
    pub fn static_tension(&self, mass: f64, gravity: f64) -> f64 {
        mass * gravity * self.arm.load_distance / self.arm.lever_arm
    }
}
