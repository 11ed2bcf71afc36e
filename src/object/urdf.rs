//! URDF bundles through `urdf-rs`: links joined by fixed joints become one
//! rigid body in the root link's frame. Each link contributes its collision
//! geometry (else its visual geometry) with origin and scale; mesh files are
//! found only inside the bundle; box, cylinder, sphere and capsule primitives
//! are meshed. `<inertial>` gives mass and centre of mass.
//!
//! Units: a URDF is in metres by definition; `units` applies to the
//! coordinates inside the referenced mesh files (before the URDF `scale`).

use super::Limits;
use super::bundle::{self, Bundle};
use super::error::{LoadError, LoadErrorKind};
use super::formats::{MeshFormat, check_triangle_limit};
use super::load;
use super::mesh::RawMesh;
use super::prepared::PreparedObject;
use super::shapes;
use super::units::Units;
use crate::force::Vec3;
use nalgebra::{Isometry3, Matrix3, Point3, Translation3, UnitQuaternion};
use std::collections::{BTreeMap, VecDeque};

/// Segments around primitives meshed on load.
const SEGMENTS: usize = 48;

/// Loads the URDF at `urdf_path` in `files` (or the bundle's only `.urdf`).
pub fn load_urdf_bundle(
    files: &BTreeMap<String, Vec<u8>>,
    urdf_path: Option<&str>,
    units: Units,
    limits: &Limits,
    name: &str,
) -> Result<PreparedObject, LoadError> {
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
    load_robot(&bundle, &path, bytes, units, limits, name).map_err(|e| e.in_file(path.clone()))
}

