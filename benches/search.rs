//! Search benchmarks: 10,000 candidates, 3 fingers, a 40k-triangle mesh, top 10; the
//! scoring throughput on one thread; the 1 -> 2 thread speed-up. Before timing, prints
//! the best score of each strategy on the built-ins (the figures of BENCHMARKS.md).
//!
//! Run with `cargo bench --bench search` (`SEARCH_SKIP_FIGURES=1` skips the figures).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use graspd::force::optimal::{self, Objective};
use graspd::force::{Contact, ContactModel, Evaluation, Options, Vec3, evaluate_into};
use graspd::object::{Limits, PreparedObject, Units, builtin, load_triangles};
use graspd::search::{self, Hand, Problem, Settings, Strategy, TaskLoad};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::fmt::Write;
use std::hint::black_box;

/// A uv sphere of `radius` (m) with `rings` rings and `segments` segments
/// (2·segments·(rings − 1) triangles), loaded as an upload is, named `name`.
fn sphere(radius: f64, rings: usize, segments: usize, name: &str) -> PreparedObject {
    let sphere = builtin::uv_sphere(radius, rings, segments);
    load_triangles(
        sphere.vertices,
        sphere.triangles,
        Units::M,
        &Limits::default(),
        name,
    )
    .expect("the generated sphere loads")
}

fn forty_k_mesh() -> PreparedObject {
    // 100 rings x 200 segments: 2 * 200 * 99 = 39,600 triangles, radius 5 cm.
    sphere(0.05, 100, 200, "uv-sphere-40k")
}

fn hand(fingers: usize) -> Hand {
    Hand {
        fingers_min: fingers,
        fingers_max: fingers,
        mu: 0.5,
        contact: ContactModel::Point,
        patch_torsion: true,
        safety: graspd::wire::search::DEFAULT_SAFETY,
        max_finger_force: None,
        min_spacing: 0.0,
        max_span: None,
        aperture: None,
        keep_out: Vec::new(),
    }
}

fn gravity_on(object: &PreparedObject, mass: f64) -> TaskLoad {
    TaskLoad {
        gravity: Vec3::new(0.0, 0.0, -9.81),
        mass,
        com: object.com.unwrap_or_else(Vec3::zeros),
        force: Vec3::zeros(),
        point: Vec3::zeros(),
        couple: Vec3::zeros(),
    }
}

/// Seeds the strategy figures average over (the best of 1,500 is a noisy tail statistic).
const SEEDS: [u64; 8] = [1, 2, 3, 4, 5, 6, 7, 8];

fn print_strategy_figures() {
    // Profiling one benchmark (under callgrind, say) does not need these.
    if std::env::var_os("SEARCH_SKIP_FIGURES").is_some() {
        return;
    }
    eprintln!(
        "best combined score by strategy: mean over seeds 1-8 of the best of 1,500 candidates \
         (3 fingers, mu 0.4, safety 1.5, no refinement; 0 when none survived)"
    );
    for name in builtin::NAMES {
        let object = builtin::get(name).expect("built-in");
        let mut task = gravity_on(&object, 0.3);
        if *name == "hex-nut" || *name == "unit-sphere" {
            task = TaskLoad {
                gravity: Vec3::zeros(),
                force: Vec3::new(0.0, 0.0, 10.0),
                couple: Vec3::new(0.0, 0.0, if *name == "hex-nut" { 1.0 } else { 0.0 }),
                ..task
            };
        }
        let hand = Hand { mu: 0.4, ..hand(3) };
        let mut line = format!("  {name:12}");
        for strategy in [
            Strategy::Uniform,
            Strategy::Antipodal,
            Strategy::Axis,
            Strategy::Mixed,
        ] {
            let mut total = 0.0;
            for seed in SEEDS {
                let settings = Settings {
                    candidates: 1500,
                    seed,
                    top_k: 1,
                    strategy,
                    refine: false,
                    optimal: false,
                    ..Settings::default()
                };
                let problem = Problem {
                    gripper: None,
                    quality: None,
                    robust: None,
                    object: &object,
                    load: task.supplied(),
                    stability: task.stability(),
                    hand: &hand,
                    settings: &settings,
                    scene: None,
                };
                let best = search::run(&problem)
                    .ok()
                    .and_then(|o| o.grasps.first().map(|g| g.assessed.score));
                total += best.unwrap_or(0.0);
            }
            write!(line, "  {strategy:?}={:.4}", total / SEEDS.len() as f64).unwrap();
        }
        eprintln!("{line}");
    }
}

