//! What one URDF link contributes: its geometries of one kind meshed in the
//! link frame (origins, `scale`, mesh files in any format found inside the
//! bundle), and the choice between collision and visual under `surface`.

use super::poses::isometry;
use crate::object::Limits;
use crate::object::bundle::{self, Bundle};
use crate::object::error::{LoadError, LoadErrorKind};
use crate::object::formats::MeshFormat;
use crate::object::mesh::RawMesh;
use crate::object::report::{LinkReport, Provenance};
use crate::object::shapes;
use crate::object::surface::{self, Surface};
use crate::object::union;
use crate::object::units::Units;
use nalgebra::Point3;

/// Segments around primitives meshed on load.
const SEGMENTS: usize = 48;

/// What every geometry of a URDF needs to be meshed.
pub(super) struct Ctx<'a, 'b> {
    pub(super) bundle: &'a Bundle<'b>,
    pub(super) base: &'a str,
    pub(super) units: Units,
    pub(super) limits: &'a Limits,
}

/// One link's geometries of one kind (`collision` or `visual`) as a mesh in the link
/// frame, with the files they use.
fn link_geometry(
    ctx: &Ctx<'_, '_>,
    link: &urdf_rs::Link,
    what: &str,
    warnings: &mut Vec<String>,
    provenance: &mut Provenance,
) -> Result<(RawMesh, Vec<String>), LoadError> {
    let geoms: Vec<(&urdf_rs::Pose, &urdf_rs::Geometry)> = if what == "collision" {
        link.collision
            .iter()
            .map(|c| (&c.origin, &c.geometry))
            .collect()
    } else {
        link.visual
            .iter()
            .map(|v| (&v.origin, &v.geometry))
            .collect()
    };
    let mut out = RawMesh::default();
    let mut files = Vec::new();
    for (i, (origin, geometry)) in geoms.into_iter().enumerate() {
        let at = format!("link {:?} {what} {}", link.name, i + 1);
        let (mut part, file) = geometry_mesh(ctx, geometry, warnings, provenance).map_err(|e| {
            let inner = e.location.clone();
            e.at(match inner {
                Some(l) => format!("{at}, {l}"),
                None => at.clone(),
            })
        })?;
        files.extend(file);
        let iso = isometry(origin).map_err(|e| e.at(at.clone()))?;
        for v in &mut part.vertices {
            let p = iso * Point3::new(v[0], v[1], v[2]);
            *v = [p.x, p.y, p.z];
        }
        out.append(&part);
        ctx.limits.check_triangles(out.triangles.len())?;
    }
    Ok((out, files))
}

/// The geometry a link contributes under `surface`, in the link frame, and its report.
pub(super) fn link_surface(
    ctx: &Ctx<'_, '_>,
    link: &urdf_rs::Link,
    surface: Surface,
    warnings: &mut Vec<String>,
    provenance: &mut Provenance,
) -> Result<(RawMesh, LinkReport), LoadError> {
    let has = |what: &str| {
        if what == "collision" {
            !link.collision.is_empty()
        } else {
            !link.visual.is_empty()
        }
    };
    let mut report = LinkReport {
        name: link.name.clone(),
        geometry: "none".into(),
        ..LinkReport::default()
    };
    let (first, other) = match surface {
        Surface::Visual => ("visual", "collision"),
        _ => ("collision", "visual"),
    };
    let (mesh, files, geometry, reason) = if !has(first) && !has(other) {
        report.reason = "the link has no usable geometry".into();
        return Ok((RawMesh::default(), report));
    } else if !has(first) {
        let (m, f) = link_geometry(ctx, link, other, warnings, provenance)?;
        warnings.push(format!(
            "link {:?} has no {first} geometry; its {other} geometry was used",
            link.name
        ));
        (m, f, other, format!("the link has no {first} geometry"))
    } else if surface != Surface::Auto || !has(other) {
        let (m, f) = link_geometry(ctx, link, first, warnings, provenance)?;
        let why = if surface == Surface::Auto {
            "the link has no visual geometry to compare with".to_string()
        } else {
            format!("surface={surface} was asked for")
        };
        (m, f, first, why)
    } else {
        // auto with both: the collision geometry unless it is a stand-in for the visual.
        let mut scratch = Provenance::default();
        let collision = link_geometry(ctx, link, "collision", warnings, &mut scratch);
        let visual = link_geometry(ctx, link, "visual", warnings, &mut scratch);
        match (collision, visual) {
            (Ok((c, cf)), Ok((v, _))) if c == v => {
                provenance.scene_meshes.extend(scene_of(&scratch, &cf));
                (
                    c,
                    cf,
                    "collision",
                    "the visual and collision geometry are the same".into(),
                )
            }
            (Ok((c, cf)), Ok((v, vf))) => match surface::visual_reason(&c, &v) {
                Some(why) => {
                    provenance.scene_meshes.extend(scene_of(&scratch, &vf));
                    (v, vf, "visual", why)
                }
                None => {
                    provenance.scene_meshes.extend(scene_of(&scratch, &cf));
                    (
                        c,
                        cf,
                        "collision",
                        "the collision geometry is not a decomposition or a coarse hull of the visual mesh"
                            .to_string(),
                    )
                }
            },
            (Ok((c, cf)), Err(e)) => {
                warnings.push(format!(
                    "link {:?}: the visual geometry could not be used ({e}); the collision geometry was",
                    link.name
                ));
                provenance.scene_meshes.extend(scene_of(&scratch, &cf));
                (
                    c,
                    cf,
                    "collision",
                    "the visual geometry could not be used".into(),
                )
            }
            (Err(e), Ok((v, vf))) => {
                warnings.push(format!(
                    "link {:?}: the collision geometry could not be used ({e}); the visual geometry was",
                    link.name
                ));
                provenance.scene_meshes.extend(scene_of(&scratch, &vf));
                (
                    v,
                    vf,
                    "visual",
                    "the collision geometry could not be used".into(),
                )
            }
            (Err(e), Err(_)) => return Err(e),
        }
    };
    if !mesh.triangles.is_empty()
        && let Ok(stats) = union::analyse(mesh.clone())
    {
        report.components = stats.components;
        report.closed_components = stats.closed_components;
    }
    report.geometry = geometry.into();
    report.reason = reason;
    report.files = files;
    Ok((mesh, report))
}

