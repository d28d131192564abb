//! The answers the lab's checks compare with, computed from the probes' cases
//! on the trusted side alone ([`crate::lab::Ran::expects`]): the code a
//! students' edition leaves out, its public cases' answers recorded instead.

use super::{cases, render, truth};
use glam::{DVec3, Vec3};

/// `[x, y, z, 1]` for a vector, `[0, 0, 0, 0]` for none, as the probes record
/// a task that may have no result.
fn maybe(t: Option<DVec3>) -> [f64; 4] {
    match t {
        Some(t) => [t.x, t.y, t.z, 1.0],
        None => [0.0; 4],
    }
}

/// The radicand `1 + (w - i)(w + i)` of each of [`cases::refract_cases`], in
/// f64: where it is near 0, f32 cannot tell refraction from total internal
/// reflection, and the tolerance on `t` grows as it shrinks.
pub fn radicands() -> Vec<f64> {
    cases::refract_cases()
        .into_iter()
        .map(cases::radicand)
        .collect()
}

/// Task 1a: Bec's `t` in f64 on [`cases::refract_cases`]; with `inverted`,
/// the slip `i = n₂/n₁` (Bec's with `1/i`).
pub fn bec(inverted: bool) -> Vec<f64> {
    cases::refract_cases()
        .iter()
        .flat_map(|(v, n, i)| {
            let i = if inverted { 1.0 / *i as f64 } else { *i as f64 };
            maybe(truth::bec(v.as_dvec3(), n.as_dvec3(), i))
        })
        .collect()
}

/// Task 1a where `i = 1` (the same medium on both sides): `t = -v`, which
/// f64's radicand `1 + (w - 1)(w + 1)` may round below 0 at grazing incidence.
pub fn same_medium() -> Vec<f64> {
    cases::refract_cases()
        .iter()
        .filter(|c| c.2 == 1.0)
        .flat_map(|(v, _, _)| (-v.as_dvec3()).to_array())
        .collect()
}

/// Task 2 past the critical angle: the mirror direction `reflect(-v, n)` of
/// each of [`cases::refract_cases`].
pub fn mirror() -> Vec<f64> {
    cases::refract_cases()
        .iter()
        .flat_map(|(v, n, _)| truth::reflect(-v.as_dvec3(), n.as_dvec3()).to_array())
        .collect()
}

/// Task 3a (`schlick`) or 3b on [`cases::fresnel_cases`], in f64.
pub fn fresnel(schlick: bool) -> Vec<f64> {
    cases::fresnel_cases()
        .iter()
        .map(|&(c, n1, n2)| {
            let (c, a, b) = (c as f64, n1 as f64, n2 as f64);
            match schlick {
                true => truth::schlick(c, a, b),
                false => truth::fresnel(c, a, b),
            }
        })
        .collect()
}

/// 1 for each of [`cases::fresnel_cases`] past the critical angle, else 0.
pub fn past_critical() -> Vec<f64> {
    cases::fresnel_cases()
        .iter()
        .map(|&(c, n1, n2)| {
            let none = truth::cos_transmitted(c as f64, n1 as f64, n2 as f64).is_none();
            f64::from(u8::from(none))
        })
        .collect()
}

/// Task 3c: `mix(refracted, reflected, F)`, `F` Schlick's with the cosine
/// clamped to [0, 1], on [`cases::mix_cases`].
pub fn mix() -> Vec<f64> {
    cases::mix_cases()
        .iter()
        .flat_map(|(reflected, refracted, p)| {
            let f = truth::schlick((p.x as f64).clamp(0.0, 1.0), p.y as f64, p.z as f64);
            (refracted.as_dvec3() * (1.0 - f) + reflected.as_dvec3() * f).to_array()
        })
        .collect()
}

/// What task 4 computes at each of [`cases::one_cases`]: `v = -normalize(p)`,
/// `n` normalised and turned to `v`'s side, `i = 1 / ior`.
fn one_frame((p, n, ior): (Vec3, Vec3, f32)) -> (DVec3, DVec3, f64) {
    let v = -p.as_dvec3().normalize();
    let raw = n.as_dvec3().normalize();
    let n = if raw.dot(v) < 0.0 { -raw } else { raw };
    (v, n, 1.0 / ior as f64)
}

/// Task 4: Bec's `t` (every case refracts: it enters a denser medium), or
/// one of the typical slips: `"ior"`, `i = ior`; `"towards"`, `v` from the
/// eye; `"towards_flipped"`, that and the normal turned the other way.
pub fn one_interface(slip: Option<&str>) -> Vec<f64> {
    cases::one_cases()
        .into_iter()
        .flat_map(|case| {
            let (v, n, i) = one_frame(case);
            maybe(match slip {
                None => truth::bec(v, n, i),
                Some("ior") => truth::bec(v, n, 1.0 / i),
                Some("towards") => truth::bec(-v, n, i),
                Some(_) => truth::bec(-v, -n, i),
            })
        })
        .collect()
}

