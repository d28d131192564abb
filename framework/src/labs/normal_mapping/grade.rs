//! The lab's tests: each compares the student's record with the solution's, and
//! where an independent expectation exists (an invariant, an exact formula), with that too.

use super::cases;
use crate::grading::{compare_vectors, Finding, Outcome};
use glam::{Vec2, Vec3};

/// Task 2 against the sums themselves, in f64 (the f32 sums of up to 150
/// faces of entries below 2 are within 1e-4 of it).
pub fn per_vertex(reference: &Outcome, student: &Outcome) -> Finding {
    Finding::from(reference.against_truth(
        "sums",
        student.get("sums"),
        6,
        1e-4,
        "summed (T, B) per vertex",
    ))
}

/// Task 4a: `m` is exactly `+1` or `-1` per case.
pub fn handedness(reference: &Outcome, student: &Outcome) -> Finding {
    Finding::from(reference.against_truth("m", student.get("m"), 1, 0.0, "handedness m"))
}

/// Task 4b against `m (N × T')` in f64 (unit inputs: f32 rounding leaves a
/// few 1e-7).
pub fn bitangent(reference: &Outcome, student: &Outcome) -> Finding {
    Finding::from(reference.against_truth("b", student.get("b"), 3, 1e-5, "B' = m (N x T')"))
}

pub fn per_face(reference: &Outcome, student: &Outcome) -> Finding {
    let (want, got) = (reference.get("frames"), student.get("frames"));
    let (ok, msg) = compare_vectors(want, got, 7, 1e-4, "(T, B, defined) per triangle");
    if !ok {
        return Finding::new(false, msg);
    }
    // Independent of the solution: T and B must solve q_i = s_i T + t_i B.
    let bad = cases::per_face_cases()
        .iter()
        .zip(got.chunks(7))
        .filter(|((p, uv), f)| {
            if f[6] == 0.0 {
                return false;
            }
            let (t, b) = (Vec3::new(f[0], f[1], f[2]), Vec3::new(f[3], f[4], f[5]));
            (1..3).any(|i| {
                let (q, st): (Vec3, Vec2) = (p[i] - p[0], uv[i] - uv[0]);
                (q - (st.x * t + st.y * b)).length() > 1e-3 * q.length().max(1e-30)
            })
        })
        .count();
    Finding::new(
        bad == 0,
        if bad == 0 {
            msg
        } else {
            format!("{bad} triangles whose (T, B) do not solve q_i = s_i T + t_i B")
        },
    )
}

pub fn gram_schmidt(reference: &Outcome, student: &Outcome) -> Finding {
    let got = student.get("frames");
    let cases = cases::gram_schmidt_cases();
    let bad = cases
        .iter()
        .zip(got.chunks(6))
        .filter(|((n, _, _), f)| {
            let (t, b) = (Vec3::new(f[0], f[1], f[2]), Vec3::new(f[3], f[4], f[5]));
            !((t.length() - 1.0).abs() < 1e-4
                && (b.length() - 1.0).abs() < 1e-4
                && t.dot(*n).abs() < 1e-4
                && b.dot(*n).abs() < 1e-4
                && t.dot(b).abs() < 1e-4)
        })
        .count();
    if got.len() != cases.len() * 6 || bad > 0 {
        return Finding::new(false, format!("{bad} of {} frames are not orthonormal (unit T', B', each orthogonal to N and to each other); did you divide by ‖T'‖ instead of ‖T'‖², or skip the renormalisation?", cases.len()));
    }
    Finding::from(compare_vectors(
        reference.get("frames"),
        got,
        6,
        1e-4,
        "(T', B')",
    ))
}

/// Task 5a against the handout's rule itself, `round((n + 1) / 2 · 255)`
/// computed in f64 from each input. Only where that value is within 1e-4 of a
/// half level may the f32 arithmetic of another correct formulation (say
/// `n · 127.5 + 127.5`) round the other way: there both neighbours are
/// accepted. The inputs are unit vectors and the six axes; no other tolerance.
pub fn encode(reference: &Outcome, student: &Outcome) -> Finding {
    let exact = reference.truth("levels");
    let got = student.get("codes");
    if let Some(f) = Finding::miscounted("channels", exact.len(), got.len()) {
        return f;
    }
    let ok = |x: f64, g: f32| {
        let g = g as f64;
        let tie = (x.fract() - 0.5).abs() < 1e-4;
        g == x.round().clamp(0.0, 255.0) || (tie && (g == x.floor() || g == x.ceil()))
    };
    let bad: Vec<usize> = (0..got.len()).filter(|&i| !ok(exact[i], got[i])).collect();
    let truncated = bad
        .iter()
        .filter(|&&i| got[i] as f64 == exact[i].floor())
        .count();
    match bad.first() {
        None => Finding::new(true, format!("all {} channels equal round((n + 1) / 2 · 255)", got.len())),
        Some(&i) => Finding::new(false, format!(
                "{} of {} channels differ from round((n + 1) / 2 · 255); first, normal {} channel {} ({:.6} · 255 = {:.3}): expected {}, got {}{}",
                bad.len(),
                got.len(),
                i / 3,
                i % 3,
                exact[i] / 255.0,
                exact[i],
                exact[i].round(),
                got[i],
                if truncated == bad.len() {
                    "; each is the value truncated: round to the nearest level instead"
                } else {
                    ""
                }
            )),
    }
}

pub fn decode(reference: &Outcome, student: &Outcome) -> Finding {
    let got = student.get("normals");
    if got.iter().any(|v| !v.is_finite()) {
        return Finding::new(false, "decode_normal returns NaN or infinite values".into());
    }
    // The exact expectation, from the slide.
    let (ok, msg) = reference.against_truth(
        "normals",
        got,
        3,
        1e-5,
        "decode_normal(code) against normalize(code / 255 * 2 - 1)",
    );
    let unnormalised = got
        .chunks(3)
        .filter(|v| (Vec3::new(v[0], v[1], v[2]).length() - 1.0).abs() > 1e-4)
        .count();
    let hint = if unnormalised > 0 {
        format!(" ({unnormalised} results are not unit length: renormalise after the remap)")
    } else {
        String::new()
    };
    Finding::new(ok, format!("{msg}{hint}"))
}

/// Task 6 with one step left out: the key its answers are kept under, and
/// what the check says when the student's normals are those.
pub const SLIPS: [(&str, &str); 3] = [
    (
        "slip.renormalise",
        "N and T' are used as interpolated: renormalise them first (slide step 3)",
    ),
    (
        "slip.handedness",
        "B' ignores the handedness m = t.w (slide step 4: B' = m (N x T'))",
    ),
    (
        "slip.to_view",
        "the tangent-space normal is returned as it is: transform it to object, then view space (slide step 7)",
    ),
];

/// Task 6 against the slide's steps 3-7, and against the typical mistakes
/// ([`SLIPS`]), to say which one was made.
pub fn shading_normal(reference: &Outcome, student: &Outcome) -> Finding {
    let got = student.get("normals");
    if got.iter().any(|v| !v.is_finite()) {
        return Finding::new(
            false,
            "shading_normal returns NaN or infinite values".into(),
        );
    }
    let what = "shading_normal against normalize(M (T' B' N) decode(texel)), N and T' renormalised";
    reference.against_truth_or_slips(("normals", got), (3, 1e-4), what, &SLIPS)
}
