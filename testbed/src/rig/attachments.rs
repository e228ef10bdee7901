//! The fibers' attachment points: each fiber's chord between the two end caps with its
//! rate, and the fiber tensions applied there.

use super::attachment_cache::AttachmentCache;
use super::bodies::{Rig, d3};
use crate::error::{Result, TestbedError};
use rapier3d::glamx::DVec3;
use rapier3d::prelude::*;

/// Chord of one fiber between its attachment points.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Chord {
    /// Upper attachment point, world, m.
    pub upper: DVec3,
    /// Lower attachment point, world, m.
    pub lower: DVec3,
    /// Chord length, m.
    pub length: f64,
    /// Rate of the chord length, m/s (negative while the bundle contracts).
    pub rate: f64,
}

impl Rig {
    /// Takes the attachment points' cache at the current pose (after building the rig).
    pub(super) fn cache_attachments(&mut self) {
        let upper = &self.world.bodies[self.bodies.upper_cap];
        let lower = &self.world.bodies[self.bodies.lower_cap];
        let (pu, pl) = (*upper.position(), *lower.position());
        self.attachments = AttachmentCache {
            upper_pose: upper.is_fixed().then_some(pu),
            upper_world: self
                .upper_points
                .iter()
                .map(|p| pu.transform_point(*p))
                .collect(),
            lower_rotation: Some(pl.rotation),
            lower_turned: self.lower_points.iter().map(|p| pl.rotation * *p).collect(),
        };
    }

    /// Chord of each fiber (attachment points on the two end caps) with its rate.
    pub fn chords(&self, out: &mut Vec<Chord>) {
        out.clear();
        let upper = &self.world.bodies[self.bodies.upper_cap];
        let lower = &self.world.bodies[self.bodies.lower_cap];
        // the analytic carriage is placed, not moved by rapier: it translates at its rate
        let carriage = self.analytic_carriage_velocity();
        let cache = &self.attachments;
        // a fixed body at the cached pose: the cached points, no velocity
        let upper_still = cache.upper_pose == Some(*upper.position())
            && cache.upper_world.len() == self.upper_points.len();
        let lower_turned = cache.lower_rotation == Some(lower.position().rotation)
            && cache.lower_turned.len() == self.lower_points.len();
        for (i, (pu, pl)) in self.upper_points.iter().zip(&self.lower_points).enumerate() {
            let (a, va) = if upper_still {
                (cache.upper_world[i], DVec3::ZERO)
            } else {
                let a = upper.position().transform_point(*pu);
                (a, d3(upper.velocity_at_point(a)))
            };
            let b = if lower_turned {
                cache.lower_turned[i] + lower.position().translation
            } else {
                lower.position().transform_point(*pl)
            };
            let vb = carriage.unwrap_or_else(|| d3(lower.velocity_at_point(b)));
            let (a, b) = (d3(a), d3(b));
            let d = a - b;
            let length = d.length();
            let rate = if length > 0.0 {
                d.dot(va - vb) / length
            } else {
                0.0
            };
            out.push(Chord {
                upper: a,
                lower: b,
                length,
                rate,
            });
        }
    }

    /// Clears every body's user forces and torques (rapier keeps both between steps).
    pub fn reset_forces(&mut self) {
        for (_, body) in self.world.bodies.iter_mut() {
            body.reset_forces(false);
            body.reset_torques(false);
        }
        if let Some(y) = self.analytic.as_mut() {
            y.fiber_force = Vector::ZERO;
        }
    }

    /// Applies tension `tensions[i]` (N) of fiber `i` at both of its attachment points
    /// along the chord: the lower cap is pulled up towards the upper cap and the upper cap
    /// down. A negative value pushes the caps apart (the post-buckling resistive force of
    /// a slack fiber, if the driver models one). `chords` must come from [`Rig::chords`] of this step.
    pub fn apply_tensions(&mut self, chords: &[Chord], tensions: &[f64]) -> Result<()> {
        if chords.len() != self.fiber_count() || tensions.len() != self.fiber_count() {
            return Err(TestbedError::invalid(
                "tensions",
                tensions.len(),
                format!("need {} fibers", self.fiber_count()),
            ));
        }
        for (i, (c, &t)) in chords.iter().zip(tensions).enumerate() {
            if !t.is_finite() {
                return Err(TestbedError::invalid(
                    format!("fiber[{i}] tension"),
                    t,
                    "must be finite",
                ));
            }
            if c.length <= 0.0 || t == 0.0 {
                continue;
            }
            let dir = (c.upper - c.lower) / c.length;
            let f = dir * t;
            let fv = Vector::new(f.x as Real, f.y as Real, f.z as Real);
            let (pl, pu) = (
                Vector::new(c.lower.x as Real, c.lower.y as Real, c.lower.z as Real),
                Vector::new(c.upper.x as Real, c.upper.y as Real, c.upper.z as Real),
            );
            match self.analytic.as_mut() {
                // the analytic carriage is placed by the rig: its force goes to the elbow
                Some(y) => y.fiber_force += fv,
                None => self.world.bodies[self.bodies.lower_cap].add_force_at_point(fv, pl, false),
            }
            self.world.bodies[self.bodies.upper_cap].add_force_at_point(-fv, pu, false);
        }
        Ok(())
    }
}
