//! `labs bench normal_map_generation`, the chain's part: the scan baked onto its
//! own low-poly at three sizes and three cages, each stage timed; the misses, the
//! empty texels a mip-mapped lookup reads, and the picture's error (FLIP over the
//! pixels both cover) of the low-poly under its map against the high-poly under its
//! own normals, beside the same for the low-poly without a map and for the two
//! graded pairs (their blob and UV sphere, as the render bakes them).

use super::chain::{self, CageSize, ChainSettings};
use super::{bake, grade, meshes, render, Tasks};
use crate::camera::OrbitCamera;
use crate::geometry::remesh;
use crate::labs::normal_mapping as nm;
use crate::table::Table;
use crate::{Context, Result};
use std::path::Path;

/// The mip levels whose empty reads are counted.
const LEVELS: u32 = 6;

fn columns() -> Vec<String> {
    let mut c: Vec<String> = [
        "mesh",
        "low_triangles",
        "cage_units",
        "cage_over_error",
        "map",
        "simplify_s",
        "unwrap_s",
        "bvh_s",
        "bake_s",
        "dilate_s",
        "texels",
        "misses",
        "flip_baked",
        "flip_unmapped",
        "render_level",
    ]
    .map(String::from)
    .to_vec();
    c.extend((0..LEVELS).map(|l| format!("empty_reads_level{l}")));
    c
}

/// One row: `c`'s bake rendered against `high`'s picture.
fn row(
    gl: &Context,
    mesh: &str,
    c: &chain::Chained,
    high: &image::RgbaImage,
    atlas: bool,
) -> Result<Vec<String>> {
    let b = &c.baked;
    let map = super::height::to_rgba8(&b.tangent, b.width, b.height);
    let size = render::IMAGE_SIZE;
    let baked = render::render_mesh_wrapped(gl, &c.low, Some(&map), size, !atlas)?;
    let plain = render::render_mesh(gl, &c.low, None, size)?;
    let cam: OrbitCamera = render::camera();
    let view_proj = cam.projection(size.0 as f32 / size.1 as f32) * cam.view();
    let level = chain::render_level(&c.low, view_proj, size, (b.width as u32, b.height as u32));
    let time = |stage: &str| {
        c.seconds
            .iter()
            .find(|(s, _)| *s == stage)
            .map_or(String::new(), |(_, t)| format!("{t:.4}"))
    };
    let mut cells = vec![
        mesh.to_string(),
        c.low.indices.len().to_string(),
        format!("{:.5}", c.cage),
        c.error
            .map_or(String::new(), |e| format!("{:.1}", c.cage / e)),
        format!("{}x{}", b.width, b.height),
        time("simplify"),
        time("unwrap"),
        time("bvh"),
        time("bake"),
        time("dilate"),
        b.texels.to_string(),
        b.misses.to_string(),
        format!("{:.4}", grade::covered_flip(high, &baked).1.mean),
        format!("{:.4}", grade::covered_flip(high, &plain).1.mean),
        format!("{level:.2}"),
    ];
    let filled = chain::filled(b);
    cells.extend(
        chain::empty_reads(&filled, &b.covered, b.width, b.height, LEVELS)
            .iter()
            .map(usize::to_string),
    );
    Ok(cells)
}

/// The graded pairs as the render bakes them (512×256, 4 rounds), in the chain's shape.
fn graded_pair(
    tasks: &dyn Tasks,
    frames: &dyn nm::Tasks,
    name: &str,
) -> Result<(chain::Chained, meshes::Pair)> {
    let p = meshes::pair(name)?;
    let low = super::with_tangents(p.low.clone(), frames);
    let s = render::bake_settings(&p);
    let t0 = std::time::Instant::now();
    let bvh = crate::cpu::Bvh::new(&p.high);
    let bvh_s = t0.elapsed().as_secs_f64();
    let t0 = std::time::Instant::now();
    let baked = bake::bake(tasks, &low, &p.high, &bvh, &s, None)?;
    let c = chain::Chained {
        low,
        error: None,
        cage: p.cage,
        baked,
        seconds: vec![("bvh", bvh_s), ("bake", t0.elapsed().as_secs_f64())],
    };
    Ok((c, p))
}

pub fn run(gl: &Context, tasks: &dyn Tasks, frames: &dyn nm::Tasks, out: &Path) -> Result<()> {
    let names = columns();
    let mut table = Table::new(
        &gl.renderer,
        &names.iter().map(String::as_str).collect::<Vec<_>>(),
    );
    for name in meshes::PAIRS {
        eprintln!("  chain: the graded pair {name}");
        let (c, p) = graded_pair(tasks, frames, name)?;
        let high = render::render_mesh(gl, &p.high, None, render::IMAGE_SIZE)?;
        table.row(row(gl, name, &c, &high, false)?);
    }
    let high = meshes::scan_high()?;
    let high_picture = render::render_mesh(gl, &high, None, render::IMAGE_SIZE)?;
    // 3 %, 1 % and 0.3 % of the scan's 58,784 triangles.
    for triangles in [1764, 588, 176] {
        let error = remesh::simplify(&high, triangles)?.error;
        for k in [1.0, 2.0, chain::AUTO_CAGE, 5.0] {
            eprintln!(
                "  chain: scan onto {triangles} triangles, cage {k} × the simplifier's error"
            );
            let s = ChainSettings {
                triangles,
                cage: CageSize::Units(k * error),
                threads: crate::work::threads(),
                ..meshes::SCAN_CHAIN
            };
            let c = chain::run(tasks, frames, &high, None, &s, false)?;
            table.row(row(gl, meshes::SCAN, &c, &high_picture, true)?);
        }
    }
    table.write_csv(&out.join("normal_map_generation_chain.csv"))?;
    println!(
        "the whole chain (the scan simplified, unwrapped, baked into a 512² atlas through a cage; FLIP at {}x{} over the pixels both cover; GL renderer: {}):",
        render::IMAGE_SIZE.0,
        render::IMAGE_SIZE.1,
        gl.renderer
    );
    print!("{}", table.aligned());
    Ok(())
}
