//! Lab `normal_mapping`: tangent frames (slides "Calcul du repère tangent") and
//! their use per fragment (slide "Utilisation du repère tangent").
//!
//! The student implements [`Tasks`]; everything else (meshes, maps, passes,
//! grading) is the scaffold below.

pub mod app;
pub mod maps;
pub mod render;
answers!(cases, grade, probes);
trusted!(bench, expect);

use glam::{Vec2, Vec3};

/// A tangent and a bitangent `(T, B)`.
pub type Frame = (Vec3, Vec3);

crate::tasks! {
/// The student's tasks, numbered as in `docs/labs/normal_mapping.md`.
pub trait Tasks: Sync {
    /// Task 1. The tangent `T` and bitangent `B` of triangle `p` with texture
    /// coordinates `uv`, from `(T B) = (q1 q2) (s1 s2; t1 t2)⁻¹`, with
    /// `q_i = p_i - p_0`, `(s_i, t_i) = uv_i - uv_0`. Not normalised.
    /// `None` when the UV triangle has no area (the system has no solution).
    fn triangle_tangent(&self, p: [Vec3; 3], uv: [Vec2; 3]) -> Option<(Vec3, Vec3)>;

    /// Task 2. Per vertex, the sum of `(T, B)` over the faces around it (the
    /// faces whose frame is `None` add nothing).
    fn accumulate_vertex_frames(
        &self,
        vertex_count: usize,
        triangles: &[[u32; 3]],
        face_frames: &[Option<(Vec3, Vec3)>],
    ) -> Vec<(Vec3, Vec3)>;

    /// Task 3. Gram-Schmidt against the unit normal `n`: `T'` and `B'`, both
    /// normalised and orthogonal to each other and to `n` (the correct form: divide by ‖T'‖²).
    fn gram_schmidt(&self, n: Vec3, t: Vec3, b: Vec3) -> (Vec3, Vec3);

    /// Task 4a. The handedness `m = det(T' B' N)`, as exactly `1.0` or `-1.0`.
    fn handedness(&self, t: Vec3, b: Vec3, n: Vec3) -> f32;

    /// Task 4b. The bitangent rebuilt from what is stored: `B' = m (N × T')`.
    fn bitangent(&self, n: Vec3, t: Vec3, m: f32) -> Vec3;

    /// Task 5a. A unit normal stored in 8 bits per channel: `[-1,1] -> [0,1] -> 0..=255`, rounded.
    fn encode_normal(&self, n: Vec3) -> [u8; 3];
}
}

crate::lab! {
    /// The lab, on both sides' tasks. Its GLSL tasks (5b `decode_normal`, 6
    /// `shading_normal`) are each side's `shaders/tasks.glsl`.
    pub struct NormalMapping;
    info: "normal_mapping", "Normal mapping and tangent frames", "Normal mapping … Utilisation du repère tangent", render::SCENES;
    probes: probes::all; render: Self::picture; bench: bench::run; window: app::run;
}
