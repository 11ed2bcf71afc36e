//! Objects seen by a camera: a point cloud or a depth image turned into a closed,
//! graspable object whose surface is told apart into what the points saw and what the
//! reconstruction guessed (docs/cloud.md).
//!
//! The steps: drop non-finite points (counted) and statistical outliers; estimate
//! normals by PCA and orient them toward the camera (or outward, for a cloud merged
//! from several cameras); from one camera, mirror the points in the part's plane of
//! symmetry when it has one ([`mirror`]); reconstruct a solid ([`reconstruct`]); prepare it as any mesh;
//! mark each face observed when its centre lies within [`OBSERVED_WITHIN`] of a point.

mod depth;
mod mirror;
mod neighbours;
mod normals;
mod read;
mod reconstruct;
pub mod seen;
mod views;

pub use depth::DepthImage;
pub use read::{CloudFormat, Read, ply_has_no_faces, read};
pub use seen::{CloudReport, Observed, SymmetryPlane};
pub use views::Intrinsics;

use super::error::{LoadError, LoadErrorKind};
use super::load::prepare_from;
use super::prepared::PreparedObject;
use super::report::Provenance;
use super::sampler::AliasTable;
use super::units::{Units, check_extent_of, human};
use crate::force::Vec3;
use nalgebra::{Matrix3, SymmetricEigen};
use neighbours::Neighbours;
use rayon::prelude::*;
use views::Eye;

/// A face is observed when its centre lies this close to a point (m).
pub const OBSERVED_WITHIN: f64 = 2e-3;
/// A virtual camera's pixel spans this many point spacings: coarse enough that the
/// points leave few empty pixels inside the silhouette (a finer one carved tunnels
/// through the solid and broke its surface), fine enough that the silhouette stays
/// within a few spacings.
const PIXEL_SPACINGS: f64 = 2.0;
/// Fewer usable points than this make no surface.
pub const MIN_POINTS: usize = 100;

/// Where a cloud was seen from, which orients its normals and bounds its unseen side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Viewpoint {
    /// One camera at this point (planning frame, m).
    At(Vec3),
    /// Several cameras, merged: normals are oriented outward from the solid.
    Outward,
}

/// What a cloud upload holds.
pub enum Sensed<'a> {
    /// A cloud file.
    File {
        /// Its format.
        format: CloudFormat,
        /// Its bytes.
        bytes: &'a [u8],
        /// Units of its coordinates.
        units: Units,
        /// Where it was seen from (`None`: the PCD's `VIEWPOINT`, else the origin).
        viewpoint: Option<Viewpoint>,
    },
    /// A depth image.
    Depth(DepthImage<'a>),
}

