//! Perspective camera with the presets the thesis's figures use: the side view of the
//! arm rig (Fig 2.11), a close-up on the fiber bundle (Fig 2.6) and an orbit.

use glam::{Mat4, Vec3, Vec4};

use crate::demo::RIG;
use crate::error::{Result, finite, invalid, positive};

/// A perspective camera looking from `eye` at `target`, z up by default.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Camera position (m).
    pub eye: [f32; 3],
    /// Point looked at (m).
    pub target: [f32; 3],
    /// Up direction.
    pub up: [f32; 3],
    /// Vertical field of view (rad).
    pub fov_y: f32,
    /// Near clipping distance (m).
    pub near: f32,
    /// Far clipping distance (m).
    pub far: f32,
}

impl Camera {
    /// Side view of the whole rig looking along +y, the arm swinging in the image plane
    /// (as in Fig 2.11: frame, bundle, arm, load).
    pub fn side_view() -> Camera {
        let target = [0.16, 0.0, -0.07];
        Camera {
            eye: [target[0], -1.55, target[2] + 0.12],
            target,
            up: [0.0, 0.0, 1.0],
            fov_y: 36f32.to_radians(),
            near: 0.05,
            far: 10.0,
        }
    }

    /// Close-up on the six-fiber bundle between its end caps (as in Fig 2.6), slightly
    /// from above and to the side so slack fibers bowing out are visible.
    pub fn bundle_close_up() -> Camera {
        let c = RIG.bundle_centre();
        Camera {
            eye: [c[0] + 0.22, c[1] - 0.42, c[2] + 0.08],
            target: c,
            up: [0.0, 0.0, 1.0],
            fov_y: 34f32.to_radians(),
            near: 0.02,
            far: 10.0,
        }
    }

    /// Orbit around the rig: `azimuth` (rad) 0 is the side view direction, turning
    /// counter-clockwise seen from above.
    pub fn orbit(azimuth: f32) -> Camera {
        let side = Camera::side_view();
        let t = Vec3::from(side.target);
        let off = Vec3::from(side.eye) - t;
        let r = (off.x * off.x + off.y * off.y).sqrt();
        // the side view looks from -y; azimuth turns the eye about z through the target
        let a = -std::f32::consts::FRAC_PI_2 + azimuth;
        Camera {
            eye: [t.x + r * a.cos(), t.y + r * a.sin(), t.z + off.z + 0.25],
            ..side
        }
    }

    /// Checks the camera's numbers.
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [
            ("camera.eye", self.eye),
            ("camera.target", self.target),
            ("camera.up", self.up),
        ] {
            for (k, x) in v.iter().enumerate() {
                finite(&format!("{name}[{k}]"), *x)?;
            }
        }
        positive("camera.near", self.near)?;
        if self.far.is_nan() || self.far <= self.near {
            return Err(invalid(
                "camera.far",
                format!("must exceed near {}, got {}", self.near, self.far),
            ));
        }
        if !(self.fov_y > 0.0 && self.fov_y < std::f32::consts::PI) {
            return Err(invalid(
                "camera.fov_y",
                format!("must be in (0, pi) rad, got {}", self.fov_y),
            ));
        }
        let d = Vec3::from(self.target) - Vec3::from(self.eye);
        if d.length() < 1e-6
            || d.normalize()
                .cross(Vec3::from(self.up).normalize_or_zero())
                .length()
                < 1e-4
        {
            return Err(invalid(
                "camera.up",
                "must not be parallel to the view direction (or eye == target)",
            ));
        }
        Ok(())
    }

    /// The view-projection matrix for an image of the given aspect ratio (width/height),
    /// wgpu clip space (depth 0..1).
    pub fn view_proj(&self, aspect: f32) -> Mat4 {
        let view = Mat4::look_at_rh(self.eye.into(), self.target.into(), self.up.into());
        let proj = Mat4::perspective_rh(self.fov_y, aspect, self.near, self.far);
        proj * view
    }

    /// Pixel coordinates (x right, y down, pixel centres at +0.5) where the world point
    /// `p` appears in a `width` x `height` image, or `None` when it is behind the camera
    /// or outside the image.
    pub fn project(&self, p: [f32; 3], width: u32, height: u32) -> Option<[f32; 2]> {
        let clip = self.view_proj(width as f32 / height as f32) * Vec4::new(p[0], p[1], p[2], 1.0);
        if clip.w <= 0.0 {
            return None;
        }
        let ndc = clip.truncate() / clip.w;
        if ndc.x.abs() > 1.0 || ndc.y.abs() > 1.0 || !(0.0..=1.0).contains(&ndc.z) {
            return None;
        }
        Some([
            (ndc.x + 1.0) * 0.5 * width as f32,
            (1.0 - ndc.y) * 0.5 * height as f32,
        ])
    }
}
