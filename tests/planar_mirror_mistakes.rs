//! The grader of `planar_mirror` must catch typical mistakes: each one, applied to
//! the solution, fails the tests it concerns and no other.

mod common;

use framework::glam::{Mat4, Vec3, Vec4};
use framework::glow::{self, HasContext};
use framework::lab::{grade_in_process, Side, Sides};
use framework::labs::planar_mirror::playground::StencilState;
use framework::labs::planar_mirror::{Passes, PlanarMirror, Tasks};
use framework::Context;
use planar_mirror_solution::Solution;
use std::collections::BTreeSet;
use std::path::PathBuf;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Mistake {
    None,
    NoStencil,
    ClipNotEnabled,
    FrontFaceNotFlipped,
    BlendLeftOn,
    ViewTimesMSwapped,
    ClipPlaneFlipped,
    GlslDistanceNegated,
    CounterWraps,
    CounterIgnoresDepthFail,
}

struct Mutant(Mistake, PathBuf);

/// The solution's sequence, with one call left out or changed.
fn sequence(m: Mistake, gl: &Context, passes: &mut dyn Passes) {
    // SAFETY: state calls on the current context.
    unsafe {
        gl.stencil_func(glow::ALWAYS, 1, 255);
        gl.stencil_op(glow::KEEP, glow::KEEP, glow::REPLACE);
        if m != Mistake::NoStencil {
            gl.enable(glow::STENCIL_TEST);
        }
        gl.color_mask(false, false, false, false);
        gl.depth_mask(false);
    }
    passes.mirror_polygon();
    unsafe {
        gl.color_mask(true, true, true, true);
        gl.depth_mask(true);
        gl.stencil_func(glow::EQUAL, 1, 255);
        gl.stencil_op(glow::KEEP, glow::KEEP, glow::KEEP);
        if m != Mistake::FrontFaceNotFlipped {
            gl.front_face(glow::CW);
        }
        if m != Mistake::ClipNotEnabled {
            gl.enable(glow::CLIP_DISTANCE0);
        }
    }
    passes.reflected_scene();
    unsafe {
        gl.disable(glow::CLIP_DISTANCE0);
        gl.front_face(glow::CCW);
        gl.disable(glow::STENCIL_TEST);
        gl.enable(glow::BLEND);
        gl.blend_func(glow::SRC_ALPHA, glow::ONE_MINUS_SRC_ALPHA);
    }
    passes.mirror_surface();
    if m != Mistake::BlendLeftOn {
        unsafe { gl.disable(glow::BLEND) };
    }
    passes.scene();
}

impl Tasks for Mutant {
    fn reflection_by_frame(&self, n: Vec3, p: Vec3) -> Option<Mat4> {
        Solution.reflection_by_frame(n, p)
    }
    fn reflection_direct(&self, n: Vec3, p: Vec3) -> Mat4 {
        Solution.reflection_direct(n, p)
    }
    fn reflected_view(&self, view: Mat4, m: Mat4) -> Mat4 {
        match self.0 {
            Mistake::ViewTimesMSwapped => m * view,
            _ => view * m,
        }
    }
    fn clip_plane(&self, n: Vec3, p: Vec3) -> Vec4 {
        let c = Solution.clip_plane(n, p);
        if self.0 == Mistake::ClipPlaneFlipped {
            -c
        } else {
            c
        }
    }
    fn draw_with_mirror(&self, gl: &Context, passes: &mut dyn Passes) {
        sequence(self.0, gl, passes)
    }
    fn coverage_counter(&self) -> StencilState {
        let mut s = Solution.coverage_counter();
        match self.0 {
            Mistake::CounterWraps => s.ops = (glow::KEEP, glow::INCR_WRAP, glow::INCR_WRAP),
            Mistake::CounterIgnoresDepthFail => s.ops.1 = glow::KEEP,
            _ => {}
        }
        s
    }
}

