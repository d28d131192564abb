//! `labs bench normal_map_generation`: height image to normal map in megapixels per
//! second (1 and all threads, the given loop against the row-optimised one, and a
//! plain read-and-write pass as the memory-bandwidth yardstick); the bake in rays
//! per second, and its error against the analytic normals as the high-poly is
//! refined: time against error; the whole chain of `labs bake` on the scan
//! (`bench_chain`).

use super::{
    bake, fused, grade, height, meshes, probes, truth, HeightField, HeightParams, Kernel,
    NormalMapGeneration, Tasks,
};
use crate::cpu::Bvh;
use crate::labs::normal_mapping as nm;
use crate::plot::{Plot, Series, PALETTE};
use crate::progress::Progress;
use crate::table::Table;
use crate::timing::median_time;
use crate::{Context, Result};
use glam::Vec3;
use std::path::Path;
use std::time::Instant;

/// The side's tasks with the trait's given `normal_rows` (task 1d) instead of
/// theirs: a mixture that owns every task but that one.
fn given_loop(tasks: &dyn Tasks, run: impl FnOnce(&dyn Tasks)) {
    let own = crate::lab::names(super::RUST_TASKS);
    run(&crate::lab::Mixed {
        side: tasks,
        solution: tasks,
        own: &own,
    })
}

/// brick.png tiled to `size`² (it wraps: the photo is not seamless, which the
/// timing does not mind).
fn tiled_brick(size: usize) -> Result<HeightField> {
    let b = height::load(&crate::assets::asset("textures/brick.png"))?.field;
    let data = (0..size * size)
        .map(|i| b.get(i % size % b.width, i / size % b.height))
        .collect();
    Ok(HeightField {
        width: size,
        height: size,
        data,
    })
}

/// The yardstick: read each height, write a normal, on `threads` threads, with
/// nothing computed: 16 bytes a texel, as the normal map moves.
fn stream(h: &HeightField, threads: usize) -> Vec<Vec3> {
    let mut out = vec![Vec3::ZERO; h.data.len()];
    let band = h.height.div_ceil(threads * 4) * h.width;
    let _ = crate::work::parallel(
        out.chunks_mut(band).zip(h.data.chunks(band)),
        threads,
        |(o, i)| {
            for (o, &v) in o.iter_mut().zip(i) {
                *o = Vec3::new(v, v, 1.0);
            }
        },
    );
    out
}

/// The yardstick of the RGBA8 map: read each height, write 4 bytes.
fn stream_rgba8(h: &HeightField, threads: usize) -> Vec<u8> {
    let mut out = vec![0u8; h.data.len() * 4];
    let band = h.height.div_ceil(threads * 4) * h.width;
    let _ = crate::work::parallel(
        out.chunks_mut(band * 4).zip(h.data.chunks(band)),
        threads,
        |(o, i)| {
            for (o, &v) in o.chunks_exact_mut(4).zip(i) {
                o.copy_from_slice(&[(v * 255.0) as u8, 0, 255, 255]);
            }
        },
    );
    out
}

/// What the height benchmark times, by name.
const METHODS: [&str; 7] = [
    "solution",
    "read_write_only",
    "solution_rgba8",
    "read_write_only_rgba8",
    "given_loop",
    "fused_rgba8",
    "fused_rgba8_central",
];

/// The memory traffic of a method: a 4-byte height in, a 12-byte normal or a
/// 4-byte texel out.
fn bytes_per_texel(method: &str) -> f64 {
    if method.ends_with("rgba8") {
        8.0
    } else {
        16.0
    }
}

pub struct HeightRow {
    pub size: usize,
    pub threads: usize,
    pub method: &'static str,
    pub seconds: f64,
}

