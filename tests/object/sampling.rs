//! Sampling, projection and ray casting: outward normals (sphere, flipped box),
//! area-uniform samples (chi-square on a box's faces), determinism per seed.

use crate::util::object as object_common;
use graspd::force::Vec3;
use graspd::object::{Limits, MeshFormat, PreparedObject, Units, builtin, load_mesh};
use object_common::*;
use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A 30 x 20 x 10 mm box, written inside out (every face reversed).
fn flipped_box() -> PreparedObject {
    let (v, outward) = boxes(&[([0.0; 3], [30.0, 20.0, 10.0])]);
    let f: Vec<Vec<u32>> = outward
        .iter()
        .map(|q| q.iter().rev().copied().collect())
        .collect();
    load_mesh(
        &obj(&v, &f),
        MeshFormat::Obj,
        Units::Mm,
        &Limits::default(),
        "box",
    )
    .unwrap()
}

#[test]
fn flipped_box_is_turned_outward() {
    let b = flipped_box();
    assert_eq!(b.report.flipped, 12);
    assert!(
        b.report
            .warnings
            .iter()
            .any(|w| w.contains("12 of 12 triangles")),
        "{:?}",
        b.report.warnings
    );
    assert!((b.report.volume.unwrap() - 6e-6).abs() < 1e-18);
    let centre = Vec3::new(0.015, 0.01, 0.005);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for p in b.sample_surface(2000, &mut rng) {
        // The normal is the exact axis normal of the face the point lies on.
        let d = p.position - centre;
        let k = (0..3)
            .max_by(|&i, &j| {
                (d[i] / [0.015, 0.01, 0.005][i])
                    .abs()
                    .total_cmp(&(d[j] / [0.015, 0.01, 0.005][j]).abs())
            })
            .unwrap();
        let mut axis = Vec3::zeros();
        axis[k] = d[k].signum();
        assert!((p.normal - axis).norm() < 1e-12, "{p:?}");
        assert_eq!(b.face_normal(p.face).unwrap(), p.normal);
    }
}

#[test]
fn sphere_normals_point_outward_and_radially() {
    for name in ["unit-sphere", "ball-40mm"] {
        let s = builtin::get(name).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let r = s.bounding_radius();
        for p in s.sample_surface(5000, &mut rng) {
            let radial = p.position / p.position.norm();
            assert!(p.normal.dot(&radial) > 0.9999, "{name}: {p:?}");
            assert!((p.normal.norm() - 1.0).abs() < 1e-12);
            assert!(p.position.norm() <= r * (1.0 + 1e-12) && p.position.norm() > 0.99 * r);
        }
    }
}

#[test]
fn samples_are_uniform_by_area() {
    // Faces of areas 6, 3 and 2 (x2): a chi-square test over the six faces.
    let b = flipped_box();
    let n = 60_000;
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let mut counts = [0usize; 6];
    for _ in 0..n {
        let p = b.sample_point(&mut rng);
        let k = (0..3).find(|&k| p.normal[k].abs() > 0.5).unwrap();
        counts[2 * k + (p.normal[k] > 0.0) as usize] += 1;
    }
    let areas = [200.0, 200.0, 300.0, 300.0, 600.0, 600.0]; // mm²: yz, xz, xy faces
    let total: f64 = areas.iter().sum();
    let chi2: f64 = counts
        .iter()
        .zip(areas)
        .map(|(&c, a)| {
            let e = n as f64 * a / total;
            (c as f64 - e).powi(2) / e
        })
        .sum();
    // 5 degrees of freedom: P(chi2 > 20.5) = 0.001.
    assert!(chi2 < 20.5, "chi2 {chi2}, counts {counts:?}");
    // And within a face, uniform: the mean of x on the bottom face is its centre.
    let mean_x: f64 = (0..20_000)
        .map(|_| b.sample_point(&mut rng).position.x)
        .sum::<f64>()
        / 20_000.0;
    assert!((mean_x - 0.015).abs() < 3e-4, "{mean_x}");
}

