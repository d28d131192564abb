//! The probes' inputs: the cases, sizes and states every probe of the lab runs on,
//! which the runs (probes.rs) and the checks (`grade.rs`) both read.

use crate::rng::Rng;
use glam::{Vec2, Vec3};

/// Triangles for task 1: random ones, then the edge cases the handout lists.
pub fn per_face_cases() -> Vec<([Vec3; 3], [Vec2; 3])> {
    let mut rng = Rng::cases(1);
    let mut v: Vec<_> = (0..400)
        .map(|_| {
            (
                [
                    rng.vec3(-1.0, 1.0),
                    rng.vec3(-1.0, 1.0),
                    rng.vec3(-1.0, 1.0),
                ],
                [rng.vec2(0.0, 1.0), rng.vec2(0.0, 1.0), rng.vec2(0.0, 1.0)],
            )
        })
        .collect();
    let p = [Vec3::ZERO, Vec3::X, Vec3::Y];
    v.push((p, [Vec2::ZERO, Vec2::X, Vec2::Y])); // identity
    v.push((p, [Vec2::X, Vec2::ZERO, Vec2::Y])); // mirrored u
    v.push((p, [Vec2::ZERO, Vec2::new(0.5, 0.5), Vec2::new(1.0, 1.0)])); // zero UV area
    v.push((p, [Vec2::splat(0.3); 3])); // one UV for all three
    v.push((p.map(|q| q * 1e-6), [Vec2::ZERO, Vec2::X, Vec2::Y])); // tiny
    v.push((
        p.map(|q| q * 1e6 + Vec3::splat(1e6)),
        [Vec2::ZERO, Vec2::X, Vec2::Y],
    )); // huge, far away
    v
}

pub fn per_vertex_case() -> (usize, Vec<[u32; 3]>, Vec<Option<super::Frame>>) {
    let mut rng = Rng::cases(2);
    let n = 60;
    let tris: Vec<[u32; 3]> = (0..150)
        .map(|_| {
            [
                rng.below(n) as u32,
                rng.below(n) as u32,
                rng.below(n) as u32,
            ]
        })
        .collect();
    let frames = tris
        .iter()
        .map(|_| (rng.f32() > 0.1).then(|| (rng.vec3(-2.0, 2.0), rng.vec3(-2.0, 2.0))))
        .collect();
    (n, tris, frames)
}

/// `(n, t, b)`: `n` unit, `t` and `b` of any length (so that the slide's
/// `/‖T'‖` erratum shows), never parallel to `n`.
pub fn gram_schmidt_cases() -> Vec<(Vec3, Vec3, Vec3)> {
    let mut rng = Rng::cases(3);
    (0..300)
        .map(|_| {
            let n = rng.unit();
            let scale = rng.range(0.2, 5.0);
            let t = (rng.unit() + n.any_orthonormal_vector() * 1.5) * scale;
            let b = (n.cross(t).normalize() * 1.2 + rng.unit() * 0.5) * rng.range(0.2, 5.0);
            (n, t, b)
        })
        .collect()
}

/// Orthonormal `(t, b, n)` frames, half of them left-handed.
pub fn frame_cases() -> Vec<(Vec3, Vec3, Vec3)> {
    let mut rng = Rng::cases(4);
    (0..200)
        .map(|i| {
            let n = rng.unit();
            let a = n.any_orthonormal_vector();
            let (s, c) = rng.range(0.0, std::f32::consts::TAU).sin_cos();
            let t = a * c + n.cross(a) * s;
            let b = n.cross(t) * if i % 2 == 0 { 1.0 } else { -1.0 };
            (t, b, n)
        })
        .collect()
}

pub fn encode_cases() -> Vec<Vec3> {
    let mut rng = Rng::cases(5);
    let mut v: Vec<Vec3> = (0..300).map(|_| rng.unit()).collect();
    v.extend([Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z]);
    v
}

/// The 8-bit codes the decode probe feeds `decode_normal`, one per texel of a 64×64 table.
pub fn decode_codes() -> Vec<[u8; 3]> {
    let mut rng = Rng::cases(6);
    let mut v: Vec<[u8; 3]> = vec![
        [0, 0, 0],
        [255, 255, 255],
        [128, 128, 255],
        [127, 127, 255],
        [128, 128, 128],
        [255, 0, 128],
    ];
    while v.len() < 64 * 64 {
        let n = rng.unit();
        let c = (n * 0.5 + 0.5) * 255.0 + rng.vec3(-3.0, 3.0);
        v.push(c.to_array().map(|x| x.round().clamp(0.0, 255.0) as u8));
    }
    v
}

/// The fixed normal matrix of the shading probe: a rotation.
pub fn shading_normal_matrix() -> glam::Mat3 {
    glam::Mat3::from_euler(glam::EulerRot::YXZ, 0.7, -0.4, 0.2)
}

/// Inputs of task 6, one per texel: `n` and `t.xyz` of lengths 0.6 to 1.4, as
/// interpolation leaves them; `m = ±1`; a texel of an 8-bit map.
pub fn shading_cases() -> Vec<(Vec3, glam::Vec4, Vec3)> {
    let mut rng = Rng::cases(7);
    (0..64 * 64)
        .map(|_| {
            let n = rng.unit();
            let t =
                (rng.unit() - n * 0.9 * n.dot(rng.unit())).normalize_or(n.any_orthonormal_vector());
            let m = if rng.f32() < 0.5 { -1.0 } else { 1.0 };
            let tilt = Vec3::new(rng.range(-0.8, 0.8), rng.range(-0.8, 0.8), 1.0).normalize();
            let texel = ((tilt * 0.5 + 0.5) * 255.0).round() / 255.0;
            (
                n * rng.range(0.6, 1.4),
                (t * rng.range(0.6, 1.4)).extend(m),
                texel,
            )
        })
        .collect()
}
