//! The normal-mapped mesh pass of normal_mapping's scaffold (`shaders/normal_mapping/mesh.*`
//! with a side's `tasks.glsl`), which normal_map_generation draws its bakes with.

use crate::camera::OrbitCamera;
use crate::core::{GpuMesh, Program, Texture2d};
use crate::grading::Failure;
use crate::Context;
use glam::{Mat3, Mat4, Vec2, Vec3};
use std::path::Path;

/// The program's variants: plain, a tangent-space map, an object-space map.
pub const PROGRAM_DEFINES: [&[&str]; 3] = [
    &[],
    &["HAS_TANGENT", "TANGENT_SPACE_MAP"],
    &["OBJECT_SPACE_MAP"],
];

/// Compiles the mesh program in variant `i` of [`PROGRAM_DEFINES`].
/// `glsl`: the folder of the `tasks.glsl` it includes.
pub fn mesh_program(gl: &Context, glsl: &Path, variant: usize) -> Result<Program, Failure> {
    let defines: Vec<String> = PROGRAM_DEFINES[variant]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let shaders = ("normal_mapping/mesh.vert", "normal_mapping/mesh.frag");
    crate::assets::program(gl, shaders, &defines, glsl)
}

/// One mesh with the mesh program: its uniforms, its normal map on unit 0.
/// `light_view`: the unit direction towards the light, in view space.
#[allow(clippy::too_many_arguments)]
pub fn draw_mesh(
    prog: &Program,
    mesh: &GpuMesh,
    model: Mat4,
    map: Option<&Texture2d>,
    uv_scale: Vec2,
    camera: &OrbitCamera,
    light_view: Vec3,
    aspect: f32,
) {
    if crate::lab::background::hides_objects() {
        return;
    }
    let view = camera.view();
    prog.bind();
    prog.set_mat4("u_model", model);
    prog.set_mat4("u_view", view);
    prog.set_mat4("u_projection", camera.projection(aspect));
    prog.set_mat3(
        "u_normal_matrix",
        Mat3::from_mat4(view * model).inverse().transpose(),
    );
    prog.set_vec3("u_light_view", light_view);
    prog.set_vec3("u_albedo", Vec3::new(0.72, 0.45, 0.33));
    prog.set_i32("u_normal_map", 0);
    prog.set_vec2("u_uv_scale", uv_scale);
    if let Some(map) = map {
        map.bind(0);
    }
    mesh.draw();
}
