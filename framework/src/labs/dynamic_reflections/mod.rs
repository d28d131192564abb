//! Lab `dynamic_reflections`: a cube map rendered each frame through a
//! framebuffer object, from the reflecting object's centre, only the faces that
//! changed (slides "Réflexions dynamiques" to "Réflexions dynamiques — À chaque
//! image"). It looks the map up with the environment_mapping lab's solution
//! (its `world_reflection` and its cube map of the distant environment).
//!
//! The student implements [`Tasks`]; everything else is the scaffold below.

pub mod app;
pub mod dynamic;
pub mod run;
pub mod scene;
pub mod stage;
answers!(cases, grade, probes);
trusted!(bench, expect, pass_check, target_check, truth);

use crate::labs::environment_mapping as em;
use crate::Context;
use glam::{Mat4, Vec3};

/// Task 2's cameras of the six faces, handed to task 3.
#[derive(Debug, Clone, Copy)]
pub struct Cameras {
    pub views: [Mat4; 6],
    pub projection: Mat4,
}

/// The draws the scaffold makes for task 3, each with the camera it is given,
/// into whatever framebuffer and viewport are current.
pub trait FacePasses {
    /// What the reflecting object sees: the distant environment and every other object.
    fn surroundings(&mut self, view: Mat4, projection: Mat4);
    /// The reflecting object itself (the main camera's pass only).
    fn mirror(&mut self, view: Mat4, projection: Mat4);
}

crate::tasks! {
/// The student's tasks, numbered as in `docs/labs/dynamic_reflections.md`.
pub trait Tasks: Sync {
    /// Task 1a. `None` for `GL_FRAMEBUFFER_COMPLETE`; otherwise a message that
    /// names the status (its GL name, e.g. `GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT`)
    /// and what it means.
    fn framebuffer_error(&self, status: u32) -> Option<String>;

    /// Task 1b. Slide "FBO – création": a framebuffer object, a cube map
    /// texture of `size`² RGBA16F faces (linear filtering, no mipmaps, clamped),
    /// its face +X on `GL_COLOR_ATTACHMENT0`, and a depth render buffer on
    /// `GL_DEPTH_ATTACHMENT`. Leave framebuffer 0 bound.
    fn create_cube_target(&self, gl: &Context, size: u32) -> CubeTarget;

    /// Task 2a. The view matrix of face `face` (GL's order +X, -X, +Y, -Y, +Z,
    /// -Z) of a cube map centred on `centre`, oriented as the cube map's face is.
    fn face_view(&self, centre: Vec3, face: usize) -> Mat4;

    /// Task 2b. The faces' projection: 90° field of view, aspect 1.
    fn face_projection(&self, near: f32, far: f32) -> Mat4;

    /// Task 3. Slide "À chaque image": each face `i` with `faces[i]`, drawn
    /// with `cameras.views[i]` and `cameras.projection` into the target's face `i`; then
    /// framebuffer 0 and the main viewport `main_viewport` (x, y, w, h) back.
    fn render_faces(
        &self,
        gl: &Context,
        target: &CubeTarget,
        faces: [bool; 6],
        cameras: &Cameras,
        main_viewport: [i32; 4],
        passes: &mut dyn FacePasses,
    );

    /// Task 4. Whether face `face` of a cube map centred on `centre` may see a
    /// sphere at `object` of radius `radius` (the handout's frustum test).
    fn face_sees(&self, face: usize, centre: Vec3, object: Vec3, radius: f32) -> bool;
}
}

/// The render target of task 1b: the framebuffer object, its cube colour
/// texture and its depth render buffer, of `size`² a face.
#[derive(Debug, Clone, Copy)]
pub struct CubeTarget {
    pub fbo: glow::Framebuffer,
    pub cube: glow::Texture,
    pub depth: glow::Renderbuffer,
    pub size: u32,
}

impl CubeTarget {
    /// The target's three objects, made by the student's task on `gl`, held to
    /// be deleted when dropped.
    pub fn owned(
        &self,
        gl: &Context,
    ) -> (
        crate::core::owned::Framebuffer,
        crate::core::owned::Texture,
        crate::core::owned::Renderbuffer,
    ) {
        use crate::core::owned::{Framebuffer, Renderbuffer, Texture};
        (
            Framebuffer::adopt(gl, self.fbo),
            Texture::adopt(gl, self.cube),
            Renderbuffer::adopt(gl, self.depth),
        )
    }
}

crate::lab! {
    /// The lab, on both sides' tasks, with the environment_mapping lab's solution
    /// for the distant environment's cube map.
    pub struct DynamicReflections { environment: em::Tasks }
    info: "dynamic_reflections", "Dynamic reflections through framebuffer objects", "Réflexions dynamiques … FBO", scene::SCENES;
    probes: probes::all; render: Self::picture; bench: bench::run; window: app::run;
}
