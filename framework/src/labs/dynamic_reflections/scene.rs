//! The lab's scene: a mirror sphere at the origin, six marker spheres on the
//! axes (each with a white satellite towards the next axis, so that a face drawn
//! upside down or mirrored shows), optionally one sphere orbiting close by, in
//! the environment_mapping lab's analytic environment; and the per-frame update
//! of the dynamic cube map, skipping the faces that did not change.

use super::{CubeTarget, FacePasses, Tasks};
use crate::camera::OrbitCamera;
use crate::core::shader::ShaderSpec;
use crate::core::{owned, Framebuffer, GpuMesh, Program};
use crate::grading::{catch, Failure};
use crate::lab::{Rendered, Side};
use crate::labs::environment_mapping as em;
use crate::Context;
use glam::{Mat3, Mat4, Vec3};
use glow::HasContext;

/// The scenes `labs render` draws and the probes grade.
pub const SCENES: [&str; 2] = ["static", "moving"];

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Marker {
    pub centre: Vec3,
    pub radius: f32,
    pub colour: Vec3,
}

/// The orbiting sphere's path at time `t` (radians), 1.9 from the mirror's centre.
pub fn orbiter(t: f32) -> Vec3 {
    Vec3::new(1.9 * t.cos(), 0.4, 1.9 * t.sin())
}

/// The markers at `distance` from the mirror's centre, and the orbiter at `t`.
pub fn markers(distance: f32, t: Option<f32>) -> Vec<Marker> {
    let axes = [Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z];
    let colours = [
        Vec3::new(0.9, 0.15, 0.1),
        Vec3::new(0.1, 0.8, 0.8),
        Vec3::new(0.2, 0.8, 0.2),
        Vec3::new(0.8, 0.2, 0.8),
        Vec3::new(0.15, 0.3, 0.95),
        Vec3::new(0.95, 0.85, 0.15),
    ];
    let mut v = vec![];
    for (i, (axis, colour)) in axes.iter().zip(colours).enumerate() {
        let centre = *axis * distance;
        v.push(Marker {
            centre,
            radius: 0.35,
            colour,
        });
        // Towards the next axis: +X's towards +Y, +Y's towards +Z, +Z's towards +X.
        let next = axes[(i / 2 * 2 + 2) % 6];
        v.push(Marker {
            centre: centre + next * 0.5,
            radius: 0.15,
            colour: Vec3::splat(0.95),
        });
    }
    if let Some(t) = t {
        v.push(Marker {
            centre: orbiter(t),
            radius: 0.3,
            colour: Vec3::new(1.0, 0.5, 0.1),
        });
    }
    v
}

/// A scene as a sequence of frames.
#[derive(Clone)]
pub struct Frames {
    pub distance: f32,
    /// The orbiter's time at each frame; `None`: no orbiter.
    pub times: Vec<Option<f32>>,
    pub camera: OrbitCamera,
    /// The cube map's face side.
    pub size: u32,
    /// Render only the faces that may have changed.
    pub skip: bool,
    /// Time-sliced: at most one face a frame ([`Dynamic::slice`]).
    pub slice: bool,
    /// The mirror sphere's radius (the markers' sizes stay).
    pub mirror_radius: f32,
}

/// One of [`SCENES`].
pub fn frames(name: &str) -> Option<Frames> {
    let base = Frames {
        distance: 3.0,
        times: vec![None; 3],
        camera: OrbitCamera::new(Vec3::ZERO, 4.6, 0.6, 0.35),
        size: 128,
        skip: true,
        slice: false,
        mirror_radius: 1.0,
    };
    Some(match name {
        // Every face every frame: the cube map must come out the same each time.
        "static" => Frames {
            skip: false,
            ..base
        },
        "moving" => Frames {
            times: (0..4).map(|k| Some(3.0 + 0.2 * k as f32)).collect(),
            ..base
        },
        _ => return None,
    })
}

/// The near and far planes of the faces' cameras.
pub const FACE_PLANES: (f32, f32) = (0.05, 100.0);

