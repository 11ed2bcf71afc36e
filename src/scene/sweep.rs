//! The held object's convex hull moved along a straight retreat, against points: a
//! point meets the swept hull when some instant of the motion puts it inside. The hull
//! is its face planes, so the test is one interval of the motion's parameter narrowed
//! face by face (exact, no iteration), after a bounding-capsule reject.

use crate::force::Vec3;
use parry3d_f64::shape::ConvexPolyhedron;
use std::cell::Cell;

/// A convex hull as planes, with a bounding ball for the quick reject.
#[derive(Clone, Debug)]
pub struct SweptHull {
    /// Outward unit normal and offset of each face: inside is `n·x <= d`.
    planes: Vec<(Vec3, f64)>,
    /// The 26 planes of the hull's bounding 26-DOP (axes, face and body diagonals):
    /// it holds the hull, so a point that misses its sweep misses the hull's, and it
    /// has 26 planes where a scan's hull has hundreds.
    dop: Vec<(Vec3, f64)>,
    /// The hull's vertices, for its extent along a motion.
    points: Vec<Vec3>,
    centre: Vec3,
    radius: f64,
}

impl SweptHull {
    /// The planes of parry's hull.
    pub fn new(hull: &ConvexPolyhedron) -> SweptHull {
        let v = |p: &parry3d_f64::math::Vector| Vec3::new(p.x, p.y, p.z);
        let points = hull.points();
        let adjacent = hull.vertices_adj_to_face();
        let planes = hull
            .faces()
            .iter()
            .map(|f| {
                let n = v(&f.normal);
                let on = v(&points[adjacent[f.first_vertex_or_edge as usize] as usize]);
                (n, n.dot(&on))
            })
            .collect();
        let mut dop = Vec::with_capacity(26);
        for (a, b, c) in [
            (1, 0, 0),
            (0, 1, 0),
            (0, 0, 1),
            (1, 1, 0),
            (1, -1, 0),
            (1, 0, 1),
            (1, 0, -1),
            (0, 1, 1),
            (0, 1, -1),
            (1, 1, 1),
            (1, 1, -1),
            (1, -1, 1),
            (1, -1, -1),
        ] {
            let d = Vec3::new(a as f64, b as f64, c as f64).normalize();
            let (lo, hi) = points
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                    let s = v(p).dot(&d);
                    (lo.min(s), hi.max(s))
                });
            dop.push((d, hi));
            dop.push((-d, -lo));
        }
        let centre = points.iter().map(v).sum::<Vec3>() / points.len().max(1) as f64;
        let radius = points
            .iter()
            .map(|p| (v(p) - centre).norm())
            .fold(0.0, f64::max);
        SweptHull {
            planes,
            dop,
            points: points.iter().map(v).collect(),
            centre,
            radius,
        }
    }

    /// Whether point `q` comes within `grow` of the hull moved by `t · motion` for some
    /// `t` in (0, 1], while it is farther than `grow` at the start (a point the hull
    /// holds at the start is the object's own surroundings: not in the way).
    #[cfg(test)]
    pub fn meets(&self, q: &Vec3, motion: &Vec3, grow: f64) -> bool {
        self.along(motion, grow).meets(q)
    }

    /// Whether `q` lies within `grow` of the hull where it stands (every face plane
    /// moved out by `grow`: the hull grown, a little more at its edges).
    pub fn holds(&self, q: &Vec3, grow: f64) -> bool {
        self.dop
            .iter()
            .chain(&self.planes)
            .all(|(n, d)| n.dot(q) <= d + grow)
    }

    /// The sweep along `motion`, with what every point's test shares computed once.
    pub fn along<'a>(&'a self, motion: &'a Vec3, grow: f64) -> Sweep<'a> {
        let length = motion.norm();
        let axis = if length > 0.0 {
            motion / length
        } else {
            Vec3::zeros()
        };
        // The hull's extent along the motion: a point behind its start or past its
        // end is never met (the test most points of a floor under a lift fail).
        let (lo, hi) = self.extent(&axis);
        // Across the motion the swept hull's shadow is the hull's own: two slabs that
        // hold it, on axes perpendicular to the motion.
        let least = (0..3)
            .min_by(|&a, &b| axis[a].abs().total_cmp(&axis[b].abs()))
            .unwrap_or(0);
        let side = axis.cross(&Vec3::ith(least, 1.0));
        let side = if side.norm() > 0.0 {
            side.normalize()
        } else {
            Vec3::x()
        };
        let other = axis.cross(&side);
        let slab = |d: Vec3| {
            let (a, b) = self.extent(&d);
            (d, a - grow, b + grow)
        };
        Sweep {
            hull: self,
            motion,
            grow,
            axis,
            from: lo - grow,
            to: hi + length + grow,
            slabs: [slab(side), slab(other)],
            dop_pair: Cell::new((0, 0)),
            hull_pair: Cell::new((0, 0)),
        }
    }

    fn extent(&self, axis: &Vec3) -> (f64, f64) {
        self.points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                let s = p.dot(axis);
                (lo.min(s), hi.max(s))
            })
    }
}

