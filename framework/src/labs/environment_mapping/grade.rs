//! The lab's checks: each compares the student's record with the exact answer
//! of [`super::truth`] (f64, from the slides and GL's specification), and with
//! the reference's record only where the answer is the GPU's own (its cube
//! lookup, its rule at ties) or a picture.

use super::{cases, render, truth};
use crate::grading::memo::Memo;
use crate::grading::{compare_vectors, flat, scene_picture, Finding, Outcome};
use crate::lab::{Check, Verdict};
use glam::{DVec2, DVec3, Vec3};
use std::sync::Arc;

fn finite(got: &[f32], what: &str) -> Option<Finding> {
    let bad = got.iter().filter(|v| !v.is_finite()).count();
    (bad > 0).then(|| Finding::new(false, format!("{what}: {bad} values are NaN or infinite")))
}

/// Task 1a against `u - 2n(n·u)` in f64. The inputs have `|u| <= 2`: f32's
/// rounding of the three-term formula stays within 1e-6 of it; 1e-5 is allowed.
pub fn reflect(student: &Outcome) -> Finding {
    let got = student.get("r");
    if let Some(f) = finite(got, "reflect") {
        return f;
    }
    let cases = cases::reflect_cases();
    let exact = |sign: f64| {
        flat(cases.iter().map(|(u, n)| {
            let (u, n) = (u.as_dvec3(), n.as_dvec3());
            u - sign * 2.0 * n * n.dot(u)
        }))
    };
    let (ok, msg) = compare_vectors(&exact(1.0), got, 3, 1e-5, "r = u - 2n(n·u)");
    if ok || !compare_vectors(&exact(-1.0), got, 3, 1e-5, "").0 {
        return Finding::new(ok, msg);
    }
    Finding::new(
        false,
        format!("{msg}; it is u + 2n(n·u): the sign of the correction is the slide's minus"),
    )
}

/// Task 1b against `V⁻¹ reflect(normalize(p), normalize(n))` in f64, to 1e-4
/// (GLSL's `normalize` and `reflect` in f32 stay within a few 1e-7 of it on unit
/// vectors; the GPU's inverse square root is allowed its 2 ulp); with the typical
/// mistakes named.
pub fn world_reflection(student: &Outcome) -> Finding {
    let got = student.get("r");
    if let Some(f) = finite(got, "world_reflection") {
        return f;
    }
    let m = cases::view_to_world().as_dmat3();
    let cases = cases::view_cases();
    let expect = |to_world: bool, towards_eye: bool, unit_n: bool| {
        flat(cases.iter().map(|(p, n)| {
            let u = p.as_dvec3().normalize() * if towards_eye { -1.0 } else { 1.0 };
            let n = if unit_n {
                n.as_dvec3().normalize()
            } else {
                n.as_dvec3()
            };
            let r = crate::envmap::directions::reflect(u, n);
            if to_world {
                m * r
            } else {
                r
            }
        }))
    };
    let want = expect(true, false, true);
    let (ok, msg) = compare_vectors(&want, got, 3, 1e-4, "the world-space reflected vector");
    if ok {
        return Finding::new(true, msg);
    }
    let unit = got
        .chunks(3)
        .filter(|c| (Vec3::new(c[0], c[1], c[2]).length() - 1.0).abs() > 1e-3)
        .count();
    let hints = [
        (expect(false, false, true), "r is left in view space: take it back to world space with view_to_world, where the environment is stored"),
        (expect(true, true, true), "u goes from the point to the eye: the slide's u goes from the eye to the point"),
        (expect(true, false, false), "the interpolated normal is used as it is: normalise it first"),
    ];
    let hint = hints
        .iter()
        .find(|(w, _)| {
            let same_direction = w.chunks(3).zip(got.chunks(3)).all(|(a, b)| {
                let (a, b) = (Vec3::from_slice(a), Vec3::from_slice(b));
                a.normalize().dot(b.normalize_or_zero()) > 1.0 - 1e-6
            });
            same_direction
        })
        .map(|(_, h)| format!("; it looks like {h}"))
        .unwrap_or_else(|| {
            if unit > 0 {
                format!(
                    "; {unit} of {} results are not unit vectors: normalise u and n",
                    cases.len()
                )
            } else {
                String::new()
            }
        });
    Finding::new(false, format!("{msg}{hint}"))
}

