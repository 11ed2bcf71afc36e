//! The body frame B of the paper: origin at the contact centroid, `Z_B` along the
//! wrench axis (docs/method.md, "Conventions the paper leaves open").

use super::{Real, Vec3};

/// An orthonormal right-handed frame (`y = z × x`) at `origin`, axes in world
/// coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyFrame {
    pub origin: Vec3,
    pub x: Vec3,
    pub y: Vec3,
    pub z: Vec3,
}

impl BodyFrame {
    /// Builds the frame with `Z_B = z` (unit) and the deterministic `X_B` of
    /// (docs/method.md, "Conventions the paper leaves open"): the world axis least
    /// aligned with `z` (ties: x, then y), projected perpendicular to `z` and normalised.
    #[inline]
    pub fn new(origin: Vec3, z: Vec3) -> BodyFrame {
        let a = z.abs();
        let hint = if a.x <= a.y && a.x <= a.z {
            Vec3::x()
        } else if a.y <= a.z {
            Vec3::y()
        } else {
            Vec3::z()
        };
        // The least aligned axis has |z · hint| <= 1/√3, so the projection has norm
        // >= √(2/3): always a valid frame.
        let xp = hint - z * z.dot(&hint);
        let x = xp * (1.0 / xp.norm());
        BodyFrame {
            origin,
            x,
            y: z.cross(&x),
            z,
        }
    }

    /// [`BodyFrame::new`] for `z = u = force / f` (`f = |force|`, the wrench axis of a
    /// load), with the normalisation of `X_B` taken from `force` directly:
    /// `|hint − u u_h| = √(F_a² + F_b²) / f` (`a`, `b` the two other axes), so its
    /// square root and division need not wait for `u`. Same frame up to round-off.
    #[inline(always)]
    pub fn for_force(origin: Vec3, force: &Vec3, u: Vec3, f: Real) -> BodyFrame {
        let a = u.abs();
        let (hint, rest2) = if a.x <= a.y && a.x <= a.z {
            (Vec3::x(), force.y * force.y + force.z * force.z)
        } else if a.y <= a.z {
            (Vec3::y(), force.x * force.x + force.z * force.z)
        } else {
            (Vec3::z(), force.x * force.x + force.y * force.y)
        };
        // The least aligned axis has |u_h| <= 1/√3, so rest2 >= 2 f² / 3 > 0.
        let x = (hint - u * u.dot(&hint)) * (f / rest2.sqrt());
        BodyFrame {
            origin,
            x,
            y: u.cross(&x),
            z: u,
        }
    }

    /// Builds the frame with `Z_B = z` (unit) and `X_B` the part of `x_hint`
    /// perpendicular to `z`. Returns `None` when `x_hint` is (nearly) parallel to `z`.
    #[inline]
    pub fn with_x_hint(origin: Vec3, z: Vec3, x_hint: Vec3) -> Option<BodyFrame> {
        let xp = x_hint - z * z.dot(&x_hint);
        let norm = xp.norm();
        if !(norm > 1e-6 * x_hint.norm()) || !norm.is_finite() {
            return None;
        }
        let x = xp / norm;
        Some(BodyFrame {
            origin,
            x,
            y: z.cross(&x),
            z,
        })
    }

    /// Expresses the world point `p` in body coordinates, `R (p − p̄)`.
    #[inline]
    pub fn point_to_body(&self, p: &Vec3) -> Vec3 {
        self.vector_to_body(&(p - self.origin))
    }

    /// Expresses the world vector `v` in body coordinates, `R v`.
    #[inline]
    pub fn vector_to_body(&self, v: &Vec3) -> Vec3 {
        Vec3::new(self.x.dot(v), self.y.dot(v), self.z.dot(v))
    }

    /// Expresses the body vector `v` in world coordinates, `Rᵀ v`.
    #[inline]
    pub fn vector_to_world(&self, v: &Vec3) -> Vec3 {
        self.x * v.x + self.y * v.y + self.z * v.z
    }
}

/// Returns the centroid `p̄` of `points` (zero for an empty slice).
#[inline]
pub fn centroid(points: impl ExactSizeIterator<Item = Vec3>) -> Vec3 {
    let n = points.len();
    let sum = points.fold(Vec3::zeros(), |acc, p| acc + p);
    if n == 0 { sum } else { sum * (1.0 / n as Real) }
}
