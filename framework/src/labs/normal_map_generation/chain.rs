//! The bake from a high-poly alone, as Blender, xNormal or Substance do it (slide
//! "à partir d'un maillage 3D très détaillé"): simplify it into a low-poly
//! (meshoptimizer), cut the low-poly into a UV atlas (uvunwrap, after xatlas), push a cage out
//! along its averaged normals, bake (tasks 2a-2d), dilate (task 3), and count what
//! a mip-mapped render of the map would read that the bake left empty.

use super::bake::{self, BakeSettings, Baked};
use super::Tasks;
use crate::cpu::Bvh;
use crate::geometry::{smooth_normals, MeshData};
use crate::grading::Failure;
use crate::progress::Progress;
use crate::{err, Result};
use glam::{Mat4, Vec2, Vec3};
use std::collections::HashMap;
use std::time::Instant;

/// `m`'s vertices merged where their positions are equal (split normals and UV
/// seams aside): one surface for the simplifier and for the cage's normals.
/// Returns the positions, the triangles on them, and each vertex's new index.
pub fn weld(m: &MeshData) -> (Vec<Vec3>, Vec<u32>, Vec<u32>) {
    let mut at: HashMap<[u32; 3], u32> = HashMap::new();
    let mut positions = vec![];
    let remap: Vec<u32> = m
        .positions
        .iter()
        .map(|p| {
            *at.entry(p.to_array().map(f32::to_bits)).or_insert_with(|| {
                positions.push(*p);
                positions.len() as u32 - 1
            })
        })
        .collect();
    let indices = m
        .indices
        .iter()
        .flatten()
        .map(|&i| remap[i as usize])
        .collect();
    (positions, indices, remap)
}

/// A low-poly made by simplification, without UVs yet.
pub struct Simplified {
    pub mesh: MeshData,
    /// The simplifier's own estimate of how far the low-poly strays from the
    /// high-poly, in the meshes' units (meshoptimizer's `result_error`, absolute).
    pub error: f32,
}

/// `high` reduced towards `triangles` triangles by meshoptimizer's edge-collapse
/// simplifier (quadric error metrics, Garland and Heckbert 1997), with smooth
/// normals. It may stop above the target where a collapse would tear the mesh.
pub fn simplify(high: &MeshData, triangles: usize) -> Result<Simplified> {
    let (positions, indices, _) = weld(high);
    let points: Vec<[f32; 3]> = positions.iter().map(|p| p.to_array()).collect();
    let mut error = 0.0;
    let kept = meshopt::simplify_decoder(
        &indices,
        &points,
        triangles.max(1) * 3,
        f32::MAX,
        meshopt::SimplifyOptions::ErrorAbsolute,
        Some(&mut error),
    );
    if kept.is_empty() {
        return Err(err!(
            "the simplifier left no triangle of the {} it was given",
            indices.len() / 3
        ));
    }
    // Only the vertices the kept triangles use, in their order.
    let mut new_index = vec![u32::MAX; positions.len()];
    let mut used = vec![];
    let flat: Vec<u32> = kept
        .iter()
        .map(|&i| {
            if new_index[i as usize] == u32::MAX {
                new_index[i as usize] = used.len() as u32;
                used.push(positions[i as usize]);
            }
            new_index[i as usize]
        })
        .collect();
    Ok(Simplified {
        mesh: MeshData {
            normals: smooth_normals(&used, &flat),
            uvs: vec![Vec2::ZERO; used.len()],
            positions: used,
            indices: flat.chunks(3).map(|t| [t[0], t[1], t[2]]).collect(),
            tangents: None,
        },
        error,
    })
}

