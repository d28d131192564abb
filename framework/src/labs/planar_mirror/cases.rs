//! The probes' inputs: the cases, sizes and states every probe of the lab runs on,
//! which the runs (probes.rs) and the checks (`grade.rs`) both read.

use crate::rng::Rng;
use glam::{Mat4, Vec3};

/// The scenes where the mirror is seen (the others skip the reflected pass).
pub const MIRROR_SCENES: [&str; 3] = ["front", "grazing", "partly_off_screen"];

/// `(n, p)`: random planes, the axes both ways, `n = -Y` exactly (where the
/// frame form has no unique rotation) and normals within a degree of it.
pub fn plane_cases() -> Vec<(Vec3, Vec3)> {
    let mut rng = Rng::cases(31);
    let mut v: Vec<(Vec3, Vec3)> = (0..300)
        .map(|_| (rng.unit(), rng.vec3(-1.0, 1.0)))
        .collect();
    for n in [Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z] {
        v.push((n, rng.vec3(-1.0, 1.0)));
    }
    for i in 0..6 {
        let t = 0.017 * (i as f32 + 1.0) / 6.0;
        let (s, c) = (i as f32).sin_cos();
        v.push((
            Vec3::new(t * c, -1.0, t * s).normalize(),
            rng.vec3(-1.0, 1.0),
        ));
    }
    v
}

pub fn view_cases() -> Vec<(Mat4, Mat4)> {
    let mut rng = Rng::cases(32);
    (0..100)
        .map(|_| {
            let eye = rng.vec3(-5.0, 5.0);
            let view = Mat4::look_at_rh(eye, rng.vec3(-1.0, 1.0), Vec3::Y);
            (
                view,
                super::scene::householder(rng.unit(), rng.vec3(-1.0, 1.0)),
            )
        })
        .collect()
}

/// Inputs of task 3c: a point and a plane a texel (planes of unit normals).
pub fn clip_cases() -> (Vec<f32>, Vec<f32>) {
    let mut rng = Rng::cases(33);
    let (mut points, mut planes) = (vec![], vec![]);
    for _ in 0..64 * 64 {
        points.extend(rng.vec3(-3.0, 3.0).extend(1.0).to_array());
        planes.extend(rng.unit().extend(rng.range(-2.0, 2.0)).to_array());
    }
    (points, planes)
}
