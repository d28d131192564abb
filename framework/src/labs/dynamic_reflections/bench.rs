//! `labs bench dynamic_reflections`: the frame time of the dynamic cube map
//! against the same scene with a cube map rendered once (the baseline, in the
//! same run), static, one object moving and everything moving, the skip of
//! unchanged faces on and off, at face sizes 64 to 1024; and the error of the
//! mirror's picture against the ray-traced truth (reflected rays from the real
//! surface point) as the markers come closer: the cube map's hypothesis that
//! what it reflects is far away.

use super::dynamic::{self, Dynamic};
use super::run;
use super::scene::{self, Frames};
use super::{truth, DynamicReflections, Tasks};
use crate::labs::environment_mapping as em;
use crate::plot::{Plot, Series, PALETTE};
use crate::table::Table;
use crate::timing::median;
use crate::{err, Context, Result};
use glow::HasContext;
use std::path::Path;

const SIZES: [u32; 5] = [64, 128, 256, 512, 1024];
const DISTANCES: [f32; 6] = [1.5, 2.0, 3.0, 5.0, 8.0, 12.0];
const PICTURE: (u32, u32) = (512, 512);
/// The other mirror radii the error is measured at (the scene's is 1).
const RADII: [f32; 2] = [0.5, 2.0];

/// Milliseconds a frame (glFinish to glFinish, median of `frames`): each
/// frame's markers from `at(k)`, the cube map updated (or not), the main view.
fn frame_ms(
    gl: &crate::Context,
    d: &mut Dynamic,
    frames: &Frames,
    update: bool,
    at: impl Fn(usize) -> Vec<scene::Marker>,
) -> Result<f64> {
    let fb = crate::core::Framebuffer::new(gl, PICTURE.0, PICTURE.1, true)?;
    let viewport = [0, 0, PICTURE.0 as i32, PICTURE.1 as i32];
    let mut times = vec![];
    d.update(&at(0), viewport)?;
    for k in 1..24 {
        let markers = at(k);
        // SAFETY: glFinish on the current context.
        unsafe { gl.finish() };
        let start = std::time::Instant::now();
        if update {
            d.update(&markers, viewport)?;
        }
        fb.bind();
        // SAFETY: plain GL calls on the current context.
        unsafe { gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT) };
        d.draw(&markers, &frames.camera, 1.0);
        // SAFETY: as above.
        unsafe { gl.finish() };
        if k > 2 {
            times.push(start.elapsed().as_secs_f64() * 1e3);
        }
    }
    Ok(median(times))
}

