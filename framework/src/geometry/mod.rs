//! CPU meshes: indexed triangles with positions, normals and texture coordinates.

mod clip;
mod obj;
mod procedural;
pub mod remesh;

pub use clip::clip_by_plane;
pub use obj::{load_obj, save_obj, smooth_normals};
pub use procedural::{cube, cylinder, mirrored_sphere, plane, radial_sphere, torus, uv_sphere};

use glam::{Vec2, Vec3, Vec4};

/// An indexed triangle mesh. `tangents`, when present, hold `T'` in `xyz` and the
/// handedness `m = det(T' B' N)` in `w`, as the slide "Utilisation du repère tangent" stores them.
#[derive(Debug, Clone, Default)]
pub struct MeshData {
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    pub uvs: Vec<Vec2>,
    pub indices: Vec<[u32; 3]>,
    pub tangents: Option<Vec<Vec4>>,
}

impl MeshData {
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// The three corners of triangle `f`.
    pub fn triangle(&self, f: usize) -> [usize; 3] {
        self.indices[f].map(|i| i as usize)
    }

    /// Applies an affine map to positions and its inverse transpose to normals.
    pub fn transformed(mut self, m: glam::Mat4) -> Self {
        let n = glam::Mat3::from_mat4(m).inverse().transpose();
        for p in &mut self.positions {
            *p = m.transform_point3(*p);
        }
        for v in &mut self.normals {
            *v = (n * *v).normalize_or_zero();
        }
        self
    }

    /// Centred on its bounding box, scaled so that its farthest vertex is at
    /// distance 1 (normals unchanged: the scale is uniform).
    pub fn fitted_unit(mut self) -> Self {
        let (lo, hi) = self.positions.iter().fold(
            (
                glam::Vec3::splat(f32::INFINITY),
                glam::Vec3::splat(f32::NEG_INFINITY),
            ),
            |(lo, hi), p| (lo.min(*p), hi.max(*p)),
        );
        let c = (lo + hi) * 0.5;
        let r = self
            .positions
            .iter()
            .map(|p| (*p - c).length())
            .fold(0.0, f32::max);
        for p in &mut self.positions {
            *p = (*p - c) / r;
        }
        self
    }

    /// Checks the invariants every consumer relies on; names what is wrong.
    pub fn validate(&self, what: &str) -> crate::Result<()> {
        let n = self.positions.len();
        if self.normals.len() != n {
            return Err(crate::err!(
                "{what}: {} normals for {n} positions",
                self.normals.len()
            ));
        }
        if self.uvs.len() != n {
            return Err(crate::err!(
                "{what}: {} texture coordinates for {n} positions",
                self.uvs.len()
            ));
        }
        if let Some(f) = self
            .indices
            .iter()
            .position(|t| t.iter().any(|&i| i as usize >= n))
        {
            return Err(crate::err!(
                "{what}: triangle {f} indexes past the {n} vertices"
            ));
        }
        Ok(())
    }
}