#[test]
fn sampling_is_deterministic_per_seed() {
    let s = builtin::get("mug").unwrap();
    let a = s.sample_surface(500, &mut ChaCha8Rng::seed_from_u64(9));
    let b = s.sample_surface(500, &mut ChaCha8Rng::seed_from_u64(9));
    let c = s.sample_surface(500, &mut ChaCha8Rng::seed_from_u64(10));
    assert_eq!(a, b);
    assert_ne!(a, c);
    // The batch is the same stream as one point at a time.
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let one_by_one: Vec<_> = (0..500).map(|_| s.sample_point(&mut rng)).collect();
    assert_eq!(a, one_by_one);
}

#[test]
fn project_and_cast_ray_on_the_box() {
    let b = flipped_box();
    // Above the top face: projects straight down, normal +z.
    let q = b.project(&Vec3::new(0.01, 0.01, 0.02));
    assert!(
        (q.position - Vec3::new(0.01, 0.01, 0.01)).norm() < 1e-12
            && (q.normal - Vec3::z()).norm() < 1e-12,
        "{q:?}"
    );
    // From inside: the nearest face is x = 0 (1 mm away), normal -x.
    let q = b.project(&Vec3::new(0.001, 0.01, 0.005));
    assert!(
        (q.position - Vec3::new(0.0, 0.01, 0.005)).norm() < 1e-12
            && (q.normal + Vec3::x()).norm() < 1e-12,
        "{q:?}"
    );
    // A ray along +y from outside hits y = 0 at t = 0.05 (dir length 1).
    let hit = b
        .cast_ray(&Vec3::new(0.01, -0.05, 0.005), &Vec3::y(), 1.0)
        .unwrap();
    assert!(
        (hit.position - Vec3::new(0.01, 0.0, 0.005)).norm() < 1e-12
            && (hit.normal + Vec3::y()).norm() < 1e-12
    );
    // Too short, pointing away, or degenerate: no hit.
    assert!(
        b.cast_ray(&Vec3::new(0.01, -0.05, 0.005), &Vec3::y(), 0.04)
            .is_none()
    );
    assert!(
        b.cast_ray(&Vec3::new(0.01, -0.05, 0.005), &-Vec3::y(), 1.0)
            .is_none()
    );
    assert!(
        b.cast_ray(&Vec3::new(0.01, -0.05, 0.005), &Vec3::zeros(), 1.0)
            .is_none()
    );
    // Non-finite input does not panic.
    let _ = b.project(&Vec3::new(f64::NAN, 0.0, 0.0));
    assert!(
        b.cast_ray(&Vec3::new(f64::NAN, 0.0, 0.0), &Vec3::x(), 1.0)
            .is_none()
    );
}

#[test]
fn queries_agree_with_the_report() {
    let o = builtin::get("can").unwrap();
    assert!((o.surface_area() - o.report.surface_area).abs() < 1e-15);
    assert_eq!(o.triangle_count(), o.report.triangle_count);
    // The rims are the farthest points from the box centre.
    assert!(
        (o.bounding_radius() - 0.033f64.hypot(0.061)).abs() < 1e-12,
        "{}",
        o.bounding_radius()
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    /// Projection of points around the unit sphere lands on it with a near-radial
    /// normal, and projecting a surface point returns it.
    #[test]
    fn projection_on_the_sphere(theta in 0.0..std::f64::consts::PI, phi in 0.0..std::f64::consts::TAU, r in 0.5..2.0f64) {
        let s = builtin::get("unit-sphere").unwrap();
        let dir = Vec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos());
        let q = s.project(&(dir * r));
        prop_assert!((q.position.norm() - 1.0).abs() < 2e-3);
        prop_assert!(q.normal.dot(&dir) > 0.999);
        let again = s.project(&q.position);
        prop_assert!((again.position - q.position).norm() < 1e-12);
    }

    /// Rays from outside towards the centre hit the near side with an outward normal.
    #[test]
    fn rays_hit_the_near_side(theta in 0.0..std::f64::consts::PI, phi in 0.0..std::f64::consts::TAU) {
        let s = builtin::get("unit-sphere").unwrap();
        let dir = Vec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos());
        let hit = s.cast_ray(&(dir * 3.0), &-dir, 10.0).unwrap();
        prop_assert!(hit.position.dot(&dir) > 0.99 && hit.normal.dot(&dir) > 0.999);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// The BVH projection finds the true closest point: brute force over every
    /// triangle with parry's own triangle projection agrees (on the non-convex mug).
    #[test]
    fn projection_matches_brute_force(x in -0.08..0.12f64, y in -0.06..0.06f64, z in -0.07..0.07f64) {
        use parry3d_f64::query::PointQuery;
        let mug = builtin::get("mug").unwrap();
        let p = Vec3::new(x, y, z);
        let q = mug.project(&p);
        let (v, t) = mug.mesh();
        let d = |a: &Vec3| parry3d_f64::math::Vector::new(a.x, a.y, a.z);
        let best = t
            .iter()
            .map(|t| {
                let tri = parry3d_f64::shape::Triangle::new(d(&v[t[0] as usize]), d(&v[t[1] as usize]), d(&v[t[2] as usize]));
                (tri.project_local_point(d(&p), false).point - d(&p)).length()
            })
            .fold(f64::INFINITY, f64::min);
        prop_assert!(((q.position - p).norm() - best).abs() < 1e-12, "{} vs {best}", (q.position - p).norm());
        prop_assert!((q.normal.norm() - 1.0).abs() < 1e-12);
    }
}