/// Builds the object a cloud upload shows, named `name`.
pub fn prepare(sensed: &Sensed, name: &str) -> Result<PreparedObject, LoadError> {
    let mut warnings = Vec::new();
    let declared_units = match sensed {
        Sensed::File { units, .. } => *units,
        Sensed::Depth(_) => Units::M,
    };
    let (read, view, source) = match sensed {
        Sensed::File {
            format,
            bytes,
            units,
            viewpoint,
        } => {
            let mut r = read::read(*format, bytes)?;
            let s = units.metres_per_unit();
            for p in &mut r.points {
                *p *= s;
            }
            let view = match viewpoint {
                Some(v) => *v,
                None => Viewpoint::At(r.viewpoint.map(|v| v * s).unwrap_or_else(Vec3::zeros)),
            };
            (r, View::Point(view), format.as_str())
        }
        Sensed::Depth(image) => {
            let seen = depth::back_project(image)?;
            let read = Read {
                total: seen.points.len(),
                points: seen.points,
                ..Read::default()
            };
            (read, View::Camera(seen.eye), "depth")
        }
    };
    let few = |n: usize, what: &str| {
        LoadError::new(
            LoadErrorKind::TooFewPoints,
            format!(
                "{n} usable points {what} ({} read, {} not finite); a surface needs at least \
                 {MIN_POINTS}",
                read.total, read.non_finite
            ),
        )
    };
    if read.total > 0 && read.points.is_empty() {
        return Err(LoadError::new(
            LoadErrorKind::NonFinite,
            format!(
                "all {} points have a NaN or infinite coordinate",
                read.total
            ),
        ));
    }
    if read.points.len() < MIN_POINTS {
        return Err(few(read.points.len(), "in the cloud"));
    }
    let t0 = std::time::Instant::now();
    let lap = |stage: &str| {
        tracing::debug!(
            stage,
            ms = t0.elapsed().as_secs_f64() * 1e3,
            "cloud to object"
        );
    };
    let near = Neighbours::new(&read.points);
    let keep = neighbours::inliers(&read.points, &near);
    lap("outliers");
    let points: Vec<Vec3> = pick(&read.points, &keep);
    let given = read.normals.as_ref().map(|n| pick(n, &keep));
    let dropped_outliers = read.points.len() - points.len();
    if points.len() < MIN_POINTS {
        return Err(few(points.len(), "after outlier removal"));
    }
    // Before any grid is laid over them: a cloud a thousand kilometres wide (a stray
    // point the outlier test could not tell, or millimetres declared as metres) would
    // be reconstructed on cells as wide, only for the mesh to be refused after.
    let (lo, hi) = bounds(&points);
    check_extent_of("the points span", (hi - lo).norm(), declared_units)?;
    check_volume(&points)?;
    let near = Neighbours::new(&points);
    let spacing = neighbours::spacing(&points, &near);

    let from_file = given.is_some();
    // Each point's neighbourhood, for the normals' fit and the outward orientation's
    // graph: a file's own normals need neither (they are kept as oriented, or turned
    // toward the camera).
    let hoods = if from_file {
        Vec::new()
    } else {
        normals::neighbourhoods(&points, &near)
    };
    let mut normals = given.unwrap_or_else(|| normals::estimate(&points, &hoods));
    let mut eyes = Vec::new();
    let (orientation, viewpoint) = match view {
        View::Camera(eye) => {
            normals::toward(&points, &mut normals, &eye.origin());
            let o = eye.origin();
            eyes.push(eye);
            ("viewpoint", Some(o))
        }
        View::Point(Viewpoint::At(v)) if inside(&v, &lo, &hi) => {
            warnings.push(format!(
                "the viewpoint ({}, {}, {}) lies inside the cloud's bounds, so it cannot be \
                 the camera: normals were oriented outward instead; send viewpoint=x,y,z (the \
                 camera's origin) or viewpoint=outward for a cloud merged from several views",
                v.x, v.y, v.z
            ));
            orient_outward(&points, &mut normals, &hoods, from_file);
            ("outward", None)
        }
        View::Point(Viewpoint::At(v)) => {
            normals::toward(&points, &mut normals, &v);
            eyes.push(Eye::virtual_at(&v, &points, spacing, PIXEL_SPACINGS));
            ("viewpoint", Some(v))
        }
        View::Point(Viewpoint::Outward) => {
            orient_outward(&points, &mut normals, &hoods, from_file);
            ("outward", None)
        }
    };

    lap("normals");
    let cell = reconstruct::cell_for(spacing, &lo, &hi);
    let settings = reconstruct::Settings {
        cell,
        smoothing: (2.0 * spacing).max(0.75 * cell),
        carve_margin: 2.0 * cell,
    };
    // One camera: the back completed by symmetry; the mirrored points shape the solid
    // only, so what was observed is still judged from the real points.
    let completed = match eyes.as_slice() {
        [eye] => mirror::complete(
            &points,
            &normals,
            &near,
            spacing,
            eye,
            settings.carve_margin,
        ),
        _ => None,
    };
    let mesh = match &completed {
        Some((_, mirrored, mirrored_normals)) => {
            let all: Vec<Vec3> = points.iter().chain(mirrored).copied().collect();
            let all_normals: Vec<Vec3> = normals.iter().chain(mirrored_normals).copied().collect();
            let near_all = Neighbours::new(&all);
            let bounds = bounds(&all);
            reconstruct::reconstruct(&all, &all_normals, &near_all, &eyes, bounds, &settings)
        }
        None => reconstruct::reconstruct(&points, &normals, &near, &eyes, (lo, hi), &settings),
    };
    lap("reconstruct");
    let raw = seen_pieces(mesh, &near);
    lap("pieces");
    if raw.triangles.is_empty() {
        return Err(LoadError::new(
            LoadErrorKind::NoVolume,
            "the reconstruction enclosed no volume: the points do not bound a solid",
        ));
    }
    warnings.push(
        "the centre of mass is the reconstructed solid's centroid: an estimate from what the \
         camera saw; send load.com (or com at upload) for the true one"
            .to_owned(),
    );
    let provenance = Provenance {
        surface: "cloud".into(),
        surface_requested: "cloud".into(),
        surface_reason: "reconstructed from the points: the observed part where they lie, the \
                         rest inferred (report.cloud)"
            .into(),
        ..Provenance::default()
    };
    let mut obj = prepare_from(raw, Units::M, warnings, name, None, None, provenance)?;
    lap("prepare");
    let observed = observed_faces(&obj, &near);
    let (distance_mean, distance_p95) = distances(&obj, &points);
    lap("report");
    let areas = &obj.normals.area;
    let seen: f64 = areas
        .iter()
        .zip(&observed)
        .filter(|(_, o)| **o)
        .map(|(a, _)| a)
        .sum();
    let total = obj.surface_area();
    let weights: Vec<f64> = areas
        .iter()
        .zip(&observed)
        .map(|(a, o)| if *o { *a } else { 0.0 })
        .collect();
    obj.report.cloud = Some(CloudReport {
        source: source.to_owned(),
        points_read: read.total,
        dropped_nan: read.non_finite,
        dropped_outliers,
        points_used: points.len(),
        spacing,
        normals: if from_file { "file" } else { "estimated" }.to_owned(),
        orientation: orientation.to_owned(),
        viewpoint: viewpoint.map(|v| [v.x, v.y, v.z]),
        symmetry_plane: completed.as_ref().map(|(plane, ..)| SymmetryPlane {
            point: plane.point.into(),
            normal: plane.normal.into(),
        }),
        cell,
        distance_mean,
        distance_p95,
        observed_fraction: if total > 0.0 { seen / total } else { 0.0 },
    });
    obj.observed = Some(Observed {
        faces: observed,
        sampler: (seen > 0.0).then(|| AliasTable::new(&weights)),
    });
    Ok(obj)
}

