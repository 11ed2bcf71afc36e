//! Building a [`PreparedObject`]: cleaning, orientation, the report, normals,
//! sampler and content digest on one thread while parry builds the BVH on the
//! other; then the mass properties and the content id.

use super::Overlaps;
use super::error::{LoadError, LoadErrorKind};
use super::faces::Face;
use super::mesh::{CleanStats, RawMesh};
use super::normals::{DEFAULT_CREASE_ANGLE_DEG, Normals};
use super::prepared::PreparedObject;
use super::report::{Provenance, ValidationReport};
use super::sampler::AliasTable;
use super::union::{self, UnionStats};
use super::units::{self, Units};
use crate::force::{Real, Vec3};
use parry3d_f64::math::Vector as DVec3;
use parry3d_f64::shape::TriMesh;
use sha2::{Digest, Sha256};

impl PreparedObject {
    /// Builds the object from a checked mesh in metres: cleans, orients and
    /// reports on it and prepares the queries. The BVH, the largest single cost,
    /// is built from the input triangles in parallel with all of that (cleaning
    /// keeps triangle order; `face_of_leaf` maps out the dropped ones).
    /// `units` is what the user declared (for the report and the units check).
    /// `mass`/`com` override what the mesh gives; the COM defaults to the volume
    /// centroid of a closed mesh.
    pub fn build(
        name: &str,
        raw: RawMesh,
        units: Units,
        warnings: Vec<String>,
        mass: Option<Real>,
        com: Option<Vec3>,
    ) -> Result<Self, LoadError> {
        Self::build_from(name, raw, units, warnings, mass, com, Provenance::default())
    }

