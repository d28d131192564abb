//! Lab `planar_mirror`: your tasks. Read `docs/labs/planar_mirror.md` first.
//! Replace each `todo!()`; `labs grade planar_mirror` tells you how you are doing,
//! `labs run planar_mirror` shows the result (and the reference, and their difference).
//! Task 3c is GLSL, in `shaders/tasks.glsl` (the grader finds it there).

#![allow(unused_variables, unused_imports)]

use framework::glam::{Mat4, Vec3, Vec4};
use framework::glow::{self, HasContext};
use framework::labs::planar_mirror::playground::StencilState;
use framework::labs::planar_mirror::{Passes, Tasks};
use framework::Context;

pub struct Exercise;

impl Tasks for Exercise {
    /// Task 1a. Slide "Réflexions planaires – miroir": `M = F⁻¹ S(1, -1, 1) F`,
    /// `F = R(n, (0, 1, 0)) T(-p)`. At `n = -Y` (see the handout) you may return
    /// `None` instead of choosing a rotation.
    fn reflection_by_frame(&self, n: Vec3, p: Vec3) -> Option<Mat4> {
        todo!("task 1a, reflection_by_frame")
    }

    /// Task 1b. The same reflection in one step, from a point's signed distance
    /// to the plane (see the handout).
    fn reflection_direct(&self, n: Vec3, p: Vec3) -> Mat4 {
        todo!("task 1b, reflection_direct")
    }

    /// Task 3a. "Concaténer M avec la matrice de vue".
    fn reflected_view(&self, view: Mat4, m: Mat4) -> Mat4 {
        todo!("task 3a, reflected_view")
    }

    /// Task 3b. The mirror's plane as `(a, b, c, d)`, positive on the side it reflects.
    fn clip_plane(&self, n: Vec3, p: Vec3) -> Vec4 {
        todo!("task 3b, clip_plane")
    }

    /// Task 2. Slide "Exemple du miroir": the GL state each of the provided
    /// passes needs, set before it: `passes.mirror_polygon()`,
    /// `passes.reflected_scene()`, `passes.mirror_surface()`, `passes.scene()` (see
    /// the handout for what each must achieve). GL calls are `unsafe` in glow:
    /// `unsafe { gl.enable(glow::…) }`.
    fn draw_with_mirror(&self, gl: &Context, passes: &mut dyn Passes) {
        todo!("task 2, draw_with_mirror")
    }

    /// Task 4. The stencil playground: the `glStencilFunc` and `glStencilOp` with
    /// which the stencil counts the quads covering each pixel (see the handout).
    fn coverage_counter(&self) -> StencilState {
        todo!("task 4, coverage_counter")
    }
}
