//! Grasp search: physical validity of every result, the paper's heuristic on the
//! built-ins, constraints that explain themselves, determinism.

use crate::util::search as search_common;

use graspd::object::builtin;
use graspd::wire::WireErrorKind;
use search_common::*;
use serde_json::json;

fn v3(v: &[f64; 3]) -> nalgebra::Vector3<f64> {
    nalgebra::Vector3::new(v[0], v[1], v[2])
}

#[test]
fn every_grasp_is_in_equilibrium_inside_the_true_cones() {
    for (object, fingers) in [
        ("builtin:box", 3),
        ("builtin:can", 3),
        ("builtin:mug", 4),
        ("builtin:ball-40mm", 2),
    ] {
        let r = search(&json!({
            "object": object,
            "load": {"mass": 0.3},
            "hand": {"fingers": fingers, "mu": 0.6, "safety": 1.2},
            "search": {"candidates": 3000, "seed": 7, "top_k": 5}
        }))
        .unwrap();
        assert!(
            !r.grasps.is_empty(),
            "{object}: no grasp, hint {:?}",
            r.hint
        );
        assert_physically_valid(&r, 0.6);
        for g in &r.grasps {
            assert!(
                g.scores.friction_margin >= -1e-9,
                "{object}: negative margin"
            );
            assert_eq!(g.contacts.len(), fingers);
        }
    }
}

#[test]
fn sphere_under_a_pure_force_is_gripped_around_the_axis() {
    let r = search(&json!({
        "object": "builtin:unit-sphere",
        "load": {"gravity": [0, 0, 0], "force": [0, 0, 10], "point": [0, 0, 0]},
        "hand": {"fingers": 3, "mu": 0.5, "safety": 1.2},
        "search": {"candidates": 4000, "seed": 3, "top_k": 3}
    }))
    .unwrap();
    assert_eq!(r.grasps.len(), 3, "hint {:?}", r.hint);
    assert_physically_valid(&r, 0.5);
    for g in &r.grasps {
        let c = v3(&g.centroid);
        let off_axis = (c.x * c.x + c.y * c.y).sqrt();
        assert!(
            off_axis <= 0.05,
            "grasp {}: centroid {off_axis} m off the axis (radius 1 m)",
            g.rank
        );
    }
}

#[test]
fn hex_nut_under_the_papers_load_is_gripped_on_alternate_faces() {
    let r = search(&json!({
        "object": "builtin:hex-nut",
        "load": {"gravity": [0, 0, 0], "force": [0, 0, 10], "point": [0, 0, 0], "couple": [0, 0, 1]},
        "hand": {"fingers": 3, "mu": 0.25},
        "search": {"candidates": 6000, "seed": 1, "top_k": 3}
    }))
    .unwrap();
    let best = r
        .grasps
        .first()
        .unwrap_or_else(|| panic!("no grasp: {:?}", r.hint));
    // Side faces of the hexagon have horizontal normals 60° apart; alternate faces are 120° apart.
    let angles: Vec<f64> = best
        .contacts
        .iter()
        .map(|c| {
            assert!(
                c.normal[2].abs() < 1e-6,
                "contact on an end face: {:?}",
                c.normal
            );
            c.normal[1].atan2(c.normal[0]).to_degrees()
        })
        .collect();
    for i in 0..3 {
        for j in i + 1..3 {
            let mut d = (angles[i] - angles[j]).abs() % 360.0;
            if d > 180.0 {
                d = 360.0 - d;
            }
            assert!(
                (d - 120.0).abs() < 1.0,
                "faces {angles:?} are not alternate"
            );
        }
    }
}

#[test]
fn box_under_gravity_with_two_fingers_is_gripped_on_opposite_side_faces() {
    let (lo, _) = builtin::get("box").unwrap().aabb();
    let r = search(&json!({
        "object": "builtin:box",
        "hand": {"fingers": 2, "mu": 0.6, "keep_out": [{"point": [0, 0, lo.z], "normal": [0, 0, 1]}]},
        "search": {"candidates": 4000, "seed": 2, "top_k": 3}
    }))
    .unwrap();
    let best = r
        .grasps
        .first()
        .unwrap_or_else(|| panic!("no grasp: {:?}", r.hint));
    let n0 = v3(&best.contacts[0].normal);
    let n1 = v3(&best.contacts[1].normal);
    assert!(n0.dot(&n1) < -0.999, "normals {n0:?} {n1:?} not opposite");
    assert!(n0.z.abs() < 1e-6, "not a side face: {n0:?}");
    assert_physically_valid(&r, 0.6);
}

