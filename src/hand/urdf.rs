//! A hand from its URDF: the TCP offset and the fingertip workspaces read from the
//! kinematic tree. Pure: the URDF comes as text, nothing is read from disk.
//!
//! - **TCP offset** ([`UrdfDerived::tcp_in_base`]): the pose of `tcp_link`'s frame in
//!   `base_link`'s frame at zero joint values, composing each joint's `<origin>`
//!   (`xyz`, then fixed-axis roll-pitch-yaw: rotation `Rz(yaw) * Ry(pitch) * Rx(roll)`)
//!   and its motion (a rotation about, or a translation along, its `<axis>`).
//! - **Fingertip workspaces** ([`UrdfDerived::workspaces`]): for each fingertip link,
//!   the joints between the palm (`tcp_link`, whose frame is the palm frame) and the
//!   fingertip are set to every point of a grid over their limits (up to
//!   [`GRID_PER_JOINT`] values each, zero included when within the limits, at most
//!   [`MAX_SAMPLES`] configurations in all), and the axis-aligned box of the fingertip
//!   link's origin in the palm frame, padded by [`PAD`] on every side, is its
//!   [`Workspace::Box`]. A grid underestimates the arc between its points; the padding
//!   covers that for fingers of ordinary size. Mimic joints follow their master
//!   (`multiplier * q + offset`).
//!
//! Errors name the field of the description's `urdf` block they are about
//! ([`UrdfField`]); `wire::hand` turns them into JSON pointers.

use super::description::{HandUrdf, Workspace};
pub use super::kinematics::MAX_CHAIN;
use super::kinematics::{Chain, Motion, Tree};
use super::pose::Pose;
use super::urdf_error::err;
pub use super::urdf_error::{UrdfError, UrdfField};
use std::collections::HashMap;

/// Grid values per moving joint when sampling a fingertip's reach.
pub const GRID_PER_JOINT: usize = 5;
/// Most joint configurations sampled per fingertip (fewer grid values per joint when
/// a finger has many joints).
pub const MAX_SAMPLES: usize = 4096;
/// Padding of a derived workspace box on every side (m).
pub const PAD: f64 = 0.005;
/// Most independent moving joints per fingertip: 2 grid values and zero each,
/// `3^7 = 2187 <= MAX_SAMPLES < 3^8`.
pub const MAX_FREE_JOINTS: usize = 7;

/// What a URDF gives a hand description.
#[derive(Clone, Debug, PartialEq)]
pub struct UrdfDerived {
    /// `T_base_tcp`: the TCP frame in `base_link`'s frame at zero joint values.
    pub tcp_in_base: Pose,
    /// One box per entry of `fingertip_links`, in the palm (TCP) frame.
    pub workspaces: Vec<Workspace>,
}

/// Reads the TCP offset and the fingertip workspaces from `block`'s URDF.
pub fn derive(block: &HandUrdf) -> Result<UrdfDerived, UrdfError> {
    let robot = urdf_rs::read_from_string(&block.xml)
        .map_err(|e| err(UrdfField::Xml, format!("the URDF does not parse: {e}")))?;
    let tree = Tree::new(&robot)?;
    let base = tree.link(&block.base_link, UrdfField::BaseLink)?;
    let tcp = tree.link(&block.tcp_link, UrdfField::TcpLink)?;
    let tcp_chain = tree.between(base, tcp, UrdfField::TcpLink)?;
    let tcp_in_base = tree.relative(&tcp_chain, &HashMap::new());
    let mut workspaces = Vec::with_capacity(block.fingertip_links.len());
    for (i, name) in block.fingertip_links.iter().enumerate() {
        let field = UrdfField::FingertipLink(i);
        let tip = tree.link(name, field)?;
        if tip == tcp {
            return Err(err(
                field,
                format!("link {name:?} is the tcp_link itself; name the fingertip's link"),
            ));
        }
        workspaces.push(reach(&tree, &tree.between(tcp, tip, field)?, field)?);
    }
    Ok(UrdfDerived {
        tcp_in_base: Pose { iso: tcp_in_base },
        workspaces,
    })
}

/// The padded box of the chain's end over a grid of its joints' values.
fn reach(tree: &Tree, chain: &Chain, field: UrdfField) -> Result<Workspace, UrdfError> {
    let mut free: Vec<usize> = Vec::new();
    for &j in chain.to_from.iter().chain(&chain.to_to) {
        if tree.motion(j, field)? == Motion::Fixed {
            continue;
        }
        let independent = tree.masters[j].map_or(j, |(m, ..)| m);
        if !free.contains(&independent) {
            free.push(independent);
        }
    }
    if free.len() > MAX_FREE_JOINTS {
        return Err(err(
            field,
            format!(
                "{} independent joints move this fingertip; at most {MAX_FREE_JOINTS} can \
                 be sampled (give this finger's workspace instead)",
                free.len()
            ),
        ));
    }
    // Grid values per joint, one more for zero: (per + 1)^n configurations.
    let per = (2..=GRID_PER_JOINT)
        .rev()
        .find(|k| (k + 1).pow(free.len() as u32) <= MAX_SAMPLES)
        .unwrap_or(2);
    let grids = free
        .iter()
        .map(|&j| grid(tree, j, per, field))
        .collect::<Result<Vec<_>, _>>()?;
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    let mut digits = vec![0usize; grids.len()];
    loop {
        let q: HashMap<usize, f64> = free
            .iter()
            .zip(&grids)
            .zip(&digits)
            .map(|((&j, g), &d)| (j, g[d]))
            .collect();
        let p = tree.relative(chain, &q).translation.vector;
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
        // Next grid point (mixed-radix counter); done when it wraps around.
        let Some(i) = (0..digits.len()).find(|&i| digits[i] + 1 < grids[i].len()) else {
            break;
        };
        digits[i] += 1;
        digits[..i].fill(0);
    }
    if !lo.iter().chain(&hi).all(|v| v.is_finite()) {
        return Err(err(
            field,
            "the joint values give a non-finite fingertip position (check the mimic \
             multipliers and offsets)",
        ));
    }
    Ok(Workspace::Box {
        min: lo.map(|v| v - PAD),
        max: hi.map(|v| v + PAD),
    })
}

/// `per` evenly spaced values over joint `j`'s limits, plus 0 when within them.
fn grid(tree: &Tree, j: usize, per: usize, field: UrdfField) -> Result<Vec<f64>, UrdfError> {
    let (lo, hi) = tree.limits(j, field)?;
    let mut values: Vec<f64> = (0..per)
        .map(|i| lo + (hi - lo) * i as f64 / (per - 1) as f64)
        .collect();
    if lo <= 0.0 && 0.0 <= hi {
        values.push(0.0);
    }
    values.sort_by(f64::total_cmp);
    values.dedup();
    Ok(values)
}
