//! Grasp quality measures: force closure, the Ferrari-Canny L1 epsilon, the hull volume,
//! the GraspNet-1Billion friction score and a Dex-Net-style robust epsilon. Definitions and
//! how they compare with GraspIt!, Dex-Net and GraspNet: docs/quality.md.
//!
//! Depends only on [`crate::force`] (the contact types). Pure maths; epsilon and force
//! closure come from the hull's facets nearest the origin ([`nearest`]), the volume from the
//! whole hull by the same steps, and the rare set those steps cannot vouch for is joggled
//! ([`joggle`]). Pure Rust, so the build needs no system library; per-thread scratch, so
//! callers may run many at once on rayon threads.
//!
//! The API `search` and `wire` build on (new items are added beside these, so callers
//! keep compiling):
//! - [`QualityParams`], [`Quality`], [`evaluate`], [`force_closure`], [`graspnet_score`],
//!   [`RobustParams`], [`Robust`], [`robust`](fn@robust), [`TANGENT_CONVENTION`],
//!   [`SOFT_CONVENTION`], [`DEFAULT_CONE_EDGES`], [`GRASPNET_MUS`]; added: [`epsilon`].

#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

mod degenerate;
pub mod graspnet;
pub mod hull;
pub mod joggle;
mod measures;
pub mod nearest;
mod pair;
pub mod params;
pub mod robust;
pub mod wrench;

pub use graspnet::{GRASPNET_MUS, graspnet_score};
pub use measures::{Measures, measure, measure_until};
pub use params::{DEFAULT_CONE_EDGES, QualityParams};
pub use robust::{Robust, RobustParams, robust};
pub use wrench::{SOFT_CONVENTION, TANGENT_CONVENTION, Wrench, contact_wrenches, tangents};

use crate::force::{Contact, Real, Vec3};

/// The quality of one grasp.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quality {
    /// The origin is strictly inside the hull of the contact wrenches.
    pub force_closure: bool,
    /// Ferrari-Canny L1: distance from the origin to the nearest facet of the hull; 0 when not
    /// force closure.
    pub epsilon: Real,
    /// 6-D volume of the same hull (GraspIt!'s QualVolume), whether or not the origin is
    /// inside; 0 when there is no 6-D hull.
    pub volume: Real,
    /// Why epsilon is 0: `None` exactly when `force_closure`.
    pub reason: Option<&'static str>,
    /// Number of contact wrenches (hull input points).
    pub wrenches: usize,
}

impl Quality {
    fn zero(reason: &'static str, wrenches: usize) -> Self {
        Quality {
            force_closure: false,
            epsilon: 0.0,
            volume: 0.0,
            reason: Some(reason),
            wrenches,
        }
    }
}

/// Checks every contact and answers the wrenches and the unit inward normals.
fn prepare(
    contacts: &[Contact],
    params: &QualityParams,
) -> Result<(Vec<Wrench>, Vec<Vec3>), &'static str> {
    params.validate()?;
    if contacts.is_empty() {
        return Err("no contacts");
    }
    let mut normals = Vec::with_capacity(contacts.len());
    let mut points = Vec::with_capacity(contacts.len() * (params.cone_edges + 2));
    for c in contacts {
        let n = wrench::check_contact(c)?;
        wrench::push_contact_wrenches(c, &n, params, &mut points);
        normals.push(n);
    }
    Ok((points, normals))
}

/// [`evaluate`], the volume only when asked for (it needs the triangulated hull).
pub(crate) fn evaluate_inner(
    contacts: &[Contact],
    params: &QualityParams,
    want_volume: bool,
) -> Quality {
    let (points, normals) = match prepare(contacts, params) {
        Ok(v) => v,
        Err(reason) => return Quality::zero(reason, 0),
    };
    let Some(rank) = hull::affine_rank(&points) else {
        return Quality::zero("the wrenches could not be analysed", points.len());
    };
    if rank < 6 {
        let reason = degenerate::reason(contacts, &normals, rank);
        return Quality::zero(reason, points.len());
    }
    // The volume needs the whole hull; epsilon and force closure come from the nearest
    // facets alone (nearest/). Points the method cannot vouch for are joggled (joggle.rs).
    let mut volume = 0.0;
    if want_volume {
        match joggle::volume(&points) {
            Ok(v) => volume = v,
            Err(reason) => return Quality::zero(reason, points.len()),
        }
    }
    let verdict = match joggle::origin(&points) {
        Ok(nearest::Nearest::Inside { epsilon }) => Ok(epsilon),
        Ok(nearest::Nearest::Outside) => Err("the origin is outside the hull"),
        Err(joggle::ON_BOUNDARY) => Err(joggle::ON_BOUNDARY),
        Err(reason) => return Quality::zero(reason, points.len()),
    };
    Quality {
        force_closure: verdict.is_ok(),
        epsilon: verdict.unwrap_or(0.0),
        volume,
        reason: verdict.err(),
        wrenches: points.len(),
    }
}

/// Force closure, epsilon and volume of a grasp (docs/quality.md). Never panics: a grasp that
/// cannot be scored answers epsilon 0 with the reason.
pub fn evaluate(contacts: &[Contact], params: &QualityParams) -> Quality {
    evaluate_inner(contacts, params, true)
}

/// Force closure, epsilon and reason of a grasp without the volume (`volume` is 0): what
/// [`evaluate`] answers otherwise, without building the whole hull (docs/quality.md).
pub fn epsilon(contacts: &[Contact], params: &QualityParams) -> Quality {
    evaluate_inner(contacts, params, false)
}

/// Force closure alone; agrees with [`evaluate`]`.force_closure`. Two contacts are decided
/// exactly without a hull (well under a microsecond); other sets refine only the hull's
/// facets nearest the origin (joggled when that cannot decide).
pub fn force_closure(contacts: &[Contact], params: &QualityParams) -> bool {
    if contacts.len() == 2
        && contacts.iter().all(|c| c.mu > 0.0)
        && let Some(pair) = pair_contacts(contacts, params)
    {
        return pair::force_closure(&pair[0], &pair[1], params.cone_edges);
    }
    evaluate_inner(contacts, params, false).force_closure
}

/// The two contacts of a pair in the form the exact test takes, or `None` when the inputs are
/// invalid (then the hull path answers with the reason).
fn pair_contacts(contacts: &[Contact], params: &QualityParams) -> Option<[pair::PairContact; 2]> {
    params.validate().ok()?;
    let one = |c: &Contact| -> Option<pair::PairContact> {
        let n = wrench::check_contact(c).ok()?;
        let (t1, t2) = tangents(&n, &c.position, &params.reference);
        Some(pair::PairContact {
            position: c.position,
            normal: n,
            t1,
            t2,
            mu: c.mu,
            gamma: c.model.gamma(),
        })
    };
    Some([one(&contacts[0])?, one(&contacts[1])?])
}
