//! glTF 2.0 scenes of the answers (`Accept: model/gltf-binary`, `graspd search --glb`):
//! the object, each grasp or pose with its contacts, force arrows, friction cones, hand
//! boxes and TCP triad, the load's wrench axis and the centre of mass.
//!
//! The layout (README "Scenes"): one root node named after the planning frame, whose
//! rotation turns graspd's Z-up frames into glTF's Y-up; under it `object` (placed by
//! `object_pose`, holding `object_mesh` (for an object from a cloud, its observed part,
//! with `object_inferred` beside it), `centre_of_mass` and `wrench_axis`) and one node
//! per grasp, `grasp_<rank>` (`pose_<index>` for pose checks, `contact_set` for one
//! contact set), whose `extras` hold its numbers; every node's name is unique. Lengths are metres; a force arrow is
//! `force_scale_m_per_n` metres per newton, stated in the root's and each grasp's extras.

mod colours;
mod evaluate;
mod glb;
mod obstacles;
mod search;
mod shapes;

pub use evaluate::{contacts_scene, poses_scene};
pub use search::search_scene;

/// The `.glb` of an object alone (`GET /v1/objects/{id}/mesh?format=glb`): its surface
/// and centre of mass in the object frame.
pub fn object_scene(object: &PreparedObject) -> Result<Vec<u8>, String> {
    let mut painter = Painter::new(object.bounding_radius(), 0.0);
    let node = painter.object(object, &Isometry3::identity(), object.com, None);
    painter.finish(
        "object",
        vec![node],
        serde_json::json!({"object": object.id}),
    )
}

use crate::force::Vec3;
use crate::hand::collision::{HandBox, PAD_COMPLIANCE, jaw_boxes, palm_box};
use crate::hand::{HandDescription, HandKind, Pose};
use crate::object::PreparedObject;
use glb::{Document, Mode, NodeSpec};
use gltf_json::Index;
use nalgebra::Isometry3;

/// The media type of a scene.
pub const GLB_MEDIA: &str = "model/gltf-binary";

/// Turns Z-up into glTF's Y-up: −90° about X.
const Z_UP_TO_Y_UP: [f32; 4] = [
    -std::f32::consts::FRAC_1_SQRT_2,
    0.0,
    0.0,
    std::f32::consts::FRAC_1_SQRT_2,
];

/// The sizes of a scene's glyphs, from the object's size and the largest force.
struct Sizes {
    marker: f64,
    cone: f64,
    triad: f64,
    /// Metres of arrow per newton.
    force_scale: f64,
}

impl Sizes {
    /// Sizes for a scene of radius `radius` (m) whose largest force is `largest_force`.
    fn new(radius: f64, largest_force: f64) -> Sizes {
        let r = radius.max(1e-3);
        Sizes {
            marker: 0.03 * r,
            cone: 0.25 * r,
            triad: 0.3 * r,
            force_scale: if largest_force > 0.0 {
                0.6 * r / largest_force
            } else {
                0.0
            },
        }
    }
}

/// Column-major `[f32; 16]` of an isometry, `None` for the identity.
fn matrix(iso: &Isometry3<f64>) -> Option<[f32; 16]> {
    if *iso == Isometry3::identity() {
        return None;
    }
    let m = iso.to_homogeneous();
    Some(std::array::from_fn(|k| m[(k % 4, k / 4)] as f32))
}

/// The hand's collision boxes at `pose` (the TCP for a jaw open to `width`, the palm
/// for a multi-finger hand), in the frame the pose is given in.
fn hand_boxes(hand: &HandDescription, pose: &Pose, width: f64) -> Vec<HandBox> {
    match hand.kind {
        HandKind::ParallelJaw => jaw_boxes(hand, pose, width, PAD_COMPLIANCE).to_vec(),
        HandKind::MultiFinger => vec![palm_box(hand, pose)],
    }
}

/// One contact to draw: where, its outward normal, the force its finger exerts, the
/// friction it has and the share of its limit it uses.
struct ContactGlyph {
    position: Vec3,
    normal: Option<Vec3>,
    force: Option<Vec3>,
    mu: f64,
    usage: Option<f64>,
}

fn v3(a: &[f64; 3]) -> Vec3 {
    Vec3::new(a[0], a[1], a[2])
}