enum View {
    Point(Viewpoint),
    Camera(Eye),
}

fn pick(v: &[Vec3], keep: &[bool]) -> Vec<Vec3> {
    v.iter()
        .zip(keep)
        .filter(|(_, k)| **k)
        .map(|(p, _)| *p)
        .collect()
}

fn bounds(points: &[Vec3]) -> (Vec3, Vec3) {
    points.iter().fold(
        (Vec3::repeat(f64::MAX), Vec3::repeat(f64::MIN)),
        |(lo, hi), p| (lo.inf(p), hi.sup(p)),
    )
}

fn inside(v: &Vec3, lo: &Vec3, hi: &Vec3) -> bool {
    (0..3).all(|k| v[k] > lo[k] && v[k] < hi[k])
}

/// Normals a file gave are taken as oriented; estimated ones are oriented outward.
fn orient_outward(
    points: &[Vec3],
    normals: &mut [Vec3],
    hoods: &[Vec<(usize, f64)>],
    from_file: bool,
) {
    if !from_file {
        normals::outward(points, normals, hoods);
    }
}

/// Refuses a cloud whose points lie on one plane: its thinnest spread (the standard
/// deviation across its best plane) under 1.5 mm.
fn check_volume(points: &[Vec3]) -> Result<(), LoadError> {
    let n = points.len() as f64;
    let c = points.iter().fold(Vec3::zeros(), |s, p| s + p) / n;
    let cov = points.iter().fold(Matrix3::zeros(), |m, p| {
        let d = p - c;
        m + d * d.transpose()
    }) / n;
    let eig = SymmetricEigen::new(cov);
    let thin = eig.eigenvalues.min().max(0.0).sqrt();
    let wide = eig.eigenvalues.max().max(0.0).sqrt();
    if thin < 1.5e-3 {
        return Err(LoadError::new(
            LoadErrorKind::NoVolume,
            format!(
                "the points lie on one plane: they spread {} across it and {} out of it, so \
                 they bound no volume (a single view of a flat face)",
                human(wide),
                human(thin)
            ),
        ));
    }
    Ok(())
}

