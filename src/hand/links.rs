//! A multi-finger hand's fingers as its URDF builds them: each finger's chain of joints
//! from the palm (`tcp_link`) to its fingertip link, and the collision geometry of
//! every link on it, so a grasp is checked with the fingers' real links rather than a
//! box from the palm to each fingertip (docs/search.md, "Finger links").
//!
//! - Each link's `<collision>` elements become boxes in its frame: a `<box>` as it is,
//!   a `<cylinder>` or `<capsule>` by its bounding box, a `<sphere>` by its cube. A
//!   `<mesh>` is not read (a description carries no mesh files); a link on the chain
//!   with no primitive collision gets the box from its frame to the next joint on the
//!   chain, `finger_width` square.
//! - The links of the chain's **distal segment** (the child of its last moving joint
//!   and what is fixed to it) press on the object at the contact, so only the links
//!   before it are tested against the object; every link is tested against a scene.
//! - [`super::ik`] puts each fingertip link's origin where a grasp needs it.

use super::collision::{HandBox, Part};
use super::description::HandDescription;
pub(super) use super::kinematics::Motion;
use super::kinematics::{Tree, origin};
use super::pose::Pose;
use super::urdf_error::{UrdfError, UrdfField, err};
use crate::force::Vec3;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use std::collections::HashMap;

/// One joint of a finger chain, palm side first, and the link it carries.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Step {
    /// `T_parent_joint`.
    pub(super) origin: Isometry3<f64>,
    pub(super) motion: Motion,
    /// The finger variable this joint follows, its multiplier and offset
    /// (`q_joint = mult * q[var] + offset`); `None` for a fixed joint.
    pub(super) var: Option<(usize, f64, f64)>,
    /// The child link's collision boxes in its frame: pose and half extents.
    pub(super) boxes: Vec<(Isometry3<f64>, Vec3)>,
    /// The child link belongs to the distal segment (it touches at the contact).
    pub(super) distal: bool,
}

/// One finger: the fixed frame its chain starts from and its steps.
#[derive(Clone, Debug, PartialEq)]
pub struct FingerChain {
    /// `T_palm_start`: the chain's first joint's parent link in the palm frame (the
    /// joints between the palm and that link taken at zero, as the TCP offset is).
    pub(super) start: Isometry3<f64>,
    pub(super) steps: Vec<Step>,
    /// Each variable's range (rad or m).
    pub(super) limits: Vec<(f64, f64)>,
    /// Each variable's joint name, for answers.
    pub names: Vec<String>,
}

/// The fingers of a hand with a URDF, in the order of `fingertips.fingers`.
#[derive(Clone, Debug, PartialEq)]
pub struct FingerLinks {
    /// One chain per finger.
    pub fingers: Vec<FingerChain>,
}

impl FingerLinks {
    /// The finger chains of `desc`'s URDF; `None` for a hand without a `urdf` block
    /// naming fingertip links (its fingers stay boxes from the palm to the tips).
    pub fn of(desc: &HandDescription) -> Result<Option<FingerLinks>, UrdfError> {
        let Some(block) = desc.urdf.as_ref().filter(|b| !b.fingertip_links.is_empty()) else {
            return Ok(None);
        };
        if desc.fingertips.is_none() {
            return Ok(None);
        }
        let robot = urdf_rs::read_from_string(&block.xml)
            .map_err(|e| err(UrdfField::Xml, format!("the URDF does not parse: {e}")))?;
        let tree = Tree::new(&robot)?;
        let tcp = tree.link(&block.tcp_link, UrdfField::TcpLink)?;
        let fingers = block
            .fingertip_links
            .iter()
            .enumerate()
            .map(|(i, name)| {
                let field = UrdfField::FingertipLink(i);
                let tip = tree.link(name, field)?;
                chain(&tree, tcp, tip, desc.finger_width, field)
            })
            .collect::<Result<_, _>>()?;
        Ok(Some(FingerLinks { fingers }))
    }
}

