//! A scene in the object's frame, for one request: what the clearance checks run on.
//!
//! Placing it:
//! - each obstacle's pose is composed with the inverse of `object_pose`, so the hand's
//!   pieces (planned in the object frame) are tested without moving them;
//! - a `scene.objects` entry that is the grasped object itself (the same object, its
//!   centre within a quarter of its bounding radius of the grasped one's) is skipped;
//! - cloud cells within two voxels of the object's surface, or inside it, are dropped:
//!   the camera saw the object there, and those points are not obstacles;
//! - the object may touch an obstacle (a part rests on its table) but not sink into it
//!   by more than the clearance: that is an [`Overlap`], the poses are wrong.

use super::distance::{Piece, cylinder_frame, distance, ppose, pvec};
use super::sweep::SweptHull;
use super::{Scene, Shape};
use crate::force::Vec3;
use crate::object::PreparedObject;
use nalgebra::{Isometry3, Point3};
use parry3d_f64::math::{Pose as PPose, Vector as PVec};
use parry3d_f64::query::{self, ShapeCastOptions};
use parry3d_f64::shape::{Ball, Cuboid, Cylinder};
use std::sync::Arc;

/// The object sinks into an obstacle by more than the clearance.
#[derive(Clone, Debug, PartialEq)]
pub struct Overlap {
    /// The obstacle's label.
    pub obstacle: String,
    /// Its index in the scene.
    pub index: usize,
    /// How deep (m).
    pub depth: f64,
}

/// One obstacle in the object frame.
struct Item {
    /// Index in the scene (what rejections are counted by).
    index: usize,
    /// Obstacle frame -> object frame.
    pose: Isometry3<f64>,
    shape: Shape,
    /// Bounds in the object frame; `None` for a half-space.
    aabb: Option<(Vec3, Vec3)>,
    /// A cloud's cells less those the held object's hull already meets where it
    /// stands: every retreat would pass them over (they are its own surroundings),
    /// so they are dropped once here rather than tested on every retreat.
    for_retreat: Option<Arc<super::Cloud>>,
}

/// A scene placed around one object.
pub struct Placed {
    items: Vec<Item>,
    /// The object's hull as planes, for the retreat through clouds.
    held: Option<SweptHull>,
    labels: Vec<String>,
    clearance: f64,
}

impl Placed {
    /// Places `scene` around `object`, which sits at `object_pose` in the planning frame.
    pub fn new(
        scene: &Scene,
        object: &PreparedObject,
        object_pose: &Isometry3<f64>,
    ) -> Result<Placed, Overlap> {
        let to_object = object_pose.inverse();
        let (lo, hi) = object.aabb();
        let own_centre = object_pose * Point3::from((lo + hi) / 2.0);
        let held = object.convex_hull().map(SweptHull::new);
        let mut items = Vec::with_capacity(scene.obstacles.len());
        for (index, o) in scene.obstacles.iter().enumerate() {
            let pose = to_object * o.pose;
            let shape = match &o.shape {
                Shape::Mesh {
                    object: other,
                    clutter: true,
                } if other.id == object.id => {
                    let (a, b) = other.aabb();
                    let centre = o.pose * Point3::from((a + b) / 2.0);
                    if (centre - own_centre).norm() <= 0.25 * object.bounding_radius() {
                        continue;
                    }
                    o.shape.clone()
                }
                Shape::Cloud(cloud) => {
                    let margin = 2.0 * cloud.voxel();
                    let region = local_bounds(&pose.inverse(), (lo, hi), margin);
                    match cloud.without(region, |p| {
                        let q = (pose * Point3::from(*p)).coords;
                        object.contains(&q) || (object.project(&q).position - q).norm() <= margin
                    }) {
                        Some(kept) => Shape::Cloud(Arc::new(kept)),
                        None => o.shape.clone(),
                    }
                }
                _ => o.shape.clone(),
            };
            let aabb = bounds(&shape).map(|b| local_bounds(&pose, b, 0.0));
            let for_retreat = match (&shape, &held) {
                (Shape::Cloud(cloud), Some(hull)) => {
                    let grow = cloud.cell_radius();
                    let region = local_bounds(&pose.inverse(), (lo, hi), grow);
                    let kept = cloud.without(region, |p| {
                        hull.holds(&(pose * Point3::from(*p)).coords, grow)
                    });
                    Some(kept.map_or_else(|| cloud.clone(), Arc::new))
                }
                _ => None,
            };
            let item = Item {
                index,
                pose,
                shape,
                aabb,
                for_retreat,
            };
            if let Some(depth) = overlap_depth(&item, object)
                && depth > scene.clearance
            {
                return Err(Overlap {
                    obstacle: o.label.clone(),
                    index,
                    depth,
                });
            }
            items.push(item);
        }
        // The cheap shapes first: a plane or a box refuses most poses it refuses
        // before a mesh's or a cloud's costlier test runs (a refusal is counted at the
        // first obstacle met, so this order is also the answer's).
        items.sort_by_key(|item| (cost_class(&item.shape), item.index));
        Ok(Placed {
            items,
            held,
            labels: scene.obstacles.iter().map(|o| o.label.clone()).collect(),
            clearance: scene.clearance,
        })
    }

