//! The lab's scenes: a glossy object in an environment cube map, shaded from
//! the prefiltered map (built once, when the scene is prepared, never per
//! frame), by sampling its lobe per pixel, or through a glossy refraction; the
//! background last.

use super::given::Lobe;
use super::{env, PrefilterTarget, Tasks};
use crate::camera::OrbitCamera;
use crate::core::{owned, GpuMesh, Program};
pub use crate::envmap::sky::Mode;
use crate::envmap::window::Code;
use crate::geometry::{self, MeshData};
use crate::grading::{catch, Failure};
use crate::labs::environment_mapping as em;
use crate::Context;
use glam::{Mat3, Mat4, Vec3};
use glow::HasContext;
use std::path::Path;

/// The scenes `labs render` draws; the first four are graded.
pub const SCENES: [&str; 6] = [
    "sphere_city",
    "torus_sun",
    "sphere_sampled_sun",
    "sphere_refraction_city",
    "sphere_phong_city",
    "sphere_sampled_city",
];
pub const GRADED: [&str; 4] = [SCENES[0], SCENES[1], SCENES[2], SCENES[3]];

/// How the object's colour is found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Task 3: the prefiltered map at the roughness.
    Prefiltered,
    /// Task 2: the lobe sampled per pixel.
    Sampled,
    /// Task 5: the refracted direction in the prefiltered map.
    Refracted,
}

impl Method {
    pub const ALL: [Method; 3] = [Method::Prefiltered, Method::Sampled, Method::Refracted];

    pub fn name(self) -> &'static str {
        match self {
            Method::Prefiltered => "prefiltered",
            Method::Sampled => "sampled per pixel",
            Method::Refracted => "refracted, prefiltered",
        }
    }

    fn define(self) -> &'static str {
        match self {
            Method::Prefiltered => "PREFILTERED",
            Method::Sampled => "SAMPLED",
            Method::Refracted => "REFRACTED",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    Sphere,
    Torus,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    pub shape: Shape,
    pub method: Method,
    pub environment: &'static str,
    pub lobe: Lobe,
    pub roughness: f32,
    /// Samples per texel of the prefilter, or per pixel where sampled.
    pub samples: u32,
    /// Filtered importance sampling (task 4): each sample from the source's
    /// level of its solid angle.
    pub filtered: bool,
    /// The source cube map's face side; the prefiltered map's level 0 is as large.
    pub source_size: u32,
    pub levels: u32,
    pub ior: f32,
    pub camera: OrbitCamera,
    pub exposure: f32,
}

/// One of [`SCENES`].
pub fn scene(name: &str) -> Option<Scene> {
    let city = |method| Scene {
        shape: Shape::Sphere,
        method,
        environment: "city",
        lobe: Lobe::Ggx,
        roughness: 0.5,
        samples: 512,
        filtered: false,
        source_size: 64,
        levels: 6,
        ior: 1.5,
        camera: OrbitCamera::new(Vec3::ZERO, 3.2, -0.4, 0.3),
        exposure: 0.4,
    };
    let sun = |method| Scene {
        environment: "sun",
        roughness: 0.3,
        samples: 64,
        filtered: false,
        camera: OrbitCamera::new(Vec3::ZERO, 3.2, 0.5, 0.25),
        exposure: 1.0,
        ..city(method)
    };
    Some(match name {
        "sphere_city" => city(Method::Prefiltered),
        "torus_sun" => Scene {
            shape: Shape::Torus,
            filtered: true,
            ..sun(Method::Prefiltered)
        },
        "sphere_sampled_sun" => sun(Method::Sampled),
        "sphere_refraction_city" => Scene {
            roughness: 0.6,
            ..city(Method::Refracted)
        },
        "sphere_phong_city" => Scene {
            lobe: Lobe::Phong,
            samples: 64,
            filtered: true,
            ..city(Method::Prefiltered)
        },
        "sphere_sampled_city" => Scene {
            samples: 16,
            filtered: true,
            ..city(Method::Sampled)
        },
        _ => return None,
    })
}

