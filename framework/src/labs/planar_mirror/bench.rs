//! `labs bench planar_mirror`: frame time with the mirror on screen, partly off
//! screen, off screen and seen from behind, with the skip (no reflected pass for a
//! mirror that cannot be seen, the pass scissored to the mirror's rectangle) and
//! without it. GPU time by `GL_TIME_ELAPSED` queries, median over the frames.

use super::passes::{self, GpuScene, Mode};
use super::{scene, Tasks};
use crate::core::Framebuffer;
use crate::plot::{Plot, Series, PALETTE};
use crate::{err, Context, Result};
use glow::HasContext;
use std::fmt::Write as _;
use std::path::Path;

pub const SIZE: (u32, u32) = (1024, 768);
const FRAMES: usize = 60;

/// Median milliseconds of a frame by the timer query and by the wall clock (see
/// [`crate::timing::gl_frames`]), and its reflected draws.
fn time(
    gl: &Context,
    (tasks, glsl): (&dyn Tasks, &Path),
    name: &str,
    skip: bool,
) -> Result<(f64, f64, usize)> {
    let s = scene::scene(name).ok_or_else(|| err!("no scene {name}"))?;
    let gpu = GpuScene::new(gl, glsl, &s)?;
    let fb = Framebuffer::new(gl, SIZE.0, SIZE.1, false)?;
    fb.bind();
    let mut reflected = 0;
    let times = crate::timing::gl_frames(gl, FRAMES, 3, || {
        let d = passes::draw(gl, tasks, &gpu, &s, SIZE, Mode::Normal, skip, None)?;
        passes::restore(gl);
        reflected = d.counts.reflected;
        Ok(())
    });
    // SAFETY: back to the default framebuffer.
    unsafe { gl.bind_framebuffer(glow::FRAMEBUFFER, None) };
    let times = times?;
    Ok((
        crate::timing::median(times.query_ms),
        crate::timing::median(times.wall_ms),
        reflected,
    ))
}

pub fn run(tasks: &dyn Tasks, glsl: &Path, out: &Path) -> Result<()> {
    std::fs::create_dir_all(out).map_err(|e| err!("{}: {e}", out.display()))?;
    let ctx = crate::context::HeadlessContext::new()?;
    let mut csv = format!(
        "renderer,{}\nscene,skip,size,median_query_ms,median_wall_ms,reflected_draws\n",
        ctx.renderer.replace(',', ";")
    );
    // (scene, skip, wall ms, reflected draws, query ms)
    let mut rows = vec![];
    for name in scene::SCENES {
        for skip in [true, false] {
            eprintln!("  {name}, skip {}", if skip { "on" } else { "off" });
            let (ms, wall, reflected) = time(&ctx, (tasks, glsl), name, skip)?;
            let _ = writeln!(
                csv,
                "{name},{skip},{}x{},{ms:.3},{wall:.3},{reflected}",
                SIZE.0, SIZE.1
            );
            rows.push((name, skip, wall, reflected, ms));
        }
    }
    std::fs::write(out.join("planar_mirror_frames.csv"), &csv).map_err(|e| err!("{e}"))?;
    let series = [true, false]
        .iter()
        .enumerate()
        .map(|(i, &skip)| Series {
            name: if skip {
                "with the skip and the scissor"
            } else {
                "always the whole sequence"
            }
            .into(),
            color: PALETTE[i],
            points: rows
                .iter()
                .filter(|r| r.1 == skip)
                .enumerate()
                .map(|(k, r)| (k as f64, r.2))
                .collect(),
            line: false,
        })
        .collect();
    Plot {
        title: format!(
            "planar_mirror: ms a frame at {}x{} (scenes 0-4: {})",
            SIZE.0,
            SIZE.1,
            scene::SCENES.join(", ")
        ),
        x_label: "scene".into(),
        y_label: "median wall ms (glFinish)".into(),
        log_x: false,
        log_y: false,
        series,
    }
    .render(720, 420)
    .save(out.join("planar_mirror_frames.png"))
    .map_err(|e| err!("{e}"))?;
    println!(
        "planar_mirror benchmark at {}x{}, GL renderer: {}",
        SIZE.0, SIZE.1, ctx.renderer
    );
    println!(
        "{:<18} {:>11} {:>12} {:>10} {:>17}",
        "scene", "skip on ms", "skip off ms", "reflected", "timer query ms"
    );
    for name in scene::SCENES {
        let get = |skip| {
            rows.iter()
                .find(|r| r.0 == name && r.1 == skip)
                .expect("timed")
        };
        let (on, off) = (get(true), get(false));
        println!(
            "{name:<18} {:>11.2} {:>12.2} {:>4} / {:<4} {:>7.2} / {:<7.2}",
            on.2, off.2, on.3, off.3, on.4, off.4
        );
    }
    println!(
        "(wall clock: glFinish to glFinish; the timer query on llvmpipe times only the recording)"
    );
    println!("wrote {}", out.display());
    Ok(())
}
