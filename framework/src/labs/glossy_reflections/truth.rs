//! The ground truth, in f64: the lobes and their densities, the estimator the
//! GPU computes (the same samples, to check a task's conventions exactly), and
//! the lobe's integral over the whole environment by quadrature over every
//! source texel (no sampling noise), cached on disk under a hash of its inputs.

use crate::envmap::directions::cube_direction;
use crate::grading::cache::{self, Fnv};
use glam::{DVec2, DVec3};
use std::f64::consts::PI;
use std::path::PathBuf;

pub use super::given::{alpha, exponent, frame, relative_error, Lobe};

/// Radical inverse in base 2 of `i`, exactly (a 32-bit fraction).
pub fn radical_inverse(i: u32) -> f64 {
    i.reverse_bits() as f64 / 4_294_967_296.0
}

/// The `k`-th of `n` Hammersley points: `(k/n, radical_inverse(k))`.
pub fn hammersley(k: u32, n: u32) -> DVec2 {
    DVec2::new(k as f64 / n as f64, radical_inverse(k))
}

fn spherical(cos_theta: f64, phi: f64) -> DVec3 {
    let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    DVec3::new(sin_theta * phi.cos(), sin_theta * phi.sin(), cos_theta)
}

/// Task 1b's answer: the Phong direction about z and its density.
pub fn phong(u: DVec2, s: f64) -> (DVec3, f64) {
    let c = (1.0 - u.x).powf(1.0 / (s + 1.0));
    (spherical(c, 2.0 * PI * u.y), phong_pdf(c, s))
}

/// Zero past 90° from the axis, `s = 0` included (where `(cos θ)⁰` would be 1).
pub fn phong_pdf(cos_theta: f64, s: f64) -> f64 {
    if cos_theta < 0.0 {
        return 0.0;
    }
    (s + 1.0) / (2.0 * PI) * cos_theta.powf(s)
}

/// GGX's distribution of normals at `cos θ_h`.
pub fn ggx_d(cos_h: f64, alpha: f64) -> f64 {
    let a2 = alpha * alpha;
    let t = cos_h * cos_h * (a2 - 1.0) + 1.0;
    a2 / (PI * t * t)
}

/// Task 1c's answer: the GGX direction for the view `v` about z and its density.
pub fn ggx(u: DVec2, alpha: f64, v: DVec3) -> (DVec3, f64) {
    let a2 = alpha * alpha;
    let c = ((1.0 - u.x) / (1.0 + (a2 - 1.0) * u.x)).max(0.0).sqrt();
    let h = spherical(c, 2.0 * PI * u.y);
    let vh = v.dot(h);
    (2.0 * vh * h - v, ggx_pdf(c, vh, alpha))
}

pub fn ggx_pdf(cos_h: f64, v_dot_h: f64, alpha: f64) -> f64 {
    ggx_d(cos_h, alpha) * cos_h / (4.0 * v_dot_h.abs())
}

/// Task 1e's answer: the world direction of sample `u` of `lobe` at
/// `roughness` for the normal `n` and the view `v` (both unit), and its density.
pub fn lobe_sample(u: DVec2, lobe: Lobe, roughness: f64, n: DVec3, v: DVec3) -> (DVec3, f64) {
    match lobe {
        Lobe::Phong => {
            let r = 2.0 * n.dot(v) * n - v;
            let (x, y) = frame(r);
            let (l, pdf) = phong(u, exponent(roughness));
            (x * l.x + y * l.y + r * l.z, pdf)
        }
        Lobe::Ggx => {
            let (x, y) = frame(n);
            let local = DVec3::new(v.dot(x), v.dot(y), v.dot(n));
            let (l, pdf) = ggx(u, alpha(roughness), local);
            (x * l.x + y * l.y + n * l.z, pdf)
        }
    }
}

/// The lobe's weight of a direction `l` (unnormalised density times `n·l`),
/// the integrand of [`integrate`] and the estimator's limit.
pub fn weight(l: DVec3, lobe: Lobe, roughness: f64, n: DVec3, v: DVec3) -> f64 {
    let nl = n.dot(l);
    if nl <= 0.0 {
        return 0.0;
    }
    match lobe {
        Lobe::Phong => {
            let r = 2.0 * n.dot(v) * n - v;
            phong_pdf(r.dot(l), exponent(roughness)) * nl
        }
        Lobe::Ggx => {
            let h = (v + l).normalize_or_zero();
            if h == DVec3::ZERO {
                return 0.0;
            }
            ggx_pdf(n.dot(h).max(0.0), v.dot(h), alpha(roughness)) * nl
        }
    }
}

/// Mean texel solid angle of a cube map of `size`² faces: FIS's `Ω_p`.
pub fn texel_solid_angle(size: f64) -> f64 {
    4.0 * PI / (6.0 * size * size)
}

