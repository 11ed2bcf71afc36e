//! The kinematic tree of a URDF: links by name, each link's parent joint, the chain
//! of joints between two links, and forward kinematics along it (URDF conventions: a
//! joint's `<origin>` is `xyz`, then fixed-axis roll-pitch-yaw, rotation
//! `Rz(yaw) * Ry(pitch) * Rx(roll)`, followed by its motion, a rotation about or a
//! translation along its unit `<axis>`). Errors are [`UrdfError`]s at the field the
//! caller names.

use super::urdf_error::{UrdfError, UrdfField, err};
use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use std::collections::HashMap;
use std::f64::consts::PI;

/// Most joints between the palm and one fingertip.
pub const MAX_CHAIN: usize = 64;
/// Longest chain of mimic joints followed (a joint mimicking one that mimics another...).
const MAX_MIMIC_DEPTH: usize = 16;

/// How a joint moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Motion {
    /// A fixed joint.
    Fixed,
    /// A rotation about the unit axis (revolute or continuous).
    Turn(Unit<Vector3<f64>>),
    /// A translation along the unit axis (prismatic).
    Slide(Unit<Vector3<f64>>),
}

impl Motion {
    /// The motion at joint value `q`: a turn by `q` rad, a slide by `q` m.
    pub(super) fn at(self, q: f64) -> Isometry3<f64> {
        match self {
            Motion::Fixed => Isometry3::identity(),
            Motion::Turn(a) => Isometry3::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_axis_angle(&a, q),
            ),
            Motion::Slide(a) => Isometry3::from_parts(
                Translation3::from(a.into_inner() * q),
                UnitQuaternion::identity(),
            ),
        }
    }
}

/// The joints from one link to another through their nearest common ancestor: those
/// from the ancestor down to `from` and those from it down to `to`, ancestor side first.
pub(super) struct Chain {
    pub(super) to_from: Vec<usize>,
    pub(super) to_to: Vec<usize>,
}

/// The kinematic tree: links by name, and each link's parent joint.
pub(super) struct Tree<'a> {
    pub(super) robot: &'a urdf_rs::Robot,
    links: HashMap<&'a str, usize>,
    /// The joint whose child each link is (`None` for a root).
    parent_joint: Vec<Option<usize>>,
    /// Each joint's parent link.
    parent_link: Vec<usize>,
    /// Each joint's unit axis (x for fixed joints, whose axis is unused).
    axes: Vec<Unit<Vector3<f64>>>,
    origins: Vec<Isometry3<f64>>,
    /// For a mimic joint: the independent joint it follows, the multiplier and the
    /// offset (mimics of mimics composed).
    pub(super) masters: Vec<Option<(usize, f64, f64)>>,
}

impl<'a> Tree<'a> {
    /// Indexes `robot`'s links and joints, refusing what is not a tree: duplicate
    /// links, joints naming missing links, a link with two parents, non-finite
    /// origins, a moving joint without an axis, broken mimics.
    pub(super) fn new(robot: &'a urdf_rs::Robot) -> Result<Self, UrdfError> {
        if robot.links.is_empty() {
            return Err(err(UrdfField::Xml, "the <robot> has no <link> elements"));
        }
        let mut links = HashMap::new();
        for (i, l) in robot.links.iter().enumerate() {
            if links.insert(l.name.as_str(), i).is_some() {
                return Err(err(
                    UrdfField::Xml,
                    format!("link {:?} is defined twice", l.name),
                ));
            }
        }
        let mut joints = HashMap::new();
        for (k, j) in robot.joints.iter().enumerate() {
            if joints.insert(j.name.as_str(), k).is_some() {
                return Err(err(
                    UrdfField::Xml,
                    format!("joint {:?} is defined twice", j.name),
                ));
            }
        }
        let mut parent_joint = vec![None; robot.links.len()];
        let (mut parent_link, mut axes, mut origins) = (Vec::new(), Vec::new(), Vec::new());
        for (k, j) in robot.joints.iter().enumerate() {
            let find = |name: &str, role: &str| {
                links.get(name).copied().ok_or_else(|| {
                    err(
                        UrdfField::Xml,
                        format!(
                            "joint {:?} names {role} link {name:?}, which is not in the URDF",
                            j.name
                        ),
                    )
                })
            };
            let (p, c) = (
                find(&j.parent.link, "parent")?,
                find(&j.child.link, "child")?,
            );
            if let Some(other) = parent_joint[c] {
                let other: &urdf_rs::Joint = &robot.joints[other];
                return Err(err(
                    UrdfField::Xml,
                    format!(
                        "link {:?} is the child of joints {:?} and {:?}; a URDF is a tree",
                        j.child.link, other.name, j.name
                    ),
                ));
            }
            parent_joint[c] = Some(k);
            parent_link.push(p);
            origins.push(origin(&j.origin).ok_or_else(|| {
                err(
                    UrdfField::Xml,
                    format!("joint {:?} has a non-finite <origin>", j.name),
                )
            })?);
            let a = Vector3::from(j.axis.xyz.0);
            let moving = j.joint_type != urdf_rs::JointType::Fixed;
            axes.push(match Unit::try_new(a, 1e-9) {
                Some(u) if a.iter().all(|v| v.is_finite()) => u,
                _ if !moving => Vector3::x_axis(),
                _ => {
                    return Err(err(
                        UrdfField::Xml,
                        format!("joint {:?} has a zero or non-finite <axis>", j.name),
                    ));
                }
            });
        }
        let masters = (0..robot.joints.len())
            .map(|j| master_of(robot, &joints, j))
            .collect::<Result<_, _>>()?;
        Ok(Tree {
            robot,
            links,
            parent_joint,
            parent_link,
            axes,
            origins,
            masters,
        })
    }

