//! `labs bench relief_mapping`: every variant's frame time against its error.
//! The searching variants at 4 to 128 layers, displacement at tessellation levels
//! 1 to 64; for parallax occlusion also without the angle-adapted layers and
//! without the early exit, and displacement without its culling of the patches
//! out of view, to measure what each saves. Error: the texture coordinates
//! against the ray-traced surface (texels) and FLIP of the picture against the
//! ray-traced picture. Writes a CSV and a plot of each error against time.

use super::gpu::{GpuLab, Output};
use super::maps::Maps;
use super::scene::{self, Scene};
use super::truth::{self, Truth};
use super::{ReliefMapping, Settings, Variant};
use crate::core::Framebuffer;
use crate::lab::{Lab, Side};
use crate::labs::normal_mapping as nm;
use crate::plot::{Plot, Series, PALETTE};
use crate::table::Table;
use crate::{err, Context, Result};
use glow::HasContext;
use std::path::Path;

pub const SIZE: (u32, u32) = (640, 480);
/// Frames timed a round, and rounds.
const FRAMES: usize = 7;
const ROUNDS: usize = 3;
const WARM_UP: usize = 2;
pub const LAYERS: [f32; 6] = [4.0, 8.0, 16.0, 32.0, 64.0, 128.0];
pub const LEVELS: [f32; 7] = [1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0];
/// The scenes measured: the flat bricks, then the curved ones.
pub const SCENES: [&str; 3] = ["bricks", "sphere", "cylinder"];
/// Pixels from the true silhouette counted as near it.
pub const SILHOUETTE_BAND: i32 = 3;
/// One measured configuration.
#[derive(Debug, Clone)]
pub struct Point {
    /// The curve it belongs to.
    pub series: &'static str,
    pub variant: Variant,
    pub settings: Settings,
    pub wall_ms: f64,
    pub query_ms: f64,
    pub uv: truth::UvError,
    /// The same within [`SILHOUETTE_BAND`] pixels of the true silhouette, with
    /// the pixels drawn where the surface is not (or not drawn where it is).
    pub silhouette: truth::UvError,
    /// The shading normal against the true surface's: (mean, 95th percentile), degrees.
    pub normal_deg: (f64, f64),
    pub flip_mean: f32,
}

