//! Whether a solid oriented box overlaps a triangle of a mesh: the hand's boxes
//! against the grasped object (`hand::collision`) and against a scene's meshes
//! (`scene`).
//!
//! parry's own composite test culls BVH nodes with the box's world AABB, which for a
//! tilted palm box covers most of a nearby object (thousands of triangle tests);
//! culling with the box itself (a separating-axis test on the box's and the node's face
//! axes, exact enough never to drop an overlapping node) keeps it to the triangles near
//! the box.

use crate::force::Vec3;
use nalgebra::{Isometry3, Point3};
use parry3d_f64::math::{Pose as PPose, Vector as PVec};
use parry3d_f64::query::details::intersection_test_cuboid_triangle;
use parry3d_f64::shape::{Cuboid, TriMesh, Triangle};

/// Whether the solid box of half extents `half`, centred on `pose` (box frame -> mesh
/// frame), overlaps any triangle of `mesh`. A box wholly inside a closed mesh meets no
/// triangle: the caller tests containment itself.
pub fn box_hits_mesh(mesh: &TriMesh, pose: &Isometry3<f64>, half: &Vec3) -> bool {
    let rot = pose.rotation.to_rotation_matrix();
    let r = rot.matrix(); // columns: the box axes in the mesh frame
    let abs_r = r.abs();
    let c = pose.translation.vector;
    let h = *half;
    // The box's world half-extents: its world AABB, for the node test on world axes.
    let world_half = abs_r * h;
    let node_overlaps = |mins: PVec, maxs: PVec| {
        let ca = Vec3::new(mins.x + maxs.x, mins.y + maxs.y, mins.z + maxs.z) / 2.0;
        let ha = Vec3::new(maxs.x - mins.x, maxs.y - mins.y, maxs.z - mins.z) / 2.0;
        let d = c - ca;
        // Separated along a world axis?
        if (0..3).any(|i| d[i].abs() > ha[i] + world_half[i]) {
            return false;
        }
        // Separated along a box axis?
        let node_in_box = abs_r.transpose() * ha;
        let d_box = r.transpose() * d;
        !(0..3).any(|k| d_box[k].abs() > h[k] + node_in_box[k])
    };
    let cuboid = Cuboid::new(PVec::new(h.x, h.y, h.z));
    let to_box = |v: PVec| {
        let q = pose.inverse_transform_point(&Point3::new(v.x, v.y, v.z));
        PVec::new(q.x, q.y, q.z)
    };
    mesh.bvh()
        .leaves(|node| node_overlaps(node.mins(), node.maxs()))
        .any(|leaf| {
            let t = mesh.triangle(leaf);
            let local = Triangle::new(to_box(t.a), to_box(t.b), to_box(t.c));
            // Cheap reject first: all three corners beyond one face of the box.
            let beyond = (0..3).any(|k| {
                let v = [local.a[k], local.b[k], local.c[k]];
                v.iter().all(|x| *x > h[k]) || v.iter().all(|x| *x < -h[k])
            });
            !beyond && intersection_test_cuboid_triangle(&PPose::IDENTITY, &cuboid, &local)
        })
}
