//! The hand description: what a gripper looks like to the grasp planner, in SI units,
//! read from JSON or YAML and validated with errors that name the field.
//!
//! # Frame convention (the tool-centre-point frame, TCP)
//!
//! As in GraspGen and MoveIt Grasps:
//! - **+Z is the approach direction**: it points from the palm towards the object, along
//!   the fingers.
//! - **+X is the closing direction**: for a parallel jaw, the line through the two pads;
//!   the finger at `-X` closes towards `+X` and the one at `+X` towards `-X`.
//! - **+Y = Z x X** completes a right-handed frame (across the finger width).
//! - **The origin** is the centre between the pads, at the middle of the pad along Z
//!   (`pad_length / 2` behind the fingertips). A grasp pose `T_obj_tcp` places this frame
//!   in the object frame, so the object's contacts sit at `x = ±width/2`, `y = z = 0`.
//!
//! For a `multi_finger` hand the same axes describe the **palm frame**: the origin is at
//! the centre of the palm face, +Z is the palm normal (towards the object) and the
//! fingertip workspaces are given in that frame.
//!
//! All lengths are metres, forces newtons, angles degrees.
//!
//! Parsing and validation (errors by JSON pointer) live in `wire::hand`, with the other
//! wire formats.

use super::pose::Pose;
use crate::force::ContactModel;

/// The torsional friction length of a pad pressed over a disc of radius `a` with
/// uniform pressure at friction `mu`: `(2/3)·mu·a` (docs/contact-models.md).
pub fn torsion_gamma(mu: f64, a: f64) -> f64 {
    2.0 / 3.0 * mu * a
}
use serde::{Deserialize, Serialize};

/// The kind of hand.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HandKind {
    /// Two opposed flat pads on a linear (or linearised) stroke.
    ParallelJaw,
    /// Three or more articulated fingers around a palm.
    MultiFinger,
}

/// A gripper, as the planner models it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HandDescription {
    /// A name for messages and for MoveIt joint names.
    pub name: String,
    /// `parallel_jaw` or `multi_finger`.
    #[serde(rename = "type")]
    pub kind: HandKind,
    /// The declared axes of the TCP frame. Only the convention above is accepted; the
    /// field exists so a description says which one it assumes.
    #[serde(default)]
    pub frame: FrameConvention,
    /// Smallest opening between the pads (m), `>= 0`.
    pub min_aperture: f64,
    /// Largest opening between the pads (m), the stroke for a parallel jaw.
    pub max_aperture: f64,
    /// Finger size across the closing direction, along Y (m).
    pub finger_width: f64,
    /// Finger length from the palm face to the fingertip, along Z (m).
    pub finger_depth: f64,
    /// Finger thickness along the closing direction X, behind the pad (m).
    pub finger_thickness: f64,
    /// Length of the pad at the fingertip along Z (m), `<= finger_depth`; the TCP is at its middle.
    pub pad_length: f64,
    /// Palm (hand body) box behind the fingers, in the TCP frame.
    pub palm: PalmSize,
    /// Largest force one finger may push (N).
    pub max_force: f64,
    /// Real Coulomb friction coefficient of the pads on typical objects.
    pub mu: f64,
    /// How a pad touches the object: a hard point (the default) or a soft pad with its
    /// contact patch, from which the torsional friction length follows.
    #[serde(default, skip_serializing_if = "PadContact::is_point_default")]
    pub contact: PadContact,
    /// The fingertips of a `multi_finger` hand (required there, absent for a parallel jaw).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fingertips: Option<Fingertips>,
    /// The hand's URDF, from which the TCP offset and the fingertip workspaces not
    /// given are derived ([`super::urdf`]); resolved when the description is read, so
    /// a description from `from_json`/`from_yaml` is always complete.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub urdf: Option<HandUrdf>,
}

