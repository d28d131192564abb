//! The ground truth: each pixel's ray traced exactly against the bilinear height
//! surface ([`crate::cpu::HeightSurface`]), shaded as the GPU shades, and the
//! error of a variant's texture coordinates against it, in texels.

use super::maps::{bilinear, Maps, TILE};
use super::scene::{self, Scene};
use glam::{DVec2, DVec3, Vec2};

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

/// The 8-bit colour the lab's shader writes for texture coordinates `uv`
/// (albedo × (0.25 + 0.75 N·L), sRGB-encoded), from the same maps.
pub fn shade(maps: &Maps, normals: &[f32], uv: DVec2) -> [u8; 4] {
    let albedo = bilinear(TILE, TILE, uv, |i, j| {
        let p = maps.albedo.get_pixel(i as u32, (TILE - 1 - j) as u32);
        DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64) / 255.0
    });
    let n = bilinear(TILE, TILE, uv, |i, j| {
        let k = (j * TILE + i) * 4;
        DVec3::new(
            normals[k] as f64,
            normals[k + 1] as f64,
            normals[k + 2] as f64,
        )
    })
    .normalize();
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

/// Traces every pixel of `s` at `size`, on all cores.
pub fn trace(maps: &Maps, s: &Scene, size: (u32, u32)) -> Truth {
    let surface = maps.surface(s.scale);
    let normals = maps.normal_map(s.scale);
    let (w, h) = (size.0 as usize, size.1 as usize);
    let rays = PixelRays::new(s, size);
    type Hit = Option<(DVec2, DVec3)>;
    let rows: Vec<std::sync::Mutex<Vec<Hit>>> =
        (0..h).map(|_| std::sync::Mutex::new(vec![])).collect();
    let traced = crate::work::parallel(0..h, crate::work::threads(), |y| {
        let row = (0..w)
            .map(|x| {
                let (o, d) = rays.ray(x as u32, y as u32);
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
            .collect();
        *rows[y].lock().unwrap_or_else(|e| e.into_inner()) = row;
    });
    // Tracing has no student code: a failure here is a framework bug.
    traced.expect("tracing the height field");
    let hits: Vec<Hit> = rows
        .into_iter()
        .flat_map(|r| r.into_inner().unwrap_or_else(|e| e.into_inner()))
        .collect();
    let uv: Vec<Option<DVec2>> = hits.iter().map(|h| h.map(|h| h.0)).collect();
    let normal = hits.iter().map(|h| h.map(|h| h.1)).collect();
    let mut image = image::RgbaImage::from_pixel(size.0, size.1, image::Rgba(scene::BACKGROUND));
    for (i, p) in uv.iter().enumerate() {
        if let Some(p) = p {
            image.put_pixel(
                (i % w) as u32,
                (i / w) as u32,
                image::Rgba(shade(maps, &normals, *p)),
            );
        }
    }
    Truth {
        size,
        uv,
        normal,
        image,
    }
}

/// The texture-coordinate error of a variant against the truth, in texels.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct UvError {
    pub mean: f64,
    pub p95: f64,
    pub max: f64,
    /// Pixels where both drew.
    pub compared: usize,
    /// Pixels where one drew and the other did not.
    pub coverage_mismatch: usize,
    /// Pixels whose coordinates are NaN or infinite.
    pub not_finite: usize,
}

pub fn uv_error(truth: &Truth, got: &[Option<Vec2>]) -> UvError {
    let mut errors = Vec::with_capacity(got.len());
    let mut e = UvError::default();
    for (t, g) in truth.uv.iter().zip(got) {
        match (t, g) {
            (Some(_), Some(g)) if !g.is_finite() => e.not_finite += 1,
            (Some(t), Some(g)) => errors.push((g.as_dvec2() - *t).length() * TILE as f64),
            (None, None) => {}
            _ => e.coverage_mismatch += 1,
        }
    }
    e.compared = errors.len();
    if errors.is_empty() {
        return e;
    }
    errors.sort_by(f64::total_cmp);
    e.mean = errors.iter().sum::<f64>() / errors.len() as f64;
    e.p95 = errors[(errors.len() * 95 / 100).min(errors.len() - 1)];
    e.max = errors[errors.len() - 1];
    e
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
    a.sort_by(f64::total_cmp);
    let mean = a.iter().sum::<f64>() / a.len() as f64;
    (mean, a[(a.len() * 95 / 100).min(a.len() - 1)])
}

/// Texels of error at which [`uv_error_image`] saturates (white).
pub const ERROR_IMAGE_MAX: f64 = 2.0;

/// A picture of the per-pixel error against the truth: black (exact) through red
/// and yellow to white at [`ERROR_IMAGE_MAX`] texels or more; magenta where the
/// coordinates are NaN, cyan where only one of the two drew, the background
/// where neither did.
pub fn uv_error_image(truth: &Truth, got: &[Option<glam::Vec2>]) -> image::RgbaImage {
    let (w, h) = truth.size;
    let mut img = image::RgbaImage::from_pixel(w, h, image::Rgba(scene::BACKGROUND));
    for (i, (t, g)) in truth.uv.iter().zip(got).enumerate() {
        let c = match (t, g) {
            (None, None) => continue,
            (Some(_), Some(g)) if !g.is_finite() => [255, 0, 255],
            (Some(t), Some(g)) => {
                let e =
                    ((g.as_dvec2() - *t).length() * TILE as f64 / ERROR_IMAGE_MAX).clamp(0.0, 1.0);
                // Three ramps: black to red, red to yellow, yellow to white.
                let ramp = |a: f64| ((e * 3.0 - a).clamp(0.0, 1.0) * 255.0).round() as u8;
                [ramp(0.0), ramp(1.0), ramp(2.0)]
            }
            _ => [0, 255, 255],
        };
        img.put_pixel(
            i as u32 % w,
            i as u32 / w,
            image::Rgba([c[0], c[1], c[2], 255]),
        );
    }
    img
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec2;

    #[test]
    fn the_error_map_colours_exact_far_nan_and_missing_pixels_apart() {
        let at = DVec2::new(0.25, 0.5);
        let truth = Truth {
            size: (5, 1),
            uv: vec![Some(at), Some(at), Some(at), Some(at), None],
            normal: vec![None; 5],
            image: image::RgbaImage::new(5, 1),
        };
        let texel = 1.0 / TILE as f32;
        let a = at.as_vec2();
        let got = [
            Some(a),
            Some(a + Vec2::new(texel, 0.0)),
            Some(Vec2::NAN),
            None,
            None,
        ];
        let img = uv_error_image(&truth, &got);
        let px = |x| img.get_pixel(x, 0).0;
        assert_eq!(px(0), [0, 0, 0, 255], "exact: black");
        // 1 texel of 2: half way, the end of the red ramp and half the yellow one.
        assert_eq!(px(1), [255, 128, 0, 255], "one texel");
        assert_eq!(px(2), [255, 0, 255, 255], "NaN: magenta");
        assert_eq!(px(3), [0, 255, 255, 255], "drawn by one side only: cyan");
        assert_eq!(px(4), scene::BACKGROUND, "drawn by neither");
    }
}