#[test]
fn queries_skip_triangles_cleaning_dropped() {
    // Degenerate triangles first (so every later index shifts) and in the middle.
    let (mut v, mut f) = object_common::l_block();
    v.push([30.0, 0.0, 0.0]); // on the edge 0-1 of the bottom
    let mut damaged = vec![vec![0u32, 12, 1], vec![3, 3, 4]];
    damaged.extend(f.drain(..5));
    damaged.push(vec![5, 5, 5]);
    damaged.extend(f);
    let o = load_mesh(
        &obj(&v, &damaged),
        MeshFormat::Obj,
        Units::Mm,
        &Limits::default(),
        "d",
    )
    .unwrap();
    assert_eq!(o.report.degenerate_removed, 3);
    let clean = load_mesh(
        &obj(&v, &object_common::l_block().1),
        MeshFormat::Obj,
        Units::Mm,
        &Limits::default(),
        "c",
    )
    .unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for _ in 0..200 {
        let p = Vec3::new(
            rng.random_range(-0.01..0.07),
            rng.random_range(-0.01..0.06),
            rng.random_range(-0.01..0.04),
        );
        let (a, b) = (o.project(&p), clean.project(&p));
        assert!(((a.position - p).norm() - (b.position - p).norm()).abs() < 1e-15);
        assert!((a.normal - o.face_normal(a.face).unwrap()).norm() < 1e-12);
        let (ra, rb) = (
            o.cast_ray(&(p * 10.0), &(-p), 1.0),
            clean.cast_ray(&(p * 10.0), &(-p), 1.0),
        );
        assert_eq!(ra.is_some(), rb.is_some());
        if let (Some(ra), Some(rb)) = (ra, rb) {
            assert!(
                (ra.position - rb.position).norm() < 1e-12
                    && (ra.normal - rb.normal).norm() < 1e-12
            );
        }
    }
}

/// The first hit of `o + t d`, `0 <= t <= 1`, by parry's triangle ray cast on every
/// triangle of `object` (no BVH); infinite when there is none.
fn brute_force_hit(object: &PreparedObject, o: &Vec3, d: &Vec3) -> f64 {
    use parry3d_f64::query::{PointQuery, Ray, RayCast};
    let (v, t) = object.mesh();
    let g = |a: &Vec3| parry3d_f64::math::Vector::new(a.x, a.y, a.z);
    let ray = Ray::new(g(o), g(d));
    t.iter()
        .filter_map(|t| {
            let tri = parry3d_f64::shape::Triangle::new(
                g(&v[t[0] as usize]),
                g(&v[t[1] as usize]),
                g(&v[t[2] as usize]),
            );
            // A ray in a triangle's plane can come back as a hit at 0 off the
            // triangle: only a point on the triangle counts.
            let at = tri.cast_local_ray(&ray, 1.0, false)?;
            let on = tri.distance_to_local_point(ray.point_at(at), true) < 1e-12;
            on.then_some(at)
        })
        .fold(f64::INFINITY, f64::min)
}