/// The bias added to FIS's level: the one that `labs bench glossy_reflections`'s
/// study measures least error with on GL's box-filtered pyramid, on both
/// environments at 32 samples (bias -1: 4.4 % on the city, 32 % under the sun;
/// the paper's +1: 28 % and 86 %, worse than plain sampling's 7.4 % on the city).
pub const FIS_BIAS: f64 = -1.0;

/// Task 4's answer: the source level of a sample of density `pdf` among
/// `count` (Colbert & Křivánek 2007, eq. 13, with [`FIS_BIAS`] for its bias):
/// `max(½ log₂(Ω_s / Ω_p) - 1, 0)`, `Ω_s = 1/(count · pdf)`.
pub fn fis_lod(pdf: f64, count: u32, size: f64) -> f64 {
    let omega_s = 1.0 / (count as f64 * pdf);
    (0.5 * (omega_s / texel_solid_angle(size)).log2() + FIS_BIAS).max(0.0)
}

/// Task 2's estimator, as the GPU computes it (`filter_size` 0: every sample
/// at level 0), with `radiance(l, lod)`.
pub fn estimate(
    n: DVec3,
    v: DVec3,
    roughness: f64,
    lobe: Lobe,
    count: u32,
    filter_size: f64,
    radiance: impl Fn(DVec3, f64) -> DVec3,
) -> DVec3 {
    if roughness == 0.0 {
        return radiance(2.0 * n.dot(v) * n - v, 0.0);
    }
    let (mut sum, mut total) = (DVec3::ZERO, 0.0);
    for k in 0..count {
        let (l, pdf) = lobe_sample(hammersley(k, count), lobe, roughness, n, v);
        let c = n.dot(l);
        if c <= 0.0 {
            continue;
        }
        let lod = if filter_size > 0.0 {
            fis_lod(pdf, count, filter_size)
        } else {
            0.0
        };
        sum += radiance(l, lod) * c;
        total += c;
    }
    if total > 0.0 {
        sum / total
    } else {
        DVec3::ZERO
    }
}

/// A cube map's level-0 texels as the quadrature reads them: direction, solid
/// angle and radiance.
pub struct Source {
    pub size: u32,
    pub texels: Vec<(DVec3, f64, DVec3)>,
    key: u64,
}

/// The exact solid angle of the face square `[x0, x1]×[y0, y1]` of the cube
/// `[-1, 1]³`: the area element `(1 + x² + y²)^(-3/2)` integrated in closed form.
fn face_area(x0: f64, y0: f64, x1: f64, y1: f64) -> f64 {
    let f = |x: f64, y: f64| (x * y).atan2((x * x + y * y + 1.0).sqrt());
    f(x0, y0) - f(x0, y1) - f(x1, y0) + f(x1, y1)
}

impl Source {
    /// Six `size`² RGB faces (GL's order, row `j` at `t = (j + ½)/size`).
    pub fn new(size: u32, faces: &[Vec<f32>; 6]) -> Self {
        let mut texels = Vec::with_capacity(6 * (size * size) as usize);
        let mut key = Fnv::new();
        key.u64(size as u64);
        let m = size as f64;
        for (f, face) in faces.iter().enumerate() {
            for j in 0..size {
                for i in 0..size {
                    let k = ((j * size + i) * 3) as usize;
                    let c = DVec3::new(face[k] as f64, face[k + 1] as f64, face[k + 2] as f64);
                    for x in &face[k..k + 3] {
                        key.u64(x.to_bits() as u64);
                    }
                    let st = DVec2::new((i as f64 + 0.5) / m, (j as f64 + 0.5) / m);
                    let (x0, y0) = (2.0 * i as f64 / m - 1.0, 2.0 * j as f64 / m - 1.0);
                    let area = face_area(x0, y0, x0 + 2.0 / m, y0 + 2.0 / m);
                    texels.push((cube_direction(f, st).normalize(), area, c));
                }
            }
        }
        Self {
            size,
            texels,
            key: key.0,
        }
    }

    /// The lobe's integral over every texel, normalised by the lobe's own
    /// integral over them: what the estimator converges to.
    pub fn integrate(&self, n: DVec3, v: DVec3, roughness: f64, lobe: Lobe) -> DVec3 {
        if roughness == 0.0 {
            return self.nearest(2.0 * n.dot(v) * n - v);
        }
        let (mut sum, mut total) = (DVec3::ZERO, 0.0);
        for (d, area, c) in &self.texels {
            if d.dot(n) <= 0.0 {
                continue;
            }
            let w = weight(*d, lobe, roughness, n, v) * area;
            sum += *c * w;
            total += w;
        }
        if total > 0.0 {
            sum / total
        } else {
            DVec3::ZERO
        }
    }

    /// The mean of the texels' channels (not weighted by solid angle): the
    /// scale of the relative errors' floors.
    pub fn mean_radiance(&self) -> f64 {
        self.texels
            .iter()
            .map(|t| t.2.dot(DVec3::ONE) / 3.0)
            .sum::<f64>()
            / self.texels.len() as f64
    }

