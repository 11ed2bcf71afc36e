//! The prepared object: a cleaned mesh in metres with its BVH (parry3d-f64
//! `TriMesh`), normals and area sampler, answering the queries the search and
//! the evaluate endpoint need. Immutable once built; share it behind an `Arc`.

use super::error::{LoadError, LoadErrorKind};
use super::mesh::RawMesh;
use super::normals::Normals;
use super::report::ValidationReport;
use super::sampler::AliasTable;
use crate::force::{Real, Vec3};
use parry3d_f64::math::Vector as DVec3;
use parry3d_f64::query::{PointQueryWithLocation, Ray, RayCast};
use parry3d_f64::shape::TriMesh;
use rand::{Rng, RngExt};
use sha2::{Digest, Sha256};

/// A point on the object's surface with its true outward unit normal.
///
/// The normal is the crease-aware smooth normal (see `normals.rs`): on flat
/// faces and at sharp edges it is the face normal, on a tessellated curved
/// surface it is interpolated across the triangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    pub position: Vec3,
    pub normal: Vec3,
    /// Index of the triangle the point lies on.
    pub face: u32,
}

/// A validated, query-ready object (metres, object frame).
pub struct PreparedObject {
    /// Content address (hex SHA-256 prefix of the canonical mesh and parameters),
    /// or `builtin:NAME` for a built-in.
    pub id: String,
    pub name: String,
    /// kg, from a URDF, the built-in's data or the upload; `None` when unknown.
    pub mass: Option<Real>,
    /// Centre of mass: URDF/inertial data or the upload, else the closed mesh's volume centroid.
    pub com: Option<Vec3>,
    /// What loading found and changed.
    pub report: ValidationReport,
    mesh: TriMesh,
    normals: Normals,
    sampler: AliasTable,
    area: Real,
    aabb: (Vec3, Vec3),
    radius: Real,
}

#[inline]
fn to_d(v: &Vec3) -> DVec3 {
    DVec3::new(v.x, v.y, v.z)
}
#[inline]
fn to_n(v: DVec3) -> Vec3 {
    Vec3::new(v.x, v.y, v.z)
}

impl PreparedObject {
    /// Builds the queries over a cleaned mesh in metres. `mass`/`com` override
    /// what the mesh gives; the COM defaults to the volume centroid of a closed mesh.
    pub fn build(
        name: &str,
        mesh: RawMesh,
        report: ValidationReport,
        mass: Option<Real>,
        com: Option<Vec3>,
    ) -> Result<Self, LoadError> {
        let verts: Vec<Vec3> = mesh
            .vertices
            .iter()
            .map(|v| Vec3::new(v[0], v[1], v[2]))
            .collect();
        let normals = Normals::new(&verts, &mesh.triangles);
        let area = normals.area.iter().sum();
        let sampler = AliasTable::new(&normals.area);
        let (lo, hi) = (Vec3::from(report.bbox_min), Vec3::from(report.bbox_max));
        let centre = (lo + hi) / 2.0;
        let radius = verts
            .iter()
            .map(|v| (v - centre).norm())
            .fold(0.0, f64::max);
        let tri = TriMesh::new(verts.iter().map(to_d).collect(), mesh.triangles).map_err(|e| {
            LoadError::new(
                LoadErrorKind::AllDegenerate,
                format!("no triangles left: {e}"),
            )
        })?;
        let mut obj = PreparedObject {
            id: String::new(),
            name: name.to_string(),
            mass: None,
            com: report.volume_centroid.map(Vec3::from),
            report,
            mesh: tri,
            normals,
            sampler,
            area,
            aabb: (lo, hi),
            radius,
        };
        obj.set_mass_properties(mass, com)?;
        Ok(obj)
    }

    /// Sets the mass (kg) and/or centre of mass (m) and recomputes the id.
    /// `None` keeps the current value.
    pub fn set_mass_properties(
        &mut self,
        mass: Option<Real>,
        com: Option<Vec3>,
    ) -> Result<(), LoadError> {
        if let Some(m) = mass {
            if !(m.is_finite() && m > 0.0) {
                return Err(LoadError::new(
                    LoadErrorKind::BadMass,
                    format!("mass {m} kg is not positive and finite"),
                )
                .at("mass"));
            }
            self.mass = Some(m);
        }
        if let Some(c) = com {
            if !c.iter().all(|x| x.is_finite()) {
                return Err(LoadError::new(
                    LoadErrorKind::BadCom,
                    format!("centre of mass {c:?} is not finite"),
                )
                .at("com"));
            }
            self.com = Some(c);
        }
        self.id = self.content_id();
        Ok(())
    }

    /// The content address: SHA-256 over the canonical mesh (vertex bits and
    /// indices after cleaning, in metres), the name, the mass and the COM.
    pub fn content_id(&self) -> String {
        let mut h = Sha256::new();
        h.update(b"graspd-object-v1\0");
        h.update((self.name.len() as u64).to_le_bytes());
        h.update(self.name.as_bytes());
        let mut buf =
            Vec::with_capacity(24 * self.mesh.vertices().len() + 12 * self.triangle_count());
        for v in self.mesh.vertices() {
            for x in [v.x, v.y, v.z] {
                buf.extend_from_slice(&x.to_le_bytes());
            }
        }
        for t in self.mesh.indices() {
            for i in t {
                buf.extend_from_slice(&i.to_le_bytes());
            }
        }
        h.update((self.mesh.vertices().len() as u64).to_le_bytes());
        h.update(&buf);
        for x in self
            .mass
            .into_iter()
            .chain(self.com.iter().flat_map(|c| [c.x, c.y, c.z]))
        {
            h.update(x.to_le_bytes());
        }
        h.update([self.mass.is_some() as u8, self.com.is_some() as u8]);
        let d = h.finalize();
        d[..16].iter().map(|b| format!("{b:02x}")).collect()
    }