/// `labs bench dynamic_reflections`, on the solution's tasks.
pub fn run(lab: &DynamicReflections, gl: &Context, out: &Path) -> Result<()> {
    let (tasks, env) = (lab.tasks.solution, lab.environment);
    let mut times = Table::new(
        &gl.renderer,
        &[
            "size",
            "scene",
            "skip",
            "frame_ms",
            "ratio_to_static_map",
            "faces_per_frame",
        ],
    );
    let progress = crate::progress::Progress::new(
        "dynamic_reflections bench",
        SIZES.len() * 6
            + error_cases()
                .iter()
                .map(|(_, r)| distances_outside(*r).count())
                .sum::<usize>(),
    );
    let mut summary = vec![];
    for size in SIZES {
        let mut frames = scene::frames("static").expect("scene exists");
        frames.size = size;
        let mut d = Dynamic::new(gl, tasks, env, size)?;
        let still = |_k: usize| scene::markers(3.0, Some(0.4));
        let one = |k: usize| scene::markers(3.0, Some(0.4 + 0.05 * k as f32));
        let all = |k: usize| scene::markers(3.0 + 0.05 * k as f32, Some(0.4 + 0.05 * k as f32));
        progress.advance(1, &format!("{size}: static map"));
        let baseline = frame_ms(gl, &mut d, &frames, false, still)?;
        times.row(vec![
            size.to_string(),
            "static map (baseline)".into(),
            "-".into(),
            format!("{baseline:.3}"),
            "1.000".into(),
            "0".into(),
        ]);
        let mut extra = [0.0; 2];
        for (name, at) in [
            ("static", &still as &dyn Fn(usize) -> Vec<scene::Marker>),
            ("one moving", &one),
            ("all moving", &all),
        ] {
            for skip in [true, false] {
                progress.advance(1, &format!("{size}: {name}, skip {skip}"));
                d.skip = skip;
                let mut rendered = 0;
                let ms = frame_ms(gl, &mut d, &frames, true, at)?;
                for k in 1..4 {
                    rendered += d
                        .faces_to_update(&at(k))
                        .map(|f| f.iter().filter(|b| **b).count())
                        .unwrap_or(6);
                }
                if name == "one moving" {
                    extra[usize::from(!skip)] = ms - baseline;
                }
                times.row(vec![
                    size.to_string(),
                    name.into(),
                    skip.to_string(),
                    format!("{ms:.3}"),
                    format!("{:.3}", ms / baseline),
                    format!("{:.1}", rendered as f64 / 3.0),
                ]);
            }
        }
        // Below a millisecond the difference is llvmpipe's noise, not a cost.
        // The mirror turned away from: one object moving, nothing rendered.
        // From the same eye, turned half a turn: the mirror behind.
        let mut away = frames.clone();
        away.camera.yaw += std::f32::consts::PI;
        let offset = away.camera.eye() - away.camera.target;
        away.camera.target = frames.camera.eye() - offset;
        d.skip = true;
        let viewport = [0, 0, PICTURE.0 as i32, PICTURE.1 as i32];
        // Covered: a marker of radius 0.5 a fifth of the way from the eye hides the mirror.
        let eye = frames.camera.eye();
        let covered = |k: usize| {
            let mut m = one(k);
            m.push(scene::Marker {
                centre: eye * 0.8,
                radius: 0.5,
                colour: glam::Vec3::splat(0.5),
            });
            m
        };
        for (what, camera, at) in [
            (
                "one moving, mirror off screen",
                &away.camera,
                &one as &dyn Fn(usize) -> Vec<scene::Marker>,
            ),
            ("one moving, mirror covered", &frames.camera, &covered),
        ] {
            let (ms, rendered) = unseen_frames(gl, &mut d, at, camera, viewport)?;
            times.row(vec![
                size.to_string(),
                what.into(),
                "true".into(),
                format!("{ms:.3}"),
                format!("{:.3}", ms / baseline),
                format!("{rendered:.1}"),
            ]);
        }
        summary.push(if extra[1] > 1.0 {
            format!(
                "{size}²: one object moving costs {:.0}% of the full update's extra time with the skip ({:.2} of {:.2} ms)",
                100.0 * extra[0] / extra[1],
                extra[0],
                extra[1]
            )
        } else {
            format!("{size}²: the full update costs {:.2} ms more than the static map: too little to compare", extra[1])
        });
    }
    // The error against the ray-traced truth, as the markers come closer: at
    // every face size with the unit mirror, and at 256² with a smaller and a
    // larger mirror.
    let mut errors = Table::new(
        &gl.renderer,
        &["size", "mirror_radius", "distance", "mean_error_levels"],
    );
    let camera = scene::frames("static").expect("scene exists").camera;
    let mut series = vec![];
    for (si, (size, radius)) in error_cases().into_iter().enumerate() {
        let mut points = vec![];
        for distance in distances_outside(radius) {
            progress.advance(
                1,
                &format!("error: {size}, radius {radius}, distance {distance}"),
            );
            let frames = Frames {
                distance,
                times: vec![None],
                size,
                mirror_radius: radius,
                ..scene::frames("static").expect("scene exists")
            };
            let run = run::run_frames(gl, tasks, env, &frames, PICTURE, false)?;
            let markers = scene::markers(distance, None);
            let exact = truth::mirror_picture(&markers, radius as f64, &camera, PICTURE);
            let mean = mean_levels(exact.iter().enumerate().filter_map(|(k, e)| {
                e.map(|e| (crate::envmap::sky::display(e), pixel(&run.image, k)))
            }));
            errors.row(vec![
                size.to_string(),
                format!("{radius}"),
                format!("{distance}"),
                format!("{mean:.3}"),
            ]);
            points.push((distance as f64, mean));
        }
        series.push(Series {
            name: if radius == 1.0 {
                format!("{size}² faces")
            } else {
                format!("{size}² faces, mirror radius {radius}")
            },
            color: PALETTE[si % PALETTE.len()],
            points,
            line: true,
        });
    }
    progress.finish();
    let sliced = time_sliced(gl, tasks, env)?;
    sliced.write_csv(&out.join("dynamic_reflections_time_sliced.csv"))?;
    print!("{}", sliced.aligned());
    let chosen = chosen_sizes(gl, tasks, env)?;
    chosen.write_csv(&out.join("dynamic_reflections_face_size.csv"))?;
    print!("{}", chosen.aligned());
    times.write_csv(&out.join("dynamic_reflections_frames.csv"))?;
    errors.write_csv(&out.join("dynamic_reflections_error.csv"))?;
    Plot {
        title: "dynamic_reflections: error against the ray-traced truth".into(),
        x_label: "markers' distance from the mirror's centre (the scene's mirror: radius 1)".into(),
        y_label: "mean error, 8-bit levels".into(),
        log_x: true,
        log_y: true,
        series,
    }
    .write(&out.join("dynamic_reflections_error.png"), (760, 460))?;
    let tables = [&times, &errors];
    crate::table::print_report("dynamic_reflections", &gl.renderer, &tables, &summary, out);
    Ok(())
}

