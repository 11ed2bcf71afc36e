//! Shared generators for the force property tests: random contact sets, loads and
//! options (proptest strategies), and comparisons.

use graspd::force::{Contact, ContactModel, Evaluation, Interaction, Load, Method, Options, Vec3};
use proptest::prelude::*;

/// A random problem: 2..=8 contacts in a 2 m box, a load of 0.1..20 N with its point
/// and couple anywhere nearby, mu 0.1..1, true normals sometimes (random unit vectors
/// tilted at most about 27° from the radial direction, like a convex object).
#[derive(Clone, Debug)]
pub struct Problem {
    pub contacts: Vec<Contact>,
    pub load: Load,
    pub options: Options,
}

fn vec3(r: f64) -> impl Strategy<Value = Vec3> {
    prop::array::uniform3(-r..r).prop_map(Vec3::from)
}

fn unit() -> impl Strategy<Value = Vec3> {
    prop::array::uniform3(-1.0f64..1.0)
        .prop_filter("not too short", |v| Vec3::from(*v).norm() > 0.1)
        .prop_map(|v| Vec3::from(v).normalize())
}

pub fn load() -> impl Strategy<Value = Load> {
    (unit(), 0.1f64..20.0, vec3(1.5), vec3(2.0)).prop_map(|(u, f, point, couple)| Load {
        force: u * f,
        point,
        couple,
    })
}

pub fn method() -> impl Strategy<Value = Method> {
    prop_oneof![Just(Method::I), Just(Method::II)]
}

/// Contacts only; `with_normals`: every contact gets a true normal.
pub fn contacts(
    n: std::ops::RangeInclusive<usize>,
    with_normals: bool,
) -> impl Strategy<Value = Vec<Contact>> {
    prop::collection::vec((vec3(1.0), unit(), 0.1f64..1.0), n).prop_map(move |raw| {
        let c = raw.iter().map(|r| r.0).sum::<Vec3>() / raw.len() as f64;
        raw.iter()
            .map(|(p, tilt, mu)| {
                let radial = (p - c).try_normalize(1e-9).unwrap_or(Vec3::z());
                let normal = (radial + tilt * 0.5).try_normalize(1e-9).unwrap_or(radial);
                Contact {
                    position: *p,
                    normal: with_normals.then_some(normal),
                    mu: *mu,
                    model: ContactModel::Point,
                }
            })
            .collect()
    })
}

/// A random problem; half of them carry true normals, half only postulated ones.
pub fn problem(n: std::ops::RangeInclusive<usize>) -> impl Strategy<Value = Problem> {
    (contacts(n, true), any::<bool>(), load(), method()).prop_map(
        |(mut contacts, keep, load, method)| {
            if !keep {
                contacts.iter_mut().for_each(|c| c.normal = None);
            }
            Problem {
                contacts,
                load,
                options: Options {
                    method,
                    interaction: Interaction::Combinatorial,
                    safety: 1.0,
                },
            }
        },
    )
}

/// The largest force magnitude in an evaluation (the comparison scale).
pub fn scale(ev: &Evaluation) -> f64 {
    ev.max_finger_force.max(1e-300)
}

/// `Σ|p_i − p̄|`-style spread: the largest distance of a contact from the centroid.
pub fn spread(contacts: &[Contact]) -> f64 {
    let c = contacts.iter().map(|c| c.position).sum::<Vec3>() / contacts.len() as f64;
    contacts
        .iter()
        .fold(0.0, |m, k| m.max((k.position - c).norm()))
}

/// Load moment about the contact centroid.
pub fn moment_about_centroid(contacts: &[Contact], load: &Load) -> Vec3 {
    let c = contacts.iter().map(|c| c.position).sum::<Vec3>() / contacts.len() as f64;
    (load.point - c).cross(&load.force) + load.couple
}
