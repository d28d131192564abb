//! Lab `normal_map_generation`: your tasks. Read `docs/labs/normal_map_generation.md`
//! first. Replace each `todo!()`; `labs grade normal_map_generation` tells you how
//! you are doing, `labs run normal_map_generation` shows the maps you make.

#![allow(unused_variables)]

use framework::cpu::{Bvh, Hit};
use framework::geometry::MeshData;
use framework::glam::{Vec2, Vec3, Vec4};
use framework::labs::normal_map_generation::{Border, Convention, HeightField, Kernel, Tasks};

pub struct Exercise;

impl Tasks for Exercise {
    /// Task 1a. The height at texel `(x, y)`, which may be outside the field:
    /// `Border::Wrap` tiles it, `Border::Clamp` takes the nearest texel inside.
    /// `h.get(x, y)` reads a texel inside.
    fn height_at(&self, h: &HeightField, x: i64, y: i64, border: Border) -> f32 {
        todo!("task 1a, height_at")
    }

    /// Task 1b. Slide "Calcul d'une carte de normales", from an image, step 2: the
    /// gradient of the height field at a texel, in height per texel, by central
    /// differences or by the Sobel kernel (divided by 8). `at(dx, dy)` is the
    /// height of the texel `dx` columns right and `dy` rows up (the provided code
    /// reads it through your `height_at`, so the border is taken care of).
    fn gradient(&self, at: &dyn Fn(i64, i64) -> f32, kernel: Kernel) -> Vec2 {
        todo!("task 1b, gradient")
    }

    /// Task 1c. The unit normal of the surface `z = strength · h(x, y)` in tangent
    /// space; `Convention::DirectX` stores its y the other way.
    fn tangent_normal(&self, g: Vec2, strength: f32, convention: Convention) -> Vec3 {
        todo!("task 1c, tangent_normal")
    }

    // Task 1d, `normal_rows`, is given: it calls your 1b and 1c for every texel.
    // Once they pass, you may override it to go faster (`labs bench` times it).

    /// Task 2a. Slide "Calcul d'une carte de normales", from a mesh, step 1: the
    /// texels whose centres lie inside the UV triangle (edges included), each with
    /// the barycentric weights of the three corners. Either winding.
    fn rasterize_uv(&self, uv: [Vec2; 3], width: u32, height: u32) -> Vec<(u32, u32, Vec3)> {
        todo!("task 2a, rasterize_uv")
    }

    /// Task 2b. Cast from `p` along `n` and along `-n`, each within `cage`
    /// (`high.intersect(origin, direction, t_max)`), and keep the nearer hit.
    fn cast(&self, high: &Bvh, p: Vec3, n: Vec3, cage: f32) -> Option<Hit> {
        todo!("task 2b, cast")
    }

    /// Task 2c. The high-poly's normal at the hit: its vertex normals weighted by
    /// `hit.weights()`, normalised. `high.triangle(i)` gives a triangle's corners.
    fn hit_normal(&self, high: &MeshData, hit: &Hit) -> Vec3 {
        todo!("task 2c, hit_normal")
    }

    /// Task 2d. Slide step 2: the normal `n_obj` expressed in the tangent frame
    /// `(T', B', N)` built from the interpolated `normal` and `tangent` (as in the
    /// normal_mapping lab: renormalise, Gram-Schmidt, `B' = m (N × T')`).
    fn to_tangent_space(&self, n_obj: Vec3, normal: Vec3, tangent: Vec4) -> Vec3 {
        todo!("task 2d, to_tangent_space")
    }

    /// Task 3. Grow the baked texels over the empty ones around them, `passes`
    /// rounds, so that mip-mapping does not blend in the background.
    fn dilate(&self, map: &mut [Vec3], covered: &mut [bool], width: usize, passes: u32) {
        todo!("task 3, dilate")
    }
}
