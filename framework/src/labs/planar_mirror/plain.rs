//! The scene drawn plainly, with the lab's program and nothing clipped or
//! mirrored: what `labs render` shows while the mirror's tasks are not done,
//! and what the reference composites its frame from.

use super::scene::Scene;
use crate::core::{render_rgba8, GpuMesh};
use crate::geometry::MeshData;
use crate::grading::Failure;
use crate::Context;
use glam::{Vec3, Vec4};
use glow::HasContext;
use std::path::Path;

/// What [`draw`] draws of the mirror.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Mirror {
    /// Nothing: the wall shows where the mirror is.
    Left,
    /// Flat magenta, the reference's mark of where the mirror is.
    Marked,
    /// common/placeholder.glsl's grey stripes: the skeleton's mirror while its
    /// tasks are not done.
    Placeholder,
}

/// Draws meshes with the lab's program on the solution's GLSL in `glsl` (nothing
/// here clips).
pub(super) fn draw(
    gl: &Context,
    glsl: &Path,
    s: &Scene,
    meshes: &[(MeshData, Vec3)],
    light: Vec3,
    size: (u32, u32),
    mirror: Mirror,
) -> Result<image::RgbaImage, Failure> {
    let prog = super::passes::program(gl, glsl)?;
    render_rgba8(gl, size, || {
        // SAFETY: plain state calls on the current context.
        unsafe {
            gl.enable(glow::DEPTH_TEST);
            gl.enable(glow::CULL_FACE);
            gl.clear_color(0.02, 0.02, 0.03, 1.0);
            gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
        }
        prog.bind();
        prog.set_mat4("u_view", s.camera.view());
        prog.set_mat4(
            "u_projection",
            s.camera.projection(size.0 as f32 / size.1 as f32),
        );
        prog.set_vec4("u_clip_plane", Vec4::W);
        prog.set_vec3("u_light", light);
        for (mesh, albedo) in meshes {
            let gpu = GpuMesh::new(gl, mesh)?;
            prog.set_i32("u_flat", 0);
            prog.set_vec3("u_albedo", *albedo);
            gpu.draw();
        }
        if mirror != Mirror::Left {
            let gpu = GpuMesh::new(gl, &s.mirror.mesh())?;
            prog.set_i32("u_flat", if mirror == Mirror::Marked { 1 } else { 2 });
            prog.set_vec3("u_albedo", Vec3::new(1.0, 0.0, 1.0));
            prog.set_f32("u_alpha", 1.0);
            gpu.draw();
        }
        Ok(())
    })
}

/// The scene without the mirror's passes: the mirror a plain part of the wall
/// (`Mirror::Left`) or the skeleton's placeholder (`Mirror::Placeholder`).
pub(super) fn without_mirror(
    gl: &Context,
    glsl: &Path,
    s: &Scene,
    size: (u32, u32),
    mirror: Mirror,
) -> Result<image::RgbaImage, Failure> {
    let all: Vec<(MeshData, Vec3)> = s
        .objects
        .iter()
        .map(|o| (o.mesh.clone(), o.albedo))
        .collect();
    draw(gl, glsl, s, &all, s.light, size, mirror)
}
