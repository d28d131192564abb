//! The tangent-frame pipeline of the slides, calling normal_mapping's tasks in
//! order (the student's in that lab; its solution's in the labs that draw a
//! tangent-space map on a mesh of their own), and the MikkTSpace oracle it is
//! compared with.

use crate::geometry::MeshData;
use crate::labs::normal_mapping::Tasks;
use glam::{Vec3, Vec4};

/// Per-vertex tangents and what had to be repaired on the way.
#[derive(Debug, Clone, Default)]
pub struct TangentFrames {
    /// `xyz` = `T'`, `w` = `m`.
    pub tangents: Vec<Vec4>,
    /// Faces whose UV triangle has no area, or whose frame was not finite.
    pub degenerate_faces: usize,
    /// Vertices given an arbitrary frame around their normal: no usable face
    /// around them, or `T` parallel to `N`.
    pub fallback_vertices: usize,
}

/// Tasks 1 to 4, in the slides' order: per face, per vertex, Gram-Schmidt, handedness.
/// Whatever the tasks return, the frames stored are finite and unit; a vertex
/// whose frame cannot be built gets one around its normal, and is counted.
pub fn build(tasks: &dyn Tasks, mesh: &MeshData) -> TangentFrames {
    let mut out = TangentFrames::default();
    let faces: Vec<Option<(Vec3, Vec3)>> = mesh
        .indices
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| i as usize);
            let frame = tasks
                .triangle_tangent(
                    [mesh.positions[a], mesh.positions[b], mesh.positions[c]],
                    [mesh.uvs[a], mesh.uvs[b], mesh.uvs[c]],
                )
                .filter(|(t, b)| t.is_finite() && b.is_finite());
            out.degenerate_faces += frame.is_none() as usize;
            frame
        })
        .collect();
    let sums = tasks.accumulate_vertex_frames(mesh.vertex_count(), &mesh.indices, &faces);
    out.tangents = (0..mesh.vertex_count())
        .map(|v| {
            let n = unit_or(mesh.normals[v], Vec3::Z);
            let (t, b) = sums.get(v).copied().unwrap_or((Vec3::ZERO, Vec3::ZERO));
            let (t1, b1) = tasks.gram_schmidt(n, t, b);
            let usable = t1.is_finite()
                && b1.is_finite()
                && t1.length_squared() > 0.5
                && b1.length_squared() > 0.5;
            if !usable {
                out.fallback_vertices += 1;
                return any_tangent(n).extend(1.0);
            }
            let m = tasks.handedness(t1, b1, n);
            t1.normalize().extend(if m < 0.0 { -1.0 } else { 1.0 })
        })
        .collect();
    out
}

fn unit_or(v: Vec3, fallback: Vec3) -> Vec3 {
    let n = v.normalize_or_zero();
    if n == Vec3::ZERO || !n.is_finite() {
        fallback
    } else {
        n
    }
}

/// A unit vector orthogonal to the unit `n` (Duff et al. 2017, "Building an
/// Orthonormal Basis, Revisited"): defined everywhere, discontinuous across
/// `n.z = 0` where the sign flips (the singularity at `n.z = -1` was Frisvad's
/// earlier form's).
pub fn any_tangent(n: Vec3) -> Vec3 {
    let s = 1f32.copysign(n.z);
    let a = -1.0 / (s + n.z);
    let b = n.x * n.y * a;
    Vec3::new(1.0 + s * n.x * n.x * a, s * b, -s * n.x)
}

/// MikkTSpace tangents (bevy_mikktspace), per vertex of an indexed mesh; the
/// oracle for the lecture's method. `None` where MikkTSpace gives none.
pub fn mikktspace(mesh: &MeshData) -> Vec<Option<Vec4>> {
    struct Geo<'a> {
        m: &'a MeshData,
        out: Vec<Option<Vec4>>,
    }
    impl bevy_mikktspace::Geometry for Geo<'_> {
        fn num_faces(&self) -> usize {
            self.m.indices.len()
        }
        fn num_vertices_of_face(&self, _: usize) -> usize {
            3
        }
        fn position(&self, f: usize, v: usize) -> [f32; 3] {
            self.m.positions[self.m.indices[f][v] as usize].to_array()
        }
        fn normal(&self, f: usize, v: usize) -> [f32; 3] {
            self.m.normals[self.m.indices[f][v] as usize].to_array()
        }
        fn tex_coord(&self, f: usize, v: usize) -> [f32; 2] {
            self.m.uvs[self.m.indices[f][v] as usize].to_array()
        }
        fn set_tangent(&mut self, t: Option<bevy_mikktspace::TangentSpace>, f: usize, v: usize) {
            self.out[self.m.indices[f][v] as usize] =
                t.map(|t| Vec4::from_array(t.tangent_encoded()));
        }
    }
    let mut geo = Geo {
        m: mesh,
        out: vec![None; mesh.vertex_count()],
    };
    // The error type has no variants: generation cannot fail.
    let _ = bevy_mikktspace::generate_tangents(&mut geo);
    geo.out
}