/// The Robotiq 2F-85 on a 60 mm ball of 39,600 triangles (it opens 85 mm): 10,000
/// candidates, top 10, every candidate that could enter the best list planned with
/// collision checks of its finger and palm boxes; beside it the same search without
/// the hand model.
/// The built-in Robotiq 2F-85 as the search takes it: its hand and its gripper.
fn robotiq() -> (Hand, graspd::search::Gripper) {
    let description = graspd::hand::builtin::get("robotiq-2f-85").unwrap();
    let jaw = Hand {
        mu: description.mu,
        max_finger_force: Some(description.max_force),
        aperture: Some((description.min_aperture, description.max_aperture)),
        contact: description.contact_model(),
        patch_torsion: true,
        ..hand(2)
    };
    let gripper = graspd::search::Gripper {
        description,
        jaw: graspd::hand::JawOptions::default(),
        palm: graspd::hand::PalmOptions::default(),
        links: None,
        object_pose: nalgebra::Isometry3::identity(),
        hint: -Vec3::z(),
        approach_cone: None,
        workspace: None,
    };
    (jaw, gripper)
}

/// Issue 26: the Robotiq search (10k candidates, top 10) on an object reconstructed from
/// four cameras' cloud of the YCB mustard bottle (contacts on the observed surface), and
/// on a sphere of about the same triangle count.
fn bench_cloud_search(c: &mut Criterion) {
    use graspd::object::cloud::{CloudFormat, Sensed, Viewpoint, prepare};
    use graspd_test_util::camera::{pcd_binary, seen};
    let truth = graspd_test_util::object::scan("mustard_bottle_006");
    let bytes = pcd_binary(&seen(&truth, 4, 7).0, Vec3::zeros());
    let sensed = Sensed::File {
        format: CloudFormat::Pcd,
        bytes: &bytes,
        units: Units::M,
        viewpoint: Some(Viewpoint::Outward),
    };
    let cloud = prepare(&sensed, "mustard-cloud").expect("the cloud loads");
    // A uv sphere has 2·segments·(rings − 1) triangles: segments = 2·rings.
    let rings = ((cloud.triangle_count() as f64 / 4.0).sqrt()).round() as usize;
    let mesh = sphere(0.03, rings, 2 * rings, "sphere");
    eprintln!(
        "cloud object {} triangles, sphere {}",
        cloud.triangle_count(),
        mesh.triangle_count()
    );
    let (jaw, gripper) = robotiq();
    let settings = Settings {
        candidates: 10_000,
        seed: 1,
        top_k: 10,
        ..Settings::default()
    };
    let mut group = c.benchmark_group("cloud_search");
    group.sample_size(20);
    for (name, object) in [
        ("robotiq_on_the_cloud_object", &cloud),
        ("robotiq_on_a_sphere_of_as_many_triangles", &mesh),
    ] {
        let task = gravity_on(object, 0.3);
        let problem = Problem {
            gripper: Some(&gripper),
            quality: None,
            robust: None,
            object,
            load: task.supplied(),
            stability: task.stability(),
            hand: &jaw,
            settings: &settings,
            scene: None,
        };
        let found = search::run(&problem).unwrap();
        eprintln!("{name}: {} grasps", found.grasps.len());
        group.bench_function(name, |b| {
            b.iter(|| black_box(search::run(black_box(&problem)).unwrap()))
        });
    }
    group.finish();
}

