//! `labs bench environment_mapping`: for each parameterisation and size, the
//! frame time and the error of the mirror sphere's picture against the exact one
//! (ray and sphere intersected on the CPU, the environment read at the exact
//! reflected direction); the error by the reflected vector's angle from the view
//! axis (where the sphere map's rim is); and the background drawn first or last.

use super::env;
use super::render::{self, Mapping, Prepared, Scene};
use super::{truth, EnvironmentMapping, Tasks};
use crate::envmap::sky::Drawn;
use crate::envmap::window::Code;
use crate::envmap::Environment;
use crate::envmap::Mode;
use crate::lab::{Lab, Side};
use crate::plot::{Plot, Series, PALETTE};
use crate::table::Table;
use crate::timing::{gl_frames, median};
use crate::{Context, Result};
use glam::{DVec3, Vec3};
use std::path::Path;

const SIZES: [u32; 7] = [16, 32, 64, 128, 256, 512, 1024];
const PICTURE: (u32, u32) = (512, 512);
/// Frames are timed larger, where llvmpipe's time is above its noise.
const TIMED: (u32, u32) = (1024, 1024);

/// The sphere's slices: fine enough that its facets' error stays well under the
/// maps' (the graded scenes' 64 add about half a level), and the graded one.
const FINE: u32 = 512;
const COARSE: u32 = 64;

/// The variants measured: every mapping per fragment on the fine sphere; the
/// cube and the sphere map per fragment and per vertex on the coarse one.
fn variants() -> Vec<(Mapping, bool, u32)> {
    let mut v: Vec<_> = Mapping::ALL.iter().map(|m| (*m, false, FINE)).collect();
    for m in [Mapping::Cube, Mapping::SphereMap] {
        v.extend([(m, false, COARSE), (m, true, COARSE)]);
    }
    v
}

fn variant_name((m, per_vertex, detail): (Mapping, bool, u32)) -> String {
    let coarse = if detail == COARSE {
        ", 64×32 sphere"
    } else {
        ""
    };
    let vertex = if per_vertex { " per vertex" } else { "" };
    format!("{}{vertex}{coarse}", m.name())
}

struct Measured {
    mean: f64,
    /// Mean error by the reflected vector's angle from the view axis, 10° bins.
    by_angle: Vec<(f64, usize)>,
}

/// The picture's error against the exact one, in 8-bit levels, inside the
/// silhouette (pixels whose 3×3 neighbourhood all hit the exact sphere).
fn measure(
    frame: &render::Frame,
    exact: &[Vec3],
    hit: &[Option<DVec3>],
    view: glam::Mat4,
) -> Measured {
    let (w, h) = (PICTURE.0 as i64, PICTURE.1 as i64);
    let inside =
        |x: i64, y: i64| x >= 0 && y >= 0 && x < w && y < h && hit[(y * w + x) as usize].is_some();
    let rot = glam::Mat3::from_mat4(view).as_dmat3();
    let (mut sum, mut count) = (0.0, 0usize);
    let mut by_angle = vec![(0.0, 0usize); 18];
    for y in 0..h {
        for x in 0..w {
            if !(-1..=1).all(|dy| (-1..=1).all(|dx| inside(x + dx, y + dy))) {
                continue;
            }
            let k = (y * w + x) as usize;
            let (want, got) = (
                crate::envmap::sky::display(exact[k]),
                crate::envmap::sky::display(frame.linear[k]),
            );
            let e = (0..3)
                .map(|c| (want[c] as f64 - got[c] as f64).abs())
                .sum::<f64>()
                / 3.0;
            sum += e;
            count += 1;
            let r_view = rot * hit[k].unwrap_or(DVec3::Z);
            let angle = r_view.angle_between(DVec3::Z).to_degrees();
            let bin = &mut by_angle[((angle / 10.0) as usize).min(17)];
            bin.0 += e;
            bin.1 += 1;
        }
    }
    Measured {
        mean: sum / count.max(1) as f64,
        by_angle,
    }
}

/// The columns of `environment_mapping.csv`: a scene's build and frame times and
/// its mean error against the exact reflection.
const COLUMNS: [&str; 9] = [
    "environment",
    "mapping",
    "per_vertex",
    "sphere_slices",
    "size",
    "texels",
    "build_ms",
    "frame_ms",
    "mean_error_levels",
];

