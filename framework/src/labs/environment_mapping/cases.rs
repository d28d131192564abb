//! The probes' inputs: the cases, sizes and states every probe of the lab runs on,
//! which the runs (probes.rs) and the checks (`grade.rs`) both read.

use crate::rng::Rng;
use glam::{Mat3, Vec2, Vec3};

/// Image size of the scene probes: small enough for llvmpipe, large enough for FLIP.
pub const IMAGE_SIZE: (u32, u32) = (256, 256);

/// A table probe's entries (64×64).
pub(super) use crate::grading::table::TABLE;

/// Task 1a: `u` of lengths 0.5 to 2 and unit `n`, then the edge cases: grazing
/// (`n·u` of 1e-4 of `|u|`), `u = ±n`, `u` along `n` scaled.
pub fn reflect_cases() -> Vec<(Vec3, Vec3)> {
    let mut rng = Rng::cases(21);
    let mut v: Vec<_> = (0..300)
        .map(|_| (rng.unit() * rng.range(0.5, 2.0), rng.unit()))
        .collect();
    for _ in 0..30 {
        let n = rng.unit();
        let t = n.any_orthonormal_vector();
        v.push(((t + n * 1e-4) * rng.range(0.5, 2.0), n));
    }
    v.extend([
        (Vec3::Z, Vec3::Z),
        (-Vec3::Y, Vec3::Y),
        (Vec3::X * 1.5, -Vec3::X),
    ]);
    v
}

/// The fixed view-to-world rotation of task 1b's probe (no axis left in place,
/// so that a lookup left in view space shows).
pub fn view_to_world() -> Mat3 {
    Mat3::from_euler(glam::EulerRot::YXZ, 2.1, -0.5, 0.3)
}

/// Task 1b, one per texel: view-space points in front of the eye and normals of
/// lengths 0.6 to 1.4 (interpolated normals are not unit), the last 64 at grazing.
pub fn view_cases() -> Vec<(Vec3, Vec3)> {
    let mut rng = Rng::cases(22);
    (0..TABLE)
        .map(|i| {
            let p = rng.in_box(Vec3::new(-3.0, -3.0, -12.0), Vec3::new(3.0, 3.0, -0.5));
            let n = if i >= TABLE - 64 {
                let u = p.normalize();
                (u.any_orthonormal_vector() - u * 1e-3).normalize()
            } else {
                rng.unit()
            };
            (p, n * rng.range(0.6, 1.4))
        })
        .collect()
}

/// Unit directions for the 2D parameterisations: random, the six axes, and
/// near (not at) the sphere map's singular `(0, 0, -1)`.
pub fn directions() -> Vec<Vec3> {
    let mut rng = Rng::cases(23);
    let mut v: Vec<Vec3> = (0..500).map(|_| rng.unit()).collect();
    v.extend([Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z]);
    v.extend([Vec3::new(0.01, 0.0, -1.0), Vec3::new(-0.003, 0.02, -1.0)].map(Vec3::normalize));
    v
}

/// The directions task 2d's probe maps: the cases, then one on each side of `rz = 0`.
pub fn dual_paraboloid_cases() -> Vec<Vec3> {
    directions()
        .into_iter()
        .chain([Vec3::X, Vec3::new(0.6, -0.8, 0.0)])
        .collect()
}

/// Where the sphere map's `m` is 0 or underflows in f32: every point of the rim
/// is right there.
pub fn antipode_cases() -> Vec<Vec3> {
    vec![
        Vec3::NEG_Z,
        Vec3::new(1e-30, 1e-30, -1.0),
        Vec3::new(-1e-25, 0.0, -1.0),
        Vec3::new(1e-8, 0.0, -1.0),
        Vec3::new(0.0, -1e-8, -1.0),
    ]
}

/// Task 3: directions of lengths 0.01 to 100, none on an edge.
pub fn cube_cases() -> Vec<Vec3> {
    let mut rng = Rng::cases(24);
    (0..600)
        .map(|_| rng.unit() * 10f32.powf(rng.range(-2.0, 2.0)))
        .collect()
}

/// The face side of the GPU probe's cube.
pub const GPU_SIZE: u32 = 8;

/// Texel centres of every face of a `GPU_SIZE` cube, scaled by powers of two
/// (exact), then the ties: the twelve edges and eight corners, scaled too.
pub fn texel_cases() -> (Vec<Vec3>, Vec<Vec3>) {
    let mut centres = vec![];
    for face in 0..6 {
        for j in 0..GPU_SIZE {
            for i in 0..GPU_SIZE {
                let st = crate::envmap::environment::texel_centre(i, j, (GPU_SIZE, GPU_SIZE));
                let scale = 2f32.powi((i + j) as i32 % 5 - 2);
                centres.push(crate::envmap::directions::cube_direction(face, st).as_vec3() * scale);
            }
        }
    }
    let mut ties = vec![];
    for a in [1.0f32, -1.0] {
        for b in [1.0f32, -1.0] {
            for c in [0.0f32, 0.5, -0.75] {
                ties.extend([Vec3::new(a, b, c), Vec3::new(a, c, b), Vec3::new(c, a, b)]);
            }
            ties.extend([Vec3::new(a, b, 1.0), Vec3::new(a, b, -1.0)]);
        }
    }
    let ties = ties
        .into_iter()
        .enumerate()
        .map(|(k, r)| r * 2f32.powi(k as i32 % 4 - 1))
        .collect();
    (centres, ties)
}

/// The face side of the upload probe's cube (levels 0 to 4).
pub const UPLOAD_SIZE: u32 = 16;

/// Six RGB float faces, each its own pattern of HDR values (0 to 20).
pub fn upload_faces() -> [Vec<f32>; 6] {
    let mut rng = Rng::cases(25);
    std::array::from_fn(|face| {
        (0..UPLOAD_SIZE * UPLOAD_SIZE * 3)
            .map(|k| face as f32 * 3.0 + rng.range(0.0, 2.0) + (k % 3) as f32)
            .collect()
    })
}

/// The GL state the upload probe reads after task 4, in this order.
pub const UPLOAD_STATE: [&str; 11] = [
    "min_filter",
    "mag_filter",
    "wrap_s",
    "wrap_t",
    "wrap_r",
    "seamless",
    "internal_format",
    "top_level_width",
    "bound",
    "base_level",
    "max_level",
];

/// Texel centres of a 64² sphere map (none lies on the rim: odd² + odd² is
/// never a multiple of 8).
pub fn inverse_grid() -> Vec<Vec2> {
    (0..64)
        .flat_map(|j| {
            (0..64).map(move |i| crate::envmap::environment::texel_centre(i, j, (64, 64)).as_vec2())
        })
        .collect()
}

/// [`directions`], then the poles and the seam (`s` 0 or 1 there), then the
/// first 64 of them scaled to lengths 0.01 to 100.
pub fn lat_long_cases() -> Vec<Vec3> {
    let mut v = directions();
    v.extend([Vec3::Y, -Vec3::Y, Vec3::Z, Vec3::new(0.6, 0.0, 0.8)]);
    let scaled: Vec<Vec3> = (0..64)
        .map(|k| v[k] * 10f32.powf(-2.0 + 4.0 * k as f32 / 63.0))
        .collect();
    v.extend(scaled);
    v
}