/// `low` cut into charts and packed into one `size`² atlas, charts at least
/// `2 padding` texels apart (uvunwrap: segmentation by normal cones, least-squares
/// conformal maps, packing by shape, as xatlas does). Vertices are split along the
/// seams; each keeps its position and normal, so the surface and its shading are
/// unchanged.
pub fn unwrap(
    low: &MeshData,
    size: u32,
    padding: u32,
    progress: Option<&Progress>,
) -> Result<MeshData> {
    let indices: Vec<u32> = low.indices.iter().flatten().copied().collect();
    let points: Vec<[f32; 3]> = low.positions.iter().map(|p| p.to_array()).collect();
    let options = uvunwrap::Options {
        density: uvunwrap::Density::Auto { page_size: size },
        padding,
        ..Default::default()
    };
    let faces = low.indices.len();
    let atlas = uvunwrap::generate_with_progress(
        &[uvunwrap::MeshInput::new(&points, &indices)],
        &options,
        |p| {
            if let (Some(bar), uvunwrap::Stage::Parameterizing) = (progress, p.stage) {
                bar.set_total(faces);
                bar.advance(p.done.saturating_sub(bar.done()), "faces flattened");
            }
            true
        },
    )
    .map_err(|e| err!("cannot unwrap the low-poly: {e}"))?;
    if atlas.page_count != 1 {
        return Err(err!(
            "the charts need {} pages of {size}²: use a larger map or less padding",
            atlas.page_count
        ));
    }
    let m = &atlas.meshes[0];
    // The page is cropped to the rows it uses: its UVs span `height`, the map `size`.
    let scale = Vec2::new(atlas.width as f32, atlas.height as f32) / size as f32;
    let at = |v: &uvunwrap::OutputVertex| v.xref as usize;
    let out = MeshData {
        positions: m.vertices.iter().map(|v| low.positions[at(v)]).collect(),
        normals: m.vertices.iter().map(|v| low.normals[at(v)]).collect(),
        uvs: m
            .vertices
            .iter()
            .map(|v| Vec2::from(v.uv) * scale)
            .collect(),
        indices: m.indices.chunks(3).map(|t| [t[0], t[1], t[2]]).collect(),
        tangents: None,
    };
    out.validate("the unwrapped low-poly")?;
    Ok(out)
}

/// The cage's directions: at each vertex the mean of the face normals round its
/// position, whatever its own (split) normal, so that the cage is one closed
/// surface and rays cast along it leave no crack at a hard edge. Each face weighs
/// by its angle at the vertex (Thürmer and Wüthrich 1998), so that how a face is cut
/// into triangles does not tilt the direction: a cube's corner gets its diagonal.
pub fn cage_directions(low: &MeshData) -> Vec<Vec3> {
    let (positions, indices, remap) = weld(low);
    let mut n = vec![Vec3::ZERO; positions.len()];
    for t in indices.chunks(3) {
        let p = [0, 1, 2].map(|k| positions[t[k] as usize]);
        let face = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
        for k in 0..3 {
            let (a, b) = (p[(k + 1) % 3] - p[k], p[(k + 2) % 3] - p[k]);
            n[t[k] as usize] += face * a.angle_between(b);
        }
    }
    remap
        .iter()
        .map(|&i| n[i as usize].normalize_or_zero())
        .collect()
}

/// How far the cage stands off the low-poly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CageSize {
    /// [`AUTO_CAGE`] times the simplifier's error when the chain made the
    /// low-poly, 1 % of the bounding-box diagonal otherwise.
    Auto,
    /// In the meshes' units.
    Units(f32),
    /// A fraction of the high-poly's bounding-box diagonal.
    Fraction(f32),
}

/// The auto cage over the simplifier's error. Measured on the scan baked into a
/// 512² atlas at 1764, 588 and 176 triangles (`labs bench normal_map_generation`,
/// of some 136,000 to 171,000 rays): the error itself leaves 3,822 / 7,427 /
/// 14,233 rays missing, twice it 1 / 14 / 932, three times 0 / 0 / 407, five times
/// 0 / 0 / 242 (at 176 triangles the low-poly cuts across the head between the
/// ears' roots): the simplifier's estimate is not a bound, and past three times
/// a longer cage buys little.
pub const AUTO_CAGE: f32 = 3.0;

impl CageSize {
    /// In units, for `high` and the simplifier's `error` if there was one.
    pub fn distance(self, high: &MeshData, error: Option<f32>) -> f32 {
        match self {
            CageSize::Auto => error.map_or(0.01 * diagonal(high), |e| AUTO_CAGE * e),
            CageSize::Units(d) => d,
            CageSize::Fraction(f) => f * diagonal(high),
        }
    }
}

