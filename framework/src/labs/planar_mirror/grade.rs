//! The planar_mirror lab's tests: the matrices against their invariants and the
//! framework's own Householder form; the stencil buffer read back against the
//! mirror's coverage; flat-coloured probes for what leaks where; the frames
//! against the solution's and against the CPU-mirrored reference.

use super::cases;
use super::passes::{PROBE_BEHIND, PROBE_REFLECTED};
use crate::core::GlState;
use crate::grading::digests::{self, Pieces};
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
            record: crate::grading::Record {
                portable: r.record.portable,
                ..Default::default()
            },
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

/// The state probe's pieces, for its digests ([`crate::grading::digests`]): for
/// each pass, whether its call was made and the state its check compares
/// (the stencil's mask to its 8 bits, as GL keeps it), NaN where no state was
/// read. The full check (the trusted side's `state_check`) passes a test
/// exactly where all its pieces are the reference's.
pub fn state_pieces(o: &Outcome) -> Vec<(&'static str, Pieces)> {
    let drawn = |i: usize| o.get("draws").get(i).is_some_and(|d| *d > 0.0);
    let pass = |key: &str, call: &str, draw: Option<usize>, fields: &[&str]| {
        let state = GlState::from_numbers(o.get(key));
        let mut pieces: Pieces = draw
            .map(|i| (format!("whether {call} is called"), digests::flag(drawn(i))))
            .into_iter()
            .collect();
        for field in fields {
            let value = state.map_or(f32::NAN, |s| state_field(&s, field));
            pieces.push((format!("{field} {}", at(call, draw)), value));
        }
        pieces
    };
    let stencil = [
        "GL_STENCIL_TEST",
        "the stencil function",
        "the stencil reference",
        "the stencil mask",
        "the stencil operation sfail",
        "the stencil operation dpfail",
        "the stencil operation dppass",
    ];
    let masks = [
        "the red mask",
        "the green mask",
        "the blue mask",
        "the alpha mask",
        "the depth mask",
    ];
    let reflected: Vec<&str> = ["GL_CLIP_DISTANCE0", "the front faces"]
        .into_iter()
        .chain(stencil)
        .chain(masks)
        .collect();
    let left: Vec<&str> = [
        "GL_STENCIL_TEST",
        "GL_CLIP_DISTANCE0",
        "GL_BLEND",
        "GL_DEPTH_TEST",
        "the front faces",
    ]
    .into_iter()
    .chain(masks)
    .collect();
    vec![
        (
            "state.mirror_pass",
            pass(
                "mirror_state",
                "passes.mirror_polygon()",
                Some(0),
                &[&stencil[..], &masks[..]].concat(),
            ),
        ),
        (
            "state.reflected_pass",
            pass(
                "reflected_state",
                "passes.reflected_scene()",
                Some(1),
                &reflected,
            ),
        ),
        (
            "state.restored",
            pass("state_left", "the sequence", None, &left),
        ),
    ]
}

/// When a piece of [`state_pieces`] is read.
fn at(call: &str, draw: Option<usize>) -> String {
    match draw {
        Some(_) => format!("when {call} is called"),
        None => format!("after {call}"),
    }
}

/// The field of `s` that [`state_pieces`] names `field`.
fn state_field(s: &GlState, field: &str) -> f32 {
    let b = digests::flag;
    match field {
        "GL_STENCIL_TEST" => b(s.stencil_test),
        "GL_CLIP_DISTANCE0" => b(s.clip_distance0),
        "GL_BLEND" => b(s.blend),
        "GL_DEPTH_TEST" => b(s.depth_test),
        "the front faces" => s.front_face as f32,
        "the stencil function" => s.stencil_func as f32,
        "the stencil reference" => s.stencil_ref as f32,
        "the stencil mask" => (s.stencil_value_mask & 0xFF) as f32,
        "the stencil operation sfail" => s.stencil_ops[0] as f32,
        "the stencil operation dpfail" => s.stencil_ops[1] as f32,
        "the stencil operation dppass" => s.stencil_ops[2] as f32,
        "the red mask" => b(s.color_mask[0]),
        "the green mask" => b(s.color_mask[1]),
        "the blue mask" => b(s.color_mask[2]),
        "the alpha mask" => b(s.color_mask[3]),
        "the depth mask" => b(s.depth_mask),
        _ => unreachable!("state_pieces names no field `{field}`"),
    }
}
