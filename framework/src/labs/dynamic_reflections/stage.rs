//! What the scene is drawn with (its programs, meshes and the distant
//! environment), and the passes task 3 calls, recording what it does with them.

use super::scene::Marker;
use super::{CubeTarget, FacePasses};
use crate::core::framebuffer::Attached;
use crate::core::{owned, GpuMesh, Program};
use crate::grading::Failure;
use crate::labs::environment_mapping as em;
use crate::Context;
use glam::{Mat3, Mat4, Vec3};
use glow::HasContext;

/// The near and far planes of the faces' cameras.
pub const FACE_PLANES: (f32, f32) = (0.05, 100.0);

/// The programs and meshes the scene draws with.
pub struct Stage {
    markers: Program,
    program_sky: Program,
    mirror: Program,
    sphere: GpuMesh,
    /// The mirror: a sphere of [`Stage::mirror_radius`] about [`Stage::mirror_centre`].
    mirror_sphere: GpuMesh,
    mirror_radius: f32,
    mirror_centre: Vec3,
    /// The distant environment, uploaded by the environment_mapping lab's solution.
    environment: owned::Texture,
    vao: owned::VertexArray,
    gl: Context,
    /// Whether the surroundings include the distant environment (the
    /// orientation probe leaves it out: markers on black).
    pub sky: bool,
}

impl Stage {
    pub fn new(gl: &Context, env: &dyn em::Tasks) -> Result<Self, Failure> {
        let em_glsl = crate::envmap::solution_glsl();
        let program = |vert, frag, defines: &[String]| {
            crate::assets::program(gl, (vert, frag), defines, &em_glsl)
        };
        let cube = ["CUBE_MAP".to_string()];
        let faces = crate::envmap::directions::cube_faces(
            &crate::envmap::environment::Environment::Analytic,
            64,
        );
        let environment = crate::envmap::upload(gl, env, 64, &faces)?;
        // A VAO for the attribute-less sky triangle.
        let vao = owned::VertexArray::new(gl)?;
        Ok(Self {
            markers: program(
                "dynamic_reflections/marker.vert",
                "dynamic_reflections/marker.frag",
                &[],
            )?,
            program_sky: crate::envmap::sky::program(gl, false)?,
            mirror: program(
                "environment_mapping/object.vert",
                "environment_mapping/object.frag",
                &cube,
            )?,
            sphere: GpuMesh::new(gl, &crate::geometry::uv_sphere(64, 32))?,
            mirror_sphere: GpuMesh::new(gl, &crate::geometry::uv_sphere(64, 32))?,
            mirror_radius: 1.0,
            mirror_centre: Vec3::ZERO,
            environment,
            vao,
            gl: gl.clone(),
            sky: true,
        })
    }

    /// The environment and the markers, from a camera.
    pub fn draw_surroundings(&self, markers: &[Marker], view: Mat4, projection: Mat4) {
        let gl = &self.gl;
        // SAFETY: plain state on the current context.
        unsafe {
            gl.enable(glow::DEPTH_TEST);
            gl.depth_func(glow::LESS);
            gl.depth_mask(true);
            gl.enable(glow::CULL_FACE);
        }
        self.markers.bind();
        self.markers.set_mat4("u_view", view);
        self.markers.set_mat4("u_projection", projection);
        for m in markers {
            let model = Mat4::from_translation(m.centre) * Mat4::from_scale(Vec3::splat(m.radius));
            self.markers.set_mat4("u_model", model);
            self.markers.set_vec3("u_colour", m.colour);
            self.sphere.draw();
        }
        if !self.sky {
            // SAFETY: plain state on the current context.
            unsafe { gl.disable(glow::CULL_FACE) };
            return;
        }
        // SAFETY: the environment belongs to this context.
        unsafe {
            gl.active_texture(glow::TEXTURE0);
            gl.bind_texture(glow::TEXTURE_CUBE_MAP, Some(self.environment.raw));
        }
        crate::envmap::sky::draw_sky(gl, &self.program_sky, self.vao.raw, view, projection, 1.0);
        // SAFETY: plain state on the current context.
        unsafe {
            gl.disable(glow::CULL_FACE);
        }
    }

