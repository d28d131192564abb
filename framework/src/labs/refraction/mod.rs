//! Lab `refraction`: Bec's refracted vector, total internal reflection, Fresnel,
//! and refraction through one and two interfaces, the second after Oliveira &
//! Brauwers 2007 (slides "Réfraction" to "Réfractions multiples"). It looks the
//! environment up in the environment_mapping lab's solution's cube map.
//!
//! The student implements [`Tasks`] and the GLSL tasks of `shaders/tasks.glsl`;
//! everything else is the scaffold below.

pub mod app;
pub mod render;
answers!(cases, grade, probes);
trusted!(back_check, bench, expect, truth);

use crate::labs::environment_mapping as em;
use crate::Context;
use glam::Vec3;

/// The back faces' render target of task 5a: a framebuffer object with an
/// RGBA32F colour attachment 0 and a depth render buffer, both `width`×`height`.
#[derive(Debug, Clone, Copy)]
pub struct BackTarget {
    pub fbo: glow::Framebuffer,
    /// The back face's view-space normal in RGB, its distance `-z` in A; all
    /// zero where there is none.
    pub texture: glow::Texture,
    pub width: u32,
    pub height: u32,
}

crate::tasks! {
/// The student's tasks, numbered as in `docs/labs/refraction.md`.
pub trait Tasks: Sync {
    /// Task 1a. Bec's refracted vector (the slide's): `v` unit, from the point
    /// towards the eye; `n` unit, on `v`'s side; `i = n₁/n₂`, `n₁` on `v`'s side.
    /// `None` where no ray is refracted; exactly `-v` where `i = 1`.
    fn refract(&self, v: Vec3, n: Vec3, i: f32) -> Option<Vec3>;

    /// Task 3a. Schlick's reflectance from medium `n1` into `n2`, `cos_theta`
    /// the cosine of the incidence angle in `n1`, both ways (the handout says
    /// which cosine the approximation takes).
    fn schlick(&self, cos_theta: f32, n1: f32, n2: f32) -> f32;

    /// Task 3b. The exact reflectance of a dielectric for unpolarised light
    /// (Fresnel's equations: the mean of `R_s` and `R_p`); 1 past the critical angle.
    fn fresnel(&self, cos_theta: f32, n1: f32, n2: f32) -> f32;

    /// Task 5a. Slide "2 interfaces": the nearest back faces into `target`, at
    /// its size, drawn by `draw` (zero where there are none); then framebuffer 0,
    /// the viewport `main_viewport` (x, y, w, h) and back-face culling back,
    /// culling disabled (and counter-clockwise front faces, if changed).
    fn draw_back_faces(
        &self,
        gl: &Context,
        target: &BackTarget,
        main_viewport: [i32; 4],
        draw: &mut dyn FnMut(),
    );
}
}

crate::lab! {
    /// The lab, on both sides' tasks, with the environment_mapping lab's solution
    /// for the environment's cube map.
    pub struct Refraction { environment: em::Tasks }
    info: "refraction", "Refraction through one and two interfaces", "Réfraction, Réfractions multiples", render::SCENES;
    probes: probes::all; bench: bench::run;
    scenes: |lab: &Self| app::Window(lab.environment), render::scene, "sphere_two";
}
