//! The answers the lab's checks compare with, computed from the probes' cases
//! on the trusted side alone ([`crate::lab::Ran::expects`]): the code a
//! students' edition leaves out, its public cases' answers recorded instead.

use super::truth::{self, Source};
use super::{cases, env, render};
use crate::grading::memo::Memo;
use glam::DVec2;
use std::sync::Arc;

/// Task 1a: each case's bits mirrored about the binary point, in f64.
pub fn radical_inverse() -> Vec<f64> {
    cases::radical_cases()
        .into_iter()
        .map(truth::radical_inverse)
        .collect()
}

/// Task 1b: `[l, pdf]` of each case.
pub fn phong() -> Vec<f64> {
    cases::phong_cases()
        .iter()
        .flat_map(|(u, s)| {
            let (l, p) = truth::phong(u.as_dvec2(), *s as f64);
            [l.x, l.y, l.z, p]
        })
        .collect()
}

/// Task 1c: `[l, pdf, v·h, D(h) cos θ_h]` of each case (the last, h's own
/// density, for the slip of a missing Jacobian).
pub fn ggx() -> Vec<f64> {
    cases::ggx_cases()
        .iter()
        .flat_map(|(u, a, v)| {
            let (l, p) = truth::ggx(u.as_dvec2(), *a as f64, v.as_dvec3());
            let h = (v.as_dvec3() + l).normalize_or_zero();
            let d = truth::ggx_d(h.z, *a as f64) * h.z;
            [l.x, l.y, l.z, p, v.as_dvec3().dot(h), d]
        })
        .collect()
}

/// Task 3a: `k / (n - 1)`, 0 for a single level.
pub fn roughness_of_level() -> Vec<f64> {
    cases::level_cases()
        .iter()
        .map(|&(k, n)| {
            if n > 1 {
                k as f64 / (n - 1) as f64
            } else {
                0.0
            }
        })
        .collect()
}

/// Task 1d: `(i/n, radical inverse of i)` of each case.
pub fn hammersley() -> Vec<f64> {
    cases::hammersley_cases()
        .iter()
        .flat_map(|&(i, n)| truth::hammersley(i, n).to_array())
        .collect()
}

/// Task 1e: `[l, pdf, v·h]` of each case.
pub fn lobe_sample() -> Vec<f64> {
    cases::lobe_cases()
        .iter()
        .flat_map(|(s, n, v)| {
            let lobe = cases::lobe_of(s.z);
            let (l, p) = truth::lobe_sample(
                DVec2::new(s.x as f64, s.y as f64),
                lobe,
                s.w as f64,
                n.as_dvec3(),
                v.as_dvec3(),
            );
            let h = (v.as_dvec3() + l).normalize_or_zero();
            [l.x, l.y, l.z, p, v.as_dvec3().dot(h)]
        })
        .collect()
}

/// Task 2 (and 4, `filtered`): the estimator on the same samples with the
/// probe's radiance, each case's radiance; a mirror case's is its one look-up
/// `radiance(2 (n·v) n - v, 0)`.
pub fn estimates(filtered: bool) -> Vec<f64> {
    cases::estimator_cases(filtered)
        .iter()
        .flat_map(|(n, v, s)| {
            let (n, v) = (n.as_dvec3(), v.as_dvec3());
            let want = if s.x == 0.0 {
                cases::probe_radiance(2.0 * n.dot(v) * n - v, 0.0)
            } else {
                truth::estimate(
                    n,
                    v,
                    s.x as f64,
                    cases::lobe_of(s.y),
                    s.z as u32,
                    s.w as f64,
                    cases::probe_radiance,
                )
            };
            want.to_array()
        })
        .collect()
}

/// Task 2's convergence: the lobe's integral of the probe's radiance over
/// every direction, at each of [`cases::converge_cases`].
pub fn converged() -> Vec<f64> {
    let faces = crate::envmap::directions::cube_faces_of(128, |d| {
        cases::probe_radiance(d.as_dvec3(), 0.0).as_vec3()
    });
    let source = Source::new(128, &faces);
    cases::converge_cases()
        .iter()
        .flat_map(|(n, v, s)| {
            source
                .integrate(n.as_dvec3(), v.as_dvec3(), s.x as f64, cases::lobe_of(s.y))
                .to_array()
        })
        .collect()
}

