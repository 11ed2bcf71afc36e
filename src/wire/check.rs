//! Value checks and conversions shared by every request and response model.

use super::error::WireError;
use crate::force::{Real, Vec3};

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