fn height_rows(tasks: &dyn Tasks, threads: &[usize]) -> Result<Vec<HeightRow>> {
    let mut rows = vec![];
    let p = HeightParams::default();
    for size in [512, 1024, 2048, 4096] {
        let f = tiled_brick(size)?;
        let runs = if size >= 4096 { 5 } else { 9 };
        for &t in threads {
            eprintln!("  height to normals, {size}², {t} thread(s)");
            let mut time = |method, f: &mut dyn FnMut()| {
                rows.push(HeightRow {
                    size,
                    threads: t,
                    method,
                    seconds: median_time(runs, f),
                })
            };
            time("solution", &mut || {
                std::hint::black_box(height::normal_map(tasks, &f, &p, t).ok());
            });
            time("solution_rgba8", &mut || {
                std::hint::black_box(height::normal_map_rgba8(tasks, &f, &p, t).ok());
            });
            time("read_write_only_rgba8", &mut || {
                std::hint::black_box(stream_rgba8(&f, t));
            });
            // `labs normal-map`'s path, its check against the side's tasks included.
            for (method, kernel) in [
                ("fused_rgba8", Kernel::Sobel),
                ("fused_rgba8_central", Kernel::Central),
            ] {
                let p = HeightParams { kernel, ..p };
                time(method, &mut || {
                    let made = fused::normal_map_rgba8(tasks, &f, &p, t);
                    assert!(made.as_ref().is_ok_and(|m| m.differed_at.is_none()));
                    std::hint::black_box(made.ok());
                });
            }
            given_loop(tasks, |given| {
                time("given_loop", &mut || {
                    std::hint::black_box(height::normal_map(given, &f, &p, t).ok());
                })
            });
            time("read_write_only", &mut || {
                std::hint::black_box(stream(&f, t));
            });
        }
    }
    Ok(rows)
}

pub struct BakeRow {
    pub high_triangles: usize,
    pub map: (u32, u32),
    pub threads: usize,
    pub bvh_s: f64,
    pub bake_s: f64,
    pub texels: usize,
    pub mean_deg: f64,
    pub p99_deg: f64,
}

fn bake_row(
    tasks: &dyn Tasks,
    frames: &dyn nm::Tasks,
    high_res: (u32, u32),
    map: (u32, u32),
    threads: usize,
) -> Result<BakeRow> {
    let sphere = meshes::BumpySphere::default();
    let high = sphere.mesh(high_res.0, high_res.1);
    let low = probes::with_tangents(crate::geometry::uv_sphere(64, 32), frames);
    let t0 = Instant::now();
    let bvh = Bvh::new(&high);
    let bvh_s = t0.elapsed().as_secs_f64();
    let settings = bake::BakeSettings {
        width: map.0,
        height: map.1,
        cage: 0.1,
        dilation: 4,
        threads,
    };
    let progress = Progress::new("bake", (map.0 * map.1) as usize);
    let t0 = Instant::now();
    let b = bake::bake(tasks, &low, &high, &bvh, &settings, Some(&progress))?;
    let bake_s = t0.elapsed().as_secs_f64();
    progress.finish();
    let obj: Vec<f32> = b.object.iter().flat_map(|v| v.to_array()).collect();
    let (mean, p99, _) =
        grade::summary(grade::angles(&truth::truth(&b.rays, 0.1), &obj, &b.covered));
    Ok(BakeRow {
        high_triangles: high.indices.len(),
        map,
        threads,
        bvh_s,
        bake_s,
        texels: b.texels,
        mean_deg: mean,
        p99_deg: p99,
    })
}

