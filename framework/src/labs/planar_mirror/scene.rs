//! The lab's scenes: a mirror on a wall, objects in front of it, one behind the
//! wall; cameras in front, at a grazing angle, with the mirror partly off screen,
//! entirely off screen, and behind the wall. And the test that skips the
//! reflected pass when the mirror cannot be seen.

use crate::camera::OrbitCamera;
use crate::geometry::{self, MeshData};
use glam::{Mat3, Mat4, Vec2, Vec3, Vec4};
use std::f32::consts::{FRAC_PI_2, PI};

/// The reflection about the plane through `p` with unit normal `n`, by the
/// direct form (Householder): the framework's own, for the cases' reflections,
/// the facing mirrors and the reference. It is task 1b's formula: a students'
/// edition still holds it (see `tests/suite/edition.rs`).
pub fn householder(n: Vec3, p: Vec3) -> Mat4 {
    let l = Mat3::IDENTITY - 2.0 * Mat3::from_cols(n * n.x, n * n.y, n * n.z);
    Mat4::from_cols(
        l.x_axis.extend(0.0),
        l.y_axis.extend(0.0),
        l.z_axis.extend(0.0),
        (2.0 * p.dot(n) * n).extend(1.0),
    )
}

pub const SCENES: [&str; 5] = [
    "front",
    "grazing",
    "partly_off_screen",
    "off_screen",
    "behind",
];

/// A rectangle: centre, unit normal (its reflecting side), unit axes, half sizes.
#[derive(Debug, Clone, Copy)]
pub struct Mirror {
    pub center: Vec3,
    pub normal: Vec3,
    pub u: Vec3,
    pub v: Vec3,
    pub half: Vec2,
}

impl Mirror {
    pub fn corners(&self) -> [Vec3; 4] {
        let (a, b) = (self.u * self.half.x, self.v * self.half.y);
        [
            self.center - a - b,
            self.center + a - b,
            self.center + a + b,
            self.center - a + b,
        ]
    }

    /// The quad, counter-clockwise seen from its reflecting side.
    pub fn mesh(&self) -> MeshData {
        MeshData {
            positions: self.corners().to_vec(),
            normals: vec![self.normal; 4],
            uvs: vec![Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y],
            indices: vec![[0, 1, 2], [0, 2, 3]],
            tangents: None,
        }
    }

    /// `(a, b, c, d)`: positive on the reflecting side.
    pub fn plane(&self) -> Vec4 {
        self.normal.extend(-self.normal.dot(self.center))
    }
}

/// A mesh in world space with its colour. `behind`: behind the mirror's plane,
/// so never to be seen in the mirror (the probes draw it in a colour of its own).
pub struct Object {
    pub mesh: MeshData,
    pub albedo: Vec3,
    pub behind: bool,
}

pub struct Scene {
    pub objects: Vec<Object>,
    pub mirror: Mirror,
    pub camera: OrbitCamera,
    /// World-space unit direction towards the light.
    pub light: Vec3,
}

/// The mirror's tint and opacity, blended over the reflection (in stored, sRGB values).
pub const TINT: Vec3 = Vec3::new(0.85, 0.9, 1.0);
pub const TINT_ALPHA: f32 = 0.15;

fn at(mesh: MeshData, m: Mat4) -> MeshData {
    mesh.transformed(m)
}