    /// The link called `name`; a missing one is an error at `field` listing the links.
    pub(super) fn link(&self, name: &str, field: UrdfField) -> Result<usize, UrdfError> {
        self.links.get(name).copied().ok_or_else(|| {
            let mut names: Vec<&str> = self.robot.links.iter().map(|l| l.name.as_str()).collect();
            let more = names.len().saturating_sub(40);
            names.truncate(40);
            let tail = if more > 0 {
                format!(" and {more} more")
            } else {
                String::new()
            };
            err(
                field,
                format!(
                    "link {name:?} is not in the URDF; it has: {}{tail}",
                    names.join(", ")
                ),
            )
        })
    }

    /// The joints from the root down to `link`, root first.
    pub(super) fn chain_from_root(&self, link: usize) -> Result<Vec<usize>, UrdfError> {
        let mut out = Vec::new();
        let mut at = link;
        while let Some(j) = self.parent_joint[at] {
            if out.len() > self.robot.joints.len() {
                return Err(err(
                    UrdfField::Xml,
                    format!(
                        "the joints above link {:?} form a loop",
                        self.robot.links[link].name
                    ),
                ));
            }
            out.push(j);
            at = self.parent_link[j];
        }
        out.reverse();
        Ok(out)
    }

    /// The chain from link `from` to link `to`; links in different trees are an error
    /// at `field`.
    pub(super) fn between(
        &self,
        from: usize,
        to: usize,
        field: UrdfField,
    ) -> Result<Chain, UrdfError> {
        let (a, b) = (self.chain_from_root(from)?, self.chain_from_root(to)?);
        let root =
            |chain: &[usize], link: usize| chain.first().map_or(link, |&j| self.parent_link[j]);
        if root(&a, from) != root(&b, to) {
            let name = |l: usize| self.robot.links[l].name.as_str();
            return Err(err(
                field,
                format!(
                    "link {:?} is not connected to link {:?} by joints",
                    name(to),
                    name(from)
                ),
            ));
        }
        let common = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
        let chain = Chain {
            to_from: a[common..].to_vec(),
            to_to: b[common..].to_vec(),
        };
        if chain.to_from.len() + chain.to_to.len() > MAX_CHAIN {
            return Err(err(
                field,
                format!("more than {MAX_CHAIN} joints lie between the two links"),
            ));
        }
        Ok(chain)
    }

    /// Joint `j`'s `<origin>`, `T_parent_joint`.
    pub(super) fn origin(&self, j: usize) -> Isometry3<f64> {
        self.origins[j]
    }

    /// How joint `j` moves; a joint of another type (floating, planar) between the palm
    /// and a fingertip is an error at `field`.
    pub(super) fn motion(&self, j: usize, field: UrdfField) -> Result<Motion, UrdfError> {
        self.kind(j).ok_or_else(|| {
            let joint = &self.robot.joints[j];
            err(
                field,
                format!(
                    "joint {:?} is {} between the palm and this fingertip; only \
                     revolute, continuous, prismatic and fixed joints are supported",
                    joint.name,
                    format!("{:?}", joint.joint_type).to_lowercase()
                ),
            )
        })
    }

    /// How joint `j` moves; `None` for a floating or planar joint.
    fn kind(&self, j: usize) -> Option<Motion> {
        use urdf_rs::JointType as T;
        match self.robot.joints[j].joint_type {
            T::Fixed => Some(Motion::Fixed),
            T::Revolute | T::Continuous => Some(Motion::Turn(self.axes[j])),
            T::Prismatic => Some(Motion::Slide(self.axes[j])),
            _ => None,
        }
    }

