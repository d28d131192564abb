//! Lab `normal_mapping`: your tasks. Read `docs/labs/normal_mapping.md` first.
//! Replace each `todo!()`; `labs grade normal_mapping` tells you how you are doing,
//! `labs run normal_mapping` shows the result (and the reference, and their difference).
//! Tasks 5b and 6 are GLSL, in `shaders/tasks.glsl` (the grader finds it there).

#![allow(unused_variables)]

use framework::glam::{Vec2, Vec3};
use framework::labs::normal_mapping::Tasks;

pub struct Exercise;

impl Tasks for Exercise {
    /// Task 1. Slide "Calcul du repère tangent": solve
    /// `(q1 q2) = (T B) (s1 s2; t1 t2)` for `T` and `B`.
    /// Return `None` when the determinant `s1 t2 - s2 t1` is zero.
    fn triangle_tangent(&self, p: [Vec3; 3], uv: [Vec2; 3]) -> Option<(Vec3, Vec3)> {
        todo!("task 1, triangle_tangent")
    }

    /// Task 2. For each vertex, the sum of the `(T, B)` of the faces around it.
    fn accumulate_vertex_frames(
        &self,
        vertex_count: usize,
        triangles: &[[u32; 3]],
        face_frames: &[Option<(Vec3, Vec3)>],
    ) -> Vec<(Vec3, Vec3)> {
        todo!("task 2, accumulate_vertex_frames")
    }

    /// Task 3. Gram-Schmidt: `T' = T - (N·T) N`, then `B'` (careful: the slide's
    /// formula has an error, see the handout), both normalised.
    fn gram_schmidt(&self, n: Vec3, t: Vec3, b: Vec3) -> (Vec3, Vec3) {
        todo!("task 3, gram_schmidt")
    }

    /// Task 4a. `m = det(T' B' N)`, returned as exactly `1.0` or `-1.0`.
    fn handedness(&self, t: Vec3, b: Vec3, n: Vec3) -> f32 {
        todo!("task 4a, handedness")
    }

    /// Task 4b. `B' = m (N × T')`.
    fn bitangent(&self, n: Vec3, t: Vec3, m: f32) -> Vec3 {
        todo!("task 4b, bitangent")
    }

    /// Task 5a. Slide "Stockage": map `[-1,1] -> [0,1]`, then to 8 bits, rounded.
    fn encode_normal(&self, n: Vec3) -> [u8; 3] {
        todo!("task 5a, encode_normal")
    }
}