impl Scene {
    /// Whether the scene builds the prefiltered map.
    pub fn prefilters(&self) -> bool {
        self.method != Method::Sampled
    }

    /// The tasks whose code a picture of this scene runs.
    pub fn tasks(&self) -> Vec<&'static str> {
        let mut t = vec!["hammersley", "lobe_sample", "sample_lobe"];
        if self.filtered {
            t.push("fis_lod");
        }
        if self.prefilters() {
            t.extend(["roughness_of_level", "prefilter_passes", "glossy_lookup"]);
        }
        if self.method == Method::Refracted {
            t.push("glossy_refraction");
        }
        t
    }

    pub fn mesh(&self) -> MeshData {
        match self.shape {
            Shape::Sphere => geometry::uv_sphere(64, 32),
            Shape::Torus => {
                geometry::torus(0.8, 0.35, 64, 32).transformed(Mat4::from_rotation_x(1.0))
            }
        }
    }
}

pub use crate::envmap::sky::Frame;

/// A scene uploaded, its map prefiltered, ready to draw.
pub struct Prepared {
    object: Program,
    sky: Program,
    mesh: GpuMesh,
    source: owned::Texture,
    /// The prefiltered map, where the method reads it.
    pub prefiltered: Option<owned::Texture>,
    vao: owned::VertexArray,
    pub scene: Scene,
    /// The prefilter's wall time on this context, in seconds (glFinish'ed).
    pub prefilter_seconds: f64,
    gl: Context,
    /// Why a part of the scene is missing (lenient modes), and what the input held.
    pub notes: Vec<String>,
}

/// The prefilter's settings.
#[derive(Debug, Clone, Copy)]
pub struct Filter {
    pub lobe: Lobe,
    pub samples: u32,
    pub filtered: bool,
    pub size: u32,
    pub levels: u32,
}

/// A cube map of `levels` levels, level `k` of side `size >> k` (at least 1),
/// face `f` of it uploaded from `texels(k, f, side)` (RGBA floats; `None`: left
/// undefined, for a render target) in `format`, `GL_TEXTURE_MAX_LEVEL` set; left
/// bound to `GL_TEXTURE_CUBE_MAP` for the caller's parameters.
pub fn cube_levels(
    gl: &Context,
    size: u32,
    levels: u32,
    format: u32,
    texels: impl Fn(u32, u32, i32) -> Option<Vec<f32>>,
) -> Result<owned::Texture, Failure> {
    let owner = owned::Texture::new(gl)?;
    let cube = owner.raw;
    // SAFETY: the new texture on the current context; each upload is one face
    // of `side`² RGBA floats or null.
    unsafe {
        gl.bind_texture(glow::TEXTURE_CUBE_MAP, Some(cube));
        for level in 0..levels {
            let side = (size >> level).max(1) as i32;
            for face in 0..6 {
                let data = texels(level, face, side);
                assert!(data
                    .as_ref()
                    .is_none_or(|d| d.len() == (side * side * 4) as usize));
                let bytes = data
                    .as_ref()
                    .map(|d| std::slice::from_raw_parts(d.as_ptr().cast::<u8>(), d.len() * 4));
                gl.tex_image_2d(
                    glow::TEXTURE_CUBE_MAP_POSITIVE_X + face,
                    level as i32,
                    format as i32,
                    side,
                    side,
                    0,
                    glow::RGBA,
                    glow::FLOAT,
                    glow::PixelUnpackData::Slice(bytes),
                );
            }
        }
        gl.tex_parameter_i32(
            glow::TEXTURE_CUBE_MAP,
            glow::TEXTURE_MAX_LEVEL,
            levels as i32 - 1,
        );
    }
    Ok(owner)
}

