//! The scaffold's passes and one frame: the scene uploaded once, the draws the
//! student's sequence calls (counted, and in probe mode drawn in flat colours
//! that tell what leaked where), and the frame around it: the skip test, the
//! scissor, and a check of the GL state the sequence leaves.

use super::scene::{self, Scene};
use super::{Passes, Tasks};
use crate::core::preprocess::Todo;
use crate::core::GlState;
use crate::core::{Framebuffer, GpuMesh, Program};
use crate::grading::Failure;
use crate::Context;
use glam::{Mat4, Vec3, Vec4};
use glow::HasContext;

/// How the passes colour what they draw.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Lit, as the lab shows it.
    Normal,
    /// The reflected pass flat: magenta for what may be reflected, green for what
    /// lies behind the mirror's plane; the mirror's surface and the scene not drawn.
    Probe,
}

/// How [`draw`] draws a frame.
#[derive(Clone, Copy)]
pub struct Options<'a> {
    pub mode: Mode,
    /// No stencil or reflected pass for a mirror that cannot be seen, and the
    /// sequence scissored to the mirror's rectangle.
    pub skip: bool,
    /// `false`: no mirror at all, the scene alone (the benchmark's baseline).
    pub mirror: bool,
    /// With `mirror` false: the mirror drawn as the skeleton's placeholder.
    pub placeholder: bool,
    /// The framebuffer whose stencil is read when the reflected pass starts.
    pub capture: Option<&'a Framebuffer>,
}

impl Default for Options<'_> {
    fn default() -> Self {
        Self {
            mode: Mode::Normal,
            skip: true,
            mirror: true,
            placeholder: false,
            capture: None,
        }
    }
}

pub const PROBE_REFLECTED: [u8; 3] = [255, 0, 255];
pub const PROBE_BEHIND: [u8; 3] = [0, 255, 0];

/// A scene on the GPU, with the mesh program built on a side's `tasks.glsl`.
pub struct GpuScene {
    pub objects: Vec<(GpuMesh, Vec3, bool)>,
    pub mirror: GpuMesh,
    pub program: Program,
    pub todos: Vec<Todo>,
}

pub fn program(gl: &Context, glsl_dir: &std::path::Path) -> Result<Program, Failure> {
    let shaders = ("planar_mirror/mesh.vert", "planar_mirror/mesh.frag");
    crate::assets::program(gl, shaders, &[], glsl_dir)
}

impl GpuScene {
    pub fn new(gl: &Context, glsl_dir: &std::path::Path, s: &Scene) -> Result<Self, Failure> {
        let program = program(gl, glsl_dir)?;
        let objects = s
            .objects
            .iter()
            .map(|o| Ok((GpuMesh::new(gl, &o.mesh)?, o.albedo, o.behind)))
            .collect::<Result<_, Failure>>()?;
        Ok(Self {
            objects,
            mirror: GpuMesh::new(gl, &s.mirror.mesh())?,
            todos: program.todos.clone(),
            program,
        })
    }
}

/// Draw calls made by each pass.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct DrawCounts {
    pub mirror_polygon: usize,
    pub reflected: usize,
    pub surface: usize,
    pub scene: usize,
}

pub struct ScenePasses<'a> {
    gl: &'a Context,
    gpu: &'a GpuScene,
    light: Vec3,
    view: Mat4,
    projection: Mat4,
    reflected_view: Mat4,
    clip_plane: Vec4,
    scissor: Option<(i32, i32, i32, i32)>,
    mode: Mode,
    pub counts: DrawCounts,
    /// The framebuffer whose stencil is read when the reflected pass starts.
    capture: Option<&'a Framebuffer>,
    pub stencil_at_reflection: Option<image::GrayImage>,
    /// The GL state when the mirror's polygon was first drawn.
    pub mirror_state: Option<GlState>,
    /// The GL state when the reflected pass first began.
    pub reflected_state: Option<GlState>,
}

