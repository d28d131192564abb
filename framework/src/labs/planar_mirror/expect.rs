//! The answers the lab's checks compare with, computed from the probes' cases
//! on the trusted side alone ([`crate::lab::Ran::expects`]): the code a
//! students' edition leaves out, its public cases' answers recorded instead.

use super::cases;
use glam::{Vec3, Vec4};

fn wide(v: impl IntoIterator<Item = f32>) -> Vec<f64> {
    v.into_iter().map(f64::from).collect()
}

/// Tasks 1a and 1b: `I - 2nnᵀ` with translation `2(p·n)n`, per plane of
/// [`cases::plane_cases`].
pub fn reflections() -> Vec<f64> {
    wide(
        cases::plane_cases()
            .iter()
            .flat_map(|(n, p)| super::scene::householder(*n, *p).to_cols_array()),
    )
}

/// Task 2: `view · M` per case; `swapped`: `M · view`, the mistake a check names.
pub fn views(swapped: bool) -> Vec<f64> {
    wide(
        cases::view_cases()
            .iter()
            .flat_map(|(v, m)| if swapped { *m * *v } else { *v * *m }.to_cols_array()),
    )
}

/// Task 3a: `(n, -n·p)` per plane.
pub fn planes() -> Vec<f64> {
    wide(
        cases::plane_cases()
            .iter()
            .flat_map(|(n, p)| n.extend(-n.dot(*p)).to_array()),
    )
}

/// Task 3b: `dot(plane, (p, 1))` per case.
pub fn distances() -> Vec<f64> {
    let (points, planes) = cases::clip_cases();
    wide(
        points
            .chunks(4)
            .zip(planes.chunks(4))
            .map(|(p, q)| Vec4::from_slice(q).dot(Vec3::from_slice(p).extend(1.0))),
    )
}

/// Task 4: each pixel's number of covering quads.
pub fn counts() -> Vec<f64> {
    use super::playground::{counter_quads, coverage_counts, COUNTER_SIZE};
    let (quads, _) = counter_quads();
    coverage_counts(&quads, COUNTER_SIZE)
        .into_iter()
        .map(f64::from)
        .collect()
}
