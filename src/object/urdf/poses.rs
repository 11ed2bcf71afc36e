//! Where a URDF's links are: each joint's `origin`, composed from the root link.

use crate::object::error::{LoadError, LoadErrorKind};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use std::collections::{BTreeMap, VecDeque};

/// The pose of every link in the root link's frame; refuses moving joints and loose links.
pub fn link_poses(robot: &urdf_rs::Robot) -> Result<Vec<Isometry3<f64>>, LoadError> {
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
pub fn isometry(p: &urdf_rs::Pose) -> Result<Isometry3<f64>, LoadError> {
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