fn mutant(m: Mistake) -> Mutant {
    let dir = common::scratch(&format!("pm_glsl_{m:?}"));
    let text = std::fs::read_to_string(
        framework::lab::glsl_dir("planar_mirror", Side::Solution).join("tasks.glsl"),
    )
    .unwrap();
    let text = if m == Mistake::GlslDistanceNegated {
        let patched = text.replace(
            "return dot(plane, vec4(p, 1.0));",
            "return -dot(plane, vec4(p, 1.0));",
        );
        assert_ne!(
            patched, text,
            "the patch must match the solution's tasks.glsl"
        );
        patched
    } else {
        text
    };
    std::fs::write(dir.join("tasks.glsl"), text).unwrap();
    Mutant(m, dir)
}

fn failed(m: Mistake) -> BTreeSet<String> {
    let (_guard, ctx) = common::gl();
    let work = common::scratch(&format!("pm_mistake_{m:?}"));
    let mutant = mutant(m);
    let lab = PlanarMirror(Sides {
        exercise: &mutant,
        solution: &Solution,
    });
    let results = grade_in_process(&lab, &ctx, |_| true, &mutant.1, &work);
    common::keep(&format!("{}.{m:?}", env!("CARGO_CRATE_NAME")), &results);
    assert_eq!(results.len(), 25);
    results
        .iter()
        .filter(|t| !t.passed())
        .map(|t| {
            let name = t.name.trim_start_matches("planar_mirror.").to_string();
            eprintln!("{m:?}: {name}: {}", t.output);
            name
        })
        .collect()
}

const SCENES: [&str; 3] = ["front", "grazing", "partly_off_screen"];

fn per_scene(prefixes: &[&str]) -> Vec<String> {
    prefixes
        .iter()
        .flat_map(|p| SCENES.iter().map(move |s| format!("{p}.{s}")))
        .collect()
}

#[test]
fn pm_mistakes_each_fail_exactly_their_tests() {
    let images = ["image", "image.cpu_reference"];
    let cases: Vec<(Mistake, Vec<String>)> = vec![
        (Mistake::None, vec![]),
        // The wall hides what leaks outside the mirror: only the stencil probes see it.
        (
            Mistake::NoStencil,
            [
                vec!["state.reflected_pass".to_string()],
                per_scene(&["stencil.mask_only_mirror", "stencil.no_leak"]),
            ]
            .concat(),
        ),
        // llvmpipe clips by gl_ClipDistance even with GL_CLIP_DISTANCE0 off: only
        // the state check sees it there (a conforming driver also shows the wall).
        (
            Mistake::ClipNotEnabled,
            vec!["state.reflected_pass".to_string()],
        ),
        (
            Mistake::FrontFaceNotFlipped,
            [vec!["state.reflected_pass".to_string()], per_scene(&images)].concat(),
        ),
        // Alpha 1 everywhere after the mirror: the pictures cannot tell.
        (Mistake::BlendLeftOn, vec!["state.restored".into()]),
        (
            Mistake::ViewTimesMSwapped,
            [
                vec!["matrix.reflected_view".to_string()],
                per_scene(&images),
            ]
            .concat(),
        ),
        (
            Mistake::ClipPlaneFlipped,
            [vec!["clip.plane".to_string()], per_scene(&images)].concat(),
        ),
        // Negated, it clips the mirror's own polygon on llvmpipe (which clips in
        // every pass): no stencil, no reflection, and the "behind" scene's objects.
        (
            Mistake::GlslDistanceNegated,
            [
                vec!["clip.distance".to_string(), "image.behind".to_string()],
                // Not the stencil tests: they grade task 2 on the solution's GLSL.
                per_scene(&["image", "image.cpu_reference"]),
            ]
            .concat(),
        ),
        (
            Mistake::CounterWraps,
            vec!["stencil.playground.counter".to_string()],
        ),
        (
            Mistake::CounterIgnoresDepthFail,
            vec!["stencil.playground.counter".to_string()],
        ),
    ];
    let mut wrong = vec![];
    for (m, want) in cases {
        let want: BTreeSet<String> = want.into_iter().collect();
        let got = failed(m);
        if got != want {
            wrong.push(format!("{m:?}: failed {got:?}\n  expected {want:?}"));
        }
    }
    assert!(
        wrong.is_empty(),
        "{} of 10 mistakes:\n{}",
        wrong.len(),
        wrong.join("\n")
    );
}
