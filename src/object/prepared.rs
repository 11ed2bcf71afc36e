//! The prepared object: a cleaned mesh in metres with its BVH (parry3d-f64
//! `TriMesh`), normals and area sampler, answering the queries the search and
//! the evaluate endpoint need. Immutable once built (see `build.rs`); share it
//! behind an `Arc`.

use super::faces::{Face, box_distance_squared};
use super::normals::Normals;
use super::report::ValidationReport;
use super::sampler::AliasTable;
use crate::force::{Contact, ContactModel, Real, Vec3};
use parry3d_f64::math::Vector as DVec3;
use parry3d_f64::partitioning::BvhNode;
use parry3d_f64::shape::{ConvexPolyhedron, TriMesh};
use rand::{Rng, RngExt};

/// A point on the object's surface with its true outward unit normal.
///
/// The normal is the crease-aware smooth normal (see `normals.rs`): smoothed only
/// across edges whose faces are less than the crease angle apart, so on flat faces
/// and beside a crease it is the face's own side's normal, and on a tessellated
/// curved surface it is interpolated across the triangle. A point on a crease edge
/// itself has no defined normal: [`PreparedObject::on_crease`] tells.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// The point (m, object frame).
    pub position: Vec3,
    /// Unit outward normal there.
    pub normal: Vec3,
    /// Index of the triangle the point lies on.
    pub face: u32,
}

impl SurfacePoint {
    /// The force core's contact here: this point, its true normal, friction `mu` and
    /// the finger's contact `model`.
    #[inline]
    pub fn contact(&self, mu: Real, model: ContactModel) -> Contact {
        Contact {
            position: self.position,
            normal: Some(self.normal),
            mu,
            model,
        }
    }
}

/// A validated, query-ready object (metres, object frame).
pub struct PreparedObject {
    /// Content address (hex SHA-256 prefix of the canonical mesh and parameters),
    /// or `builtin:NAME` for a built-in.
    pub id: String,
    /// The name given at upload (or the built-in's).
    pub name: String,
    /// kg, from a URDF, the built-in's data or the upload; `None` when unknown.
    pub mass: Option<Real>,
    /// Centre of mass: URDF/inertial data or the upload, else the closed mesh's volume centroid.
    pub com: Option<Vec3>,
    /// What loading found and changed.
    pub report: ValidationReport,
    /// BVH-backed queries over the input triangles (built before cleaning), so
    /// only its triangle ids, mapped by `face_of_leaf`, and its points are used.
    pub(super) mesh: TriMesh,
    /// Input triangle -> face (`u32::MAX` if cleaning dropped it); `None`: identity.
    pub(super) face_of_leaf: Option<Vec<u32>>,
    pub(super) vertices: Vec<Vec3>,
    /// Oriented outward.
    pub(super) triangles: Vec<[u32; 3]>,
    /// SHA-256 of the canonical mesh (vertex bits and oriented indices).
    pub(super) mesh_digest: [u8; 32],
    /// Packed per-face data for sampling and closest-point queries.
    pub(super) faces: Vec<Face>,
    pub(super) normals: Normals,
    pub(super) sampler: AliasTable,
    pub(super) area: Real,
    pub(super) aabb: (Vec3, Vec3),
    pub(super) radius: Real,
    /// The convex hull of the vertices, built on first use (a scene's retreat check).
    pub(super) hull: std::sync::OnceLock<Option<ConvexPolyhedron>>,
    /// For an object reconstructed from a cloud: which faces the points saw.
    pub(super) observed: Option<super::cloud::seen::Observed>,
}

#[inline]
fn to_d(v: &Vec3) -> DVec3 {
    DVec3::new(v.x, v.y, v.z)
}

/// Where the ray `o + t d` (`inv` the reciprocals of `d`'s components) enters `node`'s
/// box, `t >= 0` (0 from inside), or `Real::MAX` when it misses it before `best`. An
/// axis along which the ray does not move, from a side of the box, gives `0 · ∞`, NaN:
/// that slab does not bound `t`, as it should for an origin on it. The exit is widened
/// by a few ulps so that a flat box (an axis-aligned triangle's) is not missed by
/// rounding.
#[inline]
fn box_entry(node: &BvhNode, o: &DVec3, inv: &[Real; 3], best: Real) -> Real {
    let (lo, hi) = (node.mins(), node.maxs());
    let slab = |lo: Real, hi: Real, o: Real, inv: Real| {
        let (a, b) = ((lo - o) * inv, (hi - o) * inv);
        if a.is_nan() || b.is_nan() {
            (Real::NEG_INFINITY, Real::INFINITY)
        } else {
            (a.min(b), a.max(b))
        }
    };
    let (x0, x1) = slab(lo.x, hi.x, o.x, inv[0]);
    let (y0, y1) = slab(lo.y, hi.y, o.y, inv[1]);
    let (z0, z1) = slab(lo.z, hi.z, o.z, inv[2]);
    let enter = x0.max(y0).max(z0).max(0.0);
    let exit = x1.min(y1).min(z1).min(best);
    if enter <= exit + 8.0 * Real::EPSILON * exit.abs().max(1.0) {
        enter
    } else {
        Real::MAX
    }
}

