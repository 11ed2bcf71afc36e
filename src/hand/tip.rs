//! The patch a rounded fingertip touches (docs/contact-models.md, "Fingertips"): a
//! sphere of the tip's radius `r`, resting on the surface at the contact and pressed in
//! by the compliance `δ`.
//!
//! The tip's footprint is the disc it would touch on a flat face, of radius
//! `√(r² − (r − δ)²)`. Over a grid of [`GRID`] x [`GRID`] cells across the footprint's
//! square, the mesh is drawn into a depth buffer along the contact's inward normal, the
//! same as a jaw pad's ([`super::patch`]). At distance `ρ` from the tip's axis the
//! sphere stands `r − √(r² − ρ²)` off its lowest point, so a cell is
//! - in the **patch** when the surface under it, plus that lift, lies within `δ` of the
//!   tip's first touch: on a sphere of radius `R` the patch's radius is about
//!   `√(2δ·rR/(r + R))`, on a flat face the whole footprint;
//! - **over the object** when there is surface under it at all within `r` of the touch;
//!   the **overlap** is the share of the footprint's cells that are: about 1 on a face
//!   or a smooth curve, about 0.5 astride a right-angled edge.

use super::description::HandDescription;
use super::patch::{GRID, Grid, Patch, each_covered, inscribed};
use super::sweep::PadFace;
use crate::force::Vec3;
use crate::object::SurfacePoint;
use parry3d_f64::shape::TriMesh;

/// The patch of a tip of radius `tip_radius` resting on `contact` of `mesh`, pressed
/// in by `compliance`; `None` when no cell of the footprint lies over the surface.
pub fn tip_patch(
    contact: &SurfacePoint,
    mesh: &TriMesh,
    tip_radius: f64,
    compliance: f64,
) -> Option<Patch> {
    let r = tip_radius;
    let delta = compliance.clamp(1e-6, r);
    let foot = (r * r - (r - delta) * (r - delta)).sqrt();
    // The face stands `delta` off the surface, so a surface rising towards the tip
    // within the footprint is still drawn.
    let standoff = delta;
    let n = contact.normal;
    let a = super::pose::perpendicular(&n, &Vec3::x());
    let face = PadFace {
        centre: contact.position + n * standoff,
        inward: -n,
        across: [a, n.cross(&a)],
        half: [foot, foot],
        thickness: 0.0,
    };
    let grid = Grid::new(&face);
    let far = standoff + r;
    let mut depth = [f64::INFINITY; GRID * GRID];
    for tri in grid.triangles(mesh, 0.0, far, None) {
        each_covered(&tri, face.half, [grid.du, grid.dv], GRID, &mut |i, j, d| {
            let slot = &mut depth[i * GRID + j];
            *slot = slot.min(d);
        });
    }
    let cell = |i: usize, j: usize| {
        [
            -foot + (i as f64 + 0.5) * grid.du,
            -foot + (j as f64 + 0.5) * grid.dv,
        ]
    };
    // The sphere's lift over its lowest point at each cell, once: infinite outside the
    // footprint.
    let mut lift = [f64::INFINITY; GRID * GRID];
    for i in 0..GRID {
        for j in 0..GRID {
            let [u, v] = cell(i, j);
            let rho2 = u * u + v * v;
            if rho2 <= foot * foot {
                lift[i * GRID + j] = r - (r * r - rho2).sqrt();
            }
        }
    }
    let on_foot = |i: usize, j: usize| lift[i * GRID + j].is_finite();
    let touch = (0..GRID * GRID)
        .map(|k| depth[k] + lift[k])
        .fold(f64::INFINITY, f64::min);
    if !touch.is_finite() {
        return None;
    }
    let in_patch = |i: usize, j: usize| {
        let k = i * GRID + j;
        lift[k].is_finite() && depth[k] + lift[k] <= touch + delta
    };
    let footprint = lift.iter().filter(|l| l.is_finite()).count();
    let over = (0..GRID * GRID)
        .filter(|&k| lift[k].is_finite() && depth[k] <= touch + r)
        .count();
    // As a pad's, with the footprint's circle as the rim.
    let (centre, count, radius) =
        inscribed(in_patch, on_foot, cell, grid.du.min(grid.dv) / 2.0, |c| {
            foot - (c[0] * c[0] + c[1] * c[1]).sqrt()
        })?;
    Some(Patch {
        area: count as f64 * grid.du * grid.dv,
        radius: radius.max(0.0),
        overlap: over as f64 / footprint.max(1) as f64,
        centre,
    })
}

