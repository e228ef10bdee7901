//! Procedural triangle meshes: box, cylinder, sphere, capsule, and tubes along a
//! polyline with parallel-transport frames. All geometry is emitted in world space
//! into one reusable vertex/index list per frame.

use glam::{Quat, Vec3};

use crate::scene::{Pose, Shape, Srgb};

/// One vertex as the GPU reads it: position, normal, linear RGB colour and a material
/// flag in `colour[3]` (0 plain, 2 the floor: the renderer draws it last, with its own
/// checkered shader).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    /// World position (m).
    pub position: [f32; 3],
    /// Unit normal.
    pub normal: [f32; 3],
    /// Linear RGB and material flag.
    pub colour: [f32; 4],
}

/// Segments around a circle for cylinders, capsules and spheres (the most: see
/// [`LevelOfDetail`]).
pub const ROUND_SEGMENTS: usize = 32;
/// Segments around a fiber tube (the most: see [`LevelOfDetail`]).
pub const TUBE_SEGMENTS: usize = 20;
/// The fewest segments the level of detail leaves round a circle.
pub const MIN_SEGMENTS: usize = 8;
/// The silhouette error the level of detail allows, pixels: the sagitta
/// r (1 - cos(pi / n)) by which an n-gon's sides fall inside a circle of r pixels.
pub const MAX_SAGITTA_PX: f32 = 0.25;

/// Level of detail: the view a mesh is built for, so that round shapes get as many
/// segments as their size on screen needs (a fiber 3 px in radius needs 8, not 20)
/// and no more triangles than pixels can show. Without one every circle gets its full
/// count ([`ROUND_SEGMENTS`], [`TUBE_SEGMENTS`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LevelOfDetail {
    /// Camera position (m, world).
    pub eye: [f32; 3],
    /// Pixels per metre at 1 m from the eye: image height / (2 tan(fov_y / 2)).
    pub px_per_m: f32,
}

impl LevelOfDetail {
    /// Segments for a circle of `radius` (m) whose nearest point is `distance` (m) from
    /// the eye: the fewest n whose sagitta r_px (1 - cos(pi / n)) is at most
    /// [`MAX_SAGITTA_PX`], within [`MIN_SEGMENTS`]..=`most`.
    pub fn segments(&self, radius: f32, distance: f32, most: usize) -> usize {
        let r_px = radius * self.px_per_m / distance.max(1e-3);
        if !(r_px.is_finite() && r_px > MAX_SAGITTA_PX) {
            return MIN_SEGMENTS.min(most);
        }
        let half_angle = (1.0 - MAX_SAGITTA_PX / r_px).acos();
        let n = (std::f32::consts::PI / half_angle).ceil();
        (n as usize).clamp(MIN_SEGMENTS.min(most), most)
    }
}

/// Converts an sRGB channel to linear light.
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// A growing list of triangles; `clear` keeps the allocation for the next frame.
#[derive(Debug, Default)]
pub struct MeshBuilder {
    /// Vertices.
    pub vertices: Vec<Vertex>,
    /// Triangle list indices into `vertices`.
    pub indices: Vec<u32>,
    /// The view the next shapes are built for (`None`: full detail).
    pub lod: Option<LevelOfDetail>,
}

/// A ring of a surface of revolution: radius and height along the axis, and the
/// profile normal (radial, axial) components.
#[derive(Clone, Copy)]
struct Ring {
    r: f32,
    z: f32,
    nr: f32,
    nz: f32,
}

impl MeshBuilder {
    /// Empties the lists, keeping their capacity.
    pub fn clear(&mut self) {
        self.vertices.clear();
        self.indices.clear();
    }

    fn colour(c: Srgb, flag: f32) -> [f32; 4] {
        [
            srgb_to_linear(c[0]),
            srgb_to_linear(c[1]),
            srgb_to_linear(c[2]),
            flag,
        ]
    }

    fn push(&mut self, p: Vec3, n: Vec3, colour: [f32; 4]) -> u32 {
        let i = self.vertices.len() as u32;
        self.vertices.push(Vertex {
            position: p.to_array(),
            normal: n.to_array(),
            colour,
        });
        i
    }