/// The prefiltered map of `source` (a cube map of `filter.size`² faces with its
/// MIP levels) by `tasks`' passes and the GLSL of `glsl`: a new RGBA16F cube
/// map of `filter.levels` levels.
pub fn prefilter(
    gl: &Context,
    tasks: &dyn Tasks,
    glsl: &Path,
    source: glow::Texture,
    filter: Filter,
) -> Result<owned::Texture, Failure> {
    let frag = "glossy_reflections/prefilter.frag";
    prefilter_by(gl, tasks, glsl, source, filter, (frag, &|_| {}))
}

/// [`prefilter`] by the fragment shader `frag` with its own uniforms set by
/// `uniforms` (the benchmark's study of FIS's error, `fis_study`).
pub fn prefilter_by(
    gl: &Context,
    tasks: &dyn Tasks,
    glsl: &Path,
    source: glow::Texture,
    filter: Filter,
    (frag, uniforms): (&str, &dyn Fn(&Program)),
) -> Result<owned::Texture, Failure> {
    let Filter {
        lobe,
        samples,
        filtered,
        size,
        levels,
    } = filter;
    let roughness = catch(|| {
        (0..levels)
            .map(|k| tasks.roughness_of_level(k, levels))
            .collect::<Vec<f32>>()
    })?;
    let program = crate::assets::program(gl, ("common/fullscreen.vert", frag), &[], glsl)?;
    let cube = cube_levels(gl, size, levels, glow::RGBA16F, |_, _, _| None)?;
    let (fbo, vao) = (owned::Framebuffer::new(gl)?, owned::VertexArray::new(gl)?);
    trilinear(gl);
    // SAFETY: the cube's parameters on the current context.
    unsafe {
        gl.tex_parameter_i32(glow::TEXTURE_CUBE_MAP, glow::TEXTURE_BASE_LEVEL, 0);
        gl.bind_texture(glow::TEXTURE_CUBE_MAP, None);
    }
    let target = PrefilterTarget {
        fbo: fbo.raw,
        cube: cube.raw,
        size,
        levels,
    };
    // SAFETY: plain state on the current context.
    let viewport = unsafe {
        let mut vp = [0; 4];
        gl.get_parameter_i32_slice(glow::VIEWPORT, &mut vp);
        gl.disable(glow::DEPTH_TEST);
        gl.disable(glow::CULL_FACE);
        gl.active_texture(glow::TEXTURE0);
        gl.bind_texture(glow::TEXTURE_CUBE_MAP, Some(source));
        gl.enable(glow::TEXTURE_CUBE_MAP_SEAMLESS);
        gl.bind_vertex_array(Some(vao.raw));
        vp
    };
    program.bind();
    program.set_i32("u_source", 0);
    program.set_i32("u_lobe", lobe.code());
    program.set_i32("u_count", samples as i32);
    program.set_f32("u_filter_size", if filtered { size as f32 } else { 0.0 });
    uniforms(&program);
    let mut draw = |face: usize, level: u32| {
        if face >= 6 || level >= levels {
            return;
        }
        program.bind();
        program.set_i32("u_face", face as i32);
        program.set_f32("u_size", (size >> level).max(1) as f32);
        program.set_f32("u_roughness", roughness[level as usize]);
        // SAFETY: the bound VAO and program, on the current context.
        unsafe { gl.draw_arrays(glow::TRIANGLES, 0, 3) };
    };
    let done = catch(|| tasks.prefilter_passes(gl, &target, &mut draw, viewport));
    // SAFETY: plain state on the current context; the pass's own objects go
    // with their owners.
    unsafe {
        gl.bind_vertex_array(None);
        gl.bind_framebuffer(glow::FRAMEBUFFER, None);
        gl.viewport(viewport[0], viewport[1], viewport[2], viewport[3]);
    }
    // The cube map is deleted here unless the passes succeed.
    done?;
    Ok(cube)
}