/// Task 3c: `[value, face, inside, value at roughness · levels]` of each case:
/// the value `10 · lod + 5` at `lod = roughness · (levels - 1)`, the face `r`
/// points into, 1 where the coarser level's footprint stays a texel inside it,
/// and the slip's value.
pub fn lookup() -> Vec<f64> {
    cases::lookup_cases()
        .iter()
        .flat_map(|(r, s)| {
            let lod = s.x as f64 * (s.y as f64 - 1.0);
            let top = cases::LOOKUP_LEVELS as f64 - 1.0;
            let slip = 10.0 * (s.x as f64 * s.y as f64).min(top) + 5.0;
            let (face, st) = crate::envmap::directions::cube_face(r.as_dvec3());
            let side = (16u32 >> (lod.ceil() as u32).min(cases::LOOKUP_LEVELS - 1)) as f64;
            let inside =
                (st * side).min_element() >= 1.0 && (st * side).max_element() <= side - 1.0;
            [
                10.0 * lod + 5.0,
                face as f64,
                f64::from(u8::from(inside)),
                slip,
            ]
        })
        .collect()
}

/// Task 4: the filtered level of each case.
pub fn fis_lod() -> Vec<f64> {
    cases::fis_cases()
        .iter()
        .map(|c| truth::fis_lod(c.x as f64, c.y as u32, c.z as f64))
        .collect()
}

/// Task 5: `[t, roughness, k]` of each case: `refract(-v, n, 1/ior)` (or the
/// reflection past the critical angle), the lobe's roughness there, and the
/// radicand `k`, near 0 of which f32 cannot decide.
pub fn refraction() -> Vec<f64> {
    cases::refraction_cases()
        .iter()
        .flat_map(|(v, n, s)| {
            let (vd, nd, eta) = (v.as_dvec3(), n.as_dvec3(), 1.0 / s.x as f64);
            let c = vd.dot(nd);
            let k = 1.0 - eta * eta * (1.0 - c * c);
            let roughness = s.y as f64;
            let (t, r) = if k < 0.0 {
                (2.0 * c * nd - vd, roughness)
            } else {
                (
                    -eta * vd + (eta * c - k.max(0.0).sqrt()) * nd,
                    roughness * ((1.0 - eta).abs() / 2.0).sqrt(),
                )
            };
            [t.x, t.y, t.z, r, k]
        })
        .collect()
}

/// The source of a scene, as the truth reads it.
fn scene_source(scene: &render::Scene) -> Option<Arc<Source>> {
    static SOURCES: Memo<(&'static str, u32), Source> = Memo::new();
    SOURCES.get((scene.environment, scene.source_size), || {
        let (faces, _) = env::faces(scene.environment, scene.source_size).ok()?;
        Some(Source::new(scene.source_size, &faces))
    })
}

/// A prefiltering scene's quadrature, level after level, then the relative
/// error's floor (a thousandth of the source's mean radiance).
pub fn prefiltered(scene: &render::Scene) -> Option<Vec<f64>> {
    let source = scene_source(scene)?;
    let levels = truth::prefiltered(&source, scene.levels, scene.lobe);
    let mut v: Vec<f64> = levels.iter().flatten().map(|x| *x as f64).collect();
    v.push(source.mean_radiance() * 1e-3);
    Some(v)
}

/// A sampling scene's pixels: the quadrature of the true, view-dependent lobe
/// times the exposure, `[1, radiance]` where the sphere covers the pixel,
/// `[0, 0, 0, 0]` elsewhere.
pub fn pixels(scene: &render::Scene) -> Option<Vec<f64>> {
    let source = scene_source(scene)?;
    let pixels: Vec<(u32, u32)> = cases::truth_pixels().collect();
    let wanted = truth::parallel_map(pixels.len(), |i| {
        let (x, y) = pixels[i];
        truth::sphere_at(&scene.camera, cases::IMAGE_SIZE, x, y, 0.2).map(|(n, v)| {
            source.integrate(n, v, scene.roughness as f64, scene.lobe) * scene.exposure as f64
        })
    });
    Some(
        wanted
            .iter()
            .flat_map(|w| match w {
                Some(w) => [1.0, w.x, w.y, w.z],
                None => [0.0; 4],
            })
            .collect(),
    )
}

/// What a scene's check compares with: its prefiltered quadrature or its
/// pixels' (see [`prefiltered`], [`pixels`]).
pub fn scene(name: &str) -> Option<Vec<f64>> {
    let scene = render::scene(name)?;
    match scene.prefilters() {
        true => prefiltered(&scene),
        false => pixels(&scene),
    }
}
