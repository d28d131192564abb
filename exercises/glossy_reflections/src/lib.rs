//! Lab `glossy_reflections`: your tasks. Read `docs/labs/glossy_reflections.md`
//! first. Replace each `todo!()`; `labs grade glossy_reflections` tells you how
//! you are doing, `labs run glossy_reflections` shows the result (and the
//! reference, and their difference). Tasks 1d, 1e, 2, 3c, 4 and 5 are GLSL, in
//! `shaders/tasks.glsl`.

#![allow(unused_variables)]

use framework::glam::{Vec2, Vec3};
use framework::labs::glossy_reflections::{PrefilterTarget, Tasks};
use framework::Context;

pub struct Exercise;

impl Tasks for Exercise {
    /// Task 1a. The radical inverse of `i` in base 2: `i`'s bits mirrored
    /// about the binary point.
    fn radical_inverse(&self, i: u32) -> f32 {
        todo!("task 1a, radical_inverse")
    }

    /// Task 1b. A direction of the Phong lobe `cos^s θ` about z from `u`
    /// (`u.x = 0` on the axis, `φ = 2π u.y`), by inverting the distribution of
    /// `θ`; and its density per solid angle.
    fn phong_lobe(&self, u: Vec2, exponent: f32) -> (Vec3, f32) {
        todo!("task 1b, phong_lobe")
    }

    /// Task 1c. A direction of the GGX lobe for the view `v` about the normal
    /// z: the half vector from `u`, `l` the view reflected about it, and `l`'s
    /// density per solid angle (mind the Jacobian from `h` to `l`).
    fn ggx_lobe(&self, u: Vec2, alpha: f32, v: Vec3) -> (Vec3, f32) {
        todo!("task 1c, ggx_lobe")
    }

    /// Task 3a. The roughness stored in level `level` of `levels`: 0 at the
    /// first level, 1 at the last.
    fn roughness_of_level(&self, level: u32, levels: u32) -> f32 {
        todo!("task 3a, roughness_of_level")
    }

    /// Task 3b. Each level of each face into `target`, then framebuffer 0 and
    /// `main_viewport` back (see the handout for the calls).
    fn prefilter_passes(
        &self,
        gl: &Context,
        target: &PrefilterTarget,
        draw: &mut dyn FnMut(usize, u32),
        main_viewport: [i32; 4],
    ) {
        todo!("task 3b, prefilter_passes")
    }
}
