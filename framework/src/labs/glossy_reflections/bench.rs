//! `labs bench glossy_reflections`: for each environment, the prefiltered map's
//! error against the quadrature (mean and 99th percentile, relative, linear
//! HDR) by level against its samples and its time, plain importance sampling
//! against filtered; the samples with which FIS matches 1024-sample plain
//! sampling; sampling per pixel against its frame time; the prefilter's time
//! for a 128² map of 6 levels; FLIP of the tone-mapped pictures against the
//! quadrature's; and the error the viewpoint-independence assumption adds, by `n·v`.

use super::render::{self, Filter, Mode, Prepared};
use super::truth::{self, Lobe, Source};
use super::{env, fis_study, GlossyReflections, Tasks};
use crate::core::owned;
use crate::envmap::sky::Drawn;
use crate::envmap::window::Code;
use crate::lab::{Lab, Side};
use crate::labs::environment_mapping as em;
use crate::plot::{Plot, Series, PALETTE};
use crate::table::Table;
use crate::timing::{gl_frames, median};
use crate::{err, Context, Result};
use glam::DVec3;
use glow::HasContext;
use std::path::Path;

const SIZE: u32 = 64;
const LEVELS: u32 = 6;
const PLAIN: [u32; 5] = [16, 64, 256, 1024, 4096];
const FILTERED: [u32; 6] = [1, 4, 16, 64, 256, 1024];

/// Mean and 99th percentile of per-texel relative errors of `got` against `want` (RGB).
fn errors(got: &[f32], want: &[f32], floor: f64) -> (f64, f64) {
    let mut e: Vec<f64> = got
        .chunks(3)
        .zip(want.chunks(3))
        .map(|(g, w)| {
            let d = |c: &[f32]| DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64);
            truth::relative_error(d(g), d(w), floor)
        })
        .collect();
    let mean = e.iter().sum::<f64>() / e.len().max(1) as f64;
    e.sort_by(f64::total_cmp);
    (mean, e.get(e.len() * 99 / 100).copied().unwrap_or(0.0))
}

