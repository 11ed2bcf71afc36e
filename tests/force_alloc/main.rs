//! `force::evaluate` does not touch the heap for n <= 8 (nor up to MAX_CONTACTS):
//! a counting global allocator, in this test binary only, sees no allocation.

use graspd::force::{Contact, ContactModel, Interaction, Load, Method, Options, Vec3, evaluate};
use stats_alloc::{INSTRUMENTED_SYSTEM, Region, StatsAlloc};
use std::alloc::System;
use std::hint::black_box;

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

/// `n` contacts on a unit sphere (a deterministic spiral), true normals radial.
fn contacts(n: usize) -> Vec<Contact> {
    (0..n)
        .map(|i| {
            let t = (i as f64 + 0.5) / n as f64;
            let z = 1.0 - 2.0 * t;
            let r = (1.0 - z * z).sqrt();
            let phi = i as f64 * 2.399963;
            let p = Vec3::new(r * phi.cos(), r * phi.sin(), z);
            Contact {
                position: p,
                normal: Some(p),
                mu: 0.5,
                model: ContactModel::Point,
            }
        })
        .collect()
}

/// One test only: the counter is global, so a second test running in parallel would
/// be counted too.
#[test]
fn evaluate_does_not_allocate() {
    // The counter works: a `Vec` is seen.
    let region = Region::new(GLOBAL);
    let v = black_box(vec![1u8; 64]);
    assert!(region.change().allocations >= 1);
    drop(v);

    let load = Load {
        force: Vec3::new(0.3, -0.2, -9.81),
        point: Vec3::new(0.05, 0.02, 0.1),
        couple: Vec3::new(0.0, 0.1, 0.2),
    };
    // Inputs built before counting starts.
    let sets: Vec<Vec<Contact>> = (2..=16).map(contacts).collect();
    let mut planar = contacts(6);
    planar.iter_mut().for_each(|c| c.position.z = 0.0);
    let options: Vec<Options> = [Method::I, Method::II]
        .into_iter()
        .flat_map(|method| {
            [
                Interaction::Combinatorial,
                Interaction::Paper,
                Interaction::Radial,
            ]
            .map(|interaction| Options {
                method,
                interaction,
                safety: 1.5,
            })
        })
        .collect();

    let region = Region::new(GLOBAL);
    let mut evaluated = 0;
    for set in sets.iter().chain(std::iter::once(&planar)) {
        for o in &options {
            let ev = evaluate(black_box(set), black_box(&load), black_box(o));
            evaluated += black_box(ev.fingers().len());
        }
    }
    // The streaming entry point with a reused buffer.
    let mut out = graspd::force::Evaluation::new();
    for set in &sets[..7] {
        graspd::force::evaluate_into(black_box(set), &load, &options[0], None, &mut out);
        evaluated += black_box(out.fingers().len());
    }
    // Ill-posed inputs take the early returns; they must not allocate either.
    let zero = Load {
        force: Vec3::zeros(),
        ..load
    };
    evaluated += evaluate(&sets[1], &zero, &options[0]).fingers().len();
    let stats = region.change();
    assert_eq!(stats.allocations, 0, "{stats:?}");
    assert_eq!(stats.reallocations, 0, "{stats:?}");
    assert!(evaluated > 0);
}
