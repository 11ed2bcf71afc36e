//! A rigid pose (the TCP or palm frame in the object frame, `T_obj_tcp`) and the
//! approach/retreat translations a planner needs around it.

use crate::force::Vec3;
use nalgebra::{Isometry3, Matrix3, Matrix4, Rotation3, Translation3, UnitQuaternion};

/// A rigid pose `T_parent_child`: maps child-frame coordinates to parent-frame ones.
/// For a grasp, parent is the object (or planning) frame and child the TCP frame, whose
/// axes follow the convention in [`super::description`] (+Z approach, +X closing).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// The isometry; its rotation is a unit quaternion.
    pub iso: Isometry3<f64>,
}

impl Pose {
    /// The pose with origin `position`, X axis along `x` and Z axis along `z` (the
    /// closing and approach axes; `z` need only be roughly perpendicular to `x`).
    /// Orthonormalised by Gram-Schmidt with `y = z x x`, so round-off cannot creep into
    /// the quaternion and the frame is right-handed by construction. A zero `x`, or a
    /// `z` parallel to it, gives a non-finite pose (see [`is_finite`](Self::is_finite)).
    pub fn from_xz(position: Vec3, x: Vec3, z: Vec3) -> Pose {
        let x = x.normalize();
        let z = (z - x * x.dot(&z)).normalize();
        let y = z.cross(&x);
        let r = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z]));
        Pose {
            iso: Isometry3::from_parts(
                Translation3::from(position),
                UnitQuaternion::from_rotation_matrix(&r),
            ),
        }
    }

    /// The origin (m).
    pub fn position(&self) -> Vec3 {
        self.iso.translation.vector
    }

    /// The orientation as `[x, y, z, w]` (ROS / MoveIt order), `w >= 0`.
    pub fn quaternion_xyzw(&self) -> [f64; 4] {
        let q = self.iso.rotation.quaternion();
        // q and -q are the same rotation; one canonical sign makes answers comparable.
        let s = if q.w < 0.0 { -1.0 } else { 1.0 };
        [s * q.i, s * q.j, s * q.k, s * q.w]
    }

    /// The homogeneous 4x4 matrix, row-major (`m[row][col]`).
    pub fn matrix(&self) -> [[f64; 4]; 4] {
        let m: Matrix4<f64> = self.iso.to_homogeneous();
        std::array::from_fn(|r| std::array::from_fn(|c| m[(r, c)]))
    }

    /// The frame's X axis (closing direction) in the parent frame.
    pub fn closing(&self) -> Vec3 {
        self.iso.rotation * Vec3::x()
    }

    /// The frame's Y axis in the parent frame.
    pub fn lateral(&self) -> Vec3 {
        self.iso.rotation * Vec3::y()
    }

    /// The frame's Z axis (approach direction) in the parent frame.
    pub fn approach(&self) -> Vec3 {
        self.iso.rotation * Vec3::z()
    }

    /// A point given in this frame, in the parent frame.
    pub fn to_parent(&self, p: &Vec3) -> Vec3 {
        (self.iso * nalgebra::Point3::from(*p)).coords
    }

    /// A parent-frame point in this frame.
    pub fn to_local(&self, p: &Vec3) -> Vec3 {
        self.iso
            .inverse_transform_point(&nalgebra::Point3::from(*p))
            .coords
    }

    /// `T * self`: this pose seen from a frame in which the parent has pose `t`
    /// (e.g. the planning frame, given the object's pose there).
    pub fn transformed(&self, t: &Isometry3<f64>) -> Pose {
        Pose { iso: t * self.iso }
    }

    /// The pose a position and a quaternion `[x, y, z, w]` of the wire describe (the
    /// quaternion normalised; the caller checks it is near unit).
    pub fn from_wire(position: [f64; 3], quaternion_xyzw: [f64; 4]) -> Pose {
        let [x, y, z, w] = quaternion_xyzw;
        Pose {
            iso: Isometry3::from_parts(
                Translation3::from(Vec3::from(position)),
                UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z)),
            ),
        }
    }

    /// This object-frame pose as a caller reads it back from an answer given in the
    /// planning frame `object_pose`: through its position and quaternion there, and
    /// back. It differs from `self` by round-off only, and it is exactly the pose the
    /// pose check (`POST /v1/evaluate` with `poses`) rebuilds from that answer.
    pub fn as_read_back(&self, object_pose: &Isometry3<f64>) -> Pose {
        let answered = self.transformed(object_pose);
        let p = answered.position();
        let rebuilt = Pose::from_wire([p.x, p.y, p.z], answered.quaternion_xyzw());
        rebuilt.transformed(&object_pose.inverse())
    }

    /// Whether every entry is finite.
    pub fn is_finite(&self) -> bool {
        self.matrix().iter().flatten().all(|v| v.is_finite())
    }
}