/// The `urdf` block of a hand description:
/// `{"xml": "<robot ...>", "base_link": "...", "tcp_link": "...", "fingertip_links": [...]}`.
///
/// `tcp_link`'s frame is the TCP (palm) frame and must follow the convention of this
/// module (+Z approach, +X closing); add a fixed joint to a link of its own when the
/// URDF's links do not.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HandUrdf {
    /// The URDF document (XML text; mesh files are not needed and not read).
    pub xml: String,
    /// The link the hand is mounted by (the flange side).
    pub base_link: String,
    /// The link whose frame is the TCP frame (the palm frame of a multi-finger hand).
    pub tcp_link: String,
    /// One link per finger, in the order of `fingertips.fingers` (required for a
    /// `multi_finger` hand; optional for a parallel jaw, where nothing is derived from them).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub fingertip_links: Vec<String>,
    /// Derived when the description is read: the TCP frame in `base_link`'s frame at
    /// zero joint values. A value given must match the URDF.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tcp_in_base: Option<TcpInBase>,
}

/// A rigid pose on the wire: position (m) and unit quaternion `[x, y, z, w]`, `w >= 0`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TcpInBase {
    /// Origin of the TCP frame in the base frame (m).
    pub position: [f64; 3],
    /// Orientation, ROS order `[x, y, z, w]`.
    pub quaternion_xyzw: [f64; 4],
}

impl TcpInBase {
    /// The wire form of `pose`.
    pub fn from_pose(pose: &Pose) -> TcpInBase {
        let p = pose.position();
        TcpInBase {
            position: [p.x, p.y, p.z],
            quaternion_xyzw: pose.quaternion_xyzw(),
        }
    }

    /// The pose `T_base_tcp` (the quaternion normalised).
    pub fn pose(&self) -> Pose {
        let [x, y, z, w] = self.quaternion_xyzw;
        let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z));
        Pose {
            iso: nalgebra::Isometry3::from_parts(nalgebra::Translation3::from(self.position), q),
        }
    }
}

/// The declared TCP axes; see the module documentation.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrameConvention {
    /// Must be `"+z"`.
    pub approach: String,
    /// Must be `"+x"`.
    pub closing: String,
}

impl Default for FrameConvention {
    fn default() -> Self {
        FrameConvention {
            approach: "+z".into(),
            closing: "+x".into(),
        }
    }
}

/// The name of a contact model, on the wire and in hand descriptions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ContactKind {
    /// A hard finger: Coulomb friction, no moment.
    #[default]
    Point,
    /// A soft pad: also a torsional moment about the normal, up to `gamma` times the
    /// normal force (docs/contact-models.md).
    Soft,
}

impl ContactKind {
    /// The kind of `model`.
    pub fn of(model: &ContactModel) -> Self {
        match model {
            ContactModel::Point => ContactKind::Point,
            ContactModel::Soft { .. } => ContactKind::Soft,
        }
    }
}

/// A pad's contact: `{"model": "soft", "patch_radius": 0.005}`.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PadContact {
    /// `point` or `soft`.
    #[serde(default)]
    pub model: ContactKind,
    /// Radius `a` (m) of the patch a pad presses on an object, modelled as a disc under
    /// uniform pressure: a soft pad's torsional friction length is `(2/3)·mu·a`.
    /// Required for `soft`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub patch_radius: Option<f64>,
}

impl PadContact {
    /// The default (a point contact with no patch), left out when serialising so that
    /// descriptions written before contact models keep their content address.
    pub fn is_point_default(&self) -> bool {
        *self == PadContact::default()
    }
}

/// The palm box (m): `x` along the closing axis, `y` across, `z` its thickness along the
/// approach axis. It sits right behind the finger roots, centred on the Z axis.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PalmSize {
    /// Extent along X (m).
    pub x: f64,
    /// Extent along Y (m).
    pub y: f64,
    /// Extent along Z (m).
    pub z: f64,
}

/// The fingertips of a multi-finger hand, in the palm frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fingertips {
    /// Number of fingers; must equal `fingers.len()`.
    pub count: usize,
    /// Largest angle (degrees, in `(0, 180]`) between a finger's pad normal and the
    /// direction it pushes into the object (the contact's inward normal). 90 only asks
    /// that the pad push into the surface rather than pull.
    #[serde(default = "default_pad_cone")]
    pub pad_cone_deg: f64,
    /// Radius of the fingertips' rounded tips (m). Given, each contact's patch is
    /// computed from the mesh as a sphere of this radius pressed in by the pad
    /// compliance (docs/contact-models.md, "Fingertips"), and a tip with less than
    /// `min_pad_overlap` of its footprint over the object is refused as on an edge.
    /// Absent: point fingertips, no patch.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tip_radius: Option<f64>,
    /// One entry per finger.
    pub fingers: Vec<Finger>,
}

