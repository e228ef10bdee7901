//! The rig's geometry ([`RigShape`]): every collider shape the URDF gave, on the body that
//! carries it, kept apart from the rapier world.
//!
//! The links never touch in the thesis rig, so by default (`RigOptions::collide` false)
//! the colliders leave rapier's collider set once the rig is built: a disabled collider
//! still cost the step its pose update, its broad-phase proxy and its narrow-phase graph
//! node (2.4 k of 44.6 k instructions per step, callgrind, 18 Dec 2026). The shapes stay
//! here for what needs geometry: the buckled fibers' obstacles (`rig/buckling.rs`) and the
//! renderer's scene (`view/rig_scene.rs`). The URDF loader gives colliders density 0 and a
//! disabled collider adds no mass in rapier, so each body's mass properties are set
//! explicitly to what they were with its colliders attached (kg, m, kg m^2): the step
//! moves exactly the same bodies.

use super::bodies::Rig;
use super::fold::RigPart;
use super::shape::RigShape;
use rapier3d::prelude::*;

impl Rig {
    /// The rig's shapes (the URDF's collision elements), whether or not their colliders
    /// are in the rapier world (`RigOptions::collide`).
    pub fn geometry(&self) -> &[RigShape] {
        &self.geometry
    }

    /// Adds a shape to the rig's geometry (an obstacle the buckled fibers must clear; not
    /// a collider of the rapier world).
    pub fn add_geometry(&mut self, shape: RigShape) {
        self.geometry.push(shape);
    }

    /// Copies every attached collider into the rig's geometry; unless `keep_colliders`,
    /// removes them from the world and sets each body's mass properties to what they
    /// were with its colliders (module docs).
    pub(super) fn take_geometry(&mut self, keep_colliders: bool) {
        let w = &mut self.world;
        let mut handles = Vec::new();
        for (h, c) in w.colliders.iter() {
            if let (Some(body), Some(local)) = (c.parent(), c.position_wrt_parent()) {
                self.geometry.push(RigShape {
                    body,
                    part: RigPart::from_code(c.user_data),
                    local: *local,
                    shape: c.shared_shape().clone(),
                });
                handles.push(h);
            }
        }
        if keep_colliders {
            return;
        }
        // what the colliders gave each body: rapier counts the enabled ones (the loader's
        // have density 0, so this is zero unless a collider blueprint gave them mass)
        let mut given: Vec<(RigidBodyHandle, MassProperties)> = Vec::new();
        for &h in &handles {
            let c = &w.colliders[h];
            if let (true, Some(body), Some(local)) =
                (c.is_enabled(), c.parent(), c.position_wrt_parent())
            {
                let m = c.mass_properties().transform_by(local);
                match given.iter_mut().find(|(b, _)| *b == body) {
                    Some((_, sum)) => *sum += m,
                    None => given.push((body, m)),
                }
            }
        }
        let totals: Vec<(RigidBodyHandle, MassProperties)> = given
            .iter()
            .filter(|(_, m)| m.mass() > 0.0)
            .map(|&(b, m)| (b, w.bodies[b].mass_properties().local_mprops, m))
            .map(|(b, total, m)| {
                if b == self.bodies.load {
                    self.load.base += m;
                }
                (b, total)
            })
            .collect();
        for h in handles {
            w.colliders
                .remove(h, &mut w.islands, &mut w.bodies, &mut w.soft_bodies, false);
        }
        // set explicitly what the body had with its colliders; the other bodies' additional
        // mass properties already are all they had
        for (h, total) in totals {
            w.bodies[h].set_additional_mass_properties(total, false);
        }
        for (_, b) in w.bodies.iter_mut() {
            b.recompute_mass_properties_from_colliders(&w.colliders);
        }
    }
}
