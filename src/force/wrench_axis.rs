//! The load's wrench axis (screw axis) `$`: direction, nearest point, `f`, `c`, pitch
//! (docs/method.md, "Conventions the paper leaves open").

use super::{Load, Real, Vec3};

/// The load's wrench axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WrenchAxis {
    /// `u = f_vec / |f_vec|`.
    pub direction: Vec3,
    /// Point of the axis nearest the world origin, `q = f_vec × M_O / f²`.
    pub point: Vec3,
    /// `f = |f_vec|`.
    pub force: Real,
    /// Moment about the axis, `c = M_O · u` (the same about every point of the axis).
    pub moment: Real,
    /// `c / f`, metres.
    pub pitch: Real,
}

impl WrenchAxis {
    /// Computes the wrench axis of `load`, moments about the world origin
    /// (`M_O = r × f_vec + C`). Returns `None` when the load force is zero (no axis)
    /// or the result is not finite.
    pub fn of_load(load: &Load) -> Option<WrenchAxis> {
        Self::about(load, &Vec3::zeros()).map(|(axis, _)| axis)
    }

    /// Like [`WrenchAxis::of_load`], and also returns the axis point nearest `origin`
    /// relative to `origin` (`u × M_o / f`, perpendicular to `u`). Working about the
    /// contact centroid keeps round-off small when the world origin is far away.
    #[inline]
    pub fn about(load: &Load, origin: &Vec3) -> Option<(WrenchAxis, Vec3)> {
        Self::about_with_moment(load, &moment_about(load, origin))
    }

    /// [`WrenchAxis::about`] given the load's moment about `origin`
    /// ([`moment_about`]), for a caller that needs that moment too.
    #[allow(clippy::eq_op)] // `x - x` on purpose: 0 for finite x, NaN otherwise.
    #[inline(always)]
    pub fn about_with_moment(load: &Load, m_local: &Vec3) -> Option<(WrenchAxis, Vec3)> {
        let f = load.force.norm();
        if !(f > 0.0 && f.is_finite()) {
            return None;
        }
        // One division, reused: divisions dominate the cost of a small evaluation.
        let inv_f = 1.0 / f;
        let u = load.force * inv_f;
        let m_o = load.point.cross(&load.force) + load.couple;
        let c = m_o.dot(&u);
        let q_local = u.cross(m_local) * inv_f;
        let axis = WrenchAxis {
            direction: u,
            point: u.cross(&m_o) * inv_f,
            force: f,
            moment: c,
            pitch: c * inv_f,
        };
        // Branch-free: `x - x` is NaN exactly for a non-finite `x`.
        let v = |v: &Vec3| (v.x - v.x) + (v.y - v.y) + (v.z - v.z);
        let nan =
            v(&axis.direction) + v(&axis.point) + v(&q_local) + (c - c) + (axis.pitch - axis.pitch);
        (nan == 0.0).then_some((axis, q_local))
    }
}

/// Returns the load's total moment about `origin`: `(r − o) × f_vec + C`.
#[inline]
pub fn moment_about(load: &Load, origin: &Vec3) -> Vec3 {
    (load.point - origin).cross(&load.force) + load.couple
}
