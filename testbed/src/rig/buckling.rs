//! Buckled shapes of slack fibers (sec 2.2-2.4, 2.6.1; Fig 2.6): pure geometry.
//!
//! A slack fiber keeps its own length l (a driver output) between attachment points a, b
//! closer than that (chord c = |b - a| < l). Its ends are threaded into the end caps
//! (clamped), so its shape is the first clamped-clamped buckling mode in a plane through
//! the chord: p(u) = a + u (b - a) + n (A / 2) (1 - cos 2 pi u), u in [0, 1], with n the
//! bow direction (perpendicular to the chord). The polyline of N segments sampled at equal
//! u has its amplitude A solved (Newton) so that the polyline's own length equals l; the
//! continuous curve's arc length then agrees with l to well below 0.1 % (tested).
//!
//! The bow direction starts radially outward from the bundle axis and turns about the
//! chord in steps until the fiber clears the other fibers (tubes of the braid radius at
//! their own length), the end caps (the centre line stays outside them) and the rest of the
//! rig (tendon, frame, arm: tube clearance), checked with parry3d distance queries behind
//! an AABB filter. Shapes do not feed back into the physics (the driver models slackness);
//! they are data the renderer draws, evaluated when asked for.

use crate::driver::FiberOutput;
use crate::error::{Result, TestbedError, positive};
use crate::rig::{Chord, Rig, RigPart};
use rapier3d::glamx::DVec3;
use rapier3d::parry::bounding_volume::{Aabb, BoundingVolume};
use rapier3d::parry::query;
use rapier3d::parry::shape::{Segment, Shape};
use rapier3d::prelude::*;

/// Parameters of the shape model.
#[derive(Clone, Debug, PartialEq)]
pub struct BucklingParams {
    /// Polyline segments per fiber.
    pub segments: usize,
    /// Extra clearance kept from other fibers and rig parts, m.
    pub clearance: f64,
    /// Step of the bow-plane search about the chord, deg.
    pub plane_step_deg: f64,
    /// Largest turn of the bow plane away from radial, deg.
    pub max_plane_deg: f64,
}

impl Default for BucklingParams {
    fn default() -> Self {
        Self {
            segments: 32,
            clearance: 0.5e-3,
            plane_step_deg: 15.0,
            max_plane_deg: 90.0,
        }
    }
}

/// Shape of one fiber.
#[derive(Clone, Debug, PartialEq)]
pub struct FiberShape {
    /// Centre line from the upper to the lower attachment point, world, m.
    pub points: Vec<DVec3>,
    /// Own length the shape conserves, m.
    pub own_length: f64,
    /// Bow amplitude A (largest distance from the chord), m; 0 when taut.
    pub amplitude: f64,
    /// Unit bow direction (perpendicular to the chord).
    pub bow_direction: DVec3,
    /// Tube radius (braid radius at the own length), m.
    pub radius: f64,
    /// The fiber is slack (bowed).
    pub slack: bool,
    /// Smallest clearance found to other fibers and the rig, m (negative: interference;
    /// where bounding boxes are already apart, their gap: a lower bound).
    pub min_clearance: f64,
}

/// Length of a polyline, m.
pub fn polyline_length(points: &[DVec3]) -> f64 {
    points.windows(2).map(|w| (w[1] - w[0]).length()).sum()
}

/// Arc length of the continuous first-mode curve of chord `c` and amplitude `a`
/// (composite Simpson, `intervals` even), m.
pub fn mode_arc_length(c: f64, a: f64, intervals: usize) -> f64 {
    let n = intervals.max(2) & !1;
    let f = |u: f64| {
        let dw = a * std::f64::consts::PI * (2.0 * std::f64::consts::PI * u).sin();
        (c * c + dw * dw).sqrt()
    };
    let h = 1.0 / n as f64;
    let mut s = f(0.0) + f(1.0);
    for k in 1..n {
        s += if k % 2 == 1 { 4.0 } else { 2.0 } * f(k as f64 * h);
    }
    s * h / 3.0
}

