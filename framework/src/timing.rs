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
