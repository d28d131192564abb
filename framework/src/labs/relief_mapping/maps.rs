//! The lab's procedural height maps and their colour (albedo) textures: no asset
//! files, every texel a formula. A tile is 128 × 128 texels and repeats.

use crate::cpu::HeightSurface;

pub const TILE: usize = 128;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapKind {
    /// Bricks with bevelled edges and mortar: steep but continuous.
    Bricks,
    /// Smooth domes: what plain parallax mapping handles best.
    Bumps,
    /// A checkerboard of heights 0 and 1: steps one texel wide (the stress case).
    Steps,
    /// All heights 0: a flat floor at depth `scale`.
    Zeros,
    /// All heights 1: the polygon's own plane.
    Ones,
}

/// Heights in `[0, 1]` (rows from v = 0 up) and the albedo, linear RGBA8.
#[derive(Debug, Clone)]
pub struct Maps {
    pub kind: MapKind,
    /// Rows from v = 0 up, `TILE` a row.
    pub heights: Vec<f32>,
    pub albedo: image::RgbaImage,
}

fn hash(i: i64, j: i64) -> f32 {
    let mut x = (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
        ^ (j as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F);
    x ^= x >> 29;
    x = x.wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x ^= x >> 32;
    (x >> 40) as f32 / (1u64 << 24) as f32
}

fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Bricks 64 × 32 texels, rows offset by half a brick: (height, albedo) at texel (x, y).
fn brick(x: usize, y: usize) -> (f32, [f32; 3]) {
    let (bw, bh, mortar, bevel) = (64.0, 32.0, 2.0, 5.0);
    let (fx, fy) = (x as f32 + 0.5, y as f32 + 0.5);
    let row = (fy / bh).floor();
    let shift = if row as i64 % 2 == 0 { 0.0 } else { bw / 2.0 };
    let col = ((fx + shift) / bw).floor();
    let (lx, ly) = ((fx + shift) - col * bw, fy - row * bh);
    // Distance to the brick's edge, in texels.
    let edge = lx.min(bw - lx).min(ly).min(bh - ly);
    let id = (col as i64).rem_euclid((TILE as f32 / bw) as i64 + 1);
    let top = 0.8 + 0.2 * hash(id, row as i64);
    let h = 0.12 + (top - 0.12) * smoothstep(mortar, mortar + bevel, edge);
    if edge < mortar {
        return (0.12, [0.55, 0.54, 0.5]);
    }
    let shade = 0.8 + 0.4 * hash(row as i64, id + 7);
    // A fine check, so that a texture coordinate off by a few texels shows.
    let fine = if (x / 4 + y / 4) & 1 == 0 { 1.0 } else { 0.85 };
    (
        h,
        [0.5 * shade * fine, 0.2 * shade * fine, 0.13 * shade * fine],
    )
}

fn checker(x: usize, y: usize, size: usize) -> [f32; 3] {
    if (x / size + y / size) & 1 == 0 {
        [0.7, 0.62, 0.35]
    } else {
        [0.2, 0.35, 0.55]
    }
}

impl Maps {
    pub fn new(kind: MapKind) -> Self {
        let mut heights = vec![0.0f32; TILE * TILE];
        let mut albedo = image::RgbaImage::new(TILE as u32, TILE as u32);
        for y in 0..TILE {
            for x in 0..TILE {
                let (h, c) = match kind {
                    MapKind::Bricks => brick(x, y),
                    MapKind::Bumps => {
                        let (u, v) = (
                            (x as f32 + 0.5) / TILE as f32,
                            (y as f32 + 0.5) / TILE as f32,
                        );
                        let tau = std::f32::consts::TAU;
                        let h = 0.5 + 0.5 * (2.0 * tau * u).sin() * (2.0 * tau * v).sin();
                        (h, checker(x, y, 8))
                    }
                    MapKind::Steps => {
                        let h = if (x / 16 + y / 16) & 1 == 0 { 1.0 } else { 0.0 };
                        (h, checker(x, y, 4))
                    }
                    MapKind::Zeros => (0.0, checker(x, y, 8)),
                    MapKind::Ones => (1.0, checker(x, y, 8)),
                };
                heights[y * TILE + x] = h;
                // Rows of the image are top-down: v = 0 is the last row.
                let px = image::Rgba([
                    (c[0] * 255.0).round() as u8,
                    (c[1] * 255.0).round() as u8,
                    (c[2] * 255.0).round() as u8,
                    255,
                ]);
                albedo.put_pixel(x as u32, (TILE - 1 - y) as u32, px);
            }
        }
        Self {
            kind,
            heights,
            albedo,
        }
    }

    /// The exact surface the variants approximate, at depth `scale`.
    pub fn surface(&self, scale: f32) -> HeightSurface {
        HeightSurface {
            width: TILE,
            height: TILE,
            heights: self.heights.iter().map(|&h| h as f64).collect(),
            scale: scale as f64,
        }
    }

    /// Unit tangent-space normals of `z = scale (h - 1)` at the texel centres, by
    /// central differences one texel apart (task 1's formula, computed once):
    /// RGBA32F, rows from v = 0 up, as GL stores them.
    pub fn normal_map(&self, scale: f32) -> Vec<f32> {
        let (w, h) = (TILE as i64, TILE as i64);
        let at = |x: i64, y: i64| self.heights[(y.rem_euclid(h) * w + x.rem_euclid(w)) as usize];
        let mut out = Vec::with_capacity(TILE * TILE * 4);
        for y in 0..h {
            for x in 0..w {
                let hu = (at(x + 1, y) - at(x - 1, y)) * (w as f32 / 2.0);
                let hv = (at(x, y + 1) - at(x, y - 1)) * (h as f32 / 2.0);
                let n = glam::Vec3::new(-scale * hu, -scale * hv, 1.0).normalize();
                out.extend([n.x, n.y, n.z, 0.0]);
            }
        }
        out
    }
}

/// Bilinear sampling with repeat, between texel centres, as GL's LINEAR filter.
pub fn bilinear(
    width: usize,
    height: usize,
    uv: glam::DVec2,
    texel: impl Fn(usize, usize) -> glam::DVec3,
) -> glam::DVec3 {
    let x = uv.x * width as f64 - 0.5;
    let y = uv.y * height as f64 - 0.5;
    let (i, j) = (x.floor(), y.floor());
    let (fx, fy) = (x - i, y - j);
    let wrap = |a: f64, n: usize| (a as i64).rem_euclid(n as i64) as usize;
    let (i0, j0) = (wrap(i, width), wrap(j, height));
    let (i1, j1) = ((i0 + 1) % width, (j0 + 1) % height);
    let a = texel(i0, j0).lerp(texel(i1, j0), fx);
    let b = texel(i0, j1).lerp(texel(i1, j1), fx);
    a.lerp(b, fy)
}
