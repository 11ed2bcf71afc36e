//! Every measure of one grasp at once: what the search answers for each returned grasp
//! and what `/v1/evaluate` answers for a contact set.

use super::{Quality, QualityParams, Robust, RobustParams, evaluate, graspnet_score};
use crate::cancel::Cancel;
use crate::force::{Contact, Real, Vec3};

/// Force closure, ε and volume, the GraspNet score and, when asked for, the robust ε.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measures {
    pub quality: Quality,
    /// The smallest GraspNet mu at which the grasp is force closure.
    pub graspnet_score: Option<Real>,
    pub robust: Option<Robust>,
}

/// All the measures of `contacts`; `project` maps a perturbed point to the surface point
/// and outward normal there (the robust samples only).
pub fn measure(
    contacts: &[Contact],
    params: &QualityParams,
    robust_params: Option<&RobustParams>,
    project: &(dyn Fn(&Vec3) -> Option<(Vec3, Vec3)> + Sync),
) -> Measures {
    measure_until(contacts, params, robust_params, project, &Cancel::never())
}

/// [`measure`], with the robust samples skipped once `cancel` is set (the answer is
/// then meaningless: the caller drops it).
pub fn measure_until(
    contacts: &[Contact],
    params: &QualityParams,
    robust_params: Option<&RobustParams>,
    project: &(dyn Fn(&Vec3) -> Option<(Vec3, Vec3)> + Sync),
    cancel: &Cancel,
) -> Measures {
    // Each step is one or more hulls that cannot be stopped half-way (the volume's whole
    // hull above all): the flag is read between them.
    let quality = evaluate(contacts, params);
    if cancel.is_cancelled() {
        return Measures {
            quality,
            graspnet_score: None,
            robust: None,
        };
    }
    Measures {
        quality,
        graspnet_score: graspnet_score(contacts, params),
        robust: robust_params
            .map(|r| super::robust::robust_until(contacts, params, r, project, cancel)),
    }
}
