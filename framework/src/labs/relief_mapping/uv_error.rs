//! The error of a variant's texture coordinates against the ray-traced
//! surface's, in texels, and its picture: the measure the checks, the
//! benchmark and `labs render` share (the traced surface itself is the
//! trusted side's, [`super::truth`]).

use super::scene;
use glam::{DVec2, Vec2};

use super::maps::TILE;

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

/// The distance between two texture coordinates in texels, on the repeating
/// tile: at a curved mesh's seam u = 0 and u = 6 are the same texel. (On the
/// polygon every error is under half a tile, where this is the plain distance.)
pub fn texels_apart(a: DVec2, b: DVec2) -> f64 {
    let d = a - b;
    (d - d.round()).length() * TILE as f64
}

/// The error of `got` against the truth's texture coordinates (as a
/// recording keeps them).
pub fn uv_error_of(
    truth: &[Option<DVec2>],
    got: &[Option<Vec2>],
    keep: impl Fn(usize) -> bool,
) -> UvError {
    let mut errors = Vec::with_capacity(got.len());
    let mut e = UvError::default();
    for (i, (t, g)) in truth.iter().zip(got).enumerate() {
        if !keep(i) {
            continue;
        }
        match (t, g) {
            (Some(_), Some(g)) if !g.is_finite() => e.not_finite += 1,
            (Some(t), Some(g)) => errors.push(texels_apart(g.as_dvec2(), *t)),
            (None, None) => {}
            _ => e.coverage_mismatch += 1,
        }
    }
    e.compared = errors.len();
    if errors.is_empty() {
        return e;
    }
    errors.sort_unstable_by(f64::total_cmp);
    e.mean = errors.iter().sum::<f64>() / errors.len() as f64;
    e.p95 = errors[(errors.len() * 95 / 100).min(errors.len() - 1)];
    e.max = errors[errors.len() - 1];
    e
}

/// Texels of error at which [`uv_error_image`] saturates (white).
pub const ERROR_IMAGE_MAX: f64 = 2.0;

/// A picture of the per-pixel error of `got` against the truth's texture
/// coordinates: black (exact) through red and yellow to white at
/// [`ERROR_IMAGE_MAX`] texels or more; magenta where the coordinates are NaN,
/// cyan where only one of the two drew, the background where neither did.
pub fn uv_error_picture(
    (w, h): (u32, u32),
    truth: &[Option<DVec2>],
    got: &[Option<glam::Vec2>],
) -> image::RgbaImage {
    let mut img = image::RgbaImage::from_pixel(w, h, image::Rgba(scene::BACKGROUND));
    for (i, (t, g)) in truth.iter().zip(got).enumerate() {
        let c = match (t, g) {
            (None, None) => continue,
            (Some(_), Some(g)) if !g.is_finite() => [255, 0, 255],
            (Some(t), Some(g)) => {
                let e = (texels_apart(g.as_dvec2(), *t) / ERROR_IMAGE_MAX).clamp(0.0, 1.0);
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

/// The panel of a search whose tasks are not done yet: the grey stripes of
/// `shaders/common/placeholder.glsl` (its two greys, sRGB-encoded, on
/// 6-pixel diagonal stripes), so that the montage keeps its layout.
pub fn placeholder_panel((w, h): (u32, u32)) -> image::RgbaImage {
    image::RgbaImage::from_fn(w, h, |x, y| {
        let v = if ((x + y) / 6) % 2 == 0 { 89 } else { 130 };
        image::Rgba([v, v, v, 255])
    })
}
