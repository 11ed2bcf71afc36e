//! The on-disk record of a stored object (`<id>.gobj`): a magic line, one JSON header
//! line ([`ObjectMeta`]) and the payload (the original upload bytes, concatenated in
//! the header's file order), written through [`RecordDir`].

use super::formats::ObjectFormat;
use super::record::{RecordDir, StoreError, io_error, sha256};
use super::surface::Surface;
use super::units::Units;

const MAGIC: &[u8] = b"GRASPD-OBJECT 1\n";
/// The extension of an object record.
pub(super) const EXT: &str = "gobj";

fn legacy_surface() -> Surface {
    Surface::Collision
}

/// One stored file of a record.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StoredFile {
    /// Path inside the upload (`upload.stl` for a single mesh).
    pub path: String,
    /// Bytes.
    pub len: usize,
    /// Hex SHA-256 of the bytes.
    pub sha256: String,
}

/// The header of a stored record, as listed.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ObjectMeta {
    /// Content id.
    pub id: String,
    /// Upload name.
    pub name: String,
    /// What was uploaded.
    pub format: ObjectFormat,
    /// Declared units of the upload.
    pub units: Units,
    /// Mass given with the upload (kg).
    pub mass: Option<f64>,
    /// Centre of mass given with the upload (m).
    pub com: Option<[f64; 3]>,
    /// Crease angle given with the upload (degrees); absent: the default.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub crease_angle_deg: Option<f64>,
    /// The file to load in a bundle (the URDF, or a `.gltf` beside its buffers), when named.
    pub urdf_path: Option<String>,
    /// The `surface` asked for (URDF bundles). Records written before it existed
    /// loaded each link's collision geometry, so that is the default.
    #[serde(default = "legacy_surface")]
    pub surface: Surface,
    /// For a point cloud or depth image: what it was sent with.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cloud: Option<super::cloud::CloudParams>,
    /// Triangles after cleaning.
    pub triangle_count: usize,
    /// The stored files, in payload order.
    pub files: Vec<StoredFile>,
    /// Hex SHA-256 of the whole payload.
    pub payload_sha256: String,
    /// Seconds since the Unix epoch.
    pub created: u64,
}

/// Writes `meta` and `body` as `meta.id`'s record unless it is there already
/// (`Ok(false)`: another writer stored the same object first).
pub(super) fn write_record(
    records: &RecordDir,
    meta: &ObjectMeta,
    body: &[u8],
) -> Result<bool, StoreError> {
    let header = serde_json::to_vec(meta).map_err(|e| {
        io_error(
            records.locate(&meta.id),
            format!("encoding the header: {e}"),
        )
    })?;
    records.create(&meta.id, &[MAGIC, &header, b"\n", body], true)
}

/// Reads and checks record `id`: magic, header, id, payload length and hash.
pub(super) fn read_record(
    records: &RecordDir,
    id: &str,
) -> Result<(ObjectMeta, Vec<u8>), StoreError> {
    let bad = |reason: String| records.corrupted(id, reason);
    let data = records.read(id)?;
    let rest = data
        .strip_prefix(MAGIC)
        .ok_or_else(|| bad("no record header (magic line missing)".into()))?;
    let nl = rest
        .iter()
        .position(|&b| b == b'\n')
        .ok_or_else(|| bad("header line is cut short".into()))?;
    let meta: ObjectMeta = serde_json::from_slice(&rest[..nl])
        .map_err(|e| bad(format!("header is not valid JSON: {e}")))?;
    let payload = &rest[nl + 1..];
    if meta.id != id {
        return Err(bad(format!("header names id {:?}", meta.id)));
    }
    let want: usize = meta.files.iter().map(|f| f.len).sum();
    if payload.len() != want {
        return Err(bad(format!(
            "payload has {} bytes, the header says {want} (a partial write?)",
            payload.len()
        )));
    }
    let got = sha256(payload);
    if got != meta.payload_sha256 {
        return Err(bad(format!(
            "payload hash mismatch: stored {}, computed {got}",
            meta.payload_sha256
        )));
    }
    Ok((meta, payload.to_vec()))
}

/// The payload cut back into its files: (path, bytes) in the header's order.
pub(super) fn split(meta: &ObjectMeta, payload: &[u8]) -> Vec<(String, Vec<u8>)> {
    let mut at = 0;
    meta.files
        .iter()
        .map(|f| {
            let end = (at + f.len).min(payload.len());
            let part = (f.path.clone(), payload[at.min(end)..end].to_vec());
            at = end;
            part
        })
        .collect()
}
