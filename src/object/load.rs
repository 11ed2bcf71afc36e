//! The loading pipeline shared by every input: parse, check, convert to
//! metres, clean, check the extent, report, prepare.

use super::Limits;
use super::error::LoadError;
use super::formats::MeshFormat;
use super::mesh::RawMesh;
use super::prepared::PreparedObject;
use super::report::Provenance;
use super::units::Units;
use crate::force::{Real, Vec3};

/// Loads one mesh file (`bytes` in `format`, coordinates in `units`) into a prepared object.
pub fn load_mesh(
    bytes: &[u8],
    format: MeshFormat,
    units: Units,
    limits: &Limits,
    name: &str,
) -> Result<PreparedObject, LoadError> {
    let scene = format.parse_with(bytes, limits, &|uri| {
        Err(LoadError::new(
            super::error::LoadErrorKind::MissingFile,
            format!(
                "the .gltf refers to the buffer file {uri:?}; upload a .glb, a .gltf with \
                 embedded (data:) buffers, or the .gltf with its buffer files as a bundle"
            ),
        ))
    })?;
    load_scene(scene, units, limits, name)
}

/// Loads a mesh file inside a bundle of files (a `.gltf` and its buffers): `main`
/// (else the bundle's only file of a mesh format) is loaded, buffers are read beside it.
pub fn load_mesh_bundle(
    files: &std::collections::BTreeMap<String, Vec<u8>>,
    main: Option<&str>,
    units: Units,
    limits: &Limits,
    name: &str,
) -> Result<PreparedObject, LoadError> {
    let bundle = super::bundle::Bundle::new(files, limits)?;
    let path = bundle.main_file(main, &[".gltf", ".glb", ".dae", ".stl", ".obj", ".ply"])?;
    let format = MeshFormat::from_path(&path)?;
    let dir = super::bundle::parent(&path).to_string();
    let bytes = bundle.get(&path).unwrap_or_default();
    let scene = format
        .parse_with(bytes, limits, &|uri| bundle.read_beside(uri, &dir))
        .map_err(|e| e.in_file(path.clone()))?;
    load_scene(scene, units, limits, name).map_err(|e| e.in_file(path.clone()))
}

fn load_scene(
    scene: super::formats::Scene,
    units: Units,
    limits: &Limits,
    name: &str,
) -> Result<PreparedObject, LoadError> {
    let (raw, units) = super::units::applied(scene.mesh, scene.declared_unit, units)?;
    let warnings = scene.warnings;
    let provenance = Provenance {
        surface: "mesh".into(),
        scene_meshes: scene.components,
        overlaps: limits.overlaps,
        ..Provenance::default()
    };
    prepare_from(raw, units, warnings, name, None, None, provenance)
}

/// Loads a mesh given as arrays (coordinates in `units`), e.g. from a generator:
/// the same checks, cleaning and preparation as a file.
pub fn load_triangles(
    vertices: Vec<[f64; 3]>,
    triangles: Vec<[u32; 3]>,
    units: Units,
    limits: &Limits,
    name: &str,
) -> Result<PreparedObject, LoadError> {
    limits.check_triangles(triangles.len())?;
    let raw = RawMesh {
        vertices,
        triangles,
    };
    raw.check()?;
    let provenance = Provenance {
        overlaps: limits.overlaps,
        ..Provenance::default()
    };
    prepare_from(
        super::units::scale(raw, units),
        units,
        Vec::new(),
        name,
        None,
        None,
        provenance,
    )
}

/// Cleans and prepares a mesh already in metres, recording where the surface came from
/// in the report; `units` is what the user declared (for the report and the units check).
pub fn prepare_from(
    raw: RawMesh,
    units: Units,
    warnings: Vec<String>,
    name: &str,
    mass: Option<Real>,
    com: Option<Vec3>,
    provenance: Provenance,
) -> Result<PreparedObject, LoadError> {
    raw.check()?;
    PreparedObject::build_from(name, raw, units, warnings, mass, com, provenance)
}
