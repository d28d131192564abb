//! Height images in, normal maps out: loading with warnings a user can act on, the
//! whole-map driver over every core, 8-bit encoding, and analytic height fields
//! whose exact gradients the tests know.

use super::{HeightField, HeightParams, Tasks};
use crate::grading::Failure;
use glam::Vec3;
use image::DynamicImage;
use std::path::Path;

/// A height field and what the loader had to assume about the file.
#[derive(Debug, Clone)]
pub struct Loaded {
    pub field: HeightField,
    pub warnings: Vec<String>,
}

/// Loads a height image: grey levels are heights in `[0, 1]`, 8- or 16-bit
/// (16-bit keeps its precision). A colour image is read as its luminance and
/// counted in a warning; so is a transparent pixel (alpha is ignored).
pub fn load(path: &Path) -> crate::Result<Loaded> {
    let shown = crate::assets::display(path);
    let img = image::open(path).map_err(|e| crate::err!("{shown}: cannot load image: {e}"))?;
    from_image(&img)
        .map_err(|e| crate::err!("{shown}: {e}"))
        .map(|mut l| {
            for w in &mut l.warnings {
                *w = format!("{shown}: {w}");
            }
            l
        })
}

/// [`load`] for an image already decoded; errors and warnings without the file name.
pub fn from_image(img: &DynamicImage) -> crate::Result<Loaded> {
    let (w, h) = (img.width() as usize, img.height() as usize);
    if w == 0 || h == 0 {
        return Err(crate::err!("the image is empty ({w}×{h})"));
    }
    let mut warnings = vec![];
    // Everything goes through 16-bit RGBA: exact for 8- and 16-bit files alike.
    let rgba = img.to_rgba16();
    let colour = rgba
        .pixels()
        .filter(|p| p[0] != p[1] || p[1] != p[2])
        .count();
    let transparent = rgba.pixels().filter(|p| p[3] != u16::MAX).count();
    if colour > 0 {
        warnings.push(format!(
            "{colour} of {} pixels are not grey (R, G, B differ): heights are their luminance 0.2126 R + 0.7152 G + 0.0722 B (Rec. 709); convert the image to grey to choose otherwise",
            w * h
        ));
    }
    if transparent > 0 {
        warnings.push(format!(
            "{transparent} of {} pixels are not opaque: alpha is ignored",
            w * h
        ));
    }
    let mut data = vec![0f32; w * h];
    for (x, y, p) in rgba.enumerate_pixels() {
        let [r, g, b] = [p[0], p[1], p[2]].map(|c| c as f32 / u16::MAX as f32);
        let v = if colour > 0 {
            0.2126 * r + 0.7152 * g + 0.0722 * b
        } else {
            r
        };
        // Files are top-down, fields bottom-up (v upwards).
        data[(h - 1 - y as usize) * w + x as usize] = v;
    }
    Ok(Loaded {
        field: HeightField {
            width: w,
            height: h,
            data,
        },
        warnings,
    })
}

/// The whole map by task 1d on `threads` threads (bands of rows taken in turn).
/// A panic in any band is the task's failure, with its message.
pub fn normal_map(
    tasks: &dyn Tasks,
    h: &HeightField,
    p: &HeightParams,
    threads: usize,
) -> Result<Vec<Vec3>, Failure> {
    let w = h.width;
    let mut out = vec![Vec3::ZERO; w * h.height];
    if out.is_empty() {
        return Ok(out);
    }
    let threads = threads.clamp(1, h.height);
    // Several bands a thread, so that a slow band does not leave a core idle.
    let band = h.height.div_ceil(threads * 4);
    crate::work::parallel(
        out.chunks_mut(band * w).enumerate(),
        threads,
        |(i, chunk)| tasks.normal_rows(h, p, i * band..i * band + chunk.len() / w, chunk),
    )?;
    Ok(out)
}

/// The whole map by task 1d, encoded to RGBA8 as it goes (rows bottom-up): what a
/// tool writes to a file. Each band of rows is computed into a scratch buffer that
/// stays in cache and is encoded from there, so memory sees 4 bytes read and 4
/// written a texel, not the 12 of a float normal.
pub fn normal_map_rgba8(
    tasks: &dyn Tasks,
    h: &HeightField,
    p: &HeightParams,
    threads: usize,
) -> Result<image::RgbaImage, Failure> {
    let w = h.width;
    // Rows a band: as many as keep its scratch normals within 64 KiB (L2-resident).
    let band = (65536 / (12 * w.max(1))).clamp(1, 64);
    let mut bytes = vec![0u8; w * h.height * 4];
    thread_local! {
        static SCRATCH: std::cell::RefCell<Vec<Vec3>> = const { std::cell::RefCell::new(Vec::new()) };
    }
    if !bytes.is_empty() {
        crate::work::parallel(
            bytes.chunks_mut(band * w * 4).enumerate(),
            threads.max(1),
            |(i, chunk)| {
                let rows = i * band..i * band + chunk.len() / (4 * w);
                SCRATCH.with_borrow_mut(|scratch| {
                    scratch.resize(rows.len() * w, Vec3::ZERO);
                    tasks.normal_rows(h, p, rows, scratch);
                    for (px, n) in chunk.chunks_exact_mut(4).zip(scratch.iter()) {
                        px.copy_from_slice(&encode(*n));
                    }
                })
            },
        )?;
    }
    Ok(image::RgbaImage::from_raw(w as u32, h.height as u32, bytes).expect("sized above"))
}

