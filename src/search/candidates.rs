//! Candidate contact sets: uniform by area, antipodal-biased, and axis-guided (the
//! paper's symmetry heuristic used as a generator).
//!
//! Every generator takes the random source it is given, so a chunk seeded from the
//! request's seed always yields the same candidates, and writes into a caller-owned
//! fixed-capacity set, so generation does not allocate.

use super::params::{MAX_FINGERS, Strategy};
use crate::force::{Real, Vec3, WrenchAxis};
use crate::object::{PreparedObject, SurfacePoint};
use arrayvec::ArrayVec;
use rand::{Rng, RngExt};
use std::f64::consts::TAU;

/// One candidate: a contact per finger, on the surface, with true normals.
pub type ContactSet = ArrayVec<SurfacePoint, MAX_FINGERS>;

/// How many times the antipodal generator redraws a first point whose ray finds no
/// opposing face inside the friction cone.
const ANTIPODAL_TRIES: usize = 4;

/// What generation needs to know about the object and the load's wrench axis.
#[derive(Clone, Copy, Debug)]
pub struct Geometry {
    /// Unit direction of the wrench axis.
    pub axis_dir: Vec3,
    /// A point of the wrench axis.
    pub axis_point: Vec3,
    /// Two unit vectors completing `axis_dir` to a right-handed frame.
    pub across: [Vec3; 2],
    /// Centre and radius of the object's bounding sphere (of its box).
    pub centre: Vec3,
    pub radius: Real,
    /// Cosine of the half-angle of the real friction cone, `cos(atan(mu))`.
    pub cone_cos: Real,
    /// The stretch of the wrench axis the axis generator draws its pivots from, as
    /// `axis_point + axis_dir * t` for `t` in this range: the object's extent along the
    /// axis; `None` when the axis misses the object's bounding sphere.
    pub axis_span: Option<(Real, Real)>,
    /// Contacts only on what a camera saw (`search.contacts_on = observed` on an object
    /// from a cloud): sampled there, and a set with one elsewhere is refused.
    pub observed_only: bool,
}

impl Geometry {
    /// Builds the generation frame for `object` under the load whose axis is `axis`,
    /// for pads of real friction `mu`.
    pub fn new(object: &PreparedObject, axis: &WrenchAxis, mu: Real) -> Geometry {
        let (lo, hi) = object.aabb();
        let centre = (lo + hi) * 0.5;
        let radius = ((hi - lo) * 0.5).norm().max(Real::MIN_POSITIVE);
        let u = axis.direction;
        let x = least_aligned_axis(&u);
        let a = (x - u * x.dot(&u)).normalize();
        let b = u.cross(&a);
        Geometry {
            axis_dir: u,
            axis_point: axis.point,
            across: [a, b],
            centre,
            radius,
            cone_cos: mu.atan().cos(),
            axis_span: axis_span(object, &axis.point, &u, &centre, radius),
            observed_only: false,
        }
    }
}

/// See [`Geometry::axis_span`]: the object's extent along the axis (its vertices
/// projected onto it), within the bounding sphere's chord. Not the stretch between the
/// axis's first hits from either end: on a hollow object (a mug, whose axis enters the
/// cavity from above and meets only the base) that would keep every pivot in the base.
fn axis_span(
    object: &PreparedObject,
    point: &Vec3,
    dir: &Vec3,
    centre: &Vec3,
    radius: Real,
) -> Option<(Real, Real)> {
    let along = (centre - point).dot(dir);
    let nearest = point + dir * along;
    if radius * radius - (centre - nearest).norm_squared() <= 0.0 {
        return None;
    }
    let (vertices, _) = object.mesh();
    let extent = vertices
        .iter()
        .map(|v| (Vec3::new(v.x, v.y, v.z) - point).dot(dir));
    let (min, max) = extent.fold((Real::INFINITY, Real::NEG_INFINITY), |(a, b), t| {
        (a.min(t), b.max(t))
    });
    (min <= max).then_some((min, max))
}