/// The bound cube map read trilinearly (between two levels), clamped at its
/// faces' edges (seamless filtering reads across them where it is on).
pub fn trilinear(gl: &Context) {
    let parameters = [
        (glow::TEXTURE_MIN_FILTER, glow::LINEAR_MIPMAP_LINEAR),
        (glow::TEXTURE_MAG_FILTER, glow::LINEAR),
        (glow::TEXTURE_WRAP_S, glow::CLAMP_TO_EDGE),
        (glow::TEXTURE_WRAP_T, glow::CLAMP_TO_EDGE),
        (glow::TEXTURE_WRAP_R, glow::CLAMP_TO_EDGE),
    ];
    for (name, value) in parameters {
        // SAFETY: the bound cube map's parameters, on the current context.
        unsafe { gl.tex_parameter_i32(glow::TEXTURE_CUBE_MAP, name, value as i32) };
    }
}

/// Every level of a cube map, RGB, GL's face order: level `k` holds six
/// `(size >> k)`² faces, row `j` at `t = (j + ½)/(size >> k)`.
pub fn read_levels(gl: &Context, cube: glow::Texture, size: u32, levels: u32) -> Vec<Vec<f32>> {
    (0..levels)
        .map(|level| {
            let m = (size >> level).max(1) as usize;
            let mut all = vec![];
            for face in 0..6 {
                let mut px = vec![0f32; m * m * 4];
                // SAFETY: the texture belongs to this context; the buffer holds one face.
                unsafe {
                    gl.bind_texture(glow::TEXTURE_CUBE_MAP, Some(cube));
                    gl.pixel_store_i32(glow::PACK_ALIGNMENT, 4);
                    let bytes =
                        std::slice::from_raw_parts_mut(px.as_mut_ptr().cast::<u8>(), px.len() * 4);
                    gl.get_tex_image(
                        glow::TEXTURE_CUBE_MAP_POSITIVE_X + face,
                        level as i32,
                        glow::RGBA,
                        glow::FLOAT,
                        glow::PixelPackData::Slice(Some(bytes)),
                    );
                    gl.bind_texture(glow::TEXTURE_CUBE_MAP, None);
                }
                all.extend(px.chunks(4).flat_map(|c| [c[0], c[1], c[2]]));
            }
            all
        })
        .collect()
}