    /// Adds a body's shape at its pose.
    pub fn add_shape(&mut self, shape: &Shape, pose: &Pose, colour: Srgb) {
        let c = Self::colour(colour, 0.0);
        let q = pose.quat();
        let t = Vec3::from(pose.translation);
        match *shape {
            Shape::Box { half_extents } => self.add_box(Vec3::from(half_extents), q, t, c),
            Shape::Cylinder {
                radius,
                half_height,
            } => {
                let rings = [
                    Ring {
                        r: 0.0,
                        z: -half_height,
                        nr: 0.0,
                        nz: -1.0,
                    },
                    Ring {
                        r: radius,
                        z: -half_height,
                        nr: 0.0,
                        nz: -1.0,
                    },
                    Ring {
                        r: radius,
                        z: -half_height,
                        nr: 1.0,
                        nz: 0.0,
                    },
                    Ring {
                        r: radius,
                        z: half_height,
                        nr: 1.0,
                        nz: 0.0,
                    },
                    Ring {
                        r: radius,
                        z: half_height,
                        nr: 0.0,
                        nz: 1.0,
                    },
                    Ring {
                        r: 0.0,
                        z: half_height,
                        nr: 0.0,
                        nz: 1.0,
                    },
                ];
                // connect 0-1 (bottom cap), 2-3 (side), 4-5 (top cap)
                self.add_lathe(&rings, &[true, false, true, false, true], q, t, c);
            }
            Shape::Sphere { radius } => {
                let rings = sphere_rings(radius, 0.0, 0.0, 16);
                let connect = vec![true; rings.len() - 1];
                self.add_lathe(&rings, &connect, q, t, c);
            }
            Shape::Capsule {
                radius,
                half_height,
            } => {
                let rings = sphere_rings(radius, -half_height, half_height, 8);
                let connect = vec![true; rings.len() - 1];
                self.add_lathe(&rings, &connect, q, t, c);
            }
        }
    }

    /// Adds the floor: a thin slab whose top face is checkered by the shader.
    pub fn add_floor(&mut self, height: f32, half_size: f32, colour: Srgb) {
        let c = Self::colour(colour, 2.0);
        let h = 0.01;
        self.add_box(
            Vec3::new(half_size, half_size, h),
            Quat::IDENTITY,
            Vec3::new(0.0, 0.0, height - h),
            c,
        );
    }