    /// The mirror sphere with the cube map `cube` (culling off: drawn into its
    /// own cube map, its inside would cover every face).
    pub fn draw_mirror(&self, cube: glow::Texture, view: Mat4, projection: Mat4) {
        if crate::lab::background::hides_objects() {
            return;
        }
        let p = &self.mirror;
        p.bind();
        p.set_f32("u_exposure", 1.0);
        p.set_mat4("u_model_view", view);
        p.set_mat4("u_projection", projection);
        p.set_mat3("u_view_to_world", Mat3::from_mat4(view).transpose());
        p.set_i32("u_cube", 0);
        // SAFETY: the cube belongs to this context.
        unsafe {
            self.gl.active_texture(glow::TEXTURE0);
            self.gl.bind_texture(glow::TEXTURE_CUBE_MAP, Some(cube));
            self.gl.enable(glow::DEPTH_TEST);
            self.gl.disable(glow::CULL_FACE);
        }
        self.mirror_sphere.draw();
    }

    /// The mirror's centre and radius, its mesh moved and scaled (not its model
    /// matrix: the environment_mapping shader takes mat3(model view) for the
    /// normals').
    pub fn set_mirror(&mut self, centre: Vec3, radius: f32) -> Result<(), Failure> {
        let mut mesh = crate::geometry::uv_sphere(64, 32);
        for p in &mut mesh.positions {
            *p = centre + *p * radius;
        }
        self.mirror_sphere = GpuMesh::new(&self.gl, &mesh)?;
        self.mirror_radius = radius;
        self.mirror_centre = centre;
        Ok(())
    }

    pub fn mirror_radius(&self) -> f32 {
        self.mirror_radius
    }

    /// Where the cube map is rendered from.
    pub fn mirror_centre(&self) -> Vec3 {
        self.mirror_centre
    }

    pub fn environment(&self) -> glow::Texture {
        self.environment.raw
    }
}

/// One call of [`FacePasses::surroundings`] as the scaffold saw it: the
/// viewport, whether the target's framebuffer was bound for drawing, which of
/// its cube's faces was on colour attachment 0 (-1: none of them), and the view.
#[derive(Debug, Clone, Copy)]
pub struct Call {
    pub viewport: [i32; 4],
    pub target_bound: bool,
    pub face: i32,
    pub view: Mat4,
}

/// The scaffold's passes, recording what task 3 does with them.
pub struct Passes<'a> {
    pub stage: &'a Stage,
    pub markers: &'a [Marker],
    pub target: CubeTarget,
    pub calls: Vec<Call>,
    pub mirror_calls: usize,
}

impl FacePasses for Passes<'_> {
    fn surroundings(&mut self, view: Mat4, projection: Mat4) {
        let gl = &self.stage.gl;
        // SAFETY: queries on the current context.
        let call = unsafe {
            let mut viewport = [0; 4];
            gl.get_parameter_i32_slice(glow::VIEWPORT, &mut viewport);
            let bound = gl.get_parameter_i32(glow::DRAW_FRAMEBUFFER_BINDING) as u32
                == self.target.fbo.0.get();
            let colour = Attached::read(gl, glow::COLOR_ATTACHMENT0);
            let face = if bound && colour.is_texture() && colour.name == self.target.cube.0.get() {
                colour.face - glow::TEXTURE_CUBE_MAP_POSITIVE_X as i32
            } else {
                -1
            };
            Call {
                viewport,
                target_bound: bound,
                face,
                view,
            }
        };
        self.calls.push(call);
        self.stage.draw_surroundings(self.markers, view, projection);
    }

    fn mirror(&mut self, view: Mat4, projection: Mat4) {
        self.mirror_calls += 1;
        self.stage.draw_mirror(self.target.cube, view, projection);
    }
}
