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

use super::Limits;
use super::bundle::{self, Bundle};
use super::error::{LoadError, LoadErrorKind};
use super::formats::{MeshFormat, check_triangle_limit};
use super::load;
use super::mesh::RawMesh;
use super::prepared::PreparedObject;
use super::report::{LinkReport, Provenance};
use super::shapes;
use super::surface::{self, Surface};
use super::union;
use super::units::Units;
use super::{urdf_mass, urdf_xml};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion};
use std::collections::{BTreeMap, VecDeque};

/// Segments around primitives meshed on load.
const SEGMENTS: usize = 48;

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
    let (clean, mut warnings) = urdf_xml::sanitize(text)?;
    let robot = urdf_rs::read_from_string(&clean)
        .map_err(|e| LoadError::new(LoadErrorKind::Xml, format!("URDF parser: {e}")))?;
    if robot.links.is_empty() {
        return Err(LoadError::new(
            LoadErrorKind::NoLinks,
            "the <robot> has no <link> elements",
        ));
    }
    let poses = link_poses(&robot)?;
    let (mass, com, mass_warnings) =
        urdf_mass::mass_properties(&robot, &poses, clean.contains("<mass"))?;
    warnings.extend(mass_warnings);

    let ctx = Ctx {
        bundle,
        base: bundle::parent(path),
        units: opts.units,
        limits: opts.limits,
    };
    let mut all = RawMesh::default();
    let mut provenance = Provenance {
        surface: opts.surface.as_str().to_string(),
        ..Provenance::default()
    };
    for (link, pose) in robot.links.iter().zip(&poses) {
        let (mut part, report) =
            link_surface(&ctx, link, opts.surface, &mut warnings, &mut provenance)?;
        for v in &mut part.vertices {
            let p = pose * Point3::new(v[0], v[1], v[2]);
            *v = [p.x, p.y, p.z];
        }
        all.append(&part);
        check_triangle_limit(all.triangles.len(), opts.limits)?;
        provenance.links.push(report);
    }
    if all.triangles.is_empty() {
        return Err(LoadError::new(
            LoadErrorKind::NoGeometry,
            "no link has a usable collision or visual geometry",
        ));
    }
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

/// What every geometry of a URDF needs to be meshed.
struct Ctx<'a, 'b> {
    bundle: &'a Bundle<'b>,
    base: &'a str,
    units: Units,
    limits: &'a Limits,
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
        check_triangle_limit(out.triangles.len(), ctx.limits)?;
    }
    Ok((out, files))
}

/// The geometry a link contributes under `surface`, in the link frame, and its report.
fn link_surface(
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

/// The pose of every link in the root link's frame; refuses moving joints and loose links.
fn link_poses(robot: &urdf_rs::Robot) -> Result<Vec<Isometry3<f64>>, LoadError> {
    let index: BTreeMap<&str, usize> = robot
        .links
        .iter()
        .enumerate()
        .map(|(i, l)| (l.name.as_str(), i))
        .collect();
    let mut parent: Vec<Option<(usize, &urdf_rs::Joint)>> = vec![None; robot.links.len()];
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
    for j in &robot.joints {
        let at = format!("joint {:?}", j.name);
        if j.joint_type != urdf_rs::JointType::Fixed {
            return Err(LoadError::new(
                LoadErrorKind::MovingJoint,
                format!("joint is {:?}; graspd grasps one rigid body, so only fixed joints are accepted", j.joint_type)
                    .to_lowercase(),
            )
            .at(at));
        }
        let find = |l: &str| {
            index.get(l).copied().ok_or_else(|| {
                LoadError::new(
                    LoadErrorKind::Disconnected,
                    format!("refers to link {l:?}, which does not exist"),
                )
                .at(at.clone())
            })
        };
        let (p, c) = (find(&j.parent.link)?, find(&j.child.link)?);
        if parent[c].is_some() || p == c {
            return Err(LoadError::new(
                LoadErrorKind::Disconnected,
                format!("link {:?} has more than one parent", j.child.link),
            )
            .at(at));
        }
        parent[c] = Some((p, j));
        children[p].push(c);
    }
    let roots: Vec<usize> = (0..robot.links.len())
        .filter(|&i| parent[i].is_none())
        .collect();
    let [root] = roots[..] else {
        let names: Vec<&str> = roots
            .iter()
            .map(|&i| robot.links[i].name.as_str())
            .collect();
        return Err(LoadError::new(
            LoadErrorKind::Disconnected,
            if names.is_empty() {
                "the joints form a cycle: no root link".to_string()
            } else {
                format!("links {} are not joined to one another", names.join(", "))
            },
        ));
    };
    let mut pose: Vec<Option<Isometry3<f64>>> = vec![None; robot.links.len()];
    pose[root] = Some(Isometry3::identity());
    let mut queue = VecDeque::from([root]);
    while let Some(l) = queue.pop_front() {
        for &c in &children[l] {
            let (_, j) = parent[c].expect("child has a parent");
            let local = isometry(&j.origin).map_err(|e| e.at(format!("joint {:?}", j.name)))?;
            pose[c] = Some(pose[l].unwrap_or_else(Isometry3::identity) * local);
            queue.push_back(c);
        }
    }
    pose.into_iter()
        .enumerate()
        .map(|(i, p)| {
            p.ok_or_else(|| {
                LoadError::new(
                    LoadErrorKind::Disconnected,
                    "link is not reachable from the root link",
                )
                .at(format!("link {:?}", robot.links[i].name))
            })
        })
        .collect()
}

/// URDF `origin` (xyz, fixed-axis roll-pitch-yaw) as an isometry.
fn isometry(p: &urdf_rs::Pose) -> Result<Isometry3<f64>, LoadError> {
    let (xyz, rpy) = (p.xyz.0, p.rpy.0);
    if !xyz.iter().chain(rpy.iter()).all(|x| x.is_finite()) {
        return Err(LoadError::new(
            LoadErrorKind::NonFinite,
            format!("origin xyz {xyz:?} rpy {rpy:?} is not finite"),
        ));
    }
    Ok(Isometry3::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    ))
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
            // COLLADA and glTF carry their own units (already metres); `units` is for the rest.
            let raw = if format.has_units() {
                scene.mesh
            } else {
                load::scale(scene.mesh, ctx.units)
            };
            let mut raw = raw;
            for v in &mut raw.vertices {
                for k in 0..3 {
                    v[k] *= scale[k];
                }
            }
            Ok((raw, Some(path)))
        }
    }
}
