//! Mesh processing a bake chain needs: vertices welded by position, edge-collapse
//! simplification (the `meshopt` crate, meshoptimizer), a UV atlas (the
//! `uvunwrap` crate, after xatlas), Loop subdivision, angle-weighted normals.

use super::{smooth_normals, MeshData};
use crate::progress::Progress;
use crate::{err, Result};
use glam::{Vec2, Vec3};
use std::collections::HashMap;

/// `m`'s vertices merged where their positions are equal (split normals and UV
/// seams aside): one surface for the simplifier and for the cage's normals.
/// Returns the positions, the triangles on them, and each vertex's new index.
pub fn weld(m: &MeshData) -> (Vec<Vec3>, Vec<u32>, Vec<u32>) {
    let mut at: HashMap<[u32; 3], u32> = HashMap::new();
    let mut positions = vec![];
    let remap: Vec<u32> = m
        .positions
        .iter()
        .map(|p| {
            *at.entry(p.to_array().map(f32::to_bits)).or_insert_with(|| {
                positions.push(*p);
                positions.len() as u32 - 1
            })
        })
        .collect();
    let indices = m
        .indices
        .iter()
        .flatten()
        .map(|&i| remap[i as usize])
        .collect();
    (positions, indices, remap)
}

/// A low-poly made by simplification, without UVs yet.
pub struct Simplified {
    pub mesh: MeshData,
    /// The simplifier's own estimate of how far the low-poly strays from the
    /// high-poly, in the meshes' units (meshoptimizer's `result_error`, absolute).
    pub error: f32,
}

/// `high` reduced towards `triangles` triangles by meshoptimizer's edge-collapse
/// simplifier (quadric error metrics, Garland and Heckbert 1997), with smooth
/// normals. It may stop above the target where a collapse would tear the mesh.
pub fn simplify(high: &MeshData, triangles: usize) -> Result<Simplified> {
    let (positions, indices, _) = weld(high);
    let points: Vec<[f32; 3]> = positions.iter().map(|p| p.to_array()).collect();
    let mut error = 0.0;
    let mut kept = meshopt::simplify_decoder(
        &indices,
        &points,
        triangles.max(1) * 3,
        f32::MAX,
        meshopt::SimplifyOptions::ErrorAbsolute,
        Some(&mut error),
    );
    if kept.is_empty() {
        return Err(err!(
            "the simplifier left no triangle of the {} it was given",
            indices.len() / 3
        ));
    }
    // Only the vertices the kept triangles use, in the order they first appear.
    let used: Vec<Vec3> = meshopt::optimize_vertex_fetch(&mut kept, &points)
        .into_iter()
        .map(Vec3::from)
        .collect();
    Ok(Simplified {
        mesh: MeshData {
            normals: smooth_normals(&used, &kept),
            uvs: vec![Vec2::ZERO; used.len()],
            positions: used,
            indices: kept.chunks(3).map(|t| [t[0], t[1], t[2]]).collect(),
            tangents: None,
        },
        error,
    })
}

/// `low` cut into charts and packed into one `size`² atlas, charts at least
/// `2 padding` texels apart (uvunwrap: segmentation by normal cones, least-squares
/// conformal maps, packing by shape, as xatlas does). Vertices are split along the
/// seams; each keeps its position and normal, so the surface and its shading are
/// unchanged.
pub fn unwrap(
    low: &MeshData,
    size: u32,
    padding: u32,
    progress: Option<&Progress>,
) -> Result<MeshData> {
    let indices: Vec<u32> = low.indices.iter().flatten().copied().collect();
    let points: Vec<[f32; 3]> = low.positions.iter().map(|p| p.to_array()).collect();
    let options = uvunwrap::Options {
        density: uvunwrap::Density::Auto { page_size: size },
        padding,
        ..Default::default()
    };
    // The bar counts the faces flattened, the stage that takes the time.
    if let Some(bar) = progress {
        bar.set_total(low.indices.len());
    }
    let atlas = uvunwrap::generate_with_progress(
        &[uvunwrap::MeshInput::new(&points, &indices)],
        &options,
        |p| {
            if let (Some(bar), uvunwrap::Stage::Parameterizing) = (progress, p.stage) {
                bar.advance(p.done.saturating_sub(bar.done()), "faces flattened");
            }
            true
        },
    )
    .map_err(|e| err!("cannot unwrap the low-poly: {e}"))?;
    if atlas.page_count != 1 {
        return Err(err!(
            "the charts need {} pages of {size}²: use a larger map or less padding",
            atlas.page_count
        ));
    }
    let m = &atlas.meshes[0];
    // The page is cropped to the rows it uses: its UVs span `height`, the map `size`.
    let scale = Vec2::new(atlas.width as f32, atlas.height as f32) / size as f32;
    let at = |v: &uvunwrap::OutputVertex| v.xref as usize;
    let out = MeshData {
        positions: m.vertices.iter().map(|v| low.positions[at(v)]).collect(),
        normals: m.vertices.iter().map(|v| low.normals[at(v)]).collect(),
        uvs: m
            .vertices
            .iter()
            .map(|v| Vec2::from(v.uv) * scale)
            .collect(),
        indices: m.indices.chunks(3).map(|t| [t[0], t[1], t[2]]).collect(),
        tangents: None,
    };
    out.validate("the unwrapped low-poly")?;
    Ok(out)
}

/// Unit vertex normals, each the mean of the face normals round the vertex
/// weighted by the face's angle there (Thürmer and Wüthrich 1998): unlike area
/// weights, independent of how a face is cut into triangles.
pub fn angle_weighted_normals(positions: &[Vec3], indices: &[u32]) -> Vec<Vec3> {
    let mut n = vec![Vec3::ZERO; positions.len()];
    for t in indices.chunks(3) {
        let p = [0, 1, 2].map(|k| positions[t[k] as usize]);
        let face = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
        for k in 0..3 {
            let (a, b) = (p[(k + 1) % 3] - p[k], p[(k + 2) % 3] - p[k]);
            n[t[k] as usize] += face * a.angle_between(b);
        }
    }
    n.into_iter().map(Vec3::normalize_or_zero).collect()
}

/// The length of `m`'s bounding box's diagonal.
pub fn diagonal(m: &MeshData) -> f32 {
    let (lo, hi) = m.positions.iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    (hi - lo).length()
}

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
