//! Probes of the planar_mirror lab, run in the grading worker; [`super::grade`]
//! compares the records.

use super::passes::{self, GpuScene, Mode};
use super::{reference, scene, Tasks};
use crate::grading::{Failure, Record};
use crate::labs::catch;
use crate::rng::Rng;
use crate::Context;
use glam::{Mat4, Vec3};
use std::path::Path;

pub const IMAGE_SIZE: (u32, u32) = (256, 192);

/// The scenes where the mirror is seen (the others skip the reflected pass).
pub const MIRROR_SCENES: [&str; 3] = ["front", "grazing", "partly_off_screen"];

pub fn names() -> Vec<String> {
    let mut v: Vec<String> = [
        "reflection",
        "reflected_view",
        "clip_plane",
        "clip_distance",
        "playground.counter",
    ]
    .map(String::from)
    .to_vec();
    for s in MIRROR_SCENES {
        v.push(format!("stencil.{s}"));
    }
    for s in scene::SCENES {
        v.push(format!("image.{s}"));
    }
    v
}

pub fn needs_gl(probe: &str) -> bool {
    probe == "clip_distance" || probe.contains('.')
}

/// `(n, p)`: random planes, the axes both ways, `n = -Y` exactly (where the
/// frame form has no unique rotation) and normals within a degree of it.
pub fn plane_cases() -> Vec<(Vec3, Vec3)> {
    let mut rng = Rng::new(31);
    let mut v: Vec<(Vec3, Vec3)> = (0..300)
        .map(|_| (rng.unit(), rng.vec3(-1.0, 1.0)))
        .collect();
    for n in [Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z] {
        v.push((n, rng.vec3(-1.0, 1.0)));
    }
    for i in 0..6 {
        let t = 0.017 * (i as f32 + 1.0) / 6.0;
        let (s, c) = (i as f32).sin_cos();
        v.push((
            Vec3::new(t * c, -1.0, t * s).normalize(),
            rng.vec3(-1.0, 1.0),
        ));
    }
    v
}

pub fn view_cases() -> Vec<(Mat4, Mat4)> {
    let mut rng = Rng::new(32);
    (0..100)
        .map(|_| {
            let eye = rng.vec3(-5.0, 5.0);
            let view = Mat4::look_at_rh(eye, rng.vec3(-1.0, 1.0), Vec3::Y);
            (
                view,
                reference::householder(rng.unit(), rng.vec3(-1.0, 1.0)),
            )
        })
        .collect()
}

/// Inputs of task 3c: a point and a plane a texel (planes of unit normals).
pub fn clip_cases() -> (Vec<f32>, Vec<f32>) {
    let mut rng = Rng::new(33);
    let (mut points, mut planes) = (vec![], vec![]);
    for _ in 0..64 * 64 {
        points.extend(rng.vec3(-3.0, 3.0).extend(1.0).to_array());
        planes.extend(rng.unit().extend(rng.range(-2.0, 2.0)).to_array());
    }
    (points, planes)
}

fn flat16(m: Mat4) -> [f32; 16] {
    m.to_cols_array()
}

