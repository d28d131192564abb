//! The ground truth: each pixel's ray traced exactly against the bilinear height
//! surface ([`crate::cpu::HeightSurface`]) on the polygon, or against the
//! displaced curved mesh ([`super::displaced`]), shaded as the GPU shades, and
//! the error of a variant's texture coordinates against it, in texels.

use super::displaced::Displaced;
use super::maps::{bilinear, Maps, TILE};
use super::scene::{self, Scene, Shape};
pub use super::uv_error::{texels_apart, uv_error_of, uv_error_picture, UvError, ERROR_IMAGE_MAX};
use crate::geometry::MeshData;
use crate::grading::cache::{self, Fnv};
use crate::grading::memo::Memo;
use crate::labs::normal_mapping as nm;
use glam::{DVec2, DVec3, Mat4, Vec2, Vec3, Vec4};
use std::sync::Arc;

/// Per pixel (rows top-down): where the ray first meets the surface, `None` where
/// it misses the polygon, and the picture shaded from those texture coordinates.
pub struct Truth {
    pub size: (u32, u32),
    pub uv: Vec<Option<DVec2>>,
    /// The bilinear patch's unit normal at the hit.
    pub normal: Vec<Option<DVec3>>,
    pub image: image::RgbaImage,
}

/// The rays through the pixel centres of a scene's camera.
pub struct PixelRays {
    inverse: glam::DMat4,
    size: (u32, u32),
}

impl PixelRays {
    pub fn new(s: &Scene, size: (u32, u32)) -> Self {
        Self {
            inverse: s.view_projection(size).as_dmat4().inverse(),
            size,
        }
    }

    /// The ray through the centre of pixel `(x, y)` (row `y` from the top):
    /// its origin on the near plane, its unit direction.
    pub fn ray(&self, x: u32, y: u32) -> (DVec3, DVec3) {
        let ndc = DVec2::new(
            (x as f64 + 0.5) / self.size.0 as f64 * 2.0 - 1.0,
            1.0 - (y as f64 + 0.5) / self.size.1 as f64 * 2.0,
        );
        let near = self.inverse.project_point3(ndc.extend(-1.0));
        let far = self.inverse.project_point3(ndc.extend(1.0));
        (near, (far - near).normalize())
    }
}

/// The unit tangent-space normal of the lab's normal map at `uv`, bilinear.
pub fn normal_map_at(normals: &[f32], uv: DVec2) -> DVec3 {
    bilinear(TILE, TILE, uv, |i, j| {
        let k = (j * TILE + i) * 4;
        DVec3::new(
            normals[k] as f64,
            normals[k + 1] as f64,
            normals[k + 2] as f64,
        )
    })
    .normalize()
}

/// The 8-bit colour the lab's shader writes for texture coordinates `uv` and the
/// world-space shading normal `n` (albedo × (0.25 + 0.75 N·L), sRGB-encoded).
pub fn shade(maps: &Maps, uv: DVec2, n: DVec3) -> [u8; 4] {
    let albedo = bilinear(TILE, TILE, uv, |i, j| {
        let p = maps.albedo.get_pixel(i as u32, (TILE - 1 - j) as u32);
        DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64) / 255.0
    });
    let c = albedo * (0.25 + 0.75 * n.dot(scene::light().as_dvec3()).max(0.0));
    let srgb = |c: f64| {
        let c = c.clamp(0.0, 1.0);
        let e = if c < 0.0031308 {
            12.92 * c
        } else {
            1.055 * c.powf(1.0 / 2.4) - 0.055
        };
        (e * 255.0).round() as u8
    };
    [srgb(c.x), srgb(c.y), srgb(c.z), 255]
}

/// Small triangles a base triangle is cut into along each edge, for the curved
/// scenes' truth: the sphere's edges are about 12 texels long, the cylinder's 8,
/// cut into 0.4 and 0.3 texel; how far the truth still is from the surface is
/// measured by `tests/suite/relief_mapping_curved.rs` (about 0.02 texel).
pub fn subdivisions(shape: Shape) -> u32 {
    match shape {
        Shape::Cylinder => 24,
        _ => 32,
    }
}

