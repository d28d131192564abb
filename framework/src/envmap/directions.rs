//! Directions the environment labs share, exact in f64 and written from the
//! slides and the GL specification (not from either side's code): the slide's
//! reflected vector, the latitude-longitude lookup of a panorama, and the cube
//! map's face table with the tie rule of the GPU the grader runs on. They are
//! environment_mapping's answers (tasks 1a, 2e and 3) and the truth the other
//! three labs' ground truths are made of.

use super::environment::Environment;
use glam::{DVec2, DVec3, Vec3};

/// The slide's `r = u - 2 n (n·u)`: the ground truths' alone.
#[cfg(feature = "truth")]
pub fn reflect(u: DVec3, n: DVec3) -> DVec3 {
    u - 2.0 * n * n.dot(u)
}

/// Latitude-longitude: `s = ½ + atan2(rx, -rz) / 2π` (½ looks down -Z, +X to
/// the right), `t = acos(ry) / π` (0 at +Y, the image's top row).
pub fn lat_long(r: DVec3) -> DVec2 {
    let r = r.normalize();
    DVec2::new(
        0.5 + r.x.atan2(-r.z) / std::f64::consts::TAU,
        r.y.clamp(-1.0, 1.0).acos() / std::f64::consts::PI,
    )
}

/// The faces in GL's order, `GL_TEXTURE_CUBE_MAP_POSITIVE_X + i`.
pub const FACES: [&str; 6] = ["+X", "-X", "+Y", "-Y", "+Z", "-Z"];

/// GL 4.5 core, table 8.19: per face, `(sc, tc, ma)` as indices into `r` with signs.
const TABLE: [[(usize, f64); 3]; 6] = [
    [(2, -1.0), (1, -1.0), (0, 1.0)],
    [(2, 1.0), (1, -1.0), (0, 1.0)],
    [(0, 1.0), (2, 1.0), (1, 1.0)],
    [(0, 1.0), (2, -1.0), (1, 1.0)],
    [(0, 1.0), (1, -1.0), (2, 1.0)],
    [(0, -1.0), (1, -1.0), (2, 1.0)],
];

/// The major axis: the largest `|r_i|`; where two or three tie (the cube's
/// edges and corners, which the specification leaves to the implementation)
/// Mesa's rule, which `tests/suite/environment_mapping_expectations.rs` checks on the
/// GPU: Z before Y before X... as measured and stated in the handout.
pub fn major_axis(r: DVec3) -> usize {
    let a = r.abs();
    if a.z >= a.x && a.z >= a.y {
        2
    } else if a.y >= a.x {
        1
    } else {
        0
    }
}

/// The face and `(s, t)` of the slide: `s = (sc / |ma| + 1) / 2`, `t = (tc / |ma| + 1) / 2`.
pub fn cube_face(r: DVec3) -> (usize, DVec2) {
    let axis = major_axis(r);
    let face = 2 * axis + usize::from(r[axis] < 0.0);
    let [(sc, ss), (tc, ts), _] = TABLE[face];
    let ma = r[axis].abs();
    (
        face,
        DVec2::new((ss * r[sc] / ma + 1.0) * 0.5, (ts * r[tc] / ma + 1.0) * 0.5),
    )
}

/// The direction through `(s, t)` of `face`: the table read backwards.
pub fn cube_direction(face: usize, st: DVec2) -> DVec3 {
    let [(sc, ss), (tc, ts), (ma, _)] = TABLE[face];
    let mut r = DVec3::ZERO;
    r[sc] = ss * (2.0 * st.x - 1.0);
    r[tc] = ts * (2.0 * st.y - 1.0);
    r[ma] = if face.is_multiple_of(2) { 1.0 } else { -1.0 };
    r
}

/// One level of `size`² texels a face (RGB, row `j` at `t = (j + ½) / size`)
/// of `env`, each texel the environment at its centre's direction.
pub fn cube_faces(env: &Environment, size: u32) -> [Vec<f32>; 6] {
    cube_faces_of(size, |d| env.radiance(d))
}

/// [`cube_faces`] of any radiance function of a unit direction.
pub fn cube_faces_of(size: u32, radiance: impl Fn(Vec3) -> Vec3) -> [Vec<f32>; 6] {
    std::array::from_fn(|face| {
        let mut out = Vec::with_capacity((size * size * 3) as usize);
        for j in 0..size {
            for i in 0..size {
                let st = DVec2::new(i as f64 + 0.5, j as f64 + 0.5) / size as f64;
                out.extend(radiance(cube_direction(face, st).normalize().as_vec3()).to_array());
            }
        }
        out
    })
}

/// Samples a side of each pixel gets in [`mirror_picture`]: the picture of a
/// pixel is the average over its area (what trilinear filtering approximates),
/// not one point of it, which high frequencies of the environment would alias.
pub const SUBSAMPLES: u32 = 4;
