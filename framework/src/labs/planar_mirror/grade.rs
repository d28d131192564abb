//! The planar_mirror lab's tests: the matrices against their invariants and the
//! framework's own Householder form; the stencil buffer read back against the
//! mirror's coverage; flat-coloured probes for what leaks where; the frames
//! against the solution's and against the CPU-mirrored reference.

use super::cases;
use super::passes::{PROBE_BEHIND, PROBE_REFLECTED};
use crate::core::state::enum_name;
use crate::core::GlState;
use crate::grading::{compare_vectors, image_test, Finding, Outcome};
use crate::lab::Verdict;
use glam::{Mat4, Vec3, Vec4};
use std::path::Path;

/// Matrix tolerances. Entries are below 4 (|p| <= √3, the translation is
/// 2 (p·n) n): f32 rounding of the products leaves a few 1e-7; 2e-6 is ten ulps
/// of the largest entry. The frame form is worse near `n = -Y`: its rotation must
/// take `n` to +Y exactly, and is built from the axis `n × y`, whose length
/// `sin θ` goes to 0 there; its error grows as `1 / sin θ`, and so does its
/// tolerance (the direct form keeps [`MATRIX_TOL`] everywhere).
pub const MATRIX_TOL: f32 = 2e-6;

/// The frame form's tolerance for the unit normal `n`.
pub fn frame_tolerance(n: Vec3) -> f32 {
    MATRIX_TOL / n.cross(Vec3::Y).length().max(1e-3)
}

/// Against the CPU-mirrored reference: the same triangles, cut by the plane on the
/// CPU instead of by the clip distance on the GPU, and the tint blended in f32
/// instead of by the blend unit: a few pixels along the cut and one 8-bit level
/// over the mirror. The solution measures FLIP means of 0.002-0.005 and a 99th
/// percentile of 0.039 on the three scenes; the bounds are twice and more.
pub const CPU_FLIP_MEAN_MAX: f32 = 0.01;
pub const CPU_FLIP_P99_MAX: f32 = 0.1;

fn stencil_test_names(s: &str) -> [String; 3] {
    [
        "stencil.mask_only_mirror",
        "stencil.no_leak",
        "clip.wall_not_reflected",
    ]
    .map(|t| format!("{t}.{s}"))
}

/// The stencil probe's tests on scene `s`: the stencil is the mirror's coverage,
/// nothing leaks out of it, nothing behind the plane is reflected.
pub fn stencil_tests(s: &str) -> Vec<(String, f64)> {
    stencil_test_names(s)
        .into_iter()
        .zip([2.0, 1.0, 1.0])
        .collect()
}

/// The image probe's tests on scene `s`: the frame against the solution's, and
/// where the mirror shows against the CPU reference.
pub fn image_tests(s: &str) -> Vec<(String, f64)> {
    let mut v = vec![crate::lab::test(&format!("image.{s}"), 1.0)];
    if cases::MIRROR_SCENES.contains(&s) {
        v.push(crate::lab::test(&format!("image.cpu_reference.{s}"), 1.0));
    }
    v
}

/// The state probe's tests: the GL state of the mirror's and the reflected
/// passes, and after them.
pub fn state_tests() -> Vec<(String, f64)> {
    vec![
        crate::lab::test("state.mirror_pass", 1.0),
        crate::lab::test("state.reflected_pass", 2.0),
        crate::lab::test("state.restored", 1.0),
    ]
}

fn mat(c: &[f32]) -> Mat4 {
    Mat4::from_cols_slice(&c[..16])
}

/// How `m` fails to be the reflection about the plane through `p` whose
/// Householder form is `want`, if it does.
fn reflection_problem(m: Mat4, p: Vec3, want: Mat4, tol: f32) -> Option<&'static str> {
    let close = |a: Mat4, b: Mat4| a.abs_diff_eq(b, tol);
    if !m.is_finite() {
        return Some("not finite");
    }
    if !m.row(3).abs_diff_eq(Vec4::W, tol) {
        return Some("its last row is not (0, 0, 0, 1)");
    }
    let l = glam::Mat3::from_mat4(m);
    if !glam::Mat4::from_mat3(l.transpose() * l).abs_diff_eq(Mat4::IDENTITY, tol) {
        return Some("its linear part is not orthogonal");
    }
    if (l.determinant() + 1.0).abs() > tol {
        return Some("its determinant is not -1 (a reflection reverses orientation)");
    }
    if !close(m * m, Mat4::IDENTITY) {
        return Some("M·M is not the identity");
    }
    if !m.transform_point3(p).abs_diff_eq(p, tol * 4.0) {
        return Some("it moves the point p of the mirror");
    }
    if !close(m, want) {
        return Some("it differs from I - 2nnᵀ with translation 2(p·n)n");
    }
    None
}

