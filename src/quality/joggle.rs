//! The hull's answers when the beneath-beyond method cannot vouch for them at first: the
//! same method on the wrenches joggled (docs/quality.md, "When the hull is in doubt").
//!
//! The method ([`super::nearest`]) refuses rather than guesses when the points sit in a
//! nearly degenerate position: a nearly flat facet, a broken horizon, no progress. Moving
//! every coordinate by a tiny amount puts them in general position, as Qhull's `QJ` option
//! does: coordinate `k` of point `i` moves by `j · s · u(i, k)`, with `s` the largest
//! wrench norm, `u` a fixed pseudo-random number in `[-1, 1]` (SplitMix64 of `6i + k`, so
//! the answer is the same on every run and thread) and `j` from [`JOGGLES`], smallest
//! first, until the method vouches for its answer. A facet's distance moves by at most
//! `j · s · √6`. A joggle far below the method's degeneracy tolerance (1e-8) mostly fails:
//! it turns exact ties, which the method handles, into slivers, which it refuses; so the
//! answer that comes back is usually the one at 1e-6, within about 1e-5 (relative) of
//! Qhull's (docs/quality.md). An origin within the boundary band (`2 · INSIDE_TOL · s`) is
//! on the boundary, joggled or not.

use super::hull::INSIDE_TOL;
use super::nearest::{NEAR_BOUNDARY, Nearest, hull_volume, origin_to_boundary};
use super::wrench::Wrench;
use crate::force::Real;

/// The joggles tried in turn, as fractions of the largest wrench norm.
pub const JOGGLES: [Real; 6] = [1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4];

/// Why an origin gets no epsilon although the hull was built.
pub const ON_BOUNDARY: &str = "the origin is on the hull's boundary";

/// Where the origin is: the method's answer, or the first joggled one it vouches for.
/// `Err` with why when the origin lies in the boundary band or no joggle helps.
pub fn origin(points: &[Wrench]) -> Result<Nearest, &'static str> {
    let mut why = match origin_to_boundary(points) {
        Ok(n) => return Ok(n),
        Err(e) if e == NEAR_BOUNDARY => return Err(ON_BOUNDARY),
        Err(e) => e,
    };
    for j in JOGGLES {
        match origin_joggled(points, j) {
            Err(e) if e != ON_BOUNDARY => why = e,
            answer => return answer,
        }
    }
    Err(why)
}

/// [`origin`] by the method on the points joggled by `j` alone.
pub fn origin_joggled(points: &[Wrench], j: Real) -> Result<Nearest, &'static str> {
    let scale = largest_norm(points);
    match origin_to_boundary(&joggled(points, j * scale)) {
        // Within the band widened by what the joggle may have moved it.
        Ok(Nearest::Inside { epsilon }) if epsilon <= (2.0 * INSIDE_TOL + 3.0 * j) * scale => {
            Err(ON_BOUNDARY)
        }
        Err(e) if e == NEAR_BOUNDARY => Err(ON_BOUNDARY),
        answer => answer,
    }
}

/// The hull's 6-D volume: the method's answer, or the first joggled one.
pub fn volume(points: &[Wrench]) -> Result<Real, &'static str> {
    let mut why = match hull_volume(points) {
        Ok(v) => return Ok(v),
        Err(e) => e,
    };
    for j in JOGGLES {
        match volume_joggled(points, j) {
            Ok(v) => return Ok(v),
            Err(e) => why = e,
        }
    }
    Err(why)
}

/// [`volume`] by the method on the points joggled by `j` alone.
pub fn volume_joggled(points: &[Wrench], j: Real) -> Result<Real, &'static str> {
    hull_volume(&joggled(points, j * largest_norm(points)))
}

/// `points` with coordinate `k` of point `i` moved by `size · u(i, k)`.
fn joggled(points: &[Wrench], size: Real) -> Vec<Wrench> {
    points
        .iter()
        .enumerate()
        .map(|(i, p)| std::array::from_fn(|k| p[k] + size * unit(6 * i as u64 + k as u64)))
        .collect()
}

fn largest_norm(points: &[Wrench]) -> Real {
    points
        .iter()
        .map(|p| p.iter().map(|v| v * v).sum::<Real>().sqrt())
        .fold(0.0, Real::max)
}

/// A fixed pseudo-random number in `[-1, 1]` for `n` (SplitMix64's finaliser).
fn unit(n: u64) -> Real {
    let mut z = n.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as Real / (1u64 << 52) as Real - 1.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_jitter_is_fixed_and_within_one() {
        let u: Vec<Real> = (0..1000).map(unit).collect();
        assert!(u.iter().all(|v| (-1.0..=1.0).contains(v)));
        assert_eq!(u, (0..1000).map(unit).collect::<Vec<_>>());
        let mean = u.iter().sum::<Real>() / 1000.0;
        assert!(mean.abs() < 0.1, "{mean}");
    }

    #[test]
    fn the_joggled_cross_polytope_keeps_its_epsilon_and_volume() {
        let mut pts = Vec::new();
        for i in 0..6 {
            for s in [1.0, -1.0] {
                let mut p = [0.0; 6];
                p[i] = s;
                pts.push(p);
            }
        }
        // Every joggle the method vouches for keeps epsilon within it; some joggle does.
        let mut answered = 0;
        for j in JOGGLES {
            let Ok(got) = origin_joggled(&pts, j) else {
                continue;
            };
            let Nearest::Inside { epsilon } = got else {
                panic!("{got:?}")
            };
            assert!(
                (epsilon - 1.0 / 6f64.sqrt()).abs() < 4.0 * j,
                "{j}: {epsilon}"
            );
            answered += 1;
        }
        assert!(answered > 0);
        // The cross-polytope's volume, 2^6 / 6!, from the first joggle that gives one.
        let (j, v) = JOGGLES
            .iter()
            .find_map(|&j| volume_joggled(&pts, j).ok().map(|v| (j, v)))
            .unwrap();
        assert!((v / (64.0 / 720.0) - 1.0).abs() < 100.0 * j, "{j}: {v}");
        // Shifted off the origin by 3: outside, joggled or not.
        for p in &mut pts {
            p[0] += 3.0;
        }
        assert_eq!(origin_joggled(&pts, 1e-9), Ok(Nearest::Outside));
    }
}
