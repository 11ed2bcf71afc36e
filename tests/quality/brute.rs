//! A brute-force hull for small wrench sets: every 6-subset whose hyperplane supports all the
//! points is a facet plane. Compared with Qhull's epsilon, force closure and (when every facet
//! is a simplex) volume.

use super::common::*;
use graspd::force::Real;
use graspd::quality::{QualityParams, Wrench, contact_wrenches, evaluate};
use nalgebra::{Matrix6, SVD, Vector6};

struct Brute {
    /// min over facet planes of the origin's distance inside (negative: outside).
    min_distance: Real,
    /// Sum of the centroid simplices, valid when `simplicial`.
    volume: Real,
    simplicial: bool,
    facets: usize,
}

fn subsets(n: usize, k: usize) -> Vec<Vec<usize>> {
    let mut out = Vec::new();
    let mut idx: Vec<usize> = (0..k).collect();
    loop {
        out.push(idx.clone());
        let mut i = k;
        while i > 0 && idx[i - 1] == n - k + i - 1 {
            i -= 1;
        }
        if i == 0 {
            return out;
        }
        idx[i - 1] += 1;
        for j in i..k {
            idx[j] = idx[j - 1] + 1;
        }
    }
}

fn brute(points: &[Wrench]) -> Brute {
    let v = |p: &Wrench| Vector6::from_column_slice(p);
    let scale = points.iter().map(|p| v(p).norm()).fold(0.0, Real::max);
    let tol = 1e-9 * scale;
    let centroid = points.iter().map(v).sum::<Vector6<Real>>() / points.len() as Real;
    let mut out = Brute {
        min_distance: Real::INFINITY,
        volume: 0.0,
        simplicial: true,
        facets: 0,
    };
    for s in subsets(points.len(), 6) {
        let x0 = v(&points[s[0]]);
        let mut m = Matrix6::<Real>::zeros();
        for (r, &i) in s[1..].iter().enumerate() {
            m.set_row(r, &(v(&points[i]) - x0).transpose());
        }
        let svd = SVD::new(m, false, true);
        let mut order: Vec<usize> = (0..6).collect();
        order.sort_by(|&a, &b| svd.singular_values[b].total_cmp(&svd.singular_values[a]));
        if svd.singular_values[order[4]] <= 1e-9 * svd.singular_values[order[0]] {
            continue; // the 6 points span less than a hyperplane
        }
        let vt = svd.v_t.unwrap();
        let mut a: Vector6<Real> = vt.row(order[5]).transpose();
        a /= a.norm();
        let mut b = a.dot(&x0);
        let side: Vec<Real> = points.iter().map(|p| a.dot(&v(p)) - b).collect();
        if side.iter().all(|&d| d >= -tol) {
            a = -a;
            b = -b;
        } else if !side.iter().all(|&d| d <= tol) {
            continue;
        }
        // Outward normal a, plane a·x = b; the origin is inside by b.
        out.min_distance = out.min_distance.min(b);
        out.facets += 1;
        let on = points
            .iter()
            .filter(|p| (a.dot(&v(p)) - b).abs() <= tol)
            .count();
        if on > 6 {
            out.simplicial = false;
        }
        let mut d = Matrix6::<Real>::zeros();
        for (r, &i) in s.iter().enumerate() {
            d.set_row(r, &(v(&points[i]) - centroid).transpose());
        }
        out.volume += d.determinant().abs() / 720.0;
    }
    out
}

fn compare(m: usize, contacts: usize, soft_share: Real, seed: u64, cases: usize) -> (usize, usize) {
    let mut rng = rng(seed);
    let (mut closed, mut volumes) = (0, 0);
    for _ in 0..cases {
        let cs = random_grasp(&mut rng, contacts, soft_share);
        let p = QualityParams {
            cone_edges: m,
            torque_scale: 0.05,
            reference: unit_vector(&mut rng) * 0.01,
        };
        let w = contact_wrenches(&cs, &p).unwrap();
        let b = brute(&w);
        let q = evaluate(&cs, &p);
        assert!(b.facets > 0);
        let scale = 1e-7;
        if b.min_distance > scale {
            assert!(q.force_closure, "{q:?} brute {}", b.min_distance);
            assert!(
                rel_close(q.epsilon, b.min_distance, 1e-8),
                "epsilon {} brute {}",
                q.epsilon,
                b.min_distance
            );
            closed += 1;
        } else if b.min_distance < -scale {
            assert!(!q.force_closure, "{q:?} brute {}", b.min_distance);
            assert_eq!(q.epsilon, 0.0);
        }
        if b.simplicial {
            assert!(
                rel_close(q.volume, b.volume, 1e-8),
                "volume {} brute {}",
                q.volume,
                b.volume
            );
            volumes += 1;
        }
    }
    (closed, volumes)
}

#[test]
fn the_hull_matches_brute_force_point_contacts_three_edges() {
    // Pyramids of 3 edges in general position: every facet is a simplex, so the volume
    // compares too.
    let (closed, volumes) = compare(3, 4, 0.0, 21, 40);
    assert!(closed > 5, "closed {closed}");
    assert_eq!(volumes, 40);
}

#[test]
fn the_hull_matches_brute_force_point_contacts_four_edges() {
    let (closed, _) = compare(4, 3, 0.0, 22, 40);
    assert!(closed > 5, "closed {closed}");
}

#[test]
fn the_hull_matches_brute_force_soft_contacts() {
    // 2 soft contacts x (4 edges + 2 torsion wrenches) = 12 points.
    let (closed, _) = compare(4, 2, 1.0, 23, 60);
    assert!(closed > 3, "closed {closed}");
}
