//! Cleaning invariants: however a closed mesh's faces are flipped, reordered or
//! unshared, cleaning restores the same watertight, outward solid.

use graspd::object::builtin;
use graspd::object::mesh::RawMesh;
use graspd::object::{Limits, MeshFormat};
use proptest::prelude::*;

fn volume(m: &RawMesh) -> f64 {
    m.triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| m.vertices[i as usize]);
            (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                + a[2] * (b[0] * c[1] - b[1] * c[0]))
                / 6.0
        })
        .sum()
}

/// The built-in's generated mesh, cleaned (the prepared object's surface is the union
/// of its closed pieces, which is not what cleaning alone gives for the mug).
fn reference(name: &str) -> RawMesh {
    let text = builtin::generate(name).unwrap();
    let (raw, _) = MeshFormat::Obj
        .parse(text.as_bytes(), &Limits::default())
        .unwrap();
    raw.clean().unwrap().0
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn damage_is_undone(which in 0..4usize, flips in proptest::collection::vec(any::<bool>(), 64), seed in any::<u64>(), unshare in any::<bool>()) {
        let name = ["box", "can", "hex-nut", "mug"][which];
        let good = reference(name);
        let mut m = good.clone();
        // Flip a pattern of faces, rotate the triangle order, and maybe give every
        // triangle its own copies of its corners (as STL does).
        for (i, t) in m.triangles.iter_mut().enumerate() {
            if flips[i % flips.len()] {
                t.swap(0, 1);
            }
        }
        let k = (seed as usize) % m.triangles.len();
        m.triangles.rotate_left(k);
        if unshare {
            let mut v = Vec::new();
            for t in &mut m.triangles {
                for i in t.iter_mut() {
                    v.push(m.vertices[*i as usize]);
                    *i = (v.len() - 1) as u32;
                }
            }
            m.vertices = v;
        }
        let damaged = (0..m.triangles.len()).filter(|i| flips[i % flips.len()]).count();
        let (clean, stats) = m.clean().unwrap();
        prop_assert!(stats.watertight);
        prop_assert_eq!(clean.triangles.len(), good.triangles.len());
        prop_assert_eq!(clean.vertices.len(), good.vertices.len());
        let (v0, v1) = (volume(&good), volume(&clean));
        prop_assert!((v0 - v1).abs() <= 1e-12 * v0.abs(), "{} vs {}", v0, v1);
        // Exactly the damaged faces were turned back.
        prop_assert_eq!(stats.flipped, damaged);
    }
}