/// `labs bench environment_mapping`, on the solution's tasks and GLSL.
pub fn run(lab: &EnvironmentMapping, gl: &Context, out: &Path) -> Result<()> {
    let (tasks, glsl) = (lab.tasks.solution, &lab.glsl(Side::Solution));
    let mut table = Table::new(&gl.renderer, &COLUMNS);
    let mut angles = Table::new(
        &gl.renderer,
        &[
            "environment",
            "mapping",
            "size",
            "angle_deg",
            "mean_error_levels",
            "pixels",
        ],
    );
    let total = crate::envmap::environment::NAMES.len() * variants().len() * SIZES.len();
    let progress = crate::progress::Progress::new("environment_mapping bench", total);
    let mut plots = vec![];
    let mut summary = vec![];
    for name in crate::envmap::environment::NAMES {
        let environment = Environment::named(name)?;
        let base = render::scene("sphere_cube").expect("scene exists");
        let (exact, hit) = truth::mirror_sphere(&environment, &base.camera, PICTURE, base.exposure);
        let mut by_variant: Vec<Series> = vec![];
        let mut by_time: Vec<Series> = vec![];
        let mut cube_under_one = None;
        let mut by_angle: Vec<Series> = vec![];
        for (vi, variant) in variants().into_iter().enumerate() {
            let mut points = vec![];
            let mut timed = vec![];
            for size in SIZES {
                progress.advance(1, &format!("{name} {} {size}", variant_name(variant)));
                let scene = Scene {
                    mapping: variant.0,
                    per_vertex: variant.1,
                    detail: variant.2,
                    environment: name,
                    size,
                    ..base.clone()
                };
                let start = std::time::Instant::now();
                let prepared = Prepared::new(gl, &Code::new(tasks, glsl, Mode::Probe), &scene)?;
                let build_ms = start.elapsed().as_secs_f64() * 1e3;
                let frame = prepared.render(gl, &scene.camera, PICTURE)?;
                let m = measure(&frame, &exact, &hit, scene.camera.view());
                let fb = crate::core::Framebuffer::new(gl, TIMED.0, TIMED.1, true)?;
                fb.bind();
                let times = gl_frames(gl, 9, 2, || {
                    prepared.draw(&scene.camera, 1.0, false);
                    Ok(())
                })?;
                let frame_ms = median(times.wall_ms);
                let texels = env::texels(variant.0, size);
                table.row(vec![
                    name.into(),
                    variant.0.name().into(),
                    variant.1.to_string(),
                    variant.2.to_string(),
                    size.to_string(),
                    texels.to_string(),
                    format!("{build_ms:.1}"),
                    format!("{frame_ms:.3}"),
                    format!("{:.3}", m.mean),
                ]);
                if size == 128 && variant.2 == FINE {
                    by_angle.push(Series {
                        name: variant_name(variant),
                        color: PALETTE[vi % PALETTE.len()],
                        points: m
                            .by_angle
                            .iter()
                            .enumerate()
                            .filter(|(_, (_, n))| *n > 0)
                            .map(|(b, (s, n))| ((b * 10 + 5) as f64, s / *n as f64))
                            .collect(),
                        line: true,
                    });
                    for (b, (s, n)) in m.by_angle.iter().enumerate() {
                        angles.row(vec![
                            name.into(),
                            variant.0.name().into(),
                            size.to_string(),
                            format!("{}", b * 10 + 5),
                            format!("{:.3}", s / (*n).max(1) as f64),
                            n.to_string(),
                        ]);
                    }
                }
                if variant == (Mapping::Cube, false, FINE)
                    && m.mean < 1.0
                    && cube_under_one.is_none()
                {
                    cube_under_one = Some(size);
                }
                points.push((texels as f64, m.mean));
                timed.push((frame_ms, m.mean));
            }
            let color = PALETTE[vi % PALETTE.len()];
            by_variant.push(Series {
                name: variant_name(variant),
                color,
                points,
                line: true,
            });
            by_time.push(Series {
                name: variant_name(variant),
                color,
                points: timed,
                line: false,
            });
        }
        summary.push(format!(
            "{name}: the cube map's mean error falls under one 8-bit level at {}",
            cube_under_one.map_or("no size measured".into(), |s| format!("{s}² texels a face"))
        ));
        summary.extend(equal_budget(name, &by_variant));
        summary.push(pareto(name, &by_variant));
        plots.push((
            format!("environment_mapping_{name}_angles.png"),
            Plot {
                title: format!("environment_mapping ({name}): error by direction, maps of 128"),
                x_label: "angle of r from the view axis, degrees (180: behind the sphere, the sphere map's rim)".into(),
                y_label: "mean error, 8-bit levels".into(),
                log_x: false,
                log_y: false,
                series: std::mem::take(&mut by_angle),
            },
        ));
        plots.push((
            format!("environment_mapping_{name}_memory.png"),
            Plot {
                title: format!("environment_mapping ({name}): error against texels"),
                x_label: "texels stored".into(),
                y_label: "mean error, 8-bit levels".into(),
                log_x: true,
                log_y: true,
                series: by_variant,
            },
        ));
        plots.push((
            format!("environment_mapping_{name}_time.png"),
            Plot {
                title: format!("environment_mapping ({name}): error against frame time"),
                x_label: "frame ms (1024², glFinish to glFinish)".into(),
                y_label: "mean error, 8-bit levels".into(),
                log_x: false,
                log_y: true,
                series: by_time,
            },
        ));
    }
    progress.finish();
    let background = background_order(gl, tasks, glsl)?;
    table.write_csv(&out.join("environment_mapping.csv"))?;
    angles.write_csv(&out.join("environment_mapping_angles.csv"))?;
    background.write_csv(&out.join("environment_mapping_background.csv"))?;
    for (file, plot) in &plots {
        plot.write(&out.join(file), (760, 460))?;
    }
    let tables = [&table, &background];
    crate::table::print_report("environment_mapping", &gl.renderer, &tables, &summary, out);
    Ok(())
}

