//! Lab `normal_mapping`, reference solution. The same file as
//! `exercises/normal_mapping/src/lib.rs`, completed.

use framework::glam::{Vec2, Vec3};
use framework::labs::normal_mapping::Tasks;

pub struct Solution;

impl Tasks for Solution {
    fn triangle_tangent(&self, p: [Vec3; 3], uv: [Vec2; 3]) -> Option<(Vec3, Vec3)> {
        let (q1, q2) = (p[1] - p[0], p[2] - p[0]);
        let (st1, st2) = (uv[1] - uv[0], uv[2] - uv[0]);
        let det = st1.x * st2.y - st2.x * st1.y;
        if det == 0.0 {
            return None;
        }
        // (T B) = 1/det (q1 q2) (t2 -s2; -t1 s1)
        let t = (q1 * st2.y - q2 * st1.y) / det;
        let b = (q2 * st1.x - q1 * st2.x) / det;
        (t.is_finite() && b.is_finite()).then_some((t, b))
    }

    fn accumulate_vertex_frames(
        &self,
        vertex_count: usize,
        triangles: &[[u32; 3]],
        face_frames: &[Option<(Vec3, Vec3)>],
    ) -> Vec<(Vec3, Vec3)> {
        let mut sums = vec![(Vec3::ZERO, Vec3::ZERO); vertex_count];
        for (tri, frame) in triangles.iter().zip(face_frames) {
            if let Some((t, b)) = frame {
                for &v in tri {
                    sums[v as usize].0 += *t;
                    sums[v as usize].1 += *b;
                }
            }
        }
        sums
    }

    fn gram_schmidt(&self, n: Vec3, t: Vec3, b: Vec3) -> (Vec3, Vec3) {
        let t1 = t - n.dot(t) * n;
        // The slide divides by ‖T'‖; the projection on T' needs ‖T'‖².
        let b1 = b - n.dot(b) * n - t1.dot(b) * t1 / t1.length_squared();
        (t1.normalize(), b1.normalize())
    }

    fn handedness(&self, t: Vec3, b: Vec3, n: Vec3) -> f32 {
        // det(T' B' N) = (T' x B') . N
        if t.cross(b).dot(n) < 0.0 {
            -1.0
        } else {
            1.0
        }
    }

    fn bitangent(&self, n: Vec3, t: Vec3, m: f32) -> Vec3 {
        m * n.cross(t)
    }

    fn encode_normal(&self, n: Vec3) -> [u8; 3] {
        ((n * 0.5 + 0.5) * 255.0)
            .round()
            .clamp(Vec3::ZERO, Vec3::splat(255.0))
            .to_array()
            .map(|c| c as u8)
    }
}