    /// Draws `n` area-uniform surface points with true outward normals.
    pub fn sample_surface(&self, n: usize, rng: &mut impl Rng) -> Vec<SurfacePoint> {
        (0..n).map(|_| self.sample_point(rng)).collect()
    }

    /// Draws one area-uniform surface point (no allocation), deterministic for a seeded `rng`.
    #[inline]
    pub fn sample_point(&self, rng: &mut impl Rng) -> SurfacePoint {
        let f = self.sampler.sample(rng);
        let (mut u, mut v) = (rng.random::<f64>(), rng.random::<f64>());
        if u + v > 1.0 {
            (u, v) = (1.0 - u, 1.0 - v);
        }
        let bary = [1.0 - u - v, u, v];
        let [a, b, c] = self.corners(f);
        SurfacePoint {
            position: a * bary[0] + b * bary[1] + c * bary[2],
            normal: self.normal_at(f, bary),
            face: f as u32,
        }
    }

    /// Projects `point` onto the surface (closest point) with its true normal.
    /// A non-finite `point` is taken as the bounding-box centre.
    pub fn project(&self, point: &Vec3) -> SurfacePoint {
        let p = if point.iter().all(|x| x.is_finite()) {
            *point
        } else {
            (self.aabb.0 + self.aabb.1) / 2.0
        };
        let (proj, (tri, loc)) = self
            .mesh
            .project_local_point_and_get_location(to_d(&p), false);
        let f = (tri as usize).min(self.triangle_count() - 1);
        let position = to_n(proj.point);
        let bary = loc
            .barycentric_coordinates()
            .unwrap_or_else(|| self.barycentric(f, &position));
        SurfacePoint {
            position,
            normal: self.normal_at(f, bary),
            face: f as u32,
        }
    }

    /// First surface hit along `origin + t dir`, `0 <= t <= max_t` (`t` in units of
    /// `|dir|`), from either side; the normal is always the outward one.
    pub fn cast_ray(&self, origin: &Vec3, dir: &Vec3, max_t: Real) -> Option<SurfacePoint> {
        let finite = origin.iter().chain(dir.iter()).all(|x| x.is_finite());
        if !finite || dir.norm_squared() == 0.0 || !(max_t >= 0.0) {
            return None;
        }
        let ray = Ray::new(to_d(origin), to_d(dir));
        let hit = self
            .mesh
            .cast_local_ray_and_get_normal(&ray, max_t, false)?;
        let f = (hit.subshape as usize).min(self.triangle_count() - 1);
        let position = origin + dir * hit.time_of_impact;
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

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.mesh.num_triangles()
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

    /// The true normal at barycentric coordinates `bary` of triangle `face`.
    pub fn normal_at_face(&self, face: u32, bary: [Real; 3]) -> Option<Vec3> {
        ((face as usize) < self.triangle_count()).then(|| self.normal_at(face as usize, bary))
    }

    /// Vertices (m) and triangles of the cleaned mesh.
    pub fn mesh(&self) -> (&[DVec3], &[[u32; 3]]) {
        (self.mesh.vertices(), self.mesh.indices())
    }

    /// Approximate heap bytes held (the store's cache budget counts these).
    pub fn memory_bytes(&self) -> usize {
        std::mem::size_of::<Self>()
            + self.mesh.heap_memory_size()
            + self.normals.heap_bytes()
            + self.sampler.heap_bytes()
    }

    fn corners(&self, f: usize) -> [Vec3; 3] {
        let t = self.mesh.indices()[f];
        t.map(|i| to_n(self.mesh.vertices()[i as usize]))
    }

    fn normal_at(&self, f: usize, bary: [Real; 3]) -> Vec3 {
        let c = &self.normals.corner[f];
        (c[0] * bary[0] + c[1] * bary[1] + c[2] * bary[2])
            .try_normalize(1e-12)
            .unwrap_or(self.normals.face[f])
    }

    /// Barycentric coordinates of `p` (assumed on the triangle's plane), clamped to it.
    fn barycentric(&self, f: usize, p: &Vec3) -> [Real; 3] {
        let [a, b, c] = self.corners(f);
        let (e1, e2, d) = (b - a, c - a, p - a);
        let (d11, d12, d22) = (e1.dot(&e1), e1.dot(&e2), e2.dot(&e2));
        let (d1, d2) = (d.dot(&e1), d.dot(&e2));
        let den = d11 * d22 - d12 * d12;
        if !(den > 0.0) {
            return [1.0 / 3.0; 3];
        }
        let v = ((d22 * d1 - d12 * d2) / den).clamp(0.0, 1.0);
        let w = ((d11 * d2 - d12 * d1) / den).clamp(0.0, 1.0 - v);
        [1.0 - v - w, v, w]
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
