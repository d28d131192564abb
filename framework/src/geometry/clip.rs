//! A mesh cut by a plane on the CPU (Sutherland-Hodgman on each triangle): the
//! independent reference for what `gl_ClipDistance` removes on the GPU.

use super::MeshData;
use glam::{Vec2, Vec3, Vec4};

/// The part of `mesh` where `plane.xyz · p + plane.w >= 0`. Triangles across the
/// plane are cut, new vertices interpolated (normals renormalised); the rest are
/// kept or dropped whole. Tangents are not kept.
pub fn clip_by_plane(mesh: &MeshData, plane: Vec4) -> MeshData {
    let d = |p: Vec3| plane.truncate().dot(p) + plane.w;
    let mut out = MeshData::default();
    let mut push = |p: Vec3, n: Vec3, uv: Vec2| {
        out.positions.push(p);
        out.normals.push(n);
        out.uvs.push(uv);
        out.positions.len() as u32 - 1
    };
    let mut tris = vec![];
    for t in &mesh.indices {
        let v: Vec<(Vec3, Vec3, Vec2, f32)> = t
            .iter()
            .map(|&i| {
                let i = i as usize;
                let p = mesh.positions[i];
                (p, mesh.normals[i], mesh.uvs[i], d(p))
            })
            .collect();
        // The polygon's corners on the kept side, and where its edges cross.
        let mut poly = vec![];
        for k in 0..3 {
            let (a, b) = (v[k], v[(k + 1) % 3]);
            if a.3 >= 0.0 {
                poly.push((a.0, a.1, a.2));
            }
            if (a.3 >= 0.0) != (b.3 >= 0.0) {
                let s = a.3 / (a.3 - b.3);
                poly.push((
                    a.0.lerp(b.0, s),
                    a.1.lerp(b.1, s).normalize_or_zero(),
                    a.2.lerp(b.2, s),
                ));
            }
        }
        if poly.len() < 3 {
            continue;
        }
        let ids: Vec<u32> = poly.iter().map(|&(p, n, uv)| push(p, n, uv)).collect();
        for k in 1..ids.len() - 1 {
            tris.push([ids[0], ids[k], ids[k + 1]]);
        }
    }
    out.indices = tris;
    out
}