/// `labs bench glossy_reflections`, on the solution's tasks and GLSL (and the
/// environment_mapping solution's cube map upload).
pub fn run(lab: &GlossyReflections, gl: &Context, out: &Path) -> Result<()> {
    let (tasks, environment) = (lab.tasks.solution, lab.environment);
    let glsl = &lab.glsl(Side::Solution);
    println!(
        "glossy_reflections benchmark (GL renderer: {})",
        gl.renderer
    );
    let mut table = Table::new(
        &gl.renderer,
        &[
            "environment",
            "method",
            "samples",
            "level",
            "roughness",
            "mean_error",
            "p99_error",
            "prefilter_ms",
        ],
    );
    let runs = env::NAMES.len() * (PLAIN.len() + FILTERED.len());
    let progress = crate::progress::Progress::new("glossy_reflections bench", runs);
    let mut summary = vec![];
    let (mut series, mut time_series) = (vec![], vec![]);
    let mut study = Table::new(
        &gl.renderer,
        &["environment", "method", "samples", "mean_error"],
    );
    let mut study_series = vec![];
    for (e, name) in env::NAMES.iter().enumerate() {
        let (faces, _) = env::faces(name, SIZE)?;
        let source = Source::new(SIZE, &faces);
        let started = std::time::Instant::now();
        let fresh = truth::compute_prefiltered(&source, LEVELS, Lobe::Ggx);
        let truth_s = started.elapsed().as_secs_f64();
        let started = std::time::Instant::now();
        let want = truth::prefiltered(&source, LEVELS, Lobe::Ggx);
        let cached_s = started.elapsed().as_secs_f64();
        if want != fresh {
            return Err(err!(
                "the cached truth of `{name}` differs from the one just computed: delete {}",
                crate::assets::display(&truth::cache_dir())
            ));
        }
        summary.push(format!("{name}: the quadrature truth ({SIZE}² source, {LEVELS} levels) takes {truth_s:.2} s on {} threads; from the disk cache {:.3} s", crate::work::threads(), cached_s));
        let floor = source.mean_radiance() * 1e-3;
        let source_map = owned::Texture::adopt(gl, environment.upload_cube_map(gl, SIZE, &faces));
        let cube = source_map.raw;
        // Per method: FIS or not, error against samples, error against time.
        let mut by_method: Vec<Curve> = vec![];
        for (filtered, counts) in [(false, &PLAIN[..]), (true, &FILTERED[..])] {
            let (mut points, mut timed) = (vec![], vec![]);
            for &samples in counts {
                let filter = Filter {
                    lobe: Lobe::Ggx,
                    samples,
                    filtered,
                    size: SIZE,
                    levels: LEVELS,
                };
                let (ms, map) = timed_prefilter(gl, tasks, glsl, cube, filter)?;
                let levels = render::read_levels(gl, map.raw, SIZE, LEVELS);
                drop(map);
                let mut mean_over_levels = 0.0;
                for k in 0..LEVELS as usize {
                    let (mean, p99) = errors(&levels[k], &want[k], floor);
                    if k > 0 {
                        mean_over_levels += mean / (LEVELS - 1) as f64;
                    }
                    let method = if filtered {
                        "prefiltered, FIS"
                    } else {
                        "prefiltered, plain IS"
                    };
                    table.row(vec![
                        name.to_string(),
                        method.into(),
                        samples.to_string(),
                        k.to_string(),
                        format!("{:.2}", k as f64 / (LEVELS - 1) as f64),
                        format!("{mean:.5}"),
                        format!("{p99:.5}"),
                        format!("{ms:.1}"),
                    ]);
                }
                points.push((samples as f64, mean_over_levels));
                timed.push((ms, mean_over_levels));
                progress.advance(
                    1,
                    &format!("{name} {} {samples}", if filtered { "FIS" } else { "IS" }),
                );
            }
            by_method.push((filtered, points, timed));
        }
        // The compass figure: FIS's fewest samples at or under plain IS's error at 1024.
        let plain_1024 = by_method[0]
            .1
            .iter()
            .find(|p| p.0 == 1024.0)
            .map_or(f64::NAN, |p| p.1);
        let matched = by_method[1]
            .1
            .iter()
            .find(|p| p.1 <= plain_1024)
            .map(|p| p.0);
        summary.push(match matched {
            Some(n) => format!("{name}: FIS matches plain IS at 1024 samples ({:.2} % mean error over levels 1-5) with {n} samples: {:.0}x fewer", plain_1024 * 100.0, 1024.0 / n),
            None => format!("{name}: FIS never reaches plain IS's error at 1024 samples ({:.2} %) up to 1024 samples (its best {:.2} %)", plain_1024 * 100.0, by_method[1].1.iter().map(|p| p.1).fold(f64::MAX, f64::min) * 100.0),
        });
        summary.extend(equal_error(name, &by_method[0], &by_method[1]));
        for (filtered, points, timed) in by_method {
            let label = format!("{name}, {}", if filtered { "FIS" } else { "plain IS" });
            let color = PALETTE[(2 * e + usize::from(filtered)) % PALETTE.len()];
            series.push(Series {
                name: label.clone(),
                color,
                points,
                line: true,
            });
            time_series.push(Series {
                name: label,
                color,
                points: timed,
                line: true,
            });
        }
        let found = fis_study::run(
            gl,
            (tasks, glsl),
            name,
            &source,
            cube,
            &want,
            floor,
            &mut study,
        )?;
        study_series.extend(study_curves(name, e, &found));
        summary.extend(found.lines);
    }
    progress.finish();
    study.write_csv(&out.join("fis_study.csv"))?;
    Plot {
        title: "glossy_reflections: FIS's error against samples: the paper's, the lab's and the study's best (GGX, levels 1-5)".into(),
        x_label: "samples per texel".into(),
        y_label: "mean relative error against the quadrature".into(),
        log_x: true,
        log_y: true,
        series: study_series,
    }
    .write(&out.join("fis_study.png"), (900, 600))?;
    table.write_csv(&out.join("prefilter.csv"))?;
    println!(
        "{}",
        table.aligned_only(&[
            "environment",
            "method",
            "samples",
            "level",
            "mean_error",
            "p99_error",
            "prefilter_ms"
        ])
    );
    Plot {
        title: "glossy_reflections: prefiltered map's error against samples (GGX, levels 1-5)"
            .into(),
        x_label: "samples per texel".into(),
        y_label: "mean relative error against the quadrature".into(),
        log_x: true,
        log_y: true,
        series,
    }
    .write(&out.join("prefilter.png"), (900, 600))?;
    Plot { title: "glossy_reflections: prefiltered map's error against the prefilter's time (64², 6 levels)".into(), x_label: "prefilter ms (glFinish'ed)".into(), y_label: "mean relative error against the quadrature".into(), log_x: true, log_y: true, series: time_series }.write(&out.join("prefilter_time.png"), (900, 600))?;
    summary.extend(sampled(gl, tasks, environment, glsl, out)?);
    summary.extend(pictures(gl, tasks, environment, glsl, out)?);
    summary.push(prefilter_time(gl, lab)?);
    summary.extend(view_dependence());
    println!("\nIn words:");
    for s in &summary {
        println!("- {s}");
    }
    std::fs::write(out.join("summary.txt"), summary.join("\n") + "\n")
        .map_err(|e| err!("{}: {e}", out.display()))?;
    println!("wrote {}", crate::assets::display(out));
    Ok(())
}