/// A 200 x 150 x 3 mm plate lying flat.
fn thin_plate() -> std::sync::Arc<graspd::object::PreparedObject> {
    let mesh = builtin::cuboid([0.2, 0.15, 0.003]);
    let limits = graspd::object::Limits::default();
    let plate = graspd::object::load_triangles(
        mesh.vertices,
        mesh.triangles,
        graspd::object::Units::M,
        &limits,
        "plate",
    );
    std::sync::Arc::new(plate.expect("plate loads"))
}

#[test]
fn a_thin_plate_with_a_tight_aperture_and_low_friction_names_what_binds() {
    let r = search_on(
        thin_plate(),
        &json!({
            "object": "plate",
            "load": {"mass": 0.5},
            "hand": {"fingers": 2, "mu": 0.1, "max_span": 0.05},
            "search": {"candidates": 3000, "seed": 4}
        }),
    )
    .unwrap();
    assert!(
        r.grasps.is_empty(),
        "a grasp survived: {:?}",
        r.grasps[0].contacts
    );
    let hint = r.hint.expect("a hint when nothing survived");
    assert!(
        hint.contains("too_wide") && hint.contains("hand.max_span"),
        "{hint}"
    );
    assert!(
        ["slips", "infeasible", "ill_posed"]
            .iter()
            .any(|reason| hint.contains(reason)),
        "the friction side is not named: {hint}"
    );
    let rejected = &r.stats.rejected;
    use graspd::search::Rejection::*;
    let total: u64 = [
        KeepOut,
        TooClose,
        TooWide,
        IllPosed,
        Infeasible,
        InteractionFailed,
        Slips,
        ForceLimit,
    ]
    .into_iter()
    .map(|reason| rejected.count(reason))
    .sum();
    assert_eq!(
        total, r.stats.generated,
        "every generated candidate is counted once"
    );
    assert!(rejected.count(TooWide) > 0);
}

#[test]
fn the_same_plate_with_a_wide_hand_and_grippy_pads_is_held() {
    let r = search_on(
        thin_plate(),
        &json!({
            "object": "plate",
            "load": {"mass": 0.5},
            "hand": {"fingers": 3, "mu": 0.9, "max_span": 0.3},
            "search": {"candidates": 3000, "seed": 4, "top_k": 3}
        }),
    )
    .unwrap();
    assert!(!r.grasps.is_empty(), "hint: {:?}", r.hint);
    assert_physically_valid(&r, 0.9);
}

#[test]
fn axis_guided_sampling_beats_uniform_on_the_builtins() {
    // The best of 1,500 candidates is a tail statistic: compare means over seeds.
    for name in builtin::NAMES {
        let load = match *name {
            "hex-nut" => json!({"gravity": [0, 0, 0], "force": [0, 0, 10], "couple": [0, 0, 1]}),
            "unit-sphere" => json!({"gravity": [0, 0, 0], "force": [0, 0, 10]}),
            _ => json!({"mass": 0.3}),
        };
        let mean_best = |strategy: &str| {
            let seeds = 1..=4u64;
            let total: f64 = seeds
                .clone()
                .map(|seed| {
                    let r = search(&json!({
                        "object": format!("builtin:{name}"), "load": load,
                        "hand": {"fingers": 3, "mu": 0.4},
                        "search": {"candidates": 1500, "seed": seed, "top_k": 1, "strategy": strategy,
                                   "refine": false, "optimal": false}
                    }))
                    .unwrap();
                    r.grasps.first().map_or(0.0, |g| g.score)
                })
                .sum();
            total / seeds.count() as f64
        };
        let (axis, uniform) = (mean_best("axis"), mean_best("uniform"));
        assert!(axis > uniform, "{name}: axis {axis} <= uniform {uniform}");
    }
}

#[test]
fn same_request_same_answer_whatever_the_thread_count() {
    let request = json!({
        "object": "builtin:mug",
        "load": {"mass": 0.35},
        "hand": {"fingers": {"min": 2, "max": 4}, "mu": 0.7},
        "search": {"candidates": 3000, "seed": 11, "top_k": 6}
    });
    let answer = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let mut r = pool.install(|| search(&request).unwrap());
        r.stats.elapsed = std::time::Duration::ZERO;
        serde_json::to_string(&r).unwrap()
    };
    let one = answer(1);
    assert_eq!(one, answer(2));
    assert_eq!(one, answer(3));
}

#[test]
fn different_seeds_give_different_candidates() {
    let run = |seed: u64| {
        search(&json!({"object": "builtin:can", "load": {"mass": 0.4},
                       "search": {"candidates": 500, "seed": seed, "top_k": 1, "refine": false}}))
        .unwrap()
    };
    let (a, b) = (run(1), run(2));
    assert_ne!(
        a.grasps.first().map(|g| g.contacts[0].position),
        b.grasps.first().map(|g| g.contacts[0].position)
    );
}

