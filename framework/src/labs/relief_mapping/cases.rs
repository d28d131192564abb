//! The probes' inputs: the cases, sizes and states every probe of the lab runs on,
//! which the runs (probes.rs) and the checks (`grade.rs`) both read.

use super::scene::{self};
use crate::rng::Rng;

/// The GLSL tasks, in handout order: each a table probe (`u_task` of table_probe.frag).
pub const TASKS: [&str; 8] = [
    "bump_normal",
    "parallax",
    "parallax_limited",
    "layer_count",
    "linear_search",
    "occlusion_interpolate",
    "binary_refine",
    "displace",
];

/// The scenes of a variant's probe: the graded ones and the flat maps.
pub fn probe_scenes() -> Vec<&'static str> {
    scene::SCENES
        .iter()
        .chain(&scene::STRESS_SCENES)
        .copied()
        .collect()
}

/// The table of inputs: `a` = (u, v, scale, layers), `b` = (view vector, w) with
/// w = refinements for task 4 and N·V for task 3a (and a = (min, max, ...) there).
/// Some scales are exactly 0 and some views graze at N·V = 0.02. For `displace`,
/// `b` is the normal: a unit vector of any direction, as on a curved mesh (the
/// polygon's is always +z), and the point is [`displace_points`]'s, not (u, v, 0).
pub fn table_inputs(task: &str) -> (Vec<f32>, Vec<f32>) {
    let mut rng = Rng::cases(51);
    let (mut a, mut b) = (vec![], vec![]);
    for i in 0..64 * 64 {
        let uv = rng.vec2(-2.0, 2.0);
        let scale = if i % 16 == 0 {
            0.0
        } else {
            rng.range(0.0, 0.1)
        };
        let layers = (1 + rng.below(64)) as f32;
        let z = if i % 32 == 1 {
            0.02
        } else {
            rng.range(0.02, 1.0)
        };
        let xy = rng.vec2(-1.0, 1.0).normalize_or(glam::Vec2::X) * (1.0 - z * z).sqrt();
        let w = match task {
            "layer_count" => rng.range(-0.2, 1.2),
            _ => rng.below(9) as f32,
        };
        if task == "layer_count" {
            a.extend([
                rng.range(1.0, 16.0).round(),
                rng.range(16.0, 64.0).round(),
                0.0,
                0.0,
            ]);
        } else {
            a.extend([uv.x, uv.y, scale, layers]);
        }
        b.extend([xy.x, xy.y, z, w]);
    }
    if task == "displace" {
        let mut rng = Rng::cases(53);
        for n in b.chunks_mut(4) {
            let d = rng.vec3(-1.0, 1.0).normalize_or(glam::Vec3::Y);
            n[..3].copy_from_slice(&d.to_array());
        }
    }
    (a, b)
}

/// The points `displace` moves, one a case: anywhere in [-2, 2]³, unrelated to
/// the texture coordinates (on a curved mesh they are not the point's x and y).
pub fn displace_points() -> Vec<f32> {
    let mut rng = Rng::cases(52);
    (0..64 * 64)
        .flat_map(|_| rng.vec3(-2.0, 2.0).extend(0.0).to_array())
        .collect()
}

/// Image size of the scene probes: small enough for llvmpipe, large enough for FLIP.
pub const IMAGE_SIZE: (u32, u32) = (320, 240);

/// The note of a record that says why scene `name` was not drawn: its tests
/// fail with it, the probe's other scenes are graded.
pub fn not_drawn(name: &str) -> String {
    format!("{name}.not_drawn")
}

/// What a pixel where nothing is drawn holds: a signalling NaN, which no
/// arithmetic makes (a student's NaN coordinates are quiet ones, and kept).
const NO_PIXEL: u32 = 0x7f80_0001;

/// Texture coordinates a pixel, `None` where nothing is drawn, as a picture
/// of their exact floats (`u` then `v` a pixel).
pub fn uv_image(uv: impl Iterator<Item = Option<glam::DVec2>>) -> image::RgbaImage {
    let none = f32::from_bits(NO_PIXEL);
    let floats: Vec<f32> = uv
        .flat_map(|p| p.map_or([none; 2], |p| p.as_vec2().to_array()))
        .collect();
    crate::grading::numbers::floats_image(&floats, 2 * IMAGE_SIZE.0)
}

/// [`uv_image`] read back.
pub fn image_uv(img: &image::RgbaImage) -> Vec<Option<glam::Vec2>> {
    crate::grading::numbers::image_floats(img)
        .chunks(2)
        .map(|c| (c[0].to_bits() != NO_PIXEL).then(|| glam::Vec2::new(c[0], c[1])))
        .collect()
}
