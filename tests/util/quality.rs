//! Shared helpers: contacts on a sphere, random grasps, rotations.

#![allow(dead_code)]

use graspd::force::{Contact, ContactModel, Real, Vec3};
use graspd::quality::QualityParams;
use nalgebra::{Rotation3, Unit};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// A point contact on the sphere of radius `r` about the origin, in direction `dir`.
pub fn on_sphere(r: Real, dir: Vec3, mu: Real) -> Contact {
    let u = dir.normalize();
    Contact::point(u * r, Some(u), mu)
}

pub fn soft(mut c: Contact, gamma: Real) -> Contact {
    c.model = ContactModel::Soft { gamma };
    c
}

/// Params about the origin with torque scale `lambda`.
pub fn params(m: usize, lambda: Real) -> QualityParams {
    QualityParams {
        cone_edges: m,
        torque_scale: lambda,
        reference: Vec3::zeros(),
    }
}

pub fn unit_vector(rng: &mut ChaCha8Rng) -> Vec3 {
    loop {
        let v = Vec3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let n = v.norm();
        if n > 0.1 && n <= 1.0 {
            return v / n;
        }
    }
}

pub fn rotation(rng: &mut ChaCha8Rng) -> Rotation3<Real> {
    let axis = Unit::new_normalize(unit_vector(rng));
    Rotation3::from_axis_angle(&axis, rng.random_range(0.0..std::f64::consts::TAU))
}

/// `n` contacts on the unit-ish sphere with jittered normals and positions, mixed models.
pub fn random_grasp(rng: &mut ChaCha8Rng, n: usize, soft_share: Real) -> Vec<Contact> {
    (0..n)
        .map(|_| {
            let dir = unit_vector(rng);
            let p = dir * rng.random_range(0.03..0.06);
            let normal = (dir + unit_vector(rng) * rng.random_range(0.0..0.4)).normalize();
            let mut c = Contact::point(p, Some(normal), rng.random_range(0.2..1.0));
            if rng.random_range(0.0..1.0) < soft_share {
                c.model = ContactModel::Soft {
                    gamma: rng.random_range(0.001..0.02),
                };
            }
            c
        })
        .collect()
}

/// `|a - b| <= tol * max(|a|, |b|)`.
pub fn rel_close(a: Real, b: Real, tol: Real) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs())
}
