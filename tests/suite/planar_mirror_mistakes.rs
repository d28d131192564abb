//! The grader of `planar_mirror` must catch typical mistakes: each one, applied to
//! the solution, fails the tests it concerns and no other.

use crate::common;
use std::sync::LazyLock;

use framework::glam::{Mat4, Vec3, Vec4};
use framework::glow::{self, HasContext};
use framework::lab::{grade_against, Reference, Side, Sides};
use framework::labs::planar_mirror::playground::StencilState;
use framework::labs::planar_mirror::{Passes, PlanarMirror, Tasks};
use framework::Context;
use planar_mirror_solution::Solution;
use std::collections::BTreeSet;
use std::path::PathBuf;

/// The solution's outcomes as the suite recorded them, read once for every
/// mistake of the catalogue.
static REFERENCE: LazyLock<Reference> =
    LazyLock::new(|| common::recorded_reference("planar_mirror"));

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
    ColorMaskOffInReflection,
    DepthWrittenForMirror,
    StencilOpNotKept,
    FrameOrderSwapped,
    DirectTranslationOnce,
    /// Not a mistake: glam's `from_rotation_arc` for R, whose half turn at
    /// `n = -Y` gives the exact M there (the solution's choice differs).
    RotationArc,
    /// Not a mistake either: the counter's `sfail`, reference and mask, which `GL_ALWAYS` never reads,
    /// chosen otherwise.
    CounterUnreadArguments,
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
        if m != Mistake::DepthWrittenForMirror {
            gl.depth_mask(false);
        }
    }
    passes.mirror_polygon();
    let masks_on = || unsafe {
        gl.color_mask(true, true, true, true);
        gl.depth_mask(true);
    };
    if m != Mistake::ColorMaskOffInReflection {
        masks_on();
    }
    unsafe {
        gl.stencil_func(glow::EQUAL, 1, 255);
        if m != Mistake::StencilOpNotKept {
            gl.stencil_op(glow::KEEP, glow::KEEP, glow::KEEP);
        }
        if m != Mistake::FrontFaceNotFlipped {
            gl.front_face(glow::CW);
        }
        if m != Mistake::ClipNotEnabled {
            gl.enable(glow::CLIP_DISTANCE0);
        }
    }
    passes.reflected_scene();
    if m == Mistake::ColorMaskOffInReflection {
        masks_on();
    }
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

fn outer(n: Vec3) -> framework::glam::Mat3 {
    framework::glam::Mat3::from_cols(n * n.x, n * n.y, n * n.z)
}

/// `F = R(n, Y) T(-p)`, the frame the slide's form builds.
fn frame_of(n: Vec3, p: Vec3) -> Mat4 {
    Mat4::from_quat(framework::glam::Quat::from_rotation_arc(n, Vec3::Y))
        * Mat4::from_translation(-p)
}

impl Tasks for Mutant {
    fn reflection_by_frame(&self, n: Vec3, p: Vec3) -> Option<Mat4> {
        let m = Solution.reflection_by_frame(n, p);
        match self.0 {
            // F S F⁻¹ instead of F⁻¹ S F: the flip about the frame's image of
            // the plane, not about the plane (the same only where F = I).
            Mistake::FrameOrderSwapped => m.map(|_| {
                let f = frame_of(n, p);
                f * Mat4::from_scale(Vec3::new(1.0, -1.0, 1.0)) * f.inverse()
            }),
            Mistake::RotationArc => {
                let f = frame_of(n, p);
                Some(f.inverse() * Mat4::from_scale(Vec3::new(1.0, -1.0, 1.0)) * f)
            }
            _ => m,
        }
    }
    fn reflection_direct(&self, n: Vec3, p: Vec3) -> Mat4 {
        match self.0 {
            // The translation p·n n instead of 2 (p·n) n: the plane through p/2.
            Mistake::DirectTranslationOnce => {
                let l = Mat4::from_mat3(framework::glam::Mat3::IDENTITY - 2.0 * outer(n));
                Mat4::from_translation(p.dot(n) * n) * l
            }
            _ => Solution.reflection_direct(n, p),
        }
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
            Mistake::CounterUnreadArguments => {
                s.ops.0 = glow::INCR;
                (s.reference, s.mask) = (7, 0);
            }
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
    let lab = PlanarMirror {
        tasks: Sides {
            exercise: &mutant,
            solution: &Solution,
        },
    };
    let results = grade_against(&REFERENCE, &lab, &ctx, |_| true, &mutant.1, &work);
    common::keep(&format!("planar_mirror_mistakes.{m:?}"), &results);
    assert_eq!(results.len(), 26);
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
        (Mistake::RotationArc, vec![]),
        (Mistake::CounterUnreadArguments, vec![]),
        // The wall hides what leaks outside the mirror: only the stencil probes see it.
        (
            Mistake::NoStencil,
            [
                vec![
                    "state.mirror_pass".to_string(),
                    "state.reflected_pass".to_string(),
                ],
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
        // Culled the wrong way, the grazing view's reflection all but vanishes
        // (2 of 453 pixels): the stencil probes see it there, not in the others.
        (
            Mistake::FrontFaceNotFlipped,
            [
                vec![
                    "state.reflected_pass".to_string(),
                    "stencil.no_leak.grazing".to_string(),
                    "clip.wall_not_reflected.grazing".to_string(),
                ],
                per_scene(&images),
            ]
            .concat(),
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
        // every pass): no stencil, no reflection, and the objects of the scenes
        // without the mirror in view.
        (
            Mistake::GlslDistanceNegated,
            [
                vec![
                    "clip.distance".to_string(),
                    "image.behind".to_string(),
                    "image.off_screen".to_string(),
                ],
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
        // The reflected pass draws nothing: the stencil probes see that nothing
        // shows in the mirror, not only that nothing leaks out of it.
        (
            Mistake::ColorMaskOffInReflection,
            [
                vec!["state.reflected_pass".to_string()],
                per_scene(&["stencil.no_leak", "clip.wall_not_reflected"]),
                per_scene(&images),
            ]
            .concat(),
        ),
        (
            Mistake::DepthWrittenForMirror,
            [
                vec!["state.mirror_pass".to_string()],
                per_scene(&["stencil.no_leak", "clip.wall_not_reflected"]),
                per_scene(&images),
            ]
            .concat(),
        ),
        // GL_REPLACE with GL_EQUAL, 1 rewrites the 1s it passes on: the same
        // pixels, not the slide's call; only the state check sees it.
        (
            Mistake::StencilOpNotKept,
            vec!["state.reflected_pass".to_string()],
        ),
        (
            Mistake::FrameOrderSwapped,
            vec!["matrix.by_frame".to_string()],
        ),
        // The mirror's plane passes 0.01 from the origin: the translation halved
        // moves the reflection by 0.01, which only the side view's picture sees.
        (
            Mistake::DirectTranslationOnce,
            vec![
                "matrix.direct".to_string(),
                "image.partly_off_screen".to_string(),
            ],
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
        "{} of 15 mistakes:\n{}",
        wrong.len(),
        wrong.join("\n")
    );
}
