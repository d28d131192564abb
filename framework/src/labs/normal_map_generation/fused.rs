//! The trusted side's fast path of `labs normal-map`: the handout's formulas (the
//! gradient by Sobel or central differences, the border rule, the normal of
//! `z = s·h`, the 8-bit encoding of slide "Stockage") fused into one pass over
//! the rows, the texels written as they are computed, so that a map costs
//! about what reading its heights and writing its texels costs. A side's own
//! tasks stay the definition: [`normal_map_rgba8`] checks the fused map
//! against them on a grid of texels, to the last bit of the 8-bit output, and
//! makes the map with them where one texel differs. The trusted side's alone:
//! its formulas are tasks 1a to 1c's answers.

use super::height::{self, encode};
use super::{Border, HeightField, HeightParams, Kernel, Tasks};
use crate::grading::{catch, Failure};
use glam::Vec3;

/// Index `i` of a row or column of `n`, brought inside by `border`.
fn inside(i: i64, n: usize, border: Border) -> usize {
    match border {
        Border::Wrap => i.rem_euclid(n as i64) as usize,
        Border::Clamp => i.clamp(0, n as i64 - 1) as usize,
    }
}

/// The unit normal of `z = s·h` with gradient `(gx, gy)` as task 1c writes it
/// (`(-s gx, -s gy, 1)` normalised, green flipped by `flip`), in the same
/// operations, so the same bits.
#[inline(always)]
fn normal(gx: f32, gy: f32, s: f32, flip: f32) -> Vec3 {
    let (x, y) = (-s * gx, -s * gy);
    let inv = 1.0 / (x * x + y * y + 1.0).sqrt();
    Vec3::new(x * inv, y * inv * flip, inv)
}

/// The gradient at tap `k + 1` of the three rows' taps (below, the row,
/// above) by Sobel's kernel or central differences, in task 1b's operations.
#[inline(always)]
fn gradient<const SOBEL: bool>(d: &[f32], m: &[f32], u: &[f32], k: usize) -> (f32, f32) {
    if SOBEL {
        (
            ((u[k + 2] - u[k]) + 2.0 * (m[k + 2] - m[k]) + (d[k + 2] - d[k])) / 8.0,
            ((u[k] - d[k]) + 2.0 * (u[k + 1] - d[k + 1]) + (u[k + 2] - d[k + 2])) / 8.0,
        )
    } else {
        ((m[k + 2] - m[k]) * 0.5, (u[k + 1] - d[k + 1]) * 0.5)
    }
}

/// The RGBA8 texel, as a little-endian word, of gradient `(gx, gy)`.
#[inline(always)]
fn texel(gx: f32, gy: f32, s: f32, flip: f32) -> u32 {
    u32::from_le_bytes(encode(normal(gx, gy, s, flip)))
}

/// A thread's rows of gradients and texels (see [`interior`]).
#[derive(Default)]
struct Scratch {
    gx: Vec<f32>,
    gy: Vec<f32>,
    words: Vec<u32>,
}

/// The interior texels of a row (`o`, `4 × (width - 2)` bytes) from the rows
/// below, at and above it, in three plain loops over the row that the
/// compiler turns into vector instructions: the gradients, the texels, the
/// bytes (the scratch rows stay in the cache).
#[inline(always)]
fn interior<const SOBEL: bool>(
    [dn, mid, up]: [&[f32]; 3],
    o: &mut [u8],
    (s, flip): (f32, f32),
    scratch: &mut Scratch,
) {
    let n = o.len() / 4;
    let (d, m, u) = (&dn[..n + 2], &mid[..n + 2], &up[..n + 2]);
    scratch.gx.resize(n, 0.0);
    scratch.gy.resize(n, 0.0);
    scratch.words.resize(n, 0);
    let (gx, gy, words) = (
        &mut scratch.gx[..n],
        &mut scratch.gy[..n],
        &mut scratch.words[..n],
    );
    for k in 0..n {
        (gx[k], gy[k]) = gradient::<SOBEL>(d, m, u, k);
    }
    for k in 0..n {
        words[k] = texel(gx[k], gy[k], s, flip);
    }
    for (px, w) in o.chunks_exact_mut(4).zip(words.iter()) {
        px.copy_from_slice(&w.to_le_bytes());
    }
}

/// [`interior`] compiled for AVX2 as well (twice the vector width; no FMA,
/// which would round differently), run where the CPU has it: the same
/// operations, so the same bits.
fn interior_dispatch<const SOBEL: bool>(
    rows: [&[f32]; 3],
    o: &mut [u8],
    params: (f32, f32),
    scratch: &mut Scratch,
) {
    #[cfg(target_arch = "x86_64")]
    {
        #[target_feature(enable = "avx2")]
        fn avx2<const SOBEL: bool>(
            rows: [&[f32]; 3],
            o: &mut [u8],
            params: (f32, f32),
            scratch: &mut Scratch,
        ) {
            interior::<SOBEL>(rows, o, params, scratch)
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2, checked just above.
            return unsafe { avx2::<SOBEL>(rows, o, params, scratch) };
        }
    }
    interior::<SOBEL>(rows, o, params, scratch)
}

