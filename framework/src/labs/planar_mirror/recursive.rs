//! Beyond the slides: two facing mirrors, N bounces. Each bounce is one more
//! level of the stencil: level `k` marks, inside the pixels at `k`, where the
//! next mirror shows (`GL_EQUAL k`, `GL_INCR`), resets the depth there, and draws
//! the scene reflected once more (`view · M_a · M_b · …`) where the stencil is
//! `k + 1`, clipped by the plane of the mirror it is seen through, with the
//! winding flipped at every bounce. The stencil ends holding each pixel's depth of
//! recursion; the mirrors' tint is blended once a level, so that deeper images
//! are dimmer.

use super::scene::householder;
use super::scene::{self, Mirror, Object};
use crate::camera::OrbitCamera;
use crate::core::{Framebuffer, GpuMesh};
use crate::geometry;
use crate::grading::Failure;
use crate::Context;
use glam::{Mat4, Vec2, Vec3, Vec4};
use glow::HasContext;

pub struct Facing {
    pub objects: Vec<Object>,
    /// `mirrors[0]` faces the camera; `mirrors[1]` is behind it.
    pub mirrors: [Mirror; 2],
    pub camera: OrbitCamera,
    pub light: Vec3,
}

pub fn facing() -> Facing {
    let mirror = |z: f32, normal: Vec3| Mirror {
        center: Vec3::new(0.0, 1.2, z),
        normal,
        // Y × n: the quad counter-clockwise seen from its reflecting side.
        u: Vec3::Y.cross(normal).normalize(),
        v: Vec3::Y,
        half: Vec2::new(1.3, 0.8),
    };
    let objects = vec![
        Object {
            mesh: geometry::plane(6.0, 1.0),
            albedo: Vec3::new(0.55, 0.55, 0.5),
            behind: false,
        },
        Object {
            mesh: geometry::uv_sphere(40, 20).transformed(Mat4::from_scale_rotation_translation(
                Vec3::splat(0.35),
                glam::Quat::IDENTITY,
                Vec3::new(0.45, 0.5, 0.1),
            )),
            albedo: Vec3::new(0.9, 0.4, 0.15),
            behind: false,
        },
        Object {
            mesh: geometry::torus(1.0, 0.35, 40, 20).transformed(
                Mat4::from_translation(Vec3::new(-0.5, 0.7, -0.3))
                    * Mat4::from_rotation_x(1.0)
                    * Mat4::from_scale(Vec3::splat(0.3)),
            ),
            albedo: Vec3::new(0.2, 0.4, 0.9),
            behind: false,
        },
    ];
    Facing {
        objects,
        mirrors: [mirror(-1.5, Vec3::Z), mirror(1.5, -Vec3::Z)],
        camera: OrbitCamera::new(Vec3::new(0.0, 1.1, -1.5), 2.6, 0.35, 0.1),
        light: Vec3::new(0.35, 0.85, 0.5).normalize(),
    }
}

