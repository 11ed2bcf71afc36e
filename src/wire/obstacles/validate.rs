//! A scene's JSON into [`crate::scene::Scene`]: every error names its pointer; meshes
//! are looked up through the caller's `mesh` (the service's catalog), so an unknown id
//! is the caller's 404.

use super::{ObstacleSpec, PlaceSpec, PointsShape, SceneSpec, label};
use crate::force::Vec3;
use crate::object::PreparedObject;
use crate::scene::{Cloud, DEFAULT_CLEARANCE, DEFAULT_VOXEL, Obstacle, Scene, Shape};
use crate::wire::WireError;
use crate::wire::check::{finite, finite_vec3, isometry_at};
use base64::Engine;
use nalgebra::Isometry3;
use std::sync::Arc;

/// The most cloud points a scene may hold unless the service says otherwise.
pub const DEFAULT_MAX_SCENE_POINTS: usize = 1_000_000;

/// Why a scene could not be built: the request's mistake, or the mesh lookup's failure
/// (which the caller answers as its own).
#[derive(Debug)]
pub enum SceneFail<E> {
    /// A value of the scene (at its pointer).
    Request(WireError),
    /// The lookup of a `mesh.object` or `objects[i].object`.
    Lookup(E),
}

impl<E> From<WireError> for SceneFail<E> {
    fn from(e: WireError) -> Self {
        SceneFail::Request(e)
    }
}

/// Validates `spec` (given at pointer `at`) into a scene; `mesh(id, pointer)` looks up
/// each object a mesh or clutter entry names.
pub fn build<E>(
    spec: &SceneSpec,
    at: &str,
    max_points: usize,
    mesh: &mut dyn FnMut(&str, &str) -> Result<Arc<PreparedObject>, E>,
) -> Result<Scene, SceneFail<E>> {
    let clearance = match spec.clearance {
        None => DEFAULT_CLEARANCE,
        Some(c) => {
            let c = finite(&format!("{at}/clearance"), c)?;
            if c < 0.0 {
                return Err(WireError::invalid(
                    format!("{at}/clearance"),
                    format!("must be >= 0 (metres), got {c}"),
                )
                .into());
            }
            c
        }
    };
    let mut points_left = max_points;
    let mut obstacles = Vec::with_capacity(spec.obstacles.len() + spec.objects.len());
    for (i, o) in spec.obstacles.iter().enumerate() {
        let here = format!("{at}/obstacles/{i}");
        let pose = place(&here, o.pose.as_ref())?;
        let shape = shape(o, &here, &mut points_left, max_points, mesh)?;
        obstacles.push(Obstacle {
            label: label(o.name.as_deref(), &format!("obstacles/{i}")),
            place: format!("/obstacles/{i}"),
            pose,
            shape,
        });
    }
    for (j, c) in spec.objects.iter().enumerate() {
        let here = format!("{at}/objects/{j}");
        let pose = place(&here, c.pose.as_ref())?;
        let object = mesh(&c.object, &format!("{here}/object")).map_err(SceneFail::Lookup)?;
        obstacles.push(Obstacle {
            label: label(c.name.as_deref(), &format!("objects/{j}")),
            place: format!("/objects/{j}"),
            pose,
            shape: Shape::Mesh {
                object,
                clutter: true,
            },
        });
    }
    Ok(Scene {
        obstacles,
        clearance,
    })
}

fn place(at: &str, pose: Option<&PlaceSpec>) -> Result<Isometry3<f64>, WireError> {
    match pose {
        None => Ok(Isometry3::identity()),
        Some(p) => isometry_at(&format!("{at}/pose"), &p.position, &p.quaternion),
    }
}

/// A length that must be finite and > 0.
fn length(at: String, v: f64) -> Result<f64, WireError> {
    let v = finite(&at, v)?;
    if v <= 0.0 {
        return Err(WireError::invalid(
            at,
            format!("must be > 0 (metres), got {v}"),
        ));
    }
    Ok(v)
}

