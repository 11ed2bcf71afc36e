//! Per-face records packed for the hot queries (sampling and closest point):
//! one cache-friendly record per triangle instead of four scattered lookups.

use crate::force::Vec3;
use parry3d_f64::math::Vector as DVec3;

/// One triangle: corner `a`, edges `ab` and `ac`, their dot products, and the
/// crease-aware corner normals (outward).
#[derive(Clone, Copy, Debug)]
pub struct Face {
    pub a: DVec3,
    pub ab: DVec3,
    pub ac: DVec3,
    /// `ab·ab`, `ac·ac`, `ab·ac`.
    pub dots: [f64; 3],
    pub normals: [Vec3; 3],
}

impl Face {
    /// Builds the record of triangle `t` of `vertices` with corner normals `normals`.
    pub fn new(vertices: &[Vec3], t: [u32; 3], normals: [Vec3; 3]) -> Self {
        let [a, b, c] = t.map(|i| {
            let v = vertices[i as usize];
            DVec3::new(v.x, v.y, v.z)
        });
        let (ab, ac) = (b - a, c - a);
        Face {
            a,
            ab,
            ac,
            dots: [ab.dot(ab), ac.dot(ac), ab.dot(ac)],
            normals,
        }
    }

    /// The point at barycentric coordinates `(1 - u - v, u, v)`.
    #[inline]
    pub fn point(&self, u: f64, v: f64) -> DVec3 {
        self.a + self.ab * u + self.ac * v
    }

    /// The interpolated unit normal at barycentric `bary`; `None` if it vanishes.
    #[inline]
    pub fn normal(&self, bary: [f64; 3]) -> Option<Vec3> {
        let n = &self.normals;
        (n[0] * bary[0] + n[1] * bary[1] + n[2] * bary[2]).try_normalize(1e-12)
    }

    /// Closest point of the triangle to `p`: squared distance, point and
    /// barycentric coordinates (Ericson, *Real-Time Collision Detection*, 5.1.5).
    #[inline]
    pub fn closest(&self, p: DVec3) -> (f64, DVec3, [f64; 3]) {
        let [aa, cc, bc] = self.dots;
        let ap = p - self.a;
        let d1 = self.ab.dot(ap);
        let d2 = self.ac.dot(ap);
        let (u, v) = 'region: {
            if d1 <= 0.0 && d2 <= 0.0 {
                break 'region (0.0, 0.0);
            }
            let (d3, d4) = (d1 - aa, d2 - bc);
            if d3 >= 0.0 && d4 <= d3 {
                break 'region (1.0, 0.0);
            }
            let vc = d1 * d4 - d3 * d2;
            if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
                break 'region (d1 / (d1 - d3), 0.0);
            }
            let (d5, d6) = (d1 - bc, d2 - cc);
            if d6 >= 0.0 && d5 <= d6 {
                break 'region (0.0, 1.0);
            }
            let vb = d5 * d2 - d1 * d6;
            if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
                break 'region (0.0, d2 / (d2 - d6));
            }
            let va = d3 * d6 - d5 * d4;
            if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
                let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
                break 'region (1.0 - w, w);
            }
            let inv = 1.0 / (va + vb + vc);
            (vb * inv, vc * inv)
        };
        let q = self.point(u, v);
        ((q - p).length_squared(), q, [1.0 - u - v, u, v])
    }
}

/// Squared distance from `p` to the box `[lo, hi]` (0 inside).
#[inline]
pub fn box_distance_squared(p: DVec3, lo: DVec3, hi: DVec3) -> f64 {
    let d = (lo - p).max(p - hi).max(DVec3::ZERO);
    d.length_squared()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closest_point_in_every_region() {
        let v = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        ];
        let f = Face::new(&v, [0, 1, 2], [Vec3::z(); 3]);
        let cases = [
            ([0.2, 0.2, 1.0], [0.2, 0.2, 0.0]),   // face
            ([-1.0, -1.0, 0.0], [0.0, 0.0, 0.0]), // vertex a
            ([2.0, -0.5, 0.0], [1.0, 0.0, 0.0]),  // vertex b
            ([-0.5, 2.0, 0.0], [0.0, 1.0, 0.0]),  // vertex c
            ([0.5, -1.0, 0.0], [0.5, 0.0, 0.0]),  // edge ab
            ([-1.0, 0.5, 0.0], [0.0, 0.5, 0.0]),  // edge ac
            ([1.0, 1.0, 0.0], [0.5, 0.5, 0.0]),   // edge bc
        ];
        for (p, want) in cases {
            let (d2, q, bary) = f.closest(DVec3::from_array(p));
            let want = DVec3::from_array(want);
            assert!((q - want).length() < 1e-15, "{p:?} -> {q:?}");
            assert!((d2 - (DVec3::from_array(p) - want).length_squared()).abs() < 1e-15);
            assert!((f.point(bary[1], bary[2]) - q).length() < 1e-15);
        }
    }
}
