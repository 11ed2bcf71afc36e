//! What a format's parser reads from one file.

use crate::object::mesh::RawMesh;

/// What a parser read: the mesh (file units), warnings, and the names of the
/// scene's meshes for formats that have a scene (COLLADA geometries, glTF
/// primitives); empty for STL, OBJ and PLY.
#[derive(Clone, Debug, Default)]
pub struct Scene {
    /// All triangles of the file.
    pub mesh: RawMesh,
    /// Things the user should know.
    pub warnings: Vec<String>,
    /// One name per scene mesh, in file order.
    pub components: Vec<String>,
    /// The length unit the file declares, in metres (COLLADA `<unit meter>`; glTF is
    /// metres by its specification), already applied to `mesh`; `None` when the file
    /// says nothing (STL, OBJ, PLY, a COLLADA file without `<unit>`).
    pub declared_unit: Option<f64>,
}