impl Prepared {
    /// `scene` with one side's `code`: the source cube map uploaded by the
    /// environment_mapping solution (`environment`), then prefiltered by the
    /// side's tasks 3a and 3b where the scene's method reads a prefiltered map.
    pub fn new(
        gl: &Context,
        code: &Code<'_, dyn Tasks + '_>,
        environment: &dyn em::Tasks,
        scene: &Scene,
    ) -> Result<Self, Failure> {
        let (tasks, glsl, mode) = (code.tasks, code.glsl.as_path(), code.mode);
        let (faces, bad) = env::faces(scene.environment, scene.source_size)?;
        let mut notes: Vec<String> = bad.note().into_iter().collect();
        let source = crate::envmap::upload(gl, environment, scene.source_size, &faces)?;
        let mut scene = scene.clone();
        let defines = crate::envmap::sky::defines(mode == Mode::Window);
        let sky = crate::envmap::sky::program(gl, mode == Mode::Window)?;
        let made = |method: Method, placeholder: bool| {
            let mut d = defines.clone();
            d.push(method.define().into());
            if placeholder {
                d.push("PLACEHOLDER".into());
            }
            crate::assets::program(
                gl,
                (
                    "glossy_reflections/object.vert",
                    "glossy_reflections/object.frag",
                ),
                &d,
                glsl,
            )
        };
        let mut object = made(scene.method, false)?;
        let todos = crate::core::preprocess::left_in_scene(
            &object.todos,
            &scene.tasks(),
            mode == Mode::Probe,
        )?;
        notes.extend(todos.iter().map(crate::core::preprocess::Todo::note));
        // Task 5's placeholder refracts straight through, rough or not: the
        // sphere would show the background behind it, so a grey stand-in shows
        // where it is.
        let hides = |task: &str| scene.method == Method::Refracted && task == "glossy_refraction";
        if let Some(note) =
            crate::lab::background::placeholder_note(super::INFO.name, &todos, hides)
        {
            notes.push(note);
            object = made(scene.method, true)?;
        }
        let mut prefilter_seconds = 0.0;
        let prefiltered = if scene.prefilters() {
            let started = std::time::Instant::now();
            let filter = Filter {
                lobe: scene.lobe,
                samples: scene.samples,
                filtered: scene.filtered,
                size: scene.source_size,
                levels: scene.levels,
            };
            match prefilter(gl, tasks, glsl, source.raw, filter) {
                Ok(cube) => {
                    // SAFETY: a wait on the current context, for the timing.
                    unsafe { gl.finish() };
                    prefilter_seconds = started.elapsed().as_secs_f64();
                    Some(cube)
                }
                Err(f) if mode == Mode::Probe => return Err(f),
                Err(f) => {
                    notes.push(format!(
                        "the prefiltered map (tasks 3a, 3b): {}; the source map meanwhile",
                        f.message()
                    ));
                    None
                }
            }
        } else {
            None
        };
        let mesh_data = scene.mesh();
        mesh_data.validate("glossy_reflections scene")?;
        let mesh = GpuMesh::new(gl, &mesh_data)?;
        // A VAO for the attribute-less sky triangle.
        let vao = owned::VertexArray::new(gl)?;
        scene.levels = if prefiltered.is_some() {
            scene.levels
        } else {
            1
        };
        Ok(Self {
            object,
            sky,
            mesh,
            source,
            prefiltered,
            vao,
            scene,
            prefilter_seconds,
            gl: gl.clone(),
            notes,
        })
    }

    /// The scene into the bound framebuffer, whose viewport is `viewport`.
    pub fn draw(&self, camera: &OrbitCamera, viewport: [i32; 4]) {
        let gl = &self.gl;
        let aspect = viewport[2] as f32 / viewport[3] as f32;
        let (view, projection) = (camera.view(), camera.projection(aspect));
        let s = &self.scene;
        let p = &self.object;
        p.bind();
        p.set_mat4("u_model_view", view);
        p.set_mat4("u_projection", projection);
        p.set_mat3("u_view_to_world", Mat3::from_mat4(view).transpose());
        p.set_f32("u_exposure", s.exposure);
        p.set_i32("u_source", 0);
        p.set_i32("u_cube", 0);
        p.set_i32("u_prefiltered", 1);
        p.set_i32("u_levels", s.levels as i32);
        p.set_f32("u_roughness", s.roughness);
        p.set_i32("u_lobe", s.lobe.code());
        p.set_i32("u_count", s.samples as i32);
        p.set_f32(
            "u_filter_size",
            if s.filtered {
                s.source_size as f32
            } else {
                0.0
            },
        );
        p.set_f32("u_ior", s.ior);
        // SAFETY: the textures belong to this context.
        unsafe {
            gl.active_texture(glow::TEXTURE1);
            gl.bind_texture(
                glow::TEXTURE_CUBE_MAP,
                Some(self.prefiltered.as_ref().unwrap_or(&self.source).raw),
            );
            gl.active_texture(glow::TEXTURE0);
            gl.bind_texture(glow::TEXTURE_CUBE_MAP, Some(self.source.raw));
            gl.enable(glow::TEXTURE_CUBE_MAP_SEAMLESS);
        }
        crate::envmap::sky::draw_object(gl, &self.mesh);
        crate::envmap::sky::draw_sky(gl, &self.sky, self.vao.raw, view, projection, s.exposure);
    }
}

impl crate::envmap::sky::Drawn for Prepared {
    fn draw_view(&self, camera: &OrbitCamera, viewport: [i32; 4]) {
        self.draw(camera, viewport);
    }
}