    /// The distance the hand keeps (m).
    pub fn clearance(&self) -> f64 {
        self.clearance
    }

    /// Obstacle `index`'s label.
    pub fn label(&self, index: usize) -> &str {
        self.labels.get(index).map_or("", String::as_str)
    }

    /// Obstacles in the scene (skipped ones included: indices are the scene's).
    pub fn len(&self) -> usize {
        self.labels.len()
    }

    /// Whether the scene had no obstacle.
    pub fn is_empty(&self) -> bool {
        self.labels.is_empty()
    }

    /// The first piece (object frame) within the clearance of an obstacle: `(piece,
    /// obstacle)`. Obstacles whose bounds are farther than the clearance from all the
    /// pieces' bounds are passed over before any exact test.
    pub fn blocked(&self, pieces: &[Piece]) -> Option<(usize, usize)> {
        let reach = self.clearance;
        let all = union(pieces.iter().map(|p| p.aabb(reach)))?;
        for item in &self.items {
            if item.aabb.is_some_and(|b| !meets(&b, &all)) {
                continue;
            }
            let inverse = item.pose.inverse();
            for (k, piece) in pieces.iter().enumerate() {
                if item.aabb.is_some_and(|b| !meets(&b, &piece.aabb(reach))) {
                    continue;
                }
                if distance(&piece.moved(&inverse), &item.shape, reach).is_some() {
                    return Some((k, item.index));
                }
            }
        }
        None
    }

