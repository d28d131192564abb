//! Probes: what a side's code produces on fixed inputs. They run in the grading
//! worker process (student code never runs in the grader); [`super::grade`]
//! compares the records.

use super::{grade, render, NormalMapping, Tasks};
use crate::grading::{Failure, Record};
use crate::lab::{Probe, Run};
use crate::rng::Rng;
use crate::Context;
use glam::{Vec2, Vec3};
use std::path::Path;

/// Image size of the scene probes: small enough for llvmpipe, large enough for FLIP.
pub const IMAGE_SIZE: (u32, u32) = (256, 256);

/// Triangles for task 1: random ones, then the edge cases the handout lists.
pub fn per_face_cases() -> Vec<([Vec3; 3], [Vec2; 3])> {
    let mut rng = Rng::new(1);
    let mut v: Vec<_> = (0..400)
        .map(|_| {
            (
                [
                    rng.vec3(-1.0, 1.0),
                    rng.vec3(-1.0, 1.0),
                    rng.vec3(-1.0, 1.0),
                ],
                [rng.vec2(0.0, 1.0), rng.vec2(0.0, 1.0), rng.vec2(0.0, 1.0)],
            )
        })
        .collect();
    let p = [Vec3::ZERO, Vec3::X, Vec3::Y];
    v.push((p, [Vec2::ZERO, Vec2::X, Vec2::Y])); // identity
    v.push((p, [Vec2::X, Vec2::ZERO, Vec2::Y])); // mirrored u
    v.push((p, [Vec2::ZERO, Vec2::new(0.5, 0.5), Vec2::new(1.0, 1.0)])); // zero UV area
    v.push((p, [Vec2::splat(0.3); 3])); // one UV for all three
    v.push((p.map(|q| q * 1e-6), [Vec2::ZERO, Vec2::X, Vec2::Y])); // tiny
    v.push((
        p.map(|q| q * 1e6 + Vec3::splat(1e6)),
        [Vec2::ZERO, Vec2::X, Vec2::Y],
    )); // huge, far away
    v
}

pub fn per_vertex_case() -> (usize, Vec<[u32; 3]>, Vec<Option<super::Frame>>) {
    let mut rng = Rng::new(2);
    let n = 60;
    let tris: Vec<[u32; 3]> = (0..150)
        .map(|_| {
            [
                rng.below(n) as u32,
                rng.below(n) as u32,
                rng.below(n) as u32,
            ]
        })
        .collect();
    let frames = tris
        .iter()
        .map(|_| (rng.f32() > 0.1).then(|| (rng.vec3(-2.0, 2.0), rng.vec3(-2.0, 2.0))))
        .collect();
    (n, tris, frames)
}

/// `(n, t, b)`: `n` unit, `t` and `b` of any length (so that the slide's
/// `/‖T'‖` erratum shows), never parallel to `n`.
pub fn gram_schmidt_cases() -> Vec<(Vec3, Vec3, Vec3)> {
    let mut rng = Rng::new(3);
    (0..300)
        .map(|_| {
            let n = rng.unit();
            let scale = rng.range(0.2, 5.0);
            let t = (rng.unit() + n.any_orthonormal_vector() * 1.5) * scale;
            let b = (n.cross(t).normalize() * 1.2 + rng.unit() * 0.5) * rng.range(0.2, 5.0);
            (n, t, b)
        })
        .collect()
}

/// Orthonormal `(t, b, n)` frames, half of them left-handed.
pub fn frame_cases() -> Vec<(Vec3, Vec3, Vec3)> {
    let mut rng = Rng::new(4);
    (0..200)
        .map(|i| {
            let n = rng.unit();
            let a = n.any_orthonormal_vector();
            let (s, c) = rng.range(0.0, std::f32::consts::TAU).sin_cos();
            let t = a * c + n.cross(a) * s;
            let b = n.cross(t) * if i % 2 == 0 { 1.0 } else { -1.0 };
            (t, b, n)
        })
        .collect()
}