/// The length of `m`'s bounding box's diagonal.
pub fn diagonal(m: &MeshData) -> f32 {
    let (lo, hi) = m.positions.iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    (hi - lo).length()
}

/// For mip levels `0..levels`, how many of each level's texels that a bilinear
/// lookup reads with a non-zero weight at some baked texel's centre (a point on
/// the mesh) average in a level-0 texel that the bake and dilation left empty.
/// `w` and `h` powers of two, as the mip chain halves them; lookups clamp to the edge.
pub fn empty_reads(filled: &[bool], baked: &[bool], w: usize, h: usize, levels: u32) -> Vec<usize> {
    let mut counts = vec![];
    for level in 0..levels {
        let s = 1usize << level;
        let (lw, lh) = ((w / s).max(1), (h / s).max(1));
        // A level's texel is empty if any texel of its footprint is.
        let mut empty = vec![false; lw * lh];
        for y in 0..h {
            for x in 0..w {
                if !filled[y * w + x] {
                    empty[(y / s).min(lh - 1) * lw + (x / s).min(lw - 1)] = true;
                }
            }
        }
        let mut read = vec![false; lw * lh];
        // Clamped to the edge, as an atlas is sampled (it does not tile).
        let corners = |c: usize, n: usize| {
            let u = (c as f64 + 0.5) / s as f64 - 0.5;
            let i = u.floor();
            let at = |k: f64| (k.max(0.0) as usize).min(n - 1);
            [Some(at(i)), (u > i).then(|| at(i + 1.0))]
        };
        for y in 0..h {
            for x in 0..w {
                if !baked[y * w + x] {
                    continue;
                }
                for ly in corners(y, lh).into_iter().flatten() {
                    for lx in corners(x, lw).into_iter().flatten() {
                        read[ly * lw + lx] = true;
                    }
                }
            }
        }
        counts.push(read.iter().zip(&empty).filter(|(r, e)| **r && **e).count());
    }
    counts
}

/// The mip level a trilinear lookup takes on `low`'s front-facing triangles seen
/// through `view_proj` at `size` pixels, for a `map`-sized texture: λ = log2 ρ with
/// ρ² the texels a pixel covers (the GL specification's scale factor, here per
/// triangle from its areas in texels and in pixels), the largest over triangles of a
/// pixel or more. A lower bound per pixel: GL takes the longer axis of the footprint.
pub fn render_level(low: &MeshData, view_proj: Mat4, size: (u32, u32), map: (u32, u32)) -> f32 {
    let (w, h) = (size.0 as f32, size.1 as f32);
    let screen = |p: Vec3| {
        let c = view_proj * p.extend(1.0);
        Vec2::new((c.x / c.w + 1.0) * 0.5 * w, (c.y / c.w + 1.0) * 0.5 * h)
    };
    let area = |a: Vec2, b: Vec2, c: Vec2| 0.5 * (b - a).perp_dot(c - a);
    let texels = Vec2::new(map.0 as f32, map.1 as f32);
    low.indices
        .iter()
        .filter_map(|t| {
            let [a, b, c] = t.map(|i| i as usize);
            let px = area(
                screen(low.positions[a]),
                screen(low.positions[b]),
                screen(low.positions[c]),
            );
            let tx = area(
                low.uvs[a] * texels,
                low.uvs[b] * texels,
                low.uvs[c] * texels,
            )
            .abs();
            (px >= 1.0).then(|| 0.5 * (tx / px).log2())
        })
        .fold(0.0, f32::max)
}

/// What `labs bake` does, and how.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChainSettings {
    /// The low-poly's target triangle count, when the chain makes it.
    pub triangles: usize,
    /// The map's size; square when the chain makes the atlas.
    pub size: (u32, u32),
    pub padding: u32,
    pub cage: CageSize,
    pub dilation: u32,
    pub threads: usize,
}

