//! The probes' inputs: the cases, sizes and states every probe of the lab runs on,
//! which the runs (probes.rs) and the checks (`grade.rs`) both read.

use super::height::Waves;
use super::{meshes, Border, Convention, HeightField, HeightParams, Kernel};
use crate::cpu::{Bvh, Hit};
use crate::rng::Rng;
use glam::{Vec2, Vec3, Vec4};

pub const BORDERS: [Border; 2] = [Border::Wrap, Border::Clamp];

pub const KERNELS: [Kernel; 2] = [Kernel::Central, Kernel::Sobel];

/// A small field of random heights, odd sizes so that wrap and clamp differ everywhere.
pub fn random_field(w: usize, h: usize, seed: u64) -> HeightField {
    let mut rng = Rng::cases(seed);
    HeightField {
        width: w,
        height: h,
        data: (0..w * h).map(|_| rng.f32()).collect(),
    }
}

/// Texels asked of `height_at`: inside, just outside, and several sizes away.
pub fn height_at_cases() -> Vec<(i64, i64)> {
    let mut rng = Rng::cases(21);
    let mut v: Vec<(i64, i64)> = (0..300)
        .map(|_| (rng.below(41) as i64 - 20, rng.below(31) as i64 - 15))
        .collect();
    v.extend([(0, 0), (-1, -1), (7, 5), (6, 4), (-7, -5), (-8, 0), (0, -6)]);
    v
}

/// The fields the gradient probes run on: an analytic wave and random noise.
pub fn gradient_fields() -> [HeightField; 2] {
    [waves().field(), random_field(13, 9, 22)]
}

pub fn waves() -> Waves {
    Waves {
        width: 64,
        height: 48,
        fx: 3.0,
        fy: 2.0,
    }
}

/// `(gradient, strength, convention)` inputs of task 1c.
pub fn tangent_normal_cases() -> Vec<(Vec2, f32, Convention)> {
    let mut rng = Rng::cases(23);
    let mut v: Vec<_> = (0..300)
        .map(|i| {
            let c = if i % 2 == 0 {
                Convention::OpenGl
            } else {
                Convention::DirectX
            };
            (rng.vec2(-0.5, 0.5), rng.range(0.0, 20.0), c)
        })
        .collect();
    v.push((Vec2::ZERO, 5.0, Convention::OpenGl));
    v.push((Vec2::new(1e3, -1e3), 1e3, Convention::DirectX)); // a cliff
    v.push((Vec2::new(0.3, 0.2), 0.0, Convention::DirectX)); // no relief
    v
}

/// The parameters of the whole-map probes, one per wave map.
pub fn map_params() -> Vec<HeightParams> {
    let mut v = vec![];
    for kernel in KERNELS {
        for border in BORDERS {
            for convention in [Convention::OpenGl, Convention::DirectX] {
                v.push(HeightParams {
                    kernel,
                    border,
                    strength: 6.0,
                    convention,
                });
            }
        }
    }
    v
}

/// UV triangles for a 32×24 map: random ones in both windings, and edge cases.
pub fn raster_cases() -> Vec<[Vec2; 3]> {
    let mut rng = Rng::cases(24);
    let mut v: Vec<[Vec2; 3]> = (0..60)
        .map(|_| {
            [
                rng.vec2(-0.1, 1.1),
                rng.vec2(-0.1, 1.1),
                rng.vec2(-0.1, 1.1),
            ]
        })
        .collect();
    let (a, b, c) = (
        Vec2::new(0.1, 0.1),
        Vec2::new(0.9, 0.2),
        Vec2::new(0.4, 0.8),
    );
    v.push([a, b, c]);
    v.push([a, c, b]); // the other winding
    v.push([a, b, (a + b) * 0.5]); // no area
    v.push([Vec2::splat(0.5); 3]);
    // Edges through texel centres: x = 4.5/32, y = 2.5/24.
    v.push([
        Vec2::new(4.5 / 32.0, 2.5 / 24.0),
        Vec2::new(20.5 / 32.0, 2.5 / 24.0),
        Vec2::new(4.5 / 32.0, 18.5 / 24.0),
    ]);
    v.push([
        Vec2::new(0.50, 0.50),
        Vec2::new(0.51, 0.50),
        Vec2::new(0.50, 0.51),
    ]); // tiny
    v.push([
        Vec2::new(2.0, 2.0),
        Vec2::new(3.0, 2.0),
        Vec2::new(2.0, 3.0),
    ]); // outside
    v
}

