//! The answers the lab's checks compare with, computed from the probes' cases
//! on the trusted side alone ([`crate::lab::Ran::expects`]): the code a
//! students' edition leaves out, its public cases' answers recorded instead.

use super::cases;
use glam::Vec3;

/// Task 2: each face's `(T, B)` added at each of its corners, in f64.
pub fn sums() -> Vec<f64> {
    let (n, tris, frames) = cases::per_vertex_case();
    let mut want = vec![[0f64; 6]; n];
    for (tri, f) in tris.iter().zip(&frames) {
        let Some((t, b)) = f else { continue };
        for &v in tri {
            let add = [t.x, t.y, t.z, b.x, b.y, b.z];
            for (w, a) in want[v as usize].iter_mut().zip(add) {
                *w += a as f64;
            }
        }
    }
    want.into_iter().flatten().collect()
}

/// Task 4a: the cases are built with `B = ±(N × T)`, the sign alternating.
pub fn handedness() -> Vec<f64> {
    (0..cases::frame_cases().len())
        .map(|i| if i % 2 == 0 { 1.0 } else { -1.0 })
        .collect()
}

/// Task 4b: `m (N × T')` in f64, with the alternating `m` the probe passes.
pub fn bitangents() -> Vec<f64> {
    cases::frame_cases()
        .iter()
        .enumerate()
        .flat_map(|(i, (t, _, n))| {
            let m = if i % 2 == 0 { 1.0 } else { -1.0 };
            (n.as_dvec3().cross(t.as_dvec3()) * m).to_array()
        })
        .collect()
}

/// Task 5a: `(n + 1) / 2 · 255` before rounding, per channel, in f64.
pub fn levels() -> Vec<f64> {
    cases::encode_cases()
        .iter()
        .flat_map(|n| n.to_array())
        .map(|c| (c as f64 + 1.0) / 2.0 * 255.0)
        .collect()
}

/// Task 5b: `normalize(code / 255 * 2 - 1)`, as the GLSL computes it (in f32).
pub fn decoded() -> Vec<f64> {
    cases::decode_codes()
        .iter()
        .flat_map(|c| {
            (Vec3::from_array(c.map(f32::from)) / 255.0 * 2.0 - 1.0)
                .normalize()
                .to_array()
        })
        .map(f64::from)
        .collect()
}

/// Task 6: the slide's steps 3-7, or one of them left out (`renormalise`: step
/// 3; `use_m`: the handedness of step 4; `to_view`: step 7), as the GLSL
/// computes them (in f32).
pub fn shading(renormalise: bool, use_m: bool, to_view: bool) -> Vec<f64> {
    let m = cases::shading_normal_matrix();
    cases::shading_cases()
        .iter()
        .flat_map(|(n, t, texel)| {
            let (nn, tt) = if renormalise {
                (n.normalize(), t.truncate().normalize())
            } else {
                (*n, t.truncate())
            };
            let b = if use_m { t.w } else { 1.0 } * nn.cross(tt);
            let d = (*texel * 2.0 - 1.0).normalize();
            let obj = tt * d.x + b * d.y + nn * d.z;
            (if to_view { (m * obj).normalize() } else { d }).to_array()
        })
        .map(f64::from)
        .collect()
}

/// Task 6 with one step left out, by the key of [`super::grade::SLIPS`].
pub fn slip(key: &str) -> Vec<f64> {
    match key {
        "slip.renormalise" => shading(false, true, true),
        "slip.handedness" => shading(true, false, true),
        "slip.to_view" => shading(true, true, false),
        _ => unreachable!("no slip `{key}`"),
    }
}
