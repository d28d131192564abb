//! Probes of the planar_mirror lab, run in the grading worker; [`super::grade`]
//! compares the records.

use super::cases::{clip_cases, plane_cases, view_cases, MIRROR_SCENES};
#[cfg(feature = "truth")]
use super::expect;
use super::passes::{self, GpuScene, Mode};
#[cfg(feature = "truth")]
use super::reference;
use super::{grade, scene, PlanarMirror, Tasks};
use crate::core::GlState;
use crate::grading::catch;
use crate::grading::{Failure, Record};
use crate::lab::{Probe, Run, Side};
use glam::Mat4;

pub const IMAGE_SIZE: (u32, u32) = (256, 192);

/// What a frame with the mirror runs: every task but 1a and the playground's
/// (without the mirror in view, all but the sequence).
pub const FRAME_TASKS: [&str; 5] = [
    "reflection_direct",
    "reflected_view",
    "clip_plane",
    "mirror_clip_distance",
    "draw_with_mirror",
];

/// Every probe of the lab, in grading order.
pub fn all<'a>(lab: &'a PlanarMirror<'a>) -> Vec<Probe<'a>> {
    let tasks = &lab.tasks;
    let mut v = vec![
        Probe::cpu("reflection.by_frame", &["reflection_by_frame"])
            .test("matrix.by_frame", 2.0)
            .computes_each("by_frame", tasks, plane_cases, |code, (n, p)| {
                let f = code.reflection_by_frame(n, p);
                (f.is_some() as u8 as f32, f.unwrap_or(Mat4::ZERO))
            })
            .expects("householder", truth!(expect::reflections))
            .check(|c| grade::by_frame(c.reference, c.student)),
        Probe::cpu("reflection.direct", &["reflection_direct"])
            .test("matrix.direct", 2.0)
            .computes_each("direct", tasks, plane_cases, |code, (n, p)| {
                code.reflection_direct(n, p)
            })
            .expects("householder", truth!(expect::reflections))
            .check(|c| grade::direct(c.reference, c.student)),
        Probe::cpu("reflected_view", &["reflected_view"])
            .test("matrix.reflected_view", 1.0)
            .computes_each("views", tasks, view_cases, |code, (v, m)| {
                code.reflected_view(v, m)
            })
            .expects("views", truth!(|| expect::views(false)))
            .expects("slip.swapped", truth!(|| expect::views(true)))
            .check(|c| grade::reflected_view(c.reference, c.student)),
        Probe::cpu("clip_plane", &["clip_plane"])
            .test("clip.plane", 1.0)
            .computes_each("planes", tasks, plane_cases, |code, (n, p)| {
                code.clip_plane(n, p)
            })
            .expects("planes", truth!(expect::planes))
            .check(|c| grade::clip_plane(c.reference, c.student)),
        Probe::gl("clip_distance", &["mirror_clip_distance"])
            .test("clip.distance", 1.0)
            .values("distances", |r| {
                let (points, planes) = clip_cases();
                let out = crate::grading::table::table_probe(
                    r.gl()?,
                    r.glsl,
                    "planar_mirror/clip_probe.frag",
                    "mirror_clip_distance",
                    &[("u_points", points), ("u_planes", planes)],
                    |_| {},
                )?;
                Ok(out.chunks(3).map(|c| c[0]).collect())
            })
            .expects("distances", truth!(expect::distances))
            .check(|c| grade::clip_distance(c.reference, c.student)),
        Probe::gl("playground.counter", &["coverage_counter"])
            .test("stencil.playground.counter", 2.0)
            .run(|r| counter(r, &r.code(tasks)))
            .expects("counts", truth!(expect::counts))
            .check(|c| grade::counter(c.reference, c.student)),
    ];
    for s in MIRROR_SCENES {
        v.push(
            Probe::gl(format!("stencil.{s}"), &["draw_with_mirror"])
                .tests(grade::stencil_tests(s))
                .run(move |r| stencil(r, &r.code(tasks), s))
                .verdicts(move |c| grade::stencil(s, c.reference, c.student)),
        );
    }
    for s in scene::SCENES {
        // Where the mirror is not seen, the scaffold skips the sequence.
        let tasks_of = if MIRROR_SCENES.contains(&s) {
            &FRAME_TASKS[..]
        } else {
            &FRAME_TASKS[..4]
        };
        v.push(
            Probe::gl(format!("image.{s}"), tasks_of)
                .tests(grade::image_tests(s))
                .run(move |r| image(r, &r.code(tasks), s))
                .verdicts(move |c| grade::images(s, c.reference, c.student, c.out)),
        );
        if s == "front" {
            v.push(
                Probe::gl("state", &["draw_with_mirror"])
                    .tests(grade::state_tests())
                    .run(move |r| state(r, &r.code(tasks), s))
                    .verdicts(truth!(check |c: &crate::lab::Check| {
                        super::state_check::state(c.reference, c.student)
                    }))
                    .by_digest(
                        &["draws", "mirror_state", "reflected_state", "state_left"],
                        grade::state_pieces,
                    ),
            );
        }
    }
    v
}

