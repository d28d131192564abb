//! The independent reference of a mirror frame: no stencil, no clip distance, no
//! reflected view. The geometry in front of the mirror is cut by the plane and
//! mirrored on the CPU, drawn as ordinary geometry, and composited on the CPU into
//! the pixels where the mirror is the nearest surface, with the mirror's tint
//! blended as the GL blend unit does.

use super::scene::{self, Scene};
use crate::core::{render_rgba8, GpuMesh};
use crate::geometry::{self, MeshData};
use crate::grading::Failure;
use crate::Context;
use glam::{Mat3, Mat4, Vec3, Vec4};
use glow::HasContext;
use std::path::Path;

/// The reflection about the plane through `p` with unit normal `n`, by the
/// direct form (Householder): the framework's own, for this reference.
pub fn householder(n: Vec3, p: Vec3) -> Mat4 {
    let l = Mat3::IDENTITY - 2.0 * Mat3::from_cols(n * n.x, n * n.y, n * n.z);
    Mat4::from_cols(
        l.x_axis.extend(0.0),
        l.y_axis.extend(0.0),
        l.z_axis.extend(0.0),
        (2.0 * p.dot(n) * n).extend(1.0),
    )
}

/// A mesh mirrored by `m` (a reflection): positions and normals, and the winding
/// reversed so that its front faces stay counter-clockwise.
fn mirrored(mesh: &MeshData, m: Mat4) -> MeshData {
    let l = Mat3::from_mat4(m);
    MeshData {
        positions: mesh
            .positions
            .iter()
            .map(|p| m.transform_point3(*p))
            .collect(),
        normals: mesh
            .normals
            .iter()
            .map(|n| (l * *n).normalize_or_zero())
            .collect(),
        uvs: mesh.uvs.clone(),
        indices: mesh.indices.iter().map(|t| [t[0], t[2], t[1]]).collect(),
        tangents: None,
    }
}

/// Draws meshes with the lab's program on the solution's GLSL in `glsl` (nothing
/// here clips).
fn draw(
    gl: &Context,
    glsl: &Path,
    s: &Scene,
    meshes: &[(MeshData, Vec3)],
    light: Vec3,
    size: (u32, u32),
    mirror_flat: bool,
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
        if mirror_flat {
            let gpu = GpuMesh::new(gl, &s.mirror.mesh())?;
            prog.set_i32("u_flat", 1);
            prog.set_vec3("u_albedo", Vec3::new(1.0, 0.0, 1.0));
            prog.set_f32("u_alpha", 1.0);
            gpu.draw();
        }
        Ok(())
    })
}

/// The scene as if the mirror were a plain part of the wall.
pub fn without_mirror(
    gl: &Context,
    glsl: &Path,
    s: &Scene,
    size: (u32, u32),
) -> Result<image::RgbaImage, Failure> {
    let all: Vec<(MeshData, Vec3)> = s
        .objects
        .iter()
        .map(|o| (o.mesh.clone(), o.albedo))
        .collect();
    draw(gl, glsl, s, &all, s.light, size, false)
}

/// The pixels the mirror's polygon covers, drawn alone (row-major, top-down).
pub fn coverage(
    gl: &Context,
    glsl: &Path,
    s: &Scene,
    size: (u32, u32),
) -> Result<Vec<bool>, Failure> {
    let img = draw(gl, glsl, s, &[], s.light, size, true)?;
    Ok(img.pixels().map(|p| p.0 == [255, 0, 255, 255]).collect())
}

/// The reference frame of `s`, and the mask of the pixels where the mirror shows.
pub fn frame(
    gl: &Context,
    glsl: &Path,
    s: &Scene,
    size: (u32, u32),
) -> Result<(image::RgbaImage, Vec<bool>), Failure> {
    let all: Vec<(MeshData, Vec3)> = s
        .objects
        .iter()
        .map(|o| (o.mesh.clone(), o.albedo))
        .collect();
    // The scene with the mirror drawn last in a colour of its own: its pixels are
    // the mask, and every other pixel is the scene's own (all the mask's are
    // replaced below).
    let marked = draw(gl, glsl, s, &all, s.light, size, true)?;
    let mask: Vec<bool> = marked.pixels().map(|p| p.0 == [255, 0, 255, 255]).collect();
    let m = householder(s.mirror.normal, s.mirror.center);
    let front: Vec<(MeshData, Vec3)> = s
        .objects
        .iter()
        .map(|o| {
            (
                mirrored(&geometry::clip_by_plane(&o.mesh, s.mirror.plane()), m),
                o.albedo,
            )
        })
        .filter(|(mesh, _)| !mesh.indices.is_empty())
        .collect();
    // The light mirrored too: n' · l' = n · l, the object lit as it is.
    let light = Mat3::from_mat4(m) * s.light;
    let reflection = draw(gl, glsl, s, &front, light, size, false)?;
    let mut out = marked;
    let tint = scene::TINT.to_array().map(|c| c * 255.0);
    let a = scene::TINT_ALPHA;
    for ((px, r), &inside) in out.pixels_mut().zip(reflection.pixels()).zip(&mask) {
        if inside {
            for c in 0..3 {
                px[c] = (a * tint[c] + (1.0 - a) * r[c] as f32).round() as u8;
            }
        }
    }
    Ok((out, mask))
}
