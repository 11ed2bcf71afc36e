//! Candidate generators: what each promises about the sets it places.

use graspd::force::{Load, Vec3, WrenchAxis};
use graspd::object::builtin;
use graspd::search::Strategy;
use graspd::search::candidates::{ContactSet, Geometry, generate};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn vertical_axis_through(point: Vec3) -> WrenchAxis {
    let load = Load {
        force: Vec3::new(0.0, 0.0, 3.0),
        point,
        couple: Vec3::zeros(),
    };
    WrenchAxis::of_load(&load).unwrap()
}

#[test]
fn antipodal_pairs_oppose_inside_the_friction_cone() {
    let mu: f64 = 0.3;
    for name in ["box", "can", "mug", "screwdriver"] {
        let object = builtin::get(name).unwrap();
        let axis = vertical_axis_through(object.com.unwrap());
        let g = Geometry::new(&object, &axis, mu);
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut set = ContactSet::new();
        let mut made = 0;
        for _ in 0..300 {
            if !generate(Strategy::Antipodal, &object, &g, 2, &mut rng, &mut set) {
                continue;
            }
            made += 1;
            let line = (set[1].position - set[0].position).normalize();
            assert!(
                line.dot(&set[0].normal) < -0.999_999,
                "{name}: first contact not pierced along its normal"
            );
            assert!(
                line.dot(&set[1].normal) >= mu.atan().cos() - 1e-12,
                "{name}: second normal outside the cone"
            );
        }
        assert!(made > 100, "{name}: only {made} antipodal pairs of 300");
    }
}

#[test]
fn axis_sets_are_centred_on_the_wrench_axis() {
    for name in ["box", "can", "ball-40mm", "hex-nut"] {
        let object = builtin::get(name).unwrap();
        let axis = vertical_axis_through(object.com.unwrap());
        let g = Geometry::new(&object, &axis, 0.5);
        let (lo, hi) = object.aabb();
        let size = (hi - lo).norm();
        let mut rng = ChaCha8Rng::seed_from_u64(6);
        let mut set = ContactSet::new();
        let (mut made, mut exact, mut near) = (0, 0, 0);
        for _ in 0..600 {
            if !generate(Strategy::Axis, &object, &g, 3, &mut rng, &mut set) {
                continue;
            }
            made += 1;
            let c = set.iter().fold(Vec3::zeros(), |s, p| s + p.position) / 3.0;
            let rel = c - axis.point;
            let off = (rel - axis.direction * rel.dot(&axis.direction)).norm();
            exact += usize::from(off <= 1e-9 * size);
            near += usize::from(off <= 0.05 * size);
        }
        // A thin ring (the nut) loses tilted rays that pass above or below it.
        assert!(made > 300, "{name}: only {made} axis sets of 600");
        // A third of the draws close the centroid on the axis exactly (when the closing
        // line meets the object); the plane modes land near it.
        assert!(
            exact * 8 > made,
            "{name}: {exact} of {made} exactly on the axis"
        );
        assert!(
            near * 10 > made * 7,
            "{name}: {near} of {made} within 5% of the size"
        );
    }
}

#[test]
fn uniform_points_lie_on_the_surface_with_outward_normals() {
    let object = builtin::get("ball-40mm").unwrap();
    let centre = object.com.unwrap();
    let axis = vertical_axis_through(centre);
    let g = Geometry::new(&object, &axis, 0.5);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut set = ContactSet::new();
    for _ in 0..200 {
        assert!(generate(
            Strategy::Uniform,
            &object,
            &g,
            4,
            &mut rng,
            &mut set
        ));
        for p in &set {
            let r = p.position - centre;
            assert!(
                (r.norm() - 0.02).abs() < 1e-3,
                "off the 20 mm sphere: {}",
                r.norm()
            );
            assert!(r.normalize().dot(&p.normal) > 0.99, "normal not outward");
        }
    }
}