    fn add_box(&mut self, he: Vec3, q: Quat, t: Vec3, c: [f32; 4]) {
        // each face: normal axis, and two tangent axes (u, v) with u x v = n
        let faces = [
            (Vec3::X, Vec3::Y, Vec3::Z),
            (-Vec3::X, Vec3::Z, Vec3::Y),
            (Vec3::Y, Vec3::Z, Vec3::X),
            (-Vec3::Y, Vec3::X, Vec3::Z),
            (Vec3::Z, Vec3::X, Vec3::Y),
            (-Vec3::Z, Vec3::Y, Vec3::X),
        ];
        for (n, u, v) in faces {
            let base = self.vertices.len() as u32;
            let nw = q * n;
            for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                let p = (n + u * su + v * sv) * he;
                self.push(q * p + t, nw, c);
            }
            self.indices
                .extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
        }
    }

    /// Surface of revolution about local z; `connect[i]` joins ring i to ring i+1.
    /// Segments for a circle of `radius` (m) whose nearest point is `distance` (m) from
    /// the eye, at most `most`.
    fn segments(&self, radius: f32, distance: f32, most: usize) -> usize {
        self.lod
            .map_or(most, |lod| lod.segments(radius, distance, most))
    }

    /// Distance from the eye to `p` (m; 1 without a view).
    fn distance(&self, p: Vec3) -> f32 {
        self.lod
            .map_or(1.0, |lod| (p - Vec3::from(lod.eye)).length())
    }

    fn add_lathe(&mut self, rings: &[Ring], connect: &[bool], q: Quat, t: Vec3, c: [f32; 4]) {
        // the largest ring and the shape's bound from its centre decide the detail
        let radius = rings.iter().map(|r| r.r).fold(0.0, f32::max);
        let bound = rings
            .iter()
            .map(|r| (r.r * r.r + r.z * r.z).sqrt())
            .fold(0.0, f32::max);
        let n = self.segments(radius, self.distance(t) - bound, ROUND_SEGMENTS);
        let base = self.vertices.len() as u32;
        for ring in rings {
            for k in 0..=n {
                let a = k as f32 / n as f32 * std::f32::consts::TAU;
                let (s, co) = a.sin_cos();
                let p = Vec3::new(ring.r * co, ring.r * s, ring.z);
                let nn = Vec3::new(ring.nr * co, ring.nr * s, ring.nz).normalize_or(Vec3::Z);
                self.push(q * p + t, q * nn, c);
            }
        }
        let stride = (n + 1) as u32;
        for (i, join) in connect.iter().enumerate() {
            if !*join {
                continue;
            }
            let r0 = base + i as u32 * stride;
            let r1 = r0 + stride;
            for k in 0..n as u32 {
                // counter-clockwise seen from outside (z grows from ring i to i+1,
                // angle grows counter-clockwise seen from +z)
                self.indices.extend_from_slice(&[
                    r0 + k,
                    r0 + k + 1,
                    r1 + k + 1,
                    r0 + k,
                    r1 + k + 1,
                    r1 + k,
                ]);
            }
        }
    }

    /// Adds a tube of radius `radius(i)` along `points`, closed with flat end caps.
    /// Frames are parallel-transported along the line so the surface does not twist.
    pub fn add_tube(&mut self, points: &[[f32; 3]], radius: impl Fn(usize) -> f32, colour: Srgb) {
        let c = Self::colour(colour, 0.0);
        let m = points.len();
        if m < 2 {
            return;
        }
        let p: Vec<Vec3> = points.iter().map(|&x| Vec3::from(x)).collect();
        let tangent = |i: usize| -> Vec3 {
            let d = if i == 0 {
                p[1] - p[0]
            } else if i == m - 1 {
                p[m - 1] - p[m - 2]
            } else {
                p[i + 1] - p[i - 1]
            };
            d.normalize_or(Vec3::Z)
        };
        let t0 = tangent(0);
        let mut normal = t0.any_orthonormal_vector();
        // the detail of the tube's thickest ring at its point nearest the eye
        let (r_max, nearest) = (0..m).fold((0.0f32, f32::INFINITY), |(r, d), i| {
            let ri = radius(i);
            (r.max(ri), d.min(self.distance(p[i]) - ri))
        });
        let n = self.segments(r_max, nearest, TUBE_SEGMENTS);
        let stride = (n + 1) as u32;
        let base = self.vertices.len() as u32;
        let mut t_prev = t0;
        for (i, &pi) in p.iter().enumerate() {
            let ti = tangent(i);
            // parallel transport: rotate the previous normal by the rotation taking the
            // previous tangent to this one
            normal = (Quat::from_rotation_arc(t_prev, ti) * normal).normalize();
            normal = (normal - ti * normal.dot(ti)).normalize_or(ti.any_orthonormal_vector());
            t_prev = ti;
            let binormal = ti.cross(normal);
            let r = radius(i);
            for k in 0..=n {
                let a = k as f32 / n as f32 * std::f32::consts::TAU;
                let (s, co) = a.sin_cos();
                let dir = normal * co + binormal * s;
                self.push(pi + dir * r, dir, c);
            }
        }
        for i in 0..(m - 1) as u32 {
            let r0 = base + i * stride;
            let r1 = r0 + stride;
            for k in 0..n as u32 {
                self.indices.extend_from_slice(&[
                    r0 + k,
                    r0 + k + 1,
                    r1 + k + 1,
                    r0 + k,
                    r1 + k + 1,
                    r1 + k,
                ]);
            }
        }
        // end caps as fans
        for (i, sign) in [(0usize, -1.0f32), (m - 1, 1.0)] {
            let ti = tangent(i) * sign;
            let ring = base + i as u32 * stride;
            let centre = self.push(p[i], ti, c);
            let first = self.vertices.len() as u32;
            for k in 0..=n as u32 {
                let v = self.vertices[(ring + k) as usize];
                self.push(Vec3::from(v.position), ti, c);
            }
            for k in 0..n as u32 {
                if sign > 0.0 {
                    self.indices
                        .extend_from_slice(&[centre, first + k, first + k + 1]);
                } else {
                    self.indices
                        .extend_from_slice(&[centre, first + k + 1, first + k]);
                }
            }
        }
    }
}