pub fn scene(name: &str) -> Option<Scene> {
    let wall_front = at(
        geometry::plane(8.0, 1.0),
        Mat4::from_translation(Vec3::new(0.0, 2.0, 0.0)) * Mat4::from_rotation_x(FRAC_PI_2),
    );
    // Its back, so that the wall is seen from behind too.
    let wall_back = at(
        geometry::plane(8.0, 1.0),
        Mat4::from_translation(Vec3::new(0.0, 2.0, -0.02)) * Mat4::from_rotation_x(-FRAC_PI_2),
    );
    let objects = vec![
        Object {
            mesh: geometry::plane(8.0, 1.0),
            albedo: Vec3::new(0.55, 0.55, 0.5),
            behind: false,
        },
        Object {
            mesh: wall_front,
            albedo: Vec3::new(0.7, 0.62, 0.5),
            behind: true,
        },
        Object {
            mesh: wall_back,
            albedo: Vec3::new(0.7, 0.62, 0.5),
            behind: true,
        },
        Object {
            mesh: at(
                geometry::uv_sphere(48, 24),
                Mat4::from_scale_rotation_translation(
                    Vec3::splat(0.45),
                    glam::Quat::IDENTITY,
                    Vec3::new(0.55, 0.45, 1.5),
                ),
            ),
            albedo: Vec3::new(0.9, 0.4, 0.15),
            behind: false,
        },
        Object {
            mesh: at(
                geometry::torus(1.0, 0.35, 48, 24),
                Mat4::from_translation(Vec3::new(-0.75, 0.55, 0.9))
                    * Mat4::from_rotation_x(1.1)
                    * Mat4::from_scale(Vec3::splat(0.4)),
            ),
            albedo: Vec3::new(0.2, 0.4, 0.9),
            behind: false,
        },
        // Behind the wall: clipped from the reflection, hidden by the wall directly.
        Object {
            mesh: at(
                geometry::uv_sphere(32, 16),
                Mat4::from_scale_rotation_translation(
                    Vec3::splat(0.5),
                    glam::Quat::IDENTITY,
                    Vec3::new(0.0, 1.3, -1.2),
                ),
            ),
            albedo: Vec3::new(0.2, 0.8, 0.25),
            behind: true,
        },
    ];
    let mirror = Mirror {
        center: Vec3::new(0.0, 1.3, 0.01),
        normal: Vec3::Z,
        u: Vec3::X,
        v: Vec3::Y,
        half: Vec2::new(0.9, 0.7),
    };
    let camera = match name {
        "front" => OrbitCamera::new(Vec3::new(0.0, 1.1, 0.6), 4.4, 0.35, 0.12),
        "grazing" => OrbitCamera::new(Vec3::new(0.0, 1.3, 0.0), 3.6, 1.33, 0.05),
        "partly_off_screen" => OrbitCamera::new(Vec3::new(1.45, 1.2, 0.6), 3.2, 0.15, 0.08),
        // Looking down at the objects from in front of the mirror, which stays
        // above the view (24° off its axis at its nearest, the half field 22.5°).
        "off_screen" => OrbitCamera::new(Vec3::new(0.0, 0.5, 1.2), 2.4, 0.0, 1.3),
        "behind" => OrbitCamera::new(Vec3::new(0.0, 1.3, 0.0), 3.2, PI + 0.3, 0.1),
        _ => return None,
    };
    Some(Scene {
        objects,
        mirror,
        camera,
        light: Vec3::new(0.35, 0.85, 0.5).normalize(),
    })
}

/// Where on screen the reflected pass can show: `None` when the mirror is seen
/// from behind or lies outside the view frustum (no reflected pass at all), else
/// its bounding rectangle in pixels `(x, y, w, h)` (GL's bottom-up rows) for the
/// scissor, the whole viewport when a corner is behind the eye.
pub fn mirror_rect(scene: &Scene, size: (u32, u32)) -> Option<(i32, i32, i32, i32)> {
    let m = &scene.mirror;
    let eye = scene.camera.eye();
    if m.normal.dot(eye - m.center) <= 0.0 {
        return None;
    }
    let vp = scene.camera.projection(size.0 as f32 / size.1 as f32) * scene.camera.view();
    let clip: Vec<Vec4> = m.corners().iter().map(|c| vp * c.extend(1.0)).collect();
    // Outside if every corner is outside one and the same frustum plane.
    let outside = (0..3)
        .any(|axis| clip.iter().all(|c| c[axis] > c.w) || clip.iter().all(|c| c[axis] < -c.w));
    if outside {
        return None;
    }
    if clip.iter().any(|c| c.w <= 1e-6) {
        return Some((0, 0, size.0 as i32, size.1 as i32));
    }
    let (mut lo, mut hi) = (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY));
    for c in &clip {
        let ndc = Vec2::new(c.x, c.y) / c.w;
        lo = lo.min(ndc);
        hi = hi.max(ndc);
    }
    let px = |ndc: Vec2| (ndc * 0.5 + 0.5) * Vec2::new(size.0 as f32, size.1 as f32);
    let (a, b) = (px(lo.max(Vec2::splat(-1.0))), px(hi.min(Vec2::splat(1.0))));
    // One pixel of margin: the rasteriser samples pixel centres.
    let (x0, y0) = (
        (a.x.floor() as i32 - 1).max(0),
        (a.y.floor() as i32 - 1).max(0),
    );
    let (x1, y1) = (
        (b.x.ceil() as i32 + 1).min(size.0 as i32),
        (b.y.ceil() as i32 + 1).min(size.1 as i32),
    );
    Some((x0, y0, (x1 - x0).max(0), (y1 - y0).max(0)))
}
