//! The bake from a high-poly alone, as Blender, xNormal or Substance do it (slide
//! "à partir d'un maillage 3D très détaillé"): simplify it into a low-poly
//! (meshoptimizer), cut the low-poly into a UV atlas (uvunwrap, after xatlas), push a cage out
//! along its averaged normals, bake (tasks 2a-2d), dilate (task 3), and count what
//! a mip-mapped render of the map would read that the bake left empty.

use super::bake::{self, BakeSettings, Baked};
use super::Tasks;
use crate::cpu::Bvh;
use crate::geometry::{remesh, MeshData};
use crate::grading::Failure;
use crate::progress::Progress;
use glam::{Mat4, Vec2, Vec3};
use std::time::Instant;

/// The cage's directions: at each vertex the mean of the face normals round its
/// position, whatever its own (split) normal, so that the cage is one closed
/// surface and rays cast along it leave no crack at a hard edge; angle-weighted, so
/// that how a face is cut into triangles does not tilt it: a cube's corner gets its
/// diagonal.
pub fn cage_directions(low: &MeshData) -> Vec<Vec3> {
    let (positions, indices, remap) = remesh::weld(low);
    let n = remesh::angle_weighted_normals(&positions, &indices);
    remap.iter().map(|&i| n[i as usize]).collect()
}

/// How far the cage stands off the low-poly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CageSize {
    /// [`AUTO_CAGE`] times the simplifier's error when the chain made the
    /// low-poly (at least 0.1 % of the bounding-box diagonal), 1 % of the
    /// diagonal otherwise.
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
            // A floor of 0.1 % of the diagonal: a low-poly that kept every
            // triangle has no error, and a cage of 0 would meet nothing.
            CageSize::Auto => error.map_or(0.01 * remesh::diagonal(high), |e| {
                (AUTO_CAGE * e).max(0.001 * remesh::diagonal(high))
            }),
            CageSize::Units(d) => d,
            CageSize::Fraction(f) => f * remesh::diagonal(high),
        }
    }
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
            let simplified = remesh::simplify(high, s.triangles)?;
            p.inspect(|p| p.advance(1, "collapses"));
            lap("simplify", &mut seconds);
            let p = bar("unwrap", simplified.mesh.indices.len());
            let low = remesh::unwrap(&simplified.mesh, s.size.0, s.padding, p.as_ref())?;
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
