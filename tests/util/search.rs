//! Shared helpers of the search tests: run a JSON request on the built-ins and check a
//! returned grasp's physics independently of the code that produced it.

use graspd::object::{PreparedObject, builtin};
use graspd::service::search::run;
use graspd::service::{Builtins, Failure};
use graspd::wire::WireError;
use graspd::wire::search::{SearchLimits, SearchResponse};
use serde_json::Value;
use std::sync::Arc;

/// The built-in object `builtin:NAME`.
pub fn builtins(id: &str) -> Option<Arc<PreparedObject>> {
    id.strip_prefix("builtin:").and_then(builtin::get)
}

/// Runs `request` against the built-ins.
pub fn search(request: &Value) -> Result<SearchResponse, WireError> {
    run(
        request.to_string().as_bytes(),
        &Builtins,
        &SearchLimits::default(),
    )
    .map_err(Failure::into_request)
}

/// Runs `request` against one given object (whatever the request's `object` says).
pub fn search_on(
    object: Arc<PreparedObject>,
    request: &Value,
) -> Result<SearchResponse, WireError> {
    let resolve = move |_: &str| Some(object.clone());
    run(
        request.to_string().as_bytes(),
        &resolve,
        &SearchLimits::default(),
    )
    .map_err(Failure::into_request)
}

fn v3(v: &[f64; 3]) -> nalgebra::Vector3<f64> {
    nalgebra::Vector3::new(v[0], v[1], v[2])
}

/// Asserts every grasp of `r` is in equilibrium with the wrench (1e-9 relative), its
/// finger forces and torsions summed here, and that every contact lies within its true
/// friction limit at `mu` (the soft limit with each contact's `gamma`: its patch's, or the
/// answer's `torsion_gamma`),
/// recomputed from the JSON.
pub fn assert_physically_valid(r: &SearchResponse, mu: f64) {
    assert_physically_valid_within(r, mu, 1e-9);
}

/// As [`assert_physically_valid`], with equilibrium to `tol` relative. Two contacts
/// balance a load only when their line meets its wrench axis; a generated pair misses
/// it by nanometres, which the force core accepts up to its `RESIDUAL_TOL` (1e-6).
pub fn assert_physically_valid_within(r: &SearchResponse, mu: f64, tol: f64) {
    let f_load = v3(&r.wrench.force);
    let m_load = v3(&r.wrench.moment);
    for g in &r.grasps {
        let mut f = nalgebra::Vector3::zeros();
        let mut m = nalgebra::Vector3::zeros();
        let mut scale: f64 = f_load.norm() + m_load.norm();
        for c in &g.contacts {
            let p = v3(&c.position);
            let force = v3(&c.force);
            f += force;
            let n = v3(&c.normal);
            m += p.cross(&force) + n * c.torsion;
            scale = scale.max(force.norm());
            assert!((n.norm() - 1.0).abs() < 1e-9, "normal not unit: {n:?}");
            let fn_ = -force.dot(&n);
            let ft = (force + n * fn_).norm();
            assert!(
                fn_ > 0.0,
                "grasp {} pulls on the object: F·n = {}",
                g.rank,
                -fn_
            );
            // A closed jaw's soft pad twists with its patch's (2/3)·mu·radius, unless
            // the request gave the torsion length (the answer's hand says it).
            if let (Some(p), Some(nominal)) = (&c.patch, r.hand.torsion_gamma) {
                let from_patch = 2.0 / 3.0 * mu * p.radius;
                assert!(
                    (c.gamma - from_patch).abs() <= 1e-12 || c.gamma == nominal,
                    "grasp {}: gamma {} is neither the patch's {from_patch} nor the hand's {nominal}",
                    g.rank,
                    c.gamma
                );
            }
            let twist = match r.hand.torsion_gamma {
                Some(_) if c.torsion != 0.0 => c.torsion / c.gamma,
                _ => {
                    assert_eq!(c.torsion, 0.0, "a point contact with torsion");
                    0.0
                }
            };
            assert!(
                (ft / mu).hypot(twist) <= fn_ * (1.0 + 1e-9) + 1e-12,
                "grasp {}: |Ft| {ft}, torsion {} over the limit of mu {mu} at Fn {fn_}",
                g.rank,
                c.torsion
            );
        }
        assert!(
            (f - f_load).norm() <= tol * scale,
            "grasp {}: force residual {}",
            g.rank,
            (f - f_load).norm()
        );
        assert!(
            (m - m_load).norm() <= tol * scale.max(1.0),
            "grasp {}: moment residual {}",
            g.rank,
            (m - m_load).norm()
        );
    }
}