/// Task 2a on unit directions away from `(0, 0, -1)`, where `m >= 0.02`: f32's
/// error in `rx / m` stays within 1e-6; 2e-5 is allowed.
pub fn sphere_map(student: &Outcome, key: &str, count: usize) -> Finding {
    let got = &student.get(key)[..(2 * count).min(student.get(key).len())];
    if let Some(f) = finite(got, "the sphere map's (s, t)") {
        return f;
    }
    let want: Vec<f32> = cases::directions()
        .iter()
        .take(count)
        .flat_map(|d| {
            truth::sphere_map(d.as_dvec3())
                .unwrap_or(DVec2::NAN)
                .as_vec2()
                .to_array()
        })
        .collect();
    Finding::from(compare_vectors(
        &want,
        got,
        2,
        2e-5,
        "(s, t) = (rx / m + 1/2, ry / m + 1/2), m = 2 sqrt(rx² + ry² + (rz + 1)²)",
    ))
}

/// Task 2a where `m` is 0 (or 0 in f32): finite, and on the rim, to 1e-3.
pub fn antipode(got: &[f32]) -> Finding {
    let cases = cases::antipode_cases();
    let bad: Vec<String> = cases
        .iter()
        .zip(got.chunks(2))
        .filter(|(_, st)| {
            let d = (glam::Vec2::new(st[0], st[1]) - 0.5).length();
            !(st[0].is_finite() && st[1].is_finite() && (d - 0.5).abs() <= 1e-3)
        })
        .map(|(r, st)| format!("r = {r:?} gives (s, t) = ({}, {})", st[0], st[1]))
        .collect();
    if got.len() != cases.len() * 2 || !bad.is_empty() {
        return Finding::new(false, format!(
                "{} of {} directions at (0, 0, -1), where m = 0, are not mapped to a point of the rim |(s, t) - (1/2, 1/2)| = 1/2 (every rim point is that direction): {}",
                bad.len().max(1),
                cases.len(),
                bad.join("; ")
            ));
    }
    Finding::new(
        true,
        format!(
            "all {} directions at (0, 0, -1) map to the rim",
            cases.len()
        ),
    )
}

/// Task 2b: the same checks as 2a's, on the GPU.
pub fn sphere_map_glsl(student: &Outcome) -> Finding {
    let n = cases::directions().len();
    let got = student.get("st");
    let found = sphere_map(student, "st", n);
    if !found.passed {
        return found;
    }
    let rim = antipode(got.get(2 * n..).unwrap_or_default());
    Finding::either(rim.passed, found.message, rim.message)
}

/// Task 2c on the texel centres of a 64² map: off the disc `None`; on it a unit
/// direction within 1e-4 of the exact one (f32 square roots near the rim).
pub fn sphere_map_inverse(student: &Outcome) -> Finding {
    let got = student.get("r");
    let grid = cases::inverse_grid();
    let (mut off_disc, mut wrong) = (0, 0);
    for (st, g) in grid.iter().zip(got.chunks(4)) {
        match truth::sphere_map_direction(st.as_dvec2()) {
            None if g[3] != 0.0 => off_disc += 1,
            Some(want) => {
                let d = DVec3::new(g[0] as f64, g[1] as f64, g[2] as f64);
                if g[3] == 0.0 || (d - want).length() > 1e-4 {
                    wrong += 1;
                }
            }
            None => {}
        }
    }
    if off_disc + wrong == 0 {
        return Finding::new(
            true,
            format!(
                "all {} texel centres give the right direction, or none off the disc",
                grid.len()
            ),
        );
    }
    Finding::new(false, format!(
            "{wrong} texel centres on the disc give no direction or not the unit r with sphere_map(r) = (s, t); {off_disc} off the disc give one (return None there)"
        ))
}

/// Task 2d against Heidrich & Seidel's map in f64: the map exactly, `(s, t)` to 2e-5.
pub fn dual_paraboloid(student: &Outcome) -> Finding {
    let got = student.get("st");
    if let Some(f) = finite(got, "dual_paraboloid") {
        return f;
    }
    let want: Vec<f32> = cases::directions()
        .into_iter()
        .chain([Vec3::X, Vec3::new(0.6, -0.8, 0.0)])
        .flat_map(|d| {
            let (face, st) = truth::dual_paraboloid(d.as_dvec3());
            [face as f32, st.x as f32, st.y as f32]
        })
        .collect();
    let faces = want
        .chunks(3)
        .zip(got.chunks(3))
        .filter(|(w, g)| w[0] != g[0])
        .count();
    if faces > 0 {
        return Finding::new(
            false,
            format!("{faces} directions are given the wrong map (0 for rz >= 0, 1 for rz < 0)"),
        );
    }
    Finding::from(compare_vectors(
        &want,
        got,
        3,
        2e-5,
        "(map, s, t) = (rz < 0, (r.xy / (1 + |rz|) + 1) / 2)",
    ))
}

