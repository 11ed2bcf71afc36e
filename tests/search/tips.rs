//! A multi-finger hand's rounded fingertips (issue 24): each contact's patch, checked
//! against geometry computed here, not by the search's patch code. On the box, the
//! footprint a tip of the hand's `tip_radius` covers when pressed in by the compliance
//! lies on its face by at least `min_pad_overlap`; on the can's side, the patch's
//! radius is the disc two curved surfaces pressed together touch.

use super::scenes::bench;
use graspd::hand::builtin as hands;
use nalgebra::Vector3;
use serde_json::{Value, json};

/// The pads' compliance (`PAD_COMPLIANCE`), the depth a patch reaches.
const COMPLIANCE: f64 = 0.002;

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn v3(v: &Value) -> Vector3<f64> {
    Vector3::new(f(&v[0]), f(&v[1]), f(&v[2]))
}

fn tip_radius() -> f64 {
    let hand = hands::get("allegro").unwrap();
    hand.fingertips.unwrap().tip_radius.unwrap()
}

fn allegro_search(object: &str, min_pad_overlap: Option<f64>) -> Value {
    let mut request = json!({
        "object": object,
        "hand": {"gripper": "builtin:allegro", "mu": 0.8},
        "load": {"mass": 0.1},
        "search": {"candidates": 3000, "seed": 1, "top_k": 5}
    });
    if let Some(m) = min_pad_overlap {
        request["hand"]["min_pad_overlap"] = m.into();
    }
    bench().search(&request)
}

/// The share of the footprint disc (radius `foot`, in the plane of the face across
/// axis `k` at `c`) that lies on the box face of half-extents `half`.
fn footprint_on_face(c: &Vector3<f64>, k: usize, foot: f64, half: [f64; 3]) -> f64 {
    let (a, b) = match k {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    };
    let n = 80;
    let (mut inside, mut on) = (0, 0);
    for i in 0..n {
        for j in 0..n {
            let u = ((i as f64 + 0.5) / n as f64 * 2.0 - 1.0) * foot;
            let v = ((j as f64 + 0.5) / n as f64 * 2.0 - 1.0) * foot;
            if u * u + v * v > foot * foot {
                continue;
            }
            inside += 1;
            if (c[a] + u).abs() <= half[a] && (c[b] + v).abs() <= half[b] {
                on += 1;
            }
        }
    }
    on as f64 / inside as f64
}

#[test]
fn on_the_box_every_fingertip_footprint_lies_on_its_face() {
    let half = [0.05, 0.03, 0.02];
    let r = tip_radius();
    let foot = (r * r - (r - COMPLIANCE).powi(2)).sqrt();
    for min in [None, Some(0.95)] {
        let answer = allegro_search("builtin:box", min);
        let grasps = answer["grasps"].as_array().unwrap();
        assert_eq!(grasps.len(), 5, "{}", answer["hint"]);
        let least = min.unwrap_or(0.5);
        for g in grasps {
            for c in g["contacts"].as_array().unwrap() {
                let (p, n) = (v3(&c["position"]), v3(&c["normal"]));
                let k = (0..3)
                    .max_by(|&a, &b| n[a].abs().total_cmp(&n[b].abs()))
                    .unwrap();
                assert!(n[k].abs() > 0.999, "a contact on a face: {n}");
                let on = footprint_on_face(&p, k, foot, half);
                // The search's patch grid is 32 cells across the footprint.
                assert!(
                    on >= least - 0.04,
                    "grasp {}: footprint {on} on its face",
                    g["rank"]
                );
                let patch = &c["patch"];
                assert!(
                    (f(&patch["overlap"]) - on).abs() < 0.05,
                    "{patch} against {on}"
                );
                if on == 1.0 {
                    let radius = f(&patch["radius"]);
                    assert!(
                        (radius - foot).abs() < 0.05 * foot,
                        "{radius} against {foot}"
                    );
                }
            }
        }
        if min == Some(0.95) {
            let refused = &answer["stats"]["rejected"]["edge_contact"];
            assert!(
                f(refused) > 0.0,
                "an overlap of 0.95 refuses tips near edges"
            );
        }
    }
}

#[test]
fn on_the_can_a_fingertip_touches_the_disc_of_two_curved_surfaces() {
    // A sphere of radius r pressed by δ into a cylinder of radius R touches an ellipse
    // whose semi-minor axis (across the cylinder's axis) is about √(2δ·rR/(r + R)); on
    // a flat cap, the footprint's radius √(r² − (r − δ)²).
    let (r, big) = (tip_radius(), 0.033);
    let side = (2.0 * COMPLIANCE * r * big / (r + big)).sqrt();
    let cap = (r * r - (r - COMPLIANCE).powi(2)).sqrt();
    let answer = allegro_search("builtin:can", None);
    let grasps = answer["grasps"].as_array().unwrap();
    assert!(!grasps.is_empty(), "{}", answer["hint"]);
    let mut checked = 0;
    for g in grasps {
        for c in g["contacts"].as_array().unwrap() {
            let n = v3(&c["normal"]);
            let patch = &c["patch"];
            if f(&patch["overlap"]) < 0.999 {
                continue;
            }
            let want = if n.z.abs() < 0.01 {
                side
            } else if n.z.abs() > 0.999 {
                cap
            } else {
                continue;
            };
            let radius = f(&patch["radius"]);
            assert!(
                (radius - want).abs() < 0.1 * want,
                "{radius} against {want}: {c}"
            );
            checked += 1;
        }
    }
    assert!(
        checked >= 10,
        "only {checked} contacts on the side or a cap"
    );
}