/// Task 1a: `F⁻¹ S(1,-1,1) F` on every plane. At `n = -Y` every rotation
/// taking `n` to +Y (a half turn about any horizontal axis) gives the same M,
/// so any correct matrix passes there; `None` there is this lab's convention
/// for an implementation that does not choose one, and passes too.
pub fn by_frame(r: &Outcome, s: &Outcome) -> Finding {
    let cases = cases::plane_cases();
    let got = s.get("by_frame");
    if let Some(f) = Finding::miscounted("values", cases.len() * 17, got.len()) {
        return f;
    }
    let want = householders(r, cases.len());
    let mut bad = vec![];
    for (i, (((n, p), c), w)) in cases.iter().zip(got.chunks(17)).zip(want).enumerate() {
        match (c[0] > 0.5, *n == -Vec3::Y) {
            (false, true) => {}
            (false, false) => bad.push(format!(
                "case {i}, n = {n:.3}: None, though the rotation exists"
            )),
            (true, _) => {
                if let Some(why) = reflection_problem(mat(&c[1..]), *p, w, frame_tolerance(*n)) {
                    bad.push(format!("case {i}, n = {n:.3}: {why}"));
                }
            }
        }
    }
    reflection_verdict(&bad, "F⁻¹ S(1,-1,1) F", cases.len())
}

/// Task 1b: `I - 2nnᵀ` with translation `2(p·n)n` on every plane.
pub fn direct(r: &Outcome, s: &Outcome) -> Finding {
    let cases = cases::plane_cases();
    let got = s.get("direct");
    if let Some(f) = Finding::miscounted("values", cases.len() * 16, got.len()) {
        return f;
    }
    let bad: Vec<String> = cases
        .iter()
        .zip(got.chunks(16))
        .zip(householders(r, cases.len()))
        .enumerate()
        .filter_map(|(i, (((n, p), c), w))| {
            reflection_problem(mat(c), *p, w, MATRIX_TOL)
                .map(|why| format!("case {i}, n = {n:.3}: {why}"))
        })
        .collect();
    reflection_verdict(&bad, "I - 2nnᵀ, 2(p·n)n", cases.len())
}

/// The Householder form per plane, from the trusted side's answers (NaN
/// matrices where a recording holds fewer: they match nothing).
fn householders(r: &Outcome, planes: usize) -> Vec<Mat4> {
    let t = r.truth_f32("householder");
    (0..planes)
        .map(|i| {
            t.get(i * 16..(i + 1) * 16)
                .map_or(Mat4::NAN, Mat4::from_cols_slice)
        })
        .collect()
}

fn reflection_verdict(bad: &[String], what: &str, cases: usize) -> Finding {
    let ok = bad.is_empty();
    let msg = if ok {
        format!("{what}: all {cases} planes give an M with an orthogonal linear part, det -1, M·M = I, M p = p, equal to the direct form (tolerance {MATRIX_TOL})")
    } else {
        format!(
            "{what}: {} of {cases} planes wrong{}",
            bad.len(),
            bad.first()
                .map(|b| format!("; first, {b}"))
                .unwrap_or_default(),
        )
    };
    Finding::new(ok, msg)
}

pub fn reflected_view(r: &Outcome, s: &Outcome) -> Finding {
    let got = s.get("views");
    let (ok, msg) = r.against_truth("views", got, 16, 1e-5, "view · M");
    let hint = if !ok && r.against_truth("slip.swapped", got, 16, 1e-5, "").0 {
        "; it is M · view: the point must be mirrored first, then seen (view · M)"
    } else {
        ""
    };
    Finding::new(ok, format!("{msg}{hint}"))
}

pub fn clip_plane(r: &Outcome, s: &Outcome) -> Finding {
    let want = r.truth_f32("planes");
    let (ok, msg) = compare_vectors(&want, s.get("planes"), 4, 1e-5, "(n, -n·p)");
    let flipped: Vec<f32> = want.iter().map(|v| -v).collect();
    let hint = if !ok && compare_vectors(&flipped, s.get("planes"), 4, 1e-5, "").0 {
        "; its sign is the other way: the reflected side (where the camera is) must be positive"
    } else {
        ""
    };
    Finding::new(ok, format!("{msg}{hint}"))
}