impl ScenePasses<'_> {
    fn set_common(&self, view: Mat4, plane: Vec4) {
        let p = &self.gpu.program;
        p.bind();
        p.set_mat4("u_view", view);
        p.set_mat4("u_projection", self.projection);
        p.set_vec4("u_clip_plane", plane);
        p.set_vec3("u_light", self.light);
    }

    fn object(&self, mesh: &GpuMesh, albedo: Vec3, flat: Option<(Vec3, f32)>) {
        let p = &self.gpu.program;
        match flat {
            Some((c, a)) => {
                p.set_i32("u_flat", 1);
                p.set_vec3("u_albedo", c);
                p.set_f32("u_alpha", a);
            }
            None => {
                p.set_i32("u_flat", 0);
                p.set_vec3("u_albedo", albedo);
            }
        }
        mesh.draw();
    }
}

/// Never clips: `0 x + 0 y + 0 z + 1`, for every pass but the reflected one.
const NO_CLIP: Vec4 = Vec4::new(0.0, 0.0, 0.0, 1.0);

fn flat(c: [u8; 3]) -> Vec3 {
    Vec3::from_array(c.map(|v| v as f32 / 255.0))
}

impl Passes for ScenePasses<'_> {
    fn mirror_polygon(&mut self) {
        if self.counts.mirror_polygon == 0 {
            self.mirror_state = Some(GlState::read(self.gl));
        }
        self.set_common(self.view, NO_CLIP);
        self.object(&self.gpu.mirror, Vec3::ONE, Some((Vec3::ONE, 1.0)));
        self.counts.mirror_polygon += 1;
    }

    fn reflected_scene(&mut self) {
        if self.counts.reflected == 0 {
            self.reflected_state = Some(GlState::read(self.gl));
        }
        if let Some(fb) = self.capture {
            self.stencil_at_reflection = Some(fb.read_stencil());
            fb.bind();
        }
        self.set_common(self.reflected_view, self.clip_plane);
        if let Some((x, y, w, h)) = self.scissor {
            // SAFETY: plain state calls on the current context.
            unsafe {
                self.gl.enable(glow::SCISSOR_TEST);
                self.gl.scissor(x, y, w, h);
            }
        }
        for (mesh, albedo, behind) in &self.gpu.objects {
            let colour = match (self.mode, behind) {
                (Mode::Normal, _) => None,
                (Mode::Probe, true) => Some((flat(PROBE_BEHIND), 1.0)),
                (Mode::Probe, false) => Some((flat(PROBE_REFLECTED), 1.0)),
            };
            self.object(mesh, *albedo, colour);
            self.counts.reflected += 1;
        }
        // SAFETY: as above.
        unsafe { self.gl.disable(glow::SCISSOR_TEST) };
    }

    fn mirror_surface(&mut self) {
        if self.mode == Mode::Probe {
            return;
        }
        self.set_common(self.view, NO_CLIP);
        self.object(
            &self.gpu.mirror,
            Vec3::ONE,
            Some((scene::TINT, scene::TINT_ALPHA)),
        );
        self.counts.surface += 1;
    }

    fn scene(&mut self) {
        if self.mode == Mode::Probe {
            return;
        }
        self.set_common(self.view, NO_CLIP);
        for (mesh, albedo, _) in &self.gpu.objects {
            self.object(mesh, *albedo, None);
            self.counts.scene += 1;
        }
    }
}

/// One frame and what it showed about the sequence.
pub struct Frame {
    pub image: image::RgbaImage,
    pub counts: DrawCounts,
    pub stencil_at_reflection: Option<image::GrayImage>,
    /// The GL state the sequence left.
    pub state_left: GlState,
    /// The GL state when the mirror's polygon was first drawn.
    pub mirror_state: Option<GlState>,
    /// The GL state when the reflected pass first began.
    pub reflected_state: Option<GlState>,
    /// The scissor rectangle of the reflected pass, or `None` when it was skipped.
    pub rect: Option<(i32, i32, i32, i32)>,
}