fn shape<E>(
    o: &ObstacleSpec,
    at: &str,
    points_left: &mut usize,
    max_points: usize,
    mesh: &mut dyn FnMut(&str, &str) -> Result<Arc<PreparedObject>, E>,
) -> Result<Shape, SceneFail<E>> {
    let given: Vec<&str> = [
        ("box", o.cuboid.is_some()),
        ("cylinder", o.cylinder.is_some()),
        ("sphere", o.sphere.is_some()),
        ("plane", o.plane.is_some()),
        ("mesh", o.mesh.is_some()),
        ("points", o.points.is_some()),
    ]
    .iter()
    .filter(|(_, g)| *g)
    .map(|(n, _)| *n)
    .collect();
    if given.len() != 1 {
        return Err(WireError::invalid(
            at,
            format!(
                "an obstacle has exactly one shape (box, cylinder, sphere, plane, mesh or points); {}",
                if given.is_empty() {
                    "it has none".to_owned()
                } else {
                    format!("it has {}", given.join(" and "))
                }
            ),
        )
        .into());
    }
    if let Some(b) = &o.cuboid {
        let mut half = Vec3::zeros();
        for k in 0..3 {
            half[k] = length(format!("{at}/box/size/{k}"), b.size[k])? / 2.0;
        }
        return Ok(Shape::Box { half });
    }
    if let Some(c) = &o.cylinder {
        return Ok(Shape::Cylinder {
            radius: length(format!("{at}/cylinder/radius"), c.radius)?,
            half_height: length(format!("{at}/cylinder/height"), c.height)? / 2.0,
        });
    }
    if let Some(s) = &o.sphere {
        return Ok(Shape::Sphere {
            radius: length(format!("{at}/sphere/radius"), s.radius)?,
        });
    }
    if let Some(p) = &o.plane {
        let normal = finite_vec3(&format!("{at}/plane/normal"), &p.normal)?;
        let point = finite_vec3(&format!("{at}/plane/point"), &p.point)?;
        let n = normal.norm();
        if !(n > 1e-12) {
            return Err(WireError::invalid(
                format!("{at}/plane/normal"),
                "must not be zero: it says which side is free",
            )
            .into());
        }
        return Ok(Shape::Plane {
            normal: normal / n,
            point,
        });
    }
    if let Some(m) = &o.mesh {
        let object = mesh(&m.object, &format!("{at}/mesh/object")).map_err(SceneFail::Lookup)?;
        return Ok(Shape::Mesh {
            object,
            clutter: false,
        });
    }
    let p = o.points.as_ref().expect("one shape is given");
    Ok(Shape::Cloud(Arc::new(cloud(
        p,
        &format!("{at}/points"),
        points_left,
        max_points,
    )?)))
}

/// The cloud of `points` (at pointer `at`), counted against what the scene has left.
fn cloud(
    p: &PointsShape,
    at: &str,
    points_left: &mut usize,
    max_points: usize,
) -> Result<Cloud, WireError> {
    let voxel = match p.voxel {
        None => DEFAULT_VOXEL,
        Some(v) => length(format!("{at}/voxel"), v)?,
    };
    let mut over = |n: usize, field: &str| {
        if n > *points_left {
            return Err(WireError::too_large(
                format!("{at}/{field}"),
                format!(
                    "the scene's clouds hold more than the {max_points} points this service takes \
                     (--max-scene-points); voxelise or crop the cloud first"
                ),
            ));
        }
        *points_left -= n;
        Ok(())
    };
    let points: Vec<Vec3> = match (&p.points, &p.points_f32) {
        (Some(list), None) => {
            over(list.len(), "points")?;
            list.iter()
                .enumerate()
                .map(|(i, v)| finite_vec3(&format!("{at}/points/{i}"), v))
                .collect::<Result<_, _>>()?
        }
        (None, Some(text)) => {
            let field = format!("{at}/points_f32");
            // Four base64 characters carry three bytes: count before decoding.
            over(text.len() / 4 * 3 / 12, "points_f32")?;
            let bytes = base64::engine::general_purpose::STANDARD
                .decode(text.trim())
                .map_err(|e| WireError::invalid(&field, format!("is not base64: {e}")))?;
            if bytes.len() % 12 != 0 {
                return Err(WireError::invalid(
                    &field,
                    format!(
                        "holds {} bytes, not a whole number of (x, y, z) triples of 32-bit little-endian floats (12 bytes each)",
                        bytes.len()
                    ),
                ));
            }
            let mut out = Vec::with_capacity(bytes.len() / 12);
            for (i, triple) in bytes.chunks_exact(12).enumerate() {
                let v: [f64; 3] = std::array::from_fn(|k| {
                    f32::from_le_bytes(triple[4 * k..4 * k + 4].try_into().expect("4 bytes")) as f64
                });
                if !v.iter().all(|x| x.is_finite()) {
                    return Err(WireError::invalid(
                        &field,
                        format!("point {i} is not finite: {v:?}"),
                    ));
                }
                out.push(Vec3::from(v));
            }
            out
        }
        (Some(_), Some(_)) => {
            return Err(WireError::invalid(
                at,
                "give the points either as points or as points_f32, not both",
            ));
        }
        (None, None) => {
            return Err(WireError::invalid(
                at,
                "needs points ([[x, y, z], ...]) or points_f32 (base64 of (x, y, z) triples of 32-bit little-endian floats)",
            ));
        }
    };
    Ok(Cloud::voxelise(points, voxel))
}