pub fn clip_distance(r: &Outcome, s: &Outcome) -> Finding {
    r.against_truth(
        "distances",
        s.get("distances"),
        1,
        1e-5,
        "mirror_clip_distance = dot(plane, vec4(p, 1))",
    )
    .into()
}

/// Task 4 against the counts computed on the CPU: each pixel's number of
/// covering quads, and 255 after 300 copies drawn nearer and nearer (each passes
/// its depth test; among the 12 quads some lie behind others and fail it: both
/// must count).
pub fn counter(r: &Outcome, s: &Outcome) -> Finding {
    let copies = super::playground::counter_quads().1;
    let want = r.truth("counts");
    let got = s.get("counts");
    if let Some(f) = Finding::miscounted("pixels", want.len(), got.len()) {
        return f;
    }
    let (mut under, mut over) = (0, 0);
    for (w, g) in want.iter().zip(got) {
        under += ((*g as f64) < *w) as usize;
        over += (*g as f64 > *w) as usize;
    }
    let many = s.get("many").first().copied().unwrap_or(-1.0);
    let mut why = vec![];
    if under > 0 {
        why.push(format!("{under} pixels count fewer quads than cover them (a quad behind another fails the depth test: that is dpfail)"));
    }
    if over > 0 {
        why.push(format!("{over} pixels count more"));
    }
    if many != 255.0 {
        why.push(format!("after {copies} quads a pixel holds {many}, not 255 (INCR_WRAP goes back to 0 after 255; INCR stops there)"));
    }
    let ok = why.is_empty();
    let msg = if ok {
        format!(
            "the stencil counts the quads on all {} pixels, and stops at 255 after {copies}",
            want.len()
        )
    } else {
        why.join("; ")
    };
    Finding::new(ok, msg)
}

/// The student's stencil and probe pictures against the mirror's coverage from the
/// reference's record (framework code only, like the CPU image of `images`).
pub fn stencil(scene: &str, r: &Outcome, s: &Outcome) -> Vec<Verdict> {
    let names = stencil_test_names(scene);
    let (Some(st), Some(cover), Some(probe)) = (
        s.images.get("stencil"),
        r.images.get("coverage"),
        s.images.get("probe"),
    ) else {
        let v = Finding::new(false, "the probe made no images".to_string());
        return names
            .into_iter()
            .map(|n| Verdict::of(n, v.clone()))
            .collect();
    };
    let (mut missing, mut extra, mut other) = (0, 0, 0);
    let (mut leaked, mut behind) = (0, 0);
    for ((a, c), p) in st.pixels().zip(cover.pixels()).zip(probe.pixels()) {
        let inside = c[0] > 127;
        match (inside, a[0]) {
            (true, 1) | (false, 0) => {}
            (true, 0) => missing += 1,
            (false, 1) => extra += 1,
            _ => other += 1,
        }
        let rgb = [p[0], p[1], p[2]];
        leaked += (!inside && (rgb == PROBE_REFLECTED || rgb == PROBE_BEHIND)) as usize;
        behind += (rgb == PROBE_BEHIND) as usize;
    }
    let total = cover.pixels().filter(|c| c[0] > 127).count();
    // Nothing leaks out of a reflection that is not drawn at all: both tests
    // below also need the reflected scene in the mirror, on at least half the
    // pixels where the solution's shows. Measured on the catalogue: masks off or
    // the mirror's depth written leave 0 to 2 of 453-1723; the front faces left
    // GL_CCW (the state test's and the pictures' business) still show 76-82 %.
    let shown_in = |img: &image::RgbaImage| {
        img.pixels()
            .zip(cover.pixels())
            .filter(|(p, c)| c[0] > 127 && [p[0], p[1], p[2]] == PROBE_REFLECTED)
            .count()
    };
    let want = r.images.get("probe").map_or(0, shown_in);
    let shown = shown_in(probe);
    let shows = shown * 2 >= want;
    let not_shown = if shows {
        String::new()
    } else {
        format!("; but the reflected scene shows on {shown} of the mirror's pixels only, the solution's on {want} (at least half must): draw it where the stencil is 1, colour and depth written")
    };
    let findings = [
        Finding::new(missing + extra + other == 0 && total > 0, format!("{scene}: when the reflected pass starts, the stencil is 1 on {} of the mirror's {total} pixels; {extra} pixels outside it are 1, {other} hold another value", total - missing)),
        Finding::new(leaked == 0 && shows, format!("{scene}: {leaked} pixels of the reflected scene (drawn flat in this probe) outside the mirror: the stencil test must pass only where the stencil is 1{not_shown}")),
        Finding::new(behind == 0 && shows, format!("{scene}: {behind} pixels of what lies behind the mirror's plane (the wall, the sphere behind it; drawn green here) show in the reflection: enable GL_CLIP_DISTANCE0 for the reflected pass, with the plane positive on the reflecting side{not_shown}")),
    ];
    names
        .into_iter()
        .zip(findings)
        .map(|(n, f)| Verdict::of(n, f))
        .collect()
}

