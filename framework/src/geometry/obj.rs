//! Wavefront OBJ through tobj, with errors that name the file and what is missing.

use super::MeshData;
use crate::{err, Result};
use glam::{Vec2, Vec3};
use std::path::Path;

/// Loads every model of `path` into one mesh. `need_uvs`: a lab that normal-maps
/// cannot work without texture coordinates, so say so instead of rendering garbage.
pub fn load_obj(path: &Path, need_uvs: bool) -> Result<MeshData> {
    let shown = crate::assets::display(path);
    let opts = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ..Default::default()
    };
    let (models, _) =
        tobj::load_obj(path, &opts).map_err(|e| err!("{shown}: cannot load OBJ: {e}"))?;
    if models.is_empty() {
        return Err(err!("{shown}: no object in the file"));
    }
    let mut out = MeshData::default();
    for model in &models {
        let m = &model.mesh;
        let base = out.positions.len() as u32;
        let n = m.positions.len() / 3;
        if need_uvs && m.texcoords.len() / 2 != n {
            return Err(err!("{shown}: object `{}` has no texture coordinates (vt); this lab needs UVs for its normal map", model.name));
        }
        out.positions
            .extend(m.positions.chunks(3).map(|p| Vec3::new(p[0], p[1], p[2])));
        out.uvs
            .extend(m.texcoords.chunks(2).map(|t| Vec2::new(t[0], t[1])));
        out.uvs.resize(out.positions.len(), Vec2::ZERO);
        out.indices.extend(
            m.indices
                .chunks(3)
                .map(|t| [t[0] + base, t[1] + base, t[2] + base]),
        );
        if m.normals.len() / 3 == n {
            out.normals.extend(
                m.normals
                    .chunks(3)
                    .map(|v| Vec3::new(v[0], v[1], v[2]).normalize_or_zero()),
            );
        } else {
            out.normals
                .extend(smooth_normals(&out.positions[base as usize..], &m.indices));
        }
    }
    out.validate(&shown)?;
    Ok(out)
}

/// Writes `mesh` as OBJ, one index for its positions, normals and (with `uvs`)
/// texture coordinates, as [`load_obj`] reads it back.
pub fn save_obj(mesh: &MeshData, path: &Path, uvs: bool) -> Result<()> {
    use std::fmt::Write as _;
    let mut s = String::new();
    for p in &mesh.positions {
        let _ = writeln!(s, "v {} {} {}", p.x, p.y, p.z);
    }
    for n in &mesh.normals {
        let _ = writeln!(s, "vn {} {} {}", n.x, n.y, n.z);
    }
    if uvs {
        for t in &mesh.uvs {
            let _ = writeln!(s, "vt {} {}", t.x, t.y);
        }
    }
    for t in &mesh.indices {
        let c = t.map(|i| i + 1);
        if uvs {
            let _ = writeln!(s, "f {0}/{0}/{0} {1}/{1}/{1} {2}/{2}/{2}", c[0], c[1], c[2]);
        } else {
            let _ = writeln!(s, "f {0}//{0} {1}//{1} {2}//{2}", c[0], c[1], c[2]);
        }
    }
    std::fs::write(path, s).map_err(|e| err!("{}: {e}", path.display()))
}

/// Area-weighted vertex normals (indices three by three), for files that carry none.
pub fn smooth_normals(positions: &[Vec3], indices: &[u32]) -> Vec<Vec3> {
    let mut n = vec![Vec3::ZERO; positions.len()];
    for t in indices.chunks(3) {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| i as usize);
        let face = (positions[b] - positions[a]).cross(positions[c] - positions[a]);
        for i in [a, b, c] {
            n[i] += face;
        }
    }
    n.into_iter().map(|v| v.normalize_or_zero()).collect()
}