    /// The nearest obstacle to any of `pieces` (object frame): its distance and index.
    pub fn nearest(&self, pieces: &[Piece]) -> Option<(f64, usize)> {
        // Pairs nearest by their bounds first: a pair whose bounds lie farther apart
        // than the best distance so far cannot improve it (and a mesh's exact distance
        // is the costly one).
        let mut pairs: Vec<(f64, &Item, &Piece)> =
            Vec::with_capacity(self.items.len() * pieces.len());
        for item in &self.items {
            for piece in pieces {
                let bound = item.aabb.map_or(0.0, |b| gap_between(&b, &piece.aabb(0.0)));
                pairs.push((bound, item, piece));
            }
        }
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.index.cmp(&b.1.index)));
        let mut best: Option<(f64, usize)> = None;
        for (bound, item, piece) in pairs {
            if best.is_some_and(|(b, _)| bound >= b) {
                break;
            }
            let local = piece.moved(&item.pose.inverse());
            if let Some(d) = distance(&local, &item.shape, f64::INFINITY)
                && best.is_none_or(|(b, i)| d < b || (d == b && item.index < i))
            {
                best = Some((d, item.index));
            }
        }
        best
    }

    /// The first obstacle the object, held and moved by `motion` (object frame), would
    /// run into. It may start touching an obstacle it moves away from (a part lifted off
    /// its table); it is checked with its convex hull, which covers it.
    pub fn retreat_blocked(&self, object: &PreparedObject, motion: &Vec3) -> Option<usize> {
        let hull = object.convex_hull()?;
        let length = motion.norm();
        if !(length > 0.0) {
            return None;
        }
        let (lo, hi) = object.aabb();
        let swept = (lo.inf(&(lo + motion)), hi.sup(&(hi + motion)));
        let options = ShapeCastOptions {
            max_time_of_impact: 1.0,
            target_distance: 0.0,
            stop_at_penetration: false,
            compute_impact_geometry_on_penetration: false,
        };
        let cast = |pose: &Isometry3<f64>, shape: &dyn parry3d_f64::shape::Shape| {
            query::cast_shapes(
                &PPose::IDENTITY,
                pvec(motion),
                hull,
                &ppose(pose),
                PVec::ZERO,
                shape,
                options,
            )
            .ok()
            .flatten()
            .is_some()
        };
        for item in &self.items {
            if item.aabb.is_some_and(|b| !meets(&b, &swept)) {
                continue;
            }
            let hit = match &item.shape {
                Shape::Plane { normal, point } => {
                    let n = item.pose.rotation * normal;
                    let p = item.pose * Point3::from(*point);
                    let rate = n.dot(motion);
                    let start = hull
                        .points()
                        .iter()
                        .map(|v| n.dot(&(Vec3::new(v.x, v.y, v.z) - p.coords)))
                        .fold(f64::INFINITY, f64::min);
                    rate < -1e-12 && start + rate < 0.0
                }
                Shape::Box { half } => cast(&item.pose, &Cuboid::new(pvec(half))),
                Shape::Sphere { radius } => cast(&item.pose, &Ball::new(*radius)),
                Shape::Cylinder {
                    radius,
                    half_height,
                } => cast(
                    &(item.pose * cylinder_frame()),
                    &Cylinder::new(*half_height, *radius),
                ),
                // The other's hull first: what misses the hull misses the mesh, and
                // hull against hull is one GJK cast, not one a triangle.
                Shape::Mesh { object: other, .. } => {
                    other.convex_hull().is_none_or(|h| cast(&item.pose, h))
                        && cast(&item.pose, other.trimesh())
                }
                Shape::Cloud(cloud) => self.held.as_ref().is_some_and(|h| {
                    let cells = item.for_retreat.as_ref().unwrap_or(cloud);
                    cloud_meets_hull(cells, &item.pose, h, motion, swept)
                }),
            };
            if hit {
                return Some(item.index);
            }
        }
        None
    }
}

/// Whether an occupied cell of `cloud` (cloud frame, `pose` into the object frame)
/// lies in the path of the held object's hull moved by `motion` (each cell as the ball
/// that holds it). Cells the hull already meets at the start are the object's own
/// surroundings, not in the way.
fn cloud_meets_hull(
    cloud: &super::Cloud,
    pose: &Isometry3<f64>,
    hull: &SweptHull,
    motion: &Vec3,
    swept: (Vec3, Vec3),
) -> bool {
    let grow = cloud.cell_radius();
    let region = local_bounds(&pose.inverse(), swept, grow);
    let sweep = hull.along(motion, grow);
    // A brick none of whose points can meet the sweep is passed over whole.
    cloud.bricks_near(region).any(|(centre, radius, points)| {
        sweep.may_meet_ball(&(pose * Point3::from(centre)).coords, radius)
            && points.iter().any(|p| {
                (0..3).all(|k| p[k] >= region.0[k] && p[k] <= region.1[k])
                    && sweep.meets(&(pose * Point3::from(*p)).coords)
            })
    })
}

