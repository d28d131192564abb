//! The answers the lab's checks compare with, computed from the probes' cases
//! on the trusted side alone ([`crate::lab::Ran::expects`]): the code a
//! students' edition leaves out, its public cases' answers recorded instead.

use super::{cases, truth};
use crate::envmap::directions;
use glam::{DVec2, DVec3, Vec3};

/// Task 1a: `u - 2n(n·u)` in f64; with `sign` -1, the slip `u + 2n(n·u)`.
pub fn reflect(sign: f64) -> Vec<f64> {
    cases::reflect_cases()
        .iter()
        .flat_map(|(u, n)| {
            let (u, n) = (u.as_dvec3(), n.as_dvec3());
            (u - sign * 2.0 * n * n.dot(u)).to_array()
        })
        .collect()
}

/// Task 1b: `V⁻¹ reflect(normalize(p), normalize(n))` in f64, or one of the
/// typical slips: left in view space, `u` towards the eye, `n` not normalised.
pub fn world_reflection(to_world: bool, towards_eye: bool, unit_n: bool) -> Vec<f64> {
    let m = cases::view_to_world().as_dmat3();
    cases::view_cases()
        .iter()
        .flat_map(|(p, n)| {
            let u = p.as_dvec3().normalize() * if towards_eye { -1.0 } else { 1.0 };
            let n = if unit_n {
                n.as_dvec3().normalize()
            } else {
                n.as_dvec3()
            };
            let r = directions::reflect(u, n);
            if to_world { m * r } else { r }.to_array()
        })
        .collect()
}

/// The slips of task 1b the check names, each with its recorded key.
pub const WORLD_SLIPS: [(&str, (bool, bool, bool)); 3] = [
    ("view_space", (false, false, true)),
    ("towards_eye", (true, true, true)),
    ("raw_normal", (true, false, false)),
];

/// Task 2a on [`cases::directions`], every one away from `(0, 0, -1)`.
pub fn sphere_map() -> Vec<f64> {
    cases::directions()
        .iter()
        .flat_map(|d| {
            // The cases keep m >= 0.02; a map of none would fail every answer.
            truth::sphere_map(d.as_dvec3())
                .unwrap_or(DVec2::splat(-1.0))
                .to_array()
        })
        .collect()
}

/// Task 2c on [`cases::inverse_grid`]: `(1, r)` on the disc, `(0, 0, 0, 0)` off it.
pub fn sphere_map_direction() -> Vec<f64> {
    cases::inverse_grid()
        .iter()
        .flat_map(|st| match truth::sphere_map_direction(st.as_dvec2()) {
            Some(r) => [1.0, r.x, r.y, r.z],
            None => [0.0; 4],
        })
        .collect()
}

/// Task 2d: Heidrich & Seidel's `(map, s, t)` in f64.
pub fn dual_paraboloid() -> Vec<f64> {
    cases::dual_paraboloid_cases()
        .iter()
        .flat_map(|d| {
            let (face, st) = truth::dual_paraboloid(d.as_dvec3());
            [face as f64, st.x, st.y]
        })
        .collect()
}

/// Task 2e: `(s, t)` in f64.
pub fn lat_long() -> Vec<f64> {
    cases::lat_long_cases()
        .iter()
        .flat_map(|d| directions::lat_long(d.as_dvec3()).to_array())
        .collect()
}

/// Task 3: GL's face table, `(face, s, t)` in f64.
pub fn cube_face() -> Vec<f64> {
    cases::cube_cases()
        .iter()
        .flat_map(|d| face_st(*d))
        .collect()
}

/// The texel `(face, x, y)` of GL's table at the probe's texel centres, in a
/// map of [`cases::GPU_SIZE`]: what the grader's GPU must read there.
pub fn table_texels() -> Vec<f64> {
    let n = cases::GPU_SIZE as f64;
    let texel = |v: f64| (v * n).floor().min(n - 1.0);
    cases::texel_cases()
        .0
        .iter()
        .flat_map(|d| {
            let [face, s, t] = face_st(*d);
            [face, texel(s), texel(t)]
        })
        .collect()
}

fn face_st(d: Vec3) -> [f64; 3] {
    let (face, st) = directions::cube_face(d.as_dvec3());
    [face as f64, st.x, st.y]
}

/// The exact picture of a scene at the probes' size (GL's row order), each
/// pixel's colour where the exact surface is hit.
pub fn mirror_picture(name: &str) -> Option<(Vec<Vec3>, Vec<Option<DVec3>>)> {
    let scene = super::render::scene(name)?;
    let env = crate::envmap::Environment::named(scene.environment).ok()?;
    Some(truth::mirror_picture(
        &scene.surface(),
        &env,
        &scene.camera,
        cases::IMAGE_SIZE,
        scene.exposure,
    ))
}

/// [`mirror_picture`] as the scene checks compare with it: the exact colour in
/// display levels, opaque where the exact object covers the pixel's 3×3
/// neighbourhood (the tessellated silhouette differs from the exact one),
/// transparent elsewhere; rows top down, as the frames' pictures.
pub fn exact_image(name: &str) -> Option<image::RgbaImage> {
    let (colour, hit) = mirror_picture(name)?;
    let (w, h) = cases::IMAGE_SIZE;
    let (wi, hi) = (w as i64, h as i64);
    let inside = |x: i64, y: i64| {
        x >= 0 && y >= 0 && x < wi && y < hi && hit[(y * wi + x) as usize].is_some()
    };
    Some(image::RgbaImage::from_fn(w, h, |x, row| {
        let y = hi - 1 - row as i64;
        let covered = (-1..=1).all(|dy| (-1..=1).all(|dx| inside(x as i64 + dx, y + dy)));
        let [r, g, b] = crate::envmap::sky::display(colour[(y * wi + x as i64) as usize]);
        image::Rgba([r, g, b, if covered { 255 } else { 0 }])
    }))
}
