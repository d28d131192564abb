//! `labs bench normal_mapping`: the lecture's tangent frames against MikkTSpace
//! (angular difference and triangles per second), and the frame time of the
//! normal-mapped material against the plain one (what the `#define` skips).

use super::{render, NormalMapping, Tasks};
use crate::geometry::{self, MeshData};
use crate::lab::{Lab, Side};
use crate::plot::{Plot, Series, PALETTE};
use crate::table::Table;
use crate::tangent_space::frames as tangents;
use crate::timing::median_time;
use crate::{Context, Result};
use std::path::Path;

/// The meshes measured: the lab's own, fine enough that timings are above noise,
/// and one with jittered vertices where the two methods' weightings differ.
fn meshes() -> Vec<(&'static str, MeshData)> {
    let mut jittered = geometry::torus(1.0, 0.35, 256, 96);
    let mut rng = crate::rng::Rng::new(11);
    for p in &mut jittered.positions {
        *p += rng.vec3(-0.004, 0.004);
    }
    vec![
        ("uv_sphere", geometry::uv_sphere(256, 128)),
        ("mirrored_sphere", geometry::mirrored_sphere(256, 128)),
        ("torus", geometry::torus(1.0, 0.35, 256, 96)),
        ("jittered_torus", jittered),
    ]
}

pub struct TangentRow {
    pub mesh: &'static str,
    pub triangles: usize,
    pub lecture_s: f64,
    pub mikktspace_s: f64,
    pub median_deg: f32,
    pub p99_deg: f32,
    pub max_deg: f32,
    pub handedness_mismatch: usize,
}

pub fn tangent_rows(tasks: &dyn Tasks, runs: usize) -> Vec<TangentRow> {
    meshes()
        .into_iter()
        .map(|(name, mesh)| {
            eprintln!("  tangents on {name} ({} triangles)", mesh.indices.len());
            let ours = tangents::build(tasks, &mesh);
            let mikk = tangents::mikktspace(&mesh);
            let mut angles: Vec<f32> = Vec::new();
            let mut mismatch = 0;
            for (a, b) in ours.tangents.iter().zip(&mikk) {
                if let Some(b) = b {
                    let d = a
                        .truncate()
                        .normalize()
                        .dot(b.truncate().normalize())
                        .clamp(-1.0, 1.0);
                    angles.push(d.acos().to_degrees());
                    mismatch += (a.w != b.w) as usize;
                }
            }
            angles.sort_by(f32::total_cmp);
            let q = |f: f64| angles[((angles.len() - 1) as f64 * f) as usize];
            TangentRow {
                mesh: name,
                triangles: mesh.indices.len(),
                lecture_s: median_time(runs, || {
                    drop(std::hint::black_box(tangents::build(tasks, &mesh)))
                }),
                mikktspace_s: median_time(runs, || {
                    drop(std::hint::black_box(tangents::mikktspace(&mesh)))
                }),
                median_deg: q(0.5),
                p99_deg: q(0.99),
                max_deg: *angles.last().unwrap_or(&0.0),
                handedness_mismatch: mismatch,
            }
        })
        .collect()
}

/// Median frame time (glFinish to glFinish) of a scene drawn `frames` times.
fn frame_time(
    gl: &crate::Context,
    tasks: &dyn Tasks,
    glsl: &Path,
    scene: &render::Scene,
    size: (u32, u32),
    frames: usize,
) -> Result<f64> {
    use glow::HasContext;
    let prepared = render::Prepared::new(gl, tasks, glsl, scene, true)?;
    let fb = crate::core::Framebuffer::new(gl, size.0, size.1, false)?;
    fb.bind();
    let aspect = size.0 as f32 / size.1 as f32;
    // SAFETY: glFinish on the current context.
    unsafe { gl.finish() };
    Ok(median_time(frames, || {
        prepared.draw(gl, &scene.camera, scene.light, aspect);
        unsafe { gl.finish() };
    }))
}

/// `labs bench normal_mapping`, on the solution's tasks and GLSL.
pub fn run(lab: &NormalMapping, gl: &Context, out: &Path) -> Result<()> {
    let (tasks, glsl) = (lab.tasks.solution, &lab.glsl(Side::Solution));
    let rows = tangent_rows(tasks, 7);
    let mut tangents = Table::cpu(&[
        "mesh",
        "triangles",
        "method",
        "seconds",
        "triangles_per_second",
        "angle_median_deg",
        "angle_p99_deg",
        "angle_max_deg",
        "handedness_mismatch",
    ]);
    for r in &rows {
        let per_second = |s: f64| format!("{:.0}", r.triangles as f64 / s);
        tangents.row(vec![
            r.mesh.to_string(),
            r.triangles.to_string(),
            "lecture".into(),
            format!("{:.6}", r.lecture_s),
            per_second(r.lecture_s),
            format!("{:.4}", r.median_deg),
            format!("{:.4}", r.p99_deg),
            format!("{:.4}", r.max_deg),
            r.handedness_mismatch.to_string(),
        ]);
        tangents.row(vec![
            r.mesh.to_string(),
            r.triangles.to_string(),
            "mikktspace".into(),
            format!("{:.6}", r.mikktspace_s),
            per_second(r.mikktspace_s),
            "0".into(),
            "0".into(),
            "0".into(),
            "0".into(),
        ]);
    }
    tangents.write_csv(&out.join("normal_mapping_tangents.csv"))?;
    let plot = Plot {
        title: "normal_mapping: tangent frames, time against angle to MikkTSpace (p99)".into(),
        x_label: "milliseconds per mesh".into(),
        y_label: "p99 angle, degrees".into(),
        log_x: true,
        log_y: false,
        series: vec![
            Series {
                name: "lecture".into(),
                color: PALETTE[0],
                points: rows
                    .iter()
                    .map(|r| (r.lecture_s * 1e3, r.p99_deg as f64))
                    .collect(),
                line: false,
            },
            Series {
                name: "mikktspace".into(),
                color: PALETTE[1],
                points: rows.iter().map(|r| (r.mikktspace_s * 1e3, 0.0)).collect(),
                line: false,
            },
        ],
    };
    plot.write(&out.join("normal_mapping_tangents.png"), (720, 420))?;

    eprintln!("  frame times (headless)");
    let mut frames = Table::new(
        &gl.renderer,
        &["scene", "material", "size", "median_frame_ms"],
    );
    for material in [render::Material::Plain, render::Material::Bricks] {
        let scene = render::scene("sphere_plane", Some(material)).expect("scene exists");
        let t = frame_time(gl, tasks, glsl, &scene, (1024, 1024), 15)?;
        frames.row(vec![
            "sphere_plane".into(),
            format!("{material:?}"),
            "1024x1024".into(),
            format!("{:.3}", t * 1e3),
        ]);
    }
    frames.write_csv(&out.join("normal_mapping_frames.csv"))?;

    println!(
        "normal_mapping benchmark (CPU: tangent frames; GL renderer: {})",
        gl.renderer
    );
    print!("{}", tangents.aligned());
    for r in &rows {
        println!(
            "{}: the lecture's frames {:.1}× as fast as MikkTSpace",
            r.mesh,
            r.mikktspace_s / r.lecture_s
        );
    }
    print!("{}", frames.aligned());
    println!("wrote {}", out.display());
    Ok(())
}
