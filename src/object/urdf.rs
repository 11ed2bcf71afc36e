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
use super::formats::check_triangle_limit;
use super::load;
use super::mesh::RawMesh;
use super::prepared::PreparedObject;
use super::report::Provenance;
use super::surface::Surface;
use super::units::Units;
use super::{urdf_links, urdf_mass, urdf_xml};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion};
use std::collections::{BTreeMap, VecDeque};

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

    let ctx = urdf_links::Ctx {
        bundle,
        base: bundle::parent(path),
        units: opts.units,
        limits: opts.limits,
    };
    let mut all = RawMesh::default();
    let mut provenance = Provenance {
        surface: opts.surface.as_str().to_string(),
        overlaps: opts.limits.overlaps,
        ..Provenance::default()
    };
    for (link, pose) in robot.links.iter().zip(&poses) {
        let (mut part, report) =
            urdf_links::link_surface(&ctx, link, opts.surface, &mut warnings, &mut provenance)?;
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
pub(super) fn isometry(p: &urdf_rs::Pose) -> Result<Isometry3<f64>, LoadError> {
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