/// The curves: (name, variant, settings for a layer count or level `n`).
type Curve = (&'static str, Variant, fn(f32, Settings) -> Settings);

fn curves() -> Vec<Curve> {
    // Tatarchuk's range: a quarter of the layers when looking straight on.
    fn adapted(n: f32, s: Settings) -> Settings {
        Settings {
            min_layers: (n / 4.0).max(1.0),
            max_layers: n,
            ..s
        }
    }
    fn fixed(n: f32, s: Settings) -> Settings {
        Settings {
            min_layers: n,
            max_layers: n,
            ..s
        }
    }
    fn no_exit(n: f32, s: Settings) -> Settings {
        Settings {
            baseline: true,
            ..adapted(n, s)
        }
    }
    fn level(n: f32, s: Settings) -> Settings {
        Settings { tess_level: n, ..s }
    }
    fn level_no_culling(n: f32, s: Settings) -> Settings {
        Settings {
            baseline: true,
            ..level(n, s)
        }
    }
    fn once(_: f32, s: Settings) -> Settings {
        s
    }
    vec![
        ("normal_map", Variant::NormalMap, once),
        ("bump", Variant::Bump, once),
        ("parallax", Variant::Parallax, once),
        ("parallax_limited", Variant::ParallaxLimited, once),
        ("steep", Variant::Steep, adapted),
        ("occlusion", Variant::Occlusion, adapted),
        ("occlusion_fixed_layers", Variant::Occlusion, fixed),
        ("occlusion_no_early_exit", Variant::Occlusion, no_exit),
        ("relief", Variant::Relief, adapted),
        ("displacement", Variant::Displacement, level),
        (
            "displacement_no_culling",
            Variant::Displacement,
            level_no_culling,
        ),
    ]
}

/// `frames` frame times of `v` (see [`crate::timing::gl_frames`]).
fn time(
    gl: &Context,
    lab: &mut GpuLab,
    v: Variant,
    s: &Scene,
    settings: &Settings,
    frames: usize,
) -> Result<crate::timing::FrameTimes> {
    let fb = Framebuffer::new(gl, SIZE.0, SIZE.1, false)?;
    fb.bind();
    let times = crate::timing::gl_frames(gl, frames, WARM_UP, || {
        Ok(lab.draw(v, s, settings, SIZE, Output::Color)?)
    });
    // SAFETY: back to the default framebuffer.
    unsafe { gl.bind_framebuffer(glow::FRAMEBUFFER, None) };
    times
}

/// The errors of one configuration; its times are filled in by the rounds.
fn errors(
    lab: &mut GpuLab,
    truth: &Truth,
    band: &[bool],
    s: &Scene,
    curve: &Curve,
    n: f32,
) -> Result<Point> {
    let (series, v, f) = *curve;
    let settings = f(n, super::probes::settings(s));
    let got = lab.render_uv(v, s, &settings, SIZE)?;
    let uv = truth::uv_error(truth, &got);
    let silhouette = truth::uv_error_where(truth, &got, |i| band[i]);
    let normal = truth::normal_error(truth, &lab.render_normals(v, s, &settings, SIZE)?);
    let img = lab.render(v, s, &settings, SIZE)?;
    let flip_mean = crate::compare::flip(&truth.image, &img).0.mean;
    Ok(Point {
        series,
        variant: v,
        settings,
        wall_ms: 0.0,
        query_ms: 0.0,
        uv,
        silhouette,
        normal_deg: normal,
        flip_mean,
    })
}

/// Every configuration of the benchmark on scene `name`, with a progress bar.
/// The frames are timed in [`ROUNDS`] rounds over all the configurations, so that
/// a slow minute of the machine spreads over all of them instead of biasing one.
pub fn measure_all(
    gl: &Context,
    glsl: &Path,
    frames: &dyn nm::Tasks,
    name: &str,
) -> Result<Vec<Point>> {
    let s = scene::scene(name).ok_or_else(|| err!("no scene {name}"))?;
    let maps = Maps::new(s.map);
    let truth = truth::trace(&maps, &s, SIZE, frames);
    let band = truth::silhouette_band(&truth, SILHOUETTE_BAND);
    let mut lab = GpuLab::new(gl, glsl, &maps, s.scale, frames)?;
    let jobs: Vec<(Curve, f32)> = curves()
        .into_iter()
        .filter(|c| !s.shape.curved() || main_curve(c))
        .flat_map(|c| {
            let ns: Vec<f32> = if c.0 == "displacement_no_culling" {
                // The baseline's frames take seconds from level 32 on.
                LEVELS[..5].to_vec()
            } else if c.1 == Variant::Displacement {
                LEVELS.to_vec()
            } else if c.1.searches() {
                LAYERS.to_vec()
            } else {
                vec![0.0]
            };
            ns.into_iter().map(move |n| (c, n))
        })
        .collect();
    let progress = crate::progress::Progress::new(
        &format!("relief_mapping bench, {name}"),
        jobs.len() * (ROUNDS + 1),
    );
    let mut points = vec![];
    for (c, n) in &jobs {
        points.push(errors(&mut lab, &truth, &band, &s, c, *n)?);
        progress.advance(1, c.0);
    }
    let mut times = vec![(vec![], vec![]); jobs.len()];
    for _ in 0..ROUNDS {
        for (p, (wall, query)) in points.iter().zip(&mut times) {
            // Configurations slower than 100 ms a frame get fewer frames a round.
            let slow = wall.first().is_some_and(|&ms: &f64| ms > 100.0);
            let frames = if slow { 2 } else { FRAMES };
            let t = time(gl, &mut lab, p.variant, &s, &p.settings, frames)?;
            wall.extend(t.wall_ms);
            query.extend(t.query_ms);
            progress.advance(1, p.series);
        }
    }
    progress.finish();
    for (p, (wall, query)) in points.iter_mut().zip(times) {
        p.wall_ms = crate::timing::median(wall);
        p.query_ms = crate::timing::median(query);
    }
    Ok(points)
}

/// The layer count or tessellation level a point was measured at.
fn parameter(p: &Point) -> String {
    match p.variant {
        Variant::Displacement => format!("{}", p.settings.tess_level),
        v if v.searches() => format!("{}", p.settings.max_layers),
        _ => String::new(),
    }
}

/// `labs bench relief_mapping` on the solution's GLSL: every scene of [`SCENES`],
/// a CSV and two plots each, and what the curved scenes cost each variant.
pub fn run(lab: &ReliefMapping, gl: &Context, out: &Path) -> Result<()> {
    let (glsl, frames) = (&lab.glsl(Side::Solution), lab.frames);
    let mut all = vec![];
    for name in SCENES {
        let points = measure_all(gl, glsl, frames, name)?;
        report(&gl.renderer, name, &points, out)?;
        all.push((name, points));
    }
    for line in curvature_cost(&all) {
        println!("{line}");
    }
    println!("wrote {}", out.display());
    Ok(())
}

/// The file of scene `name`'s results: the flat bricks' keeps its old name.
fn file(name: &str, suffix: &str) -> String {
    if name == "bricks" {
        format!("relief_mapping_pareto{suffix}")
    } else {
        format!("relief_mapping_pareto_{name}{suffix}")
    }
}

/// One scene's CSV, plots, console table and summary.
fn report(renderer: &str, name: &str, points: &[Point], out: &Path) -> Result<()> {
    let mut table = Table::new(
        renderer,
        &[
            "series",
            "variant",
            "max_layers_or_level",
            "min_layers",
            "skip",
            "size",
            "median_wall_ms",
            "median_query_ms",
            "uv_error_mean_texels",
            "uv_error_p95_texels",
            "uv_error_max_texels",
            "normal_error_mean_deg",
            "normal_error_p95_deg",
            "flip_mean",
            "scene",
            "silhouette_uv_error_mean_texels",
            "silhouette_coverage_mismatch",
            "coverage_mismatch",
        ],
    );
    for p in points {
        table.row(vec![
            p.series.to_string(),
            p.variant.name().into(),
            parameter(p),
            if p.variant.searches() {
                p.settings.min_layers.to_string()
            } else {
                String::new()
            },
            (!p.settings.baseline).to_string(),
            format!("{}x{}", SIZE.0, SIZE.1),
            format!("{:.3}", p.wall_ms),
            format!("{:.3}", p.query_ms),
            format!("{:.4}", p.uv.mean),
            format!("{:.4}", p.uv.p95),
            format!("{:.2}", p.uv.max),
            format!("{:.3}", p.normal_deg.0),
            format!("{:.3}", p.normal_deg.1),
            format!("{:.4}", p.flip_mean),
            name.to_string(),
            format!("{:.4}", p.silhouette.mean),
            p.silhouette.coverage_mismatch.to_string(),
            p.uv.coverage_mismatch.to_string(),
        ]);
    }
    table.write_csv(&out.join(file(name, ".csv")))?;
    // Error against time, one curve a series: the texture coordinates' error
    // (texels), then the picture's FLIP against the ray-traced picture.
    type Metric = fn(&Point) -> f64;
    let plots: [(&str, &str, Metric); 2] = [
        ("", "mean uv error, texels", |p| p.uv.mean),
        ("_flip", "FLIP mean, against the truth", |p| {
            p.flip_mean as f64
        }),
    ];
    for (suffix, y_label, metric) in plots {
        let series = curves()
            .iter()
            .enumerate()
            .map(|(i, c)| Series {
                name: c.0.to_string(),
                color: PALETTE[i % PALETTE.len()],
                points: points
                    .iter()
                    .filter(|p| p.series == c.0)
                    .map(|p| (p.wall_ms, metric(p).max(1e-4)))
                    .collect(),
                line: true,
            })
            .filter(|s| !s.points.is_empty())
            .collect();
        Plot {
            title: format!(
                "relief_mapping: error against time, {name}, {}x{}",
                SIZE.0, SIZE.1
            ),
            x_label: "median ms a frame (wall clock)".into(),
            y_label: y_label.into(),
            log_x: true,
            log_y: true,
            series,
        }
        .write(&out.join(file(name, &format!("{suffix}.png"))), (820, 520))?;
    }
    println!(
        "relief_mapping benchmark, scene {name} at {}x{}, GL renderer: {renderer}",
        SIZE.0, SIZE.1
    );
    print!(
        "{}",
        table.aligned_only(&[
            "series",
            "max_layers_or_level",
            "median_wall_ms",
            "uv_error_mean_texels",
            "uv_error_p95_texels",
            "silhouette_uv_error_mean_texels",
            "silhouette_coverage_mismatch",
            "flip_mean",
        ])
    );
    println!(
        "(wall clock: glFinish to glFinish; the timer query on llvmpipe times only the recording)"
    );
    for line in summary(points) {
        println!("{name}: {line}");
    }
    Ok(())
}

/// Whether `c` is a variant's own curve, named after it: those are also measured
/// on the curved scenes (the baselines and the fixed layers, which show what a
/// saving costs, are the flat scene's only).
fn main_curve(c: &Curve) -> bool {
    c.0 == c.1.name()
}

/// The most accurate point of `series`.
fn best<'a>(points: &'a [Point], series: &str) -> Option<&'a Point> {
    points
        .iter()
        .filter(|p| p.series == series)
        .min_by(|a, b| a.uv.mean.total_cmp(&b.uv.mean))
}

