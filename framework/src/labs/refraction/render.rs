//! The lab's scenes: a glass object in an environment cube map, refracted
//! through one interface (the front face alone) or two (the back faces first,
//! into a buffer the front faces march through), the background last.

use super::{BackTarget, Tasks};
use crate::camera::OrbitCamera;
use crate::core::{owned, render_rgba32f, Framebuffer, GpuMesh, Program};
pub use crate::envmap::sky::Mode;
use crate::envmap::window::Code;
use crate::geometry::{self, MeshData};
use crate::grading::{catch, Failure};
use crate::labs::environment_mapping as em;
use crate::Context;
use glam::{Mat3, Mat4, Vec3, Vec4};
use glow::HasContext;
use std::cell::RefCell;

/// The scenes `labs render` draws; the first four are graded.
pub const SCENES: [&str; 6] = [
    "sphere_one",
    "sphere_two",
    "torus_two",
    "bunny_two",
    "sphere_wyman",
    "bunny_one",
];
pub const GRADED: [&str; 4] = [SCENES[0], SCENES[1], SCENES[2], SCENES[3]];

/// How the exit direction is found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variant {
    /// Task 4: refracted at the front face, looked up as it is.
    One,
    /// Tasks 5: marched through the back faces' buffer, refracted again.
    Two,
    /// Wyman 2005's distance approximation (its `d_V` only, the distance
    /// through the object along the eye's ray): the exit point guessed, not marched.
    Wyman,
}

impl Variant {
    pub const ALL: [Variant; 3] = [Variant::One, Variant::Two, Variant::Wyman];

    pub fn name(self) -> &'static str {
        match self {
            Variant::One => "one interface",
            Variant::Two => "two interfaces",
            Variant::Wyman => "two, Wyman's distance",
        }
    }

    fn define(self) -> &'static str {
        match self {
            Variant::One => "ONE_INTERFACE",
            Variant::Two => "TWO_INTERFACES",
            Variant::Wyman => "WYMAN",
        }
    }

    /// The tasks whose code a picture of this variant runs.
    pub fn tasks(self) -> &'static [&'static str] {
        match self {
            Variant::One => &["bec_refract", "transmitted", "fresnel_mix", "one_interface"],
            Variant::Two => &[
                "bec_refract",
                "transmitted",
                "fresnel_mix",
                "one_interface",
                "draw_back_faces",
                "march",
                "exit_direction",
            ],
            Variant::Wyman => &[
                "bec_refract",
                "transmitted",
                "fresnel_mix",
                "one_interface",
                "draw_back_faces",
                "exit_direction",
            ],
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    Sphere,
    Torus,
    Bunny,
}

impl Shape {
    pub const ALL: [Shape; 3] = [Shape::Sphere, Shape::Torus, Shape::Bunny];

    pub fn name(self) -> &'static str {
        match self {
            Shape::Sphere => "sphere",
            Shape::Torus => "torus",
            Shape::Bunny => "bunny",
        }
    }

    /// The mesh, in world space, inside the unit ball.
    pub fn mesh(self) -> crate::Result<MeshData> {
        Ok(match self {
            Shape::Sphere => geometry::uv_sphere(64, 32),
            Shape::Torus => {
                geometry::torus(0.68, 0.3, 48, 24).transformed(Mat4::from_rotation_x(1.1))
            }
            Shape::Bunny => {
                let m = geometry::load_obj(&crate::assets::asset("meshes/bunny.obj"), false)?;
                m.fitted_unit().transformed(Mat4::from_rotation_y(0.6))
            }
        })
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    pub shape: Shape,
    pub variant: Variant,
    pub environment: &'static str,
    /// The object's index over air's.
    pub ior: f32,
    /// The march's linear steps (0: from the object's size on screen, see
    /// [`auto_steps`]) and its bisections.
    pub steps: u32,
    pub refinements: u32,
    /// The back pass scissored to the object's rectangle on screen.
    pub scissor: bool,
    /// No back pass where the object is off screen.
    pub skip: bool,
    pub camera: OrbitCamera,
    pub exposure: f32,
    /// The environment cube map's face side.
    pub cube_size: u32,
}

/// One of [`SCENES`].
pub fn scene(name: &str) -> Option<Scene> {
    let base = |shape, variant| Scene {
        shape,
        variant,
        environment: "analytic",
        ior: 1.5,
        steps: 0,
        refinements: 6,
        scissor: true,
        skip: true,
        camera: OrbitCamera::new(Vec3::ZERO, 3.4, 0.5, 0.3),
        exposure: 1.0,
        cube_size: 128,
    };
    let city = |shape, variant| Scene {
        environment: "city",
        exposure: 0.4,
        camera: OrbitCamera::new(Vec3::ZERO, 3.0, -0.4, 0.35),
        ..base(shape, variant)
    };
    Some(match name {
        "sphere_one" => base(Shape::Sphere, Variant::One),
        "sphere_two" => base(Shape::Sphere, Variant::Two),
        "torus_two" => city(Shape::Torus, Variant::Two),
        "bunny_two" => city(Shape::Bunny, Variant::Two),
        "sphere_wyman" => base(Shape::Sphere, Variant::Wyman),
        "bunny_one" => city(Shape::Bunny, Variant::One),
        _ => return None,
    })
}

/// `camera` from the same eye, turned to look straight away from its target.
pub fn looking_away(camera: &OrbitCamera) -> OrbitCamera {
    let mut away = *camera;
    away.target = camera.eye() * 2.0 - camera.target;
    away.yaw += std::f32::consts::PI;
    away.pitch = -camera.pitch;
    away
}

/// The march's length: the object's diameter, the longest path inside it.
pub const MARCH_LENGTH: f32 = 2.0;

/// Linear steps from the object's size on screen: one per 16 pixels of the
/// march's projected length at the object's distance, 4 to 128 (the bisections
/// then find the crossing within the step).
pub fn auto_steps(camera: &OrbitCamera, height: u32) -> u32 {
    let pixels =
        MARCH_LENGTH / (camera.distance * (camera.fov_y / 2.0).tan()) * height as f32 / 2.0;
    ((pixels / 16.0).ceil() as u32).clamp(4, 128)
}

/// A picture and, where asked, the exit directions.
pub struct Frame {
    pub picture: crate::envmap::sky::Frame,
    /// Per pixel (GL's order), the world-space exit direction and the method's
    /// code (1 refracted out, 2 reflected inside, 3 no exit found; 0 no object).
    pub exits: Vec<Vec4>,
}

/// A scene uploaded and ready to draw.
pub struct Prepared<'a> {
    tasks: &'a dyn Tasks,
    object: Program,
    directions: Program,
    back: Program,
    sky: Program,
    mesh: GpuMesh,
    cube: owned::Texture,
    vao: owned::VertexArray,
    /// The back pass's target, made for one size.
    target: RefCell<Option<Framebuffer>>,
    pub scene: Scene,
    gl: Context,
    /// Why a part of the scene is missing (lenient modes).
    pub notes: Vec<String>,
}