/// Braid radius of a fiber at own length `l` (McKibben kinematics, Eq 1.8-1.9): with
/// cos alpha = (l / l0) cos alpha0, r = r0 sin alpha / sin alpha0 (r0 for l >= l0).
pub fn braid_radius(l: f64, l0: f64, r0: f64, alpha0: f64) -> f64 {
    let c = (l / l0).min(1.0) * alpha0.cos();
    r0 * (1.0 - c * c).max(0.0).sqrt() / alpha0.sin()
}

fn mode_offset(u: f64) -> f64 {
    0.5 * (1.0 - (2.0 * std::f64::consts::PI * u).cos())
}

/// The first mode sampled at the N + 1 polyline parameters u_k = k / N: the offsets
/// (1 - cos 2 pi u_k) / 2 and their differences, computed once per segment count (the
/// shaper keeps one; the cosines were most of a shape's cost), and the inverse of the
/// polyline's length function for the amplitude's first guess.
///
/// The polyline over chord c with amplitude A has length L = c F(A / c) with
/// F(x) = (1/N) sum_k sqrt(1 + N^2 dg_k^2 x^2): one function of x for every chord. The
/// table holds x at s = sqrt(l / c - 1) on a uniform grid with dx/ds (cubic Hermite
/// interpolation), so the amplitude Newton iteration starts within ~1e-10 of the root and
/// converges in one or two steps instead of five or six.
#[derive(Clone, Debug, PartialEq)]
struct ModeTable {
    /// u_k = k / N.
    u: Vec<f64>,
    offsets: Vec<f64>,
    dg: Vec<f64>,
    /// dg_k^2.
    dg2: Vec<f64>,
    /// x = A / c at s_j = j / INVERSE_PER_UNIT_S, j = 0..=INVERSE_POINTS, and dx/ds there.
    inverse: Vec<(f64, f64)>,
}

/// Grid points of the table's inverse per unit of s = sqrt(l / c - 1).
const INVERSE_PER_UNIT_S: f64 = 64.0;
/// Grid intervals of the inverse: s in [0, 2] (own length up to five chords).
const INVERSE_POINTS: usize = 128;

impl ModeTable {
    fn new(segments: usize) -> Self {
        let ns = segments as f64;
        let offsets: Vec<f64> = (0..=segments).map(|k| mode_offset(k as f64 / ns)).collect();
        let dg: Vec<f64> = offsets.windows(2).map(|w| w[1] - w[0]).collect();
        let dg2 = dg.iter().map(|g| g * g).collect();
        let mut table = Self {
            u: (0..=segments).map(|k| k as f64 / ns).collect(),
            offsets,
            dg,
            dg2,
            inverse: Vec::new(),
        };
        // x(s) by Newton on F(x) = 1 + s^2 from the previous grid point, and
        // dx/ds = 2 s / F'(x) (implicit function)
        let mut x = 0.0;
        let mut inverse = Vec::with_capacity(INVERSE_POINTS + 1);
        for j in 0..=INVERSE_POINTS {
            let s = j as f64 / INVERSE_PER_UNIT_S;
            let y = 1.0 + s * s;
            if j > 0 {
                x = x.max(2.0 / std::f64::consts::PI * s);
                for _ in 0..100 {
                    let (f, df) = table.length_ratio(x);
                    let step = (f - y) / df.max(1e-300);
                    x = (x - step).max(0.0);
                    if step.abs() < 1e-15 * x {
                        break;
                    }
                }
            }
            // F'(0) = 0: at s = 0 the small-amplitude limit of dx/ds
            let slope = if j == 0 {
                table.small_amplitude_slope()
            } else {
                2.0 * s / table.length_ratio(x).1
            };
            inverse.push((x, slope));
        }
        table.inverse = inverse;
        table
    }

