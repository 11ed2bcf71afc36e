//! The on-disk record of a stored object: a magic line, one JSON header line
//! ([`ObjectMeta`]) and the payload (the original upload bytes, concatenated in
//! the header's file order). Written to a temp file, synced, then renamed.

use super::store::StoreError;
use super::surface::Surface;
use super::units::Units;

fn legacy_surface() -> Surface {
    Surface::Collision
}
use sha2::{Digest, Sha256};
use std::io::Write;
use std::path::{Path, PathBuf};

pub(super) const MAGIC: &[u8] = b"GRASPD-OBJECT 1\n";
pub(super) const EXT: &str = "gobj";
pub(crate) const TMP_PREFIX: &str = ".tmp-";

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
    /// "stl", "obj", "ply", "dae", "gltf", "glb" or "urdf".
    pub format: String,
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
    /// Triangles after cleaning.
    pub triangle_count: usize,
    /// The stored files, in payload order.
    pub files: Vec<StoredFile>,
    /// Hex SHA-256 of the whole payload.
    pub payload_sha256: String,
    /// Seconds since the Unix epoch.
    pub created: u64,
}

/// The record file of `id` in `dir`.
pub(super) fn record_path(dir: &Path, id: &str) -> PathBuf {
    dir.join(format!("{id}.{EXT}"))
}

fn io_err(path: &Path, e: std::io::Error) -> StoreError {
    StoreError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

pub(super) fn write_record(
    dir: &Path,
    seq: u64,
    meta: &ObjectMeta,
    body: &[u8],
) -> Result<(), StoreError> {
    let tmp = dir.join(format!(
        "{TMP_PREFIX}{}-{seq}-{}",
        std::process::id(),
        meta.id
    ));
    let header = serde_json::to_vec(meta).map_err(|e| StoreError::Io {
        path: tmp.display().to_string(),
        message: e.to_string(),
    })?;
    write_atomic(
        &tmp,
        &record_path(dir, &meta.id),
        &[MAGIC, &header, b"\n", body],
    )
    .map_err(|e| io_err(&tmp, e))
}

/// Writes `parts`, concatenated, to `path` so that a crash leaves either the old file
/// or the whole new one: into `tmp` (in the same directory, so the rename cannot cross
/// file systems), synced, renamed over `path`, then the directory synced so the rename
/// itself is durable. On failure `tmp` is removed.
/// The ids of the `<id>.<ext>` files in `dir`, in directory order, after removing the
/// temp files of writes that never finished (they were never listed, so they go).
pub(crate) fn sweep_ids(dir: &Path, ext: &str) -> std::io::Result<Vec<String>> {
    let suffix = format!(".{ext}");
    let mut ids = Vec::new();
    for entry in std::fs::read_dir(dir)? {
        let entry = entry?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if name.starts_with(TMP_PREFIX) {
            let _ = std::fs::remove_file(entry.path());
        } else if let Some(id) = name.strip_suffix(&suffix) {
            ids.push(id.to_owned());
        }
    }
    Ok(ids)
}

/// Removes the file at `path`; `Ok(false)` when there was none (a store's delete then
/// decides from its index whether the id existed).
pub(crate) fn remove_if_present(path: &Path) -> std::io::Result<bool> {
    match std::fs::remove_file(path) {
        Ok(()) => Ok(true),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(false),
        Err(e) => Err(e),
    }
}

pub(crate) fn write_atomic(tmp: &Path, path: &Path, parts: &[&[u8]]) -> std::io::Result<()> {
    let write = || -> std::io::Result<()> {
        let mut f = std::fs::File::create(tmp)?;
        for part in parts {
            f.write_all(part)?;
        }
        f.sync_all()?;
        std::fs::rename(tmp, path)?;
        if let Some(d) = path.parent().and_then(|d| std::fs::File::open(d).ok()) {
            let _ = d.sync_all();
        }
        Ok(())
    };
    write().inspect_err(|_| {
        let _ = std::fs::remove_file(tmp);
    })
}

/// Reads and checks record `id`: magic, header, id, payload length and hash.
pub(super) fn read_record(dir: &Path, id: &str) -> Result<(ObjectMeta, Vec<u8>), StoreError> {
    let path = record_path(dir, id);
    let bad = |reason: String| StoreError::Corrupted {
        id: id.to_string(),
        path: path.display().to_string(),
        reason,
    };
    if !is_id(id) {
        return Err(bad("the file name is not a content id".into()));
    }
    let data = std::fs::read(&path).map_err(|e| io_err(&path, e))?;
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

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// The lowercase hex SHA-256 of `bytes`.
pub(crate) fn sha256(bytes: &[u8]) -> String {
    hex(&Sha256::digest(bytes))
}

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

/// Content ids are 32 lowercase hex digits (so an id can never name another path).
pub(crate) fn is_id(id: &str) -> bool {
    id.len() == 32
        && id
            .bytes()
            .all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b))
}