/// The world axis least aligned with `u` (the deterministic choice of X_B,
/// docs/method.md, "Conventions the paper leaves open").
fn least_aligned_axis(u: &Vec3) -> Vec3 {
    let a = u.abs();
    if a.x <= a.y && a.x <= a.z {
        Vec3::x()
    } else if a.y <= a.z {
        Vec3::y()
    } else {
        Vec3::z()
    }
}

/// Fills `out` with an `n`-contact candidate by `strategy` (not `Mixed`, which the
/// engine resolves per candidate). Returns `false` when the geometry gave no set (a ray
/// missed the object, no opposing face was found, a contact lies on a crease edge);
/// `out` is then to be ignored.
pub fn generate(
    strategy: Strategy,
    object: &PreparedObject,
    geometry: &Geometry,
    n: usize,
    rng: &mut impl Rng,
    out: &mut ContactSet,
) -> bool {
    out.clear();
    let made = match strategy {
        Strategy::Uniform | Strategy::Mixed => {
            fill_uniform(object, geometry, n, rng, out);
            true
        }
        Strategy::Antipodal => antipodal(object, geometry, n, rng, out),
        Strategy::Axis => around_axis(object, geometry, n, rng, out),
    };
    // A contact on a crease edge has no defined normal: no candidate.
    made && !out.iter().any(|c| object.on_crease(c))
}

fn fill_uniform(
    object: &PreparedObject,
    g: &Geometry,
    n: usize,
    rng: &mut impl Rng,
    out: &mut ContactSet,
) {
    while out.len() < n {
        out.push(draw(object, g, rng));
    }
}

/// One surface point by area, on the observed surface when `g` says so.
#[inline]
fn draw(object: &PreparedObject, g: &Geometry, rng: &mut impl Rng) -> crate::object::SurfacePoint {
    if g.observed_only {
        object.sample_observed_point(rng)
    } else {
        object.sample_point(rng)
    }
}

/// Whether every contact of `set` lies where `g` allows.
pub fn on_allowed_surface(object: &PreparedObject, g: &Geometry, set: &ContactSet) -> bool {
    !g.observed_only
        || set
            .iter()
            .all(|c| object.face_observed(c.face) != Some(false))
}

/// A pair whose second point is where a ray from the first, into the object along its
/// inward normal, leaves the object, accepted when the second normal lies inside the
/// friction cone about the pair's line; the remaining fingers uniform.
fn antipodal(
    object: &PreparedObject,
    geometry: &Geometry,
    n: usize,
    rng: &mut impl Rng,
    out: &mut ContactSet,
) -> bool {
    let reach = 4.0 * geometry.radius;
    for _ in 0..ANTIPODAL_TRIES {
        let first = draw(object, geometry, rng);
        let inward = -first.normal;
        // Start just inside the surface so the ray does not hit its own face.
        let start = first.position + inward * (1e-7 * geometry.radius);
        let Some(second) = object.cast_ray(&start, &inward, reach) else {
            continue;
        };
        let line = second.position - first.position;
        let len = line.norm();
        if len <= 0.0 {
            continue;
        }
        if second.normal.dot(&line) / len >= geometry.cone_cos {
            out.push(first);
            out.push(second);
            fill_uniform(object, geometry, n, rng, out);
            return true;
        }
    }
    false
}

/// The other mode of the axis generator: `n − 1` contacts uniform by area, and the last
/// where it puts the centroid exactly on the axis: it must lie on the line parallel to the
/// axis through `n·pivot − Σ others`, so a ray along that line (from one end, drawn at
/// random) finds it; for a load along gravity that finger pushes from below or above.
fn close_on_axis(
    object: &PreparedObject,
    g: &Geometry,
    n: usize,
    pivot: &Vec3,
    rng: &mut impl Rng,
    out: &mut ContactSet,
) -> bool {
    fill_uniform(object, g, n - 1, rng, out);
    let sum = out.iter().fold(Vec3::zeros(), |s, c| s + c.position);
    let on_line = pivot * n as Real - sum;
    let dir = if rng.random_bool(0.5) {
        g.axis_dir
    } else {
        -g.axis_dir
    };
    let reach = 2.0 * g.radius + (on_line - g.centre).norm();
    let from = on_line - dir * reach;
    match object.cast_ray(&from, &dir, 2.0 * reach) {
        Some(hit) => {
            out.push(hit);
            true
        }
        None => false,
    }
}