/// A bake made by the chain, with each stage's time.
pub struct Chained {
    /// The low-poly, with its UVs and tangents, as the map is laid out on it.
    pub low: MeshData,
    /// The simplifier's error; `None` for a low-poly given by the user.
    pub error: Option<f32>,
    pub cage: f32,
    pub baked: Baked,
    /// (stage, seconds): simplify, unwrap, cage, bvh, bake, dilate.
    pub seconds: Vec<(&'static str, f64)>,
}

/// Makes the low-poly unless one is given (`low`, with its own UVs), then bakes
/// `high` onto it through the cage. `frames`: the tangent frames of the map.
pub fn run(
    tasks: &dyn Tasks,
    frames: &dyn crate::labs::normal_mapping::Tasks,
    high: &MeshData,
    low: Option<MeshData>,
    s: &ChainSettings,
    show: bool,
) -> std::result::Result<Chained, Failure> {
    let bar = |what: &str, total| show.then(|| Progress::new(what, total));
    let mut seconds = vec![];
    let mut clock = Instant::now();
    let mut lap = |stage, seconds: &mut Vec<_>| {
        seconds.push((stage, clock.elapsed().as_secs_f64()));
        clock = Instant::now();
    };
    let (low, error) = match low {
        Some(low) => (low, None),
        None => {
            if s.size.0 != s.size.1 {
                return Err(Failure::Error(format!(
                    "a {}x{} map: the atlas made here is square; give one size twice (e.g. 1024x1024), or your own low-poly",
                    s.size.0, s.size.1
                )));
            }
            let p = bar("simplify", 1);
            let simplified = simplify(high, s.triangles)?;
            p.inspect(|p| p.advance(1, "collapses"));
            lap("simplify", &mut seconds);
            let p = bar("unwrap", 400);
            let low = unwrap(&simplified.mesh, s.size.0, s.padding, p.as_ref())?;
            lap("unwrap", &mut seconds);
            (low, Some(simplified.error))
        }
    };
    let low = super::with_tangents(low, frames);
    let directions = cage_directions(&low);
    let cage = s.cage.distance(high, error);
    lap("cage", &mut seconds);
    let p = bar("bvh", 1);
    let bvh = Bvh::new(high);
    p.inspect(|p| p.advance(1, "nodes"));
    lap("bvh", &mut seconds);
    let settings = BakeSettings {
        width: s.size.0,
        height: s.size.1,
        cage,
        dilation: 0,
        threads: s.threads,
    };
    let p = bar("bake", (s.size.0 * s.size.1) as usize);
    let mut baked =
        bake::bake_in_cage(tasks, &low, &directions, high, &bvh, &settings, p.as_ref())?;
    lap("bake", &mut seconds);
    let p = bar("dilate", 1);
    bake::dilate(tasks, &mut baked, s.dilation)?;
    p.inspect(|p| p.advance(1, "rounds"));
    lap("dilate", &mut seconds);
    Ok(Chained {
        low,
        error,
        cage,
        baked,
        seconds,
    })
}

/// The misses as a picture, rows top-down: red where a ray met nothing within the
/// cage; where it met the high-poly, grey from white (on the low-poly) to black
/// (at the cage's end, either way); dark blue where dilation filled the margin,
/// black where nothing did.
pub fn misses_image(b: &Baked, cage: f32) -> image::RgbaImage {
    let filled = filled(b);
    image::RgbaImage::from_fn(b.width as u32, b.height as u32, |x, y| {
        let i = (b.height - 1 - y as usize) * b.width + x as usize;
        image::Rgba(match (b.covered[i], b.hit[i], filled[i]) {
            (true, true, _) => {
                let near = 1.0 - (b.offsets[i].abs() / cage).min(1.0);
                let g = (40.0 + 215.0 * near) as u8;
                [g, g, g, 255]
            }
            (true, false, _) => [255, 0, 0, 255],
            (false, _, true) => [20, 30, 90, 255],
            (false, _, false) => [0, 0, 0, 255],
        })
    })
}

/// The farthest hit from the low-poly, either way: the cage the bake needed.
pub fn farthest_hit(b: &Baked) -> f32 {
    b.offsets.iter().fold(0.0, |m, o| m.max(o.abs()))
}

/// Whether each texel holds a normal after the bake and dilation.
pub fn filled(b: &Baked) -> Vec<bool> {
    b.tangent.iter().map(|n| *n != Vec3::ZERO).collect()
}