pub fn images(scene: &str, r: &Outcome, s: &Outcome, out: &Path) -> Vec<Verdict> {
    let base = format!("image_{scene}");
    let mut v = vec![Verdict::of(
        format!("image.{scene}"),
        image_test(&base, r, s, out, crate::grading::SOLUTION_FLIP_MAX),
    )];
    if cases::MIRROR_SCENES.contains(&scene) {
        // The reference side's CPU image: made by framework code only.
        let cpu = Outcome {
            images: r
                .images
                .get("cpu")
                .map(|i| [("image".to_string(), i.clone())].into())
                .unwrap_or_default(),
            ..Default::default()
        };
        let found = image_test(
            &format!("{base}_cpu"),
            &cpu,
            s,
            out,
            (CPU_FLIP_MEAN_MAX, CPU_FLIP_P99_MAX),
        );
        v.push(Verdict::of(
            format!("image.cpu_reference.{scene}"),
            Finding {
                message: format!("against the scene mirrored on the CPU: {}", found.message),
                ..found
            },
        ));
    }
    v
}

/// How the stencil state `s` differs from the reference's `want` (the slide's
/// `glStencilFunc(func, 1, 255)` and `glStencilOp(ops)`, the test enabled), in words.
fn stencil_differs(s: &GlState, want: &GlState) -> Vec<String> {
    let mut v = vec![];
    if s.stencil_test != want.stencil_test {
        v.push("GL_STENCIL_TEST is not enabled".into());
    }
    // GL keeps the mask to the stencil's 8 bits: 0xFF and ~0 are the same mask.
    if s.stencil_func != want.stencil_func
        || s.stencil_ref != want.stencil_ref
        || s.stencil_value_mask & 0xFF != want.stencil_value_mask & 0xFF
    {
        v.push(format!(
            "the stencil test is not glStencilFunc({}, {}, {})",
            enum_name(want.stencil_func),
            want.stencil_ref,
            want.stencil_value_mask & 0xFF
        ));
    }
    if s.stencil_ops != want.stencil_ops {
        let ops: Vec<String> = want.stencil_ops.iter().map(|o| enum_name(*o)).collect();
        v.push(format!(
            "the stencil operations are not glStencilOp({})",
            ops.join(", ")
        ));
    }
    v
}

/// The masks of `s` against the reference's, in words.
fn masks_differ(s: &GlState, want: &GlState) -> Vec<String> {
    let mut v = vec![];
    if s.color_mask != want.color_mask {
        v.push(match want.color_mask {
            [false, false, false, false] => {
                "colour is written (glColorMask is not all GL_FALSE)".into()
            }
            [true, true, true, true] => {
                "a colour channel is not written (glColorMask is not all GL_TRUE)".into()
            }
            m => format!("glColorMask is not {m:?}"),
        });
    }
    if s.depth_mask != want.depth_mask {
        v.push(match want.depth_mask {
            false => "depth is written (glDepthMask is not GL_FALSE)".into(),
            true => "depth is not written (glDepthMask is not GL_TRUE)".into(),
        });
    }
    v
}

/// The state the mirror's polygon needs: the slide's stencil function and
/// operations, neither colour nor depth written.
fn mirror_differs(s: &GlState, want: &GlState) -> Vec<String> {
    [stencil_differs(s, want), masks_differ(s, want)].concat()
}

