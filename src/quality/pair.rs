//! Exact force closure of two contacts under the pyramid model, without a hull
//! (docs/quality.md, "Two contacts").
//!
//! Origin strictly inside the hull of the wrenches ⇔ the grasp map has rank 6 and some
//! internal force is strictly inside every contact's (linearised) wrench cone. For two
//! contacts the internal forces are `f` at contact 1, `-f` at contact 2 and torsions
//! `t1 n1 + t2 n2 = d × f` (`d = p2 - p1`), i.e. the plane
//! `f = s d + τ N`, `t1 = τ (n2·d)`, `t2 = -τ (n1·d)` with `N = n1 × n2`. Each strict cone
//! condition is a finite set of open half-planes in `(s, τ)`; force closure is their
//! intersection being non-empty. A point contact forces its torsion to 0.

use crate::force::{Real, Vec3};

/// One contact as the test needs it: position, unit inward normal, tangents, friction,
/// torsional friction length.
pub struct PairContact {
    pub position: Vec3,
    pub normal: Vec3,
    pub t1: Vec3,
    pub t2: Vec3,
    pub mu: Real,
    pub gamma: Real,
}

/// Force closure of two contacts with `mu > 0`, pyramids of `m >= 3` edges.
pub fn force_closure(a: &PairContact, b: &PairContact, m: usize) -> bool {
    if a.gamma == 0.0 && b.gamma == 0.0 {
        // Nothing resists a twist about the line through the contacts.
        return false;
    }
    let d = b.position - a.position;
    let nn = a.normal.cross(&b.normal);
    let c1 = b.normal.dot(&d); // t1 = τ c1
    let c2 = a.normal.dot(&d); // t2 = -τ c2
    let tau_zero = (a.gamma == 0.0 && c1 != 0.0) || (b.gamma == 0.0 && c2 != 0.0);

    let half = std::f64::consts::PI / m as Real;
    let (s0, c0) = half.sin_cos();
    // Rotation by 2π/m for the facet directions (2k+1)π/m.
    let (rc, rs) = (c0 * c0 - s0 * s0, 2.0 * s0 * c0);
    let mut cone = Cone::Full;
    let mut signs = [false; 2]; // the 1-D case: some α > 0, some α < 0
    for (ci, sign, c, gamma) in [(a, 1.0, c1, a.gamma), (b, -1.0, c2, b.gamma)] {
        let inv = 1.0 / (ci.mu * c0);
        let (dn, dt1, dt2) = (d.dot(&ci.normal), d.dot(&ci.t1), d.dot(&ci.t2));
        let (nn_n, nn_t1, nn_t2) = (nn.dot(&ci.normal), nn.dot(&ci.t1), nn.dot(&ci.t2));
        let torsion = if gamma > 0.0 { c / gamma } else { 0.0 };
        let (mut cs, mut sn) = (c0, s0);
        for _ in 0..m {
            // w = n - u/(mu cos(π/m)), u the facet direction; contact 2 sees -f.
            let alpha = sign * (dn - (cs * dt1 + sn * dt2) * inv);
            if tau_zero {
                signs[0] |= alpha > 0.0;
                signs[1] |= alpha < 0.0;
                if alpha == 0.0 || (signs[0] && signs[1]) {
                    return false;
                }
            } else {
                let beta = sign * (nn_n - (cs * nn_t1 + sn * nn_t2) * inv);
                for t in [torsion, -torsion] {
                    cone = cone.cut(alpha, beta - t);
                    if let Cone::Empty = cone {
                        return false;
                    }
                }
            }
            (cs, sn) = (cs * rc - sn * rs, sn * rc + cs * rs);
        }
    }
    true
}

/// An open cone of directions in the plane, cut down by open half-planes `a·x > 0`.
#[derive(Clone, Copy)]
enum Cone {
    Full,
    Empty,
    /// `{x : a·x > 0}`.
    Half(Real, Real),
    /// `{λ r + μ l : λ, μ > 0}`, `l` counter-clockwise from `r`, angle below π.
    Between((Real, Real), (Real, Real)),
}

fn unit(v: (Real, Real)) -> (Real, Real) {
    let s = v.0.abs().max(v.1.abs());
    (v.0 / s, v.1 / s)
}

impl Cone {
    fn cut(self, ax: Real, ay: Real) -> Cone {
        let dot = |v: (Real, Real)| ax * v.0 + ay * v.1;
        match self {
            Cone::Empty => Cone::Empty,
            Cone::Full => {
                if ax == 0.0 && ay == 0.0 {
                    Cone::Empty
                } else {
                    Cone::Half(ax, ay)
                }
            }
            Cone::Half(bx, by) => {
                let cross = bx * ay - by * ax;
                if cross == 0.0 {
                    return if bx * ax + by * ay > 0.0 {
                        self
                    } else {
                        Cone::Empty
                    };
                }
                // The boundary ray of each half-plane that lies inside the other.
                let mut p0 = (-by, bx);
                if dot(p0) < 0.0 {
                    p0 = (by, -bx);
                }
                let mut p = (-ay, ax);
                if bx * p.0 + by * p.1 < 0.0 {
                    p = (ay, -ax);
                }
                if p0.0 * p.1 - p0.1 * p.0 > 0.0 {
                    Cone::Between(unit(p0), unit(p))
                } else {
                    Cone::Between(unit(p), unit(p0))
                }
            }
            Cone::Between(r, l) => {
                let (ar, al) = (dot(r), dot(l));
                if ar > 0.0 && al > 0.0 {
                    self
                } else if ar <= 0.0 && al <= 0.0 {
                    Cone::Empty
                } else if ar > 0.0 {
                    Cone::Between(r, unit((-al * r.0 + ar * l.0, -al * r.1 + ar * l.1)))
                } else {
                    Cone::Between(unit((al * r.0 - ar * l.0, al * r.1 - ar * l.1)), l)
                }
            }
        }
    }
}
