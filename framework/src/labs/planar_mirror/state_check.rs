//! The state probe's full check (task 3's sequence): how each pass's GL state
//! differs from the reference's, in words that state the answer. The trusted
//! side's: the students' edition grades the probe by digest
//! ([`super::grade::state_pieces`]).

use crate::core::state::enum_name;
use crate::core::GlState;
use crate::grading::{Finding, Outcome};
use crate::lab::Verdict;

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
