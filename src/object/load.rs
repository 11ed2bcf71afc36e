//! The loading pipeline shared by every input: parse, check, convert to
//! metres, clean, check the extent, report, prepare.

use super::Limits;
use super::error::LoadError;
use super::formats::MeshFormat;
use super::mesh::RawMesh;
use super::prepared::PreparedObject;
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
    let (raw, warnings) = format.parse(bytes, limits)?;
    prepare(scale(raw, units), units, warnings, name, None, None)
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
    super::formats::check_triangle_limit(triangles.len(), limits)?;
    let raw = RawMesh {
        vertices,
        triangles,
    };
    raw.check()?;
    prepare(scale(raw, units), units, Vec::new(), name, None, None)
}

/// Converts `raw` from `units` to metres.
pub fn scale(mut raw: RawMesh, units: Units) -> RawMesh {
    if units != Units::M {
        for v in &mut raw.vertices {
            *v = v.map(|x| units.to_metres(x));
        }
    }
    raw
}

/// Cleans and prepares a mesh already in metres; `units` is what the user declared
/// (for the report and the units check).
pub fn prepare(
    raw: RawMesh,
    units: Units,
    warnings: Vec<String>,
    name: &str,
    mass: Option<Real>,
    com: Option<Vec3>,
) -> Result<PreparedObject, LoadError> {
    raw.check()?;
    PreparedObject::build(name, raw, units, warnings, mass, com)
}
