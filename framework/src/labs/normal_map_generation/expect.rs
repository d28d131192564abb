//! The answers the lab's checks compare with, computed from the probes' cases
//! on the trusted side alone ([`crate::lab::Ran::expects`]): the code a
//! students' edition leaves out, its public cases' answers recorded instead.

use super::{cases, truth, Border, Convention, Kernel};
use glam::{Vec2, Vec3, Vec4};

/// Task 1a: each case's texel, for each border rule in [`cases::BORDERS`]' order.
pub fn heights() -> Vec<f64> {
    let f = cases::random_field(7, 5, 20);
    let mut v = vec![];
    for border in cases::BORDERS {
        for (x, y) in cases::height_at_cases() {
            let (x, y) = match border {
                Border::Wrap => (x.rem_euclid(7), y.rem_euclid(5)),
                Border::Clamp => (x.clamp(0, 6), y.clamp(0, 4)),
            };
            v.push(f.get(x as usize, y as usize) as f64);
        }
    }
    v
}

/// Task 1b on the wave field (wrapping): what `kernel` gives there exactly, per texel.
pub fn wave_gradients(kernel: Kernel) -> Vec<f64> {
    let w = cases::waves();
    (0..w.height)
        .flat_map(|y| (0..w.width).map(move |x| (x, y)))
        .flat_map(|(x, y)| w.discrete_gradient(x, y, kernel).to_array())
        .collect()
}

fn normal(g: Vec2, strength: f32, c: Convention) -> Vec3 {
    let n = Vec3::new(-strength * g.x, -strength * g.y, 1.0).normalize();
    match c {
        Convention::OpenGl => n,
        Convention::DirectX => Vec3::new(n.x, -n.y, n.z),
    }
}

/// Task 1c per case; `swapped`: with the other convention (the mistake a
/// check names).
pub fn tangent_normals(swapped: bool) -> Vec<f64> {
    cases::tangent_normal_cases()
        .iter()
        .flat_map(|&(g, st, c)| {
            let c = match (c, swapped) {
                (c, false) => c,
                (Convention::OpenGl, true) => Convention::DirectX,
                (Convention::DirectX, true) => Convention::OpenGl,
            };
            normal(g, st, c).to_array()
        })
        .map(f64::from)
        .collect()
}

/// Task 1d on the wave field, per map of [`cases::map_params`] and texel; NaN
/// where the exact normal does not hold (the borders under `Border::Clamp`).
pub fn wave_normals() -> Vec<f64> {
    let w = cases::waves();
    let mut v = vec![];
    for p in cases::map_params() {
        for y in 0..w.height {
            for x in 0..w.width {
                let interior = x > 0 && y > 0 && x + 1 < w.width && y + 1 < w.height;
                if p.border == Border::Clamp && !interior {
                    v.extend([f64::NAN; 3]);
                    continue;
                }
                let g = w.discrete_gradient(x, y, p.kernel).as_vec2();
                v.extend(
                    normal(g, p.strength, p.convention)
                        .to_array()
                        .map(f64::from),
                );
            }
        }
    }
    v
}

/// Task 2a's texels per triangle of [`cases::raster_cases`]: their count, then
/// `(x, y, distance inside in texels)` each ([`truth::raster`]).
pub fn raster() -> Vec<f64> {
    let (w, h) = cases::RASTER_SIZE;
    let mut v = vec![];
    for uv in cases::raster_cases() {
        let texels = truth::raster(uv, w, h);
        v.push(texels.len() as f64);
        for ((x, y), d) in texels {
            v.extend([x as f64, y as f64, d]);
        }
    }
    v
}

/// Task 2b per ray: `(hit, triangle, u, v, hit along +n alone)`, the hit's
/// fields 0 without one.
pub fn casts() -> Vec<f64> {
    let m = cases::ray_mesh();
    cases::cast_cases()
        .into_iter()
        .flat_map(|(p, n, cage)| {
            let front = m.bvh.intersect(p, n, cage).is_some() as u8 as f64;
            match truth::cast(&m.bvh, p, n, cage) {
                Some(h) => [1.0, h.triangle as f64, h.u as f64, h.v as f64, front],
                None => [0.0, 0.0, 0.0, 0.0, front],
            }
        })
        .collect()
}

/// Task 2c per hit: the interpolated normal, normalised.
pub fn hit_normals() -> Vec<f64> {
    let m = cases::ray_mesh();
    cases::hit_normal_cases(&m)
        .iter()
        .flat_map(|h| {
            let [a, b, c] = m.mesh.triangle(h.triangle as usize);
            let w = h.weights();
            (m.mesh.normals[a] * w.x + m.mesh.normals[b] * w.y + m.mesh.normals[c] * w.z)
                .normalize()
                .to_array()
        })
        .map(f64::from)
        .collect()
}

/// Task 2d per case; `renormalise` and `use_m` false: the mistakes a check names.
pub fn tangent_space(renormalise: bool, use_m: bool) -> Vec<f64> {
    cases::tangent_space_cases()
        .iter()
        .flat_map(|&(o, n, t): &(Vec3, Vec3, Vec4)| {
            let nn = if renormalise { n.normalize() } else { n };
            let tt = (t.truncate() - nn * nn.dot(t.truncate())).normalize();
            let b = if use_m { t.w } else { 1.0 } * nn.cross(tt);
            Vec3::new(tt.dot(o), b.dot(o), nn.dot(o)).to_array()
        })
        .map(f64::from)
        .collect()
}

/// Task 3's map ([`truth::dilated`]).
pub fn dilated_map() -> Vec<f64> {
    let (map, covered, w) = cases::dilate_case();
    let (want, _) = truth::dilated(&map, &covered, w, cases::DILATE_PASSES);
    want.iter()
        .flat_map(|v| v.to_array())
        .map(f64::from)
        .collect()
}

/// Task 3's coverage: 1 where a texel lies within [`cases::DILATE_PASSES`]
/// texels (Chebyshev distance) of a baked one.
pub fn dilated_coverage() -> Vec<f64> {
    let (_, cov, w) = cases::dilate_case();
    let h = cov.len() / w;
    let passes = cases::DILATE_PASSES as usize;
    (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| {
            let near = (y.saturating_sub(passes)..(y + passes + 1).min(h)).any(|ny| {
                (x.saturating_sub(passes)..(x + passes + 1).min(w)).any(|nx| cov[ny * w + nx])
            });
            near as u8 as f64
        })
        .collect()
}