impl<'a> Prepared<'a> {
    /// `scene` with one side's `code`, the environment's cube map uploaded by
    /// the environment_mapping solution (`environment`); a scene of two
    /// interfaces falls back to one where the side's task 5a fails (lenient
    /// modes only).
    pub fn new(
        gl: &Context,
        code: &Code<'a, dyn Tasks + 'a>,
        environment: &dyn em::Tasks,
        scene: &Scene,
    ) -> Result<Self, Failure> {
        let (tasks, glsl, mode) = (code.tasks, code.glsl.as_path(), code.mode);
        let env = crate::envmap::environment::Environment::named(scene.environment)?;
        let faces = crate::envmap::directions::cube_faces(&env, scene.cube_size);
        let cube = crate::envmap::upload(gl, environment, scene.cube_size, &faces)?;
        let mut scene = scene.clone();
        let mut notes = vec![];
        let program = |vert, frag, defines: &[String]| {
            crate::assets::program(gl, (vert, frag), defines, glsl)
        };
        let defines = crate::envmap::sky::defines(mode == Mode::Window);
        let sky = crate::envmap::sky::program(gl, mode == Mode::Window)?;
        let back = program("refraction/object.vert", "refraction/back.frag", &[])?;
        let mesh_data = scene.shape.mesh()?;
        mesh_data.validate("refraction scene")?;
        let mesh = GpuMesh::new(gl, &mesh_data)?;
        let vao = owned::VertexArray::new(gl)?;
        // The object's program for `variant`, with one more define: the
        // placeholder's, or the exit directions' for the grader.
        let compiled = |variant: Variant, extra: Option<&str>| -> Result<Program, Failure> {
            let mut d = defines.clone();
            d.push(variant.define().into());
            d.extend(extra.map(String::from));
            program("refraction/object.vert", "refraction/object.frag", &d)
        };
        let shown =
            |variant, placeholder: bool| compiled(variant, placeholder.then_some("PLACEHOLDER"));
        let exits = |variant| compiled(variant, Some("DIRECTION_OUTPUT"));
        let (mut object, mut directions) = (shown(scene.variant, false)?, exits(scene.variant)?);
        let todos = crate::core::preprocess::left_in_scene(
            &object.todos,
            scene.variant.tasks(),
            mode == Mode::Probe,
        )?;
        notes.extend(todos.iter().map(crate::core::preprocess::Todo::note));
        // Task 4's placeholder bends nothing: the object would show exactly the
        // background behind it, so a grey stand-in shows where it is.
        let note = crate::lab::background::placeholder_note(super::INFO.name, &todos, |task| {
            task == "one_interface"
        });
        let placeholder = note.is_some();
        if let Some(note) = note {
            notes.push(note);
            object = shown(scene.variant, true)?;
        }
        let prepared_target = Framebuffer::new(gl, 4, 4, true)?;
        if scene.variant != Variant::One {
            // The back pass's task tried once: not done yet, a picture falls back to one interface.
            let probe_target = as_target(&prepared_target);
            let tried =
                catch(|| tasks.draw_back_faces(gl, &probe_target, [0, 0, 4, 4], &mut || {}));
            if let Err(f) = tried {
                if mode == Mode::Probe {
                    return Err(f);
                }
                notes.push(format!(
                    "the back faces' pass (task 5a): {}; drawn with one interface meanwhile",
                    f.message()
                ));
                scene.variant = Variant::One;
                (object, directions) = (shown(Variant::One, placeholder)?, exits(Variant::One)?);
            }
        }
        drop(prepared_target);
        Ok(Self {
            tasks,
            object,
            directions,
            back,
            sky,
            mesh,
            cube,
            vao,
            target: RefCell::new(None),
            scene,
            gl: gl.clone(),
            notes,
        })
    }

