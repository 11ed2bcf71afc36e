//! COLLADA (.dae) through `mesh-loader` (openrr's, the loader urdf-viz uses):
//! every `<geometry>` becomes one component, with the transform of the visual
//! scene node that instances it and the `<unit meter>` scale applied, so the
//! result is in metres when the file declares its unit; a file without `<unit>`
//! takes the upload's `units` (`object::units::applied`). `<up_axis>` is not applied, as in urdf-viz and RViz:
//! URDF origins are written against the file's own axes.

use super::super::error::{LoadError, LoadErrorKind};
use super::scene::Scene;

/// Parses COLLADA bytes into a mesh with one component per geometry.
pub fn parse(bytes: &[u8]) -> Result<Scene, LoadError> {
    // mesh-loader indexes its sources without bounds checks in places; a file built
    // to break it must be a clean error, not a panic that takes the request down.
    let parsed =
        std::panic::catch_unwind(|| mesh_loader::collada::from_slice(bytes)).map_err(|_| {
            LoadError::new(
                LoadErrorKind::Syntax,
                "the COLLADA parser failed on inconsistent data (an accessor or index \
                 outside its source)",
            )
        })?;
    let loaded = parsed.map_err(|e| {
        let msg = e.to_string();
        let err = LoadError::new(LoadErrorKind::Syntax, format!("COLLADA: {msg}"));
        match position(&msg).or_else(|| xml_position(bytes)) {
            Some(p) => err.at(p),
            None => err,
        }
    })?;
    let mut scene = Scene {
        declared_unit: declared_unit(bytes),
        ..Scene::default()
    };
    for m in &loaded.meshes {
        if m.faces.is_empty() {
            continue;
        }
        let base = scene.mesh.vertices.len() as u32;
        scene.mesh.vertices.extend(
            m.vertices
                .iter()
                .map(|v| [v[0] as f64, v[1] as f64, v[2] as f64]),
        );
        scene
            .mesh
            .triangles
            .extend(m.faces.iter().map(|f| f.map(|i| i + base)));
        scene.components.push(if m.name.is_empty() {
            format!("geometry {}", scene.components.len())
        } else {
            m.name.clone()
        });
    }
    if scene.mesh.triangles.is_empty() {
        return Err(LoadError::new(
            LoadErrorKind::Empty,
            "the COLLADA file has no triangles (no <geometry> with <triangles>, <polylist> or <polygons>)",
        ));
    }
    Ok(scene)
}

/// The `meter` of the file's `<asset><unit>`, when it has one (mesh-loader has applied it).
fn declared_unit(bytes: &[u8]) -> Option<f64> {
    let text = std::str::from_utf8(bytes).ok()?;
    let doc = roxmltree::Document::parse(text).ok()?;
    let asset = doc
        .root_element()
        .children()
        .find(|n| n.has_tag_name("asset"))?;
    let unit = asset.children().find(|n| n.has_tag_name("unit"))?;
    // COLLADA's default `meter` is 1.
    let meter: f64 = match unit.attribute("meter") {
        None => 1.0,
        Some(m) => m.trim().parse().ok()?,
    };
    (meter.is_finite() && meter > 0.0).then_some(meter)
}

/// Where roxmltree itself stops on malformed XML (mesh-loader drops some positions).
fn xml_position(bytes: &[u8]) -> Option<String> {
    let text = std::str::from_utf8(bytes).ok()?;
    let e = roxmltree::Document::parse(text).err()?;
    let p = e.pos();
    Some(format!("line {}, column {}", p.row, p.col))
}

/// The `line:column` roxmltree and mesh-loader put at the end of their messages.
fn position(msg: &str) -> Option<String> {
    let tail = msg.rsplit(' ').next()?.trim_end_matches(')');
    let (l, c) = tail.split_once(':')?;
    (l.parse::<u32>().is_ok() && c.parse::<u32>().is_ok()).then(|| format!("line {l}, column {c}"))
}