#[inline]
fn to_n(v: DVec3) -> Vec3 {
    Vec3::new(v.x, v.y, v.z)
}

impl PreparedObject {
    /// Draws `n` area-uniform surface points with true outward normals: the same
    /// points, in the same order, as `n` calls of [`sample_point`](Self::sample_point).
    pub fn sample_surface(&self, n: usize, rng: &mut impl Rng) -> Vec<SurfacePoint> {
        // Memory latency, not arithmetic, bounds sampling a large mesh. Drawing every
        // random number first, then resolving the alias table, then reading the faces,
        // each in its own pass, leaves the loads independent so their misses overlap.
        let mut draws: Vec<(usize, f64, f64, f64)> = (0..n)
            .map(|_| {
                let (bucket, coin) = self.sampler.draw(rng);
                let (u, v) = unit_triangle(rng);
                (bucket, coin, u, v)
            })
            .collect();
        for d in &mut draws {
            d.0 = self.sampler.resolve(d.0, d.1);
        }
        draws
            .iter()
            .map(|&(f, _, u, v)| self.point_on(f, u, v))
            .collect()
    }

    /// Draws one area-uniform surface point (no allocation), deterministic for a seeded `rng`.
    #[inline]
    pub fn sample_point(&self, rng: &mut impl Rng) -> SurfacePoint {
        let f = self.sampler.sample(rng);
        let (u, v) = unit_triangle(rng);
        self.point_on(f, u, v)
    }

    #[inline]
    pub(super) fn point_on(&self, f: usize, u: f64, v: f64) -> SurfacePoint {
        let face = &self.faces[f];
        SurfacePoint {
            position: to_n(face.point(u, v)),
            normal: face
                .normal([1.0 - u - v, u, v])
                .unwrap_or_else(|| self.normals.face[f]),
            face: f as u32,
        }
    }

    /// The surface point nearest `point` and the true normal there, when both are
    /// finite: how the robust quality measures put a perturbed contact back.
    pub fn surface_at(&self, point: &Vec3) -> Option<(Vec3, Vec3)> {
        let s = self.project(point);
        let finite = s
            .position
            .iter()
            .chain(s.normal.iter())
            .all(|x| x.is_finite());
        finite.then_some((s.position, s.normal))
    }

    /// Projects `point` onto the surface (closest point) with its true normal.
    /// A non-finite `point` is taken as the bounding-box centre.
    pub fn project(&self, point: &Vec3) -> SurfacePoint {
        let p = if point.iter().all(|x| x.is_finite()) {
            *point
        } else {
            (self.aabb.0 + self.aabb.1) / 2.0
        };
        // Parry's BVH, with our leaf test: squared distances throughout (no square
        // roots) and barycentrics in our own (oriented) corner order.
        let q = to_d(&p);
        let best = self.mesh.bvh().find_best(
            f64::MAX,
            |node, _| box_distance_squared(q, node.mins(), node.maxs()),
            |leaf, _| {
                let f = self.face_of(leaf)?;
                let (d2, point, bary) = self.faces[f].closest(q);
                Some((d2, (f, point, bary)))
            },
        );
        let (f, position, bary) = match best {
            Some((_, (_, hit))) => hit,
            // Unreachable for a non-empty mesh; answer with a vertex rather than panic.
            None => (0, self.faces[0].a, [1.0, 0.0, 0.0]),
        };
        SurfacePoint {
            position: to_n(position),
            normal: self.normal_at(f, bary),
            face: f as u32,
        }
    }

