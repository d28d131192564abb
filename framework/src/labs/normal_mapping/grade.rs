//! The lab's tests: each compares the student's record with the solution's, and
//! where an independent expectation exists (an invariant, an exact formula), with that too.

use super::probes;
use crate::grading::{compare_vectors, Finding, Outcome};
use glam::{Vec2, Vec3};

pub fn per_vertex(reference: &Outcome, student: &Outcome) -> Finding {
    no_pictures(compare_vectors(
        reference.get("sums"),
        student.get("sums"),
        6,
        1e-4,
        "summed (T, B) per vertex",
    ))
}

pub fn handedness(reference: &Outcome, student: &Outcome) -> Finding {
    no_pictures(compare_vectors(
        reference.get("m"),
        student.get("m"),
        1,
        0.0,
        "handedness m",
    ))
}

pub fn bitangent(reference: &Outcome, student: &Outcome) -> Finding {
    no_pictures(compare_vectors(
        reference.get("b"),
        student.get("b"),
        3,
        1e-5,
        "B' = m (N x T')",
    ))
}

fn no_pictures((p, m): (bool, String)) -> Finding {
    (p, m, None)
}

pub fn per_face(reference: &Outcome, student: &Outcome) -> Finding {
    let (want, got) = (reference.get("frames"), student.get("frames"));
    let (ok, msg) = compare_vectors(want, got, 7, 1e-4, "(T, B, defined) per triangle");
    if !ok {
        return (false, msg, None);
    }
    // Independent of the solution: T and B must solve q_i = s_i T + t_i B.
    let bad = probes::per_face_cases()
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
    (
        bad == 0,
        if bad == 0 {
            msg
        } else {
            format!("{bad} triangles whose (T, B) do not solve q_i = s_i T + t_i B")
        },
        None,
    )
}

pub fn gram_schmidt(reference: &Outcome, student: &Outcome) -> Finding {
    let got = student.get("frames");
    let cases = probes::gram_schmidt_cases();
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
        return (false, format!("{bad} of {} frames are not orthonormal (unit T', B', each orthogonal to N and to each other); did you divide by ‖T'‖ instead of ‖T'‖², or skip the renormalisation?", cases.len()), None);
    }
    no_pictures(compare_vectors(
        reference.get("frames"),
        got,
        6,
        1e-4,
        "(T', B')",
    ))
}

pub fn encode(reference: &Outcome, student: &Outcome) -> Finding {
    let (want, got) = (reference.get("codes"), student.get("codes"));
    if want.len() != got.len() {
        return (
            false,
            format!("expected {} channels, got {}", want.len(), got.len()),
            None,
        );
    }
    // Rounding at an exact .5 may go either way in floating point: one level is allowed.
    let off = want
        .iter()
        .zip(got)
        .filter(|(a, b)| (*a - *b).abs() > 1.0)
        .count();
    let first = want.iter().zip(got).position(|(a, b)| (a - b).abs() > 1.0);
    match first {
        None => (true, format!("all {} channels within one level of round((n + 1) / 2 * 255)", want.len()), None),
        Some(i) => (false, format!("{off} of {} channels off by more than one level; first, normal {} channel {}: expected {}, got {}", want.len(), i / 3, i % 3, want[i], got[i]), None),
    }
}

pub fn decode(student: &Outcome) -> Finding {
    let got = student.get("normals");
    let codes = probes::decode_codes();
    if got.iter().any(|v| !v.is_finite()) {
        return (
            false,
            "decode_normal returns NaN or infinite values".into(),
            None,
        );
    }
    // The exact expectation, from the slide: normalize(c / 255 * 2 - 1).
    let want: Vec<f32> = codes
        .iter()
        .flat_map(|c| {
            (Vec3::from_array(c.map(f32::from)) / 255.0 * 2.0 - 1.0)
                .normalize()
                .to_array()
        })
        .collect();
    let (ok, msg) = compare_vectors(
        &want,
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
    (ok, format!("{msg}{hint}"), None)
}

/// Task 6 against the slide's steps 3-7 computed here, and against the typical
/// mistakes, to say which one was made.
pub fn shading_normal(student: &Outcome) -> Finding {
    let got = student.get("normals");
    if got.iter().any(|v| !v.is_finite()) {
        return (
            false,
            "shading_normal returns NaN or infinite values".into(),
            None,
        );
    }
    let m = probes::shading_normal_matrix();
    let expect = |renormalise: bool, use_m: bool, to_view: bool| -> Vec<f32> {
        probes::shading_cases()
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
            .collect()
    };
    let (ok, msg) = compare_vectors(
        &expect(true, true, true),
        got,
        3,
        1e-4,
        "shading_normal against normalize(M (T' B' N) decode(texel)), N and T' renormalised",
    );
    if ok {
        return (true, msg, None);
    }
    let hints = [
        ((false, true, true), "N and T' are used as interpolated: renormalise them first (slide step 3)"),
        ((true, false, true), "B' ignores the handedness m = t.w (slide step 4: B' = m (N x T'))"),
        ((true, true, false), "the tangent-space normal is returned as it is: transform it to object, then view space (slide step 7)"),
    ];
    let hint = hints
        .iter()
        .find(|((a, b, c), _)| compare_vectors(&expect(*a, *b, *c), got, 3, 1e-4, "").0)
        .map(|(_, h)| format!("; it looks like {h}"));
    (false, format!("{msg}{}", hint.unwrap_or_default()), None)
}