/// The patches of `contacts` under the fingertips of `hand`, in contact order: none
/// (one `None` a contact) when its tips have no `tip_radius`; `Err((contact, overlap))`
/// for the first whose overlap is below `min_overlap`.
pub fn tip_patches(
    hand: &HandDescription,
    contacts: &[SurfacePoint],
    mesh: &TriMesh,
    compliance: f64,
    min_overlap: f64,
) -> Result<Vec<Option<Patch>>, (usize, f64)> {
    let Some(tip_radius) = hand.fingertips.as_ref().and_then(|t| t.tip_radius) else {
        return Ok(vec![None; contacts.len()]);
    };
    contacts
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let patch = tip_patch(c, mesh, tip_radius, compliance);
            let overlap = patch.map_or(0.0, |p| p.overlap);
            if overlap < min_overlap {
                Err((k, overlap))
            } else {
                Ok(patch)
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use parry3d_f64::shape::{Ball, Cuboid};

    fn point(position: [f64; 3], normal: [f64; 3]) -> SurfacePoint {
        SurfacePoint {
            position: Vec3::from(position),
            normal: Vec3::from(normal).normalize(),
            face: 0,
        }
    }

    /// The built-in box's shape: 100 x 60 x 40 mm about the origin.
    fn cuboid() -> TriMesh {
        let (v, i) = Cuboid::new([0.05, 0.03, 0.02].into()).to_trimesh();
        TriMesh::new(v, i).unwrap()
    }

    #[test]
    fn a_tip_on_a_flat_face_touches_its_whole_footprint() {
        let mesh = cuboid();
        let p = tip_patch(
            &point([0.0, 0.0, 0.02], [0.0, 0.0, 1.0]),
            &mesh,
            0.012,
            0.002,
        )
        .unwrap();
        let foot = (0.012f64 * 0.012 - 0.010 * 0.010).sqrt();
        assert!((p.overlap - 1.0).abs() < 1e-9, "{p:?}");
        assert!(
            (p.radius - foot).abs() < 0.05 * foot,
            "{} vs {foot}",
            p.radius
        );
        let disc = std::f64::consts::PI * foot * foot;
        assert!((p.area - disc).abs() < 0.05 * disc, "{} vs {disc}", p.area);
    }

    #[test]
    fn a_tip_astride_an_edge_has_half_its_footprint_over_the_object() {
        let mesh = cuboid();
        let on_edge = point([0.0, 0.03, 0.02], [0.0, 0.0, 1.0]);
        let p = tip_patch(&on_edge, &mesh, 0.012, 0.002).unwrap();
        assert!((p.overlap - 0.5).abs() < 0.06, "{p:?}");
        let on_face = point([0.0, 0.0, 0.02], [0.0, 0.0, 1.0]);
        let allegro = crate::hand::builtin::get("allegro").unwrap();
        let refused = tip_patches(&allegro, &[on_face, on_edge], &mesh, 0.002, 0.6);
        assert_eq!(refused.map(|_| ()).unwrap_err().0, 1);
    }

    #[test]
    fn a_tip_on_a_ball_touches_the_disc_hertz_geometry_gives() {
        // Two spheres of radii r and R pressed together by δ touch over a disc of
        // radius about √(2δ·rR/(r + R)).
        let big = 0.01;
        let (v, i) = Ball::new(big).to_trimesh(240, 120);
        let mesh = TriMesh::new(v, i).unwrap();
        let n = Vec3::new(0.3, -0.2, 0.9).normalize();
        let c = point((n * big).into(), n.into());
        let (r, delta) = (0.012, 0.002);
        let p = tip_patch(&c, &mesh, r, delta).unwrap();
        let expected = (2.0 * delta * r * big / (r + big)).sqrt();
        assert!(
            (p.radius - expected).abs() < 0.1 * expected,
            "{} vs {expected}",
            p.radius
        );
        assert!(p.overlap > 0.95, "{p:?}");
    }
}
