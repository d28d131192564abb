//! Lab `glossy_reflections`: not one reflected direction but a lobe of them
//! (slides "Réflexions / réfractions glossy" to "Réfractions glossy"): the
//! lobe sampled per pixel (costly, noisy), or integrated once into the MIP
//! levels of a prefiltered cube map, one roughness a level (Ashikhmin & Ghosh
//! 2002), with filtered importance sampling (Colbert & Křivánek 2007) and the
//! refracted direction looked up the same way (de Rousiers et al. 2012, in its
//! simplest form). It takes the environment_mapping lab's solution's cube map.
//!
//! The student implements [`Tasks`] and the GLSL tasks of `shaders/tasks.glsl`;
//! everything else is the scaffold below.

pub mod app;
pub mod env;
pub mod given;
pub mod render;
answers!(cases, grade, probes);
trusted!(bench, expect, fis_study, passes_check, truth);

use crate::labs::environment_mapping as em;
use crate::Context;
use glam::{Vec2, Vec3};

/// The prefiltered cube map of task 3b: a framebuffer object, and a cube map
/// texture of `levels` MIP levels.
#[derive(Debug, Clone, Copy)]
pub struct PrefilterTarget {
    pub fbo: glow::Framebuffer,
    pub cube: glow::Texture,
    /// Level 0's side in texels: level `k` holds `(size >> k)`² texels a face.
    pub size: u32,
    pub levels: u32,
}

crate::tasks! {
/// The student's tasks, numbered as in `docs/labs/glossy_reflections.md`.
pub trait Tasks: Sync {
    /// Task 1a. The radical inverse of `i` in base 2 (van der Corput): its
    /// bits mirrored about the binary point, `Σ b_k 2^-(k+1)` for `i = Σ b_k 2^k`.
    fn radical_inverse(&self, i: u32) -> f32;

    /// Task 1b. A direction of the Phong lobe `cos^s θ` about the z axis, from
    /// `u` in `[0, 1)²` (`u.x = 0` on the axis, `φ = 2π u.y`, x = sin θ cos φ,
    /// y = sin θ sin φ), and its density per solid angle: the handout's task 1b.
    fn phong_lobe(&self, u: Vec2, exponent: f32) -> (Vec3, f32);

    /// Task 1c. A direction of the GGX lobe for the view `v` (unit, `v.z > 0`)
    /// about the normal z: the half vector `h` drawn with density `D(h) cos θ_h`
    /// (`cos² θ_h = (1 - u.x)/(1 + (α² - 1) u.x)`, `φ = 2π u.y`), `l = 2 (v·h) h - v`,
    /// and `l`'s density per solid angle (not `h`'s: the handout's task 1c), with
    /// `D(h) = α² / (π (cos² θ_h (α² - 1) + 1)²)`.
    fn ggx_lobe(&self, u: Vec2, alpha: f32, v: Vec3) -> (Vec3, f32);

    /// Task 3a. The roughness stored in level `level` of a map of `levels`
    /// levels: 0 at level 0, 1 at the last, linear between.
    fn roughness_of_level(&self, level: u32, levels: u32) -> f32;

    /// Task 3b. The prefilter's passes: for each level of each face (GL's face
    /// order), that level of that face attached to `GL_COLOR_ATTACHMENT0` of
    /// `target.fbo`, the viewport of that level's size, `draw(face, level)`;
    /// then framebuffer 0 and the viewport `main_viewport` (x, y, w, h) back.
    fn prefilter_passes(
        &self,
        gl: &Context,
        target: &PrefilterTarget,
        draw: &mut dyn FnMut(usize, u32),
        main_viewport: [i32; 4],
    );
}
}

crate::lab! {
    /// The lab, on both sides' tasks, with the environment_mapping lab's solution
    /// for the source cube map's upload.
    pub struct GlossyReflections { environment: em::Tasks }
    info: "glossy_reflections", "Glossy reflections from prefiltered environment maps", "Réflexions / réfractions glossy", render::SCENES;
    probes: probes::all; bench: bench::run;
    scenes: |lab: &Self| app::Window(lab.environment), render::scene, "sphere_city";
}