pub fn encode_cases() -> Vec<Vec3> {
    let mut rng = Rng::new(5);
    let mut v: Vec<Vec3> = (0..300).map(|_| rng.unit()).collect();
    v.extend([Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z]);
    v
}

/// The 8-bit codes the decode probe feeds `decode_normal`, one per texel of a 64×64 table.
pub fn decode_codes() -> Vec<[u8; 3]> {
    let mut rng = Rng::new(6);
    let mut v: Vec<[u8; 3]> = vec![
        [0, 0, 0],
        [255, 255, 255],
        [128, 128, 255],
        [127, 127, 255],
        [128, 128, 128],
        [255, 0, 128],
    ];
    while v.len() < 64 * 64 {
        let n = rng.unit();
        let c = (n * 0.5 + 0.5) * 255.0 + rng.vec3(-3.0, 3.0);
        v.push(c.to_array().map(|x| x.round().clamp(0.0, 255.0) as u8));
    }
    v
}

fn flat3(v: impl IntoIterator<Item = Vec3>) -> Vec<f32> {
    v.into_iter().flat_map(|x| x.to_array()).collect()
}

/// The GLSL tasks, which a fragment test runs on the solution's tangents.
pub const GLSL_TASKS: [&str; 2] = ["decode_normal", "shading_normal"];

/// What a scene runs: the tangent frames, the brick map's encoding, the shading.
pub const SCENE_TASKS: [&str; 7] = [
    "triangle_tangent",
    "accumulate_vertex_frames",
    "gram_schmidt",
    "handedness",
    "encode_normal",
    "decode_normal",
    "shading_normal",
];

/// Every probe of the lab, in grading order, each with its one test.
pub fn all<'a>(lab: &'a NormalMapping<'a>) -> Vec<Probe<'a>> {
    let tasks = &lab.tasks;
    let test = |name: &str, points: f64| (name.to_string(), points);
    let mut v = vec![
        Probe::values(
            "per_face",
            false,
            &["triangle_tangent"],
            test("tangent.per_face", 2.0),
            "frames",
            |r| {
                let side = r.code(tasks);
                Ok(per_face_cases()
                    .into_iter()
                    .flat_map(|(p, uv)| match side.triangle_tangent(p, uv) {
                        Some((t, b)) => [t.x, t.y, t.z, b.x, b.y, b.z, 1.0],
                        None => [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
                    })
                    .collect())
            },
            |c| grade::per_face(c.reference, c.student),
        ),
        Probe::values(
            "per_vertex",
            false,
            &["accumulate_vertex_frames"],
            test("tangent.per_vertex", 1.0),
            "sums",
            |r| {
                let (n, tris, frames) = per_vertex_case();
                let out = r.code(tasks).accumulate_vertex_frames(n, &tris, &frames);
                Ok(flat_frames(out))
            },
            |c| grade::per_vertex(c.student),
        ),
        Probe::values(
            "gram_schmidt",
            false,
            &["gram_schmidt"],
            test("tangent.gram_schmidt", 2.0),
            "frames",
            |r| {
                let side = r.code(tasks);
                let out = {
                    gram_schmidt_cases()
                        .into_iter()
                        .map(|(n, t, b)| side.gram_schmidt(n, t, b))
                        .collect::<Vec<_>>()
                };
                Ok(flat_frames(out))
            },
            |c| grade::gram_schmidt(c.reference, c.student),
        ),
        Probe::values(
            "handedness",
            false,
            &["handedness"],
            test("tangent.handedness", 1.0),
            "m",
            |r| {
                let side = r.code(tasks);
                Ok(frame_cases()
                    .into_iter()
                    .map(|(t, b, n)| side.handedness(t, b, n))
                    .collect())
            },
            |c| grade::handedness(c.student),
        ),
        Probe::values(
            "bitangent",
            false,
            &["bitangent"],
            test("tangent.bitangent", 1.0),
            "b",
            |r| {
                let side = r.code(tasks);
                Ok(flat3(frame_cases().into_iter().enumerate().map(
                    |(i, (t, _, n))| side.bitangent(n, t, if i % 2 == 0 { 1.0 } else { -1.0 }),
                )))
            },
            |c| grade::bitangent(c.student),
        ),
        Probe::values(
            "encode",
            false,
            &["encode_normal"],
            test("storage.encode", 1.0),
            "codes",
            |r| {
                let side = r.code(tasks);
                Ok(encode_cases()
                    .into_iter()
                    .flat_map(|n| side.encode_normal(n).map(f32::from))
                    .collect())
            },
            |c| grade::encode(c.student),
        ),
        Probe::values(
            "decode",
            true,
            &["decode_normal"],
            test("storage.decode", 1.0),
            "normals",
            |r| decode_probe(r.gl()?, r.glsl),
            |c| grade::decode(c.student),
        ),
        Probe::values(
            "shading_normal",
            true,
            &["shading_normal"],
            test("shading.normal", 2.0),
            "normals",
            |r| shading_probe(r.gl()?, r.glsl),
            |c| grade::shading_normal(c.student),
        ),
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
            v.push(Probe::single(
                probe,
                true,
                needs,
                test(&name, 1.0),
                move |r| scene_probe(r, &r.code(tasks), s),
                move |c| {
                    crate::grading::image_test(
                        &base,
                        c.reference,
                        c.student,
                        c.out,
                        crate::grading::SOLUTION_FLIP_MAX,
                    )
                },
            ));
        }
    }
    v
}