/// The scene mesh names recorded for `files` (kept for the geometry finally taken).
fn scene_of(scratch: &Provenance, files: &[String]) -> Vec<String> {
    scratch
        .scene_meshes
        .iter()
        .filter(|m| files.iter().any(|f| m.starts_with(&format!("{f}: "))))
        .cloned()
        .collect()
}

/// One `<geometry>` as a mesh in its own frame (metres), and the file it reads.
fn geometry_mesh(
    ctx: &Ctx<'_, '_>,
    g: &urdf_rs::Geometry,
    warnings: &mut Vec<String>,
    provenance: &mut Provenance,
) -> Result<(RawMesh, Option<String>), LoadError> {
    let positive = |what: &str, xs: &[f64]| {
        if xs.iter().all(|x| x.is_finite() && *x > 0.0) {
            Ok(())
        } else {
            Err(LoadError::new(
                LoadErrorKind::Syntax,
                format!("{what} {xs:?} must be positive and finite"),
            ))
        }
    };
    match g {
        urdf_rs::Geometry::Box { size } => {
            positive("box size", &size.0)?;
            Ok((shapes::cuboid(size.0), None))
        }
        urdf_rs::Geometry::Cylinder { radius, length } => {
            positive("cylinder radius and length", &[*radius, *length])?;
            Ok((shapes::cylinder(*radius, *length, SEGMENTS), None))
        }
        urdf_rs::Geometry::Capsule { radius, length } => {
            positive("capsule radius and length", &[*radius, *length])?;
            Ok((shapes::capsule(*radius, *length, SEGMENTS), None))
        }
        urdf_rs::Geometry::Sphere { radius } => {
            positive("sphere radius", &[*radius])?;
            Ok((shapes::octasphere(*radius, 12), None))
        }
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let path = ctx.bundle.resolve(filename, ctx.base)?;
            let bytes = ctx.bundle.get(&path).unwrap_or_default();
            let scale = scale.as_ref().map(|s| s.0).unwrap_or([1.0; 3]);
            if !scale.iter().all(|s| s.is_finite() && *s != 0.0) {
                return Err(LoadError::new(
                    LoadErrorKind::Syntax,
                    format!("mesh scale {scale:?} must be finite and non-zero"),
                ));
            }
            let format = MeshFormat::from_path(&path)?;
            let dir = bundle::parent(&path).to_string();
            let resolve = |uri: &str| ctx.bundle.read_beside(uri, &dir);
            let scene = format
                .parse_with(bytes, ctx.limits, &resolve)
                .map_err(|e| e.in_file(path.clone()))?;
            warnings.extend(scene.warnings.into_iter().map(|w| format!("{path}: {w}")));
            provenance
                .scene_meshes
                .extend(scene.components.iter().map(|c| format!("{path}: {c}")));
            // A file that declares its unit (COLLADA, glTF) is already in metres.
            let (mut raw, _) =
                crate::object::units::applied(scene.mesh, scene.declared_unit, ctx.units)
                    .map_err(|e| e.in_file(path.clone()))?;
            for v in &mut raw.vertices {
                for k in 0..3 {
                    v[k] *= scale[k];
                }
            }
            Ok((raw, Some(path)))
        }
    }
}
