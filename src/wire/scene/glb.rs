//! A glTF 2.0 document under construction: typed `gltf-json` objects with one binary
//! buffer, packed into a `.glb` by `gltf::binary::Glb`.

use gltf_json as json;
use json::validation::Checked::Valid;
use json::validation::USize64;
use std::borrow::Cow;
use std::collections::BTreeMap;

/// How a primitive's indices join its vertices.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Every three indices a triangle.
    Triangles,
    /// Every two indices a segment.
    Lines,
    /// Every index a point.
    Points,
}

/// One primitive's vertices (metres) and how they join.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Geometry {
    pub positions: Vec<[f32; 3]>,
    /// Per-vertex unit normals (triangles only), or empty.
    pub normals: Vec<[f32; 3]>,
    pub indices: Vec<u32>,
}

/// A node to add: its name, what it draws, where it sits and what it says.
#[derive(Default)]
pub struct NodeSpec {
    pub name: String,
    pub mesh: Option<json::Index<json::Mesh>>,
    /// Column-major 4×4 transform to the parent, or `None` for identity.
    pub matrix: Option<[f32; 16]>,
    /// A rotation (unit quaternion `[x, y, z, w]`) instead of a matrix.
    pub rotation: Option<[f32; 4]>,
    pub children: Vec<json::Index<json::Node>>,
    /// Application data (`extras`), JSON.
    pub extras: Option<serde_json::Value>,
}

/// The document: the glTF JSON and its one binary buffer.
pub struct Document {
    root: json::Root,
    bin: Vec<u8>,
    materials: BTreeMap<String, json::Index<json::Material>>,
}

impl Default for Document {
    fn default() -> Self {
        Self::new()
    }
}

impl Document {
    /// An empty document, its asset stamped with graspd's version.
    pub fn new() -> Document {
        let root = json::Root {
            asset: json::Asset {
                generator: Some(format!("graspd {}", env!("CARGO_PKG_VERSION"))),
                ..Default::default()
            },
            ..Default::default()
        };
        Document {
            root,
            bin: Vec::new(),
            materials: BTreeMap::new(),
        }
    }

    /// The material `name`, made once with colour `rgba` (linear; alpha below 1
    /// blends), unlit-looking (no metal, full roughness) and double-sided.
    pub fn material(&mut self, name: &str, rgba: [f32; 4]) -> json::Index<json::Material> {
        if let Some(&m) = self.materials.get(name) {
            return m;
        }
        let material = json::Material {
            name: Some(name.to_owned()),
            alpha_mode: Valid(if rgba[3] < 1.0 {
                json::material::AlphaMode::Blend
            } else {
                json::material::AlphaMode::Opaque
            }),
            double_sided: true,
            pbr_metallic_roughness: json::material::PbrMetallicRoughness {
                base_color_factor: json::material::PbrBaseColorFactor(rgba),
                metallic_factor: json::material::StrengthFactor(0.0),
                roughness_factor: json::material::StrengthFactor(1.0),
                ..Default::default()
            },
            ..Default::default()
        };
        let index = self.root.push(material);
        self.materials.insert(name.to_owned(), index);
        index
    }

    /// Appends `bytes` to the buffer (4-byte aligned, as accessors of floats need) and
    /// answers its view.
    fn view(
        &mut self,
        bytes: &[u8],
        target: json::buffer::Target,
    ) -> json::Index<json::buffer::View> {
        while self.bin.len() % 4 != 0 {
            self.bin.push(0);
        }
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.root.push(json::buffer::View {
            buffer: json::Index::new(0),
            byte_length: USize64(bytes.len() as u64),
            byte_offset: Some(USize64(offset as u64)),
            byte_stride: None,
            extensions: None,
            extras: Default::default(),
            name: None,
            target: Some(Valid(target)),
        })
    }