/// The exact back face of the probe's sphere at each texel of the target
/// (rows bottom up): `[2, -z]` where the texel's ray meets it, `[1, 0]` where
/// it misses, `[0, 0]` where it grazes it (within 3% of the radius, where the
/// 64×32 mesh's silhouette differs).
pub fn back_faces() -> Vec<f64> {
    let (w, h) = cases::BACK_SIZE;
    let inverse = cases::back_projection().inverse();
    let c = cases::BACK_CENTRE.as_dvec3();
    (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .flat_map(|(x, y)| {
            let ndc = glam::Vec2::new(
                (x as f32 + 0.5) / w as f32 * 2.0 - 1.0,
                (y as f32 + 0.5) / h as f32 * 2.0 - 1.0,
            );
            let far = inverse * ndc.extend(1.0).extend(1.0);
            let d = (far.truncate() / far.w).as_dvec3().normalize();
            let closest = (c - d * d.dot(c)).length();
            if (closest - 1.0).abs() < 0.03 {
                [0.0, 0.0]
            } else if closest > 1.0 {
                [1.0, 0.0]
            } else {
                let s = d.dot(c) + (1.0 - closest * closest).sqrt();
                [2.0, -(d * s).z]
            }
        })
        .collect()
}

/// The march probe's `outside(q)` on the CPU, as `refraction/back.glsl` has it.
fn outside(buffer: &[f32], q: Vec3) -> bool {
    if q.z >= 0.0 {
        return true;
    }
    let c = cases::march_projection() * q.extend(1.0);
    let uv = glam::Vec2::new(c.x, c.y) / c.w * 0.5 + 0.5;
    if uv.x < 0.0 || uv.y < 0.0 || uv.x > 1.0 || uv.y > 1.0 {
        return true;
    }
    let n = cases::MARCH_BUFFER as i32;
    let (x, y) = ((uv.x * n as f32) as i32, (uv.y * n as f32) as i32);
    let (x, y) = (x.clamp(0, n - 1), y.clamp(0, n - 1));
    let depth = buffer[((y * n + x) * 4 + 3) as usize];
    depth == 0.0 || -q.z >= depth
}

/// The march of the handout on the CPU: `(a, b)` or `None`.
pub fn march_cpu(
    buffer: &[f32],
    p: Vec3,
    t: Vec3,
    len: f32,
    steps: u32,
    refinements: u32,
) -> Option<(f32, f32)> {
    let step = len / steps as f32;
    let mut a = 0.0;
    for k in 1..=steps {
        let mut b = k as f32 * step;
        if outside(buffer, p + t * b) {
            for _ in 0..refinements {
                let m = 0.5 * (a + b);
                if outside(buffer, p + t * m) {
                    b = m;
                } else {
                    a = m;
                }
            }
            return Some((a, b));
        }
        a = b;
    }
    None
}

/// Task 5b: the handout's `(a, b)` of each of [`cases::march_cases`] over the
/// probe's buffer, `(-1, -1)` where no step leaves.
pub fn march() -> Vec<f64> {
    let buffer = cases::march_buffer();
    cases::march_cases()
        .iter()
        .flat_map(|(p, t, plan)| {
            match march_cpu(&buffer, *p, *t, plan.x, plan.y as u32, plan.z as u32) {
                Some((a, b)) => [a as f64, b as f64],
                None => [-1.0, -1.0],
            }
        })
        .collect()
}

/// Task 5c on [`cases::exit_cases`]: `n = -normalize(nb)` turned to `v = -t`'s
/// side, `i = ior`: `[radicand, code, x, y, z]`, Bec's `t₂` with code 1, or
/// past the critical angle `reflect(t, n)` with code 2.
pub fn exits() -> Vec<f64> {
    cases::exit_cases()
        .iter()
        .flat_map(|(t, nb, ior)| {
            let (t, ior) = (t.as_dvec3(), *ior as f64);
            let mut n = -nb.as_dvec3().normalize();
            if n.dot(-t) < 0.0 {
                n = -n;
            }
            let w = ior * (-t).dot(n);
            let k2 = 1.0 + (w - ior) * (w + ior);
            let (want, code) = match truth::bec(-t, n, ior) {
                Some(t2) => (t2, 1.0),
                None => (truth::reflect(t, n), 2.0),
            };
            [k2, code, want.x, want.y, want.z]
        })
        .collect()
}

/// The ray-traced paths of scene `name` at the probes' exit pixels:
/// `[class, first, exit]` a pixel (`class` 1 where the two-interface method
/// can follow the path, [`truth::Class::Clean`], 0 for another path, -1 where
/// the ray misses the object).
pub fn traces(name: &str) -> Option<Vec<f64>> {
    let scene = render::scene(name)?;
    let body = truth::Body::mesh(scene.shape.mesh().ok()?);
    let traces = truth::traces(
        &body,
        &scene.camera,
        cases::IMAGE_SIZE,
        scene.ior as f64,
        cases::exit_pixels(),
    );
    Some(
        traces
            .iter()
            .flat_map(|t| match t {
                None => [-1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
                Some(t) => {
                    let clean = f64::from(u8::from(t.class == truth::Class::Clean));
                    let (f, e) = (t.first, t.exit);
                    [clean, f.x, f.y, f.z, e.x, e.y, e.z]
                }
            })
            .collect(),
    )
}
