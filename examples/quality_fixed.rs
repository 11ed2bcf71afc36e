//! Prints graspd's epsilon and hull volume for the fixed grasp that
//! `benches/quality_scipy.py` scores with scipy, so `benches/quality_scipy.sh` can set the two
//! side by side: three point contacts on a 5 cm sphere, mu 0.5, 8 edges, torque scale 5 cm,
//! moments about an off-centre centre of mass. Also times graspd on it the way the scipy
//! script times scipy.
//!
//!     cargo run --release --example quality_fixed

use graspd::force::{Contact, Vec3};
use graspd::quality::{
    QualityParams, TANGENT_CONVENTION, contact_wrenches, epsilon, evaluate, force_closure,
};
// Qhull, the tests' oracle (graspd itself does not link it).
use graspd_test_util::qhull::hull_facts;
use std::hint::black_box;
use std::time::Instant;

fn main() {
    let radius = 0.05;
    let dirs = [
        Vec3::new(1.0, 0.1, 0.2),
        Vec3::new(-0.5, 0.85, -0.1),
        Vec3::new(-0.45, -0.8, 0.15),
    ];
    let contacts: Vec<Contact> = dirs
        .iter()
        .map(|d| {
            let u = d.normalize();
            Contact::point(u * radius, Some(u), 0.5)
        })
        .collect();
    let params = QualityParams {
        cone_edges: 8,
        torque_scale: radius,
        reference: Vec3::new(0.002, -0.001, 0.003),
    };
    let q = evaluate(&contacts, &params);
    println!("tangents: {TANGENT_CONVENTION}");
    println!("graspd epsilon {:.15e} volume {:.15e}", q.epsilon, q.volume);
    // Timed as benches/quality_scipy.py times scipy: the best of 5 runs of 200 grasps.
    for (label, what) in [
        ("evaluate (epsilon + volume)", 0),
        ("epsilon (no volume)", 1),
        ("force_closure", 2),
        ("Qhull epsilon (the old path; the tests' oracle)", 3),
    ] {
        let mut best = f64::INFINITY;
        for _ in 0..5 {
            let t = Instant::now();
            for _ in 0..200 {
                match what {
                    0 => {
                        black_box(evaluate(black_box(&contacts), &params));
                    }
                    1 => {
                        black_box(epsilon(black_box(&contacts), &params));
                    }
                    2 => {
                        black_box(force_closure(black_box(&contacts), &params));
                    }
                    _ => {
                        let w = contact_wrenches(black_box(&contacts), &params);
                        black_box(w.map(|w| hull_facts(&w, false)).ok());
                    }
                }
            }
            best = best.min(t.elapsed().as_secs_f64() / 200.0);
        }
        println!(
            "graspd {label}: {:.4} ms per grasp (best of 5 runs of 200)",
            best * 1e3
        );
    }
}