/// The reconstruction's pieces (joined by shared vertices) with at least 5% as many
/// vertices near a point as the best seen one: a piece that hardly touches the points
/// is a leftover outlier's blob, or a pocket a few stray normals made.
fn seen_pieces(mesh: reconstruct::Reconstruction, near: &Neighbours) -> super::mesh::RawMesh {
    let near_point: Vec<bool> = mesh
        .vertices
        .par_iter()
        .map(|v| near.nearest_one(&Vec3::from(*v)).1 <= OBSERVED_WITHIN)
        .collect();
    let n = mesh.vertices.len();
    let mut parent: Vec<u32> = (0..n as u32).collect();
    fn root(parent: &mut [u32], mut i: u32) -> u32 {
        while parent[i as usize] != i {
            parent[i as usize] = parent[parent[i as usize] as usize];
            i = parent[i as usize];
        }
        i
    }
    for t in &mesh.triangles {
        let a = root(&mut parent, t[0]);
        for &v in &t[1..] {
            let b = root(&mut parent, v);
            if a != b {
                parent[b as usize] = a;
            }
        }
    }
    let mut count = vec![0usize; n];
    for v in 0..n as u32 {
        if near_point[v as usize] {
            let r = root(&mut parent, v);
            count[r as usize] += 1;
        }
    }
    let roots: Vec<u32> = mesh
        .triangles
        .iter()
        .map(|t| root(&mut parent, t[0]))
        .collect();
    let largest = count.iter().copied().max().unwrap_or(0);
    let triangles = mesh
        .triangles
        .iter()
        .zip(&roots)
        .filter(|(_, r)| count[**r as usize] * 20 >= largest)
        .map(|(t, _)| *t)
        .collect();
    super::mesh::RawMesh {
        vertices: mesh.vertices,
        triangles,
    }
}

/// Per face of `obj`: whether its centre lies within [`OBSERVED_WITHIN`] of a point.
fn observed_faces(obj: &PreparedObject, near: &Neighbours) -> Vec<bool> {
    let (verts, tris) = obj.mesh();
    tris.par_iter()
        .map(|t| {
            let c = t.iter().fold(Vec3::zeros(), |s, &i| s + verts[i as usize]) / 3.0;
            near.nearest_one(&c).1 <= OBSERVED_WITHIN
        })
        .collect()
}

/// Mean and 95th percentile of the distance from the points to the surface, over at
/// most 20,000 points at an even stride.
fn distances(obj: &PreparedObject, points: &[Vec3]) -> (f64, f64) {
    let stride = points.len().div_ceil(20_000).max(1);
    let mut d: Vec<f64> = points
        .par_iter()
        .step_by(stride)
        .map(|p| (obj.project(p).position - p).norm())
        .collect();
    d.sort_by(f64::total_cmp);
    let mean = d.iter().sum::<f64>() / d.len().max(1) as f64;
    let p95 = d
        .get((d.len() * 95 / 100).min(d.len().saturating_sub(1)))
        .copied()
        .unwrap_or(0.0);
    (mean, p95)
}

impl PreparedObject {
    /// For an object built from a cloud: whether face `face` was seen (`None` for a
    /// mesh, whose every face is given).
    pub fn face_observed(&self, face: u32) -> Option<bool> {
        self.observed
            .as_ref()
            .and_then(|o| o.faces.get(face as usize).copied())
    }

    /// For an object built from a cloud: per face, whether the points saw it.
    pub fn observed_faces(&self) -> Option<&[bool]> {
        self.observed.as_ref().map(|o| o.faces.as_slice())
    }

    /// An area-uniform point of the observed surface (of the whole surface for a mesh,
    /// or a cloud whose reconstruction kept no observed face).
    pub fn sample_observed_point(&self, rng: &mut impl rand::Rng) -> super::SurfacePoint {
        match self.observed.as_ref().and_then(|o| o.sampler.as_ref()) {
            Some(table) => {
                let f = table.sample(rng);
                let (u, v) = super::prepared::unit_triangle(rng);
                self.point_on(f, u, v)
            }
            None => self.sample_point(rng),
        }
    }

    /// Whether this object was reconstructed from a cloud.
    pub fn from_cloud(&self) -> bool {
        self.observed.is_some()
    }
}

