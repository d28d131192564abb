//! The `scan` high-poly: the bunny refined as a scanner would sample it (Loop
//! subdivision, twice: 58,784 triangles) and given a fine relief that no low-poly
//! can follow, as a stone statue's scan has. Made here, so that it is ours to ship;
//! `labs bake` takes any OBJ in its place.

use crate::geometry::{smooth_normals, MeshData};
use glam::{Vec2, Vec3};
use std::collections::HashMap;

/// One Loop subdivision step of a mesh with welded vertices (Loop 1987: edge
/// points 3/8 of each end and 1/8 of each opposite corner, old vertices moved by
/// Warren's weight β = 3/(8n), 3/16 at valence 3). Boundary edges take their
/// midpoint and boundary vertices stay where they are.
pub fn loop_subdivide(positions: &[Vec3], indices: &[u32]) -> (Vec<Vec3>, Vec<u32>) {
    let key = |a: u32, b: u32| (a.min(b), a.max(b));
    // Each edge: its two opposite corners (one on a boundary).
    let mut opposite: HashMap<(u32, u32), Vec<u32>> = HashMap::new();
    for t in indices.chunks(3) {
        for k in 0..3 {
            let (a, b, c) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
            opposite.entry(key(a, b)).or_default().push(c);
        }
    }
    let mut ring = vec![Vec3::ZERO; positions.len()];
    let mut valence = vec![0u32; positions.len()];
    let mut boundary = vec![false; positions.len()];
    let mut edges: Vec<(&(u32, u32), &Vec<u32>)> = opposite.iter().collect();
    edges.sort_unstable_by_key(|(k, _)| **k);
    let mut out = positions.to_vec();
    let mut edge_vertex = HashMap::with_capacity(edges.len());
    for (&(a, b), opp) in edges {
        let (pa, pb) = (positions[a as usize], positions[b as usize]);
        for (v, w) in [(a, pb), (b, pa)] {
            ring[v as usize] += w;
            valence[v as usize] += 1;
        }
        let p = if let [c, d] = opp[..] {
            (pa + pb) * 0.375 + (positions[c as usize] + positions[d as usize]) * 0.125
        } else {
            boundary[a as usize] = true;
            boundary[b as usize] = true;
            (pa + pb) * 0.5
        };
        edge_vertex.insert((a, b), out.len() as u32);
        out.push(p);
    }
    for (i, p) in out.iter_mut().enumerate().take(positions.len()) {
        let n = valence[i] as f32;
        if boundary[i] || n == 0.0 {
            continue;
        }
        let beta = if valence[i] == 3 {
            3.0 / 16.0
        } else {
            3.0 / (8.0 * n)
        };
        *p = *p * (1.0 - n * beta) + ring[i] * beta;
    }
    let mut tris = Vec::with_capacity(indices.len() * 4);
    for t in indices.chunks(3) {
        let (a, b, c) = (t[0], t[1], t[2]);
        let [ab, bc, ca] = [(a, b), (b, c), (c, a)].map(|(x, y)| edge_vertex[&key(x, y)]);
        tris.extend_from_slice(&[a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca]);
    }
    (out, tris)
}

/// The relief: three octaves of eight plane waves each, of random directions and
/// phases from a fixed seed; periods 0.52, 0.26 and 0.13 of the unit-sized bunny,
/// heights halving with them (a total of at most 0.0105 along the normal).
fn relief(p: Vec3) -> f32 {
    let mut rng = crate::rng::Rng::new(17);
    let mut h = 0.0;
    for (frequency, amplitude) in [(12.0f32, 0.006f32), (24.0, 0.003), (48.0, 0.0015)] {
        for _ in 0..8 {
            let (k, phase) = (
                rng.unit() * frequency,
                rng.range(0.0, std::f32::consts::TAU),
            );
            h += amplitude / 8.0 * (k.dot(p) + phase).sin();
        }
    }
    h
}

/// The scan from the unit-sized bunny (`welded`: one vertex a place).
pub fn scan(welded: &MeshData) -> MeshData {
    let flat: Vec<u32> = welded.indices.iter().flatten().copied().collect();
    let (p, t) = loop_subdivide(&welded.positions, &flat);
    let (mut p, t) = loop_subdivide(&p, &t);
    let normals = smooth_normals(&p, &t);
    for (q, n) in p.iter_mut().zip(&normals) {
        *q += *n * relief(*q);
    }
    MeshData {
        normals: smooth_normals(&p, &t),
        uvs: vec![Vec2::ZERO; p.len()],
        positions: p,
        indices: t.chunks(3).map(|c| [c[0], c[1], c[2]]).collect(),
        tangents: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The regular tetrahedron's Loop limit stays inside it and keeps its centre;
    /// one step quadruples the faces and adds one vertex an edge.
    #[test]
    fn loop_subdivision_counts_and_symmetry() {
        let p = [
            Vec3::new(1.0, 1.0, 1.0),
            Vec3::new(1.0, -1.0, -1.0),
            Vec3::new(-1.0, 1.0, -1.0),
            Vec3::new(-1.0, -1.0, 1.0),
        ];
        let t = [0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2];
        let (q, u) = loop_subdivide(&p, &t);
        assert_eq!((q.len(), u.len()), (4 + 6, 16 * 3));
        let centre = q.iter().sum::<Vec3>() / q.len() as f32;
        assert!(centre.length() < 1e-6, "{centre}");
        // Old vertices: valence 3, β = 3/16: (1 - 9/16) v + 3/16 (sum of 3 others = -v).
        assert!(
            (q[0] - p[0] * (7.0 / 16.0 - 3.0 / 16.0)).length() < 1e-6,
            "{}",
            q[0]
        );
        // Edge points: 3/8 (a + b) + 1/8 (c + d) = 1/4 (a + b) since a + b + c + d = 0.
        assert!(q[4..].iter().all(|e| (e.length() - 0.5).abs() < 1e-6));
    }
}
