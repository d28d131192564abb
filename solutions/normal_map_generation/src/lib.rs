//! Lab `normal_map_generation`, reference solution. The same file as
//! `exercises/normal_map_generation/src/lib.rs`, completed.

use framework::cpu::{Bvh, Hit};
use framework::geometry::MeshData;
use framework::glam::{Vec2, Vec3, Vec4};
use framework::labs::normal_map_generation::{
    normal_at, Border, Convention, HeightField, HeightParams, Kernel, Tasks,
};
use std::ops::Range;

pub struct Solution;

/// Index `i` of a row or column of `n`, brought inside by `border`.
fn index(i: i64, n: usize, border: Border) -> usize {
    match border {
        Border::Wrap => i.rem_euclid(n as i64) as usize,
        Border::Clamp => i.clamp(0, n as i64 - 1) as usize,
    }
}

impl Tasks for Solution {
    fn height_at(&self, h: &HeightField, x: i64, y: i64, border: Border) -> f32 {
        h.get(index(x, h.width, border), index(y, h.height, border))
    }

    fn gradient(&self, at: &dyn Fn(i64, i64) -> f32, kernel: Kernel) -> Vec2 {
        match kernel {
            Kernel::Central => Vec2::new(at(1, 0) - at(-1, 0), at(0, 1) - at(0, -1)) * 0.5,
            Kernel::Sobel => {
                let gx = (at(1, 1) - at(-1, 1))
                    + 2.0 * (at(1, 0) - at(-1, 0))
                    + (at(1, -1) - at(-1, -1));
                let gy = (at(-1, 1) - at(-1, -1))
                    + 2.0 * (at(0, 1) - at(0, -1))
                    + (at(1, 1) - at(1, -1));
                Vec2::new(gx, gy) / 8.0
            }
        }
    }

    fn tangent_normal(&self, g: Vec2, strength: f32, convention: Convention) -> Vec3 {
        // The surface z = s h(x, y) has tangents (1, 0, s hx) and (0, 1, s hy):
        // their cross product is (-s hx, -s hy, 1).
        let n = Vec3::new(-strength * g.x, -strength * g.y, 1.0).normalize();
        match convention {
            Convention::OpenGl => n,
            Convention::DirectX => Vec3::new(n.x, -n.y, n.z),
        }
    }

    /// The same formulas as `gradient` and `tangent_normal`, in the same order
    /// (so the same bits), with the rows looked up once a row, and the interior
    /// free of the border rule and of branches, so that the compiler vectorises it.
    fn normal_rows(&self, h: &HeightField, p: &HeightParams, rows: Range<usize>, out: &mut [Vec3]) {
        let w = h.width;
        let row = |y: i64| &h.data[index(y, h.height, p.border) * w..][..w];
        let flip = match p.convention {
            Convention::OpenGl => 1.0,
            Convention::DirectX => -1.0,
        };
        let s = p.strength;
        let normal = |gx: f32, gy: f32| {
            let (x, y) = (-s * gx, -s * gy);
            let inv = 1.0 / (x * x + y * y + 1.0).sqrt();
            Vec3::new(x * inv, y * inv * flip, inv)
        };
        for (i, y) in rows.enumerate() {
            let (dn, mid, up) = (row(y as i64 - 1), row(y as i64), row(y as i64 + 1));
            let out = &mut out[i * w..(i + 1) * w];
            if w > 2 {
                let taps = dn.windows(3).zip(mid.windows(3)).zip(up.windows(3));
                let inner = out[1..w - 1].iter_mut().zip(taps);
                match p.kernel {
                    Kernel::Central => {
                        for (o, ((d, m), u)) in inner {
                            *o = normal((m[2] - m[0]) * 0.5, (u[1] - d[1]) * 0.5);
                        }
                    }
                    Kernel::Sobel => {
                        for (o, ((d, m), u)) in inner {
                            let gx = (u[2] - u[0]) + 2.0 * (m[2] - m[0]) + (d[2] - d[0]);
                            let gy = (u[0] - d[0]) + 2.0 * (u[1] - d[1]) + (u[2] - d[2]);
                            *o = normal(gx / 8.0, gy / 8.0);
                        }
                    }
                }
            }
            // The first and last columns, through the border rule.
            for x in [0, w - 1] {
                out[x] = normal_at(self, h, p, x, y);
            }
        }
    }