/// A hull's sweep along one motion ([`SweptHull::along`]).
pub struct Sweep<'a> {
    hull: &'a SweptHull,
    motion: &'a Vec3,
    grow: f64,
    axis: Vec3,
    from: f64,
    to: f64,
    /// Directions across the motion and the swept hull's extent along each.
    slabs: [(Vec3, f64, f64); 2],
    /// The two planes (of the 26-DOP, of the hull) that last left a point's interval
    /// empty: neighbouring cells are mostly cleared by the same pair, so it is tried
    /// first.
    dop_pair: Cell<(usize, usize)>,
    hull_pair: Cell<(usize, usize)>,
}

impl Sweep<'_> {
    /// Whether some point within `extra` of `q` may meet the sweep (a whole brick of a
    /// cloud, `extra` its half-diagonal): `false` only when none can.
    pub fn may_meet_ball(&self, q: &Vec3, extra: f64) -> bool {
        self.bounds_hold(q, extra)
            && instants(
                &self.hull.dop,
                q,
                self.motion,
                self.grow + extra,
                &self.dop_pair,
            )
            .is_some()
    }

    /// The motion axis and the two slabs across it, grown by `extra`.
    fn bounds_hold(&self, q: &Vec3, extra: f64) -> bool {
        let s = q.dot(&self.axis);
        if s < self.from - extra || s > self.to + extra {
            return false;
        }
        !self.slabs.iter().any(|(d, lo, hi)| {
            let t = q.dot(d);
            t < *lo - extra || t > *hi + extra
        })
    }

    /// [`SweptHull::meets`] for this sweep's motion and growth.
    pub fn meets(&self, q: &Vec3) -> bool {
        if !self.bounds_hold(q, 0.0) {
            return false;
        }
        let (motion, grow) = (self.motion, self.grow);
        let h = self.hull;
        // The capsule around the ball's sweep holds the swept hull.
        let len2 = motion.norm_squared();
        let t = if len2 > 0.0 {
            ((q - h.centre).dot(motion) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        if (q - (h.centre + motion * t)).norm() > h.radius + grow {
            return false;
        }
        // The bounding 26-DOP's sweep holds the hull's: what misses it misses the hull.
        instants(&h.dop, q, motion, grow, &self.dop_pair).is_some()
            && instants(&h.planes, q, motion, grow, &self.hull_pair).is_some_and(|lo| lo > 0.0)
    }
}

/// The first instant `t` in [0, 1] at which `q` lies within `grow` of the convex solid
/// `planes` moved by `t · motion` (inside when `n·(q - t·m) <= d + grow` for every
/// plane), or `None` when there is none. A point the solid would only meet before the
/// start (a floor cell under a lift) is `None` as soon as a plane says so, rather than
/// after all of them. The planes of `pair` are tried first: when
/// they alone leave no instant, none of the others can give one back. Otherwise `pair`
/// becomes the two planes that bound the empty interval, when it is empty.
fn instants(
    planes: &[(Vec3, f64)],
    q: &Vec3,
    motion: &Vec3,
    grow: f64,
    pair: &Cell<(usize, usize)>,
) -> Option<f64> {
    // The bound plane `(n, d)` puts on `t`: `Some((bound, is_lower))`, or `None` when
    // it holds `q` out at every instant; a plane along the motion that holds it in
    // bounds nothing (an infinite lower bound).
    let bound = |(n, d): &(Vec3, f64)| -> Option<(f64, bool)> {
        let a = n.dot(q) - d - grow;
        let b = n.dot(motion);
        if b.abs() < 1e-15 {
            return (a <= 0.0).then_some((f64::NEG_INFINITY, true));
        }
        Some((a / b, b > 0.0))
    };
    let (first, second) = pair.get();
    if let (Some(p), Some(r)) = (planes.get(first), planes.get(second)) {
        let (Some((x, x_low)), Some((y, y_low))) = (bound(p), bound(r)) else {
            return None;
        };
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        for (v, low) in [(x, x_low), (y, y_low)] {
            if low {
                lo = lo.max(v);
            } else {
                hi = hi.min(v);
            }
        }
        if lo > hi {
            return None;
        }
    }
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    let (mut lo_at, mut hi_at) = (0, 0);
    for (i, plane) in planes.iter().enumerate() {
        let Some((v, low)) = bound(plane) else {
            pair.set((i, i));
            return None;
        };
        if low {
            if v > lo {
                lo = v;
                lo_at = i;
            }
        } else if v < hi {
            hi = v;
            hi_at = i;
        }
        if lo > hi {
            pair.set((lo_at, hi_at));
            return None;
        }
    }
    Some(lo)
}

#[cfg(test)]
mod tests {
    use super::*;
    use parry3d_f64::math::Vector as PVec;

    fn cube() -> SweptHull {
        let pts: Vec<PVec> = (0..8)
            .map(|k| {
                let s = |b: usize| if k & (1 << b) == 0 { -0.01 } else { 0.01 };
                PVec::new(s(0), s(1), s(2))
            })
            .collect();
        SweptHull::new(&ConvexPolyhedron::from_convex_hull(&pts).unwrap())
    }

    #[test]
    fn points_in_the_path_meet_and_others_do_not() {
        let h = cube();
        let up = Vec3::new(0.0, 0.0, 0.1);
        assert!(h.meets(&Vec3::new(0.0, 0.0, 0.05), &up, 0.0));
        assert!(h.meets(&Vec3::new(0.009, -0.009, 0.109), &up, 0.0));
        assert!(
            !h.meets(&Vec3::new(0.0, 0.0, 0.111), &up, 0.0),
            "beyond the end"
        );
        assert!(
            !h.meets(&Vec3::new(0.0, 0.0, -0.02), &up, 0.0),
            "behind the start"
        );
        assert!(
            !h.meets(&Vec3::new(0.02, 0.0, 0.05), &up, 0.0),
            "beside the path"
        );
        assert!(
            h.meets(&Vec3::new(0.02, 0.0, 0.05), &up, 0.011),
            "within the growth"
        );
        assert!(
            !h.meets(&Vec3::new(0.0, 0.0, 0.0), &up, 0.0),
            "held at the start"
        );
        assert!(
            !h.meets(&Vec3::new(0.0, 0.0, 0.015), &up, 0.006),
            "near at the start"
        );
    }

    #[test]
    fn it_agrees_with_sampling_the_motion() {
        let h = cube();
        let motion = Vec3::new(0.03, -0.05, 0.08);
        let inside =
            |q: &Vec3, t: f64| h.planes.iter().all(|(n, d)| n.dot(&(q - motion * t)) <= *d);
        for i in 0..2000 {
            let f = i as f64;
            let q = Vec3::new(
                (f * 0.37).sin() * 0.06,
                (f * 0.71).cos() * 0.08,
                (f * 0.13).sin() * 0.1 + 0.04,
            );
            let sampled = !inside(&q, 0.0) && (1..=2000).any(|k| inside(&q, k as f64 / 2000.0));
            let exact = h.meets(&q, &motion, 0.0);
            // Sampling misses a point the path only grazes between samples.
            if sampled {
                assert!(exact, "{q:?}");
            }
            if exact && !sampled {
                let near = (0..=2000).any(|k| {
                    let t = k as f64 / 2000.0;
                    h.planes
                        .iter()
                        .all(|(n, d)| n.dot(&(q - motion * t)) <= d + 1e-4)
                });
                assert!(near, "{q:?}");
            }
        }
    }
}
