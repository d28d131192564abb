//! The lab's checks: each compares the student's record with the exact answer
//! that [`super::expect`] recorded with the reference's outcome (f64, from the
//! slides and GL's specification), with the reference's record itself where
//! the answer is the GPU's own (its cube lookup, its rule at ties, the state a
//! texture keeps) or a picture. No check computes an answer of its own.

use super::cases;
use crate::core::state::FLOAT_FORMATS;
use crate::grading::digests::{self, Pieces};
use crate::grading::{scene_picture, Finding, Outcome};
use crate::lab::{Check, Verdict};
use glam::{DVec3, Vec3};

fn no_truth(key: &str) -> Finding {
    Finding::new(false, crate::grading::no_truth(key))
}

fn finite(got: &[f32], what: &str) -> Option<Finding> {
    let bad = got.iter().filter(|v| !v.is_finite()).count();
    (bad > 0).then(|| Finding::new(false, format!("{what}: {bad} values are NaN or infinite")))
}

/// Task 1a against `u - 2n(n·u)` in f64. The inputs have `|u| <= 2`: f32's
/// rounding of the three-term formula stays within 1e-6 of it; 1e-5 is allowed.
pub fn reflect(reference: &Outcome, student: &Outcome) -> Finding {
    let got = student.get("r");
    if let Some(f) = finite(got, "reflect") {
        return f;
    }
    let (ok, msg) = reference.against_truth("r", got, 3, 1e-5, "r = u - 2n(n·u)");
    if ok || !reference.against_truth("plus", got, 3, 1e-5, "").0 {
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
pub fn world_reflection(reference: &Outcome, student: &Outcome) -> Finding {
    let got = student.get("r");
    if let Some(f) = finite(got, "world_reflection") {
        return f;
    }
    let (ok, msg) = reference.against_truth("r", got, 3, 1e-4, "the world-space reflected vector");
    if ok {
        return Finding::new(true, msg);
    }
    let unit = got
        .chunks(3)
        .filter(|c| (Vec3::new(c[0], c[1], c[2]).length() - 1.0).abs() > 1e-3)
        .count();
    let hints = [
        ("view_space", "r is left in view space: take it back to world space with view_to_world, where the environment is stored"),
        ("towards_eye", "u goes from the point to the eye: the slide's u goes from the eye to the point"),
        ("raw_normal", "the interpolated normal is used as it is: normalise it first"),
    ]
    .map(|(key, hint)| (reference.truth_f32(key), hint));
    let hint = hints
        .iter()
        .find(|(w, _)| {
            !w.is_empty()
                && w.len() == got.len()
                && w.chunks(3).zip(got.chunks(3)).all(|(a, b)| {
                    let (a, b) = (Vec3::from_slice(a), Vec3::from_slice(b));
                    a.normalize().dot(b.normalize_or_zero()) > 1.0 - 1e-6
                })
        })
        .map(|(_, h)| format!("; it looks like {h}"))
        .unwrap_or_else(|| {
            if unit > 0 {
                format!(
                    "; {unit} of {} results are not unit vectors: normalise u and n",
                    got.len() / 3
                )
            } else {
                String::new()
            }
        });
    Finding::new(false, format!("{msg}{hint}"))
}

/// Task 2a on unit directions away from `(0, 0, -1)`, where `m >= 0.02`: f32's
/// error in `rx / m` stays within 1e-6; 2e-5 is allowed.
pub fn sphere_map(reference: &Outcome, student: &Outcome) -> Finding {
    let count = reference.truth("st").len();
    let got = &student.get("st")[..count.min(student.get("st").len())];
    if let Some(f) = finite(got, "the sphere map's (s, t)") {
        return f;
    }
    Finding::from(reference.against_truth(
        "st",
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
pub fn sphere_map_glsl(reference: &Outcome, student: &Outcome) -> Finding {
    let found = sphere_map(reference, student);
    if !found.passed {
        return found;
    }
    let rim = antipode(
        student
            .get("st")
            .get(reference.truth("st").len()..)
            .unwrap_or_default(),
    );
    Finding::either(rim.passed, found.message, rim.message)
}

/// Task 2c on the texel centres of a 64² map: off the disc `None`; on it a unit
/// direction within 1e-4 of the exact one (f32 square roots near the rim).
pub fn sphere_map_inverse(reference: &Outcome, student: &Outcome) -> Finding {
    let got = student.get("r");
    let want = reference.truth("r");
    let texels = want.len() / 4;
    let (mut off_disc, mut wrong) = (0, 0);
    for (w, g) in want.chunks(4).zip(got.chunks(4)) {
        let on_disc = (w[0] == 1.0).then(|| DVec3::new(w[1], w[2], w[3]));
        match on_disc {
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
            format!("all {texels} texel centres give the right direction, or none off the disc"),
        );
    }
    Finding::new(false, format!(
            "{wrong} texel centres on the disc give no direction or not the unit r with sphere_map(r) = (s, t); {off_disc} off the disc give one (return None there)"
        ))
}

/// Task 2d against Heidrich & Seidel's map in f64: the map exactly, `(s, t)` to 2e-5.
pub fn dual_paraboloid(reference: &Outcome, student: &Outcome) -> Finding {
    let got = student.get("st");
    if let Some(f) = finite(got, "dual_paraboloid") {
        return f;
    }
    let want = reference.truth_f32("st");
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
    Finding::from(reference.against_truth(
        "st",
        got,
        3,
        2e-5,
        "(map, s, t) = (rz < 0, (r.xy / (1 + |rz|) + 1) / 2)",
    ))
}

/// Task 2e in f64, on directions of any length: `t` to 2e-5; `s` to 2e-5
/// modulo 1 (the seam, where 0 and 1 are the same longitude) and anything at
/// the poles, where it is undefined.
pub fn lat_long(reference: &Outcome, student: &Outcome) -> Finding {
    let got = student.get("st");
    let cases = cases::lat_long_cases();
    if let Some(f) = finite(got, "lat_long") {
        return f;
    }
    let want = reference.truth("st");
    if want.len() != 2 * cases.len() {
        return no_truth("st");
    }
    let wrong: Vec<bool> = cases
        .iter()
        .zip(want.chunks(2))
        .zip(got.chunks(2))
        .map(|((d, w), g)| {
            let ds = (g[0] as f64 - w[0]).rem_euclid(1.0);
            let pole = d.x == 0.0 && d.z == 0.0;
            (g[1] as f64 - w[1]).abs() > 2e-5 || (!pole && ds.min(1.0 - ds) > 2e-5)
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
pub fn cube_face(reference: &Outcome, student: &Outcome) -> Finding {
    let got = student.get("face_st");
    if let Some(f) = finite(got, "cube_face") {
        return f;
    }
    let want = reference.truth("face_st");
    if want.is_empty() {
        return no_truth("face_st");
    }
    let cases = want.len() / 3;
    let mut wrong_face = [0usize; 6];
    let mut wrong_st = [0usize; 6];
    for (w, g) in want.chunks(3).zip(got.chunks(3)) {
        let face = (w[0] as usize).min(5);
        if g[0] != face as f32 {
            wrong_face[face] += 1;
        } else if (g[1] as f64 - w[1]).abs() > 1e-6 || (g[2] as f64 - w[2]).abs() > 1e-6 {
            wrong_st[face] += 1;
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
            format!("all {cases} directions: face and (s, t) as GL's table"),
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
        format!("{} of {cases} wrong: {}", nf + ns, parts.join("; ")),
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
    let table = reference.truth_f32("table_texels");
    let disagree = table
        .chunks(3)
        .zip(gpu.chunks(3))
        .filter(|(t, g)| t != g)
        .count();
    if table.len() != centres.len() * 3 || disagree > 0 {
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

/// Task 4's state as the probe recorded it, `name` of [`cases::UPLOAD_STATE`]
/// (NaN where it was not read).
pub(super) fn upload_state(o: &Outcome, name: &str) -> f32 {
    cases::UPLOAD_STATE
        .iter()
        .position(|s| *s == name)
        .and_then(|i| o.get("state").get(i).copied())
        .unwrap_or(f32::NAN)
}

/// Whether task 4's texture could be bound as a cube map: no test has
/// anything to read otherwise.
pub(super) fn upload_bound(student: &Outcome) -> Result<(), Finding> {
    match upload_state(student, "bound") as u32 {
        1 => Ok(()),
        _ => Err(Finding::new(false, "the texture returned cannot be bound to GL_TEXTURE_CUBE_MAP: it is not a cube map texture (glBindTexture(GL_TEXTURE_CUBE_MAP, tex) first, then one glTexImage2D per face)".into())),
    }
}

/// Whether level 1 of the student's upload is the 2×2 box average of its
/// level 0 (what `glGenerateMipmap` makes), to 2 %.
pub(super) fn upload_box_average(student: &Outcome) -> bool {
    let n = cases::UPLOAD_SIZE as usize;
    let level0 = student.get("level0");
    let level1 = student.get("level1");
    let h = n / 2;
    level0.len() == 6 * n * n * 3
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
        })
}

/// Task 4's faces: the texels of each face against the faces the reference's
/// level 0 holds.
pub fn upload_faces(reference: &Outcome, student: &Outcome) -> Vec<Verdict> {
    if let Err(f) = upload_bound(student) {
        return vec![Verdict::of(UPLOAD_TESTS[0].0, f)];
    }
    let n = cases::UPLOAD_SIZE as usize;
    let faces = reference.get("level0");
    let level0 = student.get("level0");
    let holds = |i: usize| -> Option<usize> {
        let got = level0.get(i * n * n * 3..(i + 1) * n * n * 3)?;
        faces
            .chunks(n * n * 3)
            .position(|f| f.len() == got.len() && f.iter().zip(got).all(|(a, b)| close(*a, *b)))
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
    vec![Verdict::of(UPLOAD_TESTS[0].0, order)]
}

/// Task 4's pieces of state, for its digests ([`crate::grading::digests`]):
/// for each test of the texture's parameters, whether it is a cube map and
/// the parameters the full check (the trusted side's `upload_check`)
/// compares with the reference's, the internal format as whether it is a
/// float format, the levels as whether level 1 is level 0's average and the
/// top one reaches the 1×1 level.
pub fn upload_pieces(o: &Outcome) -> Vec<(&'static str, Pieces)> {
    let b = digests::flag;
    let with_bound = |more: Vec<(String, f32)>| -> Pieces {
        let bound = upload_state(o, "bound") as u32 == 1;
        std::iter::once(("whether the texture is a cube map".to_string(), b(bound)))
            .chain(more)
            .collect()
    };
    let raw = |names: &[&str]| {
        digests::named(
            names,
            |n| format!("the texture's {n}"),
            |n| upload_state(o, n),
        )
    };
    let format = upload_state(o, "internal_format") as u32;
    let top = cases::UPLOAD_SIZE.trailing_zeros();
    let mut levels = raw(&["top_level_width", "base_level"]);
    levels.push((
        "whether level 1 is the average of level 0".into(),
        b(upload_box_average(o)),
    ));
    levels.push((
        "whether the top level reaches the 1×1 level".into(),
        b(upload_state(o, "max_level") as u32 >= top),
    ));
    vec![
        (
            UPLOAD_TESTS[1].0,
            with_bound(vec![(
                "whether the internal format is a float format".into(),
                b(FLOAT_FORMATS.contains(&format)),
            )]),
        ),
        (
            UPLOAD_TESTS[2].0,
            with_bound(raw(&["min_filter", "mag_filter"])),
        ),
        (
            UPLOAD_TESTS[3].0,
            with_bound(raw(&["wrap_s", "wrap_t", "wrap_r"])),
        ),
        (UPLOAD_TESTS[4].0, with_bound(levels)),
        (UPLOAD_TESTS[5].0, with_bound(raw(&["seamless"]))),
    ]
}

/// A scene: the picture against the reference's (FLIP, as every lab's), no
/// NaN pixel; per fragment, also against the exact picture that
/// [`super::expect::exact_image`] recorded with the reference, inside the
/// silhouette, in 8-bit levels: within 1.5 times the reference's error plus a
/// quarter level (the same mesh and map give the same error up to rounding; a
/// wrong lookup adds tens of levels).
pub fn scene(c: &Check, name: &str, with_truth: bool) -> (Finding, Option<Finding>) {
    let image = scene_picture(c, name);
    if !with_truth {
        return (image, None);
    }
    let Some(exact) = c.reference.images.get("exact") else {
        return (image, Some(no_truth("exact")));
    };
    let errors = [c.reference, c.student].map(|o| truth_error(o, exact));
    let f = match errors {
        [Some(r), Some(s)] => {
            let bound = 1.5 * r + 0.25;
            Finding::new(s <= bound, format!("mean error against the exact reflection {s:.2} levels of 255 inside the silhouette (the reference's {r:.2}; at most {bound:.2})"))
        }
        _ => Finding::new(false, "no image was rendered".into()),
    };
    (image, Some(f))
}

/// The mean absolute difference, in 8-bit levels, between an outcome's picture
/// and the exact one over the pixels it covers (its opaque ones).
pub fn truth_error(o: &Outcome, exact: &image::RgbaImage) -> Option<f64> {
    let img = o.images.get("image")?;
    if img.dimensions() != exact.dimensions() {
        return None;
    }
    let (mut sum, mut count) = (0.0, 0usize);
    for (want, got) in exact.pixels().zip(img.pixels()) {
        if want.0[3] != 255 {
            continue;
        }
        sum += (0..3)
            .map(|k| (want.0[k] as f64 - got.0[k] as f64).abs())
            .sum::<f64>()
            / 3.0;
        count += 1;
    }
    (count > 0).then(|| sum / count as f64)
}