/// How deep the object sinks into the obstacle (m); `None` when it does not, or for a
/// cloud (whose cells near the object were dropped).
fn overlap_depth(item: &Item, object: &PreparedObject) -> Option<f64> {
    let (vertices, _) = object.mesh();
    match &item.shape {
        Shape::Plane { normal, point } => {
            let n = item.pose.rotation * normal;
            let p = item.pose * Point3::from(*point);
            let deepest = vertices
                .iter()
                .map(|v| n.dot(&(v - p.coords)))
                .fold(f64::INFINITY, f64::min);
            (deepest < 0.0).then_some(-deepest)
        }
        Shape::Cloud(_) => None,
        shape => {
            if item.aabb.is_some_and(|b| !meets(&b, &object.aabb())) {
                return None;
            }
            let contact = |pose: &Isometry3<f64>, other: &dyn parry3d_f64::shape::Shape| {
                query::contact(&PPose::IDENTITY, object.trimesh(), &ppose(pose), other, 0.0)
                    .ok()
                    .flatten()
            };
            let contact = match shape {
                Shape::Box { half } => contact(&item.pose, &Cuboid::new(pvec(half))),
                Shape::Sphere { radius } => contact(&item.pose, &Ball::new(*radius)),
                Shape::Cylinder {
                    radius,
                    half_height,
                } => contact(
                    &(item.pose * cylinder_frame()),
                    &Cylinder::new(*half_height, *radius),
                ),
                Shape::Mesh { object: o, .. } => contact(&item.pose, o.trimesh()),
                _ => None,
            }?;
            (contact.dist < 0.0).then_some(-contact.dist)
        }
    }
}

/// The order the checks visit obstacles in: analytic shapes, meshes, clouds.
fn cost_class(shape: &Shape) -> u8 {
    match shape {
        Shape::Plane { .. } | Shape::Box { .. } | Shape::Sphere { .. } | Shape::Cylinder { .. } => {
            0
        }
        Shape::Mesh { .. } => 1,
        Shape::Cloud(_) => 2,
    }
}

/// A shape's bounds in its own frame; `None` for a half-space.
fn bounds(shape: &Shape) -> Option<(Vec3, Vec3)> {
    match shape {
        Shape::Box { half } => Some((-half, *half)),
        Shape::Sphere { radius } => Some((Vec3::repeat(-radius), Vec3::repeat(*radius))),
        Shape::Cylinder {
            radius,
            half_height,
        } => {
            let h = Vec3::new(*radius, *radius, *half_height);
            Some((-h, h))
        }
        Shape::Plane { .. } => None,
        Shape::Mesh { object, .. } => Some(object.aabb()),
        // An empty cloud: bounds that meet nothing.
        Shape::Cloud(c) => Some(
            c.aabb()
                .unwrap_or((Vec3::repeat(f64::MAX), Vec3::repeat(f64::MAX))),
        ),
    }
}

/// The axis-aligned bounds, in the frame `pose` maps into, of the box `b` (`pose`'s
/// own frame) grown by `margin`.
fn local_bounds(pose: &Isometry3<f64>, b: (Vec3, Vec3), margin: f64) -> (Vec3, Vec3) {
    let piece = Piece {
        pose: pose
            * Isometry3::translation(
                (b.0.x + b.1.x) / 2.0,
                (b.0.y + b.1.y) / 2.0,
                (b.0.z + b.1.z) / 2.0,
            ),
        half: (b.1 - b.0) / 2.0,
    };
    piece.aabb(margin)
}

/// The distance between two axis-aligned boxes (0 when they meet).
fn gap_between(a: &(Vec3, Vec3), b: &(Vec3, Vec3)) -> f64 {
    (0..3)
        .map(|k| (a.0[k] - b.1[k]).max(b.0[k] - a.1[k]).max(0.0).powi(2))
        .sum::<f64>()
        .sqrt()
}

fn meets(a: &(Vec3, Vec3), b: &(Vec3, Vec3)) -> bool {
    (0..3).all(|k| a.0[k] <= b.1[k] && b.0[k] <= a.1[k])
}

fn union(boxes: impl Iterator<Item = (Vec3, Vec3)>) -> Option<(Vec3, Vec3)> {
    boxes.reduce(|a, b| (a.0.inf(&b.0), a.1.sup(&b.1)))
}
