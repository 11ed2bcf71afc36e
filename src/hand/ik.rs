//! Position inverse kinematics of one finger ([`FingerChain`]): joint values that put
//! the fingertip link's origin on a target, by damped least squares kept within the
//! joint limits (docs/search.md, "Finger links").
//!
//! Each iteration solves `dq = Jᵀ (J Jᵀ + λ² I)⁻¹ e` for the position error `e`, with
//! the 3 x n Jacobian `J` built from the joint frames (a turn about unit axis `a` at
//! `o` moves the tip by `a x (p - o)`, a slide by `a`, times a mimic's multiplier),
//! then clamps `q` to the limits. `J Jᵀ` is 3 x 3 whatever the finger's joint count,
//! so a step is one 3 x 3 solve. Seeds are tried in a fixed order, so the answer is
//! deterministic.

use super::links::{FingerChain, Motion};
use crate::force::Vec3;
use nalgebra::Matrix3;

/// Largest distance between the fingertip link's origin and its target that counts
/// as reached (m): well inside a fingertip's radius and a real finger's repeatability.
pub const IK_TOLERANCE: f64 = 5e-4;
/// Damped least squares iterations per seed.
const ITERATIONS: usize = 60;
/// The damping length λ (m): keeps steps finite near singular configurations (a
/// straight finger) at the cost of a few more iterations.
const DAMPING: f64 = 0.001;
/// Largest change of one variable in one step (rad or m).
const MAX_STEP: f64 = 0.5;
/// A descent that gains less than this share of its miss in an iteration has stalled
/// (against a limit, or at the nearest point of an unreachable target).
const STALL: f64 = 1e-2;
/// A seed whose descent stalls this far from the target (m) is taken as unreachable:
/// the other seeds are for local minima near the limits, which stall close by.
const HOPELESS: f64 = 0.02;

/// Where a finger reached.
#[derive(Clone, Debug, PartialEq)]
pub struct Reach {
    /// The finger's variables, within their limits.
    pub q: Vec<f64>,
    /// Distance left between the fingertip link's origin and the target (m).
    pub miss: f64,
}

impl Reach {
    /// Whether the target was reached within [`IK_TOLERANCE`].
    pub fn reached(&self) -> bool {
        self.miss <= IK_TOLERANCE
    }
}

/// Joint values putting `chain`'s fingertip at `target` (palm frame): from `seed` if
/// given, then from the middle of the limits, from zero (clamped) and from a quarter
/// and three quarters of the way; the first reach within tolerance, else the closest.
/// A seed that stalls more than [`HOPELESS`] away ends the search: the target is out
/// of the finger's reach.
pub fn reach(chain: &FingerChain, target: &Vec3, seed: Option<&[f64]>) -> Reach {
    let n = chain.dof();
    let at = |f: f64| -> Vec<f64> {
        chain
            .limits
            .iter()
            .map(|&(lo, hi)| lo + (hi - lo) * f)
            .collect()
    };
    let zero: Vec<f64> = chain
        .limits
        .iter()
        .map(|&(lo, hi)| 0.0_f64.clamp(lo, hi))
        .collect();
    let mut seeds: Vec<Vec<f64>> = seed
        .filter(|s| s.len() == n)
        .map(<[f64]>::to_vec)
        .into_iter()
        .collect();
    seeds.extend([at(0.5), zero, at(0.25), at(0.75)]);
    let mut best: Option<Reach> = None;
    for s in seeds {
        let r = descend(chain, target, s);
        if r.reached() {
            return r;
        }
        let hopeless = r.miss > HOPELESS;
        if best.as_ref().is_none_or(|b| r.miss < b.miss) {
            best = Some(r);
        }
        if hopeless {
            break;
        }
    }
    best.unwrap_or(Reach {
        q: Vec::new(),
        miss: f64::INFINITY,
    })
}

/// Damped least squares from `q`.
fn descend(chain: &FingerChain, target: &Vec3, mut q: Vec<f64>) -> Reach {
    let n = q.len();
    let mut frames: Vec<(Vec3, Vec3, usize, f64, bool)> = Vec::with_capacity(chain.steps.len());
    let mut columns = vec![Vec3::zeros(); n];
    let mut last = f64::INFINITY;
    for _ in 0..ITERATIONS {
        frames.clear();
        let tip = chain
            .walk(&q, |s, joint, _| {
                let (Some((v, mult, _)), axis) = (s.var, s.motion) else {
                    return;
                };
                let (a, turn) = match axis {
                    Motion::Turn(a) => (a.into_inner(), true),
                    Motion::Slide(a) => (a.into_inner(), false),
                    Motion::Fixed => return,
                };
                frames.push((joint.translation.vector, joint.rotation * a, v, mult, turn));
            })
            .translation
            .vector;
        let e = target - tip;
        let miss = e.norm();
        if !miss.is_finite() || miss <= IK_TOLERANCE * 1e-3 || miss > last * (1.0 - STALL) {
            break;
        }
        last = miss;
        columns.iter_mut().for_each(|c| *c = Vec3::zeros());
        for &(o, a, v, mult, turn) in &frames {
            columns[v] += mult * if turn { a.cross(&(tip - o)) } else { a };
        }
        let jjt: Matrix3<f64> = columns.iter().map(|c| c * c.transpose()).sum();
        let Some(inv) = (jjt + Matrix3::identity() * (DAMPING * DAMPING)).try_inverse() else {
            break;
        };
        let y = inv * e;
        let mut moved = 0.0_f64;
        for (k, c) in columns.iter().enumerate() {
            let step = c.dot(&y).clamp(-MAX_STEP, MAX_STEP);
            let (lo, hi) = chain.limits[k];
            let next = (q[k] + step).clamp(lo, hi);
            moved = moved.max((next - q[k]).abs());
            q[k] = next;
        }
        if moved < 1e-12 {
            break;
        }
    }
    // The error of the final q (the loop's last step may have moved it).
    let miss = (target - chain.tip(&q)).norm();
    Reach { q, miss }
}