/// The state the reflected pass needs: the rendering alone cannot show all of it
/// (llvmpipe applies a written `gl_ClipDistance` even with `GL_CLIP_DISTANCE0`
/// disabled, against the specification).
fn reflected_differs(s: &GlState, want: &GlState) -> Vec<String> {
    let mut v = vec![];
    if s.clip_distance0 != want.clip_distance0 {
        v.push("GL_CLIP_DISTANCE0 is not enabled".to_string());
    }
    if s.front_face != want.front_face {
        v.push(format!(
            "the front faces are not {} (M reverses the winding)",
            enum_name(want.front_face)
        ));
    }
    [v, stencil_differs(s, want), masks_differ(s, want)].concat()
}

/// What the sequence should have turned back off or back on: the state the
/// reference's sequence leaves, the one every frame starts from.
fn left_differs(now: &GlState, want: &GlState) -> Vec<String> {
    let mut v = vec![];
    for (on, should, name) in [
        (now.stencil_test, want.stencil_test, "GL_STENCIL_TEST"),
        (now.clip_distance0, want.clip_distance0, "GL_CLIP_DISTANCE0"),
        (now.blend, want.blend, "GL_BLEND"),
        (now.depth_test, want.depth_test, "GL_DEPTH_TEST"),
    ] {
        if on != should {
            let left = if should { "disabled" } else { "enabled" };
            v.push(format!("{name} is left {left}"));
        }
    }
    if now.front_face != want.front_face {
        v.push(format!(
            "glFrontFace is left {} (the reflected pass only needs it)",
            enum_name(now.front_face)
        ));
    }
    if now.depth_mask != want.depth_mask {
        let left = if now.depth_mask {
            "GL_TRUE"
        } else {
            "GL_FALSE"
        };
        v.push(format!("glDepthMask is left {left}"));
    }
    if now.color_mask != want.color_mask {
        v.push("glColorMask is left with a channel off".into());
    }
    v
}

type Differs = fn(&GlState, &GlState) -> Vec<String>;

/// The sequence's GL state: when the mirror's polygon is drawn, during the
/// reflected pass, and after it, each against the reference's at the same
/// moment (its record).
pub fn state(r: &Outcome, s: &Outcome) -> Vec<Verdict> {
    let states = |key: &str| {
        (
            GlState::from_numbers(r.get(key)),
            GlState::from_numbers(s.get(key)),
        )
    };
    let drawn = |i: usize| s.get("draws").get(i).copied().unwrap_or(0.0) > 0.0;
    // One pass's state: its call made, and nothing wrong when it was.
    let pass =
        |test: &str, (key, draw): (&str, usize), call: &str, differs: Differs, right: &str| {
            let (found, message) = match (states(key), drawn(draw)) {
                ((None, _), _) => (false, crate::grading::no_truth(key)),
                (_, false) | ((_, None), _) => (false, format!("{call} was never called")),
                ((Some(want), Some(got)), true) => {
                    let wrong = differs(&got, &want);
                    match wrong.is_empty() {
                        true => (true, right.to_string()),
                        false => (
                            false,
                            format!("when {call} is called, {}", wrong.join("; ")),
                        ),
                    }
                }
            };
            Verdict::of(test, Finding::new(found, message))
        };
    let restored = match states("state_left") {
        (Some(want), Some(now)) => {
            let left = left_differs(&now, &want);
            Finding::new(
                left.is_empty(),
                if left.is_empty() {
                    "the sequence leaves the GL state as it found it".into()
                } else {
                    format!("after your sequence: {}", left.join("; "))
                },
            )
        }
        (None, _) => Finding::new(false, crate::grading::no_truth("state_left")),
        (_, None) => Finding::new(false, "no state was read after your sequence".into()),
    };
    vec![
        pass(
            "state.mirror_pass",
            ("mirror_state", 0),
            "passes.mirror_polygon()",
            mirror_differs,
            "the mirror's polygon is drawn into the stencil only: glStencilFunc(GL_ALWAYS, 1, 255), glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE), colour and depth masks off",
        ),
        pass(
            "state.reflected_pass",
            ("reflected_state", 1),
            "passes.reflected_scene()",
            reflected_differs,
            "the reflected pass runs with GL_CLIP_DISTANCE0 on, GL_CW front faces, glStencilFunc(GL_EQUAL, 1, 255), glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP), colour and depth masks on",
        ),
        Verdict::of("state.restored", restored),
    ]
}