/// The programs and meshes the scene draws with.
pub struct Stage {
    markers: Program,
    program_sky: Program,
    mirror: Program,
    sphere: GpuMesh,
    /// The mirror: a sphere of [`Stage::mirror_radius`] at the origin.
    mirror_sphere: GpuMesh,
    mirror_radius: f32,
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
        let dir = crate::assets::shader_dir();
        let search = [crate::envmap::solution_glsl(), dir.clone()];
        let program = |vert: &str, frag: &str, defines: &[String]| -> Result<Program, Failure> {
            let spec = ShaderSpec {
                stages: &[
                    (glow::VERTEX_SHADER, dir.join(vert)),
                    (glow::FRAGMENT_SHADER, dir.join(frag)),
                ],
                defines,
                search: &search,
            };
            Program::new(gl, &spec).map_err(|e| Failure::Shader(e.0))
        };
        let cube = ["CUBE_MAP".to_string()];
        let faces = crate::envmap::directions::cube_faces(
            &crate::envmap::environment::Environment::Analytic,
            64,
        );
        let environment = owned::Texture::adopt(gl, catch(|| env.upload_cube_map(gl, 64, &faces))?);
        // A VAO for the attribute-less sky triangle.
        let vao = owned::VertexArray::new(gl)?;
        Ok(Self {
            markers: program(
                "dynamic_reflections/marker.vert",
                "dynamic_reflections/marker.frag",
                &[],
            )?,
            program_sky: program(
                "environment_mapping/sky.vert",
                "environment_mapping/sky.frag",
                &cube,
            )?,
            mirror: program(
                "environment_mapping/object.vert",
                "environment_mapping/object.frag",
                &cube,
            )?,
            sphere: GpuMesh::new(gl, &crate::geometry::uv_sphere(64, 32))?,
            mirror_sphere: GpuMesh::new(gl, &crate::geometry::uv_sphere(64, 32))?,
            mirror_radius: 1.0,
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

    /// The mirror's radius, its mesh scaled (not its model matrix: the
    /// environment_mapping shader takes mat3(model view) for the normals').
    pub fn set_mirror_radius(&mut self, radius: f32) -> Result<(), Failure> {
        let mut mesh = crate::geometry::uv_sphere(64, 32);
        for p in &mut mesh.positions {
            *p *= radius;
        }
        self.mirror_sphere = GpuMesh::new(&self.gl, &mesh)?;
        self.mirror_radius = radius;
        Ok(())
    }

    pub fn mirror_radius(&self) -> f32 {
        self.mirror_radius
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
            let attachment = |p| {
                gl.get_framebuffer_attachment_parameter_i32(
                    glow::DRAW_FRAMEBUFFER,
                    glow::COLOR_ATTACHMENT0,
                    p,
                )
            };
            let face = if bound
                && attachment(glow::FRAMEBUFFER_ATTACHMENT_OBJECT_NAME) as u32
                    == self.target.cube.0.get()
            {
                attachment(glow::FRAMEBUFFER_ATTACHMENT_TEXTURE_CUBE_MAP_FACE)
                    - glow::TEXTURE_CUBE_MAP_POSITIVE_X as i32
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

/// The dynamic cube map of a side's tasks, updated frame by frame.
pub struct Dynamic<'a> {
    tasks: &'a dyn Tasks,
    pub target: CubeTarget,
    /// The target's objects, the student's task's, deleted with it.
    _owned: (owned::Framebuffer, owned::Texture, owned::Renderbuffer),
    pub stage: Stage,
    last: Option<Vec<Marker>>,
    pub skip: bool,
    /// Time-sliced: after the first full update, at most one face a frame, the
    /// faces that changed waiting their turn (the one after the last rendered
    /// first): a sixth of the cost, a lag of up to six frames.
    pub slice: bool,
    /// Faces that changed and were not rendered yet (time-sliced).
    pending: [bool; 6],
    /// The face the time slice looks at first.
    next: usize,
    gl: Context,
}

/// What one update did.
pub struct Update {
    pub faces: [bool; 6],
    pub calls: Vec<Call>,
    pub mirror_calls: usize,
}

impl<'a> Dynamic<'a> {
    /// Task 1b's target of `size`, checked complete (task 1a names what is not).
    pub fn new(
        gl: &Context,
        tasks: &'a dyn Tasks,
        env: &dyn em::Tasks,
        size: u32,
    ) -> Result<Self, Failure> {
        let stage = Stage::new(gl, env)?;
        let target = catch(|| tasks.create_cube_target(gl, size))?;
        let owned = (
            owned::Framebuffer::adopt(gl, target.fbo),
            owned::Texture::adopt(gl, target.cube),
            owned::Renderbuffer::adopt(gl, target.depth),
        );
        // SAFETY: the student's framebuffer, bound for the check, then 0 again.
        let status = unsafe {
            gl.bind_framebuffer(glow::DRAW_FRAMEBUFFER, Some(target.fbo));
            let s = gl.check_framebuffer_status(glow::DRAW_FRAMEBUFFER);
            gl.bind_framebuffer(glow::FRAMEBUFFER, None);
            s
        };
        if status != glow::FRAMEBUFFER_COMPLETE {
            let named = catch(|| tasks.framebuffer_error(status))?
                .unwrap_or_else(|| format!("status 0x{status:04X}"));
            return Err(Failure::Error(format!(
                "the cube map's framebuffer is not complete: {named}"
            )));
        }
        Ok(Self {
            tasks,
            target,
            _owned: owned,
            stage,
            last: None,
            skip: true,
            slice: false,
            pending: [false; 6],
            next: 0,
            gl: gl.clone(),
        })
    }

    /// The faces that may have changed since the last update: all at first or
    /// without the skip; else those that see a marker that moved, before or after.
    pub fn faces_to_update(&self, markers: &[Marker]) -> Result<[bool; 6], Failure> {
        let Some(last) = self.last.as_ref().filter(|_| self.skip) else {
            return Ok([true; 6]);
        };
        let mut faces = [false; 6];
        for (before, after) in last.iter().zip(markers) {
            if before == after {
                continue;
            }
            for (f, face) in faces.iter_mut().enumerate() {
                *face |= catch(|| {
                    self.tasks
                        .face_sees(f, Vec3::ZERO, before.centre, before.radius)
                        || self
                            .tasks
                            .face_sees(f, Vec3::ZERO, after.centre, after.radius)
                })?;
            }
        }
        Ok(faces)
    }

    /// [`Self::update`], unless the mirror (the sphere at the origin) is
    /// wholly outside the main camera's frustum, or wholly hidden behind a
    /// marker: then nothing is rendered, and what moved meanwhile is rendered
    /// when it is back in view.
    pub fn update_seen(
        &mut self,
        markers: &[Marker],
        main_viewport: [i32; 4],
        camera: &OrbitCamera,
        aspect: f32,
    ) -> Result<Update, Failure> {
        let view_projection = camera.projection(aspect) * camera.view();
        let radius = self.stage.mirror_radius();
        let unseen = !sphere_in_view(view_projection, Vec3::ZERO, radius)
            || markers
                .iter()
                .any(|m| sphere_hides(camera.eye(), m, Vec3::ZERO, radius));
        if self.skip && self.last.is_some() && unseen {
            return Ok(Update {
                faces: [false; 6],
                calls: vec![],
                mirror_calls: 0,
            });
        }
        self.update(markers, main_viewport)
    }

    /// Renders the faces that may have changed (task 3, with task 2's cameras),
    /// or one of them when time-sliced.
    pub fn update(
        &mut self,
        markers: &[Marker],
        main_viewport: [i32; 4],
    ) -> Result<Update, Failure> {
        let changed = self.faces_to_update(markers)?;
        let faces = if self.slice && self.last.is_some() {
            for (p, c) in self.pending.iter_mut().zip(changed) {
                *p |= c;
            }
            let mut one = [false; 6];
            if let Some(f) = (0..6)
                .map(|k| (self.next + k) % 6)
                .find(|f| self.pending[*f])
            {
                one[f] = true;
                self.pending[f] = false;
                self.next = (f + 1) % 6;
            }
            one
        } else {
            // What a time slice left waiting, too: switched off, it is not lost.
            let all = std::array::from_fn(|f| changed[f] || self.pending[f]);
            self.pending = [false; 6];
            all
        };
        let mut passes = Passes {
            stage: &self.stage,
            markers,
            target: self.target,
            calls: vec![],
            mirror_calls: 0,
        };
        if faces.iter().any(|f| *f) {
            let tasks = self.tasks;
            let views: [Mat4; 6] =
                catch(|| std::array::from_fn(|f| tasks.face_view(Vec3::ZERO, f)))?;
            let projection = catch(|| tasks.face_projection(FACE_PLANES.0, FACE_PLANES.1))?;
            let target = self.target;
            catch(|| {
                tasks.render_faces(
                    &self.gl,
                    &target,
                    faces,
                    &super::Cameras { views, projection },
                    main_viewport,
                    &mut passes,
                )
            })?;
        }
        let (calls, mirror_calls) = (passes.calls, passes.mirror_calls);
        self.last = Some(markers.to_vec());
        Ok(Update {
            faces,
            calls,
            mirror_calls,
        })
    }

    /// The scene from the main camera: the surroundings, then the mirror.
    pub fn draw(&self, markers: &[Marker], camera: &OrbitCamera, aspect: f32) {
        let (view, projection) = (camera.view(), camera.projection(aspect));
        self.stage.draw_surroundings(markers, view, projection);
        self.stage.draw_mirror(self.target.cube, view, projection);
    }

    /// The cube's six faces side by side (+X … -Z), sRGB, top row first.
    pub fn faces_image(&self) -> image::RgbaImage {
        faces_image(&self.gl, self.target.cube, self.target.size)
    }
}

/// The face side at which a mirror sphere of `radius` at `centre`, seen by
/// `camera` in a picture `height` pixels high, shows about one texel a pixel:
/// its disc is `D ≈ height · radius / (distance · tan(fov/2))` pixels across;
/// at its centre the reflected direction turns `4/D` radians a pixel (twice the
/// normal's `2/D`), and a face's centre texel spans `π/(2N)`: `N = πD/8`,
/// rounded up to a power of two, 16 to 1024.
pub fn face_size_for(camera: &OrbitCamera, height: u32, centre: Vec3, radius: f32) -> u32 {
    let distance = (camera.eye() - centre).length().max(radius * 1.001);
    let disc = height as f32 * radius / (distance * (camera.fov_y / 2.0).tan());
    let n = std::f32::consts::PI * disc / 8.0;
    (n.max(1.0).ceil() as u32)
        .next_power_of_two()
        .clamp(16, 1024)
}

/// Whether the opaque sphere `front` hides the whole sphere `(centre, radius)`
/// from `eye`: the hidden sphere's cone of sight lies within `front`'s (every
/// ray towards it meets `front`), and `front` lies wholly nearer.
pub fn sphere_hides(eye: Vec3, front: &Marker, centre: Vec3, radius: f32) -> bool {
    let (to_front, to_back) = (front.centre - eye, centre - eye);
    let (df, db) = (to_front.length(), to_back.length());
    if df <= front.radius || db <= radius || df + front.radius > db - radius {
        return false;
    }
    let between = to_front.angle_between(to_back);
    between + (radius / db).asin() <= (front.radius / df).asin()
}

/// Whether a sphere may be inside the frustum of `view_projection`: not wholly
/// outside one of its six planes (Gribb & Hartmann's extraction from the matrix).
pub fn sphere_in_view(view_projection: Mat4, centre: Vec3, radius: f32) -> bool {
    let m = view_projection.transpose();
    let (r0, r1, r2, r3) = (m.x_axis, m.y_axis, m.z_axis, m.w_axis);
    [r3 + r0, r3 - r0, r3 + r1, r3 - r1, r3 + r2, r3 - r2]
        .iter()
        .all(|p| {
            let n = p.truncate();
            (n.dot(centre) + p.w) / n.length() >= -radius
        })
}

/// Level 0 of a cube map's six faces read back (RGBA floats, face after face,
/// each in GL's order, row `t = 0` first).
pub fn read_faces(gl: &Context, cube: glow::Texture, size: u32) -> Vec<f32> {
    let n = (size * size * 4) as usize;
    let mut out = vec![0f32; 6 * n];
    // SAFETY: reads of a texture of this context into a buffer of the right size.
    unsafe {
        gl.bind_texture(glow::TEXTURE_CUBE_MAP, Some(cube));
        gl.pixel_store_i32(glow::PACK_ALIGNMENT, 4);
        for (face, chunk) in out.chunks_mut(n).enumerate() {
            let bytes =
                std::slice::from_raw_parts_mut(chunk.as_mut_ptr().cast::<u8>(), chunk.len() * 4);
            gl.get_tex_image(
                glow::TEXTURE_CUBE_MAP_POSITIVE_X + face as u32,
                0,
                glow::RGBA,
                glow::FLOAT,
                glow::PixelPackData::Slice(Some(bytes)),
            );
        }
        gl.bind_texture(glow::TEXTURE_CUBE_MAP, None);
    }
    out
}

fn faces_image(gl: &Context, cube: glow::Texture, size: u32) -> image::RgbaImage {
    let px = read_faces(gl, cube, size);
    let n = size as usize;
    image::RgbaImage::from_fn(6 * size, size, |x, y| {
        let (face, i, j) = (x as usize / n, x as usize % n, y as usize);
        let k = ((face * n + j) * n + i) * 4;
        let [r, g, b] = crate::envmap::sky::display(Vec3::new(px[k], px[k + 1], px[k + 2]));
        image::Rgba([r, g, b, 255])
    })
}

/// What [`run_frames`] made.
pub struct Run {
    pub image: image::RgbaImage,
    pub notes: Vec<String>,
    /// Faces rendered at each frame.
    pub faces: Vec<[bool; 6]>,
    /// The cube's faces after the first and after the last frame.
    pub faces_first: Option<image::RgbaImage>,
    pub faces_last: Option<image::RgbaImage>,
    pub nan_pixels: usize,
}

/// Renders `frames` with `tasks`' code, each frame's cube map update then the
/// main view, into a float target of `size`; the last frame's picture.
/// `lenient`: a task not done draws the mirror with the distant environment
/// alone, and says so.
pub fn run_frames(
    gl: &Context,
    tasks: &dyn Tasks,
    env: &dyn em::Tasks,
    frames: &Frames,
    size: (u32, u32),
    lenient: bool,
) -> Result<Run, Failure> {
    let mut notes = vec![];
    let mut dynamic = match Dynamic::new(gl, tasks, env, frames.size) {
        Ok(d) => Some(d),
        Err(f) if lenient => {
            notes.push(format!(
                "the dynamic cube map: {}; the mirror shows the distant environment only",
                f.message()
            ));
            None
        }
        Err(f) => return Err(f),
    };
    let stage = match &dynamic {
        Some(_) => None,
        None => {
            let mut s = Stage::new(gl, env)?;
            s.set_mirror_radius(frames.mirror_radius)?;
            Some(s)
        }
    };
    if let Some(d) = dynamic.as_mut() {
        d.skip = frames.skip;
        d.slice = frames.slice;
        d.stage.set_mirror_radius(frames.mirror_radius)?;
    }
    let fb = Framebuffer::new(gl, size.0, size.1, true)?;
    let viewport = [0, 0, size.0 as i32, size.1 as i32];
    let (mut faces, mut first, mut markers) = (vec![], None, vec![]);
    for (k, t) in frames.times.iter().enumerate() {
        markers = self::markers(frames.distance, *t);
        if let Some(d) = dynamic.as_mut() {
            match d.update(&markers, viewport) {
                Ok(u) => faces.push(u.faces),
                Err(f) if lenient => {
                    notes.push(format!("the cube map's update: {}", f.message()));
                    faces.push([false; 6]);
                }
                Err(f) => return Err(f),
            }
            if k == 0 {
                first = Some(d.faces_image());
            }
        }
    }
    fb.bind();
    // SAFETY: plain GL calls on the current context.
    unsafe {
        gl.clear_color(0.0, 0.0, 0.0, 0.0);
        gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
    }
    let aspect = size.0 as f32 / size.1 as f32;
    match (&dynamic, &stage) {
        (Some(d), _) => d.draw(&markers, &frames.camera, aspect),
        (None, Some(s)) => {
            let (view, projection) = (frames.camera.view(), frames.camera.projection(aspect));
            s.draw_surroundings(&markers, view, projection);
            s.draw_mirror(s.environment(), view, projection);
        }
        _ => {}
    }
    let px = fb.read_rgba32f();
    // SAFETY: unbinding on the current context.
    unsafe { gl.bind_framebuffer(glow::FRAMEBUFFER, None) };
    let (image, _, nan_pixels) = crate::envmap::sky::picture(&px, size);
    Ok(Run {
        image,
        notes,
        faces,
        faces_first: first,
        faces_last: dynamic.as_ref().map(|d| d.faces_image()),
        nan_pixels,
    })
}

impl super::DynamicReflections<'_> {
    /// `labs render`'s picture of `name` with `side`'s code.
    pub fn picture(&self, gl: &Context, side: Side, name: &str, size: (u32, u32)) -> Rendered {
        let frames = frames(name).ok_or_else(|| crate::err!("no scene `{name}`"))?;
        let run = run_frames(
            gl,
            self.tasks.of(side),
            self.environment,
            &frames,
            size,
            true,
        )?;
        Ok((run.image, run.notes))
    }
}