    /// First surface hit along `origin + t dir`, `0 <= t <= max_t` (`t` in units of
    /// `|dir|`), from either side; the normal is always the outward one.
    pub fn cast_ray(&self, origin: &Vec3, dir: &Vec3, max_t: Real) -> Option<SurfacePoint> {
        let finite = origin.iter().chain(dir.iter()).all(|x| x.is_finite());
        if !finite || dir.norm_squared() == 0.0 || max_t.is_nan() || max_t < 0.0 {
            return None;
        }
        // Parry's BVH walk, nearer box first, with our triangle test on our (cleaned)
        // faces and our box test: the slabs with the direction's reciprocal taken once
        // a ray (parry's f64 box cast divides per box and axis: it was a third of a
        // 3-finger search's time).
        let (o, d) = (to_d(origin), to_d(dir));
        let inv = [1.0 / d.x, 1.0 / d.y, 1.0 / d.z];
        let (leaf, t) = self.mesh.bvh().find_best(
            max_t,
            |node: &BvhNode, best| box_entry(node, &o, &inv, best),
            |leaf, best| self.faces[self.face_of(leaf)?].ray(o, d, best),
        )?;
        let f = self.face_of(leaf)?;
        let position = origin + dir * t;
        let bary = self.barycentric(f, &position);
        Some(SurfacePoint {
            position,
            normal: self.normal_at(f, bary),
            face: f as u32,
        })
    }

    /// Axis-aligned bounding box `(min, max)`.
    pub fn aabb(&self) -> (Vec3, Vec3) {
        self.aabb
    }