/// A method's curve: whether it is FIS, its error against samples and against
/// the prefilter's milliseconds.
type Curve = (bool, Vec<(f64, f64)>, Vec<(f64, f64)>);

/// Where `curve`, points `(x, error)` in increasing `x`, first reaches `error`:
/// `x` interpolated in log-log between the two points around it.
fn reaching(curve: &[(f64, f64)], error: f64) -> Option<f64> {
    if curve.first()?.1 <= error {
        return curve.first().map(|p| p.0);
    }
    curve.windows(2).find_map(|w| {
        let ((x0, e0), (x1, e1)) = (w[0], w[1]);
        (e1 <= error && error < e0).then(|| {
            let t = (error.ln() - e0.ln()) / (e1.ln() - e0.ln());
            (x0.ln() + t * (x1.ln() - x0.ln())).exp()
        })
    })
}

/// FIS against plain IS at equal error: at plain IS's errors with 64, 256 and
/// 1024 samples, the samples and the prefilter's time each method needs, and
/// how many times faster FIS is (the aim: 16 at 1024 samples' error).
fn equal_error(name: &str, plain: &Curve, fis: &Curve) -> Vec<String> {
    let mut lines = vec![];
    for n in [64.0, 256.0, 1024.0] {
        // The same run's point on both curves: its samples, its time.
        let Some(i) = plain.1.iter().position(|p| p.0 == n) else {
            continue;
        };
        let (error, t_plain) = (plain.1[i].1, plain.2[i].0);
        let line = match (reaching(&fis.1, error), reaching(&fis.2, error)) {
            (Some(samples), Some(ms)) => format!(
                "FIS {samples:.0} samples, {ms:.1} ms: {:.1} times plain IS's speed",
                t_plain / ms
            ),
            _ => "FIS does not reach it up to 1024 samples".into(),
        };
        lines.push(format!(
            "{name}, at equal error, plain IS's with {n} samples ({:.2} %): plain IS {t_plain:.1} ms; {line}",
            error * 100.0
        ));
    }
    lines
}

/// Sampling per pixel on the sun: the sphere's error against the quadrature of
/// its true lobe, against the frame time.
fn sampled(
    gl: &crate::Context,
    tasks: &dyn Tasks,
    environment: &dyn em::Tasks,
    glsl: &Path,
    out: &Path,
) -> Result<Vec<String>> {
    let base = render::scene("sphere_sampled_sun").ok_or_else(|| err!("no scene"))?;
    let code = Code::new(tasks, glsl, Mode::Render);
    let (faces, _) = env::faces(base.environment, base.source_size)?;
    let source = Source::new(base.source_size, &faces);
    let size = (256, 256);
    let pixels: Vec<(u32, u32, DVec3)> = crate::compare::grid(size, 8)
        .filter_map(|(x, y)| {
            truth::sphere_at(&base.camera, size, x, y, 0.2).map(|(n, v)| {
                (
                    x,
                    y,
                    source.integrate(n, v, base.roughness as f64, base.lobe) * base.exposure as f64,
                )
            })
        })
        .collect();
    let mut table = Table::cpu(&["filtered", "samples", "frame_ms", "mean_error"]);
    let mut lines = vec![];
    let mut series = vec![];
    for filtered in [false, true] {
        let mut points = vec![];
        for samples in [1u32, 4, 16, 64, 256] {
            let scene = render::Scene {
                samples,
                filtered,
                ..base.clone()
            };
            let p = Prepared::new(gl, &code, environment, &scene)
                .map_err(|f| err!("{}", f.message()))?;
            let frame = p.render(gl, &scene.camera, size)?;
            let mean = pixels
                .iter()
                .map(|(x, y, w)| {
                    truth::relative_error(
                        frame.linear[(y * size.0 + x) as usize].as_dvec3(),
                        *w,
                        1e-3,
                    )
                })
                .sum::<f64>()
                / pixels.len() as f64;
            let fb = crate::core::Framebuffer::new(gl, size.0, size.1, true)?;
            let times = gl_frames(gl, 5, 1, || {
                fb.bind();
                // SAFETY: plain GL calls on the current context.
                unsafe {
                    gl.clear_depth_f32(1.0);
                    gl.depth_mask(true);
                    gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
                }
                p.draw(&scene.camera, [0, 0, size.0 as i32, size.1 as i32]);
                Ok(())
            })?;
            let ms = median(times.wall_ms);
            table.row(vec![
                filtered.to_string(),
                samples.to_string(),
                format!("{ms:.2}"),
                format!("{mean:.4}"),
            ]);
            points.push((ms, mean));
            if samples == 64 {
                lines.push(format!("sampling per pixel on the sun, 64 samples{}: {:.1} % mean error, {ms:.1} ms a 256² frame", if filtered { " with FIS" } else { "" }, mean * 100.0));
            }
        }
        series.push(Series {
            name: format!(
                "per pixel{}, 1-256 samples",
                if filtered { ", FIS" } else { "" }
            ),
            color: PALETTE[usize::from(filtered)],
            points,
            line: true,
        });
    }
    Plot {
        title: "glossy_reflections: sampling per pixel on the sun, error against frame time".into(),
        x_label: "frame ms (256², glFinish to glFinish)".into(),
        y_label: "mean relative error against the quadrature".into(),
        log_x: true,
        log_y: true,
        series,
    }
    .write(&out.join("sampled.png"), (900, 600))?;
    table.write_csv(&out.join("sampled.csv"))?;
    println!("{}", table.aligned());
    Ok(lines)
}

