//! The lab's scenes. The flat ones: one square polygon in the plane z = 0, facing
//! +z, whose texture coordinates are its x and y (a tile per unit, repeating), so
//! that world space, object space and tangent space (T = +x, B = +y, N = +z) are
//! one. The curved ones: a sphere and an open cylinder whose texture coordinates
//! are their arc lengths (one tile per unit of length, as on the polygon), with
//! the normal_mapping lab's tangent frames: there the frame turns from pixel to
//! pixel and the techniques' locally-flat assumption shows.

use super::maps::MapKind;
use crate::camera::OrbitCamera;
use crate::geometry::MeshData;
use crate::labs::normal_mapping as nm;
use glam::{Mat4, Vec2, Vec3, Vec4};
use std::f32::consts::PI;

/// Half the polygon's side: large enough to fill every scene's view.
pub const HALF: f32 = 4.0;
/// Displacement patches along each side of the polygon.
pub const PATCHES: u32 = 64;
/// The clear colour, as the 8-bit values both the GPU and the ground truth write.
pub const BACKGROUND: [u8; 4] = [26, 26, 31, 255];

/// Towards the light, in world (= tangent) space.
pub fn light() -> Vec3 {
    Vec3::new(-0.45, 0.55, 0.7).normalize()
}

/// The surface a scene's maps lie on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Shape {
    /// The polygon of side `2 HALF` in the plane z = 0.
    Plane,
    /// Radius [`SPHERE_RADIUS`] around the origin, poles on ±y.
    Sphere,
    /// Radius [`CYLINDER_RADIUS`] around the y axis, [`CYLINDER_LENGTH`] long, open.
    Cylinder,
}

/// Six tiles around the equator and three from pole to pole: a whole number of
/// tiles, so that the texture meets itself at the seam, each a unit of arc long.
pub const SPHERE_RADIUS: f32 = 3.0 / PI;
/// Three tiles around: a curvature twice the sphere's (radius 0.48).
pub const CYLINDER_RADIUS: f32 = 1.5 / PI;
pub const CYLINDER_LENGTH: f32 = 4.0;

impl Shape {
    /// The curved shapes, in the order [`crate::labs::relief_mapping::gpu::GpuLab`] keeps them.
    pub const CURVED: [Shape; 2] = [Shape::Sphere, Shape::Cylinder];

    pub fn curved(self) -> bool {
        self != Shape::Plane
    }

    /// The shape's mesh with its tangent frames: the polygon's are given; a curved
    /// mesh's are built by the normal_mapping lab's tasks of `frames` (its
    /// solution's), as normal_map_generation builds its low-poly's. The edges are
    /// about 12 texels (sphere) and 8 texels (cylinder) long.
    pub fn mesh(self, frames: &dyn nm::Tasks) -> MeshData {
        let (mut m, uv_scale) = match self {
            Shape::Plane => return polygon(),
            Shape::Sphere => (
                crate::geometry::uv_sphere(64, 32)
                    .transformed(Mat4::from_scale(Vec3::splat(SPHERE_RADIUS))),
                Vec2::new(2.0 * PI, PI) * SPHERE_RADIUS,
            ),
            Shape::Cylinder => (
                crate::geometry::cylinder(CYLINDER_RADIUS, CYLINDER_LENGTH, 48, 64),
                Vec2::new(2.0 * PI * CYLINDER_RADIUS, CYLINDER_LENGTH),
            ),
        };
        for uv in &mut m.uvs {
            *uv *= uv_scale;
        }
        m.tangents = Some(crate::tangent_space::frames::build(frames, &m).tangents);
        m
    }
}

#[derive(Debug, Clone, Copy)]
pub struct Scene {
    pub name: &'static str,
    pub shape: Shape,
    pub map: MapKind,
    pub camera: OrbitCamera,
    pub scale: f32,
}

impl Scene {
    pub fn view_projection(&self, size: (u32, u32)) -> Mat4 {
        self.camera.projection(size.0 as f32 / size.1 as f32) * self.camera.view()
    }
}

/// The orbit's pitch tilts the view from the polygon's normal (+z): negative,
/// the camera is below the centre and the far side of the polygon is at the top
/// of the picture. At yaw 0 the angle to the normal is the pitch.
fn camera(yaw: f32, pitch: f32, distance: f32) -> OrbitCamera {
    OrbitCamera::new(Vec3::ZERO, distance, yaw, pitch)
}

/// The graded scenes (by name in test names), in order.
pub const SCENES: [&str; 6] = [
    "bricks",
    "bricks_grazing",
    "bumps",
    "steps",
    "sphere",
    "cylinder",
];

/// The flat maps of the stress tests, where the exact answer is a formula.
pub const STRESS_SCENES: [&str; 2] = ["zeros", "ones"];

pub fn scene(name: &str) -> Option<Scene> {
    let plane = Shape::Plane;
    let (shape, map, cam, scale) = match name {
        "bricks" => (plane, MapKind::Bricks, camera(0.35, -0.9, 1.6), 0.06),
        // 80° from the normal at the centre of the view.
        "bricks_grazing" => (plane, MapKind::Bricks, camera(0.2, -1.4, 1.6), 0.06),
        "bumps" => (plane, MapKind::Bumps, camera(-0.4, -0.8, 1.7), 0.08),
        "steps" => (plane, MapKind::Steps, camera(0.5, -1.0, 1.6), 0.05),
        // The whole sphere in view, its silhouette all round, the north pole near the top.
        "sphere" => (Shape::Sphere, MapKind::Bricks, camera(0.3, 0.25, 2.6), 0.06),
        // The tube's side, its two silhouettes left and right, its ends out of view.
        "cylinder" => (
            Shape::Cylinder,
            MapKind::Bricks,
            camera(0.3, 0.3, 1.7),
            0.05,
        ),
        "zeros" => (plane, MapKind::Zeros, camera(0.35, -0.9, 1.6), 0.06),
        "ones" => (plane, MapKind::Ones, camera(0.35, -0.9, 1.6), 0.06),
        _ => return None,
    };
    let name = SCENES.iter().chain(&STRESS_SCENES).find(|s| **s == name)?;
    Some(Scene {
        name,
        shape,
        map,
        camera: cam,
        scale,
    })
}

/// The polygon: two triangles, with the tangent frame as vertex attributes.
pub fn polygon() -> MeshData {
    let corners = [(-HALF, -HALF), (HALF, -HALF), (HALF, HALF), (-HALF, HALF)];
    MeshData {
        positions: corners.iter().map(|&(x, y)| Vec3::new(x, y, 0.0)).collect(),
        normals: vec![Vec3::Z; 4],
        uvs: corners.iter().map(|&(x, y)| Vec2::new(x, y)).collect(),
        indices: vec![[0, 1, 2], [0, 2, 3]],
        tangents: Some(vec![Vec4::new(1.0, 0.0, 0.0, 1.0); 4]),
    }
}

/// The displacement patches' corners, 4 a patch in the order the evaluation
/// shader expects: (x0, y0), (x1, y0), (x1, y1), (x0, y1).
pub fn patch_corners() -> Vec<f32> {
    let step = 2.0 * HALF / PATCHES as f32;
    let mut v = Vec::with_capacity((PATCHES * PATCHES * 12) as usize);
    for j in 0..PATCHES {
        for i in 0..PATCHES {
            let (x0, y0) = (-HALF + i as f32 * step, -HALF + j as f32 * step);
            let (x1, y1) = (x0 + step, y0 + step);
            v.extend([x0, y0, 0.0, x1, y0, 0.0, x1, y1, 0.0, x0, y1, 0.0]);
        }
    }
    v
}
