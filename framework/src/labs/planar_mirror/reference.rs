//! The independent reference of a mirror frame: no stencil, no clip distance, no
//! reflected view. The geometry in front of the mirror is cut by the plane and
//! mirrored on the CPU, drawn as ordinary geometry, and composited on the CPU into
//! the pixels where the mirror is the nearest surface, with the mirror's tint
//! blended as the GL blend unit does.

use super::plain::{draw, Mirror};
use super::scene::{self, householder, Scene};
use crate::geometry::{self, MeshData};
use crate::grading::Failure;
use crate::Context;
use glam::{Mat3, Mat4, Vec3};
use std::path::Path;

/// A mesh mirrored by `m` (a reflection): positions and normals, and the winding
/// reversed so that its front faces stay counter-clockwise.
fn mirrored(mesh: &MeshData, m: Mat4) -> MeshData {
    let l = Mat3::from_mat4(m);
    MeshData {
        positions: mesh
            .positions
            .iter()
            .map(|p| m.transform_point3(*p))
            .collect(),
        normals: mesh
            .normals
            .iter()
            .map(|n| (l * *n).normalize_or_zero())
            .collect(),
        uvs: mesh.uvs.clone(),
        indices: mesh.indices.iter().map(|t| [t[0], t[2], t[1]]).collect(),
        tangents: None,
    }
}

/// The pixels the mirror's polygon covers, drawn alone (row-major, top-down).
pub fn coverage(
    gl: &Context,
    glsl: &Path,
    s: &Scene,
    size: (u32, u32),
) -> Result<Vec<bool>, Failure> {
    let img = draw(gl, glsl, s, &[], s.light, size, Mirror::Marked)?;
    Ok(img.pixels().map(|p| p.0 == [255, 0, 255, 255]).collect())
}

/// The reference frame of `s`, and the mask of the pixels where the mirror shows.
pub fn frame(
    gl: &Context,
    glsl: &Path,
    s: &Scene,
    size: (u32, u32),
) -> Result<(image::RgbaImage, Vec<bool>), Failure> {
    let all: Vec<(MeshData, Vec3)> = s
        .objects
        .iter()
        .map(|o| (o.mesh.clone(), o.albedo))
        .collect();
    // The scene with the mirror drawn last in a colour of its own: its pixels are
    // the mask, and every other pixel is the scene's own (all the mask's are
    // replaced below).
    let marked = draw(gl, glsl, s, &all, s.light, size, Mirror::Marked)?;
    let mask: Vec<bool> = marked.pixels().map(|p| p.0 == [255, 0, 255, 255]).collect();
    let m = householder(s.mirror.normal, s.mirror.center);
    let front: Vec<(MeshData, Vec3)> = s
        .objects
        .iter()
        .map(|o| {
            (
                mirrored(&geometry::clip_by_plane(&o.mesh, s.mirror.plane()), m),
                o.albedo,
            )
        })
        .filter(|(mesh, _)| !mesh.indices.is_empty())
        .collect();
    // The light mirrored too: n' · l' = n · l, the object lit as it is.
    let light = Mat3::from_mat4(m) * s.light;
    let reflection = draw(gl, glsl, s, &front, light, size, Mirror::Left)?;
    let mut out = marked;
    let tint = scene::TINT.to_array().map(|c| c * 255.0);
    let a = scene::TINT_ALPHA;
    for ((px, r), &inside) in out.pixels_mut().zip(reflection.pixels()).zip(&mask) {
        if inside {
            for c in 0..3 {
                px[c] = (a * tint[c] + (1.0 - a) * r[c] as f32).round() as u8;
            }
        }
    }
    Ok((out, mask))
}