/// The prefilter's time for a 128² map of 6 levels on the city, GGX.
fn prefilter_time(gl: &Context, lab: &GlossyReflections) -> Result<String> {
    let (tasks, environment, glsl) = (
        lab.tasks.solution,
        lab.environment,
        &lab.glsl(Side::Solution),
    );
    let (faces, _) = env::faces("city", 128)?;
    let source = owned::Texture::adopt(gl, environment.upload_cube_map(gl, 128, &faces));
    let mut parts = vec![];
    for (filtered, samples) in [(false, 1024), (true, 64)] {
        let filter = Filter {
            lobe: Lobe::Ggx,
            samples,
            filtered,
            size: 128,
            levels: 6,
        };
        let (ms, _map) = timed_prefilter(gl, tasks, glsl, source.raw, filter)?;
        parts.push(format!(
            "{ms:.0} ms with {samples} samples{}",
            if filtered { " and FIS" } else { "" }
        ));
    }
    Ok(format!(
        "prefiltering a 128² × 6-face, 6-level map: {}",
        parts.join(", ")
    ))
}

/// The viewpoint-independence assumption: the prefiltered value at `r` against
/// the true lobe for `(n, v)`, by `n·v`, on the city at 32² (quadrature only).
fn view_dependence() -> Vec<String> {
    let Ok((faces, _)) = env::faces("city", 32) else {
        return vec![];
    };
    let source = Source::new(32, &faces);
    let mut lines = vec![];
    for roughness in [0.3, 0.6] {
        let mut parts = vec![];
        for nv in [1.0f64, 0.7, 0.4, 0.2, 0.1] {
            let mut sum = 0.0;
            let count = 24;
            for k in 0..count {
                let phi = k as f64 / count as f64 * std::f64::consts::TAU;
                let n = DVec3::new(phi.cos() * 0.6, 0.8, phi.sin() * 0.6).normalize();
                let (x, _) = truth::frame(n);
                let v = (n * nv + x * (1.0 - nv * nv).sqrt()).normalize();
                let r = 2.0 * n.dot(v) * n - v;
                let assumed = source.integrate(r, r, roughness, Lobe::Ggx);
                let true_lobe = source.integrate(n, v, roughness, Lobe::Ggx);
                sum += truth::relative_error(assumed, true_lobe, 1e-3);
            }
            parts.push(format!("n·v = {nv}: {:.1} %", sum / count as f64 * 100.0));
        }
        lines.push(format!("the same lobe whatever the viewpoint (GGX, roughness {roughness}), prefiltered at r against the true lobe: {}", parts.join(", ")));
    }
    lines
}

