//! Quality-measure benchmarks (src/quality): evaluate (epsilon + Qhull volume) and epsilon
//! alone (the nearest-facet method) of 3 contacts x 8 edges (the grasp that
//! `benches/quality_scipy.py` also scores, for the scipy baseline), force closure of two soft
//! contacts (the exact pair test), robust epsilon with 100 samples on a 2-thread pool, and
//! epsilon of the same grasp with 8, 16, 32 and 63 cone edges (the hull sizes the request
//! cost prices, src/service/cost.rs).
//!
//!     cargo bench --bench quality

use criterion::{Criterion, criterion_group, criterion_main};
use graspd::force::{Contact, ContactModel, Vec3};
use graspd::quality::{QualityParams, RobustParams, epsilon, evaluate, force_closure, robust};
use std::hint::black_box;

const RADIUS: f64 = 0.05;

/// The fixed grasp of examples/quality_fixed.rs and benches/quality_scipy.py.
fn three_contacts() -> (Vec<Contact>, QualityParams) {
    let dirs = [
        Vec3::new(1.0, 0.1, 0.2),
        Vec3::new(-0.5, 0.85, -0.1),
        Vec3::new(-0.45, -0.8, 0.15),
    ];
    let contacts = dirs
        .iter()
        .map(|d| {
            let u = d.normalize();
            Contact::point(u * RADIUS, Some(u), 0.5)
        })
        .collect();
    let params = QualityParams {
        cone_edges: 8,
        torque_scale: RADIUS,
        reference: Vec3::new(0.002, -0.001, 0.003),
    };
    (contacts, params)
}

/// Two soft contacts a little off antipodal.
fn soft_pair() -> Vec<Contact> {
    let soft = |dir: Vec3| {
        let u = dir.normalize();
        Contact {
            position: u * RADIUS,
            normal: Some(u),
            mu: 0.5,
            model: ContactModel::Soft { gamma: 0.004 },
        }
    };
    vec![
        soft(Vec3::new(1.0, 0.05, 0.02)),
        soft(Vec3::new(-1.0, 0.02, -0.06)),
    ]
}

fn sphere_projection(p: &Vec3) -> Option<(Vec3, Vec3)> {
    let n = p.norm();
    (n > 0.0).then(|| {
        let u = p / n;
        (u * RADIUS, u)
    })
}

fn bench(c: &mut Criterion) {
    let (three, params) = three_contacts();
    assert!(evaluate(&three, &params).force_closure);
    c.bench_function("quality/evaluate 3 contacts x 8 edges", |b| {
        b.iter(|| evaluate(black_box(&three), black_box(&params)))
    });
    c.bench_function(
        "quality/epsilon 3 contacts x 8 edges (nearest facets, no volume)",
        |b| b.iter(|| epsilon(black_box(&three), black_box(&params))),
    );
    c.bench_function(
        "quality/force_closure 3 contacts x 8 edges (nearest facets)",
        |b| b.iter(|| force_closure(black_box(&three), black_box(&params))),
    );
    // The hull sizes `service::cost` prices (its HULL_TIMES): ε of the same grasp with
    // 3 × e wrenches.
    for edges in [8, 16, 32, 63] {
        let p = QualityParams {
            cone_edges: edges,
            ..params
        };
        c.bench_function(
            &format!("quality/epsilon 3 contacts x {edges} edges"),
            |b| b.iter(|| epsilon(black_box(&three), black_box(&p))),
        );
        c.bench_function(
            &format!("quality/evaluate 3 contacts x {edges} edges"),
            |b| b.iter(|| evaluate(black_box(&three), black_box(&p))),
        );
    }
    let pair = soft_pair();
    assert!(force_closure(&pair, &params));
    c.bench_function("quality/force_closure 2 soft contacts", |b| {
        b.iter(|| force_closure(black_box(&pair), black_box(&params)))
    });
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .expect("a 2-thread pool");
    let rp = RobustParams {
        samples: 100,
        position_sigma: 0.002,
        normal_sigma_deg: 3.0,
        mu_sigma: 0.05,
        seed: 7,
    };
    c.bench_function("quality/robust 3 contacts, 100 samples, 2 threads", |b| {
        b.iter(|| {
            pool.install(|| {
                robust(
                    black_box(&three),
                    black_box(&params),
                    &rp,
                    &sphere_projection,
                )
            })
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
