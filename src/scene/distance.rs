//! Distances between an oriented box (a piece of the hand) and each kind of obstacle:
//! exact for planes and points, parry3d's GJK for the convex shapes, parry3d's BVH
//! queries for meshes (with an inside test, since a mesh is a surface to parry).

use super::Shape;
use crate::force::Vec3;
use crate::object;
use nalgebra::Isometry3;
use parry3d_f64::math::{Pose as PPose, Rot3, Vector as PVec};
use parry3d_f64::query;
use parry3d_f64::shape::{Ball, Cuboid, Cylinder};

/// An oriented box: a palm, a finger, or one of them swept along its own Z.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Piece {
    /// Box frame -> the frame the box is given in; the box is centred on its origin.
    pub pose: Isometry3<f64>,
    /// Half extents along the box's X, Y, Z (m).
    pub half: Vec3,
}

impl Piece {
    /// The same box in another frame: `to` maps this box's frame into it.
    pub fn moved(&self, to: &Isometry3<f64>) -> Piece {
        Piece {
            pose: to * self.pose,
            half: self.half,
        }
    }

    /// The 8 corners.
    pub fn corners(&self) -> [Vec3; 8] {
        std::array::from_fn(|k| {
            let s = |bit: usize| if k & (1 << bit) == 0 { -1.0 } else { 1.0 };
            let local = Vec3::new(s(0) * self.half.x, s(1) * self.half.y, s(2) * self.half.z);
            self.pose * nalgebra::Point3::from(local)
        })
        .map(|p| p.coords)
    }

    /// The axis-aligned bounds of the box grown by `margin`.
    pub fn aabb(&self, margin: f64) -> (Vec3, Vec3) {
        let reach = self.pose.rotation.to_rotation_matrix().matrix().abs() * self.half
            + Vec3::repeat(margin);
        let c = self.pose.translation.vector;
        (c - reach, c + reach)
    }

    /// Distance from the solid box to point `p` (0 inside).
    pub fn distance_to(&self, p: &Vec3) -> f64 {
        let q = self
            .pose
            .inverse_transform_point(&nalgebra::Point3::from(*p));
        let out = Vec3::new(
            (q.x.abs() - self.half.x).max(0.0),
            (q.y.abs() - self.half.y).max(0.0),
            (q.z.abs() - self.half.z).max(0.0),
        );
        out.norm()
    }
}

/// A nalgebra isometry as parry3d's pose.
pub(super) fn ppose(iso: &Isometry3<f64>) -> PPose {
    let t = iso.translation.vector;
    let q = iso.rotation.coords;
    PPose::from_parts(
        PVec::new(t.x, t.y, t.z),
        Rot3::from_xyzw(q.x, q.y, q.z, q.w),
    )
}

/// A vector as parry3d's.
pub(super) fn pvec(v: &Vec3) -> PVec {
    PVec::new(v.x, v.y, v.z)
}

/// parry3d's cylinder runs along Y; ours along Z: this turns parry's frame into ours.
pub(super) fn cylinder_frame() -> Isometry3<f64> {
    Isometry3::rotation(Vec3::x() * std::f64::consts::FRAC_PI_2)
}

/// The distance from `piece` (obstacle frame) to the obstacle `shape`, when it is less
/// than `cap` (`f64::INFINITY`: always); `None` when it is not.
pub(super) fn distance(piece: &Piece, shape: &Shape, cap: f64) -> Option<f64> {
    let cuboid = Cuboid::new(pvec(&piece.half));
    let at = ppose(&piece.pose);
    let convex = |pose: PPose, other: &dyn parry3d_f64::shape::Shape| {
        query::distance(&at, &cuboid, &pose, other)
            .ok()
            .map(|d| d.distance)
    };
    let d = match shape {
        Shape::Plane { normal, point } => piece
            .corners()
            .iter()
            .map(|c| normal.dot(&(c - point)))
            .fold(f64::INFINITY, f64::min)
            .max(0.0),
        Shape::Box { half } => convex(PPose::IDENTITY, &Cuboid::new(pvec(half)))?,
        Shape::Sphere { radius } => convex(PPose::IDENTITY, &Ball::new(*radius))?,
        Shape::Cylinder {
            radius,
            half_height,
        } => convex(
            ppose(&cylinder_frame()),
            &Cylinder::new(*half_height, *radius),
        )?,
        Shape::Mesh { object, .. } => {
            let mesh = object.trimesh();
            let near = if cap.is_finite() {
                // Within `cap` of the mesh: the box grown by `cap` along its own axes
                // meets a triangle. The grown box holds every point within `cap` of the
                // box, and a little more at its edges and corners (up to √3·cap at a
                // corner): conservative, and a separating-axis test on the triangles
                // near the box rather than GJK on every triangle its bounds reach.
                object::overlap::box_hits_mesh(mesh, &piece.pose, &(piece.half + Vec3::repeat(cap)))
                    .then_some(0.0)
            } else {
                // parry's distance to a composite shape walks its BVH nearest first.
                query::distance(&at, &cuboid, &PPose::IDENTITY, mesh)
                    .ok()
                    .map(|d| d.distance)
            };
            // A box wholly inside the mesh meets no triangle: test its centre, when it
            // lies within the mesh's bounds (the costlier query, so the last).
            let centre = piece.pose.translation.vector;
            let (lo, hi) = object.aabb();
            let within = (0..3).all(|k| centre[k] >= lo[k] && centre[k] <= hi[k]);
            match near {
                Some(d) => d,
                None if within && object.contains(&centre) => 0.0,
                None => return None,
            }
        }
        Shape::Cloud(cloud) => {
            if cap.is_finite() {
                return cloud.within(piece, cap).then_some(0.0);
            }
            cloud.nearest(piece)?
        }
    };
    (d < cap).then_some(d)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_box_at(x: f64) -> Piece {
        Piece {
            pose: Isometry3::translation(x, 0.0, 0.0),
            half: Vec3::repeat(0.5),
        }
    }

    #[test]
    fn each_convex_shape_is_measured_from_its_surface() {
        let shapes = [
            (
                Shape::Box {
                    half: Vec3::repeat(1.0),
                },
                1.0,
            ),
            (Shape::Sphere { radius: 1.0 }, 1.0),
            // Along X the cylinder (axis Z) reaches its radius.
            (
                Shape::Cylinder {
                    radius: 1.0,
                    half_height: 5.0,
                },
                1.0,
            ),
            (
                Shape::Plane {
                    normal: Vec3::x(),
                    point: Vec3::new(1.0, 0.0, 0.0),
                },
                1.0,
            ),
        ];
        for (shape, reach) in shapes {
            let d = distance(&unit_box_at(reach + 0.5 + 0.25), &shape, f64::INFINITY).unwrap();
            assert!((d - 0.25).abs() < 1e-9, "{d}");
            assert_eq!(
                distance(&unit_box_at(reach + 0.5 + 0.25), &shape, 0.2),
                None
            );
        }
    }

    #[test]
    fn a_cylinder_is_long_along_z() {
        let shape = Shape::Cylinder {
            radius: 0.1,
            half_height: 1.0,
        };
        let above = Piece {
            pose: Isometry3::translation(0.0, 0.0, 1.5),
            half: Vec3::repeat(0.25),
        };
        let d = distance(&above, &shape, f64::INFINITY).unwrap();
        assert!((d - 0.25).abs() < 1e-9, "{d}");
    }
}