/// What the locally-flat assumption costs each variant: its best error on each
/// curved scene against its best on the flat bricks, and against displacement's,
/// which moves the surface itself, near the silhouette and everywhere.
pub fn curvature_cost(all: &[(&str, Vec<Point>)]) -> Vec<String> {
    let mut out = vec![];
    let Some((_, flat)) = all.iter().find(|(n, _)| *n == "bricks") else {
        return out;
    };
    for (name, points) in all.iter().filter(|(n, _)| *n != "bricks") {
        let Some(d) = best(points, "displacement") else {
            continue;
        };
        let fragment = curves()
            .into_iter()
            .filter(|c| main_curve(c) && c.1 != Variant::Displacement);
        for (series, _, _) in fragment {
            let (Some(p), Some(f)) = (best(points, series), best(flat, series)) else {
                continue;
            };
            out.push(format!(
                "{name}: {series} at best {:.3} texel (flat bricks {:.3}: {:.1}x), near the silhouette {:.3} texel and {} pixels drawn wrongly; displacement {:.3} texel, {:.3} near the silhouette, {} pixels",
                p.uv.mean,
                f.uv.mean,
                p.uv.mean / f.uv.mean.max(1e-9),
                p.silhouette.mean,
                p.silhouette.coverage_mismatch,
                d.uv.mean,
                d.silhouette.mean,
                d.silhouette.coverage_mismatch,
            ));
        }
    }
    out
}