/// Renders `s` at `size` into a framebuffer of its own and reads it back.
pub fn frame(
    gl: &Context,
    tasks: &dyn Tasks,
    gpu: &GpuScene,
    s: &Scene,
    size: (u32, u32),
    mode: Mode,
    capture_stencil: bool,
) -> Result<Frame, Failure> {
    let fb = Framebuffer::new(gl, size.0, size.1, false)?;
    fb.bind();
    let d = draw(
        gl,
        tasks,
        gpu,
        s,
        size,
        Options {
            mode,
            capture: capture_stencil.then_some(&fb),
            ..Options::default()
        },
    )?;
    let state_left = GlState::read(gl);
    restore(gl);
    let image = fb.read_rgba8();
    // SAFETY: unbinding on the current context.
    unsafe { gl.bind_framebuffer(glow::FRAMEBUFFER, None) };
    Ok(Frame {
        image,
        counts: d.counts,
        stencil_at_reflection: d.stencil_at_reflection,
        mirror_state: d.mirror_state,
        reflected_state: d.reflected_state,
        state_left,
        rect: d.rect,
    })
}

/// What a drawn frame showed, without its picture.
pub struct Drawn {
    pub counts: DrawCounts,
    pub stencil_at_reflection: Option<image::GrayImage>,
    pub mirror_state: Option<GlState>,
    pub reflected_state: Option<GlState>,
    pub rect: Option<(i32, i32, i32, i32)>,
}

/// Draws `s` into the bound framebuffer of `size`: the student's sequence when the
/// mirror can be seen (`M` from task 1b, the view from 3a, the plane from 3b),
/// else the scene alone. `skip: false` runs the sequence whatever the mirror's
/// visibility, unscissored: what the skip saves (`labs bench`). `capture`: the
/// framebuffer whose stencil is read when the reflected pass begins. The state the
/// sequence leaves is left as it is (see [`restore`]).
#[allow(clippy::too_many_arguments)]
pub fn draw(
    gl: &Context,
    tasks: &dyn Tasks,
    gpu: &GpuScene,
    s: &Scene,
    size: (u32, u32),
    o: Options,
) -> Result<Drawn, Failure> {
    let Options {
        mode,
        skip,
        mirror,
        placeholder,
        capture,
    } = o;
    // SAFETY: plain state calls on the current context.
    unsafe {
        gl.enable(glow::DEPTH_TEST);
        gl.enable(glow::CULL_FACE);
        gl.front_face(glow::CCW);
        gl.stencil_mask(0xFF);
        gl.clear_color(0.02, 0.02, 0.03, 1.0);
        gl.clear_stencil(0);
        gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT | glow::STENCIL_BUFFER_BIT);
    }
    let m = &s.mirror;
    let (reflected_view, clip_plane) = crate::grading::catch(|| {
        let r = tasks.reflection_direct(m.normal, m.center);
        (
            tasks.reflected_view(s.camera.view(), r),
            tasks.clip_plane(m.normal, m.center),
        )
    })?;
    let rect = if skip {
        scene::mirror_rect(s, size)
    } else {
        Some((0, 0, size.0 as i32, size.1 as i32))
    };
    let mut passes = ScenePasses {
        gl,
        gpu,
        light: s.light,
        view: s.camera.view(),
        projection: s.camera.projection(size.0 as f32 / size.1 as f32),
        reflected_view,
        clip_plane,
        scissor: rect,
        mode,
        counts: DrawCounts::default(),
        capture,
        stencil_at_reflection: None,
        mirror_state: None,
        reflected_state: None,
    };
    match rect {
        Some(_) if mirror => crate::grading::catch(|| tasks.draw_with_mirror(gl, &mut passes))?,
        // Nothing of the mirror can show (or there is none): no stencil, no reflected pass.
        _ => passes.scene(),
    }
    if placeholder && !mirror {
        passes.set_common(passes.view, NO_CLIP);
        passes.gpu.program.set_i32("u_flat", 2);
        passes.gpu.mirror.draw();
    }
    Ok(Drawn {
        counts: passes.counts,
        stencil_at_reflection: passes.stencil_at_reflection,
        mirror_state: passes.mirror_state,
        reflected_state: passes.reflected_state,
        rect,
    })
}

/// Puts back the state every frame starts from.
pub fn restore(gl: &Context) {
    GlState::FRAME.apply(gl);
}
