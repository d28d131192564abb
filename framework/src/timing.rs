//! Timings for `labs bench`: medians, which one slow run (another process, a page
//! fault storm) does not move.

use std::time::Instant;

/// The median of `v` (its upper middle for an even count); 0 for none.
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(0.0)
}

/// Median wall time of `runs` calls of `f`, in seconds.
pub fn median_time(runs: usize, mut f: impl FnMut()) -> f64 {
    median(
        (0..runs)
            .map(|_| {
                let s = Instant::now();
                f();
                s.elapsed().as_secs_f64()
            })
            .collect(),
    )
}

/// Frame times of `draw` into the bound framebuffer, in milliseconds: the wall
/// clock from `glFinish` to `glFinish`, and the `GL_TIME_ELAPSED` query around the
/// same commands, for `frames` frames after `warm_up` untimed ones (they fill the
/// driver's shader and state caches). llvmpipe's query times only the recording
/// of the commands (it rasterises when flushed): there the wall clock is the frame
/// time; on a GPU both are.
pub fn gl_frames(
    gl: &crate::Context,
    frames: usize,
    warm_up: usize,
    mut draw: impl FnMut() -> crate::Result<()>,
) -> crate::Result<FrameTimes> {
    use glow::HasContext;
    let mut times = FrameTimes::default();
    // SAFETY: a query object on the current context, used once at a time.
    let q = unsafe {
        gl.create_query()
            .map_err(|e| crate::err!("glGenQueries: {e}"))?
    };
    let mut timed = || -> crate::Result<()> {
        for i in 0..frames + warm_up {
            // SAFETY: as above.
            unsafe {
                gl.finish();
                gl.begin_query(glow::TIME_ELAPSED, q);
            }
            let start = Instant::now();
            draw()?;
            // SAFETY: as above; the result waits for the frame.
            let ns = unsafe {
                gl.end_query(glow::TIME_ELAPSED);
                gl.finish();
                gl.get_query_parameter_u64(q, glow::QUERY_RESULT)
            };
            if i >= warm_up {
                times.wall_ms.push(start.elapsed().as_secs_f64() * 1e3);
                times.query_ms.push(ns as f64 / 1e6);
            }
        }
        Ok(())
    };
    let result = timed();
    // SAFETY: the query belongs to this context; deleted whether or not a draw failed.
    unsafe { gl.delete_query(q) };
    result.map(|()| times)
}

/// What [`gl_frames`] measured, a value a frame.
#[derive(Debug, Clone, Default)]
pub struct FrameTimes {
    pub wall_ms: Vec<f64>,
    pub query_ms: Vec<f64>,
}
