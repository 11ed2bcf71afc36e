//! A closed surface from oriented points: a signed distance on a grid, meshed where
//! it changes sign (naive surface nets, `fast-surface-nets`).
//!
//! - Near the points (within [`BAND_CELLS`] cells of one) the distance is the implicit
//!   moving least squares of the points' tangent planes (Kolluri, 2008): a Gaussian-
//!   weighted mean of `n·(x − p)` over the nearest points, which averages the sensor's
//!   noise away.
//! - Farther off only its sign matters: the nearest points' tangent planes vote, on a
//!   grid four times coarser.
//! - A camera that saw a place empty overrides both: it is outside (space carving).
//!   This is what bounds the unseen back of a one-view cloud, with the grid's edge,
//!   which is always outside.
//!
//! The result is a solid: the seen surface and, where nothing was seen, a guess, which
//! [`super::observed`] tells apart.

use super::neighbours::Neighbours;
use super::views::Eye;
use crate::force::Vec3;
use fast_surface_nets::ndshape::{RuntimeShape, Shape};
use fast_surface_nets::{SurfaceNetsBuffer, surface_nets};
use rayon::prelude::*;

/// Cells around a point within which the distance is the moving least squares one.
const BAND_CELLS: i64 = 2;
/// Points in each moving least squares estimate.
const MLS_K: usize = 12;
/// Points voting on a far node's sign.
const SIGN_K: usize = 8;
/// The coarse sign grid's cell, in fine cells.
const COARSE: u32 = 4;
/// At most this many grid nodes; a finer cell than that allows is widened.
pub const MAX_NODES: usize = 3_000_000;

/// The reconstruction's settings.
#[derive(Clone, Copy, Debug)]
pub struct Settings {
    /// The grid's cell (m).
    pub cell: f64,
    /// The width of the moving least squares' Gaussian (m).
    pub smoothing: f64,
    /// How far in front of a seen surface a place must be to be carved away (m).
    pub carve_margin: f64,
}

/// A triangle mesh in metres, as surface nets made it (not yet cleaned).
pub struct Reconstruction {
    /// Vertices.
    pub vertices: Vec<[f64; 3]>,
    /// Triangles.
    pub triangles: Vec<[u32; 3]>,
}

/// The grid's cell for a cloud of median spacing `spacing` over the box `lo..hi`:
/// twice the spacing, at least 1.5 mm, widened to keep within [`MAX_NODES`].
pub fn cell_for(spacing: f64, lo: &Vec3, hi: &Vec3) -> f64 {
    let mut cell = (2.0 * spacing).max(1.5e-3);
    let nodes = |c: f64| {
        (0..3)
            .map(|k| ((hi[k] - lo[k]) / c).ceil() + 2.0 * (BAND_CELLS as f64 + 2.0) + 1.0)
            .product::<f64>()
    };
    while nodes(cell) > MAX_NODES as f64 {
        cell *= 1.1;
    }
    cell
}

/// Reconstructs the solid the oriented `points` (within the box `lo..hi`) bound,
/// carving what `eyes` saw empty.
pub fn reconstruct(
    points: &[Vec3],
    normals: &[Vec3],
    near: &Neighbours,
    eyes: &[Eye],
    (lo, hi): (Vec3, Vec3),
    s: &Settings,
) -> Reconstruction {
    let pad = (BAND_CELLS as f64 + 2.0) * s.cell;
    let origin = lo - Vec3::repeat(pad);
    let dims: [u32; 3] =
        [0, 1, 2].map(|k| (((hi[k] - lo[k]) + 2.0 * pad) / s.cell).ceil() as u32 + 1);
    let shape = RuntimeShape::<u32, 3>::new(dims);
    let node = |c: [u32; 3]| origin + Vec3::new(c[0] as f64, c[1] as f64, c[2] as f64) * s.cell;

    let t0 = std::time::Instant::now();
    let lap = |stage: &str| {
        let ms = t0.elapsed().as_secs_f64() * 1e3;
        tracing::debug!(stage, ms, nodes = shape.size(), "reconstruction");
    };
    let band = band_nodes(points, &shape, dims, &origin, s.cell);
    lap("band");
    let coarse = coarse_signs(points, normals, near, dims, &node);
    lap("coarse");
    let cdims = dims.map(|d| d.div_ceil(COARSE) + 1);
    let far = BAND_CELLS as f64 * s.cell;
    let inv_h2 = 1.0 / (s.smoothing * s.smoothing);

    let sdf: Vec<f32> = (0..shape.size())
        .into_par_iter()
        .map(|i| {
            let c = shape.delinearize(i);
            // Surface nets makes no face on the grid's upper sides: two layers there.
            if (0..3).any(|k| c[k] == 0 || c[k] + 2 >= dims[k]) {
                return far as f32;
            }
            let x = node(c);
            let mut d = if band[i as usize] {
                mls(&x, points, normals, near, inv_h2)
            } else {
                let q = c.map(|v| (v + COARSE / 2) / COARSE);
                let sign = coarse[(q[0] + cdims[0] * (q[1] + cdims[1] * q[2])) as usize];
                sign as f64 * far
            };
            if d <= 0.5 * s.cell && eyes.iter().any(|e| e.carves(&x, s.carve_margin)) {
                d = if band[i as usize] { 0.5 * s.cell } else { far };
            }
            d as f32
        })
        .collect();

    lap("sdf");
    let mut sdf = sdf;
    untwist(&mut sdf, &shape, dims, s.cell);
    lap("untwist");
    let mut buffer = SurfaceNetsBuffer::default();
    surface_nets(&sdf, &shape, [0; 3], dims.map(|d| d - 1), &mut buffer);
    lap("nets");
    let vertices = buffer
        .positions
        .iter()
        .map(|p| {
            let v = origin + Vec3::new(p[0] as f64, p[1] as f64, p[2] as f64) * s.cell;
            [v.x, v.y, v.z]
        })
        .collect();
    let triangles = buffer
        .indices
        .chunks_exact(3)
        .map(|t| [t[0], t[1], t[2]])
        .collect();
    Reconstruction {
        vertices,
        triangles,
    }
}

