//! Shared helpers of the hand tests: antipodal pairs found independently of the search,
//! an independent inside/outside test and an independent rebuild of the hand boxes.

use graspd::force::Vec3;
use graspd::hand::{HandDescription, Pose};
use graspd::object::{PreparedObject, SurfacePoint};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::sync::Arc;

/// A box of full sizes `d` (m) centred at the origin.
pub fn box_object(d: [f64; 3], name: &str) -> Arc<PreparedObject> {
    let mesh = graspd::object::builtin::cuboid(d);
    let limits = graspd::object::Limits::default();
    let object = graspd::object::load_triangles(
        mesh.vertices,
        mesh.triangles,
        graspd::object::Units::M,
        &limits,
        name,
    );
    Arc::new(object.expect("box loads"))
}

/// Up to `n` antipodal pairs: a random surface point `a` and the outer surface point
/// opposite it along its normal, kept when that normal opposes `a`'s within `max_angle_deg`.
pub fn antipodal_pairs(
    obj: &PreparedObject,
    n: usize,
    seed: u64,
    max_angle_deg: f64,
) -> Vec<(SurfacePoint, SurfacePoint)> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let cos = max_angle_deg.to_radians().cos();
    let mut out = Vec::new();
    for _ in 0..20 * n {
        if out.len() == n {
            break;
        }
        let a = obj.sample_point(&mut rng);
        // From far beyond the object back along the normal: the first hit is the outer
        // surface opposite `a`, where the other pad lands (not the inside of a wall).
        let reach = 4.0 * obj.bounding_radius();
        let start = a.position - a.normal * reach;
        let Some(b) = obj.cast_ray(&start, &a.normal, reach) else {
            continue;
        };
        if (b.position - a.position).norm() > 1e-6 && b.normal.dot(&-a.normal) >= cos {
            out.push((a, b));
        }
    }
    out
}

/// Inside the closed mesh by ray parity, along three unrelated directions; the answer
/// is the majority (a ray grazing an edge can miscount, three rarely all do).
pub fn inside(obj: &PreparedObject, p: &Vec3) -> bool {
    let dirs = [
        Vec3::new(0.31, -0.72, 0.62),
        Vec3::new(-0.83, 0.17, 0.53),
        Vec3::new(0.44, 0.58, -0.68),
    ];
    let votes = dirs
        .iter()
        .filter(|d| {
            let d = d.normalize();
            let mut o = *p;
            let mut count = 0;
            while let Some(hit) = obj.cast_ray(&o, &d, 10.0) {
                count += 1;
                o = hit.position + d * 1e-9;
                if count > 1000 {
                    break;
                }
            }
            count % 2 == 1
        })
        .count();
    votes >= 2
}

/// The finger and palm boxes of a parallel jaw, rebuilt from the description's numbers
/// (not from `graspd::hand::collision`): `(lo, hi)` corners in the TCP frame. The
/// fingers cover the closing stroke from the opening `open` down to `width`.
pub fn jaw_boxes_local(d: &HandDescription, width: f64, open: f64, gap: f64) -> Vec<(Vec3, Vec3)> {
    let top = d.pad_length / 2.0;
    let root = top - d.finger_depth;
    let fy = d.finger_width / 2.0;
    let h = width / 2.0 + gap;
    let o = open / 2.0 + gap + d.finger_thickness;
    vec![
        (Vec3::new(-o, -fy, root), Vec3::new(-h, fy, top)),
        (Vec3::new(h, -fy, root), Vec3::new(o, fy, top)),
        (
            Vec3::new(-d.palm.x / 2.0, -d.palm.y / 2.0, root - d.palm.z),
            Vec3::new(d.palm.x / 2.0, d.palm.y / 2.0, root),
        ),
    ]
}

/// A `m x m x m` grid of points spanning the box `(lo, hi)` of frame `pose`, object frame.
pub fn grid(pose: &Pose, lo: &Vec3, hi: &Vec3, m: usize) -> Vec<Vec3> {
    let mut out = Vec::with_capacity(m * m * m);
    let f = |k: usize| k as f64 / (m - 1) as f64;
    for i in 0..m {
        for j in 0..m {
            for k in 0..m {
                let local = Vec3::new(
                    lo.x + (hi.x - lo.x) * f(i),
                    lo.y + (hi.y - lo.y) * f(j),
                    lo.z + (hi.z - lo.z) * f(k),
                );
                out.push(pose.to_parent(&local));
            }
        }
    }
    out
}

/// Whether object-frame `p` lies in the box `(lo, hi)` of frame `pose`, shrunk by `eps`.
pub fn in_local_box(pose: &Pose, lo: &Vec3, hi: &Vec3, p: &Vec3, eps: f64) -> bool {
    let q = pose.to_local(p);
    (0..3).all(|k| q[k] > lo[k] + eps && q[k] < hi[k] - eps)
}

/// Nothing around the hand: no keep-outs, no scene.
pub fn free_space() -> graspd::hand::Surroundings<'static> {
    graspd::hand::Surroundings::keep_out(&[])
}
