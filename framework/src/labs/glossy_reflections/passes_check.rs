//! Task 3b's full check: each draw's state and the state left against the
//! reference's, in words that state the answer. The trusted side's: the
//! students' edition grades those tests by digest
//! ([`super::grade::passes_pieces`]).

use super::cases;
use super::grade::{state_at, verdict, PASS_TESTS};
use crate::grading::{Finding, Outcome};
use crate::lab::Verdict;

/// Task 3b: one draw per level of each face, with that face and level attached
/// to the target (and its texels written there); the level's viewport; then
/// framebuffer 0 and the main viewport: each draw's state against the
/// reference's draw of the same face and level, the texels and the state left
/// against the reference's.
pub fn passes(reference: &Outcome, student: &Outcome) -> Vec<Verdict> {
    let draws: Vec<&[f32]> = student
        .get("draws")
        .chunks(cases::DRAW_STATE.len())
        .collect();
    let theirs: Vec<&[f32]> = reference
        .get("draws")
        .chunks(cases::DRAW_STATE.len())
        .collect();
    let args = |d: &[f32]| (state_at(d, "face_arg"), state_at(d, "level_arg"));
    let same = |d: &[f32], names: &[&str]| {
        theirs
            .iter()
            .find(|r| args(r) == args(d))
            .is_some_and(|r| names.iter().all(|n| state_at(d, n) == state_at(r, n)))
    };
    let (size, levels) = (cases::PASS_SIZE, cases::PASS_LEVELS);
    let mut attached = vec![];
    let mut seen = vec![0usize; 6 * levels as usize];
    let mut viewport = vec![];
    for d in &draws {
        let a = |n| state_at(d, n);
        let (face, level) = (a("face_arg"), a("level_arg"));
        let what = format!("draw({face}, {level})");
        if (0..6).contains(&face) && (0..levels as i64).contains(&level) {
            seen[(level * 6 + face) as usize] += 1;
        } else {
            attached.push(format!("{what}: no such face or level"));
            continue;
        }
        // The target's own framebuffer (another one of the task's making with the
        // cube attached would leave target.fbo unused).
        if a("framebuffer") != student.get("target_fbo").first().copied().unwrap_or(-1.0) as i64 {
            attached.push(format!("{what}: the target's framebuffer is not bound"));
        } else if !same(d, &["attached_type", "attached_cube"]) {
            attached.push(format!(
                "{what}: GL_COLOR_ATTACHMENT0 is not the target's cube map"
            ));
        } else if !same(d, &["attached_face", "attached_level"]) {
            attached.push(format!(
                "{what}: attached face 0x{:04X} level {}, not GL_TEXTURE_CUBE_MAP_POSITIVE_X + {face} level {level} (glFramebufferTexture2D's last argument)",
                a("attached_face"),
                a("attached_level")
            ));
        }
        let m = (size >> level).max(1) as i64;
        let vp = [
            a("viewport_x"),
            a("viewport_y"),
            a("viewport_w"),
            a("viewport_h"),
        ];
        if !same(d, &["viewport_x", "viewport_y", "viewport_w", "viewport_h"]) {
            viewport.push(format!("{what}: viewport {vp:?}, not [0, 0, {m}, {m}]"));
        }
    }
    for (i, n) in seen.iter().enumerate() {
        if *n != 1 {
            attached.push(format!(
                "face {} level {} drawn {n} times, not once",
                i % 6,
                i / 6
            ));
        }
    }
    // Each draw cleared its attachment to (face + 1, level + 1, 7): every
    // texel of it, as the reference's map holds them.
    let (texels, want) = (student.get("texels"), reference.get("texels"));
    let at: usize = (0..levels)
        .map(|k| 6 * ((size >> k).max(1) as usize).pow(2))
        .sum();
    let unwritten = want
        .chunks(3)
        .zip(texels.chunks(3).map(Some).chain(std::iter::repeat(None)))
        .filter(|(w, t)| t.is_none_or(|t| t != *w))
        .count()
        + usize::from(want.len() != at * 3) * at;
    if unwritten > 0 {
        attached.push(format!("{unwritten} of {at} texels of the map's levels are not their own face's and level's draw"));
    }
    let after = student.get("after");
    let want_after = reference.get("after");
    let restore = if after == want_after {
        Finding::new(
            true,
            "framebuffer 0 and the main viewport [3, 5, 40, 30] back".to_string(),
        )
    } else {
        Finding::new(false, format!("after the passes: framebuffer {} and viewport {:?}; expected framebuffer 0 and the main viewport [3, 5, 40, 30]", after.first().copied().unwrap_or(-1.0), after.get(1..).unwrap_or(&[])))
    };
    let total = 6 * levels as usize;
    let list = |bad: Vec<String>, ok: String| -> Finding {
        if bad.is_empty() {
            Finding::new(true, ok)
        } else {
            let n = bad.len();
            Finding::new(
                false,
                format!(
                    "{n} problems: {}",
                    bad.into_iter().take(4).collect::<Vec<_>>().join("; ")
                ),
            )
        }
    };
    vec![
        verdict(PASS_TESTS[0].0, list(attached, format!("{total} draws, each with its face and level attached to the target, every texel written"))),
        verdict(PASS_TESTS[1].0, list(viewport, format!("{} draws, each with the viewport of its level's size", draws.len()))),
        verdict(PASS_TESTS[2].0, restore),
    ]
}