/// Re-aims of the axis generator's rays that pull the contact centroid onto the axis.
const CENTRING_PASSES: usize = 1;

/// Largest tilt of the contact plane from the plane perpendicular to the wrench axis.
const MAX_TILT: Real = 75.0 * std::f64::consts::PI / 180.0;

/// Contacts spread around the wrench axis on a plane across it, cast inward towards one
/// point of the axis, so that their centroid lies on (or near) the axis: the point is
/// drawn along the part of the axis inside the bounding sphere; the plane is
/// perpendicular to the axis for half the candidates and tilted (up to 75°, so that some
/// contacts can push along the axis, e.g. from below against gravity) for the others;
/// the first angle is uniform, the others evenly spaced. Half the candidates get a small
/// jitter in angle and height so that the refinement has neighbours to start from.
fn around_axis(
    object: &PreparedObject,
    g: &Geometry,
    n: usize,
    rng: &mut impl Rng,
    out: &mut ContactSet,
) -> bool {
    let Some((lo, hi)) = g.axis_span else {
        return false; // the axis passes outside the object's bounding sphere
    };
    let pivot = g.axis_point + g.axis_dir * rng.random_range(lo..=hi);
    if rng.random_bool(1.0 / 3.0) {
        return close_on_axis(object, g, n, &pivot, rng, out);
    }
    let half_chord = 0.5 * (hi - lo);
    let [mut a, mut b] = g.across;
    if rng.random_bool(0.5) {
        // Tilt the plane about a random line across the axis.
        let tilt = rng.random_range(0.0..MAX_TILT);
        let turn = rng.random_range(0.0..TAU);
        let hinge = a * turn.cos() + b * turn.sin();
        let other = g.axis_dir.cross(&hinge);
        a = hinge;
        b = other * tilt.cos() + g.axis_dir * tilt.sin();
    }
    let normal = a.cross(&b);
    let theta0 = rng.random_range(0.0..TAU);
    let jitter = rng.random_bool(0.5);
    let step = TAU / n as Real;
    let far = 2.0 * g.radius + (pivot - g.centre).norm();
    let mut offsets: ArrayVec<(Real, Real), MAX_FINGERS> = ArrayVec::new();
    for k in 0..n {
        let (dtheta, dh) = if jitter {
            (
                rng.random_range(-0.25..0.25) * step,
                rng.random_range(-0.1..0.1) * half_chord,
            )
        } else {
            (0.0, 0.0)
        };
        offsets.push((theta0 + step * k as Real + dtheta, dh));
    }
    // Cast towards the pivot, then move the pivot against the centroid's offset from the
    // axis and cast again: on a cross-section that is not round (a box) evenly spaced
    // rays do not centre the contacts by themselves.
    let mut aim = pivot;
    let mut best = ContactSet::new();
    for _ in 0..=CENTRING_PASSES {
        out.clear();
        for &(theta, dh) in &offsets {
            let radial = a * theta.cos() + b * theta.sin();
            let origin = aim + normal * dh + radial * far;
            match object.cast_ray(&origin, &(-radial), 2.0 * far) {
                Some(hit) => out.push(hit),
                None => break,
            }
        }
        if out.len() < n {
            break; // re-aimed off the object: keep the last complete set
        }
        best.clone_from(out);
        let centroid = out.iter().fold(Vec3::zeros(), |s, c| s + c.position) / n as Real;
        let rel = centroid - g.axis_point;
        aim -= rel - g.axis_dir * rel.dot(&g.axis_dir);
    }
    if best.len() < n {
        return false;
    }
    out.clone_from(&best);
    true
}