/// The mean over pixel pairs of their mean difference over R, G and B, in
/// 8-bit levels (0 without pairs).
fn mean_levels(pairs: impl Iterator<Item = ([u8; 3], [u8; 3])>) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for (a, b) in pairs {
        sum += (0..3)
            .map(|c| (a[c] as f64 - b[c] as f64).abs())
            .sum::<f64>()
            / 3.0;
        n += 1;
    }
    sum / n.max(1) as f64
}

/// Pixel `k` in GL's order (bottom row first) of a top-down [`PICTURE`]-sized picture.
fn pixel(img: &image::RgbaImage, k: usize) -> [u8; 3] {
    let (x, y) = (k as u32 % PICTURE.0, PICTURE.1 - 1 - k as u32 / PICTURE.0);
    let [r, g, b, _] = img.get_pixel(x, y).0;
    [r, g, b]
}

/// The error's face sizes and mirror radii: every size with the unit mirror,
/// 256² with [`RADII`].
fn error_cases() -> Vec<(u32, f32)> {
    let mut cases: Vec<(u32, f32)> = SIZES.iter().map(|s| (*s, 1.0)).collect();
    cases.extend(RADII.iter().map(|r| (256, *r)));
    cases
}

/// The [`DISTANCES`] at which the markers (radius 0.35) lie wholly outside a
/// mirror of `radius`.
fn distances_outside(radius: f32) -> impl Iterator<Item = f32> {
    DISTANCES
        .into_iter()
        .filter(move |d| d - 0.35 > radius + 0.1)
}

/// The median time of frames 3 to 23 of `at`'s markers from `camera`, the
/// mirror unseen (off screen or covered), after one full update; and the faces
/// rendered a frame.
fn unseen_frames(
    gl: &crate::Context,
    d: &mut dynamic::Dynamic,
    at: &dyn Fn(usize) -> Vec<scene::Marker>,
    camera: &crate::camera::OrbitCamera,
    viewport: [i32; 4],
) -> Result<(f64, f64)> {
    d.update(&at(0), viewport)
        .map_err(|f| err!("{}", f.message()))?;
    let fb = crate::core::Framebuffer::new(gl, PICTURE.0, PICTURE.1, true)?;
    let mut ms = vec![];
    let mut rendered = 0;
    for k in 1..24 {
        // SAFETY: glFinish on the current context.
        unsafe { gl.finish() };
        let start = std::time::Instant::now();
        let u = d
            .update_seen(&at(k), viewport, camera, 1.0)
            .map_err(|f| err!("{}", f.message()))?;
        rendered += u.faces.iter().filter(|f| **f).count();
        fb.bind();
        // SAFETY: plain GL calls on the current context.
        unsafe { gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT) };
        d.draw(&at(k), camera, 1.0);
        // SAFETY: as above.
        unsafe { gl.finish() };
        if k > 2 {
            ms.push(start.elapsed().as_secs_f64() * 1e3);
        }
    }
    Ok((median(ms), rendered as f64 / 23.0))
}

/// The face side chosen from the mirror's size on screen ([`dynamic::face_size_for`])
/// as the camera backs away, and the mirror's picture at a quarter, half, the
/// chosen and twice the chosen side against the same picture at 1024 (mean
/// difference on the mirror's pixels, 8-bit levels).
fn chosen_sizes(gl: &crate::Context, tasks: &dyn Tasks, env: &dyn em::Tasks) -> Result<Table> {
    let mut table = Table::cpu(&[
        "camera_distance",
        "mirror_px",
        "chosen",
        "error_quarter",
        "error_half",
        "error_chosen",
        "error_double",
    ]);
    let base = scene::frames("static").expect("scene exists");
    for distance in [2.5f32, 4.6, 9.0, 18.0] {
        let mut frames = Frames {
            times: vec![None],
            ..base.clone()
        };
        frames.camera.distance = distance;
        let n = dynamic::face_size_for(&frames.camera, PICTURE.1, glam::Vec3::ZERO, 1.0);
        let mask = truth::mirror_picture(
            &scene::markers(frames.distance, None),
            1.0,
            &frames.camera,
            PICTURE,
        );
        let picture = |size: u32| -> Result<image::RgbaImage> {
            let f = Frames {
                size: size.clamp(16, 1024),
                ..frames.clone()
            };
            Ok(run::run_frames(gl, tasks, env, &f, PICTURE, false)
                .map_err(|e| err!("{}", e.message()))?
                .image)
        };
        let reference = picture(1024)?;
        let error = |size: u32| -> Result<f64> {
            let img = picture(size)?;
            Ok(mean_levels(
                mask.iter()
                    .enumerate()
                    .filter(|(_, m)| m.is_some())
                    .map(|(k, _)| (pixel(&img, k), pixel(&reference, k))),
            ))
        };
        let disc = PICTURE.1 as f32 / (distance * (frames.camera.fov_y / 2.0).tan());
        table.row(vec![
            format!("{distance}"),
            format!("{disc:.0}"),
            n.to_string(),
            format!("{:.3}", error(n / 4)?),
            format!("{:.3}", error(n / 2)?),
            format!("{:.3}", error(n)?),
            format!("{:.3}", error(n * 2)?),
        ]);
    }
    Ok(table)
}

