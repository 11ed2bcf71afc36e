//! The loading pipeline shared by every input: parse, check, convert to
//! metres, clean, check the extent, report, prepare.

use super::Limits;
use super::error::LoadError;
use super::formats::MeshFormat;
use super::mesh::RawMesh;
use super::prepared::PreparedObject;
use super::report::ValidationReport;
use super::units::{self, Units};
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
    mut warnings: Vec<String>,
    name: &str,
    mass: Option<Real>,
    com: Option<Vec3>,
) -> Result<PreparedObject, LoadError> {
    raw.check()?;
    let (mesh, stats) = raw.clean()?;
    let extent = mesh.extent();
    units::check_extent(extent, units)?;
    warnings.extend(units::units_warning(extent, units));
    let report = ValidationReport::build(&mesh, &stats, units, warnings);
    PreparedObject::build(name, mesh, report, mass, com)
}