/// The document being written and the sizes of its glyphs.
struct Painter {
    doc: Document,
    sizes: Sizes,
}

impl Painter {
    fn new(radius: f64, largest_force: f64) -> Painter {
        Painter {
            doc: Document::new(),
            sizes: Sizes::new(radius, largest_force),
        }
    }

    /// A node drawing `geometry` as `mode` in the material `colour` is named after.
    fn leaf(
        &mut self,
        name: &str,
        mode: Mode,
        geometry: &glb::Geometry,
        colour: (&str, [f32; 4]),
    ) -> Option<Index<gltf_json::Node>> {
        let material = self.doc.material(colour.0, colour.1);
        let mesh = self.doc.mesh(name, mode, geometry, material)?;
        Some(self.doc.node(NodeSpec {
            name: name.to_owned(),
            mesh: Some(mesh),
            ..Default::default()
        }))
    }

    /// `object` (placed by `object_pose`): its surface, the centre of mass and, when
    /// given, the wrench axis (a point and a unit direction, object frame).
    fn object(
        &mut self,
        object: &PreparedObject,
        object_pose: &Isometry3<f64>,
        com: Option<Vec3>,
        axis: Option<(Vec3, Vec3)>,
    ) -> Index<gltf_json::Node> {
        let (vertices, triangles) = object.mesh();
        let normal = |i: u32| object.vertex_normal(i).unwrap_or_else(Vec3::z);
        // A cloud object's surface in two parts: what the camera saw, and the rest,
        // which the reconstruction inferred (README "Scenes").
        let parts: Vec<(&str, Vec<[u32; 3]>, (&str, [f32; 4]))> = match object.observed_faces() {
            None => vec![(
                "object_mesh",
                triangles.to_vec(),
                ("object", colours::OBJECT),
            )],
            Some(seen) => {
                let (observed, inferred): (Vec<_>, Vec<_>) =
                    triangles.iter().zip(seen).partition(|(_, seen)| **seen);
                let faces =
                    |part: Vec<(&[u32; 3], &bool)>| part.into_iter().map(|(t, _)| *t).collect();
                vec![
                    ("object_mesh", faces(observed), ("object", colours::OBJECT)),
                    (
                        "object_inferred",
                        faces(inferred),
                        ("object_inferred", colours::INFERRED),
                    ),
                ]
            }
        };
        let mut children = Vec::new();
        for (name, faces, colour) in parts {
            if faces.is_empty() {
                continue;
            }
            let geometry = shapes::surface(vertices, &faces, normal);
            children.extend(self.leaf(name, Mode::Triangles, &geometry, colour));
        }
        if let Some(com) = com {
            let g = shapes::marker(&com, self.sizes.marker);
            children.extend(self.leaf(
                "centre_of_mass",
                Mode::Triangles,
                &g,
                ("centre_of_mass", colours::COM),
            ));
        }
        if let Some((point, direction)) = axis {
            // Centred beside the object: the axis's own point is the one nearest the
            // frame's origin, which for a cloud in a camera's frame is a metre away.
            let centre = com.or(object.com).unwrap_or(point);
            let point = point + direction * (centre - point).dot(&direction);
            let half = 1.5 * object.bounding_radius();
            let g = shapes::lines(&[(point - direction * half, point + direction * half)]);
            children.extend(self.leaf(
                "wrench_axis",
                Mode::Lines,
                &g,
                ("wrench_axis", colours::WRENCH_AXIS),
            ));
        }
        // How much of a cloud object's surface was seen, for a viewer's key, and from
        // where (object frame; none for merged views), for its first look.
        let extras = object.report.cloud.as_ref().map(|c| {
            serde_json::json!({"observed_fraction": c.observed_fraction, "viewpoint": c.viewpoint})
        });
        self.doc.node(NodeSpec {
            name: "object".to_owned(),
            matrix: matrix(object_pose),
            children,
            extras,
            ..Default::default()
        })
    }

