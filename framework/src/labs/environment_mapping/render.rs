//! The lab's scenes: a mirror object in an environment stored by one of four
//! parameterisations, looked up per fragment or per vertex, and the background
//! drawn last, on the far plane, where no object covers it.

use super::Tasks;
use crate::camera::OrbitCamera;
use crate::core::preprocess::Todo;
use crate::core::{owned, GpuMesh, Program, Texture2d};
use crate::envmap::sky::rotation;
use crate::envmap::window::Code;
use crate::envmap::{Environment, Mode};
use crate::geometry::{self, MeshData};
use crate::grading::{catch, Failure};
use crate::Context;
use glam::{DVec2, Mat4, Vec3};
use glow::HasContext;

/// The scenes `labs render` draws; the first four are graded.
pub const SCENES: [&str; 6] = [
    "sphere_cube",
    "torus_cube",
    "torus_cube_vertex",
    "sphere_sphere_map",
    "sphere_dual_paraboloid",
    "sphere_lat_long",
];
pub const GRADED: [&str; 4] = [SCENES[0], SCENES[1], SCENES[2], SCENES[3]];

/// How the environment is stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mapping {
    Cube,
    SphereMap,
    DualParaboloid,
    LatLong,
}

impl Mapping {
    pub const ALL: [Mapping; 4] = [
        Mapping::Cube,
        Mapping::SphereMap,
        Mapping::DualParaboloid,
        Mapping::LatLong,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Mapping::Cube => "cube",
            Mapping::SphereMap => "sphere_map",
            Mapping::DualParaboloid => "dual_paraboloid",
            Mapping::LatLong => "lat_long",
        }
    }

    fn define(self) -> &'static str {
        match self {
            Mapping::Cube => "CUBE_MAP",
            Mapping::SphereMap => "SPHERE_MAP",
            Mapping::DualParaboloid => "DUAL_PARABOLOID",
            Mapping::LatLong => "LAT_LONG",
        }
    }

    /// The tasks whose code a picture with this mapping runs: the map's own and
    /// the reflected vector's.
    pub fn tasks(self) -> &'static [&'static str] {
        match self {
            Mapping::Cube => &["upload_cube_map", "world_reflection"],
            Mapping::SphereMap => &["sphere_map_direction", "world_reflection", "sphere_map_st"],
            Mapping::DualParaboloid | Mapping::LatLong => &["world_reflection"],
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    Sphere,
    Torus,
}

#[derive(Clone, PartialEq)]
pub struct Scene {
    pub shape: Shape,
    pub mapping: Mapping,
    /// The reflected vector computed per vertex and interpolated, not per fragment.
    pub per_vertex: bool,
    pub environment: &'static str,
    /// The sphere's slices (its stacks are half as many); the torus is fixed.
    pub detail: u32,
    /// A cube face's side, or the 2D map's height.
    pub size: u32,
    pub camera: OrbitCamera,
    pub exposure: f32,
}

/// One of [`SCENES`].
pub fn scene(name: &str) -> Option<Scene> {
    let sphere = |mapping| Scene {
        shape: Shape::Sphere,
        mapping,
        per_vertex: false,
        environment: "analytic",
        detail: 64,
        size: if mapping == Mapping::Cube { 128 } else { 256 },
        camera: OrbitCamera::new(Vec3::ZERO, 3.2, 0.5, 0.3),
        exposure: 1.0,
    };
    let torus = |per_vertex| Scene {
        shape: Shape::Torus,
        per_vertex,
        environment: "city",
        camera: OrbitCamera::new(Vec3::ZERO, 3.6, -0.4, 0.45),
        exposure: 0.4,
        ..sphere(Mapping::Cube)
    };
    Some(match name {
        "sphere_cube" => sphere(Mapping::Cube),
        "torus_cube" => torus(false),
        "torus_cube_vertex" => torus(true),
        "sphere_sphere_map" => sphere(Mapping::SphereMap),
        "sphere_dual_paraboloid" => sphere(Mapping::DualParaboloid),
        "sphere_lat_long" => sphere(Mapping::LatLong),
        _ => return None,
    })
}

/// The torus of the scenes: radii, and its turn about X.
const TORUS: (f32, f32, f32) = (0.9, 0.38, 1.0);

impl Scene {
    /// The exact surface the mesh approximates, for the truth.
    #[cfg(feature = "truth")]
    pub fn surface(&self) -> super::truth::Surface {
        use super::truth::Surface;
        match self.shape {
            Shape::Sphere => Surface::Sphere,
            Shape::Torus => Surface::Torus {
                major: TORUS.0 as f64,
                minor: TORUS.1 as f64,
                rotation: glam::DMat3::from_rotation_x(TORUS.2 as f64),
            },
        }
    }

    pub fn mesh(&self) -> (MeshData, Mat4) {
        match self.shape {
            Shape::Sphere => (
                geometry::uv_sphere(self.detail, self.detail / 2),
                Mat4::IDENTITY,
            ),
            // Coarse enough that per-vertex interpolation shows.
            Shape::Torus => (
                geometry::torus(TORUS.0, TORUS.1, 40, 20),
                Mat4::from_rotation_x(TORUS.2),
            ),
        }
    }
}

/// The 2D map of `mapping` (`2 size`×`size`, or `size`² for the sphere map),
/// RGBA rows, row `j` at `t = (j + ½) / size`; the sphere map is made for the
/// view `view` (it stores view-space directions) with `tasks`' inverse.
pub fn map_2d(
    tasks: &dyn Tasks,
    env: &Environment,
    mapping: Mapping,
    size: u32,
    view: Mat4,
) -> Result<((u32, u32), Vec<f32>), Failure> {
    let (w, h) = match mapping {
        Mapping::SphereMap => (size, size),
        _ => (2 * size, size),
    };
    let to_world = rotation(view).transpose();
    let mut data = Vec::with_capacity((w * h * 4) as usize);
    for j in 0..h {
        for i in 0..w {
            let st = crate::envmap::environment::texel_centre(i, j, (w, h));
            let d = match mapping {
                Mapping::SphereMap => tasks
                    .sphere_map_direction(st.as_vec2())
                    .map(|r| to_world * r),
                Mapping::DualParaboloid => {
                    let face = (i >= size) as usize;
                    let local = DVec2::new(st.x * 2.0 - face as f64, st.y);
                    super::inverse::dual_paraboloid_direction(face, local).map(|d| d.as_vec3())
                }
                Mapping::LatLong => Some(super::inverse::lat_long_direction(st).as_vec3()),
                Mapping::Cube => None,
            };
            let c = d
                .filter(|d| d.is_finite() && *d != Vec3::ZERO)
                .map_or(Vec3::ZERO, |d| env.radiance(d));
            data.extend(c.extend(1.0).to_array());
        }
    }
    Ok(((w, h), data))
}

pub use crate::envmap::sky::Frame;

/// A scene uploaded and ready to draw.
pub struct Prepared {
    object: Program,
    sky: Program,
    mesh: GpuMesh,
    model: Mat4,
    /// The cube map drawn: the scene's own, or another's (see [`Self::swap_cube`]).
    cube: Option<glow::Texture>,
    /// The scene's own cube map, deleted with it whatever it draws.
    _own_cube: Option<owned::Texture>,
    map: Option<Texture2d>,
    vao: owned::VertexArray,
    exposure: f32,
    gl: Context,
    /// Why a part of the scene is missing (lenient modes).
    pub notes: Vec<String>,
    /// GLSL tasks still marked `#pragma labs_todo` among those the scene runs.
    pub todos: Vec<Todo>,
}

impl Prepared {
    /// `scene` with `code`: a probe's fails where a task it needs is not done,
    /// a picture's or a window's draws what it can and notes the rest.
    pub fn new(
        gl: &Context,
        code: &Code<'_, dyn Tasks + '_>,
        scene: &Scene,
    ) -> Result<Self, Failure> {
        let (tasks, glsl, mode) = (code.tasks, code.glsl.as_path(), code.mode);
        let env = Environment::named(scene.environment)?;
        let mut notes = vec![];
        // A task not done yet: the probe fails with it, a picture notes it.
        let mut lenient = |f: Failure, what: &str| -> Result<(), Failure> {
            if mode == Mode::Probe {
                return Err(f);
            }
            notes.push(format!("{what}: {}", f.message()));
            Ok(())
        };
        // What is drawn while a map's task is not done: the latitude-longitude
        // map, which the scaffold builds alone.
        let mut mapping = scene.mapping;
        let (mut cube, mut map) = (None, None);
        if mapping == Mapping::Cube {
            let faces = crate::envmap::directions::cube_faces(&env, scene.size);
            match catch(|| tasks.upload_cube_map(gl, scene.size, &faces)) {
                Ok(t) => cube = Some(t),
                Err(f) => {
                    lenient(
                        f,
                        "the cube map (task 4), drawn with the latitude-longitude map meanwhile",
                    )?;
                    mapping = Mapping::LatLong;
                }
            }
        }
        if mapping != Mapping::Cube {
            let view = scene.camera.view();
            let built =
                match catch(|| map_2d(tasks, &env, mapping, scene.size, view)).and_then(|r| r) {
                    Ok(m) => m,
                    Err(f) => {
                        lenient(
                        f,
                        "the sphere map (task 2c), drawn with the latitude-longitude map meanwhile",
                    )?;
                        mapping = Mapping::LatLong;
                        map_2d(tasks, &env, mapping, scene.size, view)?
                    }
                };
            let ((w, h), data) = built;
            let tex = Texture2d::from_rgba32f(gl, w, h, &data)?;
            let wrap = if mapping == Mapping::LatLong {
                glow::REPEAT
            } else {
                glow::CLAMP_TO_EDGE
            };
            // SAFETY: the texture was just made on this context.
            unsafe {
                gl.bind_texture(glow::TEXTURE_2D, Some(tex.raw));
                gl.tex_parameter_i32(glow::TEXTURE_2D, glow::TEXTURE_WRAP_S, wrap as i32);
                gl.tex_parameter_i32(
                    glow::TEXTURE_2D,
                    glow::TEXTURE_WRAP_T,
                    glow::CLAMP_TO_EDGE as i32,
                );
            }
            map = Some(tex);
        }
        let mut defines = vec![mapping.define().to_string()];
        if scene.per_vertex {
            defines.push("PER_VERTEX".into());
        }
        if mode == Mode::Window {
            defines.push("DISPLAY_OUTPUT".into());
        }
        let program = |vert, frag, defines: &[String]| {
            crate::assets::program(gl, (vert, frag), defines, glsl)
        };
        let object_program = |defines: &[String]| {
            program(
                "environment_mapping/object.vert",
                "environment_mapping/object.frag",
                defines,
            )
        };
        let object = object_program(&defines)?;
        let sky = program(
            "environment_mapping/sky.vert",
            "environment_mapping/sky.frag",
            &defines,
        )?;
        let todos = crate::core::preprocess::left_in_scene(
            object.todos.iter().chain(&sky.todos),
            mapping.tasks(),
            mode == Mode::Probe,
        )?;
        // A reflection still marked gives a constant colour: the object drawn
        // as the scaffold's placeholder says plainly that it is not done.
        let mut object = object;
        if let Some(note) =
            crate::lab::background::placeholder_note(super::INFO.name, &todos, |_| true)
        {
            notes.push(note);
            let mut d = defines.clone();
            d.push("PLACEHOLDER".into());
            object = object_program(&d)?;
        }
        let (mesh, model) = scene.mesh();
        mesh.validate("environment_mapping scene")?;
        // A VAO for the attribute-less sky triangle.
        let vao = owned::VertexArray::new(gl)?;
        Ok(Self {
            object,
            sky,
            mesh: GpuMesh::new(gl, &mesh)?,
            model,
            cube,
            _own_cube: cube.map(|c| owned::Texture::adopt(gl, c)),
            map,
            vao,
            exposure: scene.exposure,
            gl: gl.clone(),
            notes,
            todos,
        })
    }

    /// Puts `cube` in place of the scene's cube map and gives the one it held
    /// back, so that another lab's map (a dynamic one) is drawn as this lab
    /// draws its own; the scene deletes only its own, whichever it draws.
    pub fn swap_cube(&mut self, cube: Option<glow::Texture>) -> Option<glow::Texture> {
        std::mem::replace(&mut self.cube, cube)
    }

    fn bind_environment(&self, p: &Program, view: Mat4) {
        p.bind();
        p.set_f32("u_exposure", self.exposure);
        p.set_mat3("u_world_to_view", rotation(view));
        p.set_mat3("u_view_to_world", rotation(view).transpose());
        // SAFETY: the textures belong to this context.
        unsafe {
            self.gl.active_texture(glow::TEXTURE0);
            // Both targets, so that no other scene's map is left to be read.
            self.gl.bind_texture(glow::TEXTURE_CUBE_MAP, self.cube);
            self.gl
                .bind_texture(glow::TEXTURE_2D, self.map.as_ref().map(|m| m.raw));
        }
        p.set_i32(
            if self.cube.is_some() {
                "u_cube"
            } else {
                "u_map"
            },
            0,
        );
    }

    /// The object, then the background where nothing covers the far plane
    /// (`sky_first`: the background first, everywhere, as a scene that does not
    /// skip covered pixels would; for the benchmark).
    pub fn draw(&self, camera: &OrbitCamera, aspect: f32, sky_first: bool) {
        self.draw_parts(camera, aspect, Some(sky_first));
    }

    fn draw_parts(&self, camera: &OrbitCamera, aspect: f32, sky: Option<bool>) {
        let gl = &self.gl;
        let (view, projection) = (camera.view(), camera.projection(aspect));
        let draw_object = || {
            if crate::lab::background::hides_objects() {
                return;
            }
            self.bind_environment(&self.object, view);
            self.object.set_mat4("u_model_view", view * self.model);
            self.object.set_mat4("u_projection", projection);
            // SAFETY: plain state on the current context.
            unsafe {
                gl.enable(glow::DEPTH_TEST);
                gl.depth_func(glow::LESS);
                gl.depth_mask(true);
            }
            self.mesh.draw();
        };
        let draw_sky = |func: u32| {
            self.bind_environment(&self.sky, view);
            let sky_inverse = (projection * Mat4::from_mat3(rotation(view))).inverse();
            self.sky.set_mat4("u_sky_inverse", sky_inverse);
            // SAFETY: plain state; the VAO belongs to this context.
            unsafe {
                gl.enable(glow::DEPTH_TEST);
                gl.depth_func(func);
                gl.depth_mask(false);
                gl.bind_vertex_array(Some(self.vao.raw));
                gl.draw_arrays(glow::TRIANGLES, 0, 3);
                gl.bind_vertex_array(None);
                gl.depth_mask(true);
                gl.depth_func(glow::LESS);
            }
        };
        match sky {
            Some(true) => {
                draw_sky(glow::ALWAYS);
                draw_object();
            }
            Some(false) => {
                draw_object();
                draw_sky(glow::LEQUAL);
            }
            None => draw_object(),
        }
    }

    /// The object alone, no background: the benchmark's baseline.
    pub fn draw_object_only(&self, camera: &OrbitCamera, aspect: f32) {
        self.draw_parts(camera, aspect, None);
    }
}

impl crate::envmap::sky::Drawn for Prepared {
    fn draw_view(&self, camera: &OrbitCamera, [_, _, w, h]: [i32; 4]) {
        self.draw(camera, w as f32 / h as f32, false);
    }
}