/// The wall time `curve` needs for mean error `e`, interpolated log-log between
/// its points (errors fall as layers grow); `None` outside its range.
pub fn time_at_error(points: &[Point], curve: &str, e: f64) -> Option<f64> {
    let c: Vec<&Point> = points.iter().filter(|p| p.series == curve).collect();
    c.windows(2).find_map(|w| {
        let (a, b) = (w[0], w[1]);
        let (ea, eb) = (a.uv.mean.ln(), b.uv.mean.ln());
        let t = (e.ln() - ea) / (eb - ea);
        ((0.0..=1.0).contains(&t) && ea != eb)
            .then(|| (a.wall_ms.ln() + t * (b.wall_ms.ln() - a.wall_ms.ln())).exp())
    })
}

/// "30 % less time" or "7 % more time": `ms` against the baseline's.
fn change(ms: f64, baseline: f64) -> String {
    let pct = 100.0 * (1.0 - ms / baseline);
    if pct >= 0.0 {
        format!("{pct:.0} % less time")
    } else {
        format!("{:.0} % more time", -pct)
    }
}

/// Each point of `curve` against the same configuration of its baseline curve
/// (see [`Settings::baseline`]): both times, and both errors, which must agree.
fn against_baseline(points: &[Point], curve: &str, skip: &str) -> Vec<String> {
    points
        .iter()
        .filter(|p| p.series == curve)
        .filter_map(|a| {
            let b = points.iter().find(|b| {
                b.variant == a.variant && b.settings == Settings { baseline: true, ..a.settings }
            })?;
            Some(format!(
                "{skip}, {}: {:.2} ms against {:.2} ms without ({}), mean error {:.4} and {:.4} texel",
                if a.variant == Variant::Displacement {
                    format!("level {}", parameter(a))
                } else {
                    format!("{} layers", parameter(a))
                },
                a.wall_ms,
                b.wall_ms,
                change(a.wall_ms, b.wall_ms),
                a.uv.mean,
                b.uv.mean
            ))
        })
        .collect()
}