/// Which frame a [`GripperTranslation`]'s direction is expressed in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TranslationFrame {
    /// The TCP (gripper) frame: MoveIt's usual choice for the approach (`+Z`).
    Tcp,
    /// The parent (object/planning) frame.
    Parent,
}

/// A straight-line motion before or after the grasp, as in `moveit_msgs/GripperTranslation`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GripperTranslation {
    /// Unit direction of motion.
    pub direction: Vec3,
    /// The frame `direction` is given in.
    pub frame: TranslationFrame,
    /// The motion must achieve at least this distance (m).
    pub min_distance: f64,
    /// The planner tries for this distance (m), `>= min_distance`.
    pub desired_distance: f64,
}

/// Distances for the approach before and the retreat after a grasp (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motions {
    /// Approach: minimum and desired distance along +Z of the TCP.
    pub approach_min: f64,
    /// See `approach_min`.
    pub approach_desired: f64,
    /// Retreat: minimum and desired distance along -Z of the TCP (back out the way it came).
    pub retreat_min: f64,
    /// See `retreat_min`.
    pub retreat_desired: f64,
}

impl Default for Motions {
    /// 5 cm at least, 10 cm desired: MoveIt Grasps' usual defaults.
    fn default() -> Self {
        Motions {
            approach_min: 0.05,
            approach_desired: 0.10,
            retreat_min: 0.05,
            retreat_desired: 0.10,
        }
    }
}

impl Motions {
    /// The pre-grasp approach: along +Z of the TCP frame.
    pub fn pre_grasp_approach(&self) -> GripperTranslation {
        GripperTranslation {
            direction: Vec3::z(),
            frame: TranslationFrame::Tcp,
            min_distance: self.approach_min,
            desired_distance: self.approach_desired.max(self.approach_min),
        }
    }

    /// The post-grasp retreat: along -Z of the TCP frame.
    pub fn post_grasp_retreat(&self) -> GripperTranslation {
        GripperTranslation {
            direction: -Vec3::z(),
            frame: TranslationFrame::Tcp,
            min_distance: self.retreat_min,
            desired_distance: self.retreat_desired.max(self.retreat_min),
        }
    }
}

/// A unit vector perpendicular to unit `x`, derived from `hint` when it is not
/// (nearly) parallel to `x`, else from the coordinate axis least aligned with `x`.
/// Only the first branch commutes with a rigid motion of both inputs; the fallback
/// exists so degenerate inputs still get an answer instead of a NaN.
pub(crate) fn perpendicular(x: &Vec3, hint: &Vec3) -> Vec3 {
    let p = hint - x * x.dot(hint);
    if p.norm() > 1e-6 * hint.norm().max(1e-300) && p.norm() > 1e-12 {
        return p.normalize();
    }
    let a = x.abs();
    let e = if a.x <= a.y && a.x <= a.z {
        Vec3::x()
    } else if a.y <= a.z {
        Vec3::y()
    } else {
        Vec3::z()
    };
    (e - x * x.dot(&e)).normalize()
}