/// The time-sliced update (one face a frame) against the full one, with the
/// skip on, one object and then everything moving: frame times (as
/// [`frame_ms`]), faces rendered a frame, and the lag as error: each frame's
/// picture against the full update's at the same frame (mean difference on
/// the mirror's pixels, 8-bit levels), its mean and its worst over the frames.
fn time_sliced(gl: &Context, tasks: &dyn Tasks, env: &dyn em::Tasks) -> Result<Table> {
    const SIZE: u32 = 256;
    const FRAMES: usize = 24;
    let mut table = Table::new(
        &gl.renderer,
        &[
            "size",
            "scene",
            "update",
            "frame_ms",
            "ratio_to_static_map",
            "faces_per_frame",
            "lag_error_mean",
            "lag_error_max",
        ],
    );
    let frames = Frames {
        size: SIZE,
        ..scene::frames("static").expect("scene exists")
    };
    let camera = frames.camera;
    let mask: Vec<bool> = truth::mirror_picture(&[], 1.0, &camera, PICTURE)
        .iter()
        .map(Option::is_some)
        .collect();
    let one = |k: usize| scene::markers(3.0, Some(0.4 + 0.05 * k as f32));
    let all = |k: usize| scene::markers(3.0 + 0.05 * k as f32, Some(0.4 + 0.05 * k as f32));
    let dynamic = |slice: bool| -> Result<Dynamic> {
        let mut d = Dynamic::new(gl, tasks, env, SIZE).map_err(|f| err!("{}", f.message()))?;
        d.slice = slice;
        Ok(d)
    };
    let baseline = frame_ms(gl, &mut dynamic(false)?, &frames, false, |_| one(0))?;
    let fb = crate::core::Framebuffer::new(gl, PICTURE.0, PICTURE.1, true)?;
    let viewport = [0, 0, PICTURE.0 as i32, PICTURE.1 as i32];
    let picture = |d: &Dynamic, markers: &[scene::Marker]| {
        fb.bind();
        // SAFETY: plain GL calls on the current context.
        unsafe { gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT) };
        d.draw(markers, &camera, 1.0);
        crate::envmap::sky::picture(&fb.read_rgba32f(), PICTURE).1
    };
    for (name, at) in [
        ("one moving", &one as &dyn Fn(usize) -> Vec<scene::Marker>),
        ("all moving", &all),
    ] {
        let (mut full, mut sliced) = (dynamic(false)?, dynamic(true)?);
        let mut errors = vec![];
        let mut rendered = [0; 2];
        for k in 0..FRAMES {
            let markers = at(k);
            let updates = [
                full.update(&markers, viewport)?,
                sliced.update(&markers, viewport)?,
            ];
            if k == 0 {
                continue;
            }
            for (r, u) in rendered.iter_mut().zip(&updates) {
                *r += u.faces.iter().filter(|f| **f).count();
            }
            let (a, b) = (picture(&full, &markers), picture(&sliced, &markers));
            errors.push(mean_levels(
                a.iter()
                    .zip(&b)
                    .zip(&mask)
                    .filter(|(_, m)| **m)
                    .map(|((a, b), _)| {
                        (
                            crate::envmap::sky::display(*a),
                            crate::envmap::sky::display(*b),
                        )
                    }),
            ));
        }
        let lag_mean = errors.iter().sum::<f64>() / errors.len() as f64;
        let lag_max = errors.iter().cloned().fold(0.0, f64::max);
        for (update, slice) in [("all changed faces", false), ("one face a frame", true)] {
            let ms = frame_ms(gl, &mut dynamic(slice)?, &frames, true, at)?;
            let faces = rendered[usize::from(slice)] as f64 / (FRAMES - 1) as f64;
            let (mean, max) = if slice {
                (lag_mean, lag_max)
            } else {
                (0.0, 0.0)
            };
            table.row(vec![
                SIZE.to_string(),
                name.into(),
                update.into(),
                format!("{ms:.3}"),
                format!("{:.3}", ms / baseline),
                format!("{faces:.2}"),
                format!("{mean:.3}"),
                format!("{max:.3}"),
            ]);
        }
    }
    Ok(table)
}
