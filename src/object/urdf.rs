//! URDF stub
use super::*;
use std::collections::BTreeMap;
/// Loads a URDF bundle.
pub fn load_urdf_bundle(
    _files: &BTreeMap<String, Vec<u8>>,
    _urdf_path: Option<&str>,
    _units: Units,
    _limits: &Limits,
    _name: &str,
) -> Result<PreparedObject, LoadError> {
    todo!()
}
