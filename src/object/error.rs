//! Why an object could not be loaded: what went wrong, in which file, where in
//! it, and how the user can fix it.

use std::fmt;

/// The class of a load failure. Each variant has a stable snake_case
/// [`code`](LoadErrorKind::code) for the wire and a "how to fix" hint.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LoadErrorKind {
    /// The file (or the whole upload) has no bytes.
    Empty,
    /// The upload is larger than the configured byte limit.
    TooLarge,
    /// The format (or file extension) is not one graspd reads.
    UnsupportedFormat,
    /// The bytes are recognisably another format than the one declared.
    WrongFormat,
    /// Binary data ends before what its header announces (e.g. a binary STL
    /// whose triangle count is larger than the data).
    Truncated,
    /// Text that does not follow the format's grammar (ASCII STL, OBJ, PLY).
    Syntax,
    /// A coordinate is NaN or infinite.
    NonFinite,
    /// A face refers to a vertex that does not exist (out of range, or 0 in
    /// OBJ, whose indices start at 1).
    BadIndex,
    /// No triangle with a non-zero area is left after cleaning.
    AllDegenerate,
    /// The mesh is smaller than 1 µm across after units are applied.
    TooSmall,
    /// The mesh is larger than 1 km across after units are applied.
    TooBig,
    /// More triangles than the configured limit.
    TooManyTriangles,
    /// The `units` value is not one of m, cm, mm, in.
    BadUnits,
    /// The file declares a length unit and the upload's `units` names another.
    UnitsConflict,
    /// The URDF is not well-formed XML or not a URDF robot.
    Xml,
    /// The URDF has no `<link>`.
    NoLinks,
    /// No link of the URDF has collision or visual geometry.
    NoGeometry,
    /// A mesh file the URDF refers to is not in the uploaded bundle.
    MissingFile,
    /// A path leaves the bundle (`..`, an absolute path, a URL or a symlink).
    PathEscape,
    /// A mass that is negative, zero or not finite.
    BadMass,
    /// An inertia matrix that is not symmetric positive definite (or not finite).
    BadInertia,
    /// A centre of mass with a NaN or infinite coordinate.
    BadCom,
    /// A crease angle outside 0..=180 degrees.
    BadCreaseAngle,
    /// The URDF has a joint that moves: graspd handles one rigid body.
    MovingJoint,
    /// The URDF's links do not form one tree joined by fixed joints.
    Disconnected,
    /// A point cloud with fewer usable points than a surface needs.
    TooFewPoints,
    /// A point cloud that encloses no volume (its points lie on one plane).
    NoVolume,
    /// A depth image that cannot be read as one: not a 16-bit PNG, all zeros, or a
    /// mask of another size.
    BadDepth,
    /// Camera intrinsics or a camera pose that make no sense.
    BadCamera,
}