/// FLIP of the tone-mapped pictures (128²) against the truth's: the
/// quadrature at every pixel of the sphere (the true lobe where sampled; the
/// prefilter's own target, `n = v = r`, where prefiltered), the background the same.
fn pictures(
    gl: &crate::Context,
    tasks: &dyn Tasks,
    environment: &dyn em::Tasks,
    glsl: &Path,
    out: &Path,
) -> Result<Vec<String>> {
    let size = (128u32, 128u32);
    let mut table = Table::cpu(&["scene", "filtered", "samples", "flip_mean", "flip_p99"]);
    let mut lines = vec![];
    let runs: [(&str, &[u32]); 2] = [
        ("sphere_sampled_sun", &[1, 4, 16, 64, 256]),
        ("sphere_city", &[4, 16, 64, 256, 1024]),
    ];
    let code = Code::new(tasks, glsl, Mode::Render);
    for (name, counts) in runs {
        let base = render::scene(name).ok_or_else(|| err!("no scene `{name}`"))?;
        let (faces, _) = env::faces(base.environment, base.source_size)?;
        let source = Source::new(base.source_size, &faces);
        let (w, h) = size;
        let wanted: Vec<Option<glam::Vec3>> = truth::parallel_map((w * h) as usize, |i| {
            let (x, y) = (i as u32 % w, i as u32 / w);
            truth::sphere_at(&base.camera, size, x, y, 0.0).map(|(n, v)| {
                let (n, v) = if base.prefilters() {
                    let r = 2.0 * n.dot(v) * n - v;
                    (r, r)
                } else {
                    (n, v)
                };
                (source.integrate(n, v, base.roughness as f64, base.lobe) * base.exposure as f64)
                    .as_vec3()
            })
        });
        for filtered in [false, true] {
            let mut parts = vec![];
            for &samples in counts {
                let scene = render::Scene {
                    samples,
                    filtered,
                    ..base.clone()
                };
                let p = Prepared::new(gl, &code, environment, &scene)
                    .map_err(|f| err!("{}", f.message()))?;
                let frame = p.render(gl, &scene.camera, size)?;
                let truth_rgba: Vec<f32> = frame
                    .linear
                    .iter()
                    .zip(&wanted)
                    .flat_map(|(g, t)| t.unwrap_or(*g).extend(1.0).to_array())
                    .collect();
                let (truth_image, _, _) = crate::envmap::sky::picture(&truth_rgba, size);
                let stats = crate::compare::flip(&truth_image, &frame.image).0;
                table.row(vec![
                    name.into(),
                    filtered.to_string(),
                    samples.to_string(),
                    format!("{:.4}", stats.mean),
                    format!("{:.4}", stats.p99),
                ]);
                parts.push(format!("{samples}: {:.3}", stats.mean));
            }
            lines.push(format!("FLIP of the tone-mapped {name} (128²) against the quadrature's picture, {}, by samples: {}", if filtered { "FIS" } else { "plain" }, parts.join(", ")));
        }
    }
    table.write_csv(&out.join("pictures.csv"))?;
    println!("{}", table.aligned());
    Ok(lines)
}

/// The median wall time of three prefilters of `source` (glFinish'ed), and the last map.
fn timed_prefilter(
    gl: &crate::Context,
    tasks: &dyn Tasks,
    glsl: &Path,
    source: glow::Texture,
    filter: Filter,
) -> Result<(f64, owned::Texture)> {
    let mut times = vec![];
    let mut map = None;
    for _ in 0..3 {
        let t = std::time::Instant::now();
        let m = render::prefilter(gl, tasks, glsl, source, filter)
            .map_err(|f| err!("{}", f.message()))?;
        // SAFETY: a wait on the current context, for the timing.
        unsafe { gl.finish() };
        times.push(t.elapsed().as_secs_f64() * 1e3);
        map = Some(m);
    }
    Ok((median(times), map.expect("three runs")))
}

/// The study's curves of `name` (environment `e`): plain IS, the paper's FIS,
/// the lab's, and the variant with the least error at 32 samples.
fn study_curves(name: &str, e: usize, found: &fis_study::Study) -> Vec<Series> {
    let best = fis_study::best_at_32(&found.rows);
    let (paper, lab) = (
        fis_study::Variant::PAPER.name(),
        fis_study::Variant::LAB.name(),
    );
    ["plain IS", paper.as_str(), lab.as_str(), best.as_str()]
        .iter()
        .enumerate()
        .map(|(k, label)| Series {
            name: format!("{name}, {label}"),
            color: PALETTE[(4 * e + k) % PALETTE.len()],
            points: found
                .rows
                .iter()
                .filter(|r| r.0 == *label)
                .map(|r| (r.1 as f64, r.2))
                .collect(),
            line: true,
        })
        .collect()
}