/// What the benchmark shows, in sentences: the Pareto front, what the early exit
/// and the adapted layers save at equal error, relief's cost under half a texel.
pub fn summary(points: &[Point]) -> Vec<String> {
    let mut out = vec![];
    let all = points.iter().map(|p| (p.wall_ms, p.uv.mean, p)).collect();
    let front: Vec<String> = crate::table::pareto_front(all)
        .into_iter()
        .map(|(_, _, p)| {
            format!(
                "{} {} ({:.2} ms, {:.3} texel)",
                p.series,
                parameter(p),
                p.wall_ms,
                p.uv.mean
            )
        })
        .collect();
    out.push(format!(
        "Pareto front (faster and more accurate than every point before): {}",
        front.join(", ")
    ));
    out.extend(against_baseline(points, "occlusion", "early exit"));
    out.extend(against_baseline(
        points,
        "displacement",
        "patches out of view culled",
    ));
    let fixed = points.iter().any(|p| p.series == "occlusion_fixed_layers");
    for p in points.iter().filter(|p| fixed && p.series == "occlusion") {
        match time_at_error(points, "occlusion_fixed_layers", p.uv.mean) {
            Some(t) => out.push(format!(
                "adapted layers {}..{}: {:.2} ms for {:.4} texel; fixed layers need {t:.2} ms for the same error ({:+.0} %)",
                p.settings.min_layers,
                p.settings.max_layers,
                p.wall_ms,
                p.uv.mean,
                100.0 * (p.wall_ms / t - 1.0)
            )),
            None => out.push(format!(
                "adapted layers {}..{}: {:.4} texel is outside the fixed layers' range of errors",
                p.settings.min_layers, p.settings.max_layers, p.uv.mean
            )),
        }
    }
    if let Some(p) = points
        .iter()
        .filter(|p| p.series == "relief" && p.uv.mean < 0.5)
        .min_by(|a, b| a.wall_ms.total_cmp(&b.wall_ms))
    {
        out.push(format!(
            "relief mapping under half a texel (mean): {} layers, {} refinements, {:.2} ms ({:.3} texel)",
            p.settings.max_layers, p.settings.refinements, p.wall_ms, p.uv.mean
        ));
    }
    out
}