    /// F(x) and F'(x) of the polyline's length (type docs).
    fn length_ratio(&self, x: f64) -> (f64, f64) {
        let ns = self.segments() as f64;
        let (mut f, mut df) = (0.0, 0.0);
        for g2 in &self.dg2 {
            let q = ns * ns * g2;
            let r = (1.0 + q * x * x).sqrt();
            f += r;
            df += q * x / r;
        }
        (f / ns, df / ns)
    }

    /// lim_{s->0} dx/ds: F(x) ~ 1 + S x^2 / 2 with S = N sum dg_k^2, so x ~ s sqrt(2 / S)
    /// (the continuous mode has S = pi^2 / 2, x ~ 2 s / pi).
    fn small_amplitude_slope(&self) -> f64 {
        let ns = self.segments() as f64;
        let sum: f64 = ns * self.dg2.iter().sum::<f64>();
        (2.0 / sum).sqrt()
    }

    fn segments(&self) -> usize {
        self.dg.len()
    }

    /// First guess of x = A / c for l / c = `ratio` (> 1): the table's inverse, cubic
    /// Hermite; past its end the small-amplitude estimate.
    fn amplitude_ratio_guess(&self, ratio: f64) -> f64 {
        let s = (ratio - 1.0).max(0.0).sqrt();
        let t = s * INVERSE_PER_UNIT_S;
        let j = t.floor() as usize;
        if j >= INVERSE_POINTS {
            return 2.0 / std::f64::consts::PI * s;
        }
        let (u, h) = (t - j as f64, 1.0 / INVERSE_PER_UNIT_S);
        let ((x0, d0), (x1, d1)) = (self.inverse[j], self.inverse[j + 1]);
        let (u2, u3) = (u * u, u * u * u);
        (2.0 * u3 - 3.0 * u2 + 1.0) * x0
            + (u3 - 2.0 * u2 + u) * h * d0
            + (-2.0 * u3 + 3.0 * u2) * x1
            + (u3 - u2) * h * d1
    }

    /// Amplitude A whose polyline over chord `c` has length `own_length` (0 when c >= l).
    fn amplitude(&self, c: f64, own_length: f64) -> f64 {
        if own_length <= c {
            return 0.0;
        }
        let h = c / self.segments() as f64;
        // Newton on L(A) = sum sqrt(h^2 + A^2 dg^2) = l from the table's guess; L is convex
        // and increasing, so Newton converges monotonically after one step. A step below
        // 1e-8 l leaves an error of order step^2 / c, far below 1e-13 l.
        let mut amp = c * self.amplitude_ratio_guess(own_length / c);
        for _ in 0..60 {
            let (mut l, mut dl) = (0.0, 0.0);
            for g2 in &self.dg2 {
                let s = (h * h + amp * amp * g2).sqrt();
                l += s;
                dl += amp * g2 / s;
            }
            let step = (l - own_length) / dl.max(1e-12);
            amp -= step;
            amp = amp.max(0.0);
            if step.abs() < 1e-8 * own_length {
                break;
            }
        }
        amp
    }

    /// Points a + u_k (b - a) + n A g(u_k), k = 0..=N.
    fn points(&self, a: DVec3, b: DVec3, n: DVec3, amp: f64) -> Vec<DVec3> {
        let chord = b - a;
        self.u
            .iter()
            .zip(&self.offsets)
            .map(|(&u, g)| a + chord * u + n * (amp * g))
            .collect()
    }
}

fn checked_chord(a: DVec3, b: DVec3) -> Result<f64> {
    let c = (b - a).length();
    if c.is_nan() || c <= 1e-9 {
        return Err(TestbedError::invalid(
            "chord",
            c,
            "attachment points coincide",
        ));
    }
    Ok(c)
}