    /// [`build`](Self::build), with where the surface came from for the report.
    /// When closed pieces overlap, the surface is their union's boundary (see
    /// `union.rs`) and the BVH is rebuilt on it.
    pub fn build_from(
        name: &str,
        raw: RawMesh,
        units: Units,
        warnings: Vec<String>,
        mass: Option<Real>,
        com: Option<Vec3>,
        provenance: Provenance,
    ) -> Result<Self, LoadError> {
        let dverts: Vec<DVec3> = raw
            .vertices
            .iter()
            .map(|v| DVec3::new(v[0], v[1], v[2]))
            .collect();
        let bvh_triangles = raw.triangles.clone();
        let (tri, parts) = rayon::join(
            || TriMesh::new(dverts, bvh_triangles),
            || Parts::new(raw, units, warnings, provenance),
        );
        let parts = parts?;
        // Faces went: the BVH on the input triangles no longer matches; build it on the union.
        let tri = if parts.rebuilt {
            let v = parts
                .mesh
                .vertices
                .iter()
                .map(|v| DVec3::new(v[0], v[1], v[2]))
                .collect();
            TriMesh::new(v, parts.mesh.triangles.clone())
        } else {
            tri
        };
        let tri = tri.map_err(|e| {
            LoadError::new(
                LoadErrorKind::AllDegenerate,
                format!("no triangles left: {e}"),
            )
        })?;
        let Parts {
            mesh,
            face_of_leaf,
            report,
            vertices,
            faces,
            normals,
            sampler,
            radius,
            mesh_digest,
            rebuilt: _,
        } = parts;
        let area = normals.area.iter().sum();
        let aabb = (Vec3::from(report.bbox_min), Vec3::from(report.bbox_max));
        let mut obj = PreparedObject {
            id: String::new(),
            name: name.to_string(),
            mass: None,
            com: report.volume_centroid.map(Vec3::from),
            report,
            mesh: tri,
            face_of_leaf,
            vertices,
            triangles: mesh.triangles,
            mesh_digest,
            faces,
            normals,
            sampler,
            area,
            aabb,
            radius,
            hull: std::sync::OnceLock::new(),
            observed: None,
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

    /// Rebuilds the normals for a crease angle of `degrees` (in `[0, 180]`; the default
    /// is [`DEFAULT_CREASE_ANGLE_DEG`]) and recomputes the id.
    pub fn set_crease_angle(&mut self, degrees: Real) -> Result<(), LoadError> {
        if !(degrees.is_finite() && (0.0..=180.0).contains(&degrees)) {
            return Err(LoadError::new(
                LoadErrorKind::BadCreaseAngle,
                format!("crease angle {degrees} is not between 0 and 180 degrees"),
            )
            .at("crease_angle_deg"));
        }
        if degrees == self.report.crease_angle_deg {
            return Ok(());
        }
        let mut normals = Normals::new(&self.vertices, &self.triangles, degrees);
        let corners = std::mem::take(&mut normals.corner);
        for (face, n) in self.faces.iter_mut().zip(corners) {
            face.normals = n;
        }
        self.normals = normals;
        self.report.crease_angle_deg = degrees;
        self.id = self.content_id();
        Ok(())
    }

    /// The content address: SHA-256 over the canonical mesh's digest (vertex bits and
    /// oriented indices after cleaning, in metres), the mass, the COM and a non-default
    /// crease angle. The name is metadata, not content: the same geometry under another
    /// name is the same object.
    pub fn content_id(&self) -> String {
        self.content_hash(None)
    }

    /// The address objects were stored under before the name left the id (it hashed
    /// the name first): a record under it is still this object.
    pub fn content_id_with_name(&self) -> String {
        self.content_hash(Some(&self.name))
    }

    fn content_hash(&self, name: Option<&str>) -> String {
        let mut h = Sha256::new();
        match name {
            Some(name) => {
                h.update(b"graspd-object-v2\0");
                h.update((name.len() as u64).to_le_bytes());
                h.update(name.as_bytes());
            }
            None => h.update(b"graspd-object-v3\0"),
        }
        h.update(self.mesh_digest);
        for x in self
            .mass
            .into_iter()
            .chain(self.com.iter().flat_map(|c| [c.x, c.y, c.z]))
        {
            h.update(x.to_le_bytes());
        }
        h.update([self.mass.is_some() as u8, self.com.is_some() as u8]);
        // Only a non-default crease angle is hashed: ids made before it existed stay valid.
        let crease = self.report.crease_angle_deg;
        if crease != DEFAULT_CREASE_ANGLE_DEG {
            h.update(b"crease");
            h.update(crease.to_le_bytes());
        }
        let d = h.finalize();
        d[..16].iter().map(|b| format!("{b:02x}")).collect()
    }
}

/// Everything but the BVH, built while the BVH is.
struct Parts {
    mesh: RawMesh,
    face_of_leaf: Option<Vec<u32>>,
    report: ValidationReport,
    vertices: Vec<Vec3>,
    faces: Vec<Face>,
    normals: Normals,
    sampler: AliasTable,
    radius: Real,
    mesh_digest: [u8; 32],
    /// The union dropped faces: `face_of_leaf` is `None` and the BVH must be rebuilt.
    rebuilt: bool,
}

impl Parts {
    fn new(
        raw: RawMesh,
        units: Units,
        mut warnings: Vec<String>,
        provenance: Provenance,
    ) -> Result<Self, LoadError> {
        let (mut mesh, mut stats, mut face_of_leaf) = raw.clean_geometry_mapped()?;
        let extent = mesh.extent();
        units::check_extent(extent, units)?;
        warnings.extend(units::units_warning(extent, units));
        let pieces = mesh.orient_labelled(&mut stats);
        let (united, ustats) = match provenance.overlaps {
            Overlaps::Union => union::boundary(mesh, &pieces),
            Overlaps::Keep => (mesh, UnionStats::default()),
        };
        let rebuilt = ustats.interior_faces_dropped > 0;
        let mut closed_union = false;
        if rebuilt {
            // Split faces brought duplicate vertices, dropped ones unused vertices: clean
            // again for the topology, but report what the upload itself needed.
            let (mut m2, mut s2) = united.clean_geometry()?;
            m2.orient(&mut s2);
            s2.duplicates_merged = stats.duplicates_merged;
            s2.degenerate_removed = stats.degenerate_removed;
            s2.unused_vertices_removed = stats.unused_vertices_removed;
            s2.flipped = stats.flipped;
            s2.components = stats.components;
            closed_union = stats.watertight;
            warnings.push(format!(
                "{} closed pieces overlap or touch: the surface is their union, and {} faces \
                 lying inside another piece were dropped (or cut back to the part outside it)",
                ustats.closed_components, ustats.interior_faces_dropped
            ));
            mesh = m2;
            stats = s2;
            face_of_leaf = None;
        } else {
            mesh = united;
        }
        let mut report = if closed_union {
            // Closed pieces make a closed union; the faces cut back along the crossings
            // leave hairline seams (open edges no wider than the 0.5 mm split), so the
            // volume integral over the union's boundary is still the union's volume.
            let closed = CleanStats {
                watertight: true,
                ..stats.clone()
            };
            let mut r = ValidationReport::build(&mesh, &closed, units, warnings);
            r.watertight = false;
            r.warnings.push(format!(
                "the union's seams are {} hairline open edges; volume and centre of mass \
                 are those of the union of the closed pieces",
                stats.boundary_edges
            ));
            r
        } else {
            ValidationReport::build(&mesh, &stats, units, warnings)
        };
        report.closed_components = ustats.closed_components;
        report.interior_faces_dropped = ustats.interior_faces_dropped;
        // A loader that says nothing keeps the mesh file's defaults.
        for (slot, given) in [
            (&mut report.surface, provenance.surface),
            (&mut report.surface_requested, provenance.surface_requested),
            (&mut report.surface_reason, provenance.surface_reason),
        ] {
            if !given.is_empty() {
                *slot = given;
            }
        }
        report.scene_meshes = provenance.scene_meshes;
        report.links = provenance.links;
        report.merged_links = provenance.merged_links;
        let vertices: Vec<Vec3> = mesh
            .vertices
            .iter()
            .map(|v| Vec3::new(v[0], v[1], v[2]))
            .collect();
        let mut normals = Normals::new(&vertices, &mesh.triangles, DEFAULT_CREASE_ANGLE_DEG);
        let corners = std::mem::take(&mut normals.corner);
        let faces: Vec<Face> = mesh
            .triangles
            .iter()
            .zip(corners)
            .map(|(t, n)| Face::new(&vertices, *t, n))
            .collect();
        let sampler = AliasTable::new(&normals.area);
        let centre = (Vec3::from(report.bbox_min) + Vec3::from(report.bbox_max)) / 2.0;
        let radius = vertices
            .iter()
            .map(|v| (v - centre).norm())
            .fold(0.0, f64::max);
        let mesh_digest = mesh_digest(&mesh);
        Ok(Parts {
            mesh,
            face_of_leaf,
            report,
            vertices,
            faces,
            normals,
            sampler,
            radius,
            mesh_digest,
            rebuilt,
        })
    }
}

/// SHA-256 of a mesh's vertex bits and indices.
fn mesh_digest(mesh: &RawMesh) -> [u8; 32] {
    let mut buf = Vec::with_capacity(8 + 24 * mesh.vertices.len() + 12 * mesh.triangles.len());
    buf.extend_from_slice(&(mesh.vertices.len() as u64).to_le_bytes());
    for v in &mesh.vertices {
        for x in v {
            buf.extend_from_slice(&x.to_le_bytes());
        }
    }
    for t in &mesh.triangles {
        for i in t {
            buf.extend_from_slice(&i.to_le_bytes());
        }
    }
    Sha256::digest(&buf).into()
}
