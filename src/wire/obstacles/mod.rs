//! `scene`: the obstacles around the grasped object, as a request (or a stored scene)
//! gives them, and their validation ([`validate`]). The shapes are documented in
//! docs/scenes.md and openapi.yaml (`Scene`).

pub mod validate;

use crate::force::Real;
use crate::wire::WireError;
use crate::wire::error::pointer_of;
use crate::wire::hand::value::{json_value, require_object, yaml_value};
use serde::{Deserialize, Serialize};

/// `scene` in a request: a stored scene's reference (`"scene:<id>"`) or the scene itself.
/// Read by hand rather than as an untagged enum, so that a mistake inside an inline
/// scene is reported at its own field, not as "no variant matched" at `/scene`.
#[derive(Clone, Debug, Serialize, PartialEq)]
#[serde(untagged)]
pub enum SceneField {
    /// `"scene:<id>"`.
    Stored(String),
    /// The scene, inline.
    Inline(SceneSpec),
}

impl<'de> Deserialize<'de> for SceneField {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Field;
        impl<'de> serde::de::Visitor<'de> for Field {
            type Value = SceneField;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a scene object or a stored scene's reference \"scene:<id>\"")
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<SceneField, E> {
                Ok(SceneField::Stored(v.to_owned()))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                map: A,
            ) -> Result<SceneField, A::Error> {
                SceneSpec::deserialize(serde::de::value::MapAccessDeserializer::new(map))
                    .map(SceneField::Inline)
            }
        }
        d.deserialize_any(Field)
    }
}

/// What answers and hints call an obstacle: its `name`, else `place` (`obstacles/2`).
pub(crate) fn label(name: Option<&str>, place: &str) -> String {
    match name {
        Some(n) if !n.trim().is_empty() => n.to_owned(),
        _ => place.to_owned(),
    }
}

/// What a stored scene's reference starts with.
pub const SCENE_PREFIX: &str = "scene:";

/// A scene, in the planning frame.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SceneSpec {
    /// Shapes: boxes, cylinders, spheres, planes, meshes, point clouds.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub obstacles: Vec<ObstacleSpec>,
    /// Other stored objects (clutter), each an obstacle; the grasped one, if listed, is
    /// skipped.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub objects: Vec<ClutterSpec>,
    /// The distance the hand keeps from every obstacle (m); default 0.005.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clearance: Option<Real>,
}

/// A pose in the planning frame; the identity when left out.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PlaceSpec {
    /// Metres; default the origin.
    #[serde(default)]
    pub position: [Real; 3],
    /// Unit quaternion `[x, y, z, w]`; default the identity.
    #[serde(default = "identity_quaternion")]
    pub quaternion: [Real; 4],
}

fn identity_quaternion() -> [Real; 4] {
    [0.0, 0.0, 0.0, 1.0]
}

/// One obstacle: an optional name, a pose, and exactly one shape.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ObstacleSpec {
    /// What answers and hints call it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pose: Option<PlaceSpec>,
    #[serde(default, rename = "box", skip_serializing_if = "Option::is_none")]
    pub cuboid: Option<BoxShape>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cylinder: Option<CylinderShape>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sphere: Option<SphereShape>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plane: Option<PlaneShape>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mesh: Option<MeshShape>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub points: Option<PointsShape>,
}

/// `box`: centred on its pose.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BoxShape {
    /// Edge lengths along the pose's X, Y, Z (m), each > 0.
    pub size: [Real; 3],
}

/// `cylinder`: along +Z of its pose, centred on it.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CylinderShape {
    pub radius: Real,
    pub height: Real,
}

/// `sphere`: centred on its pose.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SphereShape {
    pub radius: Real,
}

/// `plane`: a half-space, solid opposite `normal` (in the pose's frame).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PlaneShape {
    /// Outward normal (normalised on use).
    pub normal: [Real; 3],
    /// A point on the boundary.
    #[serde(default)]
    pub point: [Real; 3],
}

/// `mesh`: a stored object or a built-in, placed by the pose.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MeshShape {
    /// `builtin:NAME` or a stored object's id.
    pub object: String,
}

/// `points`: a sensed cloud (in the pose's frame), voxelised.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PointsShape {
    /// The points, `[x, y, z]` each (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub points: Option<Vec<[Real; 3]>>,
    /// The points as base64 of little-endian f32 triples.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub points_f32: Option<String>,
    /// Voxel edge (m), > 0; default 0.005.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub voxel: Option<Real>,
}

/// `scene.objects[i]`: a stored object (or built-in) at a pose.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ClutterSpec {
    /// `builtin:NAME` or a stored object's id.
    pub object: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pose: Option<PlaceSpec>,
}

impl SceneSpec {
    /// Reads a scene posted as JSON or (`yaml`) YAML; duplicate keys and YAML's
    /// non-finite numbers are refused at their pointer, as for hand descriptions.
    pub fn parse(bytes: &[u8], yaml: bool) -> Result<SceneSpec, WireError> {
        let value = if yaml {
            let text = std::str::from_utf8(bytes).map_err(|e| {
                WireError::malformed(
                    "",
                    format!("the YAML body is not UTF-8 (at byte {})", e.valid_up_to()),
                )
            })?;
            yaml_value(text)?
        } else {
            json_value(bytes)?
        };
        require_object(&value, "a scene (`obstacles`, `objects`, `clearance`)")?;
        serde_path_to_error::deserialize(value)
            .map_err(|e| WireError::malformed(pointer_of(e.path()), e.into_inner().to_string()))
    }

    /// What answers and hints call each obstacle, `obstacles` first, then `objects`:
    /// its `name`, else its place (`obstacles/2`, `objects/0`).
    pub fn labels(&self) -> Vec<String> {
        let obstacles = self.obstacles.iter().enumerate();
        let objects = self.objects.iter().enumerate();
        obstacles
            .map(|(i, o)| label(o.name.as_deref(), &format!("obstacles/{i}")))
            .chain(objects.map(|(j, c)| label(c.name.as_deref(), &format!("objects/{j}"))))
            .collect()
    }

    /// Points its clouds hold, before voxelising (as given; base64 counted by length).
    pub fn points(&self) -> usize {
        self.obstacles
            .iter()
            .filter_map(|o| o.points.as_ref())
            .map(|p| {
                p.points.as_ref().map_or(0, Vec::len)
                    + p.points_f32.as_ref().map_or(0, |b| b.len() / 16)
            })
            .sum()
    }

    /// The scene as YAML (`GET /v1/scenes/{id}` with `Accept: application/yaml`).
    pub fn to_yaml(&self) -> String {
        // Serialising plain structs of finite numbers cannot fail.
        serde_norway::to_string(self).unwrap_or_default()
    }

    /// Whether it holds nothing (then it is the same as no scene).
    pub fn is_empty(&self) -> bool {
        self.obstacles.is_empty() && self.objects.is_empty()
    }
}
