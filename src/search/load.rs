//! The wrench the fingers must supply: gravity on the object's mass at its centre of mass
//! plus a task wrench, all in the object frame.

use crate::force::{Load, Vec3};

/// A task load as a search request states it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskLoad {
    /// Acceleration of gravity, m/s² (the object weighs `mass * gravity`).
    pub gravity: Vec3,
    /// kg; needed only when gravity is not zero.
    pub mass: f64,
    /// Where gravity acts.
    pub com: Vec3,
    /// Task force the fingers must supply (a thrust), applied at `point`.
    pub force: Vec3,
    pub point: Vec3,
    /// Free task couple the fingers must supply (a screwing couple).
    pub couple: Vec3,
}

/// What a two-contact grasp's stability depends on: which way is down and where the
/// centre of mass is (object frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stability {
    /// Unit direction of gravity.
    pub down: Vec3,
    /// The centre of mass gravity acts at.
    pub com: Vec3,
}

impl TaskLoad {
    /// The grasp-stability inputs, when gravity acts on a mass.
    pub fn stability(&self) -> Option<Stability> {
        let g = self.gravity.norm();
        (g > 0.0 && self.mass > 0.0).then(|| Stability {
            down: self.gravity / g,
            com: self.com,
        })
    }

    /// The load the fingers together supply (docs/method.md, "Conventions the paper
    /// leaves open": the fingers supply the load): `−m g` at
    /// the centre of mass, holding the object up, plus the task wrench. Returned as a
    /// force through the origin and the total moment about the origin as its couple.
    pub fn supplied(&self) -> Load {
        let hold = -self.mass * self.gravity;
        let force = hold + self.force;
        let moment = self.com.cross(&hold) + self.point.cross(&self.force) + self.couple;
        Load {
            force,
            point: Vec3::zeros(),
            couple: moment,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gravity_is_held_up_at_the_com() {
        let t = TaskLoad {
            gravity: Vec3::new(0.0, 0.0, -9.81),
            mass: 2.0,
            com: Vec3::new(0.1, 0.0, 0.0),
            force: Vec3::zeros(),
            point: Vec3::zeros(),
            couple: Vec3::zeros(),
        };
        let l = t.supplied();
        assert!((l.force - Vec3::new(0.0, 0.0, 19.62)).norm() < 1e-12);
        // r × F = (0.1, 0, 0) × (0, 0, 19.62) = (0, −1.962, 0)
        assert!((l.couple - Vec3::new(0.0, -1.962, 0.0)).norm() < 1e-12);
    }

    #[test]
    fn task_wrench_adds() {
        let t = TaskLoad {
            gravity: Vec3::zeros(),
            mass: 0.0,
            com: Vec3::zeros(),
            force: Vec3::new(0.0, 0.0, 10.0),
            point: Vec3::new(0.0, 1.0, 0.0),
            couple: Vec3::new(0.0, 0.0, 1.0),
        };
        let l = t.supplied();
        assert_eq!(l.force, Vec3::new(0.0, 0.0, 10.0));
        assert!((l.couple - Vec3::new(10.0, 0.0, 1.0)).norm() < 1e-12);
    }
}
