//! How the contact wrenches of the quality measures are built.

use crate::force::{Real, Vec3};

/// The friction pyramid's edge count when none is given (GraspIt! and Dex-Net use 8 too).
pub const DEFAULT_CONE_EDGES: usize = 8;

/// How the contact wrenches are built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QualityParams {
    /// Edges `m >= 3` of each friction pyramid.
    pub cone_edges: usize,
    /// `lambda > 0`, metres: torques are divided by it to be commensurable with forces.
    pub torque_scale: Real,
    /// Moments are taken about this point: the object's centre of mass.
    pub reference: Vec3,
}

impl QualityParams {
    /// [`DEFAULT_CONE_EDGES`] edges, the given torque scale and reference point.
    pub fn new(torque_scale: Real, reference: Vec3) -> Self {
        QualityParams {
            cone_edges: DEFAULT_CONE_EDGES,
            torque_scale,
            reference,
        }
    }

    /// Why these parameters cannot be used, if they cannot (the same reasons
    /// `super::evaluate` reports).
    pub fn validate(&self) -> Result<(), &'static str> {
        if self.cone_edges < 3 {
            return Err("fewer than 3 cone edges");
        }
        if !(self.torque_scale.is_finite() && self.torque_scale > 0.0) {
            return Err("a torque scale that is not positive and finite");
        }
        if !self.reference.iter().all(|v| v.is_finite()) {
            return Err("a non-finite reference point");
        }
        Ok(())
    }
}
