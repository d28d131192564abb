//! The bake (slide "Calcul d'une carte de normales", from a mesh): the low-poly's
//! triangles rasterised in UV space by task 2a, one ray cast per texel by task 2b
//! through the high-poly's BVH, the hit's normal by 2c, stored in object space and
//! in tangent space by 2d, then dilated by task 3. Texels run on every core.

use super::Tasks;
use crate::cpu::Bvh;
use crate::geometry::MeshData;
use crate::grading::Failure;
use crate::progress::Progress;
use glam::{Vec3, Vec4};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BakeSettings {
    pub width: u32,
    pub height: u32,
    /// How far from the low-poly surface the high-poly may be, both ways.
    pub cage: f32,
    /// Rounds of dilation (task 3) after the bake.
    pub dilation: u32,
    pub threads: usize,
}

/// A baked map pair and what went wrong on the way, counted.
#[derive(Debug, Clone, Default)]
pub struct Baked {
    pub width: usize,
    pub height: usize,
    /// Object-space unit normals; `Vec3::ZERO` where no triangle covers the texel
    /// (before dilation fills the margin).
    pub object: Vec<Vec3>,
    /// The same normals in the low-poly's tangent frames.
    pub tangent: Vec<Vec3>,
    /// The texels some low-poly triangle covers (before dilation).
    pub covered: Vec<bool>,
    /// Covered texels whose rays met no high-poly within the cage: they keep the
    /// low-poly's own normal.
    pub misses: usize,
    /// Texels inside two or more UV triangles (overlapping UVs): the first wins.
    pub overlaps: usize,
    /// Covered texels: one cast (task 2b) each.
    pub texels: usize,
    /// Each texel's ray: the low-poly point and its unit direction (zero where uncovered).
    pub rays: Vec<(Vec3, Vec3)>,
    /// The covered texels whose ray met the high-poly.
    pub hit: Vec<bool>,
    /// Where each hit lies along its ray from the low-poly point, signed (out
    /// positive): how much of the cage the bake used. 0 where nothing was hit.
    pub offsets: Vec<f32>,
}

impl Baked {
    /// The warnings a user should read, with counts; empty when all went well.
    pub fn warnings(&self) -> Vec<String> {
        let mut w = vec![];
        if self.misses > 0 {
            w.push(format!(
                "{} of {} texels found no high-poly surface within the cage: they keep the low-poly's normal; raise the cage distance or check that the meshes overlap",
                self.misses, self.texels
            ));
        }
        if self.overlaps > 0 {
            w.push(format!(
                "{} texels lie in two or more UV triangles (overlapping UVs): each keeps the first triangle's normal, so the map is wrong on the others; give every triangle its own UV area",
                self.overlaps
            ));
        }
        w
    }
}

/// One covered texel: which triangle, and where in it.
#[derive(Clone, Copy)]
struct Sample {
    texel: usize,
    triangle: usize,
    weights: Vec3,
}

/// Bakes `high` onto `low` (which must have UVs and tangents), each ray along the
/// low-poly's interpolated normal. `high_bvh` is `Bvh::new(high)`, built once by
/// the caller.
pub fn bake(
    tasks: &dyn Tasks,
    low: &MeshData,
    high: &MeshData,
    high_bvh: &Bvh,
    s: &BakeSettings,
    progress: Option<&Progress>,
) -> Result<Baked, Failure> {
    bake_in_cage(tasks, low, &low.normals, high, high_bvh, s, progress)
}

/// [`bake`] with each ray along `directions` (one a vertex of `low`) interpolated:
/// a cage `s.cage` out along them and as far in, while the tangent frames stay the
/// low-poly's own.
pub fn bake_in_cage(
    tasks: &dyn Tasks,
    low: &MeshData,
    directions: &[Vec3],
    high: &MeshData,
    high_bvh: &Bvh,
    s: &BakeSettings,
    progress: Option<&Progress>,
) -> Result<Baked, Failure> {
    let tangents = low.tangents.as_ref().ok_or_else(|| {
        Failure::Error("the low-poly mesh has no tangents: build them first".into())
    })?;
    if low.uvs.windows(2).all(|p| p[0] == p[1]) {
        return Err(Failure::Error(
            "the low-poly mesh has no texture coordinates (all its UVs are equal): a bake needs a UV layout".into(),
        ));
    }
    let (w, h) = (s.width as usize, s.height as usize);
    let mut out = Baked {
        width: w,
        height: h,
        object: vec![Vec3::ZERO; w * h],
        tangent: vec![Vec3::ZERO; w * h],
        covered: vec![false; w * h],
        rays: vec![(Vec3::ZERO, Vec3::ZERO); w * h],
        hit: vec![false; w * h],
        offsets: vec![0.0; w * h],
        ..Default::default()
    };
    let samples = rasterize(tasks, low, s, &mut out)?;
    out.texels = samples.len();
    if let Some(p) = progress {
        p.set_total(samples.len());
    }
    let mut results = vec![Texel::default(); samples.len()];
    let chunk = samples.len().div_ceil(s.threads.max(1) * 16).max(1);
    let work = samples.chunks(chunk).zip(results.chunks_mut(chunk));
    crate::work::parallel(work, s.threads, |(from, to)| {
        for (t, r) in from.iter().zip(to.iter_mut()) {
            *r = texel(tasks, low, directions, tangents, high, high_bvh, s, t);
        }
        if let Some(p) = progress {
            p.advance(from.len(), "texels");
        }
    })?;
    for (t, r) in samples.iter().zip(results) {
        out.object[t.texel] = r.object;
        out.tangent[t.texel] = r.tangent;
        out.rays[t.texel] = r.ray;
        out.hit[t.texel] = r.hit;
        out.offsets[t.texel] = r.offset;
        out.misses += !r.hit as usize;
    }
    dilate(tasks, &mut out, s.dilation)?;
    Ok(out)
}