fn flat_frames(v: Vec<(Vec3, Vec3)>) -> Vec<f32> {
    v.into_iter()
        .flat_map(|(t, b)| [t.to_array(), b.to_array()].concat())
        .collect()
}

/// Renders scene `name` strictly with `rust`'s tasks and the running side's GLSL.
fn scene_probe(r: &Run, rust: &dyn Tasks, name: &str) -> Result<Record, Failure> {
    let scene =
        render::scene(name, None).ok_or_else(|| Failure::Error(format!("no scene `{name}`")))?;
    let (img, prepared) = render::render(r.gl()?, rust, r.glsl, &scene, IMAGE_SIZE, true)?;
    if !prepared.todos.is_empty() {
        let list = crate::core::preprocess::list_todos(&prepared.todos);
        return Err(Failure::NotImplemented(format!(
            "still marked `#pragma labs_todo`: {}",
            list
        )));
    }
    let mut rec = r.record();
    rec.put_image(r.dir, "image", img)?;
    rec.put("fallback_vertices", vec![prepared.fallback_vertices as f32]);
    Ok(rec)
}

/// The fixed normal matrix of the shading probe: a rotation.
pub fn shading_normal_matrix() -> glam::Mat3 {
    glam::Mat3::from_euler(glam::EulerRot::YXZ, 0.7, -0.4, 0.2)
}

/// Inputs of task 6, one per texel: `n` and `t.xyz` of lengths 0.6 to 1.4, as
/// interpolation leaves them; `m = ±1`; a texel of an 8-bit map.
pub fn shading_cases() -> Vec<(Vec3, glam::Vec4, Vec3)> {
    let mut rng = Rng::new(7);
    (0..64 * 64)
        .map(|_| {
            let n = rng.unit();
            let t =
                (rng.unit() - n * 0.9 * n.dot(rng.unit())).normalize_or(n.any_orthonormal_vector());
            let m = if rng.f32() < 0.5 { -1.0 } else { 1.0 };
            let tilt = Vec3::new(rng.range(-0.8, 0.8), rng.range(-0.8, 0.8), 1.0).normalize();
            let texel = ((tilt * 0.5 + 0.5) * 255.0).round() / 255.0;
            (
                n * rng.range(0.6, 1.4),
                (t * rng.range(0.6, 1.4)).extend(m),
                texel,
            )
        })
        .collect()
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