    /// The object's size: the diagonal of its bounding box (m).
    pub fn size(&self) -> f64 {
        (self.aabb.1 - self.aabb.0).norm()
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// Radius of a sphere about the bounding-box centre that holds the whole mesh.
    pub fn bounding_radius(&self) -> Real {
        self.radius
    }

    /// Total surface area (m²).
    pub fn surface_area(&self) -> Real {
        self.area
    }

    /// The unit outward normal of triangle `face`, `None` if out of range.
    pub fn face_normal(&self, face: u32) -> Option<Vec3> {
        self.normals.face.get(face as usize).copied()
    }

    /// The area-weighted unit normal of vertex `vertex`, `None` if out of range.
    pub fn vertex_normal(&self, vertex: u32) -> Option<Vec3> {
        self.normals.vertex.get(vertex as usize).copied()
    }

    /// The crease angle the normals were built with (degrees, default 30).
    pub fn crease_angle_deg(&self) -> Real {
        self.report.crease_angle_deg
    }

    /// Whether `p` lies on a crease edge (a sharp edge, a hole's rim or a non-manifold
    /// edge) or a vertex of one, within a hair (1e-9 of the bounding radius): its normal
    /// is undefined there, so it is no contact. `p.face` says which triangle it is on.
    pub fn on_crease(&self, p: &SurfacePoint) -> bool {
        let f = p.face as usize;
        let (Some(&mask), Some(t)) = (self.normals.crease_edges.get(f), self.triangles.get(f))
        else {
            return false;
        };
        let tol = 1e-9 * self.radius.max(f64::MIN_POSITIVE);
        let corners = self.corners(f);
        (0..3).any(|k| {
            let (a, b) = (corners[k], corners[(k + 1) % 3]);
            let on_vertex =
                self.normals.crease_vertex[t[k] as usize] && (p.position - a).norm() <= tol;
            on_vertex || (mask & (1 << k) != 0 && segment_distance(&p.position, &a, &b) <= tol)
        })
    }

    /// Whether `point` lies inside the object: the sign of its offset from the closest
    /// surface point along the surface's pseudo-normal there (the face's normal, the
    /// sum of an edge's two faces' normals, or a vertex's angle-weighted normal).
    /// Unlike the parity of ray crossings this looks only at the surface nearest the
    /// point, so a hole, a flipped patch or an overlap elsewhere on a scan does not
    /// change the answer. A point on the surface is not inside.
    pub fn contains(&self, point: &Vec3) -> bool {
        if !point.iter().all(|x| x.is_finite()) {
            return false;
        }
        let q = to_d(point);
        let best = self.mesh.bvh().find_best(
            f64::MAX,
            |node, _| box_distance_squared(q, node.mins(), node.maxs()),
            |leaf, _| {
                let f = self.face_of(leaf)?;
                let (d2, at, bary) = self.faces[f].closest(q);
                Some((d2, (f, at, bary)))
            },
        );
        let Some((_, (_, (f, at, bary)))) = best else {
            return false;
        };
        let n = &self.normals;
        // The closest-point regions give exact 0s, up to the round-off of `1 - u - v`.
        let at_zero = |k: &usize| bary[*k].abs() <= 1e-12;
        let pseudo = match (0..3).filter(at_zero).count() {
            // On edge `k` (corners k, k + 1): the corner opposite it has weight 0.
            1 => {
                let k = ((0..3).find(at_zero).unwrap_or(0) + 1) % 3;
                match n.neighbour[f][k] {
                    u32::MAX => n.face[f],
                    g => n.face[f] + n.face[g as usize],
                }
            }
            // At the corner that has all the weight.
            2 => {
                let v = (0..3).find(|k| !at_zero(k)).unwrap_or(0);
                n.vertex_pseudo[self.triangles[f][v] as usize]
            }
            _ => n.face[f],
        };
        (to_n(q - at)).dot(&pseudo) < 0.0
    }

    /// The true normal at barycentric coordinates `bary` of triangle `face`.
    pub fn normal_at_face(&self, face: u32, bary: [Real; 3]) -> Option<Vec3> {
        ((face as usize) < self.triangle_count()).then(|| self.normal_at(face as usize, bary))
    }

    /// The parry3d-f64 `TriMesh` with its BVH, for collision queries (hand boxes):
    /// built from the input triangles, so it covers the same surface as [`mesh`](Self::mesh).
    pub fn trimesh(&self) -> &TriMesh {
        &self.mesh
    }

    /// The convex hull of the mesh's vertices (parry3d), built once and kept: what a
    /// held object sweeps on a retreat is checked with it. `None` for a flat mesh.
    pub fn convex_hull(&self) -> Option<&ConvexPolyhedron> {
        self.hull
            .get_or_init(|| {
                let points: Vec<DVec3> = self.vertices.iter().map(to_d).collect();
                ConvexPolyhedron::from_convex_hull(&points)
            })
            .as_ref()
    }

    /// Vertices (m) and outward-oriented triangles of the cleaned mesh.
    pub fn mesh(&self) -> (&[Vec3], &[[u32; 3]]) {
        (&self.vertices, &self.triangles)
    }

    /// Approximate heap bytes held (the store's cache budget counts these).
    pub fn memory_bytes(&self) -> usize {
        std::mem::size_of::<Self>()
            + self.mesh.heap_memory_size()
            + self.vertices.capacity() * 24
            + self.triangles.capacity() * 12
            + self.normals.heap_bytes()
            + self.faces.capacity() * std::mem::size_of::<Face>()
            + self.face_of_leaf.as_ref().map_or(0, |m| m.capacity() * 4)
            + self.sampler.heap_bytes()
    }

    /// The face of BVH leaf `leaf`, unless cleaning dropped that triangle.
    #[inline]
    fn face_of(&self, leaf: u32) -> Option<usize> {
        match &self.face_of_leaf {
            None => ((leaf as usize) < self.faces.len()).then_some(leaf as usize),
            Some(map) => map
                .get(leaf as usize)
                .copied()
                .filter(|&f| f != u32::MAX)
                .map(|f| f as usize),
        }
    }

    fn corners(&self, f: usize) -> [Vec3; 3] {
        self.triangles[f].map(|i| self.vertices[i as usize])
    }

    fn normal_at(&self, f: usize, bary: [Real; 3]) -> Vec3 {
        self.faces[f].normal(bary).unwrap_or(self.normals.face[f])
    }

    /// Barycentric coordinates of `p` (assumed on the triangle's plane), clamped to it.
    fn barycentric(&self, f: usize, p: &Vec3) -> [Real; 3] {
        let [a, b, c] = self.corners(f);
        let (e1, e2, d) = (b - a, c - a, p - a);
        let (d11, d12, d22) = (e1.dot(&e1), e1.dot(&e2), e2.dot(&e2));
        let (d1, d2) = (d.dot(&e1), d.dot(&e2));
        let den = d11 * d22 - d12 * d12;
        if den.is_nan() || den <= 0.0 {
            return [1.0 / 3.0; 3];
        }
        let v = ((d22 * d1 - d12 * d2) / den).clamp(0.0, 1.0);
        let w = ((d11 * d2 - d12 * d1) / den).clamp(0.0, 1.0 - v);
        [1.0 - v - w, v, w]
    }
}

/// Distance from `p` to the segment `ab`.
fn segment_distance(p: &Vec3, a: &Vec3, b: &Vec3) -> Real {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let s = if len2 > 0.0 {
        ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + ab * s)).norm()
}

/// Uniform barycentric `(u, v)` on the unit triangle (the square folded along its diagonal).
#[inline]
pub(super) fn unit_triangle(rng: &mut impl Rng) -> (f64, f64) {
    let (u, v) = (rng.random::<f64>(), rng.random::<f64>());
    if u + v > 1.0 {
        (1.0 - u, 1.0 - v)
    } else {
        (u, v)
    }
}

impl std::fmt::Debug for PreparedObject {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PreparedObject")
            .field("id", &self.id)
            .field("name", &self.name)
            .field("mass", &self.mass)
            .field("com", &self.com)
            .field("triangles", &self.triangle_count())
            .finish_non_exhaustive()
    }
}