    /// The radiance of the texel `d` falls in.
    pub fn nearest(&self, d: DVec3) -> DVec3 {
        let (face, st) = crate::envmap::directions::cube_face(d);
        let m = self.size as f64;
        let (i, j) = (
            (st.x * m).floor().clamp(0.0, m - 1.0) as usize,
            (st.y * m).floor().clamp(0.0, m - 1.0) as usize,
        );
        self.texels[(face * self.size as usize + j) * self.size as usize + i].2
    }
}

/// The prefiltered map's truth: level `k` (of `levels`, roughness
/// `k / (levels - 1)`) of `(size >> k)`² texels a face, RGB, each texel the
/// [`Source::integrate`] of its centre's direction with `n = v = r`. Level 0 is
/// the source itself. Computed on every core, cached on disk under a hash of
/// the source's texels, the levels and the lobe.
pub fn prefiltered(source: &Source, levels: u32, lobe: Lobe) -> Vec<Vec<f32>> {
    let mut key = Fnv(source.key);
    key.u64(levels as u64);
    key.u64(lobe.code() as u64);
    key.u64(CACHE_VERSION);
    let path = cache_dir().join(format!("prefiltered-{:016x}.f32", key.0));
    let sizes: Vec<usize> = (0..levels)
        .map(|k| ((source.size >> k).max(1)) as usize)
        .collect();
    let lengths: Vec<usize> = sizes.iter().map(|m| 6 * m * m * 3).collect();
    if let Some(all) = cache::read::<f32>(&path, lengths.iter().sum::<usize>()) {
        let mut at = 0;
        return lengths
            .iter()
            .map(|n| {
                at += n;
                all[at - n..at].to_vec()
            })
            .collect();
    }
    let out = compute_prefiltered(source, levels, lobe);
    cache::write(&path, &out.concat());
    out
}

/// [`prefiltered`] without the cache: every level computed now.
pub fn compute_prefiltered(source: &Source, levels: u32, lobe: Lobe) -> Vec<Vec<f32>> {
    let sizes: Vec<usize> = (0..levels)
        .map(|k| ((source.size >> k).max(1)) as usize)
        .collect();
    let mut out: Vec<Vec<f32>> = vec![];
    for (k, m) in sizes.iter().enumerate() {
        let roughness = if levels > 1 {
            k as f64 / (levels - 1) as f64
        } else {
            0.0
        };
        let texel = |index: usize| {
            let (f, rest) = (index / (m * m), index % (m * m));
            let st = DVec2::new((rest % m) as f64 + 0.5, (rest / m) as f64 + 0.5) / *m as f64;
            let r = cube_direction(f, st).normalize();
            source.integrate(r, r, roughness, lobe)
        };
        let values = parallel_map(6 * m * m, texel);
        out.push(values.iter().flat_map(|c| c.as_vec3().to_array()).collect());
    }
    out
}

/// Bumped when the truth's definition changes, so that no cache outlives it.
const CACHE_VERSION: u64 = 2;

/// `target/labs-cache/glossy_reflections` under the workspace root.
pub fn cache_dir() -> PathBuf {
    cache::dir("glossy_reflections")
}

/// `f(0..count)` on every core, in order.
pub fn parallel_map<T: Send + Default + Clone>(
    count: usize,
    f: impl Fn(usize) -> T + Sync,
) -> Vec<T> {
    let threads = crate::work::threads().max(1);
    let chunk = count.div_ceil(threads).max(1);
    let mut out = vec![T::default(); count];
    std::thread::scope(|s| {
        for (c, part) in out.chunks_mut(chunk).enumerate() {
            let f = &f;
            s.spawn(move || {
                for (i, slot) in part.iter_mut().enumerate() {
                    *slot = f(c * chunk + i);
                }
            });
        }
    });
    out
}

/// The unit sphere's normal and view at pixel `(x, y)` (GL's order) of a
/// `w`×`h` picture from `camera`: `None` off it or where `n·v <= min_cos` (near its silhouette).
pub fn sphere_at(
    camera: &crate::camera::OrbitCamera,
    (w, h): (u32, u32),
    x: u32,
    y: u32,
    min_cos: f64,
) -> Option<(DVec3, DVec3)> {
    let inverse = (camera.projection(w as f32 / h as f32) * camera.view())
        .as_dmat4()
        .inverse();
    let ndc = DVec2::new(
        (x as f64 + 0.5) / w as f64 * 2.0 - 1.0,
        (y as f64 + 0.5) / h as f64 * 2.0 - 1.0,
    );
    let unproject = |z: f64| {
        let p = inverse * glam::DVec4::new(ndc.x, ndc.y, z, 1.0);
        p.truncate() / p.w
    };
    let (near, far) = (unproject(-1.0), unproject(1.0));
    let d = (far - near).normalize();
    let b = near.dot(d);
    let disc = b * b - (near.length_squared() - 1.0);
    if disc < 0.0 {
        return None;
    }
    let n = (near + d * (-b - disc.sqrt())).normalize();
    let v = -d;
    (n.dot(v) > min_cos).then_some((n, v))
}
