//! glTF 2.0 through the `gltf` crate: `.glb` (buffers in the binary chunk) and
//! `.gltf` (JSON; buffers as `data:` URIs or files beside it, fetched through a
//! resolver so a bundle never reads outside itself). The default scene's node
//! tree is walked with every node transform applied; each mesh primitive in
//! triangle, strip or fan mode becomes triangles. glTF is in metres.

use super::super::error::{LoadError, LoadErrorKind};
use super::scene::Scene;
use base64::Engine;
use gltf::mesh::Mode;
use nalgebra::Matrix4;

/// Fetches an external buffer named by a relative URI (the `.gltf`'s directory is the base).
pub type Resolver<'a> = &'a dyn Fn(&str) -> Result<Vec<u8>, LoadError>;

/// Node trees deeper than this are refused (a cycle, or a file built to exhaust the stack).
const MAX_DEPTH: usize = 256;

/// Parses glTF JSON or GLB bytes into a mesh with one component per mesh primitive.
pub fn parse(bytes: &[u8], resolve: Resolver<'_>) -> Result<Scene, LoadError> {
    // The gltf crate trusts accessor counts in places (`count - 1`); a file built to
    // break it must be a clean error, not a panic that takes the request down.
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| parse_inner(bytes, resolve)))
        .unwrap_or_else(|_| {
            Err(LoadError::new(
                LoadErrorKind::Syntax,
                "the glTF parser failed on inconsistent data (an accessor outside its buffer view)",
            ))
        })
}

fn parse_inner(bytes: &[u8], resolve: Resolver<'_>) -> Result<Scene, LoadError> {
    let gltf = gltf::Gltf::from_slice(bytes).map_err(gltf_error)?;
    let buffers = load_buffers(&gltf, resolve)?;
    let doc = &gltf.document;
    let mut scene = Scene {
        declared_unit: Some(1.0),
        ..Scene::default()
    };
    let roots: Vec<gltf::Node<'_>> = match doc.default_scene().or_else(|| doc.scenes().next()) {
        Some(s) => s.nodes().collect(),
        None => {
            scene
                .warnings
                .push("the glTF has no scene; every node was used".into());
            doc.nodes().collect()
        }
    };
    let mut stack: Vec<(gltf::Node<'_>, Matrix4<f64>, usize)> = roots
        .into_iter()
        .map(|n| (n, Matrix4::identity(), 0))
        .collect();
    while let Some((node, parent, depth)) = stack.pop() {
        if depth > MAX_DEPTH {
            return Err(LoadError::new(
                LoadErrorKind::Syntax,
                format!("the node tree is deeper than {MAX_DEPTH} levels (a cycle?)"),
            )
            .at(format!("nodes[{}]", node.index())));
        }
        let m = node.transform().matrix();
        let local = Matrix4::from_fn(|r, c| m[c][r] as f64); // glTF matrices are column-major
        let world = parent * local;
        if let Some(mesh) = node.mesh() {
            add_mesh(&mut scene, &mesh, &world, &buffers)?;
        }
        for child in node.children() {
            stack.push((child, world, depth + 1));
        }
    }
    if scene.mesh.triangles.is_empty() {
        return Err(LoadError::new(
            LoadErrorKind::Empty,
            "the glTF scene has no triangles (no mesh primitive in triangle mode)",
        ));
    }
    Ok(scene)
}

