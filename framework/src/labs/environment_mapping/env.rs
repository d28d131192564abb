//! The lab's own measure of its maps; the environments themselves are
//! [`crate::envmap::environment`]'s, shared with the other environment labs.

/// A map's texel count for `size` (a cube face's side; the 2D maps' height).
pub fn texels(kind: super::render::Mapping, size: u32) -> u64 {
    use super::render::Mapping::*;
    let n = size as u64 * size as u64;
    match kind {
        Cube => 6 * n,
        SphereMap => n,
        DualParaboloid | LatLong => 2 * n,
    }
}