/// Row `y` of the map into `out` (`4 × width` bytes).
fn row(h: &HeightField, p: &HeightParams, y: usize, out: &mut [u8]) {
    let w = h.width;
    let at_row = |y: i64| &h.data[inside(y, h.height, p.border) * w..][..w];
    let rows = [at_row(y as i64 - 1), at_row(y as i64), at_row(y as i64 + 1)];
    let (s, flip) = (
        p.strength,
        match p.convention {
            super::Convention::OpenGl => 1.0,
            super::Convention::DirectX => -1.0,
        },
    );
    // The interior: every tap inside the row, no border rule, no branch.
    if w >= 3 {
        let o = &mut out[4..4 * (w - 1)];
        thread_local! {
            static SCRATCH: std::cell::RefCell<Scratch> = std::cell::RefCell::default();
        }
        SCRATCH.with_borrow_mut(|scratch| match p.kernel {
            Kernel::Sobel => interior_dispatch::<true>(rows, o, (s, flip), scratch),
            Kernel::Central => interior_dispatch::<false>(rows, o, (s, flip), scratch),
        });
    }
    // The first and last columns, through the border rule.
    for x in [0, w - 1] {
        let taps = |r: &[f32]| [-1, 0, 1].map(|dx| r[inside(x as i64 + dx, w, p.border)]);
        let [d, m, u] = rows.map(taps);
        let (gx, gy) = match p.kernel {
            Kernel::Sobel => gradient::<true>(&d, &m, &u, 0),
            Kernel::Central => gradient::<false>(&d, &m, &u, 0),
        };
        out[4 * x..4 * x + 4].copy_from_slice(&texel(gx, gy, s, flip).to_le_bytes());
    }
}

/// The whole map by the handout's formulas, on `threads` threads (bands of
/// rows taken in turn), rows bottom-up as the field's.
pub fn fused_rgba8(h: &HeightField, p: &HeightParams, threads: usize) -> image::RgbaImage {
    let w = h.width;
    let mut bytes = vec![0u8; w * h.height * 4];
    if !bytes.is_empty() {
        // Several bands a thread, so that a slow band does not leave a core idle.
        let band = h.height.div_ceil(threads.max(1) * 4);
        let _ = crate::work::parallel(
            bytes.chunks_mut(band * w * 4).enumerate(),
            threads.max(1),
            |(i, chunk)| {
                for (k, out) in chunk.chunks_exact_mut(4 * w).enumerate() {
                    row(h, p, i * band + k, out);
                }
            },
        );
    }
    image::RgbaImage::from_raw(w as u32, h.height as u32, bytes).expect("sized above")
}

/// The texels the check compares: on each axis of `n`, the first two, the
/// last two and 60 evenly between (every one where `n` is at most 64).
fn axis(n: usize) -> Vec<usize> {
    let mut v: Vec<usize> = (0..60).map(|k| k * n / 60).collect();
    v.extend([0, 1, n.saturating_sub(2), n.saturating_sub(1)]);
    v.retain(|&i| i < n);
    v.sort_unstable();
    v.dedup();
    v
}

/// The first texel of [`axis`]'s grid where `fused` differs from `tasks`'s
/// own normal (task 1d's texel, encoded), if any.
pub fn first_difference(
    tasks: &dyn Tasks,
    h: &HeightField,
    p: &HeightParams,
    fused: &image::RgbaImage,
) -> Result<Option<(usize, usize)>, Failure> {
    catch(|| {
        for y in axis(h.height) {
            for x in axis(h.width) {
                let own = encode(super::normal_at(tasks, h, p, x, y));
                if fused.get_pixel(x as u32, y as u32).0 != own {
                    return Some((x, y));
                }
            }
        }
        None
    })
}

/// The map of `h` by `tasks`: the fused path where it gives every checked
/// texel `tasks`' own bytes, else `tasks`' own loop ([`height::normal_map_rgba8`]).
pub fn normal_map_rgba8(
    tasks: &dyn Tasks,
    h: &HeightField,
    p: &HeightParams,
    threads: usize,
) -> Result<height::Made, Failure> {
    let fused = fused_rgba8(h, p, threads);
    match first_difference(tasks, h, p, &fused)? {
        None => Ok(height::Made {
            image: fused,
            differed_at: None,
        }),
        Some(at) => Ok(height::Made {
            image: height::normal_map_rgba8(tasks, h, p, threads)?,
            differed_at: Some(at),
        }),
    }
}
