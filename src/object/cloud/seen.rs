//! What a reconstruction from a cloud records beside the mesh: which faces the points
//! saw, and the report's numbers. Kept apart from the pipeline so that the prepared
//! object and its report can hold them without importing the loader.

use crate::object::sampler::AliasTable;

/// Which faces of a reconstructed object the points saw.
#[derive(Clone, Debug)]
pub struct Observed {
    /// Per face: seen.
    pub faces: Vec<bool>,
    /// Picks an observed face by area (inferred ones weigh 0).
    pub(in crate::object) sampler: Option<AliasTable>,
}

/// What reconstruction from a cloud found, for the report.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct CloudReport {
    /// `pcd`, `ply`, `xyz` or `depth`.
    pub source: String,
    /// Points in the file (pixels with a reading on the object, for a depth image).
    pub points_read: usize,
    /// Dropped because a coordinate was NaN or infinite.
    pub dropped_nan: usize,
    /// Dropped by the statistical outlier test.
    pub dropped_outliers: usize,
    /// Points the surface was built from.
    pub points_used: usize,
    /// Median distance between neighbouring points (m).
    pub spacing: f64,
    /// `file` (the cloud's own normals, oriented) or `estimated` (PCA).
    pub normals: String,
    /// `viewpoint` (toward the camera) or `outward` (merged views).
    pub orientation: String,
    /// The camera origin normals were turned toward (m), for `viewpoint`.
    pub viewpoint: Option<[f64; 3]>,
    /// One camera only: the plane the seen points were mirrored in to shape the unseen
    /// back, as `(point, unit normal away from the camera)`; `None` when the part did
    /// not look symmetric, or for merged views.
    pub symmetry_plane: Option<SymmetryPlane>,
    /// The reconstruction grid's cell (m).
    pub cell: f64,
    /// Mean distance from the points to the reconstructed surface (m).
    pub distance_mean: f64,
    /// 95th percentile of that distance (m).
    pub distance_p95: f64,
    /// The share of the surface area within 2 mm of a point: what the camera saw.
    pub observed_fraction: f64,
}

/// A plane of symmetry, as the report gives it.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct SymmetryPlane {
    /// A point of it (m).
    pub point: [f64; 3],
    /// Its unit normal, away from the camera.
    pub normal: [f64; 3],
}
