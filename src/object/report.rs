//! The validation report returned with every object: what the mesh is, what
//! cleaning changed, and what the user should know (warnings).

use super::mesh::{CleanStats, RawMesh, cross, dot};
use super::units::Units;

/// Facts about a loaded object, all in metres. Every number is finite, so the
/// report serialises to JSON without NaN or infinity.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ValidationReport {
    /// Triangles after cleaning.
    pub triangle_count: usize,
    /// Vertices after cleaning.
    pub vertex_count: usize,
    /// Bounding box corner with the smallest coordinates (m).
    pub bbox_min: [f64; 3],
    /// Bounding box corner with the largest coordinates (m).
    pub bbox_max: [f64; 3],
    /// Total triangle area (m²).
    pub surface_area: f64,
    /// Enclosed volume (m³), when the mesh is watertight.
    pub volume: Option<f64>,
    /// Centre of the enclosed volume (uniform density), when watertight.
    pub volume_centroid: Option<[f64; 3]>,
    /// Closed, manifold and consistently oriented.
    pub watertight: bool,
    /// Edges with one triangle (holes).
    pub boundary_edges: usize,
    /// Edges with more than two triangles.
    pub non_manifold_edges: usize,
    /// Edges across which no consistent orientation exists.
    pub orientation_conflicts: usize,
    /// Edge-connected pieces.
    pub components: usize,
    /// Degenerate triangles removed.
    pub degenerate_removed: usize,
    /// Duplicate vertices merged.
    pub duplicates_merged: usize,
    /// Unused vertices removed.
    pub unused_vertices_removed: usize,
    /// Triangles flipped to face outward.
    pub flipped: usize,
    /// The units the upload was declared in.
    pub units: Units,
    /// The crease angle the normals were built with (degrees): normals are smoothed
    /// only across edges whose faces are less than this apart.
    pub crease_angle_deg: f64,
    /// Things the user should know; the object is still usable.
    pub warnings: Vec<String>,
    /// Pieces that are closed solids; overlapping ones make up the surface as a union.
    pub closed_components: usize,
    /// Faces dropped (wholly or in part) because they lie inside another closed piece.
    pub interior_faces_dropped: usize,
    /// The surface the object was built from: `visual`, `collision`, `mixed` (links
    /// took different ones), or `mesh` for a mesh file.
    pub surface: String,
    /// The `surface` asked for (`auto`, `visual`, `collision`), or `mesh` for a mesh file.
    pub surface_requested: String,
    /// Why that surface: what was asked for, or under `auto` what each link's geometry
    /// showed.
    pub surface_reason: String,
    /// Names of the scene meshes read (COLLADA geometries, glTF primitives), by file.
    pub scene_meshes: Vec<String>,
    /// What each URDF link contributed (empty for a mesh file).
    pub links: Vec<LinkReport>,
    /// The links merged into one rigid body through fixed joints (empty for one link).
    pub merged_links: Vec<String>,
    /// An upload sent without `format`: the format its bytes were recognised as (only
    /// in the upload's answer).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub detected_format: Option<super::formats::MeshFormat>,
    /// For an object reconstructed from a point cloud or depth image: what was read,
    /// dropped and seen.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cloud: Option<super::cloud::seen::CloudReport>,
}

/// What one URDF link contributed to the object's surface.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct LinkReport {
    /// The link's name.
    pub name: String,
    /// `collision`, `visual`, or `none` (no usable geometry).
    pub geometry: String,
    /// Why that geometry was taken.
    pub reason: String,
    /// Edge-connected pieces of the geometry taken.
    pub components: usize,
    /// Of them, closed solids.
    pub closed_components: usize,
    /// Mesh files the geometry taken refers to.
    pub files: Vec<String>,
}

/// Where the surface came from, set by the loader (a URDF or a scene file).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Provenance {
    /// See [`ValidationReport::surface`].
    pub surface: String,
    /// See [`ValidationReport::surface_requested`].
    pub surface_requested: String,
    /// See [`ValidationReport::surface_reason`].
    pub surface_reason: String,
    /// See [`ValidationReport::scene_meshes`].
    pub scene_meshes: Vec<String>,
    /// See [`ValidationReport::links`].
    pub links: Vec<LinkReport>,
    /// See [`ValidationReport::merged_links`].
    pub merged_links: Vec<String>,
    /// Whether overlapping closed pieces become their union.
    pub overlaps: super::Overlaps,
}

