//! The quality measures of one contact set, taken as a validated `quality` block asks
//! (docs/quality.md), and answered in their wire form.

use crate::cancel::Cancel;
use crate::force::{Contact, Vec3};
use crate::quality;
use crate::wire::quality::{QualityOut, QualityPlan, measures_out};

/// Every measure of `contacts` under `plan`; the robust one projects perturbed
/// positions with `project` (position and outward normal on the surface) and stops
/// taking samples once `cancel` is set.
pub fn measure(
    plan: &QualityPlan,
    contacts: &[Contact],
    project: &(dyn Fn(&Vec3) -> Option<(Vec3, Vec3)> + Sync),
    cancel: &Cancel,
) -> QualityOut {
    measures_out(
        &quality::measure_until(
            contacts,
            &plan.params,
            plan.robust.as_ref(),
            project,
            cancel,
        ),
        plan.robust.as_ref(),
    )
}