/// Runs `probe` with `side`'s tasks. The scene probes use `solution`'s GLSL while
/// `side`'s is still marked `#pragma labs_todo` (task 3c is graded on its own).
pub fn run(
    probe: &str,
    side: &dyn Tasks,
    solution: &dyn Tasks,
    gl: Option<&Context>,
    dir: &Path,
) -> Result<Record, Failure> {
    let mut r = Record::on(gl);
    match probe {
        "reflection" => {
            let out = catch(|| {
                plane_cases()
                    .into_iter()
                    .flat_map(|(n, p)| {
                        let f = side.reflection_by_frame(n, p);
                        let mut v = vec![f.is_some() as u8 as f32];
                        v.extend(flat16(f.unwrap_or(Mat4::ZERO)));
                        v.extend(flat16(side.reflection_direct(n, p)));
                        v
                    })
                    .collect()
            })?;
            r.put("matrices", out);
        }
        "reflected_view" => {
            let out = catch(|| {
                view_cases()
                    .into_iter()
                    .flat_map(|(v, m)| flat16(side.reflected_view(v, m)))
                    .collect()
            })?;
            r.put("views", out);
        }
        "clip_plane" => {
            let out = catch(|| {
                plane_cases()
                    .into_iter()
                    .flat_map(|(n, p)| side.clip_plane(n, p).to_array())
                    .collect()
            })?;
            r.put("planes", out);
        }
        "playground.counter" => {
            let gl = gl.ok_or_else(|| Failure::Error("playground.counter needs GL".into()))?;
            let state = catch(|| side.coverage_counter())?;
            let (quads, copies) = super::playground::counter_quads();
            let draws: Vec<_> = quads
                .iter()
                .map(|&(lo, hi, d)| state.draw((lo, hi), d))
                .collect();
            let size = super::playground::COUNTER_SIZE;
            let counts = super::playground::render(gl, &draws, size)?;
            let full = (glam::Vec2::splat(-1.0), glam::Vec2::splat(1.0));
            let many: Vec<_> = (0..copies)
                .map(|i| state.draw(full, 0.5 - 0.001 * i as f32))
                .collect();
            let saturated = super::playground::render(gl, &many, size)?;
            r.put("counts", counts.pixels().map(|p| p[0] as f32).collect());
            r.put(
                "many",
                vec![saturated.get_pixel(size.0 / 2, size.1 / 2)[0] as f32],
            );
        }
        "clip_distance" => {
            let gl = gl.ok_or_else(|| Failure::Error("clip_distance needs GL".into()))?;
            let (points, planes) = clip_cases();
            let out = crate::core::table::table_probe(
                gl,
                side.glsl_dir(),
                "planar_mirror/clip_probe.frag",
                "mirror_clip_distance",
                &[("u_points", points), ("u_planes", planes)],
                |_| {},
            )?;
            r.put("distances", out.chunks(3).map(|c| c[0]).collect());
        }
        _ => {
            let (kind, name) = probe
                .split_once('.')
                .ok_or_else(|| Failure::Error(format!("no probe `{probe}`")))?;
            let gl = gl.ok_or_else(|| Failure::Error(format!("{probe} needs GL")))?;
            let s =
                scene::scene(name).ok_or_else(|| Failure::Error(format!("no scene `{name}`")))?;
            let mut gpu = GpuScene::new(gl, side.glsl_dir(), &s)?;
            if !gpu.todos.is_empty() {
                r.notes.insert(
                    "glsl".into(),
                    format!("drawn with the solution's mirror_clip_distance: yours is still marked `#pragma labs_todo` ({})", crate::core::preprocess::list_todos(&gpu.todos)),
                );
                gpu = GpuScene::new(gl, solution.glsl_dir(), &s)?;
            }
            match kind {
                "stencil" => {
                    let hybrid = super::WithSequence {
                        matrices: solution,
                        sequence: side,
                    };
                    let f = passes::frame(gl, &hybrid, &gpu, &s, IMAGE_SIZE, Mode::Probe, true)?;
                    let stencil = f.stencil_at_reflection.ok_or_else(|| {
                        Failure::Error("passes.reflected_scene() was never called".into())
                    })?;
                    r.put_image(dir, "stencil", stencil)?;
                    r.put_image(dir, "probe", f.image)?;
                    // The mirror's coverage, drawn by the framework alone.
                    let mask = reference::coverage(gl, &s, IMAGE_SIZE)?;
                    let cover = image::GrayImage::from_raw(
                        IMAGE_SIZE.0,
                        IMAGE_SIZE.1,
                        mask.iter().map(|&m| m as u8 * 255).collect(),
                    )
                    .expect("sized");
                    r.put_image(dir, "coverage", cover)?;
                    r.notes.insert("state_left".into(), f.state_left.join("; "));
                }
                "image" => {
                    let f = passes::frame(gl, side, &gpu, &s, IMAGE_SIZE, Mode::Normal, false)?;
                    r.put_image(dir, "image", f.image)?;
                    let (cpu, _) = reference::frame(gl, &s, IMAGE_SIZE)?;
                    r.put_image(dir, "cpu", cpu)?;
                    r.notes.insert("state_left".into(), f.state_left.join("; "));
                    r.notes
                        .insert("reflected_state".into(), f.reflected_state.join("; "));
                    let c = f.counts;
                    r.put(
                        "draws",
                        vec![
                            c.mirror_polygon as f32,
                            c.reflected as f32,
                            c.surface as f32,
                            c.scene as f32,
                        ],
                    );
                }
                _ => return Err(Failure::Error(format!("no probe `{probe}`"))),
            }
        }
    }
    Ok(r)
}