fn default_pad_cone() -> f64 {
    90.0
}

/// One finger of a multi-finger hand.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Finger {
    /// Name (MoveIt joint or link name prefix).
    pub name: String,
    /// Where this fingertip can reach, in the palm frame.
    pub workspace: Workspace,
    /// The direction the pad pushes, in the palm frame.
    pub pad_normal: PadNormal,
}

/// A fingertip's reachable region, in the palm frame. A simple stand-in for the
/// finger's kinematics: a contact is reachable when it lies inside.
///
/// Written with a `shape` tag, the same in JSON and YAML:
/// `{"shape": "annulus", "r_min": 0, "r_max": 0.1, "z_min": 0.02, "z_max": 0.15}` or
/// `{"shape": "box", "min": [..], "max": [..]}`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "snake_case", deny_unknown_fields)]
pub enum Workspace {
    /// An annulus around the palm axis Z: `r_min <= sqrt(x² + y²) <= r_max`,
    /// `z_min <= z <= z_max`, and optionally the azimuth `atan2(y, x)` (degrees) within
    /// `[azimuth_deg[0], azimuth_deg[1]]` (taken counter-clockwise, may wrap past 180).
    Annulus {
        /// Inner radius (m), `>= 0`.
        r_min: f64,
        /// Outer radius (m), `> r_min`.
        r_max: f64,
        /// Lowest height above the palm (m).
        z_min: f64,
        /// Highest height above the palm (m), `> z_min`.
        z_max: f64,
        /// Optional azimuth sector (degrees); absent: the whole circle.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        azimuth_deg: Option<[f64; 2]>,
    },
    /// An axis-aligned box in the palm frame.
    Box {
        /// Lower corner (m).
        min: [f64; 3],
        /// Upper corner (m), each coordinate `> min`.
        max: [f64; 3],
    },
}

/// The direction a pad pushes, in the palm frame: the string `"radial"` or a vector
/// `[x, y, z]` (the same in JSON and YAML).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum PadNormal {
    /// `"radial"`: towards the palm axis at the fingertip's position (fingers that
    /// close around Z).
    Radial(Radial),
    /// A fixed direction (normalised on use), e.g. `[0, 0, -1]` for a pad facing the palm.
    Fixed([f64; 3]),
}

/// The one name of [`PadNormal::Radial`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Radial {
    /// `"radial"`.
    Radial,
}

impl PadNormal {
    /// `"radial"`.
    pub const RADIAL: PadNormal = PadNormal::Radial(Radial::Radial);
}

impl HandDescription {
    /// Number of fingers: 2 for a parallel jaw, `fingertips.count` otherwise.
    pub fn finger_count(&self) -> usize {
        match (&self.kind, &self.fingertips) {
            (HandKind::ParallelJaw, _) => 2,
            (HandKind::MultiFinger, Some(f)) => f.count,
            (HandKind::MultiFinger, None) => 0,
        }
    }

    /// The force core's contact model of this hand's pads: soft with
    /// `gamma = (2/3)·mu·a` for a soft pad of patch radius `a`, else a point.
    pub fn contact_model(&self) -> ContactModel {
        match (self.contact.model, self.contact.patch_radius) {
            (ContactKind::Soft, Some(a)) => ContactModel::Soft {
                gamma: torsion_gamma(self.mu, a),
            },
            _ => ContactModel::Point,
        }
    }

    /// `T_base_tcp`, the TCP frame in the URDF's `base_link` frame, when the
    /// description has a URDF (the flange-to-TCP offset a planner needs).
    pub fn tcp_in_base(&self) -> Option<Pose> {
        self.urdf
            .as_ref()?
            .tcp_in_base
            .as_ref()
            .map(TcpInBase::pose)
    }
}