impl LoadErrorKind {
    /// Stable machine-readable code.
    pub fn code(self) -> &'static str {
        use LoadErrorKind::*;
        match self {
            Empty => "empty",
            TooLarge => "too_large",
            UnsupportedFormat => "unsupported_format",
            WrongFormat => "wrong_format",
            Truncated => "truncated",
            Syntax => "syntax",
            NonFinite => "non_finite",
            BadIndex => "bad_index",
            AllDegenerate => "all_degenerate",
            TooSmall => "too_small",
            TooBig => "too_big",
            TooManyTriangles => "too_many_triangles",
            BadUnits => "bad_units",
            UnitsConflict => "units_conflict",
            Xml => "xml",
            NoLinks => "no_links",
            NoGeometry => "no_geometry",
            MissingFile => "missing_file",
            PathEscape => "path_escape",
            BadMass => "bad_mass",
            BadInertia => "bad_inertia",
            BadCom => "bad_com",
            BadCreaseAngle => "bad_crease_angle",
            MovingJoint => "moving_joint",
            Disconnected => "disconnected",
            TooFewPoints => "too_few_points",
            NoVolume => "no_volume",
            BadDepth => "bad_depth",
            BadCamera => "bad_camera",
        }
    }

    /// Short lowercase description of the failure class.
    pub fn describe(self) -> &'static str {
        use LoadErrorKind::*;
        match self {
            Empty => "empty file",
            TooLarge => "upload too large",
            UnsupportedFormat => "unsupported format",
            WrongFormat => "content of another format",
            Truncated => "truncated file",
            Syntax => "malformed file",
            NonFinite => "non-finite coordinate",
            BadIndex => "bad face index",
            AllDegenerate => "all triangles are degenerate",
            TooSmall => "mesh too small",
            TooBig => "mesh too big",
            TooManyTriangles => "too many triangles",
            BadUnits => "unknown units",
            UnitsConflict => "conflicting units",
            Xml => "malformed URDF",
            NoLinks => "URDF has no links",
            NoGeometry => "URDF has no geometry",
            MissingFile => "missing mesh file",
            PathEscape => "path escapes the bundle",
            BadMass => "bad mass",
            BadInertia => "inertia not positive definite",
            BadCom => "bad centre of mass",
            BadCreaseAngle => "bad crease angle",
            MovingJoint => "URDF has a moving joint",
            Disconnected => "URDF links not joined",
            TooFewPoints => "too few points",
            NoVolume => "cloud encloses no volume",
            BadDepth => "unusable depth image",
            BadCamera => "bad camera",
        }
    }

    /// How the user can fix it.
    pub fn hint(self) -> &'static str {
        use LoadErrorKind::*;
        match self {
            Empty => "upload the file's contents, not an empty body",
            TooLarge => "decimate the mesh or raise the server's upload limit",
            UnsupportedFormat => {
                "export as STL, OBJ, PLY, COLLADA (.dae) or glTF (.gltf, .glb), or upload a URDF bundle"
            }
            Truncated => "the file was cut short: export or copy it again",
            WrongFormat => {
                "send the format the content is in, or leave format out to have it detected"
            }
            Syntax => "re-export the file; check the line named above",
            NonFinite => "fix or remove the vertex named above in your CAD tool",
            BadIndex => "faces must refer to existing vertices (OBJ counts from 1)",
            AllDegenerate => "the mesh has no area: check the export settings",
            TooSmall => {
                "check the `units` field (a mesh in metres declared as mm is 1000x too small)"
            }
            TooBig => "check the `units` field (a mesh in mm declared as m is 1000x too big)",
            TooManyTriangles => "decimate the mesh below the limit",
            BadUnits => "use one of m, cm, mm, in",
            UnitsConflict => "leave units out for a file that declares its own, or give the same",
            Xml => "fix the XML at the position named above",
            NoLinks => "describe the object as at least one <link>",
            NoGeometry => "give a link a <collision> or <visual> geometry",
            MissingFile => "include the mesh file in the bundle under the path named above",
            PathEscape => "refer to meshes inside the bundle with relative or package:// paths",
            BadMass => "give a positive, finite mass in kg",
            BadInertia => "give an inertia with positive principal moments (ixx, iyy, izz > 0)",
            BadCom => "give a finite centre of mass in metres",
            BadCreaseAngle => "give crease_angle_deg between 0 and 180 (default 30)",
            MovingJoint => "upload the object alone, or make its joints fixed",
            Disconnected => "join every link to the root link with a fixed joint",
            TooFewPoints => "send a cloud with at least 100 finite points on the object",
            NoVolume => {
                "add a second view from another side, or upload a mesh (format=ply with faces)"
            }
            BadDepth => {
                "send the depth as a 16-bit single-channel PNG (and a mask PNG of the same size)"
            }
            BadCamera => "give fx, fy > 0 in pixels and a unit quaternion [x, y, z, w]",
        }
    }
}

/// A load failure naming what went wrong and where.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct LoadError {
    /// The class of failure.
    pub kind: LoadErrorKind,
    /// The file inside the upload or bundle, when there is one.
    pub path: Option<String>,
    /// Where in the file: a line, a triangle, a vertex, a link or a joint.
    pub location: Option<String>,
    /// What exactly was found.
    pub detail: String,
}

impl LoadError {
    /// A failure of `kind` with `detail`; add `path` and `location` with the builders.
    pub fn new(kind: LoadErrorKind, detail: impl Into<String>) -> Self {
        LoadError {
            kind,
            path: None,
            location: None,
            detail: detail.into(),
        }
    }

    /// Sets the location inside the file.
    pub fn at(mut self, location: impl Into<String>) -> Self {
        self.location = Some(location.into());
        self
    }

    /// Sets the file, unless one is already set (the innermost file wins).
    pub fn in_file(mut self, path: impl Into<String>) -> Self {
        if self.path.is_none() {
            self.path = Some(path.into());
        }
        self
    }

    /// The "how to fix" hint of the kind; one that points at "the line named above"
    /// loses that clause when the error names no place.
    pub fn hint(&self) -> &'static str {
        match (self.kind, &self.location) {
            (LoadErrorKind::Syntax, None) => "re-export the file",
            (LoadErrorKind::Xml, None) => "fix the XML",
            _ => self.kind.hint(),
        }
    }
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.kind.describe())?;
        if let Some(p) = &self.path {
            write!(f, " in {p}")?;
        }
        if let Some(l) = &self.location {
            write!(f, " at {l}")?;
        }
        write!(f, ": {}; how to fix: {}", self.detail, self.hint())
    }
}

impl std::error::Error for LoadError {}

#[cfg(test)]
mod hint_tests {
    use super::*;

    #[test]
    fn a_hint_points_at_a_line_only_when_one_is_named() {
        let unplaced = LoadError::new(LoadErrorKind::Syntax, "not a readable STL");
        assert!(!unplaced.to_string().contains("named above"), "{unplaced}");
        let placed = unplaced.clone().at("line 3");
        assert!(
            placed.to_string().contains("check the line named above"),
            "{placed}"
        );
    }
}
