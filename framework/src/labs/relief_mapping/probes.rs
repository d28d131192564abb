//! Probes: what a side's GLSL produces. The table probes run one task on 4096
//! inputs; a variant's probe renders every graded scene with it, and the same at
//! height scale 0. They run in the grading worker process; [`super::grade`]
//! compares the records.

use super::cases::{
    displace_points, not_drawn, probe_scenes, table_inputs, uv_image, IMAGE_SIZE, TASKS,
};
use super::gpu::GpuLab;
use super::maps::{MapKind, Maps};
use super::scene::{self, Scene};
#[cfg(feature = "truth")]
use super::truth;
use super::{grade, Settings, Variant};
use crate::grading::{Failure, Record};
use crate::lab::{Probe, Run, Side};
use crate::labs::normal_mapping as nm;
use crate::Context;
use std::path::Path;

/// The variants graded on scenes: all but normal mapping, which is the scaffold's.
pub const GRADED: [Variant; 7] = [
    Variant::Bump,
    Variant::Parallax,
    Variant::ParallaxLimited,
    Variant::Steep,
    Variant::Occlusion,
    Variant::Relief,
    Variant::Displacement,
];

/// Every probe, in grading order: each GLSL task on its table, then each graded
/// variant on every probe scene (the curved ones' frames built by `lab.frames`).
pub fn all<'a>(lab: &'a super::ReliefMapping<'a>) -> Vec<Probe<'a>> {
    let frames = lab.frames;
    let mut v: Vec<Probe> = TASKS
        .iter()
        .enumerate()
        .map(|(i, &t)| {
            let ran = Probe::gl(format!("task.{t}"), std::slice::from_ref(&TASKS[i]))
                .test(&format!("task.{t}"), 2.0)
                .run(move |r| Ok(r.record().with("out", table(r.gl()?, r.glsl, t)?)));
            let ran = match t {
                "layer_count" => ran.expects("layers", truth!(super::expect::layers)),
                _ => ran,
            };
            ran.check(move |c| grade::task(t, c.reference, c.student))
        })
        .collect();
    for g in GRADED {
        v.push(
            Probe::gl(format!("variant.{}", g.name()), super::gpu::needs(g))
                .tests(grade::variant_tests(g))
                .run(move |r| {
                    let mut rec = r.record();
                    variant(r, frames, g, &mut rec)?;
                    Ok(rec)
                })
                .verdicts(move |c| grade::variant(g, c.reference, c.student, c.out)),
        );
    }
    v
}

/// The settings every probe and picture uses, at the scene's scale.
pub fn settings(s: &Scene) -> Settings {
    Settings {
        scale: s.scale,
        ..Settings::default()
    }
}

/// Renders `variant` at scale 0, counting the pixels that differ from normal
/// mapping, then on every probe scene: the picture and its error against the
/// ray-traced truth.
fn variant(run: &Run, frames: &dyn nm::Tasks, v: Variant, r: &mut Record) -> Result<(), Failure> {
    let (gl, glsl, dir) = (run.gl()?, run.glsl, run.dir);
    let scene =
        |name: &str| scene::scene(name).ok_or_else(|| Failure::Error(format!("no scene {name}")));
    // Scale 0 on the bricks first: nothing may move, the picture is normal mapping's.
    let s = scene("bricks")?;
    let flat = Settings {
        scale: 0.0,
        ..settings(&s)
    };
    let mut lab = GpuLab::new(gl, glsl, &Maps::new(s.map), 0.0, frames)?;
    let missing = lab.missing(v)?;
    if !missing.is_empty() {
        return Err(Failure::NotImplemented(format!(
            "{} uses code still marked `#pragma labs_todo`: {missing}",
            v.name()
        )));
    }
    let got = lab.render(v, &s, &flat, IMAGE_SIZE)?;
    r.put_image(dir, "scale_zero", got)?;
    // The check compares with normal mapping's picture on the same side, drawn
    // by the scaffold alone: a property that holds on every machine, where the
    // reference's picture may come from another CPU's recording.
    let want = lab.render(Variant::NormalMap, &s, &flat, IMAGE_SIZE)?;
    r.put_image(dir, "normal_mapping", want)?;
    for name in probe_scenes() {
        let s = scene(name)?;
        if let Some(f) = lab.cannot_draw(s.shape) {
            r.notes.insert(not_drawn(name), f.message());
            continue;
        }
        let maps = Maps::new(s.map);
        lab.set_maps(&maps, s.scale)?;
        let settings = settings(&s);
        let img = lab.render(v, &s, &settings, IMAGE_SIZE)?;
        r.put_image(dir, name, img)?;
        let uv = lab.render_uv(v, &s, &settings, IMAGE_SIZE)?;
        r.put_image(
            dir,
            &format!("{name}.uv"),
            uv_image(uv.iter().map(|p| p.map(|p| p.as_dvec2()))),
        )?;
        // The check reads the ray-traced surface from the reference's record only.
        #[cfg(feature = "truth")]
        if run.side == Side::Solution {
            let t = truth::trace(&maps, &s, IMAGE_SIZE, frames);
            r.put_image(
                dir,
                &format!("{name}.truth_uv"),
                uv_image(t.uv.iter().copied()),
            )?;
        }
    }
    Ok(())
}

fn table(gl: &Context, glsl: &Path, task: &str) -> Result<Vec<f32>, Failure> {
    let id = TASKS
        .iter()
        .position(|t| *t == task)
        .ok_or_else(|| Failure::Error(format!("no task {task}")))?;
    // The searches on the steps, half of whose texels are tops (depth 0), where a
    // search must stop at once; the others on the bricks' smooth bevels.
    let kind = match task {
        "linear_search" | "occlusion_interpolate" | "binary_refine" => MapKind::Steps,
        _ => MapKind::Bricks,
    };
    let heights = super::gpu::height_texture(gl, &Maps::new(kind))?;
    let (a, b) = table_inputs(task);
    // The other tasks' functions in `glsl` are the solution's (the search that
    // occlusion_interpolate and binary_refine are composed with, here).
    crate::grading::table::table_probe_needing(
        gl,
        glsl,
        "relief_mapping/table_probe.frag",
        task,
        Some(&[task]),
        &[("u_a", a), ("u_b", b), ("u_c", displace_points())],
        |p| {
            p.set_i32("u_task", id as i32);
            // Units 0 to 2 hold the input tables.
            heights.bind(3);
            p.set_i32("u_heights", 3);
        },
    )
}