    fn rasterize_uv(&self, uv: [Vec2; 3], width: u32, height: u32) -> Vec<(u32, u32, Vec3)> {
        let size = Vec2::new(width as f32, height as f32);
        let [a, b, c] = uv.map(|q| q * size);
        let area = (b - a).perp_dot(c - a);
        if area == 0.0 || !area.is_finite() {
            return vec![];
        }
        let (lo, hi) = (a.min(b).min(c), a.max(b).max(c));
        // Texel x has its centre at x + 1/2.
        let x0 = (lo.x - 0.5).ceil().max(0.0) as u32;
        let y0 = (lo.y - 0.5).ceil().max(0.0) as u32;
        let x1 = ((hi.x - 0.5).floor() as i64).min(width as i64 - 1);
        let y1 = ((hi.y - 0.5).floor() as i64).min(height as i64 - 1);
        let mut out = vec![];
        for y in y0 as i64..=y1 {
            for x in x0 as i64..=x1 {
                let q = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                // Each corner's weight: the area of the triangle opposite it.
                let w = Vec3::new(
                    (b - q).perp_dot(c - q),
                    (c - q).perp_dot(a - q),
                    (a - q).perp_dot(b - q),
                ) / area;
                if w.min_element() >= 0.0 {
                    out.push((x as u32, y as u32, w));
                }
            }
        }
        out
    }

    fn cast(&self, high: &Bvh, p: Vec3, n: Vec3, cage: f32) -> Option<Hit> {
        match (high.intersect(p, n, cage), high.intersect(p, -n, cage)) {
            (Some(f), Some(b)) => Some(if b.t < f.t { b } else { f }),
            (f, b) => f.or(b),
        }
    }

    fn hit_normal(&self, high: &MeshData, hit: &Hit) -> Vec3 {
        let [a, b, c] = high.triangle(hit.triangle as usize);
        let w = hit.weights();
        (high.normals[a] * w.x + high.normals[b] * w.y + high.normals[c] * w.z).normalize_or_zero()
    }

    fn to_tangent_space(&self, n_obj: Vec3, normal: Vec3, tangent: Vec4) -> Vec3 {
        // Gram-Schmidt as in the normal_mapping lab, B' = m (N x T').
        let n = normal.normalize();
        let t = (tangent.truncate() - n * n.dot(tangent.truncate())).normalize();
        let b = tangent.w * n.cross(t);
        Vec3::new(t.dot(n_obj), b.dot(n_obj), n.dot(n_obj))
    }

    fn dilate(&self, map: &mut [Vec3], covered: &mut [bool], width: usize, passes: u32) {
        let height = map.len() / width;
        for _ in 0..passes {
            // Only texels covered before this round are read, and those are not
            // written this round: the map needs no copy, the coverage does.
            let before = covered.to_vec();
            let mut changed = false;
            for y in 0..height {
                for x in 0..width {
                    if before[y * width + x] {
                        continue;
                    }
                    let mut sum = Vec3::ZERO;
                    let mut count = 0;
                    for ny in y.saturating_sub(1)..(y + 2).min(height) {
                        for nx in x.saturating_sub(1)..(x + 2).min(width) {
                            if before[ny * width + nx] {
                                sum += map[ny * width + nx];
                                count += 1;
                            }
                        }
                    }
                    if count > 0 {
                        map[y * width + x] = sum.normalize_or_zero();
                        covered[y * width + x] = true;
                        changed = true;
                    }
                }
            }
            if !changed {
                break;
            }
        }
    }
}