/// The inliers of `points` and their oriented normals, toward `eye` or outward: what
/// reconstruction starts from, for tests to judge.
#[doc(hidden)]
pub fn oriented_normals(points: &[Vec3], eye: Option<Vec3>) -> (Vec<Vec3>, Vec<Vec3>) {
    let near = Neighbours::new(points);
    let keep = neighbours::inliers(points, &near);
    let points = pick(points, &keep);
    let near = Neighbours::new(&points);
    let hoods = normals::neighbourhoods(&points, &near);
    let mut n = normals::estimate(&points, &hoods);
    match eye {
        Some(e) => normals::toward(&points, &mut n, &e),
        None => normals::outward(&points, &mut n, &hoods),
    }
    (points, n)
}

/// What a stored cloud upload was sent with, beside its files: enough to rebuild it.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CloudParams {
    /// The camera's origin (m, planning frame) given with the upload.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub viewpoint: Option<[f64; 3]>,
    /// `viewpoint=outward`: merged from several cameras.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub outward: bool,
    /// For a depth image: its scale, intrinsics and camera pose.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth: Option<DepthParams>,
}

/// A depth image's parameters.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DepthParams {
    /// Metres per unit.
    pub depth_scale: f64,
    /// Pixels.
    pub intrinsics: Intrinsics,
    /// Camera to planning frame (OpenCV axes); absent: the identity.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub camera_pose: Option<CameraPose>,
}

/// A camera's pose in the planning frame.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraPose {
    /// Metres.
    pub position: [f64; 3],
    /// Unit quaternion `[x, y, z, w]`.
    pub quaternion: [f64; 4],
}

impl CameraPose {
    /// The isometry, or what is wrong with the quaternion.
    pub fn isometry(&self) -> Result<nalgebra::Isometry3<f64>, LoadError> {
        let [x, y, z, w] = self.quaternion;
        let q = nalgebra::Quaternion::new(w, x, y, z);
        let n = q.norm();
        let finite = self
            .position
            .iter()
            .chain(&self.quaternion)
            .all(|v| v.is_finite());
        if !finite || (n - 1.0).abs() > 1e-3 {
            return Err(LoadError::new(
                LoadErrorKind::BadCamera,
                format!(
                    "the quaternion {:?} has norm {n:.4}; it must be a unit quaternion [x, y, z, w] \
                     and the position finite",
                    self.quaternion
                ),
            )
            .at("camera_pose"));
        }
        Ok(nalgebra::Isometry3::from_parts(
            nalgebra::Translation3::from(Vec3::from(self.position)),
            nalgebra::UnitQuaternion::from_quaternion(q),
        ))
    }
}

/// A cloud upload's file names in the store.
pub const DEPTH_FILE: &str = "depth.png";
/// The mask's.
pub const MASK_FILE: &str = "mask.png";

/// Builds the object of a stored or uploaded cloud: `files` holds the cloud file (any
/// name) or [`DEPTH_FILE`] and perhaps [`MASK_FILE`].
pub fn prepare_upload(
    format: Option<CloudFormat>,
    files: &std::collections::BTreeMap<String, Vec<u8>>,
    params: &CloudParams,
    units: Units,
    name: &str,
) -> Result<PreparedObject, LoadError> {
    let viewpoint = if params.outward {
        Some(Viewpoint::Outward)
    } else {
        params
            .viewpoint
            .map(|v| Viewpoint::At(Vec3::from(v) * units.metres_per_unit()))
    };
    match (format, &params.depth) {
        (Some(format), _) => {
            let bytes = files.values().next().map(Vec::as_slice).unwrap_or_default();
            prepare(
                &Sensed::File {
                    format,
                    bytes,
                    units,
                    viewpoint,
                },
                name,
            )
        }
        (None, Some(d)) => {
            let png = files.get(DEPTH_FILE).map(Vec::as_slice).unwrap_or_default();
            let camera_pose = match &d.camera_pose {
                Some(p) => p.isometry()?,
                None => nalgebra::Isometry3::identity(),
            };
            let image = DepthImage {
                png,
                scale: d.depth_scale,
                intrinsics: d.intrinsics,
                camera_pose,
                mask: files.get(MASK_FILE).map(Vec::as_slice),
            };
            prepare(&Sensed::Depth(image), name)
        }
        (None, None) => Err(LoadError::new(
            LoadErrorKind::BadDepth,
            "a depth upload needs its intrinsics",
        )),
    }
}