fn bench_hand_search(c: &mut Criterion) {
    let object = sphere(0.03, 100, 200, "uv-sphere-40k-60mm");
    let task = gravity_on(&object, 0.2);
    let load = task.supplied();
    let (jaw, gripper) = robotiq();
    let settings = Settings {
        candidates: 10_000,
        seed: 1,
        top_k: 10,
        ..Settings::default()
    };
    let with_hand = Problem {
        gripper: Some(&gripper),
        quality: None,
        robust: None,
        object: &object,
        load,
        stability: task.stability(),
        hand: &jaw,
        settings: &settings,
        scene: None,
    };
    let outcome = search::run(&with_hand).unwrap();
    eprintln!(
        "robotiq on the 40k ball: {} grasps, {} feasible, {} posed, {} collision",
        outcome.grasps.len(),
        outcome.stats.feasible,
        outcome.stats.posed,
        outcome
            .stats
            .rejected
            .count(graspd::search::Rejection::Collision)
    );
    let without = Problem {
        gripper: None,
        ..with_hand
    };
    // What the service runs by default: soft pads, and every returned grasp's quality
    // (objective `both` ranks the finalists by ε too), with GraspIt!'s torque scale.
    let reference = object.com.unwrap_or_else(Vec3::zeros);
    let radius = object
        .mesh()
        .0
        .iter()
        .fold(0.0f64, |m, v| m.max((v - reference).norm()));
    let quality = graspd::quality::QualityParams::new(radius, reference);
    let with_quality = Problem {
        quality: Some(&quality),
        ..with_hand
    };
    // The hand search as it was before contact models and quality: point pads.
    let point_jaw = Hand {
        contact: ContactModel::Point,
        patch_torsion: true,
        ..jaw.clone()
    };
    let point_pads = Problem {
        hand: &point_jaw,
        ..with_hand
    };
    // The same search without the robustness re-check of the finalists (issue 24).
    let unperturbed = Settings {
        robustness: None,
        ..settings.clone()
    };
    let without_robustness = Problem {
        settings: &unperturbed,
        ..with_hand
    };
    let mut group = c.benchmark_group("hand_search");
    group.sample_size(20);
    group.bench_function("same_without_robustness", |b| {
        b.iter(|| black_box(search::run(black_box(&without_robustness)).unwrap()))
    });
    group.bench_function("robotiq_10k_candidates_40k_tris_top10_collision", |b| {
        b.iter(|| black_box(search::run(black_box(&with_hand)).unwrap()))
    });
    group.bench_function("same_with_quality_on_the_returned_grasps", |b| {
        b.iter(|| black_box(search::run(black_box(&with_quality)).unwrap()))
    });
    group.bench_function("same_with_point_pads_no_quality", |b| {
        b.iter(|| black_box(search::run(black_box(&point_pads)).unwrap()))
    });
    group.bench_function("same_without_hand_model", |b| {
        b.iter(|| black_box(search::run(black_box(&without)).unwrap()))
    });
    group.finish();
}

fn bench_search(c: &mut Criterion) {
    print_strategy_figures();
    let object = forty_k_mesh();
    let task = gravity_on(&object, 0.3);
    let load = task.supplied();
    let h3 = hand(3);
    let full = Settings {
        candidates: 10_000,
        seed: 1,
        top_k: 10,
        ..Settings::default()
    };
    let problem = Problem {
        gripper: None,
        quality: None,
        robust: None,
        object: &object,
        load,
        stability: task.stability(),
        hand: &h3,
        settings: &full,
        scene: None,
    };

    let mut group = c.benchmark_group("search");
    group.sample_size(20);
    group.bench_function("10k_candidates_3_fingers_40k_tris_top10", |b| {
        b.iter(|| black_box(search::run(black_box(&problem)).unwrap()))
    });
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        group.bench_function(
            format!("10k_candidates_3_fingers_40k_tris_top10_{threads}_threads"),
            |b| b.iter(|| pool.install(|| black_box(search::run(black_box(&problem)).unwrap()))),
        );
    }
    // Scoring throughput: generation + constraints + force core + scores, no refinement and
    // no SOCP, on one thread.
    let bare = Settings {
        refine: false,
        optimal: false,
        strategy: Strategy::Uniform,
        ..full.clone()
    };
    let bare_problem = Problem {
        settings: &bare,
        ..problem
    };
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    group.throughput(Throughput::Elements(10_000));
    group.bench_function("scoring_throughput_3_fingers_1_thread", |b| {
        b.iter(|| one.install(|| black_box(search::run(black_box(&bare_problem)).unwrap())))
    });
    group.finish();

    // Scoring a candidate with the sub-optimal method against scoring it with the optimum
    // (the SOCP on the true cones), on the same 200 uniform contact sets of the 40k mesh.
    let sets: Vec<Vec<Contact>> = {
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        (0..200)
            .map(|_| {
                (0..3)
                    .map(|_| {
                        let p = object.sample_point(&mut rng);
                        Contact {
                            position: p.position,
                            normal: Some(p.normal),
                            mu: 0.5,
                            model: ContactModel::Point,
                        }
                    })
                    .collect()
            })
            .collect()
    };
    let options = Options::default();
    let mut scoring = c.benchmark_group("candidate_scoring");
    scoring.throughput(Throughput::Elements(sets.len() as u64));
    scoring.bench_function("suboptimal_200_sets", |b| {
        let mut out = Evaluation::default();
        b.iter(|| {
            for set in &sets {
                evaluate_into(black_box(set), &load, &options, None, &mut out);
                black_box(&out);
            }
        })
    });
    scoring.sample_size(10);
    scoring.bench_function("socp_200_sets", |b| {
        b.iter(|| {
            for set in &sets {
                black_box(optimal::socp(
                    black_box(set),
                    &load,
                    &options,
                    Objective::MaxForce,
                ));
            }
        })
    });
    scoring.finish();
}

criterion_group!(benches, bench_hand_search, bench_search, bench_cloud_search);
criterion_main!(benches);
