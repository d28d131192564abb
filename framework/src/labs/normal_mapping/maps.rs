//! The lab's normal maps, made procedurally so every test knows the exact answer.

use super::Tasks;
use glam::{Vec2, Vec3};

/// The height of a running-bond brick wall at `uv` in `[0,1)²`: 4 × 8 bricks,
/// mortar grooves 0.15 deep, each brick bevelled over `BEVEL` of its size.
pub fn brick_height(uv: Vec2) -> f32 {
    const ROWS: f32 = 8.0;
    const COLS: f32 = 4.0;
    const MORTAR: f32 = 0.06;
    const BEVEL: f32 = 0.12;
    let y = uv.y * ROWS;
    let row = y.floor();
    let x = uv.x * COLS + 0.5 * (row % 2.0);
    let (fx, fy) = (x.fract(), y.fract());
    // Distance to the nearest joint, in brick-heights.
    let d = (fx.min(1.0 - fx) * ROWS / COLS).min(fy.min(1.0 - fy)) - MORTAR * 0.5;
    if d <= 0.0 {
        0.0
    } else {
        0.15 + 0.85 * (d / BEVEL).min(1.0)
    }
}

/// Tangent-space normals of a height field by central differences (texel units),
/// `strength` scaling the slopes; the texture repeats, so differences wrap.
pub fn normals_from_height(size: u32, strength: f32, h: impl Fn(Vec2) -> f32) -> Vec<Vec3> {
    let at = |x: i64, y: i64| {
        let s = size as i64;
        h(Vec2::new(
            (x.rem_euclid(s) as f32 + 0.5) / size as f32,
            (y.rem_euclid(s) as f32 + 0.5) / size as f32,
        ))
    };
    let mut out = Vec::with_capacity((size * size) as usize);
    for y in 0..size as i64 {
        for x in 0..size as i64 {
            let dx = (at(x + 1, y) - at(x - 1, y)) * 0.5 * strength;
            let dy = (at(x, y + 1) - at(x, y - 1)) * 0.5 * strength;
            out.push(Vec3::new(-dx, -dy, 1.0).normalize());
        }
    }
    out
}

/// The brick normal map, encoded to RGBA8 by the side's task 5 (`encode_normal`),
/// rows from `v = 0` upwards as GL reads texture rows.
pub fn brick_map(tasks: &dyn Tasks, size: u32) -> image::RgbaImage {
    let normals = normals_from_height(size, 3.0, brick_height);
    let mut img = image::RgbaImage::new(size, size);
    for (i, n) in normals.iter().enumerate() {
        let [r, g, b] = tasks.encode_normal(*n);
        img.put_pixel(
            i as u32 % size,
            i as u32 / size,
            image::Rgba([r, g, b, 255]),
        );
    }
    img
}

/// A flat tangent-space map as exact floats (0.5, 0.5, 1): decodes to exactly (0, 0, 1).
pub fn flat_map_f32(size: u32) -> Vec<f32> {
    [0.5, 0.5, 1.0, 1.0].repeat((size * size) as usize)
}

/// The unit sphere's own normals stored in object space over its UV square
/// (as `geometry::uv_sphere` parameterises it), encoded `[-1,1] -> [0,1]`, as floats.
pub fn sphere_object_space_map_f32(width: u32, height: u32) -> Vec<f32> {
    let mut out = Vec::with_capacity((width * height * 4) as usize);
    for y in 0..height {
        for x in 0..width {
            let (u, v) = (
                (x as f32 + 0.5) / width as f32,
                (y as f32 + 0.5) / height as f32,
            );
            let (phi, theta) = (u * std::f32::consts::TAU, (v - 0.5) * std::f32::consts::PI);
            let n = Vec3::new(
                theta.cos() * phi.cos(),
                theta.sin(),
                -theta.cos() * phi.sin(),
            );
            out.extend([n.x * 0.5 + 0.5, n.y * 0.5 + 0.5, n.z * 0.5 + 0.5, 1.0]);
        }
    }
    out
}