    /// The link that is joint `j`'s child.
    pub(super) fn child(&self, j: usize) -> Result<usize, UrdfError> {
        self.link(&self.robot.joints[j].child.link, UrdfField::Xml)
    }

    /// The range joint `j` moves over: its limits, a full turn for a continuous joint
    /// or an unlimited revolute one; unusable limits are an error at `field`.
    pub(super) fn limits(&self, j: usize, field: UrdfField) -> Result<(f64, f64), UrdfError> {
        let joint = &self.robot.joints[j];
        let (lower, upper) = (joint.limit.lower, joint.limit.upper);
        let turn = !(lower.is_finite() && upper.is_finite()) || upper - lower >= 2.0 * PI;
        let (lo, hi) = match joint.joint_type {
            urdf_rs::JointType::Continuous => (-PI, PI),
            // URDF 1.2 spells "no limit" as an infinite one; a full turn reaches every
            // angle, so more than one is sampled as one.
            urdf_rs::JointType::Revolute if turn && !lower.is_nan() && !upper.is_nan() => (-PI, PI),
            _ => (lower, upper),
        };
        if !(lo.is_finite() && hi.is_finite()) || lo > hi {
            return Err(err(
                field,
                format!(
                    "joint {:?} has no usable limits (lower {}, upper {}); give finite limits with lower <= upper",
                    joint.name, joint.limit.lower, joint.limit.upper
                ),
            ));
        }
        Ok((lo, hi))
    }

    /// `T_parent_child` of joint `j` at value `q`.
    pub(super) fn joint(&self, j: usize, q: f64) -> Isometry3<f64> {
        // A floating or planar joint's six or three values are not modelled: at rest.
        self.origins[j] * self.kind(j).map_or_else(Isometry3::identity, |m| m.at(q))
    }

    /// The value of joint `j` given the independent joints' values `q` (absent: 0).
    pub(super) fn value(&self, j: usize, q: &HashMap<usize, f64>) -> f64 {
        match self.masters[j] {
            Some((m, mult, offset)) => mult * q.get(&m).copied().unwrap_or(0.0) + offset,
            None => q.get(&j).copied().unwrap_or(0.0),
        }
    }

    /// `T_from_to` along `chain` at joint values `q`: `T_a_from^-1 * T_a_to`, with `a`
    /// the common ancestor.
    pub(super) fn relative(&self, chain: &Chain, q: &HashMap<usize, f64>) -> Isometry3<f64> {
        let down = |joints: &[usize]| {
            joints.iter().fold(Isometry3::identity(), |t, &j| {
                t * self.joint(j, self.value(j, q))
            })
        };
        down(&chain.to_from).inverse() * down(&chain.to_to)
    }
}

/// The independent joint that mimic joint `j` follows (through mimics of mimics),
/// with the composed multiplier and offset; `None` for a joint that mimics nothing.
fn master_of(
    robot: &urdf_rs::Robot,
    joints: &HashMap<&str, usize>,
    j: usize,
) -> Result<Option<(usize, f64, f64)>, UrdfError> {
    let (mut at, mut mult, mut offset) = (j, 1.0, 0.0);
    for _ in 0..=MAX_MIMIC_DEPTH {
        let Some(mimic) = &robot.joints[at].mimic else {
            return Ok((at != j).then_some((at, mult, offset)));
        };
        let name = &robot.joints[at].name;
        let m = joints.get(mimic.joint.as_str()).copied().ok_or_else(|| {
            err(
                UrdfField::Xml,
                format!(
                    "joint {name:?} mimics joint {:?}, which is not in the URDF",
                    mimic.joint
                ),
            )
        })?;
        // q_at = k * q_m + c, and q_j = mult * q_at + offset.
        let (k, c) = (mimic.multiplier.unwrap_or(1.0), mimic.offset.unwrap_or(0.0));
        offset += mult * c;
        mult *= k;
        at = m;
    }
    Err(err(
        UrdfField::Xml,
        format!(
            "joint {:?} mimics through more than {MAX_MIMIC_DEPTH} joints; the mimics form a loop?",
            robot.joints[j].name
        ),
    ))
}

/// A URDF `<origin>` as an isometry: translation `xyz`, rotation
/// `Rz(yaw) * Ry(pitch) * Rx(roll)`; `None` when not finite.
pub(super) fn origin(p: &urdf_rs::Pose) -> Option<Isometry3<f64>> {
    let ([x, y, z], [roll, pitch, yaw]) = (p.xyz.0, p.rpy.0);
    if ![x, y, z, roll, pitch, yaw].iter().all(|v| v.is_finite()) {
        return None;
    }
    let r = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw)
        * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), pitch)
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), roll);
    Some(Isometry3::from_parts(Translation3::new(x, y, z), r))
}
