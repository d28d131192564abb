//! Task 5a's full check of the GL state: the pass's and the one it leaves
//! against the reference's, in words that state the answer. The trusted
//! side's: the students' edition grades those tests by digest
//! ([`super::grade::back_pieces`]).

use super::cases;
use super::grade::BACK_TESTS;
use crate::grading::{state_of, Finding, Outcome};
use crate::lab::Verdict;

/// Task 5a: the state of the pass and the one it leaves against the
/// reference's (its record).
pub fn back_state(reference: &Outcome, student: &Outcome) -> Vec<Verdict> {
    let (during, after) = (student.get("during"), student.get("after"));
    let at = |v: &[f32], name: &str| state_of(&cases::BACK_STATE, v, name) as f32;
    let (ref_during, ref_after) = (reference.get("during"), reference.get("after"));
    let same = |v: &[f32], w: &[f32], name: &str| at(v, name) == at(w, name);
    let viewport =
        |v: &[f32]| ["viewport_x", "viewport_y", "viewport_w", "viewport_h"].map(|k| at(v, k));
    let fbo = student.get("target_fbo").first().copied().unwrap_or(-1.0);
    let (w, h) = cases::BACK_SIZE;
    let draws = at(after, "draws");
    let never = (draws < 1.0).then(|| {
        Finding::new(
            false,
            "draw was never called: the scaffold's draw() draws the object's faces".to_string(),
        )
    });
    let target = never.clone().unwrap_or_else(|| {
        let vp = [at(during, "viewport_x"), at(during, "viewport_y"), at(during, "viewport_w"), at(during, "viewport_h")];
        let mut wrong = vec![];
        if at(during, "framebuffer") != fbo {
            wrong.push(format!("the draw framebuffer is {} where the target's is {fbo}: glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target.fbo)", at(during, "framebuffer")));
        }
        if vp != viewport(ref_during) {
            wrong.push(format!("the viewport is {vp:?} where the target is {w}×{h}: glViewport(0, 0, target.width, target.height)"));
        }
        if draws != at(ref_after, "draws") {
            wrong.push(format!("draw() is called {draws} times: the pass draws the object once"));
        }
        Finding::either(wrong.is_empty(), format!("drawn into the target's framebuffer, viewport 0, 0, {w}, {h}"), wrong.join("; "))
    });
    let state = never.clone().unwrap_or_else(|| {
        let mut wrong = vec![];
        if !super::grade::culls_front(|n| at(during, n)) {
            wrong.push("the front faces are not culled: glEnable(GL_CULL_FACE), glCullFace(GL_FRONT)".to_string());
        }
        // GL_LEQUAL, the depth cleared to 1, keeps the nearest back face as well.
        let func = at(during, "depth_func");
        let nearest = [(glow::LESS, "GL_LESS"), (glow::LEQUAL, "GL_LEQUAL")].into_iter().find(|(f, _)| *f as f32 == func);
        if !same(during, ref_during, "depth_test") || nearest.is_none() {
            wrong.push(format!("the depth test is {} with function 0x{:04X}: glEnable(GL_DEPTH_TEST), glDepthFunc(GL_LESS) (or GL_LEQUAL) keeps the nearest back face", if at(during, "depth_test") == 1.0 { "on" } else { "off" }, func as u32));
        }
        if !same(during, ref_during, "depth_mask") {
            wrong.push("depth writes are off (the pass was handed glDepthMask(GL_FALSE)): without glDepthMask(GL_TRUE) the depth test keeps no face".to_string());
        }
        let func_name = nearest.map_or("", |(_, n)| n);
        Finding::either(wrong.is_empty(), format!("front faces culled, depth test {func_name}"), wrong.join("; "))
    });
    let restored = {
        let (main, vp) = (viewport(ref_after), viewport(after));
        let mut wrong = vec![];
        if !same(after, ref_after, "framebuffer") {
            wrong.push("the target's framebuffer is left bound (glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0))".to_string());
        }
        if vp != main {
            wrong.push(format!(
                "the viewport is left at {vp:?}, not the main one {main:?}"
            ));
        }
        if !same(after, ref_after, "cull_face") || !same(after, ref_after, "cull_mode") {
            wrong.push(
                "culling is not given back (glCullFace(GL_BACK), glDisable(GL_CULL_FACE))"
                    .to_string(),
            );
        }
        if !same(after, ref_after, "front_face") {
            wrong.push("the front faces are left clockwise (glFrontFace(GL_CCW))".to_string());
        }
        Finding::either(wrong.is_empty(), "framebuffer 0, the main viewport, glCullFace(GL_BACK) and culling disabled after the pass".into(), wrong.join("; "))
    };
    [(0, target), (1, state), (3, restored)]
        .into_iter()
        .map(|(i, f)| Verdict::of(BACK_TESTS[i].0, f))
        .collect()
}
