//! Re-deriving a stored record's prepared object (checked against its content id)
//! when it is read back.

use super::cloud::CloudFormat;
use super::formats::{MeshFormat, ObjectFormat};
use super::gobj::split;
use super::prepared::PreparedObject;
use super::store::{ObjectMeta, ObjectStore, StoreError};
use super::upload::{Source, Upload, prepare};
use super::{Limits, Overlaps};
use crate::force::Vec3;

impl ObjectStore {
    /// Re-derives the prepared object from a record and checks it hashes to its id.
    pub(super) fn rebuild(
        &self,
        meta: &ObjectMeta,
        payload: &[u8],
    ) -> Result<PreparedObject, StoreError> {
        let files = split(meta, payload);
        let cloud_format = match meta.format {
            ObjectFormat::Pcd => Some(CloudFormat::Pcd),
            ObjectFormat::Xyz => Some(CloudFormat::Xyz),
            ObjectFormat::Mesh(MeshFormat::Ply) => Some(CloudFormat::Ply),
            _ => None,
        };
        let source = match meta.format {
            _ if meta.cloud.is_some() => Source::Cloud {
                format: cloud_format,
                files: files.into_iter().collect(),
                params: meta.cloud.clone().unwrap_or_default(),
            },
            ObjectFormat::Urdf => Source::Urdf {
                files: files.into_iter().collect(),
                urdf_path: meta.urdf_path.clone(),
            },
            _ if files.len() > 1 || meta.urdf_path.is_some() => Source::MeshBundle {
                files: files.into_iter().collect(),
                main: meta.urdf_path.clone(),
            },
            ObjectFormat::Mesh(format) => Source::Mesh {
                format,
                bytes: files.into_iter().next().map(|f| f.1).unwrap_or_default(),
            },
            ObjectFormat::Pcd | ObjectFormat::Xyz | ObjectFormat::Depth => {
                return Err(self
                    .records
                    .corrupted(&meta.id, "a cloud record without its parameters".into()));
            }
        };
        let upload = Upload {
            name: meta.name.clone(),
            source,
            units: meta.units,
            mass: meta.mass,
            com: meta.com.map(Vec3::from),
            surface: meta.surface,
            crease_angle_deg: meta.crease_angle_deg,
        };
        let corrupt = |reason: String| self.records.corrupted(&meta.id, reason);
        let build = |limits: &Limits| -> Result<PreparedObject, StoreError> {
            let mut obj = prepare(&upload, limits)
                .map_err(|e| corrupt(format!("stored upload no longer loads: {e}")))?;
            obj.set_mass_properties(upload.mass, upload.com)
                .map_err(|e| corrupt(e.to_string()))?;
            Ok(obj)
        };
        let mut obj = build(&self.limits)?;
        if obj.id == meta.id {
            return Ok(obj);
        }
        // Stored when the name was part of the id: the same object, under that id.
        if obj.content_id_with_name() == meta.id {
            obj.id = meta.id.clone();
            return Ok(obj);
        }
        // Stored before overlapping closed pieces were united: its id is the hash of
        // every piece's faces, so it is rebuilt that way, as it was stored.
        let keep = Limits {
            overlaps: Overlaps::Keep,
            ..self.limits
        };
        if let Ok(mut old) = build(&keep)
            && (old.id == meta.id || old.content_id_with_name() == meta.id)
        {
            old.id = meta.id.clone();
            old.report.warnings.push(format!(
                "stored before overlapping closed pieces were united, so it is served as \
                 stored, with the faces buried inside other pieces; upload the same files \
                 again for the union's surface (id {})",
                obj.id
            ));
            return Ok(old);
        }
        Err(corrupt(format!(
            "content hash mismatch: the stored files hash to {}",
            obj.id
        )))
    }
}