    /// An accessor of `VEC3` floats; `bounds` adds the min and max that glTF requires
    /// of positions.
    fn vec3s(&mut self, values: &[[f32; 3]], bounds: bool) -> json::Index<json::Accessor> {
        let bytes: Vec<u8> = values
            .iter()
            .flatten()
            .flat_map(|v| v.to_le_bytes())
            .collect();
        let view = self.view(&bytes, json::buffer::Target::ArrayBuffer);
        let (min, max) = if bounds {
            let mut lo = [f32::INFINITY; 3];
            let mut hi = [f32::NEG_INFINITY; 3];
            for v in values {
                for k in 0..3 {
                    lo[k] = lo[k].min(v[k]);
                    hi[k] = hi[k].max(v[k]);
                }
            }
            (Some(serde_json::json!(lo)), Some(serde_json::json!(hi)))
        } else {
            (None, None)
        };
        self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: Some(USize64(0)),
            count: USize64(values.len() as u64),
            component_type: Valid(json::accessor::GenericComponentType(
                json::accessor::ComponentType::F32,
            )),
            extensions: None,
            extras: Default::default(),
            type_: Valid(json::accessor::Type::Vec3),
            min,
            max,
            name: None,
            normalized: false,
            sparse: None,
        })
    }

    /// An accessor of `u32` vertex indices.
    fn indices(&mut self, values: &[u32]) -> json::Index<json::Accessor> {
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        let view = self.view(&bytes, json::buffer::Target::ElementArrayBuffer);
        self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: Some(USize64(0)),
            count: USize64(values.len() as u64),
            component_type: Valid(json::accessor::GenericComponentType(
                json::accessor::ComponentType::U32,
            )),
            extensions: None,
            extras: Default::default(),
            type_: Valid(json::accessor::Type::Scalar),
            min: None,
            max: None,
            name: None,
            normalized: false,
            sparse: None,
        })
    }

    /// A mesh of one primitive drawing `geometry` in `material`; `None` for a geometry
    /// with nothing to draw (glTF forbids empty accessors).
    pub fn mesh(
        &mut self,
        name: &str,
        mode: Mode,
        geometry: &Geometry,
        material: json::Index<json::Material>,
    ) -> Option<json::Index<json::Mesh>> {
        if geometry.positions.is_empty() || geometry.indices.is_empty() {
            return None;
        }
        let mut attributes = BTreeMap::new();
        let positions = self.vec3s(&geometry.positions, true);
        attributes.insert(Valid(json::mesh::Semantic::Positions), positions);
        if mode == Mode::Triangles && geometry.normals.len() == geometry.positions.len() {
            let normals = self.vec3s(&geometry.normals, false);
            attributes.insert(Valid(json::mesh::Semantic::Normals), normals);
        }
        let indices = self.indices(&geometry.indices);
        let primitive = json::mesh::Primitive {
            attributes,
            extensions: None,
            extras: Default::default(),
            indices: Some(indices),
            material: Some(material),
            mode: Valid(match mode {
                Mode::Triangles => json::mesh::Mode::Triangles,
                Mode::Lines => json::mesh::Mode::Lines,
                Mode::Points => json::mesh::Mode::Points,
            }),
            targets: None,
        };
        Some(self.root.push(json::Mesh {
            extensions: None,
            extras: Default::default(),
            name: Some(name.to_owned()),
            primitives: vec![primitive],
            weights: None,
        }))
    }

    /// Adds a node.
    pub fn node(&mut self, spec: NodeSpec) -> json::Index<json::Node> {
        let extras = spec
            .extras
            .and_then(|value| serde_json::value::to_raw_value(&value).ok());
        self.root.push(json::Node {
            name: Some(spec.name),
            mesh: spec.mesh,
            matrix: spec.matrix,
            rotation: spec.rotation.map(json::scene::UnitQuaternion),
            children: (!spec.children.is_empty()).then_some(spec.children),
            extras,
            ..Default::default()
        })
    }

    /// The `.glb` of a scene whose top nodes are `nodes`.
    pub fn finish(mut self, nodes: Vec<json::Index<json::Node>>) -> Result<Vec<u8>, String> {
        let scene = self.root.push(json::Scene {
            extensions: None,
            extras: Default::default(),
            name: Some("graspd".to_owned()),
            nodes,
        });
        self.root.scene = Some(scene);
        self.root.push(json::Buffer {
            byte_length: USize64(self.bin.len() as u64),
            extensions: None,
            extras: Default::default(),
            name: None,
            uri: None,
        });
        let text = self.root.to_vec().map_err(|e| e.to_string())?;
        // `to_vec` pads both chunks and writes the lengths; the header's are ignored.
        let glb = gltf::binary::Glb {
            header: gltf::binary::Header {
                magic: *b"glTF",
                version: 2,
                length: 0,
            },
            json: Cow::Owned(text),
            bin: Some(Cow::Owned(self.bin)),
        };
        glb.to_vec().map_err(|e| e.to_string())
    }
}