/// Task 4: the side's stencil state on overlapping quads, and on many copies.
fn counter(r: &Run, side: &dyn Tasks) -> Result<Record, Failure> {
    let gl = r.gl()?;
    let state = catch(|| side.coverage_counter())?;
    let (quads, copies) = super::playground::counter_quads();
    let draws: Vec<_> = quads
        .iter()
        .map(|&(lo, hi, d)| state.draw((lo, hi), d))
        .collect();
    let size = super::playground::COUNTER_SIZE;
    let counts = super::playground::render(gl, r.glsl, &draws, size)?;
    let full = (glam::Vec2::splat(-1.0), glam::Vec2::splat(1.0));
    let many: Vec<_> = (0..copies)
        .map(|i| state.draw(full, 0.5 - 0.001 * i as f32))
        .collect();
    let saturated = super::playground::render(gl, r.glsl, &many, size)?;
    let mut rec = r.record();
    rec.put("counts", counts.pixels().map(|p| p[0] as f32).collect());
    rec.put(
        "many",
        vec![saturated.get_pixel(size.0 / 2, size.1 / 2)[0] as f32],
    );
    Ok(rec)
}

/// The scene's GPU state with the probe's GLSL (where the probe does not grade
/// task 3c, its function is the solution's).
fn gpu_scene(r: &Run, s: &scene::Scene) -> Result<GpuScene, Failure> {
    let gpu = GpuScene::new(r.gl()?, r.glsl, s)?;
    crate::core::preprocess::all_done(&gpu.todos)?;
    Ok(gpu)
}

/// Scene `name` drawn once by `tasks` in `mode` (`stencil`: read back when the
/// reflected pass begins), and the record begun.
fn scene_frame(
    r: &Run,
    tasks: &dyn Tasks,
    name: &str,
    mode: Mode,
    stencil: bool,
) -> Result<(scene::Scene, passes::Frame, Record), Failure> {
    let s = scene::scene(name).ok_or_else(|| Failure::Error(format!("no scene `{name}`")))?;
    let rec = r.record();
    let gpu = gpu_scene(r, &s)?;
    let f = passes::frame(r.gl()?, tasks, &gpu, &s, IMAGE_SIZE, mode, stencil)?;
    Ok((s, f, rec))
}

/// The stencil as the reflected pass finds it, a flat-coloured probe frame, and
/// the mirror's coverage drawn by the framework alone.
// `s` is the trusted side's to read.
#[cfg_attr(not(feature = "truth"), allow(unused_variables))]
fn stencil(r: &Run, tasks: &dyn Tasks, name: &str) -> Result<Record, Failure> {
    let (s, f, mut rec) = scene_frame(r, tasks, name, Mode::Probe, true)?;
    let stencil = f
        .stencil_at_reflection
        .ok_or_else(|| Failure::Error("passes.reflected_scene() was never called".into()))?;
    rec.put_image(r.dir, "stencil", stencil)?;
    rec.put_image(r.dir, "probe", f.image)?;
    // The check reads the coverage from the reference's record only.
    #[cfg(feature = "truth")]
    if r.side == Side::Solution {
        let mask = reference::coverage(r.gl()?, r.glsl, &s, IMAGE_SIZE)?;
        let cover = image::GrayImage::from_raw(
            IMAGE_SIZE.0,
            IMAGE_SIZE.1,
            mask.iter().map(|&m| m as u8 * 255).collect(),
        )
        .expect("sized");
        rec.put_image(r.dir, "coverage", cover)?;
    }
    Ok(rec)
}

/// The frame, the CPU reference's, and the draws made.
// `s` is the trusted side's to read.
#[cfg_attr(not(feature = "truth"), allow(unused_variables))]
fn image(r: &Run, tasks: &dyn Tasks, name: &str) -> Result<Record, Failure> {
    let (s, f, mut rec) = scene_frame(r, tasks, name, Mode::Normal, false)?;
    rec.put_image(r.dir, "image", f.image)?;
    // The check reads the CPU image from the reference's record only.
    #[cfg(feature = "truth")]
    if r.side == Side::Solution {
        let (cpu, _) = reference::frame(r.gl()?, r.glsl, &s, IMAGE_SIZE)?;
        rec.put_image(r.dir, "cpu", cpu)?;
    }
    Ok(rec)
}

/// The GL state when the mirror's polygon is drawn, during the reflected pass
/// and after the sequence, and the draws made, on the solution's matrices.
fn state(r: &Run, tasks: &dyn Tasks, name: &str) -> Result<Record, Failure> {
    let (_, f, mut rec) = scene_frame(r, tasks, name, Mode::Normal, false)?;
    // Both sides' states, whole: the check compares the student's with the
    // reference's (an empty record where the pass was never drawn).
    let numbers = |s: Option<GlState>| s.map(|s| s.to_numbers()).unwrap_or_default();
    rec.put("mirror_state", numbers(f.mirror_state));
    rec.put("reflected_state", numbers(f.reflected_state));
    rec.put("state_left", f.state_left.to_numbers());
    let c = f.counts;
    rec.put(
        "draws",
        vec![
            c.mirror_polygon as f32,
            c.reflected as f32,
            c.surface as f32,
            c.scene as f32,
        ],
    );
    Ok(rec)
}
