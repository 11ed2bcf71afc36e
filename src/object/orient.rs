//! Orientation: edges classified (boundary, manifold, non-manifold), each
//! edge-connected piece oriented consistently by a flood fill, and every
//! closed piece turned outward, or inward when it is a cavity inside another.

use super::mesh::{CleanStats, RawMesh, cross, dot, sub};
use super::union::Pieces;

const NONE: u32 = u32::MAX;

impl RawMesh {
    /// The second half of cleaning (after [`clean_geometry`](Self::clean_geometry)):
    /// classifies edges, orients each edge-connected piece consistently, then
    /// turns every closed piece outward (inward for cavities inside another piece).
    pub fn orient(&mut self, stats: &mut CleanStats) {
        self.orient_labelled(stats);
    }

    /// [`orient`](Self::orient), also giving the edge-connected pieces: the piece of
    /// each face and, per piece, whether it is a closed solid (closed, and outward after
    /// orienting, so not a cavity).
    pub fn orient_labelled(&mut self, stats: &mut CleanStats) -> Pieces {
        let n = self.triangles.len();
        let tris = &self.triangles;
        // Half-edges bucketed by their smaller vertex (a counting sort: vertex ids are
        // dense after cleaning), then sorted by the larger one within each small bucket.
        // Corner c = 3 * face + k is the edge from tris[face][k] to tris[face][(k + 1) % 3].
        let nv = self.vertices.len();
        let mut start = vec![0u32; nv + 1];
        for t in tris {
            for k in 0..3 {
                start[t[k].min(t[(k + 1) % 3]) as usize + 1] += 1;
            }
        }
        for i in 0..nv {
            start[i + 1] += start[i];
        }
        let mut fill = start.clone();
        let mut half: Vec<(u32, u32)> = vec![(0, 0); 3 * n]; // (larger vertex, corner)
        for (f, t) in tris.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                let slot = &mut fill[a.min(b) as usize];
                half[*slot as usize] = (a.max(b), (3 * f + k) as u32);
                *slot += 1;
            }
        }
        drop(fill);
        let mut nbr = vec![NONE; 3 * n];
        let mut open_face = vec![false; n];
        for v in 0..nv {
            let bucket = &mut half[start[v] as usize..start[v + 1] as usize];
            bucket.sort_unstable();
            let mut i = 0;
            while i < bucket.len() {
                let mut j = i + 1;
                while j < bucket.len() && bucket[j].0 == bucket[i].0 {
                    j += 1;
                }
                match j - i {
                    1 => stats.boundary_edges += 1,
                    2 => {
                        nbr[bucket[i].1 as usize] = bucket[i + 1].1;
                        nbr[bucket[i + 1].1 as usize] = bucket[i].1;
                    }
                    _ => stats.non_manifold_edges += 1,
                }
                if j - i != 2 {
                    for h in &bucket[i..j] {
                        open_face[(h.1 / 3) as usize] = true;
                    }
                }
                i = j;
            }
        }
        drop(half);

        // Flood fill: a neighbour traversing the shared edge the same way must flip.
        let mut comp = vec![NONE; n];
        let mut flip = vec![false; n];
        let mut comp_open: Vec<bool> = Vec::new();
        let mut conflicts = 0usize;
        let mut stack = Vec::new();
        for seed in 0..n {
            if comp[seed] != NONE {
                continue;
            }
            let id = comp_open.len() as u32;
            comp_open.push(false);
            comp[seed] = id;
            stack.push(seed);
            while let Some(f) = stack.pop() {
                comp_open[id as usize] |= open_face[f];
                for k in 0..3 {
                    let c = nbr[3 * f + k];
                    if c == NONE {
                        continue;
                    }
                    let (g, kg) = ((c / 3) as usize, (c % 3) as usize);
                    let same_dir = tris[f][k] == tris[g][kg];
                    let want = flip[f] ^ same_dir;
                    if comp[g] == NONE {
                        comp[g] = id;
                        flip[g] = want;
                        stack.push(g);
                    } else if flip[g] != want {
                        conflicts += 1;
                        comp_open[id as usize] = true;
                    }
                }
            }
        }
        stats.orientation_conflicts = conflicts / 2;
        stats.components = comp_open.len();
        for (t, &fl) in self.triangles.iter_mut().zip(&flip) {
            if fl {
                t.swap(1, 2);
            }
        }

        // Outward: a closed piece has positive signed volume unless it is a cavity.
        let closed: Vec<u32> = (0..comp_open.len() as u32)
            .filter(|&c| !comp_open[c as usize])
            .collect();
        let mut vol6 = vec![0.0; comp_open.len()];
        for (f, t) in self.triangles.iter().enumerate() {
            let [a, b, c] = t.map(|i| self.vertices[i as usize]);
            vol6[comp[f] as usize] += dot(a, cross(b, c));
        }
        let depth = self.nesting_depth(&comp, &closed);
        let mut turn = vec![false; comp_open.len()];
        for (&c, d) in closed.iter().zip(depth) {
            let want_positive = d % 2 == 0;
            turn[c as usize] = (vol6[c as usize] > 0.0) != want_positive;
        }
        let mut flipped = 0;
        for (f, t) in self.triangles.iter_mut().enumerate() {
            if turn[comp[f] as usize] {
                t.swap(1, 2);
                flip[f] = !flip[f];
            }
            flipped += flip[f] as usize;
        }
        stats.flipped = flipped;
        stats.watertight = stats.boundary_edges == 0
            && stats.non_manifold_edges == 0
            && stats.orientation_conflicts == 0;
        let solid = (0..comp_open.len())
            .map(|c| !comp_open[c] && (vol6[c] > 0.0) != turn[c])
            .collect();
        Pieces {
            of_face: comp,
            solid,
            closed: comp_open.iter().map(|o| !o).collect(),
        }
    }

    /// For each closed piece, how many other closed pieces contain it (ray parity).
    /// Brute force (7 probe rays per piece against every other piece), so only done
    /// while that stays under ~50M ray-triangle tests; beyond, pieces count as disjoint.
    fn nesting_depth(&self, comp: &[u32], closed: &[u32]) -> Vec<usize> {
        if closed.len() < 2
            || closed.len() > 16
            || 7 * closed.len() * self.triangles.len() > 50_000_000
        {
            return vec![0; closed.len()];
        }
        let tri = |f: usize| self.triangles[f].map(|i| self.vertices[i as usize]);
        // A direction unlikely to graze an edge of a CAD mesh.
        let dir = [0.5773, 0.5774, 0.5776];
        let mut faces_of: std::collections::BTreeMap<u32, Vec<usize>> =
            closed.iter().map(|&c| (c, Vec::new())).collect();
        for (f, c) in comp.iter().enumerate() {
            if let Some(list) = faces_of.get_mut(c) {
                list.push(f);
            }
        }
        closed
            .iter()
            .map(|&c| {
                // Majority over a few faces spread through the piece, so that pieces that
                // merely intersect (a mug's handle in its wall) are not taken as cavities.
                let faces = &faces_of[&c];
                let probes: Vec<[f64; 3]> = (0..7)
                    .map(|k| {
                        let [a, b, d] = tri(faces[k * (faces.len() - 1) / 6]);
                        [0, 1, 2].map(|i| (a[i] + b[i] + d[i]) / 3.0)
                    })
                    .collect();
                closed
                    .iter()
                    .filter(|&&o| o != c)
                    .filter(|&&o| {
                        let inside = probes
                            .iter()
                            .filter(|&&origin| {
                                let hits = faces_of[&o]
                                    .iter()
                                    .filter(|&&f| ray_hits(origin, dir, tri(f)))
                                    .count();
                                hits % 2 == 1
                            })
                            .count();
                        inside >= 4
                    })
                    .count()
            })
            .collect()
    }
}

/// Möller–Trumbore, `t > 0`.
fn ray_hits(o: [f64; 3], d: [f64; 3], [a, b, c]: [[f64; 3]; 3]) -> bool {
    let e1 = sub(b, a);
    let e2 = sub(c, a);
    let p = cross(d, e2);
    let det = dot(e1, p);
    if det.abs() < 1e-300 {
        return false;
    }
    let s = sub(o, a);
    let u = dot(s, p) / det;
    if !(0.0..=1.0).contains(&u) {
        return false;
    }
    let q = cross(s, e1);
    let v = dot(d, q) / det;
    if v < 0.0 || u + v > 1.0 {
        return false;
    }
    dot(e2, q) / det > 0.0
}