/// Task 3, `rounds` times past the baked texels, on both maps.
pub fn dilate(tasks: &dyn Tasks, out: &mut Baked, rounds: u32) -> Result<(), Failure> {
    if rounds == 0 {
        return Ok(());
    }
    crate::grading::catch(|| {
        for map in [&mut out.object, &mut out.tangent] {
            let mut covered = out.covered.clone();
            tasks.dilate(map, &mut covered, out.width, rounds);
        }
    })
}

/// Task 2a over every low-poly triangle; the first triangle to claim a texel keeps it.
fn rasterize(
    tasks: &dyn Tasks,
    low: &MeshData,
    s: &BakeSettings,
    out: &mut Baked,
) -> Result<Vec<Sample>, Failure> {
    let (w, h) = (out.width, out.height);
    let mut samples = Vec::new();
    // Where each texel's first claim was strictly inside its triangle: a second
    // claim strictly inside another is an overlap, not a shared edge.
    let mut inside = vec![false; w * h];
    for f in 0..low.indices.len() {
        let corners = low.triangle(f).map(|i| low.uvs[i]);
        let texels = crate::grading::catch(|| tasks.rasterize_uv(corners, s.width, s.height))?;
        for (x, y, weights) in texels {
            if x as usize >= w || y as usize >= h || !weights.is_finite() {
                return Err(Failure::Error(format!(
                    "rasterize_uv gave texel ({x}, {y}) with weights {weights} for a {w}×{h} map"
                )));
            }
            let texel = y as usize * w + x as usize;
            let strict = weights.min_element() > 1e-4;
            if out.covered[texel] {
                out.overlaps += (strict && inside[texel]) as usize;
                continue;
            }
            out.covered[texel] = true;
            inside[texel] = strict;
            samples.push(Sample {
                texel,
                triangle: f,
                weights,
            });
        }
    }
    Ok(samples)
}

#[derive(Clone, Copy, Default)]
struct Texel {
    object: Vec3,
    tangent: Vec3,
    ray: (Vec3, Vec3),
    hit: bool,
    offset: f32,
}

/// Tasks 2b-2d at one texel.
#[allow(clippy::too_many_arguments)]
fn texel(
    tasks: &dyn Tasks,
    low: &MeshData,
    directions: &[Vec3],
    tangents: &[Vec4],
    high: &MeshData,
    bvh: &Bvh,
    s: &BakeSettings,
    t: &Sample,
) -> Texel {
    let [a, b, c] = low.triangle(t.triangle);
    let wt = t.weights;
    let p = low.positions[a] * wt.x + low.positions[b] * wt.y + low.positions[c] * wt.z;
    let n = low.normals[a] * wt.x + low.normals[b] * wt.y + low.normals[c] * wt.z;
    let tan = (tangents[a].truncate() * wt.x
        + tangents[b].truncate() * wt.y
        + tangents[c].truncate() * wt.z)
        .extend(tangents[a].w);
    let n_unit = n.normalize_or(Vec3::Z);
    let d = directions[a] * wt.x + directions[b] * wt.y + directions[c] * wt.z;
    let d = d.normalize_or(n_unit);
    let ray = (p, d);
    match tasks.cast(bvh, p, d, s.cage) {
        Some(hit) => {
            let object = tasks.hit_normal(high, &hit);
            // A task's hit may name no triangle: then it is reported elsewhere.
            let offset = if (hit.triangle as usize) < high.indices.len() {
                let [a, b, c] = high.triangle(hit.triangle as usize);
                let w = hit.weights();
                let q = high.positions[a] * w.x + high.positions[b] * w.y + high.positions[c] * w.z;
                (q - p).dot(d)
            } else {
                0.0
            };
            Texel {
                object,
                tangent: tasks.to_tangent_space(object, n, tan),
                ray,
                hit: true,
                offset,
            }
        }
        None => Texel {
            object: n_unit,
            tangent: Vec3::Z,
            ray,
            hit: false,
            offset: 0.0,
        },
    }
}