/// A map made for `labs normal-map`, and how.
pub struct Made {
    pub image: image::RgbaImage,
    /// The texel where the trusted side's fused path differed from the side's
    /// tasks, whose own loop then made the map; `None` where the fused path
    /// made it, or where there is none (a build without the trusted side).
    pub differed_at: Option<(usize, usize)>,
}

/// `labs normal-map`'s map of `h` by `tasks`: on the trusted side, its fused
/// path where that gives every checked texel `tasks`' own bytes (`fused.rs`);
/// else, and in a build without that side, `tasks`' own loop.
pub fn tool_rgba8(
    tasks: &dyn Tasks,
    h: &HeightField,
    p: &HeightParams,
    threads: usize,
) -> Result<Made, Failure> {
    #[cfg(feature = "truth")]
    return super::fused::normal_map_rgba8(tasks, h, p, threads);
    #[cfg(not(feature = "truth"))]
    Ok(Made {
        image: normal_map_rgba8(tasks, h, p, threads)?,
        differed_at: None,
    })
}

/// A unit normal as RGBA8: `[-1,1] -> [0,1] -> 0..=255`, rounded (slide "Stockage").
#[inline]
pub fn encode(n: Vec3) -> [u8; 4] {
    [channel(n.x), channel(n.y), channel(n.z), 255]
}

/// One channel of [`encode`]: `(v + 1) / 2 · 255 + ½`, kept within the byte's
/// range, truncated. `floor(c + ½)` is `round(c)` for `c >= 0` and, unlike
/// `f32::round` without SSE4.1, compiles to no call (the encoding was a third
/// of the map's time); `max`, `min` and a plain truncation have vector
/// instructions where `clamp`'s NaN rule and `as u8`'s saturation have none
/// (the same byte: NaN gives 0 either way).
#[inline(always)]
pub fn channel(v: f32) -> u8 {
    // Not `clamp`, which keeps NaN: the unchecked truncation must never see one.
    #[allow(clippy::manual_clamp)]
    let c = (v * 127.5 + 128.0).max(0.0).min(255.0);
    // SAFETY: `c` is within [0, 255] (`max` takes NaN to 0): an i32, truncated.
    unsafe { c.to_int_unchecked::<i32>() as u8 }
}

/// Unit normals to RGBA8, `[-1,1] -> [0,1] -> 0..=255` rounded (slide "Stockage"),
/// rows as the normals are (bottom-up for GL; flip to save a file).
pub fn to_rgba8(normals: &[Vec3], width: usize, height: usize) -> image::RgbaImage {
    let mut img = image::RgbaImage::new(width as u32, height as u32);
    for (px, n) in img.pixels_mut().zip(normals) {
        *px = image::Rgba(encode(*n));
    }
    img
}

/// Saves bottom-up rows as a top-down PNG.
pub fn save_rows_up(img: &image::RgbaImage, path: &Path) -> crate::Result<()> {
    image::imageops::flip_vertical(img)
        .save(path)
        .map_err(|e| crate::err!("{}: cannot save: {e}", crate::assets::display(path)))
}

/// A periodic height field with a known gradient: `½ + ½ sin(ωx·x) cos(ωy·y)` at
/// texel `(x, y)`, with `fx` and `fy` whole periods across the field (so it wraps).
#[derive(Debug, Clone, Copy)]
pub struct Waves {
    pub width: usize,
    pub height: usize,
    pub fx: f32,
    pub fy: f32,
}

impl Waves {
    fn omega(&self) -> (f64, f64) {
        let tau = std::f64::consts::TAU;
        (
            tau * self.fx as f64 / self.width as f64,
            tau * self.fy as f64 / self.height as f64,
        )
    }

    pub fn field(&self) -> HeightField {
        let (wx, wy) = self.omega();
        let mut data = Vec::with_capacity(self.width * self.height);
        for y in 0..self.height {
            for x in 0..self.width {
                data.push((0.5 + 0.5 * (wx * x as f64).sin() * (wy * y as f64).cos()) as f32);
            }
        }
        HeightField {
            width: self.width,
            height: self.height,
            data,
        }
    }

    /// The true gradient at texel `(x, y)`.
    pub fn gradient(&self, x: usize, y: usize) -> glam::DVec2 {
        let (wx, wy) = self.omega();
        let (x, y) = (x as f64, y as f64);
        glam::DVec2::new(
            0.5 * wx * (wx * x).cos() * (wy * y).cos(),
            -0.5 * wy * (wx * x).sin() * (wy * y).sin(),
        )
    }

    /// What each kernel gives exactly on this field (wrapping): central differences
    /// scale a wave's derivative by `sin ω / ω`; Sobel also smooths across by `(1 + cos ω) / 2`.
    pub fn discrete_gradient(&self, x: usize, y: usize, kernel: super::Kernel) -> glam::DVec2 {
        let (wx, wy) = self.omega();
        let g = self.gradient(x, y);
        let (cx, cy) = (wx.sin() / wx, wy.sin() / wy);
        match kernel {
            super::Kernel::Central => glam::DVec2::new(g.x * cx, g.y * cy),
            super::Kernel::Sobel => glam::DVec2::new(
                g.x * cx * (1.0 + wy.cos()) / 2.0,
                g.y * cy * (1.0 + wx.cos()) / 2.0,
            ),
        }
    }
}