/// Renders `bounces` reflections; returns the frame and the stencil buffer (each
/// pixel's level of recursion), both top-down.
/// `glsl`: the solution's GLSL folder (its clip distance; the recursion is the
/// framework's, not a task).
pub fn render(
    gl: &Context,
    glsl: &std::path::Path,
    f: &Facing,
    bounces: u32,
    size: (u32, u32),
) -> Result<(image::RgbaImage, image::GrayImage), Failure> {
    let prog = super::passes::program(gl, glsl)?;
    let objects: Vec<(GpuMesh, Vec3)> = f
        .objects
        .iter()
        .map(|o| Ok((GpuMesh::new(gl, &o.mesh)?, o.albedo)))
        .collect::<Result<_, Failure>>()?;
    let mirrors = [
        GpuMesh::new(gl, &f.mirrors[0].mesh())?,
        GpuMesh::new(gl, &f.mirrors[1].mesh())?,
    ];
    let fb = Framebuffer::new(gl, size.0, size.1, false)?;
    fb.bind();
    let view = f.camera.view();
    prog.bind();
    prog.set_mat4(
        "u_projection",
        f.camera.projection(size.0 as f32 / size.1 as f32),
    );
    prog.set_vec3("u_light", f.light);
    let scene_at = |t: Mat4, plane: Vec4| {
        prog.set_mat4("u_view", view * t);
        prog.set_vec4("u_clip_plane", plane);
        prog.set_i32("u_flat", 0);
        for (m, albedo) in &objects {
            prog.set_vec3("u_albedo", *albedo);
            m.draw();
        }
    };
    let polygon = |mesh: &GpuMesh, t: Mat4, plane: Vec4, colour: Vec3, alpha: f32| {
        prog.set_mat4("u_view", view * t);
        prog.set_vec4("u_clip_plane", plane);
        prog.set_i32("u_flat", 1);
        prog.set_vec3("u_albedo", colour);
        prog.set_f32("u_alpha", alpha);
        mesh.draw();
    };
    let winding = |level: u32| {
        if level.is_multiple_of(2) {
            glow::CCW
        } else {
            glow::CW
        }
    };
    // SAFETY: state calls on the current context; every draw below is ours.
    unsafe {
        gl.enable(glow::DEPTH_TEST);
        gl.enable(glow::CULL_FACE);
        gl.enable(glow::STENCIL_TEST);
        gl.enable(glow::CLIP_DISTANCE0);
        gl.stencil_mask(0xFF);
        gl.clear_color(0.02, 0.02, 0.03, 1.0);
        gl.clear_stencil(0);
        gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT | glow::STENCIL_BUFFER_BIT);
        gl.stencil_func(glow::ALWAYS, 0, 0xFF);
        gl.stencil_op(glow::KEEP, glow::KEEP, glow::KEEP);
        gl.front_face(glow::CCW);
    }
    scene_at(Mat4::IDENTITY, Vec4::W);
    // The transform of each level, the mirror seen from it, the plane clipping it.
    let mut levels = vec![(Mat4::IDENTITY, 0usize, Vec4::W)];
    for level in 0..bounces {
        let (t, m, plane) = levels[level as usize];
        // SAFETY: as above.
        unsafe {
            gl.front_face(winding(level));
            gl.color_mask(false, false, false, false);
            gl.depth_mask(false);
            gl.stencil_func(glow::EQUAL, level as i32, 0xFF);
            gl.stencil_op(glow::KEEP, glow::KEEP, glow::INCR);
        }
        polygon(&mirrors[m], t, plane, Vec3::ONE, 1.0);
        // The next level starts from the far plane inside the mirror.
        unsafe {
            gl.stencil_func(glow::EQUAL, level as i32 + 1, 0xFF);
            gl.stencil_op(glow::KEEP, glow::KEEP, glow::KEEP);
            gl.depth_mask(true);
            gl.depth_range_f32(1.0, 1.0);
            gl.depth_func(glow::ALWAYS);
        }
        polygon(&mirrors[m], t, plane, Vec3::ONE, 1.0);
        unsafe {
            gl.depth_range_f32(0.0, 1.0);
            gl.depth_func(glow::LESS);
            gl.color_mask(true, true, true, true);
            gl.front_face(winding(level + 1));
        }
        let mirror = &f.mirrors[m];
        let next = t * householder(mirror.normal, mirror.center);
        scene_at(next, mirror.plane());
        levels.push((next, 1 - m, mirror.plane()));
    }
    // The tint, once a level: a pixel at level k is tinted k times.
    unsafe {
        gl.disable(glow::DEPTH_TEST);
        gl.disable(glow::CULL_FACE);
        gl.enable(glow::BLEND);
        gl.blend_func(glow::SRC_ALPHA, glow::ONE_MINUS_SRC_ALPHA);
    }
    for level in 1..=bounces {
        let (t, m, plane) = levels[level as usize - 1];
        unsafe { gl.stencil_func(glow::LEQUAL, level as i32, 0xFF) };
        polygon(&mirrors[m], t, plane, scene::TINT, scene::TINT_ALPHA);
    }
    let stencil = fb.read_stencil();
    super::passes::restore(gl);
    let img = fb.read_rgba8();
    unsafe { gl.bind_framebuffer(glow::FRAMEBUFFER, None) };
    Ok((img, stencil))
}