/// What a truth depends on: the scene, its scale and view, the image size.
type Key = (&'static str, u32, [u32; 7], (u32, u32));

/// The truths traced in this process: every variant's probe compares against the
/// same ones. The scenes are fixed, so few are made (the window's views, each its
/// own, use [`trace_once`]).
static TRACED: Memo<Key, Truth> = Memo::new();

/// The truth of every pixel of `s` at `size` (on all cores, once a process for
/// the same scene, scale, view and size): on the polygon, the exact bilinear
/// height field; on a curved shape, its displaced mesh (see [`super::displaced`]),
/// whose tangent frames are built by `frames`, kept on disk for the next process.
pub fn trace(maps: &Maps, s: &Scene, size: (u32, u32), frames: &dyn nm::Tasks) -> Arc<Truth> {
    let (eye, c) = (s.camera.eye(), &s.camera);
    let view = [
        eye.x, eye.y, eye.z, c.target.x, c.target.y, c.target.z, c.fov_y,
    ];
    let key: Key = (s.name, s.scale.to_bits(), view.map(f32::to_bits), size);
    let made = TRACED.get(key, || {
        Some(if s.shape.curved() {
            trace_curved_cached(maps, s, size, frames)
        } else {
            trace_plane_cached(maps, s, size)
        })
    });
    made.expect("a truth is always made")
}

/// [`trace`], made anew and kept neither in memory nor on disk (the window's
/// views, each its own).
pub fn trace_once(maps: &Maps, s: &Scene, size: (u32, u32), frames: &dyn nm::Tasks) -> Truth {
    if s.shape.curved() {
        trace_curved(maps, s, size, frames, subdivisions(s.shape))
    } else {
        trace_plane(maps, s, size)
    }
}

/// Per pixel (rows top-down), on all cores: `hit(ray)`.
fn per_pixel<T: Send + Clone>(
    s: &Scene,
    size: (u32, u32),
    hit: impl Fn(DVec3, DVec3) -> Option<T> + Sync,
) -> Vec<Option<T>> {
    let (w, h) = (size.0 as usize, size.1 as usize);
    let rays = PixelRays::new(s, size);
    let rows: Vec<std::sync::Mutex<Vec<Option<T>>>> =
        (0..h).map(|_| std::sync::Mutex::new(vec![])).collect();
    let traced = crate::work::parallel(0..h, crate::work::threads(), |y| {
        let row = (0..w)
            .map(|x| {
                let (o, d) = rays.ray(x as u32, y as u32);
                hit(o, d)
            })
            .collect();
        *rows[y].lock().unwrap_or_else(|e| e.into_inner()) = row;
    });
    // Tracing has no student code: a failure here is a framework bug.
    traced.expect("tracing the ground truth");
    rows.into_iter()
        .flat_map(|r| r.into_inner().unwrap_or_else(|e| e.into_inner()))
        .collect()
}

/// The picture of the hits' texture coordinates and world-space shading normals.
fn truth_of(maps: &Maps, size: (u32, u32), hits: Vec<Option<(DVec2, DVec3)>>) -> Truth {
    let mut image = image::RgbaImage::from_pixel(size.0, size.1, image::Rgba(scene::BACKGROUND));
    for (i, h) in hits.iter().enumerate() {
        if let Some((uv, n)) = h {
            let (x, y) = (i as u32 % size.0, i as u32 / size.0);
            image.put_pixel(x, y, image::Rgba(shade(maps, *uv, *n)));
        }
    }
    Truth {
        size,
        uv: hits.iter().map(|h| h.map(|h| h.0)).collect(),
        normal: hits.iter().map(|h| h.map(|h| h.1)).collect(),
        image,
    }
}

/// The curved scene's truth, each base triangle cut into `k²`. Its shading normal
/// is the normal map's, in the base frame at the true point: what every variant
/// computes at the coordinates it finds. Kept as [`PIXEL_FLOATS`] floats a pixel.
pub fn trace_curved(
    maps: &Maps,
    s: &Scene,
    size: (u32, u32),
    frames: &dyn nm::Tasks,
    k: u32,
) -> Truth {
    let floats = curved_floats(maps, s, size, &s.shape.mesh(frames), k);
    truth_of(maps, size, hits_of(&floats))
}

/// Numbers a pixel of a kept truth: hit (1 or 0), u, v, and the normal.
pub const PIXEL_FLOATS: usize = 6;
/// Bumped when the curved truth's definition changes, so that no cache outlives it.
const CACHE_VERSION: u64 = 1;

/// [`trace_curved`] at [`subdivisions`], from the disk cache when it was traced
/// before (each probe runs in its own process; the sphere's takes 2.5 s), under
/// a hash of the scene, the size, the mesh with its frames and the heights.
fn trace_curved_cached(maps: &Maps, s: &Scene, size: (u32, u32), frames: &dyn nm::Tasks) -> Truth {
    let (mesh, k) = (s.shape.mesh(frames), subdivisions(s.shape));
    let mut key = view_key(maps, s, size);
    key.u64(k as u64);
    key.f32s(
        mesh.positions
            .iter()
            .chain(&mesh.normals)
            .flat_map(|v| v.to_array()),
    );
    key.f32s(mesh.uvs.iter().flat_map(|v| v.to_array()));
    key.f32s(mesh.tangents.iter().flatten().flat_map(|v| v.to_array()));
    let path = cache::dir("relief_mapping").join(format!("curved-{:016x}.f32", key.0));
    let len = (size.0 * size.1) as usize * PIXEL_FLOATS;
    let floats = cache::read::<f32>(&path, len).unwrap_or_else(|| {
        let floats = curved_floats(maps, s, size, &mesh, k);
        cache::write(&path, &floats);
        floats
    });
    truth_of(maps, size, hits_of(&floats))
}

/// What a truth of either shape is traced from: the scene, its camera, the
/// size and the heights.
fn view_key(maps: &Maps, s: &Scene, size: (u32, u32)) -> Fnv {
    let mut key = Fnv::new();
    key.u64(CACHE_VERSION);
    key.str(s.name);
    key.u64(((size.0 as u64) << 32) | size.1 as u64);
    let (eye, c) = (s.camera.eye(), &s.camera);
    key.f32s([s.scale, eye.x, eye.y, eye.z, c.fov_y]);
    key.f32s(c.target.to_array());
    key.f32s(maps.heights.iter().copied());
    key
}

/// [`trace_plane`], from the disk cache when it was traced before (every
/// variant's probe traces the same scenes, each in its own process), its hits
/// kept as f64: read back, the same truth to the bit.
fn trace_plane_cached(maps: &Maps, s: &Scene, size: (u32, u32)) -> Truth {
    let key = view_key(maps, s, size);
    let path = cache::dir("relief_mapping").join(format!("plane-{:016x}.f64", key.0));
    let len = (size.0 * size.1) as usize * PIXEL_FLOATS;
    let hits = match cache::read::<f64>(&path, len) {
        Some(numbers) => hits_of(&numbers),
        None => {
            let hits = plane_hits(maps, s, size);
            cache::write(&path, &numbers_of(&hits));
            hits
        }
    };
    plane_truth(maps, s.scale, size, &hits)
}

/// Every pixel's ray cast through the displaced `mesh`, as [`PIXEL_FLOATS`]
/// floats: computed or read back from the cache, the same numbers.
fn curved_floats(maps: &Maps, s: &Scene, size: (u32, u32), mesh: &MeshData, k: u32) -> Vec<f32> {
    let (vp, eye) = (s.view_projection(size), s.camera.eye());
    let surface = Displaced::new(mesh, maps, s.scale, k, |tri| {
        visible(mesh, tri, vp, eye, s.scale)
    });
    let normals = maps.normal_map(s.scale);
    let hits = per_pixel(s, size, |o, d| {
        let h = surface.intersect(o, d)?;
        let nt = normal_map_at(&normals, h.uv);
        Some((h.uv, (h.t * nt.x + h.b * nt.y + h.n * nt.z).normalize()))
    });
    numbers_of(&hits).into_iter().map(|x| x as f32).collect()
}

/// Hits as [`PIXEL_FLOATS`] numbers a pixel, as a cache keeps them.
fn numbers_of(hits: &[Option<(DVec2, DVec3)>]) -> Vec<f64> {
    hits.iter()
        .flat_map(|h| match h {
            Some((uv, n)) => [1.0, uv.x, uv.y, n.x, n.y, n.z],
            None => [0.0; PIXEL_FLOATS],
        })
        .collect()
}

/// [`numbers_of`] read back.
fn hits_of<T: Copy + Into<f64>>(numbers: &[T]) -> Vec<Option<(DVec2, DVec3)>> {
    numbers
        .chunks(PIXEL_FLOATS)
        .map(|p| {
            let f = |i: usize| p[i].into();
            (f(0) == 1.0).then(|| (DVec2::new(f(1), f(2)), DVec3::new(f(3), f(4), f(5))))
        })
        .collect()
}

/// Whether a base triangle's shell (its corners, and the same `scale` inwards)
/// may be seen: not wholly beyond one plane of the view frustum, and not turned
/// away from the eye at every corner (by more than 107°: the displaced surface's
/// walls turn, the base surface is closed where it is seen).
fn visible(mesh: &MeshData, tri: [usize; 3], vp: Mat4, eye: Vec3, scale: f32) -> bool {
    let away = tri.iter().all(|&i| {
        let (p, n) = (mesh.positions[i], mesh.normals[i]);
        n.dot((eye - p).normalize()) < -0.3
    });
    let clip: Vec<Vec4> = tri
        .iter()
        .flat_map(|&i| {
            let (p, n) = (mesh.positions[i], mesh.normals[i]);
            [p, p - n * scale]
        })
        .map(|p| vp * p.extend(1.0))
        .collect();
    let beyond = (0..3)
        .any(|axis| clip.iter().all(|c| c[axis] < -c.w) || clip.iter().all(|c| c[axis] > c.w));
    !away && !beyond
}

/// The polygon's truth: the exact bilinear height field, shaded with its normal map.
fn trace_plane(maps: &Maps, s: &Scene, size: (u32, u32)) -> Truth {
    plane_truth(maps, s.scale, size, &plane_hits(maps, s, size))
}

/// Each pixel's hit on the polygon's height field: its texture coordinates and
/// the bilinear patch's normal.
fn plane_hits(maps: &Maps, s: &Scene, size: (u32, u32)) -> Vec<Option<(DVec2, DVec3)>> {
    let surface = maps.surface(s.scale);
    per_pixel(s, size, |o, d| {
        // The polygon first: the variants only draw where it is.
        if d.z >= 0.0 {
            return None;
        }
        let t = -o.z / d.z;
        let p = o + t * d;
        if p.x.abs() > scene::HALF as f64 || p.y.abs() > scene::HALF as f64 {
            return None;
        }
        surface
            .intersect(DVec3::new(p.x, p.y, 0.0), d)
            .map(|hit| (hit.uv, hit.normal))
    })
}

/// The polygon's truth from its hits: shaded from the normal map at the hit, as
/// the GPU shades; `normal` is the bilinear patch's own.
fn plane_truth(
    maps: &Maps,
    scale: f32,
    size: (u32, u32),
    hits: &[Option<(DVec2, DVec3)>],
) -> Truth {
    let normals = maps.normal_map(scale);
    let mut t = truth_of(
        maps,
        size,
        hits.iter()
            .map(|h| h.map(|h| (h.0, normal_map_at(&normals, h.0))))
            .collect(),
    );
    t.normal = hits.iter().map(|h| h.map(|h| h.1)).collect();
    t
}

pub fn uv_error(truth: &Truth, got: &[Option<Vec2>]) -> UvError {
    uv_error_where(truth, got, |_| true)
}

/// [`uv_error`] over the pixels `i` (row-major, top-down) where `keep(i)`.
pub fn uv_error_where(
    truth: &Truth,
    got: &[Option<Vec2>],
    keep: impl Fn(usize) -> bool,
) -> UvError {
    uv_error_of(&truth.uv, got, keep)
}

/// The pixels within `radius` pixels (a square) of the true silhouette: those
/// whose neighbourhood holds both pixels where the surface is and where it is not.
pub fn silhouette_band(truth: &Truth, radius: i32) -> Vec<bool> {
    let (w, h) = (truth.size.0 as i32, truth.size.1 as i32);
    let covered = |x: i32, y: i32| truth.uv[(y * w + x) as usize].is_some();
    (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| {
            let (mut some, mut none) = (false, false);
            for j in (y - radius).max(0)..=(y + radius).min(h - 1) {
                for i in (x - radius).max(0)..=(x + radius).min(w - 1) {
                    if covered(i, j) {
                        some = true;
                    } else {
                        none = true;
                    }
                }
            }
            some && none
        })
        .collect()
}

/// The angle between a variant's shading normals and the true surface's, in
/// degrees: (mean, 95th percentile) over the pixels where both drew.
pub fn normal_error(truth: &Truth, got: &[Option<glam::Vec3>]) -> (f64, f64) {
    let mut a: Vec<f64> = truth
        .normal
        .iter()
        .zip(got)
        .filter_map(|(t, g)| Some((t.as_ref()?, g.as_ref()?)))
        .map(|(t, g)| {
            let g = g.as_dvec3().normalize_or_zero();
            t.dot(g).clamp(-1.0, 1.0).acos().to_degrees()
        })
        .collect();
    if a.is_empty() {
        return (0.0, 0.0);
    }
    a.sort_unstable_by(f64::total_cmp);
    let mean = a.iter().sum::<f64>() / a.len() as f64;
    (mean, a[(a.len() * 95 / 100).min(a.len() - 1)])
}

/// A picture of the per-pixel error against the truth: black (exact) through red
/// and yellow to white at [`ERROR_IMAGE_MAX`] texels or more; magenta where the
/// coordinates are NaN, cyan where only one of the two drew, the background
/// where neither did.
pub fn uv_error_image(truth: &Truth, got: &[Option<glam::Vec2>]) -> image::RgbaImage {
    uv_error_picture(truth.size, &truth.uv, got)
}