fn add_mesh(
    scene: &mut Scene,
    mesh: &gltf::Mesh<'_>,
    world: &Matrix4<f64>,
    buffers: &[Vec<u8>],
) -> Result<(), LoadError> {
    let name = mesh
        .name()
        .map(str::to_string)
        .unwrap_or_else(|| format!("mesh {}", mesh.index()));
    for prim in mesh.primitives() {
        let at = format!("meshes[{}].primitives[{}]", mesh.index(), prim.index());
        let mode = prim.mode();
        if !matches!(
            mode,
            Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan
        ) {
            scene.warnings.push(format!(
                "{at} ({name}) is drawn as {mode:?}, not triangles, and was skipped"
            ));
            continue;
        }
        let reader = prim.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
        let outside = |what: &str| {
            LoadError::new(
                LoadErrorKind::Truncated,
                format!("the {what} accessor reaches past the end of its buffer view or buffer"),
            )
            .at(at.clone())
        };
        let positions: Vec<[f32; 3]> = match reader.read_positions() {
            Some(p) => p.collect(),
            None if prim.get(&gltf::Semantic::Positions).is_some() => {
                return Err(outside("POSITION"));
            }
            None => {
                scene.warnings.push(format!(
                    "{at} ({name}) has no POSITION data and was skipped"
                ));
                continue;
            }
        };
        let n = positions.len();
        let indices: Vec<u32> = match reader.read_indices() {
            Some(i) => i.into_u32().collect(),
            None if prim.indices().is_some() => return Err(outside("indices")),
            None => (0..n as u32).collect(),
        };
        if let Some(&bad) = indices.iter().find(|&&i| i as usize >= n) {
            return Err(LoadError::new(
                LoadErrorKind::BadIndex,
                format!("index {bad} but the primitive has {n} positions"),
            )
            .at(at));
        }
        let base = scene.mesh.vertices.len() as u32;
        scene.mesh.vertices.extend(positions.iter().map(|p| {
            let v = world * nalgebra::Vector4::new(p[0] as f64, p[1] as f64, p[2] as f64, 1.0);
            [v.x, v.y, v.z]
        }));
        let tri = |a: u32, b: u32, c: u32| [base + a, base + b, base + c];
        let k = indices.len();
        match mode {
            Mode::Triangles => scene
                .mesh
                .triangles
                .extend(indices.chunks_exact(3).map(|t| tri(t[0], t[1], t[2]))),
            // Strips alternate winding; fans share the first index.
            Mode::TriangleStrip => scene.mesh.triangles.extend((2..k).map(|i| {
                if i % 2 == 0 {
                    tri(indices[i - 2], indices[i - 1], indices[i])
                } else {
                    tri(indices[i - 1], indices[i - 2], indices[i])
                }
            })),
            _ => scene
                .mesh
                .triangles
                .extend((2..k).map(|i| tri(indices[0], indices[i - 1], indices[i]))),
        }
        scene.components.push(if mesh.primitives().len() > 1 {
            format!("{name} primitive {}", prim.index())
        } else {
            name.clone()
        });
    }
    Ok(())
}

/// Every buffer's bytes: the GLB binary chunk, a `data:` URI or a file from `resolve`.
fn load_buffers(gltf: &gltf::Gltf, resolve: Resolver<'_>) -> Result<Vec<Vec<u8>>, LoadError> {
    let mut out = Vec::new();
    for b in gltf.document.buffers() {
        let at = format!("buffers[{}]", b.index());
        let data = match b.source() {
            gltf::buffer::Source::Bin => gltf.blob.clone().ok_or_else(|| {
                LoadError::new(
                    LoadErrorKind::Truncated,
                    "the buffer is the GLB binary chunk, but the file has none",
                )
                .at(at.clone())
            })?,
            gltf::buffer::Source::Uri(uri) if uri.starts_with("data:") => {
                let (_, payload) = uri.split_once(";base64,").ok_or_else(|| {
                    LoadError::new(
                        LoadErrorKind::Syntax,
                        "a data: URI buffer must be base64 (data:...;base64,...)",
                    )
                    .at(at.clone())
                })?;
                base64::engine::general_purpose::STANDARD
                    .decode(payload)
                    .map_err(|e| {
                        LoadError::new(LoadErrorKind::Syntax, format!("bad base64 data: {e}"))
                            .at(at.clone())
                    })?
            }
            gltf::buffer::Source::Uri(uri) => {
                resolve(&percent_decode(uri)).map_err(|e| e.at(at.clone()))?
            }
        };
        if data.len() < b.length() {
            return Err(LoadError::new(
                LoadErrorKind::Truncated,
                format!(
                    "the buffer has {} bytes, the glTF says byteLength {}",
                    data.len(),
                    b.length()
                ),
            )
            .at(at));
        }
        out.push(data);
    }
    Ok(out)
}

/// URIs in glTF are percent-encoded (`my%20mesh.bin`); file names in a bundle are not.
fn percent_decode(uri: &str) -> String {
    let b = uri.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    let hex = |c: u8| (c as char).to_digit(16);
    while i < b.len() {
        if b[i] == b'%'
            && i + 2 < b.len()
            && let (Some(h), Some(l)) = (hex(b[i + 1]), hex(b[i + 2]))
        {
            out.push((h * 16 + l) as u8);
            i += 3;
            continue;
        }
        out.push(b[i]);
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// The gltf crate's error with the JSON position or path it gives.
fn gltf_error(e: gltf::Error) -> LoadError {
    match e {
        gltf::Error::Deserialize(j) => LoadError::new(
            LoadErrorKind::Syntax,
            format!("glTF JSON: {j}"),
        )
        .at(format!("line {}, column {}", j.line(), j.column())),
        gltf::Error::Validation(errs) => {
            let (path, err) = &errs[0];
            LoadError::new(
                LoadErrorKind::Syntax,
                format!(
                    "glTF is not valid: {err}{}",
                    if errs.len() > 1 {
                        format!(" (and {} more problems)", errs.len() - 1)
                    } else {
                        String::new()
                    }
                ),
            )
            .at(path.to_string())
        }
        gltf::Error::Binary(b) => {
            LoadError::new(LoadErrorKind::Truncated, format!("GLB container: {b:?}"))
        }
        other => LoadError::new(LoadErrorKind::Syntax, format!("glTF: {other}")),
    }
}