/// Removes the grid faces whose corners alternate in sign (inside, outside, inside,
/// outside around it): surface nets joins four quads at the edge through such a face,
/// which is not a manifold. The face's inside pair is moved just outside (the solid
/// loses a thread one cell thin there); the faces around a moved node are checked
/// again, until no such face is left.
fn untwist(sdf: &mut [f32], shape: &RuntimeShape<u32, 3>, dims: [u32; 3], cell: f64) {
    let outside = (0.05 * cell) as f32;
    // The face with lowest corner `c` spanning axes `a` and `b` (the two after `axis`).
    let fix = |sdf: &mut [f32], c: [u32; 3], axis: usize, moved: &mut Vec<u32>| {
        let (a, b) = ((axis + 1) % 3, (axis + 2) % 3);
        if c[a] + 1 >= dims[a] || c[b] + 1 >= dims[b] {
            return;
        }
        let mut q = [c; 4];
        q[1][a] += 1;
        q[2][a] += 1;
        q[2][b] += 1;
        q[3][b] += 1;
        let i = q.map(|p| shape.linearize(p));
        let neg = i.map(|i| sdf[i as usize] < 0.0);
        if neg[0] == neg[2] && neg[1] == neg[3] && neg[0] != neg[1] {
            let pair = if neg[0] { [i[0], i[2]] } else { [i[1], i[3]] };
            for k in pair {
                sdf[k as usize] = outside;
                moved.push(k);
            }
        }
    };
    // The 12 faces with node `i` as a corner: each by its lowest corner and axis.
    let around = |sdf: &mut [f32], i: u32, moved: &mut Vec<u32>| {
        let c = shape.delinearize(i);
        for axis in 0..3 {
            let (a, b) = ((axis + 1) % 3, (axis + 2) % 3);
            for (da, db) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                if c[a] >= da && c[b] >= db {
                    let mut lo = c;
                    lo[a] -= da;
                    lo[b] -= db;
                    fix(sdf, lo, axis, moved);
                }
            }
        }
    };
    let mut moved = Vec::new();
    // Only a face with an inside corner can alternate.
    for i in 0..shape.size() {
        if sdf[i as usize] < 0.0 {
            around(sdf, i, &mut moved);
        }
    }
    // A moved node can make a face beside it alternate: check those, until none does.
    while !moved.is_empty() {
        for i in std::mem::take(&mut moved) {
            around(sdf, i, &mut moved);
        }
    }
}

/// Which nodes lie within [`BAND_CELLS`] cells (per axis) of a point.
fn band_nodes(
    points: &[Vec3],
    shape: &RuntimeShape<u32, 3>,
    dims: [u32; 3],
    origin: &Vec3,
    cell: f64,
) -> Vec<bool> {
    let mut band = vec![false; shape.size() as usize];
    for p in points {
        let c = [0, 1, 2].map(|k| ((p[k] - origin[k]) / cell).round() as i64);
        for dz in -BAND_CELLS..=BAND_CELLS {
            for dy in -BAND_CELLS..=BAND_CELLS {
                for dx in -BAND_CELLS..=BAND_CELLS {
                    let q = [c[0] + dx, c[1] + dy, c[2] + dz];
                    if (0..3).all(|k| q[k] >= 0 && q[k] < dims[k] as i64) {
                        band[shape.linearize(q.map(|v| v as u32)) as usize] = true;
                    }
                }
            }
        }
    }
    band
}

/// The sign (−1 inside, +1 outside) at every [`COARSE`]-th node, x fastest: the vote
/// of the [`SIGN_K`] nearest points' tangent planes, each by the cosine between its
/// normal and the way to the node, so that a few stray normals do not flip it.
fn coarse_signs(
    points: &[Vec3],
    normals: &[Vec3],
    near: &Neighbours,
    dims: [u32; 3],
    node: &(impl Fn([u32; 3]) -> Vec3 + Sync),
) -> Vec<i8> {
    let cdims = dims.map(|d| d.div_ceil(COARSE) + 1);
    let n = (cdims[0] * cdims[1] * cdims[2]) as usize;
    (0..n)
        .into_par_iter()
        .map(|i| {
            let i = i as u32;
            let q = [
                i % cdims[0],
                (i / cdims[0]) % cdims[1],
                i / (cdims[0] * cdims[1]),
            ];
            let x = node(q.map(|v| v * COARSE));
            let vote: f64 = near
                .nearest(&x, SIGN_K)
                .iter()
                .map(|(j, _)| normals[*j].dot(&(x - points[*j]).normalize()))
                .sum();
            if vote < 0.0 { -1 } else { 1 }
        })
        .collect()
}

/// The moving least squares distance at `x`.
fn mls(x: &Vec3, points: &[Vec3], normals: &[Vec3], near: &Neighbours, inv_h2: f64) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for (j, d2) in near.nearest(x, MLS_K) {
        let w = (-d2 * inv_h2).exp();
        num += w * normals[j].dot(&(x - points[j]));
        den += w;
    }
    if den > 1e-300 {
        num / den
    } else {
        // Every neighbour is many widths away: the nearest one's plane.
        let (j, _) = near.nearest_one(x);
        normals[j].dot(&(x - points[j]))
    }
}
