//! Probes: what a side's GLSL produces. The table probes run one task on 4096
//! inputs; a variant's probe renders every graded scene with it, and the same at
//! height scale 0. They run in the grading worker process; [`super::grade`]
//! compares the records.

use super::gpu::GpuLab;
use super::maps::{MapKind, Maps};
use super::scene::{self, Scene};
use super::truth;
use super::{grade, Settings, Variant};
use crate::grading::{Failure, Record};
use crate::lab::Probe;
use crate::labs::normal_mapping as nm;
use crate::rng::Rng;
use crate::Context;
use std::path::Path;

/// Image size of the scene probes: small enough for llvmpipe, large enough for FLIP.
pub const IMAGE_SIZE: (u32, u32) = (320, 240);

/// The GLSL tasks, in handout order: each a table probe (`u_task` of table_probe.frag).
pub const TASKS: [&str; 8] = [
    "bump_normal",
    "parallax",
    "parallax_limited",
    "layer_count",
    "linear_search",
    "occlusion_interpolate",
    "binary_refine",
    "displace",
];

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

/// The scenes of a variant's probe: the graded ones and the flat maps.
pub fn probe_scenes() -> Vec<&'static str> {
    scene::SCENES
        .iter()
        .chain(&scene::STRESS_SCENES)
        .copied()
        .collect()
}

/// Every probe, in grading order: each GLSL task on its table, then each graded
/// variant on every probe scene (the curved ones' frames built by `lab.frames`).
pub fn all<'a>(lab: &'a super::ReliefMapping<'a>) -> Vec<Probe<'a>> {
    let frames = lab.frames;
    let mut v: Vec<Probe> = TASKS
        .iter()
        .enumerate()
        .map(|(i, &t)| {
            Probe::single(
                format!("task.{t}"),
                true,
                std::slice::from_ref(&TASKS[i]),
                (format!("task.{t}"), 2.0),
                move |r| {
                    let mut rec = r.record();
                    rec.put("out", table(r.gl()?, r.glsl, t)?);
                    Ok(rec)
                },
                move |c| grade::task(t, c.reference, c.student),
            )
        })
        .collect();
    for g in GRADED {
        v.push(Probe::new(
            format!("variant.{}", g.name()),
            true,
            super::gpu::needs(g),
            grade::variant_tests(g),
            move |r| {
                let mut rec = r.record();
                variant(r.gl()?, r.glsl, frames, g, r.dir, &mut rec)?;
                Ok(rec)
            },
            move |c| grade::variant(g, c.reference, c.student, c.out),
        ));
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

/// The table of inputs: `a` = (u, v, scale, layers), `b` = (view vector, w) with
/// w = refinements for task 4 and N·V for task 3a (and a = (min, max, ...) there).
/// Some scales are exactly 0 and some views graze at N·V = 0.02. For `displace`,
/// `b` is the normal: a unit vector of any direction, as on a curved mesh (the
/// polygon's is always +z), and the point is [`displace_points`]'s, not (u, v, 0).
pub fn table_inputs(task: &str) -> (Vec<f32>, Vec<f32>) {
    let mut rng = Rng::new(51);
    let (mut a, mut b) = (vec![], vec![]);
    for i in 0..64 * 64 {
        let uv = rng.vec2(-2.0, 2.0);
        let scale = if i % 16 == 0 {
            0.0
        } else {
            rng.range(0.0, 0.1)
        };
        let layers = (1 + rng.below(64)) as f32;
        let z = if i % 32 == 1 {
            0.02
        } else {
            rng.range(0.02, 1.0)
        };
        let xy = rng.vec2(-1.0, 1.0).normalize_or(glam::Vec2::X) * (1.0 - z * z).sqrt();
        let w = match task {
            "layer_count" => rng.range(-0.2, 1.2),
            _ => rng.below(9) as f32,
        };
        if task == "layer_count" {
            a.extend([
                rng.range(1.0, 16.0).round(),
                rng.range(16.0, 64.0).round(),
                0.0,
                0.0,
            ]);
        } else {
            a.extend([uv.x, uv.y, scale, layers]);
        }
        b.extend([xy.x, xy.y, z, w]);
    }
    if task == "displace" {
        let mut rng = Rng::new(53);
        for n in b.chunks_mut(4) {
            let d = rng.vec3(-1.0, 1.0).normalize_or(glam::Vec3::Y);
            n[..3].copy_from_slice(&d.to_array());
        }
    }
    (a, b)
}

/// The points `displace` moves, one a case: anywhere in [-2, 2]³, unrelated to
/// the texture coordinates (on a curved mesh they are not the point's x and y).
pub fn displace_points() -> Vec<f32> {
    let mut rng = Rng::new(52);
    (0..64 * 64)
        .flat_map(|_| rng.vec3(-2.0, 2.0).extend(0.0).to_array())
        .collect()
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

/// Renders `variant` at scale 0, counting the pixels that differ from normal
/// mapping, then on every probe scene: the picture and its error against the
/// ray-traced truth.
fn variant(
    gl: &Context,
    glsl: &Path,
    frames: &dyn nm::Tasks,
    v: Variant,
    dir: &Path,
    r: &mut Record,
) -> Result<(), Failure> {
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
    let want = lab.render(Variant::NormalMap, &s, &flat, IMAGE_SIZE)?;
    let got = lab.render(v, &s, &flat, IMAGE_SIZE)?;
    let differ = want
        .pixels()
        .zip(got.pixels())
        .filter(|(a, b)| a != b)
        .count();
    r.put(
        "scale_zero",
        vec![
            differ as f32,
            crate::compare::max_abs_diff(&want, &got) as f32,
        ],
    );
    r.put_image(dir, "scale_zero", got)?;
    for name in probe_scenes() {
        let s = scene(name)?;
        let maps = Maps::new(s.map);
        lab.set_maps(&maps, s.scale)?;
        let settings = settings(&s);
        let img = lab.render(v, &s, &settings, IMAGE_SIZE)?;
        r.put_image(dir, name, img)?;
        let uv = lab.render_uv(v, &s, &settings, IMAGE_SIZE)?;
        let t = truth::trace(&maps, &s, IMAGE_SIZE, frames);
        let e = truth::uv_error(&t, &uv);
        r.put_image(
            dir,
            &format!("{name}.uv_error"),
            truth::uv_error_image(&t, &uv),
        )?;
        r.put(
            &format!("{name}.error"),
            vec![
                e.mean as f32,
                e.p95 as f32,
                e.max as f32,
                e.compared as f32,
                e.coverage_mismatch as f32,
                e.not_finite as f32,
            ],
        );
    }
    Ok(())
}