fn load_robot(
    bundle: &Bundle,
    path: &str,
    bytes: &[u8],
    units: Units,
    limits: &Limits,
    name: &str,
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
    let robot = urdf_rs::read_from_string(text)
        .map_err(|e| LoadError::new(LoadErrorKind::Xml, format!("URDF parser: {e}")))?;
    if robot.links.is_empty() {
        return Err(LoadError::new(
            LoadErrorKind::NoLinks,
            "the <robot> has no <link> elements",
        ));
    }
    let poses = link_poses(&robot)?;
    let mut warnings = Vec::new();
    let (mass, com) = mass_properties(&robot, &poses, text.contains("<mass"))?;

    let base = bundle::parent(path);
    let mut all = RawMesh::default();
    for (link, pose) in robot.links.iter().zip(&poses) {
        let geoms: Vec<(&urdf_rs::Pose, &urdf_rs::Geometry, &str, usize)> =
            if !link.collision.is_empty() {
                link.collision
                    .iter()
                    .enumerate()
                    .map(|(i, c)| (&c.origin, &c.geometry, "collision", i))
                    .collect()
            } else {
                if !link.visual.is_empty() {
                    warnings.push(format!(
                        "link {:?} has no collision geometry; its visual geometry was used",
                        link.name
                    ));
                }
                link.visual
                    .iter()
                    .enumerate()
                    .map(|(i, v)| (&v.origin, &v.geometry, "visual", i))
                    .collect()
            };
        for (origin, geometry, what, i) in geoms {
            let at = format!("link {:?} {what} {}", link.name, i + 1);
            let mut part = geometry_mesh(bundle, base, geometry, units, limits, &mut warnings)
                .map_err(|e| {
                    let inner = e.location.clone();
                    e.at(match inner {
                        Some(l) => format!("{at}, {l}"),
                        None => at.clone(),
                    })
                })?;
            let iso = pose * isometry(origin).map_err(|e| e.at(at.clone()))?;
            for v in &mut part.vertices {
                let p = iso * Point3::new(v[0], v[1], v[2]);
                *v = [p.x, p.y, p.z];
            }
            all.append(&part);
            check_triangle_limit(all.triangles.len(), limits)?;
        }
    }
    if all.triangles.is_empty() {
        return Err(LoadError::new(
            LoadErrorKind::NoGeometry,
            "no link has collision or visual geometry",
        ));
    }
    load::prepare(all, units, warnings, name, mass, com)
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

/// Total mass and centre of mass (root frame) over links with inertial data.
fn mass_properties(
    robot: &urdf_rs::Robot,
    poses: &[Isometry3<f64>],
    mass_given: bool,
) -> Result<(Option<f64>, Option<Vec3>), LoadError> {
    let (mut total, mut moment) = (0.0, Vec3::zeros());
    let mut first_zero = None;
    for (link, pose) in robot.links.iter().zip(poses) {
        let at = format!("link {:?} <inertial>", link.name);
        let m = link.inertial.mass.value;
        let i = &link.inertial.inertia;
        let inertia = Matrix3::new(
            i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
        );
        if !m.is_finite() || m < 0.0 {
            return Err(LoadError::new(
                LoadErrorKind::BadMass,
                format!("mass {m} kg is not a positive finite number"),
            )
            .at(at));
        }
        if m == 0.0 {
            // urdf-rs gives 0 for a link without <inertial>: a massless (dummy) link.
            if inertia.iter().any(|x| *x != 0.0) {
                return Err(LoadError::new(
                    LoadErrorKind::BadMass,
                    "mass is 0 kg but the inertia is not",
                )
                .at(at));
            }
            first_zero.get_or_insert(at);
            continue;
        }
        if !inertia.iter().all(|x| x.is_finite()) || inertia.cholesky().is_none() {
            let eig = if inertia.iter().all(|x| x.is_finite()) {
                let mut e: Vec<f64> = inertia.symmetric_eigenvalues().iter().copied().collect();
                e.sort_by(f64::total_cmp);
                format!(
                    "; principal moments {:.3e}, {:.3e}, {:.3e}",
                    e[0], e[1], e[2]
                )
            } else {
                String::new()
            };
            return Err(LoadError::new(
                LoadErrorKind::BadInertia,
                format!(
                    "inertia (ixx {}, iyy {}, izz {}, ixy {}, ixz {}, iyz {}) is not positive definite{eig}",
                    i.ixx, i.iyy, i.izz, i.ixy, i.ixz, i.iyz
                ),
            )
            .at(at));
        }
        let o = link.inertial.origin.xyz.0;
        if !o.iter().all(|x| x.is_finite()) {
            return Err(LoadError::new(
                LoadErrorKind::BadCom,
                format!("inertial origin {o:?} is not finite"),
            )
            .at(at));
        }
        let c = pose * Point3::new(o[0], o[1], o[2]);
        total += m;
        moment += c.coords * m;
    }
    if total > 0.0 {
        Ok((Some(total), Some(moment / total)))
    } else if mass_given {
        Err(LoadError::new(
            LoadErrorKind::BadMass,
            "the URDF gives a mass, but it is 0 kg",
        )
        .at(first_zero.unwrap_or_else(|| "<inertial>".into())))
    } else {
        Ok((None, None))
    }
}

/// One `<geometry>` as a mesh in the link frame (metres).
fn geometry_mesh(
    bundle: &Bundle,
    base: &str,
    g: &urdf_rs::Geometry,
    units: Units,
    limits: &Limits,
    warnings: &mut Vec<String>,
) -> Result<RawMesh, LoadError> {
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
            Ok(shapes::cuboid(size.0))
        }
        urdf_rs::Geometry::Cylinder { radius, length } => {
            positive("cylinder radius and length", &[*radius, *length])?;
            Ok(shapes::cylinder(*radius, *length, SEGMENTS))
        }
        urdf_rs::Geometry::Capsule { radius, length } => {
            positive("capsule radius and length", &[*radius, *length])?;
            Ok(shapes::capsule(*radius, *length, SEGMENTS))
        }
        urdf_rs::Geometry::Sphere { radius } => {
            positive("sphere radius", &[*radius])?;
            Ok(shapes::octasphere(*radius, 12))
        }
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let path = bundle.resolve(filename, base)?;
            let bytes = bundle.get(&path).unwrap_or_default();
            let scale = scale.as_ref().map(|s| s.0).unwrap_or([1.0; 3]);
            if !scale.iter().all(|s| s.is_finite() && *s != 0.0) {
                return Err(LoadError::new(
                    LoadErrorKind::Syntax,
                    format!("mesh scale {scale:?} must be finite and non-zero"),
                ));
            }
            let format = MeshFormat::from_path(&path)?;
            let (raw, file_warnings) = format
                .parse(bytes, limits)
                .map_err(|e| e.in_file(path.clone()))?;
            warnings.extend(file_warnings.into_iter().map(|w| format!("{path}: {w}")));
            raw.check().map_err(|e| e.in_file(path.clone()))?;
            let mut raw = load::scale(raw, units);
            for v in &mut raw.vertices {
                for k in 0..3 {
                    v[k] *= scale[k];
                }
            }
            Ok(raw)
        }
    }
}
