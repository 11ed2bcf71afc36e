//! URDF bundles through `urdf-rs` (after a lenient pre-read, `urdf_xml.rs`):
//! links joined by fixed joints become one rigid body in the root link's
//! frame. Each link contributes the geometry `surface` picks (`surface.rs`)
//! with origin and scale; mesh files (STL, OBJ, PLY, COLLADA, glTF) are found
//! only inside the bundle; box, cylinder, sphere and capsule primitives are
//! meshed. `<inertial>` gives mass and centre of mass (`urdf_mass.rs`).
//!
//! Units: a URDF is in metres by definition; `units` applies to the
//! coordinates inside referenced STL, OBJ and PLY files (before the URDF
//! `scale`); COLLADA and glTF files carry their own units.

mod links;
mod mass;
mod poses;
mod xml;

use crate::object::Limits;
use crate::object::bundle::{self, Bundle};
use crate::object::error::{LoadError, LoadErrorKind};
use crate::object::load;
use crate::object::mesh::RawMesh;
use crate::object::prepared::PreparedObject;
use crate::object::report::{LinkReport, Provenance};
use crate::object::surface::Surface;
use crate::object::units::Units;
use nalgebra::Point3;
use std::collections::BTreeMap;

/// How to load a URDF bundle.
#[derive(Clone, Copy, Debug)]
pub struct UrdfOptions<'a> {
    /// Units of the coordinates in STL, OBJ and PLY mesh files (COLLADA and glTF carry theirs).
    pub units: Units,
    /// Size limits.
    pub limits: &'a Limits,
    /// The object's name.
    pub name: &'a str,
    /// Which geometry of each link is the contact surface.
    pub surface: Surface,
}

/// Loads the URDF at `urdf_path` in `files` (or the bundle's only `.urdf`), taking
/// each link's collision geometry (else its visual geometry).
pub fn load_urdf_bundle(
    files: &BTreeMap<String, Vec<u8>>,
    urdf_path: Option<&str>,
    units: Units,
    limits: &Limits,
    name: &str,
) -> Result<PreparedObject, LoadError> {
    let opts = UrdfOptions {
        units,
        limits,
        name,
        surface: Surface::Collision,
    };
    load_urdf_bundle_with(files, urdf_path, &opts)
}

/// Loads the URDF at `urdf_path` in `files` (or the bundle's only `.urdf`) with `opts`.
pub fn load_urdf_bundle_with(
    files: &BTreeMap<String, Vec<u8>>,
    urdf_path: Option<&str>,
    opts: &UrdfOptions<'_>,
) -> Result<PreparedObject, LoadError> {
    let limits = opts.limits;
    let bundle = Bundle::new(files, limits)?;
    let path = match urdf_path {
        Some(p) => bundle::normalize(p)?,
        None => match bundle.with_extension(".urdf").as_slice() {
            [one] => one.to_string(),
            [] => {
                return Err(LoadError::new(
                    LoadErrorKind::MissingFile,
                    "the bundle has no .urdf file",
                ));
            }
            many => {
                return Err(LoadError::new(
                    LoadErrorKind::MissingFile,
                    format!(
                        "the bundle has {} .urdf files ({}); say which one to load",
                        many.len(),
                        many.join(", ")
                    ),
                ));
            }
        },
    };
    let bytes = bundle.get(&path).ok_or_else(|| {
        LoadError::new(
            LoadErrorKind::MissingFile,
            format!("{path:?} is not in the bundle"),
        )
        .in_file(path.clone())
    })?;
    load_robot(&bundle, &path, bytes, opts).map_err(|e| e.in_file(path.clone()))
}

fn load_robot(
    bundle: &Bundle,
    path: &str,
    bytes: &[u8],
    opts: &UrdfOptions<'_>,
) -> Result<PreparedObject, LoadError> {
    if bytes.is_empty() {
        return Err(LoadError::new(
            LoadErrorKind::Empty,
            "the URDF file has 0 bytes",
        ));
    }
    let text = std::str::from_utf8(bytes).map_err(|e| {
        LoadError::new(
            LoadErrorKind::Xml,
            format!("not UTF-8 text (byte {})", e.valid_up_to()),
        )
    })?;
    let (clean, mut warnings) = xml::sanitize(text)?;
    let robot = urdf_rs::read_from_string(&clean)
        .map_err(|e| LoadError::new(LoadErrorKind::Xml, format!("URDF parser: {e}")))?;
    if robot.links.is_empty() {
        return Err(LoadError::new(
            LoadErrorKind::NoLinks,
            "the <robot> has no <link> elements",
        ));
    }
    let poses = poses::link_poses(&robot)?;
    let (mass, com, mass_warnings) =
        mass::mass_properties(&robot, &poses, clean.contains("<mass"))?;
    warnings.extend(mass_warnings);

    let ctx = links::Ctx {
        bundle,
        base: bundle::parent(path),
        units: opts.units,
        limits: opts.limits,
    };
    let mut all = RawMesh::default();
    let mut provenance = Provenance {
        overlaps: opts.limits.overlaps,
        ..Provenance::default()
    };
    for (link, pose) in robot.links.iter().zip(&poses) {
        let (mut part, report) =
            links::link_surface(&ctx, link, opts.surface, &mut warnings, &mut provenance)?;
        for v in &mut part.vertices {
            let p = pose * Point3::new(v[0], v[1], v[2]);
            *v = [p.x, p.y, p.z];
        }
        all.append(&part);
        opts.limits.check_triangles(all.triangles.len())?;
        provenance.links.push(report);
    }
    if all.triangles.is_empty() {
        return Err(LoadError::new(
            LoadErrorKind::NoGeometry,
            "no link has a usable collision or visual geometry",
        ));
    }
    let (used, why) = surface_taken(&provenance.links);
    provenance.surface = used;
    provenance.surface_requested = opts.surface.as_str().to_string();
    provenance.surface_reason = why;
    if robot.links.len() > 1 {
        provenance.merged_links = robot.links.iter().map(|l| l.name.clone()).collect();
        warnings.push(format!(
            "{} links were merged into one rigid body through fixed joints: {}",
            robot.links.len(),
            provenance.merged_links.join(", ")
        ));
    }
    load::prepare_from(all, opts.units, warnings, opts.name, mass, com, provenance)
}

/// The surface the links took together (`visual`, `collision` or `mixed`) and why, from
/// each link's own choice (links without geometry left out).
fn surface_taken(links: &[LinkReport]) -> (String, String) {
    let taken: Vec<&LinkReport> = links.iter().filter(|l| l.geometry != "none").collect();
    let Some(first) = taken.first() else {
        return ("none".into(), "no link has geometry".into());
    };
    let same = |f: fn(&LinkReport) -> &str| taken.iter().all(|l| f(l) == f(first));
    let used = if same(|l| &l.geometry) {
        first.geometry.clone()
    } else {
        "mixed".into()
    };
    let why = if taken.len() == 1 {
        format!("link {:?}: {}", first.name, first.reason)
    } else if same(|l| &l.geometry) && same(|l| &l.reason) {
        format!("every link: {}", first.reason)
    } else {
        taken
            .iter()
            .map(|l| {
                format!(
                    "link {:?} took its {} geometry: {}",
                    l.name, l.geometry, l.reason
                )
            })
            .collect::<Vec<_>>()
            .join("; ")
    };
    (used, why)
}
