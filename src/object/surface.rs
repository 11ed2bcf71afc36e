//! Which geometry of a URDF link is the object's true surface. A link's
//! collision geometry is often a stand-in: a convex decomposition (VHACD:
//! several overlapping convex pieces) or one coarse hull. Contacts on it can
//! sit centimetres inside the real object, so `auto` takes the visual mesh then.

use super::mesh::{RawMesh, cross, dot, sub};
use super::union;
use parry3d_f64::math::Vector as DVec3;
use std::fmt;
use std::str::FromStr;

/// The `surface` upload parameter.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum Surface {
    /// The visual mesh when the collision geometry is a decomposition or a coarse
    /// hull of it; otherwise the collision geometry.
    #[default]
    Auto,
    /// The visual geometry of every link (its collision geometry when it has none).
    Visual,
    /// The collision geometry of every link (its visual geometry when it has none).
    Collision,
}

/// Every accepted value, for messages.
pub const ACCEPTED: &str = "auto, visual, collision";

/// A convex collision hull counts as "of the visual mesh" when every visual vertex is
/// within this fraction of the hull's size outside it.
const HULL_SLACK: f64 = 0.02;
/// A closed piece is convex when its volume is at least this fraction of its hull's.
const CONVEX_FILL: f64 = 0.99;

impl Surface {
    /// The name as written in requests.
    pub fn as_str(self) -> &'static str {
        match self {
            Surface::Auto => "auto",
            Surface::Visual => "visual",
            Surface::Collision => "collision",
        }
    }
}

impl fmt::Display for Surface {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Surface {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim().to_ascii_lowercase().as_str() {
            "auto" => Ok(Surface::Auto),
            "visual" => Ok(Surface::Visual),
            "collision" => Ok(Surface::Collision),
            _ => Err(format!("surface {s:?} is not one of {ACCEPTED}")),
        }
    }
}

/// Why `auto` takes the visual mesh over the collision geometry (both in the link
/// frame, metres), or `None` to keep the collision geometry.
pub fn visual_reason(collision: &RawMesh, visual: &RawMesh) -> Option<String> {
    let stats = union::analyse(collision.clone()).ok()?;
    if stats.closed_components >= 2 && stats.interior_faces_dropped > 0 {
        return Some(format!(
            "the collision geometry is a decomposition: {} closed pieces that overlap or touch",
            stats.closed_components
        ));
    }
    if stats.components == 1
        && stats.closed_components == 1
        && visual.triangles.len() > collision.triangles.len()
        && is_convex(collision)
        && inside_hull(visual, collision)
    {
        return Some(
            "the collision geometry is a convex hull, coarser than the visual mesh it encloses"
                .into(),
        );
    }
    None
}

/// A plane `n . x = d` with a unit outward normal.
type Plane = ([f64; 3], f64);

/// Hull faces of the points of `m` (parry's 3-D hull) and the hull's volume.
fn hull_planes(m: &RawMesh) -> Option<(Vec<Plane>, f64)> {
    let pts: Vec<DVec3> = m
        .vertices
        .iter()
        .map(|v| DVec3::new(v[0], v[1], v[2]))
        .collect();
    if pts.len() < 4 {
        return None;
    }
    let (hv, hi) = parry3d_f64::transformation::convex_hull(&pts);
    let hv: Vec<[f64; 3]> = hv.iter().map(|p| [p.x, p.y, p.z]).collect();
    let mut vol6 = 0.0;
    let mut planes: Vec<Plane> = hi
        .iter()
        .filter_map(|t| {
            let [a, b, c] = t.map(|i| hv[i as usize]);
            vol6 += dot(a, cross(b, c));
            let n = cross(sub(b, a), sub(c, a));
            let len = dot(n, n).sqrt();
            (len > 0.0).then(|| {
                let n = n.map(|x| x / len);
                (n, dot(n, a))
            })
        })
        .collect();
    if vol6 < 0.0 {
        // Inward-wound hull: turn the planes to face out.
        for (n, d) in &mut planes {
            *n = n.map(|x| -x);
            *d = -*d;
        }
    }
    Some((planes, vol6.abs() / 6.0))
}

fn is_convex(m: &RawMesh) -> bool {
    let Some((_, hull_volume)) = hull_planes(m) else {
        return false;
    };
    let vol6: f64 = m
        .triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| m.vertices[i as usize]);
            dot(a, cross(b, c))
        })
        .sum();
    hull_volume > 0.0 && vol6.abs() / 6.0 >= CONVEX_FILL * hull_volume
}

fn inside_hull(inner: &RawMesh, hull: &RawMesh) -> bool {
    let Some((planes, _)) = hull_planes(hull) else {
        return false;
    };
    let slack = HULL_SLACK * hull.extent();
    inner
        .vertices
        .iter()
        .all(|v| planes.iter().all(|(n, d)| dot(*n, *v) - d <= slack))
}