    /// The object's rectangle on screen, `(x0, y0, x1, y1)` in `[0, 1]`, from
    /// the unit ball's bounding box: empty where the box is behind the eye or
    /// off screen, the whole screen where only some corners are behind the eye.
    pub fn screen_rect(view_projection: Mat4) -> Vec4 {
        let mut lo = glam::Vec2::splat(f32::MAX);
        let mut hi = glam::Vec2::splat(f32::MIN);
        let corner = |k: i32| {
            let s = |bit: i32| if k & bit == 0 { -1.0 } else { 1.0 };
            view_projection * Vec4::new(s(1), s(2), s(4), 1.0)
        };
        if (0..8).all(|k| corner(k).w <= 0.0) {
            return Vec4::ZERO;
        }
        for k in 0..8 {
            let p = corner(k);
            if p.w <= 0.0 {
                return Vec4::new(0.0, 0.0, 1.0, 1.0);
            }
            let s = (p.truncate().truncate() / p.w) * 0.5 + 0.5;
            lo = lo.min(s);
            hi = hi.max(s);
        }
        Vec4::new(lo.x.max(0.0), lo.y.max(0.0), hi.x.min(1.0), hi.y.min(1.0))
    }

    /// Whether the back pass runs at all: not for one interface, not where the
    /// object's rectangle is empty (off screen).
    pub fn needs_back_pass(&self, rect: Vec4) -> bool {
        self.scene.variant != Variant::One
            && (!self.scene.skip || (rect.z > rect.x && rect.w > rect.y))
    }