/// Polyline of the first clamped-clamped mode from `a` to `b` bowed along unit `n`
/// (perpendicular to b - a) whose own length is `own_length`; returns the points and A.
/// A chord at least as long as `own_length` gives the straight chord (A = 0).
pub fn bowed_polyline(
    a: DVec3,
    b: DVec3,
    own_length: f64,
    n: DVec3,
    segments: usize,
) -> Result<(Vec<DVec3>, f64)> {
    positive("own_length", own_length)?;
    if segments < 4 {
        return Err(TestbedError::invalid("segments", segments, "must be >= 4"));
    }
    let c = checked_chord(a, b)?;
    let table = ModeTable::new(segments);
    let amp = table.amplitude(c, own_length);
    Ok((table.points(a, b, n, amp), amp))
}

fn rotate_about(v: DVec3, axis: DVec3, angle: f64) -> DVec3 {
    let (s, c) = angle.sin_cos();
    v * c + axis.cross(v) * s + axis * axis.dot(v) * (1.0 - c)
}

fn any_perpendicular(e: DVec3) -> DVec3 {
    let t = if e.x.abs() < 0.9 { DVec3::X } else { DVec3::Y };
    (t - e * e.dot(t)).normalize()
}

/// Distance between segments [p0, p1] and [q0, q1] (closest points, clamped), m.
pub fn segment_distance(p0: DVec3, p1: DVec3, q0: DVec3, q1: DVec3) -> f64 {
    let d1 = p1 - p0;
    let d2 = q1 - q0;
    let r = p0 - q0;
    let a = d1.dot(d1);
    let e = d2.dot(d2);
    let f = d2.dot(r);
    let (s, t);
    if a <= 1e-18 && e <= 1e-18 {
        return r.length();
    }
    if a <= 1e-18 {
        s = 0.0;
        t = (f / e).clamp(0.0, 1.0);
    } else {
        let c = d1.dot(r);
        if e <= 1e-18 {
            t = 0.0;
            s = (-c / a).clamp(0.0, 1.0);
        } else {
            let b = d1.dot(d2);
            let denom = a * e - b * b;
            let mut s0 = if denom > 1e-18 {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mut t0 = (b * s0 + f) / e;
            if t0 < 0.0 {
                t0 = 0.0;
                s0 = (-c / a).clamp(0.0, 1.0);
            } else if t0 > 1.0 {
                t0 = 1.0;
                s0 = ((b - c) / a).clamp(0.0, 1.0);
            }
            s = s0;
            t = t0;
        }
    }
    ((p0 + d1 * s) - (q0 + d2 * t)).length()
}

/// Bounding box of a run of polyline points `first..=last`.
struct ChunkBox {
    lo: DVec3,
    hi: DVec3,
    first: usize,
    last: usize,
}

/// A shaped fiber's bounding box and its chunks' (computed once per shape).
struct FiberBoxes {
    lo: DVec3,
    hi: DVec3,
    chunks: Vec<ChunkBox>,
}

impl FiberBoxes {
    /// The boxes of `points`; the whole box is the union of the chunks' (min and max are
    /// exact, so it is the box of all points).
    fn of(points: &[DVec3]) -> Self {
        Self::from_chunks(points, chunk_boxes(points))
    }

    /// The boxes of a straight chord's points (see [`straight_chunk_boxes`]).
    fn of_straight(points: &[DVec3]) -> Self {
        Self::from_chunks(points, straight_chunk_boxes(points))
    }

    fn from_chunks(points: &[DVec3], chunks: Vec<ChunkBox>) -> Self {
        let (mut lo, mut hi) = (points[0], points[0]);
        for c in &chunks {
            lo = lo.min(c.lo);
            hi = hi.max(c.hi);
        }
        Self { lo, hi, chunks }
    }
}

/// Boxes of chunks of 4 segments along a polyline.
fn chunk_boxes(points: &[DVec3]) -> Vec<ChunkBox> {
    chunk_boxes_by(points, |run| {
        let (mut lo, mut hi) = (run[0], run[0]);
        for q in &run[1..] {
            lo = lo.min(*q);
            hi = hi.max(*q);
        }
        (lo, hi)
    })
}

/// Boxes of chunks of 4 segments along a polyline whose coordinates are monotone in k
/// (the straight chord a + u_k (b - a) + 0: rounding keeps each coordinate monotone in
/// u_k, and the added +0 leaves no -0): each chunk's box is that of its two ends,
/// bit-identical to [`chunk_boxes`].
fn straight_chunk_boxes(points: &[DVec3]) -> Vec<ChunkBox> {
    chunk_boxes_by(points, |run| {
        let (p, q) = (run[0], run[run.len() - 1]);
        (p.min(q), p.max(q))
    })
}

fn chunk_boxes_by(points: &[DVec3], bounds: impl Fn(&[DVec3]) -> (DVec3, DVec3)) -> Vec<ChunkBox> {
    let mut out = Vec::with_capacity(points.len() / 4 + 1);
    let mut first = 0;
    while first + 1 < points.len() {
        let last = (first + 4).min(points.len() - 1);
        let (lo, hi) = bounds(&points[first..=last]);
        out.push(ChunkBox {
            lo,
            hi,
            first,
            last,
        });
        first = last;
    }
    out
}

/// Distance between two axis-aligned boxes (0 when they overlap), m.
fn box_gap(a_lo: DVec3, a_hi: DVec3, b_lo: DVec3, b_hi: DVec3) -> f64 {
    (b_lo - a_hi).max(a_lo - b_hi).max(DVec3::ZERO).length()
}

/// A rig part a fiber must clear (its shape borrowed from the rig's geometry).
struct Obstacle<'a> {
    shape: &'a dyn Shape,
    pose: Pose,
    aabb: Aabb,
    /// An end cap: only the fiber's centre line must stay outside (its ends sit on it).
    is_cap: bool,
}