/// The distance from `p` to the segment `a`–`b`.
fn segment_distance(p: &Vec3, a: &Vec3, b: &Vec3) -> f64 {
    let ab = b - a;
    let t = ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
    (p - (a + ab * t)).norm()
}

/// `object.cast_ray` agrees with [`brute_force_hit`].
fn agrees_with_brute_force(object: &PreparedObject, o: Vec3, d: Vec3) -> Result<(), TestCaseError> {
    let best = brute_force_hit(object, &o, &d);
    match object.cast_ray(&o, &d, 1.0) {
        // Parry's triangle test can miss a ray that touches a face exactly on its edge
        // (along the plane of the next face); ours counts edges. Such a hit must lie
        // on the surface, on an edge.
        Some(hit) if best.is_infinite() => {
            let on_surface = (object.project(&hit.position).position - hit.position).norm();
            prop_assert!(on_surface < 1e-12, "a hit {on_surface} m off the surface");
            let (v, t) = object.mesh();
            let f = t[hit.face as usize].map(|i| v[i as usize]);
            let to_edge = (0..3)
                .map(|k| segment_distance(&hit.position, &f[k], &f[(k + 1) % 3]))
                .fold(f64::INFINITY, f64::min);
            prop_assert!(
                to_edge < 1e-12,
                "brute force found no hit, ours is {} m inside its face ({:?} {:?})",
                to_edge,
                o,
                d
            );
        }
        Some(hit) => {
            let t_hit = (hit.position - o).norm() / d.norm();
            prop_assert!(
                (t_hit - best).abs() < 1e-9,
                "{} vs {} ({:?} {:?})",
                t_hit,
                best,
                o,
                d
            );
            prop_assert!((hit.normal.norm() - 1.0).abs() < 1e-12);
        }
        None => prop_assert!(
            best.is_infinite(),
            "missed a hit at t = {} ({:?} {:?})",
            best,
            o,
            d
        ),
    }
    Ok(())
}

/// A coordinate on the built-in box's planes (half sides 50, 30 and 20 mm), its
/// edges' lines, the centre or anywhere.
fn box_coordinate() -> impl Strategy<Value = f64> {
    prop_oneof![
        prop::sample::select(vec![
            -0.05, -0.03, -0.02, 0.0, 0.02, 0.03, 0.05, 0.08, -0.08
        ]),
        -0.09..0.09f64,
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// The BVH ray cast finds the first hit: brute force with parry's triangle ray cast agrees.
    #[test]
    fn ray_cast_matches_brute_force(o in proptest::array::uniform3(-0.15..0.15f64), d in proptest::array::uniform3(-1.0..1.0f64)) {
        let mug = builtin::get("mug").unwrap();
        let (o, d) = (Vec3::from(o), Vec3::from(d));
        prop_assume!(d.norm() > 0.1);
        agrees_with_brute_force(&mug, o, d)?;
    }

    /// The same on the box's flat, axis-aligned faces, from origins on their planes and
    /// along directions with zero components: the cases a box test of the BVH's nodes
    /// can get wrong by rounding or by `0 · ∞`.
    #[test]
    fn ray_cast_on_axis_aligned_faces_matches_brute_force(
        o in proptest::array::uniform3(box_coordinate()),
        d in proptest::array::uniform3(prop_oneof![prop::sample::select(vec![-0.2, 0.0, 0.2]), -0.2..0.2f64]),
    ) {
        let b = builtin::get("box").unwrap();
        let (o, d) = (Vec3::from(o), Vec3::from(d));
        prop_assume!(d.norm() > 0.01);
        // From a point on the surface itself the two tests differ by convention (ours
        // hits at 0, parry's triangle not when leaving it): the planes off the faces stay.
        prop_assume!((b.project(&o).position - o).norm() > 1e-9);
        agrees_with_brute_force(&b, o, d)?;
    }
}
