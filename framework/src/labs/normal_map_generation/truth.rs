//! The ground truth of the bake: the bumpy sphere's analytic normals (the
//! angular error against them is the checks', `grade::angles`);
//! the handout's rules for the cast and the dilation, written here from the
//! handout, not taken from the solution crate.

use super::meshes;
use glam::{DVec3, Vec3};

/// The true normal of the bumpy sphere along each texel's ray, for the reference's
/// record (`rays`: origin and unit direction per texel, `Vec3::ZERO` where uncovered).
pub fn truth(rays: &[(Vec3, Vec3)], reach: f64) -> Vec<f32> {
    let s = meshes::BumpySphere::default();
    rays.iter()
        .flat_map(|&(p, n)| {
            if n == Vec3::ZERO {
                return [0.0; 3];
            }
            s.hit(p, n, reach)
                .map(|q: DVec3| s.normal(q).as_vec3().to_array())
                .unwrap_or([0.0; 3])
        })
        .collect()
}

/// Task 2b's rule: the nearer of the hits along `+n` and `-n` within `cage`,
/// the one along `+n` on a tie (the framework's BVH finds each).
pub fn cast(bvh: &crate::cpu::Bvh, p: Vec3, n: Vec3, cage: f32) -> Option<crate::cpu::Hit> {
    match (bvh.intersect(p, n, cage), bvh.intersect(p, -n, cage)) {
        (Some(f), Some(b)) if b.t < f.t => Some(b),
        (Some(f), _) => Some(f),
        (None, b) => b,
    }
}

/// Task 3's rule, in f64: `passes` rounds; each, every texel not covered with
/// covered texels among its 8 neighbours inside the map takes their normalised
/// mean and becomes covered, reading only what the previous rounds left.
pub fn dilated(
    map: &[Vec3],
    covered: &[bool],
    width: usize,
    passes: u32,
) -> (Vec<Vec3>, Vec<bool>) {
    let h = covered.len() / width.max(1);
    let (mut m, mut c) = (map.to_vec(), covered.to_vec());
    for _ in 0..passes {
        let (pm, pc) = (m.clone(), c.clone());
        for y in 0..h {
            for x in 0..width {
                let i = y * width + x;
                if pc[i] {
                    continue;
                }
                let mut sum = DVec3::ZERO;
                let mut any = false;
                for (dx, dy) in (-1i64..=1).flat_map(|dy| (-1i64..=1).map(move |dx| (dx, dy))) {
                    let (nx, ny) = (x as i64 + dx, y as i64 + dy);
                    if (dx, dy) == (0, 0)
                        || nx < 0
                        || ny < 0
                        || nx >= width as i64
                        || ny >= h as i64
                    {
                        continue;
                    }
                    let j = ny as usize * width + nx as usize;
                    if pc[j] {
                        sum += pm[j].as_dvec3();
                        any = true;
                    }
                }
                if any {
                    m[i] = sum.normalize_or_zero().as_vec3();
                    c[i] = true;
                }
            }
        }
    }
    (m, c)
}

/// Task 2a's rule, exactly: the texels of a `width × height` map whose centres
/// lie inside the UV triangle, edges included, either winding; none without area.
/// The inputs are f32, so each coordinate times the map size is a dyadic
/// rational: scaled by 2^40 it is an integer, and the edge tests are exact in
/// i128. Each texel comes with its distance inside the triangle in texels
/// (0 exactly on an edge), so that a check can let an f32 implementation round
/// either way where a centre lies within a hair of an edge, and nowhere else.
pub fn raster(uv: [glam::Vec2; 3], width: u32, height: u32) -> Vec<((u32, u32), f64)> {
    const ONE: f64 = (1u64 << 40) as f64;
    let fixed = |v: f32, n: u32| (v as f64 * n as f64 * ONE).round() as i128;
    let p: Vec<(i128, i128)> = uv
        .iter()
        .map(|q| (fixed(q.x, width), fixed(q.y, height)))
        .collect();
    let cross = |o: (i128, i128), a: (i128, i128), b: (i128, i128)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let area = cross(p[0], p[1], p[2]);
    if area == 0 {
        return vec![];
    }
    let sign = area.signum();
    let (lo_x, hi_x) = (
        p.iter().map(|q| q.0).min().unwrap(),
        p.iter().map(|q| q.0).max().unwrap(),
    );
    let (lo_y, hi_y) = (
        p.iter().map(|q| q.1).min().unwrap(),
        p.iter().map(|q| q.1).max().unwrap(),
    );
    let texel = |v: i128, n: u32| ((v as f64 / ONE).floor() as i64).clamp(0, n as i64 - 1);
    let mut out = vec![];
    for y in texel(lo_y, height)..=texel(hi_y, height) {
        for x in texel(lo_x, width)..=texel(hi_x, width) {
            let c = ((2 * x as i128 + 1) << 39, (2 * y as i128 + 1) << 39);
            let inside = (0..3)
                .map(|i| {
                    let (a, b) = (p[i], p[(i + 1) % 3]);
                    let e = cross(a, b, c) * sign;
                    let len = (((b.0 - a.0) as f64).powi(2) + ((b.1 - a.1) as f64).powi(2)).sqrt();
                    e as f64 / len / ONE
                })
                .fold(f64::INFINITY, f64::min);
            out.push(((x as u32, y as u32), inside));
        }
    }
    out
}
