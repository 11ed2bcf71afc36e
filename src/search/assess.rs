//! Judging one candidate: constraints, the force solution on the true normals, scores.

use super::candidates::ContactSet;
use super::constraints::{Rejection, Rejections, balances_only};
use super::gripper::HandPlan;
use super::load::Stability;
use super::params::{Hand, MAX_FINGERS, Objective, Weights};
use super::score::{Scores, combined, scores};
use crate::force::{self, Contact, ContactModel, Evaluation, Load, Options, Real, WrenchAxis};
use crate::hand::patch::Patch;
use crate::quality::{self, QualityParams};
use arrayvec::ArrayVec;

/// What every assessment of one search shares.
#[derive(Clone, Copy, Debug)]
pub struct Judge<'a> {
    pub load: &'a Load,
    /// Gravity's direction and the centre of mass, for two-contact stability.
    pub stability: Option<&'a Stability>,
    pub axis: &'a WrenchAxis,
    pub hand: &'a Hand,
    pub weights: &'a Weights,
    pub options: Options,
    pub objective: Objective,
    /// How ε is computed; required by objective `closure`, used by `both`.
    pub quality: Option<&'a QualityParams>,
    /// The patch each contact's pad or fingertip touches ([`Judge::for_plan`]);
    /// `None`: the hand's own contact model.
    pub patches: [Option<Patch>; MAX_FINGERS],
}

/// A candidate that passed every constraint.
#[derive(Clone, Debug)]
pub struct Assessed {
    pub evaluation: Evaluation,
    pub scores: Scores,
    pub score: Real,
}

impl<'a> Judge<'a> {
    /// The force-core contacts of `set`: its true normals and the hand's real mu.
    pub fn contacts(&self, set: &ContactSet) -> ArrayVec<Contact, MAX_FINGERS> {
        set.iter()
            .enumerate()
            .map(|(i, p)| p.contact(self.hand.mu, self.model_of(i)))
            .collect()
    }

    /// Contact `i`'s model: a soft pad's torsion from its patch when known.
    fn model_of(&self, i: usize) -> ContactModel {
        match self.patches.get(i).copied().flatten() {
            Some(patch) if self.hand.patch_torsion => {
                patch.contact_model(self.hand.contact, self.hand.mu)
            }
            _ => self.hand.contact,
        }
    }

    /// This judge for a candidate posed as `plan`: soft pads and fingertips twist with
    /// the torsion of the patches they touch (docs/contact-models.md); a jaw only when
    /// both its pads have one.
    pub fn for_plan(&self, plan: Option<&HandPlan>) -> Judge<'a> {
        let mut patches = [None; MAX_FINGERS];
        match plan {
            Some(HandPlan::Jaw(j)) if j.patches.iter().all(Option::is_some) => {
                patches[..2].copy_from_slice(&j.patches);
            }
            Some(HandPlan::Palm(p)) => {
                for (slot, patch) in patches.iter_mut().zip(&p.patches) {
                    *slot = *patch;
                }
            }
            _ => {}
        }
        Judge { patches, ..*self }
    }

    /// Checks `set` against every constraint, counting a rejection in `rejections`, and
    /// returns its separate scores when it passes. The force solution is left in
    /// `scratch` (reused, so streaming candidates copies no result); `evaluated` is
    /// incremented when the force core ran.
    fn check(
        &self,
        set: &ContactSet,
        scratch: &mut Evaluation,
        rejections: &mut Rejections,
        evaluated: &mut u64,
    ) -> Option<Scores> {
        if !rejections.check_geometry(set, self.hand) {
            return None;
        }
        let contacts = self.contacts(set);
        force::evaluate_into(&contacts, self.load, &self.options, None, scratch);
        *evaluated += 1;
        let closure = self.objective == Objective::Closure;
        let epsilon = if closure {
            // No particular load: the forces are answered, not required; force
            // closure decides, and ε ranks.
            let epsilon = self.quality.map_or(0.0, |q| {
                quality::evaluate_inner(&contacts, q, false).epsilon
            });
            if !(epsilon > 0.0) {
                rejections.add(Rejection::NotForceClosure);
                return None;
            }
            Some(epsilon)
        } else {
            if !rejections.check_forces(scratch, self.hand) {
                return None;
            }
            None
        };
        let gammas: ArrayVec<Real, MAX_FINGERS> =
            contacts.iter().map(|c| c.model.gamma()).collect();
        let mut s = scores(
            set,
            scratch,
            self.axis,
            self.hand.mu,
            &gammas,
            self.stability,
        );
        if !closure && balances_only(&self.hand.contact, s.com_above_contact_line) {
            rejections.add(Rejection::Unstable);
            return None;
        }
        s.epsilon = epsilon;
        Some(s)
    }

    /// Like [`Self::assess`], returning only the combined score: for streaming
    /// candidates through one reused `scratch` result.
    pub fn score(
        &self,
        set: &ContactSet,
        scratch: &mut Evaluation,
        rejections: &mut Rejections,
        evaluated: &mut u64,
    ) -> Option<Real> {
        let scores = self.check(set, scratch, rejections, evaluated)?;
        Some(self.combined(&scores))
    }

    /// The ranking score of `scores` under the objective: ε alone for `closure`, the
    /// weighted terms otherwise (ε among them once it is known).
    pub fn combined(&self, scores: &Scores) -> Real {
        match self.objective {
            Objective::Closure => scores.epsilon.unwrap_or(0.0).min(1.0),
            _ => combined(scores, self.weights, self.hand.mu),
        }
    }

    /// The candidate's ε, when this objective ranks by it and the quality parameters
    /// are known: `both` computes it for the finalists only (a hull each).
    pub fn epsilon(&self, set: &ContactSet) -> Option<Real> {
        let q = self.quality?;
        (self.objective != Objective::Load)
            .then(|| quality::evaluate_inner(&self.contacts(set), q, false).epsilon)
    }

    /// Checks `set` against every constraint (a rejection is counted in `rejections`)
    /// and keeps the whole result: for the few grasps returned.
    pub fn assess(&self, set: &ContactSet, rejections: &mut Rejections) -> Option<Assessed> {
        let mut evaluation = Evaluation::default();
        let mut scores = self.check(set, &mut evaluation, rejections, &mut 0)?;
        if scores.epsilon.is_none() {
            scores.epsilon = self.epsilon(set);
        }
        let score = self.combined(&scores);
        Some(Assessed {
            evaluation,
            scores,
            score,
        })
    }
}
