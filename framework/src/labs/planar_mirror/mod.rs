//! Lab `planar_mirror`: the reflection matrix, the stencil buffer and a user clip
//! plane (slides "Réflexions planaires – miroir" to "Plans de clipping").
//!
//! The student implements [`Tasks`]: the matrices, and the call sequence of the
//! slide "Exemple du miroir" between the scaffold's [`Passes`].

pub mod app;
pub mod passes;
pub mod plain;
pub mod playground;
pub mod recursive;
pub mod scene;
answers!(cases, grade, probes);
trusted!(bench, expect, reference, state_check);

use crate::grading;
use crate::lab::{Lab, Rendered, Side};
use crate::Context;
use glam::{Mat4, Vec3, Vec4};
use std::path::Path;

/// The draws the scaffold makes for the student's sequence (task 2). Each draws
/// with whatever stencil, mask, blend, face and clip state is current.
pub trait Passes {
    /// The mirror's polygon (its depth and colour go wherever the masks let them).
    fn mirror_polygon(&mut self);
    /// The scene drawn through the reflection: view = `reflected_view(view, M)`,
    /// and each vertex's `gl_ClipDistance[0]` against `clip_plane(n, p)`.
    fn reflected_scene(&mut self);
    /// The mirror's surface: a pale tint with alpha 0.15, for blending over the reflection.
    fn mirror_surface(&mut self);
    /// The scene itself, as the camera sees it.
    fn scene(&mut self);
}

crate::tasks! {
/// The student's tasks, numbered as in `docs/labs/planar_mirror.md`.
pub trait Tasks: Sync {
    /// Task 1a. The slide's form `M = F⁻¹ S(1, -1, 1) F` with
    /// `F = R(n, (0, 1, 0)) T(-p)`, `R` a rotation taking the unit normal `n` to
    /// +Y. At `n = -Y` that rotation is not unique but M is the same for each; an
    /// implementation that does not choose one may return `None` there (this
    /// lab's convention), and only there.
    fn reflection_by_frame(&self, n: Vec3, p: Vec3) -> Option<Mat4>;

    /// Task 1b. The direct form (Householder): the same reflection in one step.
    fn reflection_direct(&self, n: Vec3, p: Vec3) -> Mat4;

    /// Task 3a. The reflected pass's view matrix: `M` concatenated with the view.
    fn reflected_view(&self, view: Mat4, m: Mat4) -> Mat4;

    /// Task 3b. The plane `(a, b, c, d)` with `a x + b y + c z + d >= 0` exactly on
    /// the mirror's reflecting side (`n` unit, `p` on the mirror), in world space.
    fn clip_plane(&self, n: Vec3, p: Vec3) -> Vec4;

    /// Task 2. The slide's sequence: the mirror into the stencil only, the
    /// reflected scene where the stencil is 1 (faces flipped, clip plane on), the
    /// mirror's surface blended over it, then the scene. Leave the GL state as
    /// you found it (stencil test, clip distance and blending off, counter-clockwise
    /// front faces, masks on).
    fn draw_with_mirror(&self, gl: &Context, passes: &mut dyn Passes);

    /// Task 4 (the stencil playground). The stencil state with which drawing
    /// overlapping quads leaves, at each pixel, how many quads cover it, whatever
    /// their depths, and 255 where more than 255 do.
    fn coverage_counter(&self) -> playground::StencilState;
}
}

crate::lab! {
    /// The lab, on both sides' tasks (task 3c is each side's `tasks.glsl`).
    pub struct PlanarMirror;
    info: "planar_mirror", "Planar mirrors: stencil buffer and clip planes", "Réflexions planaires … Plans de clipping", RENDER_SCENES;
    probes: probes::all; render: Self::picture; bench: bench::run; window: app::run;
}

impl PlanarMirror<'_> {
    /// `labs render`'s picture of `scene` with `side`'s code.
    fn picture(&self, gl: &Context, side: Side, scene: &str, size: (u32, u32)) -> Rendered {
        let glsl = self.glsl(side);
        render(
            gl,
            (self.tasks.of(side), &glsl),
            &self.glsl(Side::Solution),
            scene,
            size,
        )
    }
}

/// What `labs render planar_mirror` draws: the graded scenes, and two facing
/// mirrors with 4 bounces (the framework's, not a task), with their stencil.
pub const RENDER_SCENES: [&str; 7] = [
    "front",
    "grazing",
    "partly_off_screen",
    "off_screen",
    "behind",
    "facing_mirrors",
    "facing_mirrors_stencil",
];

/// `labs render planar_mirror`: one of [`RENDER_SCENES`] with `tasks` and the GLSL
/// of `glsl`, leniently: a task not done yet gives the scene without its mirror
/// and a note. `solution_glsl` draws what is the framework's.
pub fn render(
    gl: &Context,
    (tasks, glsl): (&dyn Tasks, &Path),
    solution_glsl: &Path,
    name: &str,
    size: (u32, u32),
) -> crate::Result<(image::RgbaImage, Vec<String>)> {
    if let Some(what) = name.strip_prefix("facing_mirrors") {
        let (img, stencil) = recursive::render(gl, solution_glsl, &recursive::facing(), 4, size)?;
        let img = if what.is_empty() {
            img
        } else {
            playground::visible(&stencil)
        };
        return Ok((
            img,
            vec!["4 bounces (the framework's recursion, not a task)".into()],
        ));
    }
    let s = scene::scene(name).ok_or_else(|| crate::err!("no scene `{name}`"))?;
    if crate::lab::background::hides_objects() {
        let plain = plain::without_mirror(gl, solution_glsl, &s, size, plain::Mirror::Left)?;
        return Ok((plain, vec![]));
    }
    let mut notes = vec![];
    let frame = |t: &dyn Tasks| -> Result<passes::Frame, grading::Failure> {
        let gpu = passes::GpuScene::new(gl, glsl, &s)?;
        if !gpu.todos.is_empty() {
            return Err(grading::Failure::NotImplemented(
                crate::core::preprocess::list_todos(&gpu.todos),
            ));
        }
        passes::frame(gl, t, &gpu, &s, size, passes::Mode::Normal, false)
    };
    match frame(tasks) {
        Ok(f) => Ok((f.image, notes)),
        Err(f) => {
            notes.push(format!(
                "the mirror drawn grey and striped, without its passes: {}",
                f.message()
            ));
            let mirror = plain::Mirror::Placeholder;
            Ok((
                plain::without_mirror(gl, solution_glsl, &s, size, mirror)?,
                notes,
            ))
        }
    }
}