/// The chain from the palm link `tcp` to the fingertip link `tip`.
fn chain(
    tree: &Tree,
    tcp: usize,
    tip: usize,
    width: f64,
    field: UrdfField,
) -> Result<FingerChain, UrdfError> {
    let c = tree.between(tcp, tip, field)?;
    // From the palm up to the common ancestor, at zero joint values.
    let up = c
        .to_from
        .iter()
        .fold(Isometry3::identity(), |t, &j| t * tree.joint(j, 0.0));
    let start = up.inverse();
    let mut vars: HashMap<usize, usize> = HashMap::new();
    let (mut limits, mut names) = (Vec::new(), Vec::new());
    let mut steps = Vec::with_capacity(c.to_to.len());
    for &j in &c.to_to {
        let motion = tree.motion(j, field)?;
        let var = if motion == Motion::Fixed {
            None
        } else {
            let (master, mult, offset) = tree.masters[j].unwrap_or((j, 1.0, 0.0));
            let next = vars.len();
            let v = *vars.entry(master).or_insert(next);
            if v == next {
                limits.push(tree.limits(master, field)?);
                names.push(tree.robot.joints[master].name.clone());
            }
            Some((v, mult, offset))
        };
        let link = &tree.robot.links[tree.child(j)?];
        let boxes = link
            .collision
            .iter()
            .filter_map(|col| primitive_box(col, field).transpose())
            .collect::<Result<Vec<_>, _>>()?;
        steps.push(Step {
            origin: tree.origin(j),
            motion,
            var,
            boxes,
            distal: false,
        });
    }
    // Links with no primitive collision: the box from their frame to the next joint.
    for k in 0..steps.len() {
        if steps[k].boxes.is_empty() {
            let reach = steps
                .get(k + 1)
                .map_or(Vec3::zeros(), |s| s.origin.translation.vector);
            steps[k].boxes.push(skeleton(&reach, width));
        }
    }
    let last_moving = steps.iter().rposition(|s| s.var.is_some()).unwrap_or(0);
    for s in &mut steps[last_moving..] {
        s.distal = true;
    }
    Ok(FingerChain {
        start,
        steps,
        limits,
        names,
    })
}

/// A `<collision>` element's primitive as a box in its link's frame; `None` for a mesh.
fn primitive_box(
    col: &urdf_rs::Collision,
    field: UrdfField,
) -> Result<Option<(Isometry3<f64>, Vec3)>, UrdfError> {
    use urdf_rs::Geometry as G;
    let half = match &col.geometry {
        G::Box { size } => Vec3::from(size.0) / 2.0,
        G::Cylinder { radius, length } => Vec3::new(*radius, *radius, length / 2.0),
        G::Capsule { radius, length } => Vec3::new(*radius, *radius, length / 2.0 + radius),
        G::Sphere { radius } => Vec3::repeat(*radius),
        G::Mesh { .. } => return Ok(None),
    };
    let at = origin(&col.origin).filter(|_| half.iter().all(|v| v.is_finite() && *v >= 0.0));
    let at = at.ok_or_else(|| {
        err(
            field,
            "a link on this finger has a <collision> with a negative or non-finite size or \
             origin",
        )
    })?;
    Ok(Some((at, half)))
}

/// The box from a link's frame origin to `reach` (its next joint, in its frame),
/// `width` square across.
fn skeleton(reach: &Vec3, width: f64) -> (Isometry3<f64>, Vec3) {
    let length = reach.norm();
    let rotation = if length > 1e-12 {
        UnitQuaternion::rotation_between(&Vector3::z(), reach).unwrap_or_else(|| {
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
        })
    } else {
        UnitQuaternion::identity()
    };
    let half = Vec3::new(width / 2.0, width / 2.0, (length / 2.0).max(width / 2.0));
    (
        Isometry3::from_parts(Translation3::from(reach / 2.0), rotation),
        half,
    )
}

impl FingerChain {
    /// Number of independent variables.
    pub fn dof(&self) -> usize {
        self.limits.len()
    }

    /// Each step's joint frame before its motion and its child link's frame, palm
    /// frame, at variables `q`, through `visit(step, T_palm_joint, T_palm_link)`.
    /// Returns `T_palm_tip`.
    pub(super) fn walk(
        &self,
        q: &[f64],
        mut visit: impl FnMut(&Step, &Isometry3<f64>, &Isometry3<f64>),
    ) -> Isometry3<f64> {
        let mut t = self.start;
        for s in &self.steps {
            let at = t * s.origin;
            let value = s.var.map_or(0.0, |(v, mult, offset)| mult * q[v] + offset);
            let motion = s.motion.at(value);
            t = at * motion;
            visit(s, &at, &t);
        }
        t
    }

    /// The fingertip link's origin in the palm frame at `q`.
    pub fn tip(&self, q: &[f64]) -> Vec3 {
        self.walk(q, |_, _, _| {}).translation.vector
    }

    /// The finger's link boxes at `q` with the palm at `palm` (`T_obj_palm`), as
    /// finger `finger`'s parts; `proximal_only` leaves out the distal segment.
    pub fn boxes(
        &self,
        palm: &Pose,
        finger: usize,
        q: &[f64],
        proximal_only: bool,
    ) -> Vec<HandBox> {
        let mut out = Vec::new();
        self.walk(q, |s, _, link| {
            if proximal_only && s.distal {
                return;
            }
            for (local, half) in &s.boxes {
                out.push(HandBox {
                    part: Part::Finger(finger),
                    pose: Pose {
                        iso: palm.iso * link * local,
                    },
                    half: *half,
                });
            }
        });
        out
    }
}
