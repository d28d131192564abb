//! `labs bench planar_mirror`: frame time with the mirror on screen, partly off
//! screen, off screen and seen from behind, with the skip (no reflected pass for a
//! mirror that cannot be seen, the pass scissored to the mirror's rectangle) and
//! without it, each against its baseline measured in the same run: the same scene
//! and view with no mirror at all. Wall clock glFinish to glFinish and
//! `GL_TIME_ELAPSED`, medians over the frames.

use super::passes::{self, GpuScene};
use super::{scene, PlanarMirror, Tasks};
use crate::core::Framebuffer;
use crate::lab::{Lab, Side};
use crate::plot::{Plot, Series, PALETTE};
use crate::table::Table;
use crate::{err, Context, Result};
use glow::HasContext;
use std::path::Path;

pub const SIZE: (u32, u32) = (1024, 768);
const FRAMES: usize = 60;

/// Median milliseconds of a frame by the timer query and by the wall clock (see
/// [`crate::timing::gl_frames`]), and its reflected draws.
fn time(
    gl: &Context,
    (tasks, glsl): (&dyn Tasks, &Path),
    name: &str,
    options: passes::Options,
) -> Result<(f64, f64, usize)> {
    let s = scene::scene(name).ok_or_else(|| err!("no scene {name}"))?;
    let gpu = GpuScene::new(gl, glsl, &s)?;
    let fb = Framebuffer::new(gl, SIZE.0, SIZE.1, false)?;
    fb.bind();
    let mut reflected = 0;
    let times = crate::timing::gl_frames(gl, FRAMES, 3, || {
        let d = passes::draw(gl, tasks, &gpu, &s, SIZE, options)?;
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

/// The cases timed per scene: the baseline first.
const CASES: [(&str, bool, bool); 3] = [
    ("no mirror", true, false),
    ("skip on", true, true),
    ("skip off", false, true),
];

/// `labs bench planar_mirror`, on the solution's tasks and GLSL.
pub fn run(lab: &PlanarMirror, gl: &Context, out: &Path) -> Result<()> {
    let (tasks, glsl) = (lab.tasks.solution, &lab.glsl(Side::Solution));
    let mut table = Table::new(
        &gl.renderer,
        &[
            "scene",
            "skip",
            "size",
            "median_query_ms",
            "median_wall_ms",
            "reflected_draws",
            "mirror",
            "wall_to_baseline",
        ],
    );
    // Per scene and case: (wall ms, reflected draws).
    let mut walls = vec![];
    for name in scene::SCENES {
        let mut baseline = f64::NAN;
        for (case, skip, mirror) in CASES {
            eprintln!("  {name}, {case}");
            let options = passes::Options {
                skip,
                mirror,
                ..Default::default()
            };
            let (ms, wall, reflected) = time(gl, (tasks, glsl), name, options)?;
            if !mirror {
                baseline = wall;
            }
            table.row(vec![
                name.into(),
                skip.to_string(),
                format!("{}x{}", SIZE.0, SIZE.1),
                format!("{ms:.3}"),
                format!("{wall:.3}"),
                reflected.to_string(),
                mirror.to_string(),
                format!("{:.3}", wall / baseline),
            ]);
            walls.push((name, case, wall));
        }
    }
    table.write_csv(&out.join("planar_mirror_frames.csv"))?;
    let series = CASES
        .iter()
        .enumerate()
        .map(|(i, (case, _, _))| Series {
            name: match *case {
                "no mirror" => "baseline: no mirror at all",
                "skip on" => "with the skip and the scissor",
                _ => "always the whole sequence",
            }
            .into(),
            color: PALETTE[i],
            points: walls
                .iter()
                .filter(|w| w.1 == *case)
                .enumerate()
                .map(|(k, w)| (k as f64, w.2))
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
    .write(&out.join("planar_mirror_frames.png"), (720, 420))?;
    println!(
        "planar_mirror benchmark at {}x{}, GL renderer: {}",
        SIZE.0, SIZE.1, gl.renderer
    );
    print!("{}", table.aligned());
    println!(
        "(wall_to_baseline: the frame's wall time over the same scene's with no mirror at all; wall clock: glFinish to glFinish; the timer query on llvmpipe times only the recording)"
    );
    println!("wrote {}", out.display());
    Ok(())
}