fn f32v(v: DVec3) -> Vector {
    Vector::new(v.x as Real, v.y as Real, v.z as Real)
}

/// Computes the shapes of all fibers of a rig.
#[derive(Clone, Debug, PartialEq)]
pub struct BundleShaper {
    /// Shape parameters.
    pub params: BucklingParams,
    rest_length: f64,
    rest_radius: f64,
    alpha0: f64,
    table: ModeTable,
}

impl BundleShaper {
    /// A shaper for `rig`'s bundle (dimensions from its sidecar).
    pub fn new(rig: &Rig, params: BucklingParams) -> Result<Self> {
        if params.segments < 4 {
            return Err(TestbedError::invalid(
                "segments",
                params.segments,
                "must be >= 4",
            ));
        }
        crate::error::non_negative("clearance", params.clearance)?;
        positive("plane_step_deg", params.plane_step_deg)?;
        crate::error::non_negative("max_plane_deg", params.max_plane_deg)?;
        let b = &rig.sidecar().bundle;
        Ok(Self {
            rest_length: b.active_length,
            rest_radius: b.rest_radius,
            alpha0: b.rest_braid_angle_deg.to_radians(),
            table: ModeTable::new(params.segments),
            params,
        })
    }

    fn obstacles(rig: &Rig) -> Vec<Obstacle<'_>> {
        rig.geometry()
            .iter()
            .map(|g| {
                let is_cap = g.part == RigPart::UpperCap || g.part == RigPart::LowerCap;
                // the pose from the body: rapier moves colliders only while stepping
                let pose = g.pose(&rig.world.bodies);
                Obstacle {
                    shape: g.shape.as_ref(),
                    pose,
                    // the local box moved with the pose: a little larger than the
                    // shape's tight world box for a turned shape, never smaller
                    aabb: g.shape.compute_local_aabb().transform_by(&pose),
                    is_cap,
                }
            })
            .collect()
    }

    /// Shapes of every fiber from this step's chords and driver outputs (same order).
    pub fn shapes(
        &self,
        rig: &Rig,
        chords: &[Chord],
        outputs: &[FiberOutput],
    ) -> Result<Vec<FiberShape>> {
        if chords.len() != outputs.len() {
            return Err(TestbedError::invalid(
                "outputs",
                outputs.len(),
                format!("need {} fibers", chords.len()),
            ));
        }
        let obstacles = Self::obstacles(rig);
        self.shapes_with(chords, outputs, &obstacles)
    }

    fn shapes_with(
        &self,
        chords: &[Chord],
        outputs: &[FiberOutput],
        obstacles: &[Obstacle<'_>],
    ) -> Result<Vec<FiberShape>> {
        let n = chords.len();
        let mid = |f: fn(&Chord) -> DVec3| {
            chords.iter().map(f).fold(DVec3::ZERO, |s, p| s + p) / n.max(1) as f64
        };
        let (axis_top, axis_bottom) = (mid(|c| c.upper), mid(|c| c.lower));
        let axis_dir = (axis_bottom - axis_top).normalize_or_zero();
        let p = &self.params;
        // taut fibers first: straight tubes at their own length
        let mut shapes: Vec<Option<FiberShape>> = vec![None; n];
        let mut boxes: Vec<Option<FiberBoxes>> = (0..n).map(|_| None).collect();
        for (i, (c, o)) in chords.iter().zip(outputs).enumerate() {
            if !(o.slack && o.own_length > c.length) {
                let radius =
                    braid_radius(c.length, self.rest_length, self.rest_radius, self.alpha0);
                checked_chord(c.upper, c.lower)?;
                let points = self.table.points(c.upper, c.lower, DVec3::ZERO, 0.0);
                boxes[i] = Some(FiberBoxes::of_straight(&points));
                shapes[i] = Some(FiberShape {
                    points,
                    own_length: c.length,
                    amplitude: 0.0,
                    bow_direction: DVec3::ZERO,
                    radius,
                    slack: false,
                    min_clearance: f64::INFINITY,
                });
            }
        }
        for (i, (c, o)) in chords.iter().zip(outputs).enumerate() {
            if shapes[i].is_some() {
                continue;
            }
            // the error's label formatted only for an error (it was a tenth of the cost)
            let own_ok = o.own_length.is_finite() && o.own_length > 0.0;
            if !own_ok {
                crate::error::finite(&format!("fiber[{i}] own length"), o.own_length)?;
            }
            let e = (c.lower - c.upper).normalize();
            let m = (c.upper + c.lower) * 0.5;
            let rel = m - axis_top;
            let radial = rel - axis_dir * axis_dir.dot(rel);
            let radial = radial - e * e.dot(radial);
            let n0 = if radial.length() > 1e-9 {
                radial.normalize()
            } else {
                any_perpendicular(e)
            };
            let radius = braid_radius(
                o.own_length,
                self.rest_length,
                self.rest_radius,
                self.alpha0,
            );
            if !own_ok {
                positive(&format!("fiber[{i}] own length"), o.own_length)?;
            }
            // the amplitude depends on chord and own length only, not on the bow plane
            let amplitude = self
                .table
                .amplitude(checked_chord(c.upper, c.lower)?, o.own_length);
            let steps = (p.max_plane_deg / p.plane_step_deg).floor() as i64;
            let mut best: Option<(FiberShape, FiberBoxes)> = None;
            for k in 0..=(2 * steps) {
                let sign = if k % 2 == 1 { 1.0 } else { -1.0 };
                let turn = sign * ((k + 1) / 2) as f64 * p.plane_step_deg.to_radians();
                // the radial plane first: no turn, no trigonometry
                let dir = if k == 0 {
                    n0
                } else {
                    rotate_about(n0, e, turn)
                };
                let points = self.table.points(c.upper, c.lower, dir, amplitude);
                // the candidate's boxes once: for its clearance and, if kept, for the
                // fibers shaped after it
                let mine = FiberBoxes::of(&points);
                let margin = self.clearance(&points, &mine, radius, &shapes, &boxes, obstacles);
                let candidate = FiberShape {
                    points,
                    own_length: o.own_length,
                    amplitude,
                    bow_direction: dir,
                    radius,
                    slack: true,
                    min_clearance: margin,
                };
                let done = margin >= 0.0;
                if best.as_ref().is_none_or(|b| margin > b.0.min_clearance) {
                    best = Some((candidate, mine));
                }
                if done {
                    break;
                }
            }
            let (shape, mine) = best.expect("at least the radial plane is tried");
            boxes[i] = Some(mine);
            shapes[i] = Some(shape);
        }
        Ok(shapes
            .into_iter()
            .map(|s| s.expect("every fiber shaped"))
            .collect())
    }

    /// Smallest clearance margin (m) of a candidate centre line against the fibers shaped
    /// so far and the rig's parts; >= 0 means clear.
    fn clearance(
        &self,
        points: &[DVec3],
        mine: &FiberBoxes,
        radius: f64,
        others: &[Option<FiberShape>],
        other_boxes: &[Option<FiberBoxes>],
        obstacles: &[Obstacle<'_>],
    ) -> f64 {
        let p = &self.params;
        let mut margin = f64::INFINITY;
        let (lo, hi) = (mine.lo, mine.hi);
        for (other, theirs) in others.iter().zip(other_boxes) {
            let (Some(other), Some(theirs)) = (other, theirs) else {
                continue;
            };
            let need = radius + other.radius + p.clearance;
            // whole fibers apart by at least `need`: their gap is the clearance's lower bound
            let gap = box_gap(lo, hi, theirs.lo, theirs.hi);
            if gap >= need {
                margin = margin.min(gap - need);
                continue;
            }
            for a in &mine.chunks {
                for b in &theirs.chunks {
                    // cheap reject: chunk bounding boxes apart by at least `need`
                    let gap = box_gap(a.lo, a.hi, b.lo, b.hi);
                    if gap >= need {
                        margin = margin.min(gap - need);
                        continue;
                    }
                    for s in points[a.first..=a.last].windows(2) {
                        for t in other.points[b.first..=b.last].windows(2) {
                            margin = margin.min(segment_distance(s[0], s[1], t[0], t[1]) - need);
                        }
                    }
                }
            }
        }
        let fiber_aabb = Aabb::new(f32v(lo), f32v(hi)).loosened((radius + p.clearance) as Real);
        let last = points.len() - 1;
        for obstacle in obstacles {
            if !obstacle.aabb.intersects(&fiber_aabb) {
                continue;
            }
            // parry reports 0 for touching and for penetrating shapes alike, so the centre
            // line must stay a hair (1 um) off the caps
            let need = if obstacle.is_cap {
                1e-6
            } else {
                radius + p.clearance
            };
            for chunk in &mine.chunks {
                // a chunk's box holds its segments' boxes (rounding to f32 and loosening
                // are monotone): a chunk clear of the obstacle's box skips its segments
                // (a cap's box meets the fiber's at both ends, where few segments are)
                let chunk_box = Aabb::new(f32v(chunk.lo), f32v(chunk.hi)).loosened(need as Real);
                if !obstacle.aabb.intersects(&chunk_box) {
                    continue;
                }
                for k in chunk.first..chunk.last {
                    // the first and last segments meet the end caps they are threaded into
                    if obstacle.is_cap && (k == 0 || k + 1 == last) {
                        continue;
                    }
                    let s = [points[k], points[k + 1]];
                    let seg_box = Aabb::new(f32v(s[0].min(s[1])), f32v(s[0].max(s[1])))
                        .loosened(need as Real);
                    if !obstacle.aabb.intersects(&seg_box) {
                        continue;
                    }
                    let seg = Segment::new(f32v(s[0]), f32v(s[1]));
                    let d = query::distance(
                        &Pose::IDENTITY,
                        &seg as &dyn Shape,
                        &obstacle.pose,
                        obstacle.shape,
                    )
                    .map(|d| d.distance as f64)
                    .unwrap_or(0.0);
                    margin = margin.min(d - need);
                }
            }
        }
        margin
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_distance_matches_known_cases() {
        let d = segment_distance(
            DVec3::ZERO,
            DVec3::X,
            DVec3::new(0.5, 1.0, 0.0),
            DVec3::new(0.5, 1.0, 1.0),
        );
        assert!((d - 1.0).abs() < 1e-12);
        let d = segment_distance(
            DVec3::ZERO,
            DVec3::X,
            DVec3::new(2.0, 0.0, 0.0),
            DVec3::new(3.0, 0.0, 0.0),
        );
        assert!((d - 1.0).abs() < 1e-12);
        let d = segment_distance(
            DVec3::new(-1.0, 0.0, 0.0),
            DVec3::X,
            DVec3::new(0.0, -1.0, 0.5),
            DVec3::new(0.0, 1.0, 0.5),
        );
        assert!((d - 0.5).abs() < 1e-12);
    }

    /// The table's first guess lands close to the root and the Newton polish stops early
    /// only where the remaining error is far below 1e-13 of the own length.
    #[test]
    fn amplitude_makes_the_polyline_as_long_as_the_fiber() {
        let t = ModeTable::new(32);
        let c = 0.15;
        for k in 0..400 {
            let l = c * (1.0 + 1e-6 + 4.5 * (k as f64 / 400.0).powi(2));
            let amp = t.amplitude(c, l);
            let pts = t.points(DVec3::ZERO, DVec3::new(0.0, 0.0, -c), DVec3::X, amp);
            let err = (polyline_length(&pts) / l - 1.0).abs();
            assert!(
                err < 1e-13,
                "l / c = {}: relative length error {err:e}",
                l / c
            );
            let guess = c * t.amplitude_ratio_guess(l / c);
            if l / c < 5.0 {
                assert!((guess / amp - 1.0).abs() < 1e-6, "guess {guess} vs {amp}");
            }
        }
    }

    /// The straight chord's chunk boxes from its chunks' ends are the boxes of all their
    /// points, to the bit (signs of zero included), for chords in every direction.
    #[test]
    fn straight_chunk_boxes_match_the_boxes_of_all_points() {
        let t = ModeTable::new(32);
        let bits = |v: DVec3| [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()];
        for k in 0..500 {
            let x = k as f64 * 0.7;
            let a = DVec3::new((x * 1.3).sin(), (x * 0.9).cos(), -0.0) * 0.2;
            let mut b = a + DVec3::new((x * 2.1).cos(), (x * 1.7).sin(), (x * 0.3).sin()) * 0.15;
            if k % 3 == 0 {
                b.x = a.x; // a coordinate constant along the chord
            }
            let points = t.points(a, b, DVec3::ZERO, 0.0);
            let (all, ends) = (chunk_boxes(&points), straight_chunk_boxes(&points));
            assert_eq!(all.len(), ends.len());
            for (p, q) in all.iter().zip(&ends) {
                assert_eq!((p.first, p.last), (q.first, q.last));
                assert_eq!(bits(p.lo), bits(q.lo), "chord {k}");
                assert_eq!(bits(p.hi), bits(q.hi), "chord {k}");
            }
        }
    }

    #[test]
    fn braid_radius_grows_as_the_fiber_shortens() {
        let (l0, r0, a0) = (0.1778, 0.00635, 29.7f64.to_radians());
        assert!((braid_radius(l0, l0, r0, a0) - r0).abs() < 1e-15);
        assert!((braid_radius(1.2 * l0, l0, r0, a0) - r0).abs() < 1e-15);
        let r = braid_radius(0.854 * l0, l0, r0, a0);
        // cos a = 0.854 cos 29.7 deg -> a = 42.1 deg, r = 6.35 sin 42.1 / sin 29.7 = 8.6 mm
        assert!((r - 8.6e-3).abs() < 0.05e-3, "{r}");
    }
}