pub const RASTER_SIZE: (u32, u32) = (32, 24);

/// The high-poly of the ray probes: the bumpy sphere, coarse (fast to build).
pub fn ray_mesh() -> MeshAndBvh {
    let mesh = meshes::BumpySphere::default().mesh(64, 32);
    let bvh = Bvh::new(&mesh);
    MeshAndBvh { mesh, bvh }
}

pub struct MeshAndBvh {
    pub mesh: crate::geometry::MeshData,
    pub bvh: Bvh,
}

/// `(p, n, cage)`: points inside, outside and on the sphere of radius 1 with
/// normals in and out, cages from none to ample.
pub fn cast_cases() -> Vec<(Vec3, Vec3, f32)> {
    let mut rng = Rng::cases(25);
    let mut v: Vec<_> = (0..300)
        .map(|i| {
            let d = rng.unit();
            let r = rng.range(0.85, 1.15);
            let n = match i % 3 {
                0 => d,
                1 => -d,
                _ => (d + rng.vec3(-0.3, 0.3)).normalize(),
            };
            (d * r, n, [0.02, 0.1, 0.3][i % 3])
        })
        .collect();
    v.push((Vec3::ZERO, Vec3::X, 0.5)); // the cage reaches nothing
    v.push((Vec3::new(0.0, 0.0, 3.0), Vec3::Z, 0.5)); // far outside
    v.push((Vec3::new(0.0, 0.0, 1.0), Vec3::Z, 0.0)); // no cage
    v
}

/// `(n_obj, normal, tangent)` inputs of task 2d, as interpolation leaves them.
pub fn tangent_space_cases() -> Vec<(Vec3, Vec3, Vec4)> {
    let mut rng = Rng::cases(26);
    (0..300)
        .map(|i| {
            let n = rng.unit();
            let t =
                (rng.unit() - n * 0.8 * n.dot(rng.unit())).normalize_or(n.any_orthonormal_vector());
            let m = if i % 2 == 0 { 1.0 } else { -1.0 };
            let n_obj = (n + rng.vec3(-0.6, 0.6)).normalize();
            (
                n_obj,
                n * rng.range(0.7, 1.3),
                (t * rng.range(0.7, 1.3)).extend(m),
            )
        })
        .collect()
}

/// A 48×32 map: three covered discs with random unit normals, the rest empty.
pub fn dilate_case() -> (Vec<Vec3>, Vec<bool>, usize) {
    let (w, h) = (48usize, 32usize);
    let mut rng = Rng::cases(27);
    let discs = [(10.0, 10.0, 6.0), (30.0, 20.0, 8.0), (44.0, 4.0, 3.0)];
    let mut map = vec![Vec3::ZERO; w * h];
    let mut covered = vec![false; w * h];
    for y in 0..h {
        for x in 0..w {
            if discs
                .iter()
                .any(|(cx, cy, r)| (x as f32 - cx).powi(2) + (y as f32 - cy).powi(2) <= r * r)
            {
                map[y * w + x] = rng.unit();
                covered[y * w + x] = true;
            }
        }
    }
    (map, covered, w)
}

pub const DILATE_PASSES: u32 = 3;

/// Hits on the ray mesh, found by the BVH (not by the student's cast).
pub fn hit_normal_cases(m: &MeshAndBvh) -> Vec<Hit> {
    let mut rng = Rng::cases(28);
    (0..300)
        .filter_map(|_| {
            let d = rng.unit();
            m.bvh.intersect(d * 2.0, -d, 2.0)
        })
        .collect()
}