#[test]
fn bad_requests_name_the_field() {
    let cases = [
        (
            json!({"object": "builtin:nope"}),
            "/object",
            WireErrorKind::NotFound,
        ),
        (
            json!({"object": "builtin:can", "hand": {"fingers": 11}}),
            "/hand/fingers",
            WireErrorKind::Invalid,
        ),
        (
            json!({"object": "builtin:can", "hand": {"fingers": 1}}),
            "/hand/fingers",
            WireErrorKind::Invalid,
        ),
        (
            json!({"object": "builtin:can", "hand": {"fingers": {"min": 4, "max": 3}}}),
            "/hand/fingers",
            WireErrorKind::Invalid,
        ),
        (
            json!({"object": "builtin:can", "hand": {"mu": 0}}),
            "/hand/mu",
            WireErrorKind::Invalid,
        ),
        (
            json!({"object": "builtin:can", "hand": {"mu": -0.3}}),
            "/hand/mu",
            WireErrorKind::Invalid,
        ),
        (
            json!({"object": "builtin:can", "search": {"candidates": 0}}),
            "/search/candidates",
            WireErrorKind::Invalid,
        ),
        (
            json!({"object": "builtin:can", "search": {"candidates": 10_000_000}}),
            "/search/candidates",
            WireErrorKind::TooLarge,
        ),
        (
            json!({"object": "builtin:can", "search": {"strategy": "best"}}),
            "/search/strategy",
            WireErrorKind::Malformed,
        ),
        (
            json!({"object": "builtin:can", "load": {"gravity": [0, 0]}}),
            "/load/gravity",
            WireErrorKind::Malformed,
        ),
        (
            json!({"object": "builtin:can", "load": {"gravity": [0, 0, 0]}}),
            "/load",
            WireErrorKind::Invalid,
        ),
        (
            json!({"object": "builtin:can", "hand": {"mu": "high"}}),
            "/hand/mu",
            WireErrorKind::Malformed,
        ),
        (
            json!({"object": "builtin:can", "hand": {"keep_out": [{"point": [0, 0, 0], "normal": [0, 0, 0]}]}}),
            "/hand/keep_out/0/normal",
            WireErrorKind::Invalid,
        ),
        (
            json!({"object": "builtin:can", "hand": {"max_span": 0.1, "maxspan": 1}}),
            "/hand",
            WireErrorKind::Malformed,
        ),
        (
            json!({"object": "builtin:can", "hand": {"fingers": "three"}}),
            "/hand/fingers",
            WireErrorKind::Malformed,
        ),
        (
            json!({"object": "builtin:can", "hand": {"fingers": {"min": 2}}}),
            "/hand/fingers",
            WireErrorKind::Malformed,
        ),
    ];
    // A finger count that is neither form says what the two forms are.
    let e = search(&json!({"object": "builtin:can", "hand": {"fingers": [2, 4]}})).unwrap_err();
    assert!(e.message.contains("a range such as"), "{e}");
    for (request, pointer, kind) in cases {
        let e = search(&request).expect_err(&request.to_string());
        assert!(
            e.pointer.starts_with(pointer),
            "{request}: pointer {:?}, wanted {pointer}",
            e.pointer
        );
        assert_eq!(e.kind, kind, "{request}: {e}");
    }
}

#[test]
fn design_mu_is_safety_by_another_name() {
    let request = |hand: serde_json::Value| {
        let mut r = search(
            &json!({"object": "builtin:can", "load": {"mass": 0.4}, "hand": hand,
                                   "search": {"candidates": 600, "top_k": 2}}),
        )
        .unwrap();
        r.stats.elapsed = std::time::Duration::ZERO;
        r
    };
    let by_safety = request(json!({"mu": 0.6, "safety": 2.0}));
    let by_design = request(json!({"mu": 0.6, "design_mu": 0.3}));
    assert_eq!(by_safety.hand.design_mu, 0.3);
    assert_eq!(
        serde_json::to_string(&by_safety).unwrap(),
        serde_json::to_string(&by_design).unwrap()
    );
}

#[test]
fn non_finite_numbers_are_refused() {
    let e = graspd::service::search::run(
        br#"{"object": "builtin:can", "hand": {"mu": 1e999}}"#,
        &graspd::service::Builtins,
        &Default::default(),
    )
    .unwrap_err()
    .into_request();
    assert!(e.pointer.starts_with("/hand/mu"), "{e}");
}