/// Rings of a sphere of `radius` (lat_steps per hemisphere), its lower hemisphere
/// centred at `z_low`, the upper one at `z_high` (a capsule when they differ).
fn sphere_rings(radius: f32, z_low: f32, z_high: f32, lat_steps: usize) -> Vec<Ring> {
    let mut rings = Vec::with_capacity(2 * lat_steps + 2);
    for j in 0..=lat_steps {
        // from the south pole (-pi/2) up to the equator
        let phi = -std::f32::consts::FRAC_PI_2
            + j as f32 / lat_steps as f32 * std::f32::consts::FRAC_PI_2;
        let (s, c) = phi.sin_cos();
        rings.push(Ring {
            r: radius * c,
            z: z_low + radius * s,
            nr: c,
            nz: s,
        });
    }
    for j in 0..=lat_steps {
        let phi = j as f32 / lat_steps as f32 * std::f32::consts::FRAC_PI_2;
        let (s, c) = phi.sin_cos();
        rings.push(Ring {
            r: radius * c,
            z: z_high + radius * s,
            nr: c,
            nz: s,
        });
    }
    rings
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Signed volume by the divergence theorem: positive when triangles wind
    /// counter-clockwise seen from outside.
    fn volume(m: &MeshBuilder) -> f32 {
        m.indices
            .chunks(3)
            .map(|t| {
                let a = Vec3::from(m.vertices[t[0] as usize].position);
                let b = Vec3::from(m.vertices[t[1] as usize].position);
                let c = Vec3::from(m.vertices[t[2] as usize].position);
                a.dot(b.cross(c)) / 6.0
            })
            .sum()
    }

    fn shape_volume(shape: Shape) -> f32 {
        let mut m = MeshBuilder::default();
        m.add_shape(
            &shape,
            &Pose::from_axis_angle([0.3, -0.2, 0.1], [1.0, 2.0, 0.5], 0.7),
            [0.5; 3],
        );
        assert!(m.indices.iter().all(|&i| (i as usize) < m.vertices.len()));
        volume(&m)
    }

    #[test]
    fn closed_meshes_have_their_volume_and_face_outward() {
        use std::f32::consts::PI;
        let v = shape_volume(Shape::Box {
            half_extents: [0.1, 0.2, 0.3],
        });
        assert!((v - 0.048).abs() < 1e-5, "box {v}");
        // polygonal cross-sections: 32 segments lose (1 - sin(2pi/32)/(2pi/32)) = 0.64 %
        let poly = (ROUND_SEGMENTS as f32 / (2.0 * PI)) * (2.0 * PI / ROUND_SEGMENTS as f32).sin();
        let v = shape_volume(Shape::Cylinder {
            radius: 0.05,
            half_height: 0.1,
        });
        let exact = PI * 0.05f32.powi(2) * 0.2 * poly;
        assert!((v / exact - 1.0).abs() < 1e-3, "cylinder {v} vs {exact}");
        let v = shape_volume(Shape::Sphere { radius: 0.1 });
        let exact = 4.0 / 3.0 * PI * 1e-3;
        assert!(
            v > 0.0 && (v / exact - 1.0).abs() < 0.02,
            "sphere {v} vs {exact}"
        );
        let v = shape_volume(Shape::Capsule {
            radius: 0.05,
            half_height: 0.1,
        });
        let exact = PI * 0.0025 * 0.2 + 4.0 / 3.0 * PI * 0.05f32.powi(3);
        assert!(
            v > 0.0 && (v / exact - 1.0).abs() < 0.02,
            "capsule {v} vs {exact}"
        );
    }

    #[test]
    fn tube_follows_a_bent_polyline_at_its_radius() {
        // quarter circle of radius 0.1 in the xz plane
        let pts: Vec<[f32; 3]> = (0..=40)
            .map(|i| {
                let a = i as f32 / 40.0 * std::f32::consts::FRAC_PI_2;
                [0.1 * a.cos(), 0.0, 0.1 * a.sin()]
            })
            .collect();
        let mut m = MeshBuilder::default();
        m.add_tube(&pts, |_| 0.01, [1.0, 0.0, 0.0]);
        // every ring vertex lies at the tube radius from its centre-line point
        let stride = TUBE_SEGMENTS + 1;
        for (i, p) in pts.iter().enumerate() {
            for k in 0..stride {
                let v = Vec3::from(m.vertices[i * stride + k].position);
                let d = (v - Vec3::from(*p)).length();
                assert!((d - 0.01).abs() < 1e-5, "ring {i} vertex {k} at {d}");
            }
        }
        // closed tube volume ~ pi r^2 * arc length (Pappus), positive (outward normals)
        let exact = std::f32::consts::PI * 1e-4 * (0.1 * std::f32::consts::FRAC_PI_2);
        let v = volume(&m);
        assert!(
            v > 0.0 && (v / exact - 1.0).abs() < 0.02,
            "tube {v} vs {exact}"
        );
    }

    #[test]
    fn level_of_detail_keeps_the_silhouette_within_its_sagitta() {
        // 720p at a 36 deg field of view: 1108 px per metre at 1 m
        let lod = LevelOfDetail {
            eye: [0.0; 3],
            px_per_m: 720.0 / (2.0 * 18f32.to_radians().tan()),
        };
        for (radius, distance) in [(0.004, 1.5), (0.01, 1.5), (0.03, 1.0), (0.05, 0.5)] {
            let n = lod.segments(radius, distance, 64);
            let r_px = radius * lod.px_per_m / distance;
            let sagitta = |n: usize| r_px * (1.0 - (std::f32::consts::PI / n as f32).cos());
            assert!(
                n == MIN_SEGMENTS || sagitta(n) <= MAX_SAGITTA_PX * 1.0001,
                "{r_px} px radius: {n} segments leave {} px",
                sagitta(n)
            );
            assert!(
                n == MIN_SEGMENTS || sagitta(n - 1) > MAX_SAGITTA_PX,
                "{r_px} px radius: {n} segments, one fewer would do"
            );
        }
        // a fiber 4 mm in radius 1.5 m away (3 px): 8 segments, not 20; 1 cm: 13
        assert_eq!(lod.segments(0.004, 1.5, TUBE_SEGMENTS), 8);
        assert_eq!(lod.segments(0.01, 1.5, TUBE_SEGMENTS), 13);
        // never more than the shape's full count, never fewer than the minimum
        assert_eq!(lod.segments(1.0, 0.1, TUBE_SEGMENTS), TUBE_SEGMENTS);
        assert_eq!(lod.segments(1e-6, 10.0, TUBE_SEGMENTS), MIN_SEGMENTS);
        assert_eq!(lod.segments(0.01, -1.0, TUBE_SEGMENTS), TUBE_SEGMENTS);
        // a tube built for the view has that many sides; without a view, the full count
        let mut m = MeshBuilder::default();
        let line = [[0.0, 1.5, 0.0], [0.0, 1.5, 0.1]];
        m.add_tube(&line, |_| 0.004, [1.0, 1.0, 1.0]);
        let full = m.indices.len();
        m.clear();
        m.lod = Some(lod);
        m.add_tube(&line, |_| 0.004, [1.0, 1.0, 1.0]);
        // per segment: two side triangles and one triangle in each end cap
        assert_eq!(full / 3, 4 * TUBE_SEGMENTS);
        assert_eq!(m.indices.len() / 3, 4 * 8);
    }
}
