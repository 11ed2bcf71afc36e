//! Judging one candidate: constraints, the force solution on the true normals, scores.

use super::candidates::ContactSet;
use super::constraints::{Rejection, Rejections, balances_only};
use super::load::Stability;
use super::params::{Hand, MAX_FINGERS, Weights};
use super::score::{Scores, combined, scores};
use crate::force::{self, Contact, Evaluation, Load, Options, Real, WrenchAxis};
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
}

/// A candidate that passed every constraint.
#[derive(Clone, Debug)]
pub struct Assessed {
    pub evaluation: Evaluation,
    pub scores: Scores,
    pub score: Real,
}

impl Judge<'_> {
    /// The force-core contacts of `set`: its true normals and the hand's real mu.
    pub fn contacts(&self, set: &ContactSet) -> ArrayVec<Contact, MAX_FINGERS> {
        set.iter()
            .map(|p| p.contact(self.hand.mu, self.hand.contact))
            .collect()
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
        force::evaluate_into(&self.contacts(set), self.load, &self.options, None, scratch);
        *evaluated += 1;
        if !rejections.check_forces(scratch, self.hand) {
            return None;
        }
        let s = scores(
            set,
            scratch,
            self.axis,
            self.hand.mu,
            &self.hand.contact,
            self.stability,
        );
        if balances_only(&self.hand.contact, s.com_above_contact_line) {
            rejections.add(Rejection::Unstable);
            return None;
        }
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
        Some(combined(&scores, self.weights, self.hand.mu))
    }

    /// Checks `set` against every constraint (a rejection is counted in `rejections`)
    /// and keeps the whole result: for the few grasps returned.
    pub fn assess(&self, set: &ContactSet, rejections: &mut Rejections) -> Option<Assessed> {
        let mut evaluation = Evaluation::default();
        let scores = self.check(set, &mut evaluation, rejections, &mut 0)?;
        let score = combined(&scores, self.weights, self.hand.mu);
        Some(Assessed {
            evaluation,
            scores,
            score,
        })
    }
}