impl ValidationReport {
    /// Measures a cleaned mesh (metres) and turns `stats` into warnings, after `warnings`.
    pub fn build(
        mesh: &RawMesh,
        stats: &CleanStats,
        units: Units,
        mut warnings: Vec<String>,
    ) -> Self {
        let (lo, hi) = mesh.bounds();
        let centre = [0, 1, 2].map(|k| 0.5 * (lo[k] + hi[k]));
        let mut area2 = 0.0;
        let mut vol6 = 0.0;
        let mut moment = [0.0; 3];
        for t in &mesh.triangles {
            // Relative to the box centre: keeps the volume sums well conditioned far from 0.
            let [a, b, c] = t.map(|i| {
                let v = mesh.vertices[i as usize];
                [v[0] - centre[0], v[1] - centre[1], v[2] - centre[2]]
            });
            let n = cross(
                [b[0] - a[0], b[1] - a[1], b[2] - a[2]],
                [c[0] - a[0], c[1] - a[1], c[2] - a[2]],
            );
            area2 += dot(n, n).sqrt();
            let v6 = dot(a, cross(b, c));
            vol6 += v6;
            for k in 0..3 {
                moment[k] += v6 * (a[k] + b[k] + c[k]) / 4.0;
            }
        }
        let (mut volume, mut centroid) = (None, None);
        if stats.watertight {
            if vol6 > 0.0 && vol6.is_finite() {
                volume = Some(vol6 / 6.0);
                centroid = Some([0, 1, 2].map(|k| centre[k] + moment[k] / vol6));
            } else {
                warnings.push(
                    "the closed mesh encloses no volume; volume and centre of mass are unknown"
                        .into(),
                );
            }
        }
        if !stats.watertight {
            let mut why = Vec::new();
            if stats.boundary_edges > 0 {
                why.push(format!("{} open (boundary) edges", stats.boundary_edges));
            }
            if stats.non_manifold_edges > 0 {
                why.push(format!("{} non-manifold edges", stats.non_manifold_edges));
            }
            if stats.orientation_conflicts > 0 {
                why.push(format!(
                    "{} edges with no consistent orientation",
                    stats.orientation_conflicts
                ));
            }
            warnings.push(format!(
                "the mesh is not watertight ({}): sampling and projection work, volume and centre of mass are unknown",
                why.join(", ")
            ));
        }
        if stats.flipped > 0 {
            warnings.push(format!(
                "{} of {} triangles faced inward or against their neighbours and were flipped",
                stats.flipped,
                mesh.triangles.len()
            ));
        }
        if stats.degenerate_removed > 0 {
            warnings.push(format!(
                "{} degenerate (zero-area) triangles were removed",
                stats.degenerate_removed
            ));
        }
        ValidationReport {
            triangle_count: mesh.triangles.len(),
            vertex_count: mesh.vertices.len(),
            bbox_min: lo,
            bbox_max: hi,
            surface_area: area2 / 2.0,
            volume,
            volume_centroid: centroid,
            watertight: stats.watertight,
            boundary_edges: stats.boundary_edges,
            non_manifold_edges: stats.non_manifold_edges,
            orientation_conflicts: stats.orientation_conflicts,
            components: stats.components,
            degenerate_removed: stats.degenerate_removed,
            duplicates_merged: stats.duplicates_merged,
            unused_vertices_removed: stats.unused_vertices_removed,
            flipped: stats.flipped,
            units,
            crease_angle_deg: super::normals::DEFAULT_CREASE_ANGLE_DEG,
            warnings,
            closed_components: 0,
            interior_faces_dropped: 0,
            surface: "mesh".into(),
            surface_requested: "mesh".into(),
            surface_reason: "a mesh file has one surface".into(),
            scene_meshes: Vec::new(),
            links: Vec::new(),
            merged_links: Vec::new(),
            cloud: None,
            detected_format: None,
        }
    }
}