/// In words, for each texel budget of a cube map's sizes: which variant per
/// fragment has the lowest error within that many texels.
fn equal_budget(env: &str, series: &[Series]) -> Vec<String> {
    SIZES
        .iter()
        .map(|s| env::texels(Mapping::Cube, *s) as f64)
        .filter_map(|budget| {
            let best = series
                .iter()
                .filter(|s| !s.name.contains("per vertex") && !s.name.contains("64×32"))
                .filter_map(|s| {
                    s.points
                        .iter()
                        .filter(|(t, _)| *t <= budget)
                        .map(|p| p.1)
                        .min_by(f64::total_cmp)
                        .map(|e| (s.name.clone(), e))
                })
                .min_by(|a, b| a.1.total_cmp(&b.1))?;
            Some(format!(
                "{env}: within {budget} texels the lowest error is {}'s, {:.3} levels",
                best.0, best.1
            ))
        })
        .collect()
}

/// The Pareto front of error against texels, per fragment on the fine sphere, in
/// words: the points no other point beats on both.
fn pareto(env: &str, series: &[Series]) -> String {
    let points: Vec<(f64, f64, &str)> = series
        .iter()
        .filter(|s| !s.name.contains("per vertex") && !s.name.contains("64×32"))
        .flat_map(|s| s.points.iter().map(move |p| (p.0, p.1, s.name.as_str())))
        .collect();
    let front: Vec<String> = crate::table::pareto_front(points)
        .into_iter()
        .map(|(texels, error, name)| format!("{name} at {texels} texels ({error:.3})"))
        .collect();
    format!(
        "{env}: Pareto front of error against texels: {}",
        front.join(", ")
    )
}

/// The background drawn last on the far plane (LEQUAL: covered pixels are not
/// shaded) against first everywhere, and the object alone as the baseline, with
/// the sphere filling most of a 1024² frame.
fn background_order(gl: &crate::Context, tasks: &dyn Tasks, glsl: &Path) -> Result<Table> {
    let mut scene = render::scene("sphere_cube").expect("scene exists");
    scene.camera.distance = 1.5;
    let prepared = Prepared::new(gl, &Code::new(tasks, glsl, Mode::Probe), &scene)?;
    let size = 1024;
    let fb = crate::core::Framebuffer::new(gl, size, size, true)?;
    fb.bind();
    let mut t = Table::new(
        &gl.describe(),
        &["order", "frame_ms", "ratio_to_object_alone"],
    );
    let time = |order: Option<bool>| -> Result<f64> {
        let times = gl_frames(gl, 9, 2, || {
            match order {
                Some(first) => prepared.draw(&scene.camera, 1.0, first),
                None => prepared.draw_object_only(&scene.camera, 1.0),
            }
            Ok(())
        })?;
        Ok(median(times.wall_ms))
    };
    let alone = time(None)?;
    for (name, order) in [
        ("object alone (baseline)", None),
        ("background last, LEQUAL", Some(false)),
        ("background first, everywhere", Some(true)),
    ] {
        let ms = if order.is_none() { alone } else { time(order)? };
        t.row(vec![
            name.into(),
            format!("{ms:.3}"),
            format!("{:.3}", ms / alone),
        ]);
    }
    Ok(t)
}
