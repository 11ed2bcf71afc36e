//! A scene's obstacles in the answer's glTF, in the planning frame: translucent solids
//! for boxes, cylinders, spheres, meshes and (a square patch of) planes, points for a
//! sensed cloud (its voxel centres). Each obstacle is a node `obstacle_<i>` whose extras
//! carry its name, its shape and the hand poses it refused.

use super::glb::{Geometry, Mode};
use super::{Painter, colours, shapes};
use crate::force::Vec3;
use crate::object::builtin::uv_sphere;
use crate::scene::{Scene, Shape};
use gltf_json::Index;
use nalgebra::{Isometry3, Point3};
use serde_json::json;

/// Segments of a drawn cylinder's rim and of a sphere's rings.
const SEGMENTS: usize = 24;

/// Corners of the box of half extents `half` at `pose`, in `shapes::cuboid`'s order.
fn corners(pose: &Isometry3<f64>, half: &Vec3) -> [Vec3; 8] {
    std::array::from_fn(|k| {
        let s = |bit: usize| if k & (1 << bit) == 0 { -1.0 } else { 1.0 };
        (pose * Point3::new(s(0) * half.x, s(1) * half.y, s(2) * half.z)).coords
    })
}

/// Triangles `(vertices, triangles)` placed by `pose`, flat-shaded.
fn placed(pose: &Isometry3<f64>, vertices: &[Vec3], triangles: &[[u32; 3]]) -> Geometry {
    let tris: Vec<[Vec3; 3]> = triangles
        .iter()
        .map(|t| t.map(|i| (pose * Point3::from(vertices[i as usize])).coords))
        .collect();
    shapes::flat(&tris)
}

/// A solid cylinder along +Z of `pose`.
fn cylinder(pose: &Isometry3<f64>, radius: f64, half_height: f64) -> Geometry {
    let rim = |k: usize, z: f64| {
        let a = k as f64 / SEGMENTS as f64 * std::f64::consts::TAU;
        (pose * Point3::new(radius * a.cos(), radius * a.sin(), z)).coords
    };
    let (top, bottom) = (
        (pose * Point3::new(0.0, 0.0, half_height)).coords,
        (pose * Point3::new(0.0, 0.0, -half_height)).coords,
    );
    let mut tris = Vec::with_capacity(4 * SEGMENTS);
    for k in 0..SEGMENTS {
        let n = (k + 1) % SEGMENTS;
        let (a, b, c, d) = (
            rim(k, -half_height),
            rim(n, -half_height),
            rim(n, half_height),
            rim(k, half_height),
        );
        tris.push([a, b, c]);
        tris.push([a, c, d]);
        tris.push([top, d, c]);
        tris.push([bottom, b, a]);
    }
    shapes::flat(&tris)
}

impl Painter {
    /// The obstacles of `scene` under a node `scene`; `refused[i]` is how many hand poses
    /// obstacle `i` refused (a search's `stats.by_obstacle`; none for a pose check), and
    /// a plane is drawn as a square of side `4 · reach` around `around`.
    pub(super) fn obstacles(
        &mut self,
        scene: &Scene,
        refused: &[u64],
        around: &Vec3,
        reach: f64,
    ) -> Index<gltf_json::Node> {
        let mut children = Vec::with_capacity(scene.obstacles.len());
        let solid = ("obstacle", colours::OBSTACLE);
        for (i, o) in scene.obstacles.iter().enumerate() {
            let name = format!("obstacle_{i}");
            let (mode, geometry, kind) = match &o.shape {
                Shape::Box { half } => (
                    Mode::Triangles,
                    shapes::cuboid(&corners(&o.pose, half)),
                    "box",
                ),
                Shape::Cylinder {
                    radius,
                    half_height,
                } => (
                    Mode::Triangles,
                    cylinder(&o.pose, *radius, *half_height),
                    "cylinder",
                ),
                Shape::Sphere { radius } => {
                    let ball = uv_sphere(*radius, SEGMENTS / 2, SEGMENTS);
                    let vertices: Vec<Vec3> =
                        ball.vertices.iter().map(|v| Vec3::from(*v)).collect();
                    (
                        Mode::Triangles,
                        placed(&o.pose, &vertices, &ball.triangles),
                        "sphere",
                    )
                }
                Shape::Plane { normal, point } => {
                    // A thin slab under the boundary, centred where `around` meets it.
                    let n = o.pose.rotation * normal;
                    let p = (o.pose * Point3::from(*point)).coords;
                    let foot = around - n * n.dot(&(around - p));
                    let rotation = nalgebra::UnitQuaternion::rotation_between(&Vec3::z(), &n)
                        .unwrap_or_else(|| {
                            nalgebra::UnitQuaternion::from_axis_angle(
                                &Vec3::x_axis(),
                                std::f64::consts::PI,
                            )
                        });
                    let slab = Isometry3::from_parts((foot - n * 0.0005).into(), rotation);
                    let half = Vec3::new(2.0 * reach, 2.0 * reach, 0.0005);
                    (
                        Mode::Triangles,
                        shapes::cuboid(&corners(&slab, &half)),
                        "plane",
                    )
                }
                Shape::Mesh { object, .. } => {
                    let (vertices, triangles) = object.mesh();
                    (
                        Mode::Triangles,
                        placed(&o.pose, vertices, triangles),
                        "mesh",
                    )
                }
                Shape::Cloud(cloud) => {
                    let positions: Vec<[f32; 3]> = cloud
                        .points()
                        .iter()
                        .map(|p| {
                            let q = o.pose * Point3::from(*p);
                            [q.x as f32, q.y as f32, q.z as f32]
                        })
                        .collect();
                    let indices = (0..positions.len() as u32).collect();
                    let g = Geometry {
                        positions,
                        normals: Vec::new(),
                        indices,
                    };
                    (Mode::Points, g, "points")
                }
            };
            let colour = if mode == Mode::Points {
                ("obstacle_points", colours::OBSTACLE_POINTS)
            } else {
                solid
            };
            let leaf = self.leaf(&format!("{name}_shape"), mode, &geometry, colour);
            let extras = json!({
                "name": o.label,
                "shape": kind,
                "refused": refused.get(i).copied(),
            });
            children.push(self.group(name, leaf.into_iter().collect(), extras));
        }
        self.group(
            "scene".to_owned(),
            children,
            json!({"clearance": scene.clearance}),
        )
    }
}
