//! Task 3's full check: each face's draw and the state left against the
//! reference's, in words that state the answer. The trusted side's: the
//! students' edition grades those tests by digest
//! ([`super::grade::pass_pieces`]); the faces' picture is graded by
//! [`super::grade::pass_faces`] on both sides.

use super::cases;
use super::grade::{calls, finding, state_tests, Call};
use crate::grading::{Finding, Outcome};
use crate::lab::Check;

/// Task 3, each piece against what the reference's pass did on the same
/// target from the same state (its record): the viewport of its draws, the
/// faces it drew, the texels it left, the state it gave back.
pub fn pass(c: &Check) -> Vec<(&'static str, Finding)> {
    let (s, r) = (c.student, c.reference);
    let n = cases::PROBE_SIZE as i64;
    let full = calls(s.get("calls_full"));
    let partial = calls(s.get("calls_partial"));
    let (ref_full, ref_partial) = (calls(r.get("calls_full")), calls(r.get("calls_partial")));
    let viewport_of = ref_full.first().map(|k| k.viewport);
    let both = || full.iter().chain(&partial);
    let viewports: Vec<String> = both()
        .filter(|k| Some(k.viewport) != viewport_of)
        .map(|k| format!("{:?}", k.viewport))
        .collect();
    let viewport = if both().count() == 0 {
        Finding::new(
            false,
            "the scene was never drawn (passes.surroundings was not called)".into(),
        )
    } else {
        finding(viewports, format!("every face drawn with the viewport (0, 0, {n}, {n})"), &format!("a face drawn with another viewport than the FBO's (0, 0, {n}, {n}) (the slide's \"Important\": glViewport before drawing into the FBO)"))
    };
    let mut bad = vec![];
    for (label, list, theirs) in [
        ("all faces", &full, &ref_full),
        ("the faces of a partial update", &partial, &ref_partial),
    ] {
        // What the reference's draws had: the target bound, each face's camera.
        let want = |of: fn(&Call) -> bool| !theirs.is_empty() && theirs.iter().all(of);
        let (bound, matches) = (want(|k| k.bound), want(|k| k.camera_matches));
        if let Some(k) = list.iter().find(|k| k.bound != bound || k.face < 0) {
            bad.push(format!(
                "{label}: a face drawn with {} bound",
                if k.bound {
                    "none of the cube's faces attached"
                } else {
                    "another framebuffer than the target's"
                }
            ));
            continue;
        }
        let faces: Vec<i64> = list.iter().map(|k| k.face).collect();
        let mut unique = faces.clone();
        unique.sort();
        unique.dedup();
        if unique.len() != faces.len() {
            bad.push(format!(
                "{label}: faces attached {faces:?}, one of them twice"
            ));
        }
        let mismatched: Vec<&str> = list
            .iter()
            .filter(|k| k.camera_matches != matches)
            .map(|k| crate::envmap::directions::FACES[k.face as usize])
            .collect();
        if !mismatched.is_empty() {
            bad.push(format!("{label}: faces {} drawn with another face's camera (GL_TEXTURE_CUBE_MAP_POSITIVE_X + i takes views[i])", mismatched.join(", ")));
        }
    }
    let attachment = finding(
        bad,
        "each face drawn once, into its own attachment, with its own camera",
        "attachments",
    );
    let magenta = s.get("magenta_full");
    let stale: usize = magenta.iter().map(|m| *m as usize).sum();
    let clear = if magenta.len() == 6 && magenta == r.get("magenta_full") {
        Finding::new(true, "every texel of every face drawn anew".into())
    } else {
        Finding::new(false, format!("{stale} texels of the faces keep what they held before (glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT) after attaching each face)"))
    };
    let mirror_calls_of = |o: &Outcome| {
        o.get("mirror_calls_full")
            .iter()
            .chain(o.get("mirror_calls_partial"))
            .sum::<f32>()
    };
    let mirror_calls = mirror_calls_of(s);
    let self_reflection = if mirror_calls == mirror_calls_of(r) {
        Finding::new(
            true,
            "the reflecting object is not drawn into its own cube map".into(),
        )
    } else {
        Finding::new(false, format!("the reflecting object was drawn into its own cube map ({mirror_calls} times): from its centre, its inside hides everything else"))
    };
    let state = [
        ("all faces", s.get("after_full"), r.get("after_full")),
        (
            "a partial update",
            s.get("after_partial"),
            r.get("after_partial"),
        ),
    ]
    .iter()
    .filter(|(_, a, want)| a != want)
    .map(|(l, a, _)| {
        format!(
            "after {l}: draw framebuffer {}, viewport {:?}",
            a.first().copied().unwrap_or(-1.0),
            a.get(1..).unwrap_or_default()
        )
    })
    .collect::<Vec<_>>();
    let restored = finding(
        state,
        format!(
            "framebuffer 0 and the main viewport {:?} back after the pass",
            cases::MAIN_VIEWPORT
        ),
        &format!(
            "not restored (glBindFramebuffer(GL_FRAMEBUFFER, 0), glViewport{:?})",
            cases::MAIN_VIEWPORT
        ),
    );
    let untouched = s.get("magenta_partial");
    let mut bad = vec![];
    let missing: Vec<&str> = (0..6)
        .filter(|f| !full.iter().any(|k| k.face == *f as i64))
        .map(|f| crate::envmap::directions::FACES[f])
        .collect();
    if !missing.is_empty() {
        bad.push(format!(
            "asked for all six faces, {} not drawn",
            missing.join(", ")
        ));
    }
    for f in 0..6 {
        let drawn = partial.iter().any(|k| k.face == f as i64);
        let asked = ref_partial.iter().any(|k| k.face == f as i64);
        let kept = untouched.get(f).copied().unwrap_or(0.0) as i64 == n * n;
        if asked && !drawn {
            bad.push(format!(
                "{} was not drawn",
                crate::envmap::directions::FACES[f]
            ));
        } else if !asked && (drawn || !kept) {
            bad.push(format!(
                "{} was drawn, not asked for",
                crate::envmap::directions::FACES[f]
            ));
        }
    }
    let mask = finding(bad, "only the faces asked for drawn", "a partial update");
    state_tests([viewport, attachment, clear, self_reflection, restored, mask])
}