/// Task 2e in f64, on directions of any length: `t` to 2e-5; `s` to 2e-5
/// modulo 1 (the seam, where 0 and 1 are the same longitude) and anything at
/// the poles, where it is undefined.
pub fn lat_long(student: &Outcome) -> Finding {
    let got = student.get("st");
    let cases = cases::lat_long_cases();
    if let Some(f) = finite(got, "lat_long") {
        return f;
    }
    let wrong: Vec<bool> = cases
        .iter()
        .zip(got.chunks(2))
        .map(|(d, g)| {
            let w = crate::envmap::directions::lat_long(d.as_dvec3());
            let ds = (g[0] as f64 - w.x).rem_euclid(1.0);
            let pole = d.x == 0.0 && d.z == 0.0;
            (g[1] as f64 - w.y).abs() > 2e-5 || (!pole && ds.min(1.0 - ds) > 2e-5)
        })
        .collect();
    let bad = wrong.iter().filter(|w| **w).count();
    let long = cases
        .iter()
        .zip(&wrong)
        .filter(|(d, w)| **w && (d.length() - 1.0).abs() > 1e-3)
        .count();
    let formula = "(1/2 + atan2(rx, -rz) / 2π, acos(ry / |r|) / π)";
    Finding::new(
        bad == 0,
        if bad == 0 {
            format!("all {} directions equal {formula}", cases.len())
        } else {
            format!(
                "{bad} of {} directions differ from {formula} by more than 2e-5 ({long} of them not of unit length)",
                cases.len()
            )
        },
    )
}

