//! Value checks and conversions shared by every request and response model.

use super::error::WireError;
use crate::force::{Real, Vec3};
use nalgebra::{Isometry3, Quaternion};

/// `x` when finite; otherwise an invalid-value error at `pointer`.
pub fn finite(pointer: &str, x: Real) -> Result<Real, WireError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(WireError::invalid(pointer, "the number must be finite"))
    }
}

/// `v` as a vector when every component is finite; otherwise an error at the first
/// non-finite component (`{pointer}/{index}`).
pub fn finite_vec3(pointer: &str, v: &[Real; 3]) -> Result<Vec3, WireError> {
    for (i, x) in v.iter().enumerate() {
        finite(&format!("{pointer}/{i}"), *x)?;
    }
    Ok(Vec3::new(v[0], v[1], v[2]))
}

/// `x` when finite and greater than 0; otherwise an invalid-value error at `pointer`.
pub fn positive(pointer: &str, x: Real) -> Result<Real, WireError> {
    if finite(pointer, x)? > 0.0 {
        Ok(x)
    } else {
        Err(WireError::invalid(
            pointer,
            format!("must be greater than 0, got {x}"),
        ))
    }
}

pub use crate::force::array;

/// How far a quaternion's norm may be from 1 before it is refused rather than
/// normalised: wider than text round-off, narrower than a real mistake.
const QUATERNION_NORM_TOLERANCE: Real = 1e-3;

/// The pose of `position` and unit quaternion `[x, y, z, w]` given at JSON pointer `at`
/// (errors name `{at}/position`, `{at}/quaternion/{i}`); a quaternion whose norm is
/// off 1 by more than round-off is refused rather than normalised.
pub fn isometry_at(
    at: &str,
    position: &[Real; 3],
    quaternion: &[Real; 4],
) -> Result<Isometry3<Real>, WireError> {
    let t = finite_vec3(&format!("{at}/position"), position)?;
    for (i, v) in quaternion.iter().enumerate() {
        finite(&format!("{at}/quaternion/{i}"), *v)?;
    }
    let [x, y, z, w] = *quaternion;
    let norm = Quaternion::new(w, x, y, z).norm();
    if (norm - 1.0).abs() > QUATERNION_NORM_TOLERANCE {
        return Err(WireError::invalid(
            format!("{at}/quaternion"),
            format!("must be a unit quaternion [x, y, z, w]; its norm is {norm}"),
        ));
    }
    // The same construction as the search's read-back of its own poses (`Pose::as_read_back`).
    Ok(crate::hand::Pose::from_wire([t.x, t.y, t.z], *quaternion).iso)
}
