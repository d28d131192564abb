//! Probes: what a side's code produces on fixed inputs. They run in the grading
//! worker process (student code never runs in the grader); [`super::grade`]
//! compares the records.

use super::cases::{
    decode_codes, encode_cases, frame_cases, gram_schmidt_cases, per_face_cases, per_vertex_case,
    shading_cases, shading_normal_matrix,
};
#[cfg(feature = "truth")]
use super::expect;
use super::{grade, render, NormalMapping, Tasks};
use crate::grading::{flat, Failure, Record};
use crate::lab::{Probe, Run};
use crate::Context;
use std::path::Path;

/// Image size of the scene probes: small enough for llvmpipe, large enough for FLIP.
pub const IMAGE_SIZE: (u32, u32) = (256, 256);

/// Every probe of the lab, in grading order, each with its one test.
pub fn all<'a>(lab: &'a NormalMapping<'a>) -> Vec<Probe<'a>> {
    let tasks = &lab.tasks;
    let mut v = vec![
        Probe::cpu("per_face", &["triangle_tangent"])
            .test("tangent.per_face", 2.0)
            .computes_each("frames", tasks, per_face_cases, |side, (p, uv)| match side
                .triangle_tangent(p, uv)
            {
                Some((t, b)) => [t.x, t.y, t.z, b.x, b.y, b.z, 1.0],
                None => [0.0; 7],
            })
            .check(|c| grade::per_face(c.reference, c.student)),
        Probe::cpu("per_vertex", &["accumulate_vertex_frames"])
            .test("tangent.per_vertex", 1.0)
            .values("sums", |r| {
                let (n, tris, frames) = per_vertex_case();
                let out = r.code(tasks).accumulate_vertex_frames(n, &tris, &frames);
                Ok(flat(out))
            })
            .expects("sums", truth!(expect::sums))
            .check(|c| grade::per_vertex(c.reference, c.student)),
        Probe::cpu("gram_schmidt", &["gram_schmidt"])
            .test("tangent.gram_schmidt", 2.0)
            .computes_each("frames", tasks, gram_schmidt_cases, |side, (n, t, b)| {
                side.gram_schmidt(n, t, b)
            })
            .check(|c| grade::gram_schmidt(c.reference, c.student)),
        Probe::cpu("handedness", &["handedness"])
            .test("tangent.handedness", 1.0)
            .computes_each("m", tasks, frame_cases, |side, (t, b, n)| {
                side.handedness(t, b, n)
            })
            .expects("m", truth!(expect::handedness))
            .check(|c| grade::handedness(c.reference, c.student)),
        Probe::cpu("bitangent", &["bitangent"])
            .test("tangent.bitangent", 1.0)
            .computes("b", tasks, |side| {
                flat(frame_cases().into_iter().enumerate().map(|(i, (t, _, n))| {
                    side.bitangent(n, t, if i % 2 == 0 { 1.0 } else { -1.0 })
                }))
            })
            .expects("b", truth!(expect::bitangents))
            .check(|c| grade::bitangent(c.reference, c.student)),
        Probe::cpu("encode", &["encode_normal"])
            .test("storage.encode", 1.0)
            .computes_each("codes", tasks, encode_cases, |side, n| {
                side.encode_normal(n).map(f32::from)
            })
            .expects("levels", truth!(expect::levels))
            .check(|c| grade::encode(c.reference, c.student)),
        Probe::gl("decode", &["decode_normal"])
            .test("storage.decode", 1.0)
            .values("normals", |r| decode_probe(r.gl()?, r.glsl))
            .expects("normals", truth!(expect::decoded))
            .check(|c| grade::decode(c.reference, c.student)),
        grade::SLIPS
            .iter()
            .fold(
                Probe::gl("shading_normal", &["shading_normal"])
                    .test("shading.normal", 2.0)
                    .values("normals", |r| shading_probe(r.gl()?, r.glsl))
                    .expects("normals", truth!(|| expect::shading(true, true, true))),
                |ran, &(key, _)| ran.expects(key, truth!(move || expect::slip(key))),
            )
            .check(|c| grade::shading_normal(c.reference, c.student)),
    ];
    for s in render::SCENES {
        // The GLSL tasks alone, on the solution's tangents; then the whole lab.
        for (kind, name, needs) in [
            ("fragment", format!("shading.fragment.{s}"), &GLSL_TASKS[..]),
            (
                "end_to_end",
                format!("scene.end_to_end.{s}"),
                &SCENE_TASKS[..],
            ),
        ] {
            let probe = format!("{kind}.{s}");
            let base = probe.replace('.', "_");
            v.push(
                Probe::gl(probe, needs)
                    .test(&name, 1.0)
                    .run(move |r| scene_probe(r, &r.code(tasks), s))
                    .check(move |c| {
                        crate::grading::image_test(
                            &base,
                            c.reference,
                            c.student,
                            c.out,
                            crate::grading::SOLUTION_FLIP_MAX,
                        )
                    }),
            );
        }
    }
    v
}

/// The GLSL tasks, which a fragment test runs on the solution's tangents.
const GLSL_TASKS: [&str; 2] = ["decode_normal", "shading_normal"];

/// What a scene runs: the tangent frames, the brick map's encoding, the shading.
const SCENE_TASKS: [&str; 7] = [
    "triangle_tangent",
    "accumulate_vertex_frames",
    "gram_schmidt",
    "handedness",
    "encode_normal",
    "decode_normal",
    "shading_normal",
];

/// Renders scene `name` strictly with `rust`'s tasks and the running side's GLSL.
fn scene_probe(r: &Run, rust: &dyn Tasks, name: &str) -> Result<Record, Failure> {
    let scene =
        render::scene(name, None).ok_or_else(|| Failure::Error(format!("no scene `{name}`")))?;
    let (img, prepared) = render::render(r.gl()?, rust, r.glsl, &scene, IMAGE_SIZE, true)?;
    crate::core::preprocess::all_done(&prepared.todos)?;
    let mut rec = r.record();
    rec.put_image(r.dir, "image", img)?;
    rec.put("fallback_vertices", vec![prepared.fallback_vertices as f32]);
    Ok(rec)
}

fn decode_probe(gl: &Context, glsl: &Path) -> Result<Vec<f32>, Failure> {
    let codes: Vec<f32> = decode_codes()
        .iter()
        .flat_map(|c| [c[0], c[1], c[2], 255].map(|v| f32::from(v) / 255.0))
        .collect();
    crate::grading::table::table_probe(
        gl,
        glsl,
        "normal_mapping/decode_probe.frag",
        "decode_normal",
        &[("u_codes", codes)],
        |_| {},
    )
}

fn shading_probe(gl: &Context, glsl: &Path) -> Result<Vec<f32>, Failure> {
    let cases = shading_cases();
    let n = cases
        .iter()
        .flat_map(|(n, _, _)| n.extend(0.0).to_array())
        .collect();
    let t = cases.iter().flat_map(|(_, t, _)| t.to_array()).collect();
    let texel = cases
        .iter()
        .flat_map(|(_, _, c)| c.extend(1.0).to_array())
        .collect();
    crate::grading::table::table_probe(
        gl,
        glsl,
        "normal_mapping/shading_probe.frag",
        "shading_normal",
        &[("u_n", n), ("u_t", t), ("u_texel", texel)],
        |p| p.set_mat3("u_normal_matrix", shading_normal_matrix()),
    )
}