/// Task 3 against GL's table in f64: the face exactly, `(s, t)` to 1e-6 (one
/// f32 division and one addition).
pub fn cube_face(student: &Outcome) -> Finding {
    let got = student.get("face_st");
    if let Some(f) = finite(got, "cube_face") {
        return f;
    }
    let cases = cases::cube_cases();
    let want: Vec<(usize, DVec2)> = cases
        .iter()
        .map(|d| crate::envmap::directions::cube_face(d.as_dvec3()))
        .collect();
    let mut wrong_face = [0usize; 6];
    let mut wrong_st = [0usize; 6];
    for ((face, st), g) in want.iter().zip(got.chunks(3)) {
        if g[0] != *face as f32 {
            wrong_face[*face] += 1;
        } else if (g[1] as f64 - st.x).abs() > 1e-6 || (g[2] as f64 - st.y).abs() > 1e-6 {
            wrong_st[*face] += 1;
        }
    }
    let list = |counts: [usize; 6]| {
        counts
            .iter()
            .zip(crate::envmap::directions::FACES)
            .filter(|(n, _)| **n > 0)
            .map(|(n, f)| format!("{f} ({n})"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let (nf, ns) = (
        wrong_face.iter().sum::<usize>(),
        wrong_st.iter().sum::<usize>(),
    );
    if nf + ns == 0 {
        return Finding::new(
            true,
            format!(
                "all {} directions: face and (s, t) as GL's table",
                cases.len()
            ),
        );
    }
    let mut parts = vec![];
    if nf > 0 {
        parts.push(format!(
            "{nf} directions on the wrong face, by the face they belong to: {}",
            list(wrong_face)
        ));
    }
    if ns > 0 {
        parts.push(format!("{ns} on the right face with the wrong (s, t) (check sc, tc and their signs), by face: {}", list(wrong_st)));
    }
    Finding::new(
        false,
        format!("{} of {} wrong: {}", nf + ns, cases.len(), parts.join("; ")),
    )
}

/// Task 3 against the GPU's own lookup (the reference's record): at texel
/// centres, the face and texel `(floor(s N), floor(t N))`; at edges and corners,
/// a face the direction lies on (GL leaves the tie to the implementation).
pub fn cube_gpu(reference: &Outcome, student: &Outcome) -> (Finding, Finding) {
    let (centres, ties) = cases::texel_cases();
    let (gpu, got) = (reference.get("gpu"), student.get("student"));
    let total = centres.len() + ties.len();
    if gpu.len() != total * 3 || got.len() != total * 3 {
        let m = format!("expected {} values, got {}", total * 3, got.len());
        return (Finding::new(false, m.clone()), Finding::new(false, m));
    }
    // The GPU is checked too: at texel centres it must agree with GL's table.
    let n = cases::GPU_SIZE as f32;
    let texel = |g: &[f32]| {
        [
            g[0],
            (g[1] * n).floor().min(n - 1.0),
            (g[2] * n).floor().min(n - 1.0),
        ]
    };
    let disagree = centres
        .iter()
        .zip(gpu.chunks(3))
        .filter(|(d, g)| {
            let (face, st) = crate::envmap::directions::cube_face(d.as_dvec3());
            texel(&[face as f32, st.x as f32, st.y as f32]) != [g[0], g[1], g[2]]
        })
        .count();
    if disagree > 0 {
        let m = format!("the grader's GPU disagrees with GL's table at {disagree} texel centres (a grader problem: tell your instructor)");
        return (Finding::new(false, m.clone()), Finding::new(false, m));
    }
    let wrong = gpu
        .chunks(3)
        .zip(got.chunks(3))
        .take(centres.len())
        .filter(|(g, s)| texel(s) != [g[0], g[1], g[2]])
        .count();
    let texels = if wrong == 0 {
        Finding::new(
            true,
            format!(
                "all {} texel centres, on all six faces, read the texel the GPU reads",
                centres.len()
            ),
        )
    } else {
        Finding::new(false, format!("{wrong} of {} texel centres read another face or texel than the GPU's texture(samplerCube, r)", centres.len()))
    };
    // GL leaves a tie to the implementation: any face whose axis ties for the
    // largest |component| (with that component's sign) is right. The GPU's own
    // pick is one of them, or the probe's ties are not ties.
    let tied = |d: &Vec3| -> Vec<f32> {
        let m = d.abs().max_element();
        (0..3)
            .filter(|&k| d[k].abs() == m)
            .map(|k| (2 * k + usize::from(d[k] < 0.0)) as f32)
            .collect()
    };
    let gpu_off = ties
        .iter()
        .zip(gpu.chunks(3).skip(centres.len()))
        .filter(|(d, g)| !tied(d).contains(&g[0]))
        .count();
    if gpu_off > 0 {
        let m = format!("the grader's GPU picks a face a tie does not lie on for {gpu_off} directions (a grader problem: tell your instructor)");
        return (texels, Finding::new(false, m));
    }
    let tie_wrong: Vec<String> = ties
        .iter()
        .zip(got.chunks(3).skip(centres.len()))
        .filter(|(d, s)| !tied(d).contains(&s[0]))
        .map(|(d, s)| {
            let faces: Vec<&str> = tied(d).into_iter().map(face_name).collect();
            format!(
                "{d:?}: {} where it lies on {}",
                face_name(s[0]),
                faces.join(" and ")
            )
        })
        .collect();
    let tie = if tie_wrong.is_empty() {
        Finding::new(
            true,
            format!(
                "all {} directions on edges and corners pick a face they lie on",
                ties.len()
            ),
        )
    } else {
        Finding::new(false, format!(
                "{} of {} directions on the cube's edges and corners pick a face they do not lie on (a tie may go to any face whose axis ties for the largest |component|, with that component's sign); first: {}",
                tie_wrong.len(),
                ties.len(),
                tie_wrong[0]
            ))
    };
    (texels, tie)
}

fn face_name(f: f32) -> &'static str {
    crate::envmap::directions::FACES
        .get(f as usize)
        .copied()
        .unwrap_or("no face")
}

/// Task 4's tests and points, each a piece of the state the slide and the
/// handout name.
pub const UPLOAD_TESTS: [(&str, f64); 6] = [
    ("upload.face_order", 2.0),
    ("upload.float_format", 1.0),
    ("upload.filtering", 1.0),
    ("upload.wrap", 1.0),
    ("upload.mipmaps", 1.0),
    ("upload.seamless", 1.0),
];

/// Half floats keep 11 bits: values of 0 to 20 come back within 2^-11 of their size.
fn close(a: f32, b: f32) -> bool {
    (a - b).abs() <= 1e-3 * a.abs().max(1.0)
}

pub fn upload(student: &Outcome) -> Vec<Verdict> {
    let state = student.get("state");
    let at = |name: &str| {
        cases::UPLOAD_STATE
            .iter()
            .position(|s| *s == name)
            .and_then(|i| state.get(i).copied())
            .unwrap_or(0.0) as u32
    };
    let verdict = |i: usize, f: Finding| Verdict::of(UPLOAD_TESTS[i].0, f);
    if at("bound") != 1 {
        let m = "the texture returned cannot be bound to GL_TEXTURE_CUBE_MAP: it is not a cube map texture (glBindTexture(GL_TEXTURE_CUBE_MAP, tex) first, then one glTexImage2D per face)";
        return (0..UPLOAD_TESTS.len())
            .map(|i| verdict(i, Finding::new(false, m.into())))
            .collect();
    }
    let n = cases::UPLOAD_SIZE as usize;
    let faces = cases::upload_faces();
    let level0 = student.get("level0");
    let holds = |i: usize| -> Option<usize> {
        let got = level0.get(i * n * n * 3..(i + 1) * n * n * 3)?;
        faces
            .iter()
            .position(|f| f.iter().zip(got).all(|(a, b)| close(*a, *b)))
    };
    let misplaced: Vec<String> = (0..6)
        .filter(|&i| holds(i) != Some(i))
        .map(|i| match holds(i) {
            Some(j) => format!(
                "{} holds face {}",
                crate::envmap::directions::FACES[i],
                crate::envmap::directions::FACES[j]
            ),
            None => format!(
                "{} holds none of the faces",
                crate::envmap::directions::FACES[i]
            ),
        })
        .collect();
    let order = if misplaced.is_empty() {
        Finding::new(
            true,
            "each GL_TEXTURE_CUBE_MAP_POSITIVE_X + i holds face i, every texel kept".into(),
        )
    } else {
        Finding::new(false, format!("{} of 6 faces are not where they belong (GL_TEXTURE_CUBE_MAP_POSITIVE_X + i takes face i, in the order +X, -X, +Y, -Y, +Z, -Z, with its float values): {}", misplaced.len(), misplaced.join(", ")))
    };
    let format = at("internal_format");
    let floats = [glow::RGB16F, glow::RGBA16F, glow::RGB32F, glow::RGBA32F];
    let float_format = if floats.contains(&format) {
        Finding::new(
            true,
            format!("internal format 0x{format:04X}, a float format: the HDR values are kept"),
        )
    } else {
        Finding::new(false, format!("internal format 0x{format:04X} is not a float format (GL_RGB16F): an 8-bit or sRGB format clamps the environment's radiance to [0, 1]"))
    };
    let (min, mag) = (at("min_filter"), at("mag_filter"));
    let filtering = if min == glow::LINEAR_MIPMAP_LINEAR && mag == glow::LINEAR {
        Finding::new(true, "GL_LINEAR_MIPMAP_LINEAR and GL_LINEAR".into())
    } else {
        Finding::new(false, format!("filters 0x{min:04X} (min) and 0x{mag:04X} (mag): trilinear filtering is GL_TEXTURE_MIN_FILTER = GL_LINEAR_MIPMAP_LINEAR, GL_TEXTURE_MAG_FILTER = GL_LINEAR"))
    };
    let wraps: Vec<&str> = ["wrap_s", "wrap_t", "wrap_r"]
        .into_iter()
        .filter(|w| at(w) != glow::CLAMP_TO_EDGE)
        .collect();
    let wrap = if wraps.is_empty() {
        Finding::new(true, "GL_CLAMP_TO_EDGE on S, T and R".into())
    } else {
        Finding::new(
            false,
            format!(
                "{} not GL_CLAMP_TO_EDGE: a face's filter must not wrap to its opposite edge",
                wraps.join(", ")
            ),
        )
    };
    let level1 = student.get("level1");
    let h = n / 2;
    let box_ok = level0.len() == 6 * n * n * 3
        && (0..6).all(|f| {
            (0..h * h * 3).all(|k| {
                let (c, x, y) = (k % 3, (k / 3) % h, k / 3 / h);
                let src = &level0[f * n * n * 3..];
                let avg: f32 = [(0, 0), (1, 0), (0, 1), (1, 1)]
                    .iter()
                    .map(|(dx, dy)| src[((2 * y + dy) * n + 2 * x + dx) * 3 + c])
                    .sum::<f32>()
                    / 4.0;
                level1
                    .get(f * h * h * 3 + k)
                    .is_some_and(|v| (v - avg).abs() <= 0.02 * avg.abs().max(1.0))
            })
        });
    // The levels a lookup may read: from 0 to at least the 1×1 level.
    let top = cases::UPLOAD_SIZE.trailing_zeros();
    let (base, max) = (at("base_level"), at("max_level"));
    let mipmaps = if at("top_level_width") == 1 && box_ok && (base != 0 || max < top) {
        Finding::new(false, format!("the levels are made, but GL_TEXTURE_BASE_LEVEL {base} and GL_TEXTURE_MAX_LEVEL {max} keep a lookup from reading levels 0 to {top}: leave them at 0 and 1000"))
    } else if at("top_level_width") == 1 && box_ok {
        Finding::new(
            true,
            "levels 1 to 4 made (glGenerateMipmap), level 1 the average of level 0".into(),
        )
    } else {
        Finding::new(false, "the mipmap levels are missing or not the average of level 0: glGenerateMipmap(GL_TEXTURE_CUBE_MAP) after the six faces".into())
    };
    let seamless = if at("seamless") == 1 {
        Finding::new(true, "GL_TEXTURE_CUBE_MAP_SEAMLESS enabled".into())
    } else {
        Finding::new(false, "GL_TEXTURE_CUBE_MAP_SEAMLESS is not enabled: glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS), or each face's edge shows as a seam".into())
    };
    [order, float_format, filtering, wrap, mipmaps, seamless]
        .into_iter()
        .enumerate()
        .map(|(i, f)| verdict(i, f))
        .collect()
}

/// A scene: the picture against the reference's (FLIP, as every lab's), no
/// NaN pixel; per fragment, also against the exact picture of
/// [`truth::mirror_picture`] inside the silhouette, in 8-bit levels: within 1.5
/// times the reference's error plus a quarter level (the same mesh and map
/// give the same error up to rounding; a wrong lookup adds tens of levels).
pub fn scene(c: &Check, name: &str, with_truth: bool) -> (Finding, Option<Finding>) {
    let image = scene_picture(c, name);
    if !with_truth {
        return (image, None);
    }
    let errors = [c.reference, c.student].map(|o| truth_error(o, name));
    let f = match errors {
        [Some(r), Some(s)] => {
            let bound = 1.5 * r + 0.25;
            Finding::new(s <= bound, format!("mean error against the exact reflection {s:.2} levels of 255 inside the silhouette (the reference's {r:.2}; at most {bound:.2})"))
        }
        _ => Finding::new(false, "no image was rendered".into()),
    };
    (image, Some(f))
}

/// The exact picture of scene `name` at the probes' size, made once a process
/// (the reference's and the student's checks share it).
fn exact(name: &str) -> Option<Arc<Exact>> {
    static CACHE: Memo<String, Exact> = Memo::new();
    CACHE.get(name.to_string(), || {
        let scene = render::scene(name)?;
        let env = crate::envmap::Environment::named(scene.environment).ok()?;
        Some(truth::mirror_picture(
            &scene.surface(),
            &env,
            &scene.camera,
            cases::IMAGE_SIZE,
            scene.exposure,
        ))
    })
}

type Exact = (Vec<Vec3>, Vec<Option<DVec3>>);

/// The mean absolute difference, in 8-bit levels, between an outcome's picture
/// and the exact one, over pixels whose 3×3 neighbourhood the exact object
/// covers (the tessellated silhouette differs from the exact one).
pub fn truth_error(o: &Outcome, name: &str) -> Option<f64> {
    let img = o.images.get("image")?;
    let exact = exact(name)?;
    let (colour, hit) = (&exact.0, &exact.1);
    let (w, h) = cases::IMAGE_SIZE;
    let inside = |x: i64, y: i64| {
        x >= 0
            && y >= 0
            && x < w as i64
            && y < h as i64
            && hit[(y * w as i64 + x) as usize].is_some()
    };
    let (mut sum, mut count) = (0.0, 0usize);
    for y in 0..h as i64 {
        for x in 0..w as i64 {
            if !(-1..=1).all(|dy| (-1..=1).all(|dx| inside(x + dx, y + dy))) {
                continue;
            }
            let want = crate::envmap::sky::display(colour[(y * w as i64 + x) as usize]);
            let got = img.get_pixel(x as u32, (h as i64 - 1 - y) as u32).0;
            sum += (0..3)
                .map(|k| (want[k] as f64 - got[k] as f64).abs())
                .sum::<f64>()
                / 3.0;
            count += 1;
        }
    }
    (count > 0).then(|| sum / count as f64)
}
