//! The tests' independent 6-D hull: Qhull (reentrant libqhull_r through the qhull crate),
//! the hull GraspIt! and Dex-Net compute their measures with. graspd's own hull
//! (src/quality/nearest/, joggled in doubt) is checked against it; graspd itself does not
//! link it, so its build needs no libclang.

use graspd::force::Real;
use graspd::quality::Wrench;
use graspd::quality::hull::INSIDE_TOL;
use nalgebra::Matrix6;

/// What the hull says about the origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HullFacts {
    /// Smallest `-offset` over the facets (outward unit normals, `n.x + offset <= 0` inside):
    /// the distance from the origin to the nearest facet plane when the origin is inside,
    /// negative when it is outside.
    pub min_distance: Real,
    /// The 6-D volume, when asked for.
    pub volume: Real,
    /// The largest wrench norm (the scale of [`INSIDE_TOL`]).
    pub scale: Real,
    /// Facets of the triangulated hull.
    pub facets: usize,
}

impl HullFacts {
    /// Strictly inside, with the tolerance.
    pub fn origin_inside(&self) -> bool {
        self.min_distance > INSIDE_TOL * self.scale
    }
}

/// Builds the hull with Qhull and reads the facet planes. For the volume, `Qt` triangulates
/// the output (every facet a simplex) and the volume sums the simplices from the centroid to
/// each facet; without it Qhull's merged facets are enough for the planes, and quicker. No
/// joggling (`QJ`, GraspIt!'s choice): it moves the answer by about 1e-9.
/// The caller has checked the affine rank; any Qhull error is answered as `Err`.
pub fn hull_facts(points: &[Wrench], want_volume: bool) -> Result<HullFacts, &'static str> {
    const FAILED: &str = "qhull could not build the hull";
    let mut coords: Vec<Real> = points.iter().flatten().copied().collect();
    let n = points.len() as Real;
    let mut centroid = [0.0; 6];
    let mut scale: Real = 0.0;
    for p in points {
        for i in 0..6 {
            centroid[i] += p[i] / n;
        }
        scale = scale.max(p.iter().map(|v| v * v).sum::<Real>().sqrt());
    }
    // Not capturing stderr: qhull-rs would open a temporary file per hull and panic if it
    // cannot; `Pp` keeps precision warnings off stderr (errors still print there, rarely, as
    // the rank is checked first).
    let builder = qhull::Qh::builder()
        .capture_stderr(false)
        .qhull_args(if want_volume {
            &["Pp", "Qt"][..]
        } else {
            &["Pp"][..]
        })
        .map_err(|_| FAILED)?;
    let qh = builder.build(6, &mut coords).map_err(|_| FAILED)?;
    let mut min_distance = Real::INFINITY;
    let mut volume = 0.0;
    let mut facets = 0;
    for f in qh.facets() {
        let normal = f.normal().ok_or(FAILED)?;
        if normal.len() != 6 || !normal.iter().all(|v| v.is_finite()) {
            return Err(FAILED);
        }
        min_distance = min_distance.min(-f.offset());
        facets += 1;
        if want_volume {
            let verts = f.vertices().ok_or(FAILED)?;
            let mut m = Matrix6::<Real>::zeros();
            let mut count = 0;
            for v in verts.iter() {
                let p = v.point().ok_or(FAILED)?;
                if count < 6 {
                    for c in 0..6 {
                        m[(count, c)] = p[c] - centroid[c];
                    }
                }
                count += 1;
            }
            if count != 6 {
                return Err(FAILED);
            }
            volume += m.determinant().abs() / 720.0;
        }
    }
    if facets == 0 || !min_distance.is_finite() {
        return Err(FAILED);
    }
    Ok(HullFacts {
        min_distance,
        volume,
        scale,
        facets,
    })
}
