//! Force-core benchmarks: the sub-optimal method against the clarabel SOCP on the
//! same contact sets.
//!
//! Inputs: 128 fixed-seed contact sets per size on a sphere of radius 5 cm, true
//! outward normals (radial), mu = 0.5, holding 1 kg against gravity at a point
//! near the centre plus a small task couple. Points are drawn one per equal-area
//! band and jittered, so every set surrounds the centre (force closure) and the
//! SOCP is feasible. Run with `cargo bench --bench force`; see [`cpu_loop`] for the
//! CPU-time mode.

use criterion::{Criterion, criterion_group};
use graspd::force::optimal::{self, Objective};
use graspd::force::{
    Contact, ContactModel, Evaluation, Interaction, Load, Method, Options, Status, Vec3, evaluate,
    evaluate_into,
};
use std::hint::black_box;

struct Lcg(u64);

impl Lcg {
    /// Uniform in [0, 1).
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A contact set of `n` on the sphere, one per latitude band of equal area.
fn contact_set(rng: &mut Lcg, n: usize) -> Vec<Contact> {
    let radius = 0.05;
    let phase = rng.next() * std::f64::consts::TAU;
    (0..n)
        .map(|i| {
            let z = 1.0 - 2.0 * (i as f64 + 0.2 + 0.6 * rng.next()) / n as f64;
            let r = (1.0 - z * z).sqrt();
            let phi = phase + i as f64 * 2.399963 + 0.5 * rng.next();
            let u = Vec3::new(r * phi.cos(), r * phi.sin(), z);
            Contact {
                position: u * radius,
                normal: Some(u),
                mu: 0.5,
                model: ContactModel::Point,
            }
        })
        .collect()
}

fn sets(n: usize) -> Vec<Vec<Contact>> {
    let mut rng = Lcg(n as u64);
    (0..128)
        .map(|_| {
            if n == 2 {
                antipodal_pair(&mut rng)
            } else {
                contact_set(&mut rng, n)
            }
        })
        .collect()
}

/// Two contacts at opposite ends of a random diameter of the sphere, within 60° of the
/// horizontal: a parallel jaw's grasp, whose line misses the load's point.
fn antipodal_pair(rng: &mut Lcg) -> Vec<Contact> {
    let phi = rng.next() * std::f64::consts::TAU;
    let z = rng.next() - 0.5;
    let r = (1.0 - z * z).sqrt();
    let u = Vec3::new(r * phi.cos(), r * phi.sin(), z);
    [u, -u]
        .map(|d| Contact {
            position: d * 0.05,
            normal: Some(d),
            mu: 0.5,
            model: ContactModel::Point,
        })
        .to_vec()
}

/// `sets(n)` with soft pads: a 5 mm patch at mu 0.5, as the built-in jaws' pads.
fn soft_sets(n: usize) -> Vec<Vec<Contact>> {
    let gamma = 2.0 / 3.0 * 0.5 * 0.005;
    let mut all = sets(n);
    for set in &mut all {
        for c in set.iter_mut() {
            c.model = ContactModel::Soft { gamma };
        }
    }
    all
}

fn load() -> Load {
    Load {
        force: Vec3::new(0.0, 0.0, 9.81),
        point: Vec3::new(0.004, -0.003, 0.002),
        couple: Vec3::new(0.0, 0.02, 0.05),
    }
}

fn bench_sub_optimal(c: &mut Criterion, name: &str, n: usize, options: Options) {
    let sets = sets(n);
    let load = load();
    // The inputs are what the comment says: feasible for the sub-optimal method.
    assert!(
        sets.iter()
            .all(|s| evaluate(s, &load, &options).status == Status::Ok)
    );
    let mut i = 0;
    c.bench_function(name, |b| {
        b.iter(|| {
            i = (i + 1) % sets.len();
            evaluate(black_box(&sets[i]), black_box(&load), black_box(&options))
        })
    });
}

/// The same through [`evaluate_into`] with one reused [`Evaluation`]: how the search
/// streams candidates (no 2.3 KB result moved per call).
fn bench_sub_optimal_into(c: &mut Criterion, name: &str, n: usize, options: Options) {
    bench_into_sets(c, name, sets(n), options);
}

/// [`bench_sub_optimal_into`] on given sets.
fn bench_into_sets(c: &mut Criterion, name: &str, sets: Vec<Vec<Contact>>, options: Options) {
    let load = load();
    let mut out = Evaluation::new();
    let mut i = 0;
    c.bench_function(name, |b| {
        b.iter(|| {
            i = (i + 1) % sets.len();
            evaluate_into(
                black_box(&sets[i]),
                black_box(&load),
                black_box(&options),
                None,
                &mut out,
            );
            black_box(out.max_finger_force)
        })
    });
}

fn bench_socp(c: &mut Criterion, name: &str, n: usize) {
    let sets = sets(n);
    let load = load();
    let options = Options::default();
    assert!(
        sets.iter()
            .all(|s| optimal::socp(s, &load, &options, Objective::MaxForce).0
                == optimal::OptimalStatus::Optimal)
    );
    let mut i = 0;
    c.bench_function(name, |b| {
        b.iter(|| {
            i = (i + 1) % sets.len();
            optimal::socp(
                black_box(&sets[i]),
                black_box(&load),
                &options,
                Objective::MaxForce,
            )
        })
    });
}

fn force(c: &mut Criterion) {
    let method_i = Options {
        method: Method::I,
        interaction: Interaction::Combinatorial,
        safety: 1.0,
    };
    bench_sub_optimal_into(c, "evaluate_into/n3_method_i", 3, method_i);
    bench_sub_optimal_into(c, "evaluate_into/n4_method_i", 4, method_i);
    bench_sub_optimal_into(c, "evaluate_into/n6_combinatorial", 6, method_i);
    bench_sub_optimal(c, "evaluate/n3_method_i", 3, method_i);
    bench_sub_optimal(c, "evaluate/n4_method_i", 4, method_i);
    bench_sub_optimal(c, "evaluate/n6_combinatorial", 6, method_i);
    bench_sub_optimal(
        c,
        "evaluate/n6_method_ii",
        6,
        Options {
            method: Method::II,
            ..method_i
        },
    );
    bench_sub_optimal(c, "evaluate/n8_combinatorial", 8, method_i);
    // Soft pads against the same sets as point contacts (docs/contact-models.md). At
    // n = 2 the pair's line misses the load, so the torsions carry a moment (point
    // pairs are infeasible there, and still fully evaluated).
    for n in [2, 3, 4] {
        bench_sub_optimal_into(c, &format!("evaluate_into/n{n}_point"), n, method_i);
        bench_into_sets(
            c,
            &format!("evaluate_into/n{n}_soft"),
            soft_sets(n),
            method_i,
        );
    }
    bench_socp(c, "socp/n3", 3);
    bench_socp(c, "socp/n4", 4);
    bench_socp(c, "socp/n6", 6);
}

criterion_group!(benches, force);

/// With `FORCE_CPU_LOOP=n` (n = 3, 4, 6 or 8; 0 for an empty loop), runs
/// `FORCE_CPU_ITERS` (default 4 million) `evaluate_into` calls on the benchmark's
/// size-n sets instead of criterion, for `perf stat -e task-clock`: on a shared
/// machine the process's own CPU time is steadier than criterion's wall clock.
fn cpu_loop(n: usize) {
    let iters: usize = std::env::var("FORCE_CPU_ITERS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(4_000_000);
    let sets = sets(n.max(2));
    let load = load();
    let options = Options::default();
    let mut out = Evaluation::new();
    let mut acc = 0.0;
    for k in 0..iters {
        if n > 0 {
            evaluate_into(
                black_box(&sets[k % sets.len()]),
                black_box(&load),
                black_box(&options),
                None,
                &mut out,
            );
        }
        acc += black_box(out.max_finger_force);
    }
    println!("{iters} calls, checksum {acc}");
}

fn main() {
    if let Some(n) = std::env::var("FORCE_CPU_LOOP")
        .ok()
        .and_then(|s| s.parse().ok())
    {
        cpu_loop(n);
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
