//! The `scan` high-poly: the bunny refined as a scanner would sample it (Loop
//! subdivision, twice: 58,784 triangles) and given a fine relief that no low-poly
//! can follow, as a stone statue's scan has. Made here, so that it is ours to ship;
//! `labs bake` takes any OBJ in its place.

use crate::geometry::{remesh::loop_subdivide, smooth_normals, MeshData};
use glam::{Vec2, Vec3};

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