/// `labs bench normal_map_generation`, on the solution's tasks.
pub fn run(lab: &NormalMapGeneration, gl: &Context, out: &Path) -> Result<()> {
    let (tasks, frames) = (lab.tasks.solution, lab.frames);
    let all = crate::work::threads();
    let threads: Vec<usize> = if all > 1 { vec![1, all] } else { vec![1] };
    let rows = height_rows(tasks, &threads)?;
    let mut height = Table::cpu(&[
        "size",
        "threads",
        "method",
        "seconds",
        "megapixels_per_second",
        "gigabytes_per_second",
    ]);
    for r in &rows {
        let px = (r.size * r.size) as f64;
        height.row(vec![
            r.size.to_string(),
            r.threads.to_string(),
            r.method.to_string(),
            format!("{:.6}", r.seconds),
            format!("{:.1}", px / r.seconds / 1e6),
            format!("{:.2}", px * bytes_per_texel(r.method) / r.seconds / 1e9),
        ]);
    }
    height.write_csv(&out.join("normal_map_generation_height.csv"))?;
    let mut series = vec![];
    // One curve a method, on every thread (the CSV has the single-thread runs too).
    let t = all;
    for (i, method) in METHODS.iter().enumerate() {
        series.push(Series {
            name: method.to_string(),
            color: PALETTE[i % PALETTE.len()],
            points: rows
                .iter()
                .filter(|r| r.method == *method && r.threads == t)
                .map(|r| (r.size as f64, (r.size * r.size) as f64 / r.seconds / 1e6))
                .collect(),
            line: true,
        });
    }
    Plot {
        title: format!("normal_map_generation: height to normal map, Sobel, {t} thread(s)"),
        x_label: "map side, texels".into(),
        y_label: "megapixels per second".into(),
        log_x: true,
        log_y: false,
        series,
    }
    .write(&out.join("normal_map_generation_height.png"), (720, 420))?;

    let mut bakes = vec![];
    for res in [(90, 45), (180, 90), (360, 180), (500, 250), (1000, 500)] {
        eprintln!(
            "  bake 512×256 from the bumpy sphere at {}×{}",
            res.0, res.1
        );
        bakes.push(bake_row(tasks, frames, res, (512, 256), all)?);
    }
    for &t in &threads {
        eprintln!("  bake 1024² from the bumpy sphere at 500×250, {t} thread(s)");
        bakes.push(bake_row(tasks, frames, (500, 250), (1024, 1024), t)?);
    }
    let mut bake = Table::cpu(&[
        "high_triangles",
        "map",
        "threads",
        "bvh_seconds",
        "bake_seconds",
        "texels",
        "rays_per_second",
        "mean_error_deg",
        "p99_error_deg",
    ]);
    for b in &bakes {
        bake.row(vec![
            b.high_triangles.to_string(),
            format!("{}x{}", b.map.0, b.map.1),
            b.threads.to_string(),
            format!("{:.4}", b.bvh_s),
            format!("{:.4}", b.bake_s),
            b.texels.to_string(),
            format!("{:.0}", 2.0 * b.texels as f64 / b.bake_s),
            format!("{:.5}", b.mean_deg),
            format!("{:.5}", b.p99_deg),
        ]);
    }
    bake.write_csv(&out.join("normal_map_generation_bake.csv"))?;
    let refine: Vec<&BakeRow> = bakes.iter().filter(|b| b.map == (512, 256)).collect();
    Plot {
        title:
            "normal_map_generation: bake 512x256, time against error as the high-poly is refined"
                .into(),
        x_label: "BVH build + bake, seconds".into(),
        y_label: "mean angle to the analytic normals, degrees".into(),
        log_x: true,
        log_y: false,
        series: vec![Series {
            name: "bumpy sphere, 3.2k to 1M triangles".into(),
            color: PALETTE[0],
            points: refine
                .iter()
                .map(|b| (b.bvh_s + b.bake_s, b.mean_deg))
                .collect(),
            line: true,
        }],
    }
    .write(&out.join("normal_map_generation_bake.png"), (720, 420))?;

    println!("normal_map_generation benchmark (CPU only; {all} thread(s) available)");
    println!("height to normals (Sobel, brick.png tiled), megapixels per second:");
    println!("(f32: float normals, 16 bytes a texel moved; rgba8: the 8-bit map, 8 bytes; r+w: the same bytes read and written with nothing computed; fused: labs normal-map's path, Sobel and central, its check included; ×: rgba8 r+w over fused Sobel)");
    println!(
        "{:>6} {:>7} {:>8} {:>8} {:>8} {:>8} {:>10} {:>9} {:>8} {:>9} {:>5}",
        "size",
        "threads",
        "f32",
        "f32 r+w",
        "rgba8",
        "rgba8 r+w",
        "given f32",
        "rgba8 ms",
        "fused",
        "fused c",
        "×"
    );
    for size in [512, 1024, 2048, 4096] {
        for &t in &threads {
            let get = |m: &str| {
                rows.iter()
                    .find(|r| r.size == size && r.threads == t && r.method == m)
                    .map_or(0.0, |r| r.seconds)
            };
            let mps = |s: f64| (size * size) as f64 / s / 1e6;
            println!(
                "{size:>6} {t:>7} {:>8.1} {:>8.1} {:>8.1} {:>9.1} {:>10.1} {:>9.1} {:>8.1} {:>9.1} {:>5.2}",
                mps(get("solution")),
                mps(get("read_write_only")),
                mps(get("solution_rgba8")),
                mps(get("read_write_only_rgba8")),
                mps(get("given_loop")),
                get("solution_rgba8") * 1e3,
                mps(get("fused_rgba8")),
                mps(get("fused_rgba8_central")),
                get("fused_rgba8") / get("read_write_only_rgba8"),
            );
        }
    }
    println!("bake (bumpy sphere onto a 64×32 UV sphere; 2 rays a texel):");
    print!("{}", bake.aligned());
    super::bench_chain::run(gl, tasks, frames, out)?;
    println!("wrote {}", out.display());
    Ok(())
}
