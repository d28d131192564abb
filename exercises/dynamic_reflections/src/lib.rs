//! Lab `dynamic_reflections`: your tasks. Read `docs/labs/dynamic_reflections.md`
//! first. Replace each `todo!()`; `labs grade dynamic_reflections` tells you how
//! you are doing, `labs run dynamic_reflections` shows the result (and the
//! reference, and their difference). All tasks are Rust: the calls of the slides.

#![allow(unused_variables, unused_imports)]

use framework::glam::{Mat4, Vec3};
use framework::glow::{self, HasContext};
use framework::labs::dynamic_reflections::{Cameras, CubeTarget, FacePasses, Tasks};
use framework::Context;

pub struct Exercise;

impl Tasks for Exercise {
    /// Task 1a. What `glCheckFramebufferStatus` said, as a message: `None` when
    /// complete; otherwise the status's GL name and what it means.
    fn framebuffer_error(&self, status: u32) -> Option<String> {
        todo!("task 1a, framebuffer_error")
    }

    /// Task 1b. Slide "FBO – création": the framebuffer object, its cube
    /// texture (six faces) and its depth render buffer.
    fn create_cube_target(&self, gl: &Context, size: u32) -> CubeTarget {
        todo!("task 1b, create_cube_target")
    }

    /// Task 2a. The camera of face `face`, at `centre`, oriented as GL's cube
    /// map orients that face (the handout's table).
    fn face_view(&self, centre: Vec3, face: usize) -> Mat4 {
        todo!("task 2a, face_view")
    }

    /// Task 2b. The faces' projection.
    fn face_projection(&self, near: f32, far: f32) -> Mat4 {
        todo!("task 2b, face_projection")
    }

    /// Task 3. Slide "Réflexions dynamiques — À chaque image", for the faces asked for.
    fn render_faces(
        &self,
        gl: &Context,
        target: &CubeTarget,
        faces: [bool; 6],
        cameras: &Cameras,
        main_viewport: [i32; 4],
        passes: &mut dyn FacePasses,
    ) {
        todo!("task 3, render_faces")
    }

    /// Task 4. Whether the face's frustum may hold the sphere (the handout's test).
    fn face_sees(&self, face: usize, centre: Vec3, object: Vec3, radius: f32) -> bool {
        todo!("task 4, face_sees")
    }
}
