//! The answers the lab's checks compare with that are not the solution's
//! output, computed from the probes' cases on the trusted side alone
//! ([`crate::lab::Ran::expects`]); the ray-traced surfaces are recorded with
//! the reference's variant probes.

use super::cases;

/// The layer count of each of `layer_count`'s cases: `lerp(max, min,
/// clamp(N·V, 0, 1))` rounded to the nearest whole number.
pub fn layers() -> Vec<f64> {
    let (a, b) = cases::table_inputs("layer_count");
    a.chunks(4)
        .zip(b.chunks(4))
        .map(|(a, b)| {
            let (lo, hi, nv) = (a[0], a[1], b[3].clamp(0.0, 1.0));
            (hi + (lo - hi) * nv + 0.5).floor() as f64
        })
        .collect()
}
