//! Mass and centre of mass of a URDF body from its links' `<inertial>`s, read
//! leniently: graspd uses the mass and the centre of mass, never the inertia
//! tensor, so a bad tensor is only a warning, and a zero mass (pybullet's mark
//! of a static body) means "no usable mass" rather than an error.

use crate::force::Vec3;
use crate::object::error::{LoadError, LoadErrorKind};
use nalgebra::{Isometry3, Matrix3, Point3};

/// Mass (kg), centre of mass (m, root frame) and the warnings reading them gave.
pub type MassProperties = (Option<f64>, Option<Vec3>, Vec<String>);

/// Total mass, centre of mass (root frame) and warnings, over links with a positive mass.
/// Refuses only a negative or non-finite mass and a non-finite inertial origin.
pub fn mass_properties(
    robot: &urdf_rs::Robot,
    poses: &[Isometry3<f64>],
    mass_given: bool,
) -> Result<MassProperties, LoadError> {
    let (mut total, mut moment) = (0.0, Vec3::zeros());
    let mut warnings = Vec::new();
    let mut zero = Vec::new();
    for (link, pose) in robot.links.iter().zip(poses) {
        let at = format!("link {:?} <inertial>", link.name);
        let m = link.inertial.mass.value;
        if !m.is_finite() || m < 0.0 {
            return Err(LoadError::new(
                LoadErrorKind::BadMass,
                format!("mass {m} kg is not a positive finite number"),
            )
            .at(at));
        }
        if m == 0.0 {
            // urdf-rs also gives 0 for a link without <inertial> (a massless frame).
            zero.push(link.name.clone());
            continue;
        }
        let i = &link.inertial.inertia;
        let inertia = Matrix3::new(
            i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
        );
        if !inertia.iter().all(|x| x.is_finite()) || inertia.cholesky().is_none() {
            warnings.push(format!(
                "{at}: the inertia (ixx {}, iyy {}, izz {}, ixy {}, ixz {}, iyz {}) is not \
                 positive definite; graspd does not use it, so the mass and centre of mass \
                 were kept",
                i.ixx, i.iyy, i.izz, i.ixy, i.ixz, i.iyz
            ));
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
        return Ok((Some(total), Some(moment / total), warnings));
    }
    if mass_given {
        warnings.push(format!(
            "the URDF's mass is 0 kg (link {}; pybullet's mark of a static body), so the \
             object has no usable mass: a search needs load.mass",
            zero.join(", ")
        ));
    }
    Ok((None, None, warnings))
}