    /// The glyphs of a contact set, under a node `<owner>_contacts` placed by
    /// `placement`: each contact's marker and force arrow in its friction-use colour and
    /// its friction cone in `status` colour, named `<owner>_contact_<i>`,
    /// `<owner>_force_<i>` and `<owner>_cone_<i>` (names are unique in a scene).
    fn contacts(
        &mut self,
        owner: &str,
        placement: &Isometry3<f64>,
        contacts: &[ContactGlyph],
        status: (&str, [f32; 4]),
    ) -> Index<gltf_json::Node> {
        let mut children = Vec::new();
        for (i, c) in contacts.iter().enumerate() {
            let usage = colours::friction_use(c.usage);
            let g = shapes::marker(&c.position, self.sizes.marker);
            children.extend(self.leaf(
                &format!("{owner}_contact_{i}"),
                Mode::Triangles,
                &g,
                (&usage.0, usage.1),
            ));
            if let Some(f) = c.force {
                let g = shapes::arrow(&c.position, &(f * self.sizes.force_scale));
                children.extend(self.leaf(
                    &format!("{owner}_force_{i}"),
                    Mode::Lines,
                    &g,
                    (&usage.0, usage.1),
                ));
            }
            if let Some(n) = c.normal.filter(|n| n.norm() > 0.0) {
                let g = shapes::cone(&c.position, &n.normalize(), c.mu, self.sizes.cone);
                let cone_colour = colours::with_alpha(status.1, colours::CONE_ALPHA);
                let material = format!("{}_cone", status.0);
                children.extend(self.leaf(
                    &format!("{owner}_cone_{i}"),
                    Mode::Triangles,
                    &g,
                    (&material, cone_colour),
                ));
            }
        }
        self.doc.node(NodeSpec {
            name: format!("{owner}_contacts"),
            matrix: matrix(placement),
            children,
            ..Default::default()
        })
    }

    /// The hand's boxes and its TCP (or palm) triad at `pose`, under a node
    /// `<owner>_hand`: `<owner>_finger_<k>`, `<owner>_palm`, `<owner>_tcp_x` ...
    fn hand(
        &mut self,
        owner: &str,
        boxes: &[HandBox],
        pose: &Isometry3<f64>,
        status: (&str, [f32; 4]),
    ) -> Index<gltf_json::Node> {
        let mut children = Vec::new();
        let material = format!("{}_hand", status.0);
        let colour = colours::with_alpha(status.1, colours::HAND_ALPHA);
        for b in boxes {
            let part = match b.part {
                crate::hand::Part::Palm => format!("{owner}_palm"),
                crate::hand::Part::Finger(f) => format!("{owner}_finger_{f}"),
            };
            let g = shapes::cuboid(&b.corners());
            children.extend(self.leaf(&part, Mode::Triangles, &g, (&material, colour)));
        }
        let origin = pose.translation.vector;
        for (k, axis) in ["x", "y", "z"].iter().enumerate() {
            let mut unit = Vec3::zeros();
            unit[k] = 1.0;
            let tip = origin + pose.rotation * unit * self.sizes.triad;
            let g = shapes::lines(&[(origin, tip)]);
            let material = format!("tcp_{axis}");
            children.extend(self.leaf(
                &format!("{owner}_tcp_{axis}"),
                Mode::Lines,
                &g,
                (&material, colours::AXES[k]),
            ));
        }
        self.doc.node(NodeSpec {
            name: format!("{owner}_hand"),
            children,
            ..Default::default()
        })
    }

    /// A node `name` grouping `children`, its numbers in `extras`.
    fn group(
        &mut self,
        name: String,
        children: Vec<Index<gltf_json::Node>>,
        extras: serde_json::Value,
    ) -> Index<gltf_json::Node> {
        self.doc.node(NodeSpec {
            name,
            children,
            extras: Some(extras),
            ..Default::default()
        })
    }

    /// The `.glb`: a root named `frame_id` holding `children`, with `extras`.
    fn finish(
        mut self,
        frame_id: &str,
        children: Vec<Index<gltf_json::Node>>,
        mut extras: serde_json::Value,
    ) -> Result<Vec<u8>, String> {
        if let Some(map) = extras.as_object_mut() {
            map.insert("frame_id".into(), frame_id.into());
            map.insert("units".into(), "m, N".into());
            map.insert(
                "up".into(),
                "+z of graspd's frames; this node turns it into glTF's +y".into(),
            );
            map.insert("force_scale_m_per_n".into(), self.sizes.force_scale.into());
        }
        let root = self.doc.node(NodeSpec {
            name: frame_id.to_owned(),
            rotation: Some(Z_UP_TO_Y_UP),
            children,
            extras: Some(extras),
            ..Default::default()
        });
        self.doc.finish(vec![root])
    }
}
