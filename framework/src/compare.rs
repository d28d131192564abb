//! Image comparison: FLIP (NVIDIA's perceptual difference, through nv-flip), its
//! mean and percentiles as gfx-rs/wgpu's image tests use them, PSNR, and a heat map.

use image::{RgbImage, RgbaImage};
use serde::{Deserialize, Serialize};

/// FLIP statistics of a test image against a reference; 0 means identical.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct FlipStats {
    pub mean: f32,
    pub p99: f32,
    pub max: f32,
    /// Pixels whose 8-bit RGB differs at all.
    pub differing_pixels: usize,
}

fn rgb(img: &RgbaImage) -> Vec<u8> {
    img.pixels().flat_map(|p| [p[0], p[1], p[2]]).collect()
}

/// FLIP at nv-flip's default viewing distance (67 pixels per degree), and the
/// error map as a magma-coloured heat map for reports.
pub fn flip(reference: &RgbaImage, test: &RgbaImage) -> (FlipStats, RgbImage) {
    let (mut values, heat) = flip_values(reference, test);
    let differing_pixels = reference
        .pixels()
        .zip(test.pixels())
        .filter(|(p, q)| p.0[..3] != q.0[..3])
        .count();
    (stats_of(&mut values, differing_pixels), heat)
}

/// FLIP per pixel (row-major, top-down) and its heat map; [`stats_of`] sums it up,
/// over every pixel or over those a test cares about.
///
/// Pictures equal in RGB are FLIP 0 at every pixel (each of its differences is
/// of a value with itself) and get their zeros without the filters: most
/// comparisons of a grading are of a correct picture with its reference, and
/// FLIP was a tenth of the tests' CPU time (perf).
pub fn flip_values(reference: &RgbaImage, test: &RgbaImage) -> (Vec<f32>, RgbImage) {
    assert_eq!(
        reference.dimensions(),
        test.dimensions(),
        "FLIP needs images of one size"
    );
    let same = reference
        .pixels()
        .zip(test.pixels())
        .all(|(p, q)| p.0[..3] == q.0[..3]);
    if !same {
        return flip_values_computed(reference, test);
    }
    // The heat map's colour of 0, as FLIP's own colour map gives it.
    static ZERO: std::sync::OnceLock<image::Rgb<u8>> = std::sync::OnceLock::new();
    let zero = *ZERO.get_or_init(|| {
        let black = RgbaImage::new(1, 1);
        *flip_values_computed(&black, &black).1.get_pixel(0, 0)
    });
    let (w, h) = reference.dimensions();
    (
        vec![0.0; (w * h) as usize],
        RgbImage::from_pixel(w, h, zero),
    )
}

/// [`flip_values`] computed by FLIP whatever the pictures.
#[doc(hidden)]
pub fn flip_values_computed(reference: &RgbaImage, test: &RgbaImage) -> (Vec<f32>, RgbImage) {
    let (w, h) = reference.dimensions();
    let a = nv_flip::FlipImageRgb8::with_data(w, h, &rgb(reference));
    let b = nv_flip::FlipImageRgb8::with_data(w, h, &rgb(test));
    let map = nv_flip::flip(a, b, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    let heat = map.apply_color_lut(&nv_flip::magma_lut());
    let heat = RgbImage::from_raw(w, h, heat.to_vec()).expect("FLIP keeps the size");
    (map.to_vec(), heat)
}

/// Mean, 99th percentile and maximum of FLIP values (sorted in place).
pub fn stats_of(values: &mut [f32], differing_pixels: usize) -> FlipStats {
    // Values equal under `total_cmp` have the same bits: the unstable sort's
    // order is the stable one's, and it costs less (relief_mapping's catalogue:
    // 69 to 64 CPU-s).
    values.sort_unstable_by(f32::total_cmp);
    let n = values.len().max(1);
    let mean = values.iter().map(|&v| v as f64).sum::<f64>() / n as f64;
    // No value at all (no pixel the test looks at): nothing differs.
    let p99 = values
        .get(((n - 1) as f64 * 0.99).round() as usize)
        .copied()
        .unwrap_or(0.0);
    FlipStats {
        mean: mean as f32,
        p99,
        max: *values.last().unwrap_or(&0.0),
        differing_pixels,
    }
}

/// Peak signal-to-noise ratio over RGB in dB; infinite for identical images.
pub fn psnr(reference: &RgbaImage, test: &RgbaImage) -> f64 {
    let (a, b) = (rgb(reference), rgb(test));
    let mse = a
        .iter()
        .zip(&b)
        .map(|(&x, &y)| (x as f64 - y as f64).powi(2))
        .sum::<f64>()
        / a.len().max(1) as f64;
    10.0 * (255.0f64 * 255.0 / mse).log10()
}

/// The largest per-channel difference over RGB, in 8-bit levels.
pub fn max_abs_diff(reference: &RgbaImage, test: &RgbaImage) -> u8 {
    reference
        .pixels()
        .zip(test.pixels())
        .flat_map(|(p, q)| (0..3).map(move |c| p[c].abs_diff(q[c])))
        .max()
        .unwrap_or(0)
}

/// Every `stride`-th pixel of a `(w, h)` picture both ways, row by row from
/// the first (GL's order where row 0 is the bottom).
pub fn grid((w, h): (u32, u32), stride: u32) -> impl Iterator<Item = (u32, u32)> {
    let s = stride as usize;
    (0..h)
        .step_by(s)
        .flat_map(move |y| (0..w).step_by(s).map(move |x| (x, y)))
}