    /// The scene into the bound framebuffer, whose viewport is `viewport`:
    /// the back pass where needed, the object, the background where nothing
    /// covers it (`exits`: the exit directions instead of colours, no background).
    pub fn draw(&self, camera: &OrbitCamera, viewport: [i32; 4], exits: bool) {
        let gl = &self.gl;
        let (w, h) = (viewport[2] as u32, viewport[3] as u32);
        let aspect = w as f32 / h as f32;
        let (view, projection) = (camera.view(), camera.projection(aspect));
        let rect = if self.scene.scissor {
            Self::screen_rect(projection * view)
        } else {
            Vec4::new(0.0, 0.0, 1.0, 1.0)
        };
        let back_pass = self.needs_back_pass(rect);
        // The task gives framebuffer 0 back, as the slide's pass does; the
        // window and the probes draw into a framebuffer of their own.
        // SAFETY: a query on the current context.
        let previous = unsafe { gl.get_parameter_i32(glow::DRAW_FRAMEBUFFER_BINDING) };
        let mut target = self.target.borrow_mut();
        if back_pass {
            if target
                .as_ref()
                .is_none_or(|t| (t.width, t.height) != (w, h))
            {
                *target = Framebuffer::new(gl, w, h, true).ok();
            }
            if let Some(t) = target.as_ref() {
                let scissor = self.scene.scissor;
                // SAFETY: plain state on the current context.
                unsafe {
                    if scissor {
                        gl.enable(glow::SCISSOR_TEST);
                        let px = |v: f32, n: u32| (v * n as f32) as i32;
                        let (x0, y0) = (px(rect.x, w), px(rect.y, h));
                        gl.scissor(x0, y0, px(rect.z, w) + 1 - x0, px(rect.w, h) + 1 - y0);
                    }
                }
                let back = &self.back;
                let mesh = &self.mesh;
                let mut draw = || {
                    back.bind();
                    back.set_mat4("u_model_view", view);
                    back.set_mat4("u_projection", projection);
                    mesh.draw();
                };
                let _ = catch(|| {
                    self.tasks
                        .draw_back_faces(gl, &as_target(t), viewport, &mut draw)
                });
                // SAFETY: plain state on the current context; `previous` was bound on it.
                unsafe {
                    gl.disable(glow::SCISSOR_TEST);
                    let fbo =
                        std::num::NonZeroU32::new(previous as u32).map(glow::NativeFramebuffer);
                    gl.bind_framebuffer(glow::DRAW_FRAMEBUFFER, fbo);
                }
            }
        }
        let p = if exits {
            &self.directions
        } else {
            &self.object
        };
        p.bind();
        p.set_mat4("u_model_view", view);
        p.set_mat4("u_projection", projection);
        p.set_mat3("u_view_to_world", Mat3::from_mat4(view).transpose());
        p.set_f32("u_ior", self.scene.ior);
        p.set_f32("u_length", MARCH_LENGTH);
        let steps = match self.scene.steps {
            0 => auto_steps(camera, h),
            s => s,
        };
        p.set_i32("u_steps", steps as i32);
        p.set_i32("u_refinements", self.scene.refinements as i32);
        p.set_vec4("u_rect", if back_pass { rect } else { Vec4::ZERO });
        p.set_f32("u_exposure", self.scene.exposure);
        p.set_i32("u_cube", 0);
        p.set_i32("u_back", 1);
        // SAFETY: the textures belong to this context.
        unsafe {
            gl.active_texture(glow::TEXTURE1);
            gl.bind_texture(
                glow::TEXTURE_2D,
                target.as_ref().filter(|_| back_pass).map(|t| t.color),
            );
            gl.active_texture(glow::TEXTURE0);
            gl.bind_texture(glow::TEXTURE_CUBE_MAP, Some(self.cube.raw));
        }
        crate::envmap::sky::draw_object(gl, &self.mesh);
        if !exits {
            crate::envmap::sky::draw_sky(
                gl,
                &self.sky,
                self.vao.raw,
                view,
                projection,
                self.scene.exposure,
            );
        }
    }

    /// The scene from `camera` into a float target of `size`, read back (`exits`:
    /// the exit directions too, in a second pass).
    pub fn render(
        &self,
        gl: &Context,
        camera: &OrbitCamera,
        size: (u32, u32),
        exits: bool,
    ) -> crate::Result<Frame> {
        let viewport = [0, 0, size.0 as i32, size.1 as i32];
        let pass =
            |directions| render_rgba32f(gl, size, || self.draw(camera, viewport, directions));
        let colour = pass(false)?;
        let exits = if exits {
            pass(true)?.chunks(4).map(Vec4::from_slice).collect()
        } else {
            vec![]
        };
        Ok(Frame {
            picture: crate::envmap::sky::Frame::of(&colour, size),
            exits,
        })
    }
}

/// The task's view of a scaffold framebuffer.
pub fn as_target(fb: &Framebuffer) -> BackTarget {
    BackTarget {
        fbo: fb.fbo,
        texture: fb.color,
        width: fb.width,
        height: fb.height,
    }
}
